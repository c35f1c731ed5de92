//! The links and joints as a tree: unique names, joints' links resolved, one parent per link,
//! no cycle, one root; then the model.

use std::collections::HashMap;

use roxmltree::Node;

use super::context::Ctx;
use super::joint::{LinkRef, RawJoint};
use super::suggest::closest;
use crate::model::{Pos, Urdf, UrdfJoint, UrdfLink};

/// The model, or `None` when something is wrong (errors reported). The tree checks run only
/// when every link has a name and every joint names unique, existing links, since otherwise
/// they would report consequences of those errors.
pub(super) fn build(
    ctx: &mut Ctx,
    robot: Node,
    name: String,
    links: Vec<UrdfLink>,
    every_link_named: bool,
    joints: Vec<RawJoint>,
) -> Option<Urdf> {
    if links.is_empty() && every_link_named {
        ctx.error(
            ctx.node_pos(robot),
            "the robot has no `<link>`",
            Some("a URDF robot is a tree of `<link>`s joined by `<joint>`s".into()),
        );
        return None;
    }
    let link_index = unique_names(ctx, "link", links.iter().map(|l| (l.name.as_str(), l.pos)));
    unique_names(ctx, "joint", joints.iter().filter_map(|j| Some((j.name.as_deref()?, j.pos))));
    let link_index = link_index.filter(|_| every_link_named)?;
    let resolved: Vec<Option<(usize, usize)>> = joints
        .iter()
        .map(|j| {
            let parent = resolve(ctx, &links, &link_index, j.parent.as_ref(), "parent");
            let child = resolve(ctx, &links, &link_index, j.child.as_ref(), "child");
            Some((parent?, child?))
        })
        .collect();
    let resolved: Vec<(usize, usize)> = resolved.into_iter().collect::<Option<_>>()?;
    // A link with two parents usually means that one of its joints was meant for another
    // link, which is then a root: the roots are counted only when every link has one parent.
    let (parent_of, one_parent_each) = parents(ctx, &links, &joints, &resolved);
    let cyclic = cycles(ctx, &links, &joints, &resolved, &parent_of);
    if cyclic || !one_parent_each {
        return None;
    }
    let root = root(ctx, &links, &parent_of);
    let joints = joints
        .into_iter()
        .zip(resolved)
        .map(|(j, (parent, child))| {
            Some(UrdfJoint {
                name: j.name?,
                pos: j.pos,
                kind: j.kind?,
                parent,
                child,
                origin: j.origin,
                axis: j.axis,
                limit: j.limit,
                dynamics: j.dynamics,
                mimic: j.mimic,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some(Urdf { name, links, joints, root: root? })
}

/// The index of each name; a second element of the same name is an error.
fn unique_names<'n>(
    ctx: &mut Ctx,
    what: &str,
    names: impl Iterator<Item = (&'n str, Pos)>,
) -> Option<HashMap<&'n str, usize>> {
    let mut index: HashMap<&str, (usize, Pos)> = HashMap::new();
    let mut ok = true;
    for (i, (name, pos)) in names.enumerate() {
        if let Some(&(_, first)) = index.get(name) {
            ctx.error(
                pos,
                format!("a second {what} named `{name}` (the first is at line {})", first.line),
                Some(format!("{what} names are unique: rename one of them")),
            );
            ok = false;
        } else {
            index.insert(name, (i, pos));
        }
    }
    ok.then(|| index.into_iter().map(|(name, (i, _))| (name, i)).collect())
}

/// The index of a joint's parent or child link; an unknown name is an error (with the nearest
/// name, the first in the document among equally near ones).
fn resolve(
    ctx: &mut Ctx,
    links: &[UrdfLink],
    index: &HashMap<&str, usize>,
    link: Option<&LinkRef>,
    role: &str,
) -> Option<usize> {
    let link = link?;
    if let Some(&i) = index.get(link.name.as_str()) {
        return Some(i);
    }
    let hint = closest(&link.name, links.iter().map(|l| l.name.as_str()))
        .map(|near| format!("did you mean `{near}`?"))
        .or_else(|| Some("name a `<link>` of this robot".into()));
    ctx.error(link.pos, format!("the {role} link `{}` does not exist", link.name), hint);
    None
}

/// The joint whose child each link is (`None` for roots), the first one when there are two,
/// and whether every link has at most one. A link that is the child of two joints is an
/// error at the second one.
fn parents(
    ctx: &mut Ctx,
    links: &[UrdfLink],
    joints: &[RawJoint],
    resolved: &[(usize, usize)],
) -> (Vec<Option<usize>>, bool) {
    let mut parent_of = vec![None; links.len()];
    let mut one_each = true;
    for (j, &(_, child)) in resolved.iter().enumerate() {
        match parent_of[child] {
            None => parent_of[child] = Some(j),
            Some(first) => {
                let pos = joints[j].child.as_ref().map_or(joints[j].pos, |c| c.pos);
                ctx.error(
                    pos,
                    format!(
                        "link `{}` is the child of two joints, `{}` and `{}`",
                        links[child].name,
                        joint_name(&joints[first]),
                        joint_name(&joints[j]),
                    ),
                    Some("a URDF is a tree: each link has one parent joint (URDF cannot hold closed loops)".into()),
                );
                one_each = false;
            }
        }
    }
    (parent_of, one_each)
}

fn joint_name(joint: &RawJoint) -> &str {
    joint.name.as_deref().unwrap_or("?")
}

/// Reports each cycle of parent links once, at its first joint in the document; true if
/// there is one.
fn cycles(
    ctx: &mut Ctx,
    links: &[UrdfLink],
    joints: &[RawJoint],
    resolved: &[(usize, usize)],
    parent_of: &[Option<usize>],
) -> bool {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        New,
        OnPath,
        Done,
    }
    let mut state = vec![State::New; links.len()];
    let mut found = false;
    for start in 0..links.len() {
        // Walk up from `start` until a root, a link already walked, or a link of this walk.
        let mut path = Vec::new();
        let mut link = start;
        let mut closed_at = None;
        loop {
            match state[link] {
                State::Done => break,
                State::OnPath => {
                    closed_at = Some(link);
                    break;
                }
                State::New => {}
            }
            state[link] = State::OnPath;
            path.push(link);
            match parent_of[link] {
                Some(j) => link = resolved[j].0,
                None => break,
            }
        }
        if let Some(closed_at) = closed_at {
            let at = path.iter().position(|&l| l == closed_at).unwrap_or(0);
            // From the top down: each link's parent joint.
            let cycle: Vec<usize> = path[at..].iter().rev().filter_map(|&l| parent_of[l]).collect();
            report_cycle(ctx, links, joints, &cycle, resolved);
            found = true;
        }
        for l in path {
            state[l] = State::Done;
        }
    }
    found
}

/// Reports a cycle, given its joints from parent to child and their children's links, at its
/// first joint in the document, naming the joints and links from there.
fn report_cycle(ctx: &mut Ctx, links: &[UrdfLink], joints: &[RawJoint], cycle: &[usize], resolved: &[(usize, usize)]) {
    let Some(start) = (0..cycle.len()).min_by_key(|&k| joints[cycle[k]].pos) else {
        return;
    };
    let first = cycle[start];
    let order: Vec<usize> = cycle[start..].iter().chain(&cycle[..start]).copied().collect();
    let message = if order.len() == 1 {
        format!("joint `{}` joins link `{}` to itself", joint_name(&joints[first]), links[resolved[first].0].name)
    } else {
        let joint_names: Vec<String> = order.iter().map(|&j| format!("`{}`", joint_name(&joints[j]))).collect();
        let mut chain = vec![links[resolved[first].0].name.as_str()];
        chain.extend(order.iter().map(|&j| links[resolved[j].1].name.as_str()));
        format!("the joints {} form a cycle: {}", joint_names.join(", "), chain.join(" → "))
    };
    ctx.error(
        joints[first].pos,
        message,
        Some("a URDF is a tree: remove one of these joints (URDF cannot hold closed loops)".into()),
    );
}

/// The one link that is no joint's child; several are an error that names them.
fn root(ctx: &mut Ctx, links: &[UrdfLink], parent_of: &[Option<usize>]) -> Option<usize> {
    let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_of[l].is_none()).collect();
    if roots.len() > 1 {
        let names: Vec<String> =
            roots.iter().map(|&l| format!("`{}` (line {})", links[l].name, links[l].pos.line)).collect();
        let second = &links[roots[1]];
        ctx.error(
            second.pos,
            format!("{} root links: {}; a URDF has one", roots.len(), names.join(", ")),
            Some(format!("connect `{}` to the tree with a joint whose child it is, or remove it", second.name)),
        );
        return None;
    }
    roots.first().copied()
}
