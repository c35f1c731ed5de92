//! The outline of a file: robots with their joints, frames, parameters and loops; joint types.

use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

use crate::index::{DefKind, Definition, index};
use crate::{Analysis, Cancellable};

/// One entry of the outline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocumentSymbol {
    pub name: String,
    pub kind: DefKind,
    /// What is shown beside the name (`revolute on j1`, `= 0.45 m`).
    pub detail: Option<String>,
    pub full_range: Range<usize>,
    pub focus_range: Range<usize>,
    pub children: Vec<DocumentSymbol>,
}

impl Analysis {
    /// The outline of the file at `path`.
    pub fn document_symbols(&self, path: &Path) -> Cancellable<Vec<DocumentSymbol>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        self.with_db(|db| {
            let text = file.text(db);
            let detail = |r: &Range<usize>, name: &Range<usize>| -> Option<String> {
                // the declaration after its name, on its first line (`revolute on j1 {`)
                let rest = text.get(name.end..r.end)?;
                let line = rest.lines().next()?.trim().trim_end_matches('{').trim();
                (!line.is_empty()).then(|| line.to_string())
            };
            let idx = index(db, file);
            // the declarations of each robot, grouped once (not a scan of the file per robot)
            let mut members: HashMap<&str, Vec<&Definition>> = HashMap::new();
            for c in &idx.defs {
                if let Some(robot) = c.robot.as_deref() {
                    members.entry(robot).or_default().push(c);
                }
            }
            let mut out: Vec<DocumentSymbol> = Vec::new();
            for d in idx.defs.iter().filter(|d| d.robot.is_none()) {
                let own = if d.kind == DefKind::Robot { members.get(d.name.as_str()) } else { None };
                let children = own
                    .into_iter()
                    .flatten()
                    .map(|c| DocumentSymbol {
                        name: c.name.clone(),
                        kind: c.kind,
                        detail: detail(&c.full_range, &c.name_range),
                        full_range: c.full_range.clone(),
                        focus_range: c.name_range.clone(),
                        children: Vec::new(),
                    })
                    .collect();
                out.push(DocumentSymbol {
                    name: d.name.clone(),
                    kind: d.kind,
                    detail: None,
                    full_range: d.full_range.clone(),
                    focus_range: d.name_range.clone(),
                    children,
                });
            }
            out
        })
    }
}
