//! The legend under the plot: the robot, the view, the configuration, notes, and a sample of
//! every symbol the drawing uses.

use robotc_ir::Robot;

use crate::layout::{PLOT_HEIGHT, WIDTH};
use crate::scene::{FIXED_LINK, INK, LINK, LOOP_COLOR, PASSIVE_DASH, X_COLOR, Z_COLOR};
use crate::svg::{Px, Stroke, Svg};
use crate::view::View;

/// Where the rows of symbols start, below the title, the configuration and a note.
const ITEMS_TOP: f64 = 72.0;

/// The most characters of the configuration line.
const MAX_LINE: usize = 120;

/// The joint values that are not 0 (`q = 0` when none is).
fn configuration(q: &[(String, f64)]) -> String {
    let moved: Vec<String> = q.iter().filter(|(_, v)| *v != 0.0).map(|(n, v)| format!("{n} = {v:.4}")).collect();
    let line = if moved.is_empty() { "q = 0".to_string() } else { format!("q = 0 except {}", moved.join(", ")) };
    if line.chars().count() > MAX_LINE {
        format!("{}…", line.chars().take(MAX_LINE).collect::<String>())
    } else {
        line
    }
}

/// A symbol of the legend and what it means.
struct Item {
    label: &'static str,
    sample: fn(&mut Svg, Px),
}

const SOLID: Stroke = Stroke::solid(INK, 2.0);

/// The symbols, in the legend's order; each sample is drawn in the 24 × 14 px box left of `at`.
const ITEMS: [Item; 8] = [
    Item { label: "link, path (1.3)", sample: |svg, (x, y)| svg.line((x, y), (x + 24.0, y), LINK) },
    Item { label: "revolute", sample: |svg, (x, y)| svg.circle((x + 12.0, y), 6.5, "#ffffff", Some(SOLID)) },
    Item {
        label: "prismatic",
        sample: |svg, (x, y)| svg.rect((x + 6.0, y - 6.0), (12.0, 12.0), "#ffffff", Some(SOLID)),
    },
    Item {
        label: "passive",
        sample: |svg, (x, y)| svg.circle((x + 12.0, y), 6.5, "#ffffff", Some(SOLID.dashed(PASSIVE_DASH))),
    },
    Item { label: "fixed or tool frame", sample: |svg, (x, y)| svg.line((x, y), (x + 24.0, y), FIXED_LINK) },
    Item { label: "x axis", sample: |svg, (x, y)| svg.line((x, y), (x + 24.0, y), Stroke::solid(X_COLOR, 1.8)) },
    Item {
        label: "z axis = joint axis",
        sample: |svg, (x, y)| svg.line((x, y), (x + 24.0, y), Stroke::solid(Z_COLOR, 1.8)),
    },
    Item {
        label: "cut joint, loop closure",
        sample: |svg, (x, y)| svg.line((x, y), (x + 24.0, y), Stroke::solid(LOOP_COLOR, 2.0).dashed("6 3")),
    },
];

/// The width an item takes: its sample, its label (about 6.2 px a character at 11 px), a gap.
fn item_width(label: &str) -> f64 {
    30.0 + 6.2 * label.chars().count() as f64 + 16.0
}

pub fn draw(svg: &mut Svg, robot: &Robot, view: View, q: &[(String, f64)], notes: &[String]) {
    svg.group("legend");
    let top = PLOT_HEIGHT;
    svg.rect((0.0, top), (WIDTH, 1.0), "#d1d5db", None);
    let title = format!("{} ({}): {}", robot.name, robot.structure.describe(), view.describe());
    svg.text((12.0, top + 14.0), &title, 12.0, INK, "start");
    svg.text((12.0, top + 32.0), &configuration(q), 11.0, INK, "start");
    if let Some(note) = notes.first() {
        svg.text((12.0, top + 50.0), note, 11.0, LOOP_COLOR, "start");
    }
    let (mut x, mut y) = (12.0, top + ITEMS_TOP);
    for item in &ITEMS {
        let w = item_width(item.label);
        if x + w > WIDTH {
            (x, y) = (12.0, y + 20.0);
        }
        (item.sample)(svg, (x, y));
        svg.text((x + 30.0, y), item.label, 11.0, INK, "start");
        x += w;
    }
    svg.text((12.0, y + 20.0), "⊙ / ⊗: an axis towards / away from the viewer", 10.0, INK, "start");
    svg.end();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_configuration_line_names_the_joints_that_moved() {
        let q = |v: &[(&str, f64)]| v.iter().map(|(n, x)| (n.to_string(), *x)).collect::<Vec<_>>();
        assert_eq!(configuration(&q(&[("t1", 0.0), ("t2", 0.0)])), "q = 0");
        assert_eq!(configuration(&q(&[("t1", 0.0), ("t2", 0.5)])), "q = 0 except t2 = 0.5000");
        let many: Vec<(String, f64)> = (0..40).map(|k| (format!("t{k}"), 1.0)).collect();
        assert_eq!(configuration(&many).chars().count(), MAX_LINE + 1);
    }

    /// The items fit in two rows and the note below them stays inside the legend.
    #[test]
    fn the_legend_fits_its_box() {
        let (mut x, mut rows) = (12.0, 1);
        for item in &ITEMS {
            let w = item_width(item.label);
            if x + w > WIDTH {
                (x, rows) = (12.0, rows + 1);
            }
            x += w;
        }
        assert!(ITEMS_TOP + 20.0 * rows as f64 + 6.0 <= crate::layout::LEGEND_HEIGHT, "{rows} rows");
    }
}
