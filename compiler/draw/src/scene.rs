//! What is drawn, in the order it is drawn (later on top): the links along the path (1.3) of
//! each frame, the loop closures, the x and z axes of every frame, the joint symbols, the frame
//! origins (with their data attributes), the names of tool frames, the legend.

use robotc_ir::{FrameRole, Robot, Sigma};

use crate::layout::{Canvas, LEGEND_HEIGHT, PLOT_HEIGHT, WIDTH};
use crate::legend;
use crate::pose::{Poses, Vec3};
use crate::svg::{Px, Stroke, Svg, decimal};
use crate::view::View;

pub const INK: &str = "#1f2937";
pub const X_COLOR: &str = "#dc2626";
pub const Z_COLOR: &str = "#2563eb";
pub const LOOP_COLOR: &str = "#c026d3";
pub const LINK: Stroke = Stroke::solid("#4b5563", 3.5);
pub const FIXED_LINK: Stroke = Stroke::solid("#6b7280", 1.5);
pub const LOOP_LINK: Stroke = Stroke::solid(LOOP_COLOR, 3.5);
pub const PASSIVE_DASH: &str = "4 3";
/// The axes of a fixed frame are this fraction of a joint frame's.
pub const FIXED_AXIS: f64 = 0.6;
/// An axis whose drawing is shorter than this (pixels) points at or away from the viewer.
const END_ON: f64 = 3.0;

/// What a frame is, for the drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Base,
    Revolute {
        passive: bool,
    },
    Prismatic {
        passive: bool,
    },
    /// A fixed frame of the tree: a `frame` (tool) or a `joint … fixed`.
    Fixed,
    /// The cut joint of a loop (always passive).
    Cut {
        prismatic: bool,
    },
    /// The closure frame of a loop.
    Closure,
}

pub fn kind(robot: &Robot, j: usize) -> Kind {
    let Some(f) = robot.frame(j) else { return Kind::Base };
    let passive = !f.mu;
    match (f.role, f.sigma) {
        (FrameRole::Closure { .. }, _) => Kind::Closure,
        (FrameRole::Cut { .. }, s) => Kind::Cut { prismatic: s == Sigma::Prismatic },
        (_, Sigma::Fixed) => Kind::Fixed,
        (_, Sigma::Revolute) => Kind::Revolute { passive },
        (_, Sigma::Prismatic) => Kind::Prismatic { passive },
    }
}

/// The length of a joint frame's axes: 15 % of the largest extent of the robot in frame 0, or
/// 0.1 when every origin is at one point.
pub fn axis_length(poses: &Poses) -> f64 {
    let points = poses.paths.iter().skip(1).flatten().chain(poses.frames.iter().map(|p| &p.origin));
    let mut extent = 0.0_f64;
    for k in 0..3 {
        let (lo, hi) = points.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[k]), b.max(p[k])));
        extent = extent.max(hi - lo);
    }
    if extent > 1e-9 { 0.15 * extent } else { 0.1 }
}

fn along(p: Vec3, d: Vec3, k: f64) -> Vec3 {
    [p[0] + k * d[0], p[1] + k * d[1], p[2] + k * d[2]]
}

/// The frame's axis length.
fn length_of(kind: Kind, axis: f64) -> f64 {
    match kind {
        Kind::Fixed | Kind::Closure => FIXED_AXIS * axis,
        _ => axis,
    }
}

/// Every point the drawing must show, for [`Canvas::fit`].
fn extent_points(robot: &Robot, poses: &Poses, axis: f64) -> Vec<Vec3> {
    let mut points: Vec<Vec3> = poses.paths.iter().skip(1).flatten().copied().collect();
    for (j, p) in poses.frames.iter().enumerate() {
        let l = length_of(kind(robot, j), axis);
        points.extend([p.origin, along(p.origin, p.x, l), along(p.origin, p.z, l)]);
    }
    points
}

/// The drawing as SVG text.
pub fn render(robot: &Robot, poses: &Poses, view: View, q: &[(String, f64)], notes: &[String]) -> String {
    let axis = axis_length(poses);
    let canvas = Canvas::fit(view, &extent_points(robot, poses, axis));
    let root = [
        ("data-robot", robot.name.clone()),
        ("data-view", view.name().to_string()),
        ("data-scale", decimal(canvas.scale, 9)),
        ("data-origin-x", decimal(canvas.origin.0, 9)),
        ("data-origin-y", decimal(canvas.origin.1, 9)),
    ];
    let mut svg = Svg::new(WIDTH, PLOT_HEIGHT + LEGEND_HEIGHT, &root);
    svg.title(&format!("{}: {} view", robot.name, view.name()));
    svg.rect((0.0, 0.0), (WIDTH, PLOT_HEIGHT + LEGEND_HEIGHT), "#ffffff", None);
    let scene = Scene { robot, poses, canvas, axis };
    scene.links(&mut svg);
    scene.loops(&mut svg);
    scene.axes(&mut svg);
    scene.joints(&mut svg);
    scene.origins(&mut svg, q);
    scene.names(&mut svg);
    legend::draw(&mut svg, robot, view, q, notes);
    svg.finish()
}

/// The label of an axis.
#[derive(Clone, Debug, PartialEq)]
struct Label {
    at: Px,
    text: String,
    color: &'static str,
    anchor: &'static str,
}

/// The labels with those of one colour within 4 px of an earlier one joined to it (`z0, z1`).
fn merge(labels: Vec<Label>) -> Vec<Label> {
    let mut out: Vec<Label> = Vec::new();
    for l in labels {
        let near = |o: &&mut Label| o.color == l.color && (o.at.0 - l.at.0).hypot(o.at.1 - l.at.1) < 4.0;
        match out.iter_mut().find(near) {
            Some(o) => o.text = format!("{}, {}", o.text, l.text),
            None => out.push(l),
        }
    }
    out
}

struct Scene<'a> {
    robot: &'a Robot,
    poses: &'a Poses,
    canvas: Canvas,
    axis: f64,
}

impl Scene<'_> {
    fn px(&self, p: Vec3) -> Px {
        self.canvas.px(p)
    }

    /// Each frame's path (1.3) from its antecedent: the link's segments along z_a(j), the
    /// common normal u_j and z_j (segments of zero length vanish).
    fn links(&self, svg: &mut Svg) {
        svg.group("links");
        for j in 1..self.poses.frames.len() {
            let stroke = match kind(self.robot, j) {
                Kind::Cut { .. } | Kind::Closure => LOOP_LINK,
                Kind::Fixed => FIXED_LINK,
                _ => LINK,
            };
            let points: Vec<Px> = self.poses.paths[j].iter().map(|&p| self.px(p)).collect();
            svg.polyline(&points, stroke);
        }
        svg.end();
    }

    /// Each loop: its cut frame k and closure frame k+B joined by a dashed line (a ring when
    /// they coincide, the loop closed), labelled with the loop's name and the two frames.
    fn loops(&self, svg: &mut Svg) {
        svg.group("loops");
        for lp in &self.robot.loops {
            let (a, b) = (self.px(self.poses.frames[lp.cut].origin), self.px(self.poses.frames[lp.closure].origin));
            let gap = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
            if gap < 1.0 {
                svg.circle(a, 11.0, "none", Some(Stroke::solid(LOOP_COLOR, 2.0)));
            } else {
                svg.line(a, b, Stroke::solid(LOOP_COLOR, 2.0).dashed("6 3"));
            }
            let label = format!("loop {}: {} / {}", lp.name, lp.cut, lp.closure);
            svg.text((a.0 + 14.0, a.1 + 16.0), &label, 11.0, LOOP_COLOR, "start");
        }
        svg.end();
    }

    /// The x and z axes of every frame, labelled `x<j>`, `z<j>`; the z axis of a joint is its
    /// joint axis (dashed for a passive joint). Labels that fall on one spot are written once,
    /// as the guide writes `z0, z1`.
    fn axes(&self, svg: &mut Svg) {
        svg.group("axes");
        let mut labels: Vec<Label> = Vec::new();
        for (j, pose) in self.poses.frames.iter().enumerate() {
            let kind = kind(self.robot, j);
            let l = length_of(kind, self.axis);
            let width = if l < self.axis { 1.2 } else { 1.8 };
            let dash =
                matches!(kind, Kind::Revolute { passive: true } | Kind::Prismatic { passive: true } | Kind::Cut { .. });
            let z = Stroke { dash: dash.then_some(PASSIVE_DASH), ..Stroke::solid(Z_COLOR, width) };
            let hollow = matches!(kind, Kind::Prismatic { .. } | Kind::Cut { prismatic: true });
            let mut x = self.axis_arrow(svg, (pose.origin, pose.x, l), Stroke::solid(X_COLOR, width), false);
            x.text = format!("x{j}");
            let mut z = self.axis_arrow(svg, (pose.origin, pose.z, l), z, hollow);
            z.text = format!("z{j}");
            labels.extend([x, z]);
        }
        for label in merge(labels) {
            svg.text(label.at, &label.text, 11.0, label.color, label.anchor);
        }
        svg.end();
    }

    /// An arrow from `o` along `dir` of length `l`, and where its label goes (beyond the tip);
    /// an axis seen end on is ⊙ (towards the viewer) or ⊗ (away). `hollow`: an open head
    /// (prismatic joints).
    fn axis_arrow(&self, svg: &mut Svg, (o, dir, l): (Vec3, Vec3, f64), s: Stroke, hollow: bool) -> Label {
        let (a, b) = (self.px(o), self.px(along(o, dir, l)));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let n = (dx * dx + dy * dy).sqrt();
        if n < END_ON {
            let r = 10.0;
            svg.circle(a, r, "none", Some(s));
            if self.canvas.view.depth(dir) > 0.0 {
                svg.circle(a, 1.5, s.color, None);
            } else {
                let k = r * std::f64::consts::FRAC_1_SQRT_2;
                svg.line((a.0 - k, a.1 - k), (a.0 + k, a.1 + k), Stroke::solid(s.color, 1.0));
                svg.line((a.0 - k, a.1 + k), (a.0 + k, a.1 - k), Stroke::solid(s.color, 1.0));
            }
            return Label { at: (a.0 + 12.0, a.1 - 12.0), text: String::new(), color: s.color, anchor: "start" };
        }
        let (ux, uy) = (dx / n, dy / n);
        let head = 8.0_f64.min(0.5 * n);
        let base = (b.0 - head * ux, b.1 - head * uy);
        svg.line(a, base, s);
        let w = 0.45 * head;
        let corners = [b, (base.0 - w * uy, base.1 + w * ux), (base.0 + w * uy, base.1 - w * ux)];
        if hollow {
            svg.polygon(&corners, "#ffffff", Some(Stroke::solid(s.color, 1.2)));
        } else {
            svg.polygon(&corners, s.color, None);
        }
        // beyond the tip and a little to its left, off the line the axis may lie on
        let at = (b.0 + 10.0 * ux + 7.0 * uy, b.1 + 10.0 * uy - 7.0 * ux);
        Label { at, text: String::new(), color: s.color, anchor: "middle" }
    }

    /// The joint symbols at the origins: a circle for a revolute joint, a square for a
    /// prismatic one, dashed when passive, in the loop colour for a cut joint; frame 0 stands
    /// on a pedestal.
    fn joints(&self, svg: &mut Svg) {
        svg.group("joints");
        for (j, pose) in self.poses.frames.iter().enumerate() {
            let at = self.px(pose.origin);
            let symbol = |svg: &mut Svg, prismatic: bool, s: Stroke| {
                if prismatic {
                    svg.rect((at.0 - 6.0, at.1 - 6.0), (12.0, 12.0), "#ffffff", Some(s));
                } else {
                    svg.circle(at, 6.5, "#ffffff", Some(s));
                }
            };
            let solid = Stroke::solid(INK, 2.0);
            match kind(self.robot, j) {
                Kind::Base => {
                    let (w, h) = (14.0, 18.0);
                    svg.polygon(&[at, (at.0 - w, at.1 + h), (at.0 + w, at.1 + h)], "#9ca3af", Some(solid));
                }
                Kind::Revolute { passive } => {
                    symbol(svg, false, if passive { solid.dashed(PASSIVE_DASH) } else { solid })
                }
                Kind::Prismatic { passive } => {
                    symbol(svg, true, if passive { solid.dashed(PASSIVE_DASH) } else { solid })
                }
                Kind::Cut { prismatic } => symbol(svg, prismatic, Stroke::solid(LOOP_COLOR, 2.0).dashed(PASSIVE_DASH)),
                Kind::Fixed | Kind::Closure => {}
            }
        }
        svg.end();
    }

    /// Every frame's origin, with what a reader needs: `data-frame` (the number), `data-name`,
    /// and for a joint `data-var` and `data-q` (its value in the drawing).
    fn origins(&self, svg: &mut Svg, q: &[(String, f64)]) {
        svg.group("origins");
        for (j, pose) in self.poses.frames.iter().enumerate() {
            let mut data = vec![("class", "origin".to_string()), ("data-frame", j.to_string())];
            match self.robot.frame(j) {
                None => data.push(("data-name", "base".to_string())),
                Some(f) => {
                    data.push(("data-name", f.name.clone()));
                    if let Some((name, value)) = f.joint.as_ref().and_then(|v| q.iter().find(|(n, _)| *n == v.q)) {
                        data.push(("data-var", name.clone()));
                        data.push(("data-q", decimal(*value, 12)));
                    }
                }
            }
            let r = if matches!(kind(self.robot, j), Kind::Fixed | Kind::Closure) { 2.0 } else { 2.5 };
            svg.exact_circle(self.px(pose.origin), r, INK, &data);
        }
        svg.end();
    }

    /// The names of the fixed frames of the tree (tools, flanges), beside their origins.
    fn names(&self, svg: &mut Svg) {
        svg.group("names");
        for (j, pose) in self.poses.frames.iter().enumerate() {
            if kind(self.robot, j) == Kind::Fixed {
                let at = self.px(pose.origin);
                let name = &self.robot.frames[j - 1].name;
                svg.text((at.0 - 8.0, at.1 + 12.0), name, 11.0, INK, "end");
            }
        }
        svg.end();
    }
}
