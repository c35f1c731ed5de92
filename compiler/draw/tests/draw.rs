//! The drawings against independent computations: for every robot of `std/robots` and
//! `examples`, in every view, at a random configuration, the SVG parses (roxmltree), renders
//! (resvg) with ink at every frame origin, and every frame origin it draws is where the plain
//! numeric reference (`robotc_reference`, and an independent (1.3) for cut and closure frames)
//! puts 0Tj, under the view's projection (restated here) and the scale the SVG states, to
//! 1e-6 px. Closed loops are drawn closed (the cut and closure origins coincide) or, when asked
//! to stay open, with their gap.

#[allow(dead_code)]
#[path = "../../test-support/robots.rs"]
mod robots;

use std::collections::HashMap;

use nalgebra::{Matrix4, Vector3};
use robotc_draw::{DrawError, Options, View, draw};
use robotc_ir::{Frame, FrameRole, Robot, Sigma};
use robotc_models::loops;
use robots::{Rng, all_robots, robot};

/// What a test reads back from a drawing.
struct Read {
    view: String,
    scale: f64,
    origin: (f64, f64),
    /// frame number → (cx, cy)
    origins: HashMap<usize, (f64, f64)>,
    /// joint variable → its value in the drawing
    q: HashMap<String, f64>,
    /// the elements of `<g class="loops">`
    loop_marks: Vec<String>,
    size: (u32, u32),
}

fn read(svg: &str) -> Read {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("the SVG does not parse: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let num = |n: roxmltree::Node, a: &str| -> f64 {
        n.attribute(a).unwrap_or_else(|| panic!("no {a}")).parse().unwrap_or_else(|e| panic!("{a}: {e}"))
    };
    let mut origins = HashMap::new();
    let mut q = HashMap::new();
    for n in doc.descendants().filter(|n| n.attribute("class") == Some("origin")) {
        let j: usize = n.attribute("data-frame").unwrap().parse().unwrap();
        assert!(origins.insert(j, (num(n, "cx"), num(n, "cy"))).is_none(), "frame {j} drawn twice");
        if let Some(var) = n.attribute("data-var") {
            q.insert(var.to_string(), num(n, "data-q"));
        }
    }
    let loops = doc.descendants().find(|n| n.attribute("class") == Some("loops")).expect("a loops group");
    let loop_marks = loops.children().filter(|c| c.is_element()).map(|c| c.tag_name().name().to_string()).collect();
    Read {
        view: root.attribute("data-view").unwrap().to_string(),
        scale: num(root, "data-scale"),
        origin: (num(root, "data-origin-x"), num(root, "data-origin-y")),
        origins,
        q,
        loop_marks,
        size: (num(root, "width") as u32, num(root, "height") as u32),
    }
}

/// The views' projections as docs/draw.md states them: (u, v), u to the right, v up.
fn project(view: &str, p: Vector3<f64>) -> (f64, f64) {
    let (x, y, z) = (p.x, p.y, p.z);
    match view {
        "iso" => ((y - x) / 2f64.sqrt(), (2.0 * z - x - y) / 6f64.sqrt()),
        "front" => (x, z),
        "side" => (y, z),
        "top" => (x, y),
        other => panic!("unknown view {other}"),
    }
}

/// Values for the geometric symbols that have none in the spec (deterministic, 0.2 … 0.6).
fn geometric_values(robot: &Robot) -> HashMap<String, f64> {
    let declared = robotc_ir::param_values(&robot.params);
    let joints: Vec<&str> = robot.frames.iter().filter_map(|f| f.joint.as_ref().map(|v| v.q.as_str())).collect();
    let mut out = HashMap::new();
    for s in robot.frames.iter().flat_map(|f| f.params()).flat_map(|e| e.symbols()) {
        if !declared.contains_key(s) && !joints.contains(&s) && !out.contains_key(s) {
            out.insert(s.to_string(), 0.2 + 0.1 * (out.len() % 5) as f64);
        }
    }
    out
}

/// Random values of the active joints; those of closed loops from a random closed
/// configuration (robotc_models' loop solver), so that the loops can close.
fn random_q(robot: &Robot, values: &HashMap<String, f64>, rng: &mut Rng) -> HashMap<String, f64> {
    let mut out = HashMap::new();
    for f in robot.frames.iter().filter(|f| f.role == FrameRole::Tree && f.mu) {
        if let Some(v) = &f.joint {
            let a = if f.sigma == Sigma::Prismatic { 0.5 } else { std::f64::consts::PI };
            out.insert(v.q.clone(), rng.range(-a, a));
        }
    }
    if !robot.loops.is_empty() {
        let sys = loops::LoopSystem::new(robot, values);
        let x = sys.random_closed(&mut loops::Rng::new(rng.0)).expect("a closed configuration");
        for (var, x) in sys.vars.iter().zip(x) {
            if var.kind == loops::VarKind::Active {
                out.insert(var.name.clone(), x);
            }
        }
    }
    out
}

/// (1.3) as a product of elementary matrices, in f64, for a frame the reference does not
/// know (cut and closure frames).
fn elementary(f: &Frame, lookup: &dyn Fn(&str) -> Option<f64>) -> Matrix4<f64> {
    let [gamma, b, alpha, d, theta, r] = f.params().map(|e| e.eval(lookup).expect("a value"));
    let rot_z = |t: f64| Matrix4::new_rotation(Vector3::z() * t);
    let rot_x = |t: f64| Matrix4::new_rotation(Vector3::x() * t);
    let trans = |x: f64, y: f64, z: f64| Matrix4::new_translation(&Vector3::new(x, y, z));
    rot_z(gamma) * trans(0., 0., b) * rot_x(alpha) * trans(d, 0., 0.) * rot_z(theta) * trans(0., 0., r)
}

/// 0Tj of every frame at the drawing's configuration, independently of robotc_models.
fn reference_poses(robot: &Robot, values: &HashMap<String, f64>, q: &HashMap<String, f64>) -> Vec<Matrix4<f64>> {
    let declared = robotc_ir::param_values(&robot.params);
    // the dynamic parameters do not move a frame: any value will do for those without one
    let lookup = |s: &str| values.get(s).copied().or(if declared.contains_key(s) { None } else { Some(1.0) });
    let model = robotc_reference::Model::from_robot(robot, &lookup).expect("the reference model");
    let qv: Vec<f64> = model.joint_names().iter().map(|n| q[n]).collect();
    let mut poses = vec![Matrix4::identity()];
    for f in &robot.frames {
        let t = match f.role {
            FrameRole::Tree => model.transform(&qv, f.j),
            _ => {
                let all = |s: &str| q.get(s).copied().or_else(|| values.get(s).copied()).or(declared.get(s).copied());
                poses[f.ant] * elementary(f, &all)
            }
        };
        poses.push(t);
    }
    poses
}

/// Draws `robot` in `view` and checks every origin against the reference; returns what it read.
fn check(robot: &Robot, values: &HashMap<String, f64>, view: View, close_loops: bool) -> (Read, String) {
    let drawing = draw(robot, values, &Options { view, close_loops }).unwrap_or_else(|e| panic!("{}: {e}", robot.name));
    assert!(drawing.warnings.is_empty(), "{}: {:?}", robot.name, drawing.warnings);
    let read = read(&drawing.svg);
    assert_eq!(read.view, view.name());
    assert_eq!(read.origins.len(), robot.frames.len() + 1, "{}: one origin a frame", robot.name);
    assert_eq!(read.q.len(), drawing.configuration.len());
    for (name, value) in &drawing.configuration {
        assert!(
            (read.q[name] - value).abs() <= 1e-12,
            "{}: data-q of {name}: {} for {value}",
            robot.name,
            read.q[name]
        );
    }
    let poses = reference_poses(robot, values, &read.q);
    for (j, t) in poses.iter().enumerate() {
        let (u, v) = project(view.name(), Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]));
        let want = (read.origin.0 + read.scale * u, read.origin.1 - read.scale * v);
        let got = read.origins[&j];
        let err = (got.0 - want.0).abs().max((got.1 - want.1).abs());
        assert!(err < 1e-6, "{} {}: frame {j} drawn at {got:?}, 0Tj gives {want:?}", robot.name, view.name());
        // the drawing is scaled to fit: every origin is on the plot
        assert!(got.0 >= 0.0 && got.0 <= read.size.0 as f64 && got.1 >= 0.0, "{}: frame {j} off the plot", robot.name);
    }
    (read, drawing.svg)
}

/// The rendered drawing: resvg's pixmap.
fn render(svg: &str, size: (u32, u32)) -> resvg::tiny_skia::Pixmap {
    let tree = resvg::usvg::Tree::from_str(svg, &resvg::usvg::Options::default(), &Default::default())
        .unwrap_or_else(|e| panic!("resvg cannot read the drawing: {e}"));
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.0, size.1).expect("a pixmap");
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
}

/// The values to draw a robot with: its symbolic geometric parameters and random joints.
fn values_for(robot: &Robot, rng: &mut Rng) -> HashMap<String, f64> {
    let mut values = geometric_values(robot);
    values.extend(random_q(robot, &values, rng));
    values
}

#[test]
fn every_robot_in_every_view_is_drawn_where_its_frames_are() {
    let mut rng = Rng(0xD1A6);
    let robots = all_robots();
    assert!(robots.iter().any(|(_, r)| !r.loops.is_empty()), "closed robots are among them");
    for (file, robot) in &robots {
        let values = values_for(robot, &mut rng);
        for view in View::ALL {
            let (read, _) = check(robot, &values, view, true);
            let named = read.loop_marks.iter().filter(|m| *m == "text").count();
            assert_eq!(named, robot.loops.len(), "{file}: every loop named");
            // a closed robot is drawn closed: the cut frame k on the closure frame k+B
            for lp in &robot.loops {
                let (a, b) = (read.origins[&lp.cut], read.origins[&lp.closure]);
                assert!((a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6, "{file}: loop {} open", lp.name);
            }
        }
    }
}

#[test]
fn every_drawing_renders_with_ink_at_every_frame_origin() {
    let mut rng = Rng(0x5EED);
    for (file, robot) in all_robots() {
        let values = values_for(&robot, &mut rng);
        for view in View::ALL {
            let (read, svg) = check(&robot, &values, view, true);
            let pixmap = render(&svg, read.size);
            let ink = |(x, y): (f64, f64)| {
                let p = pixmap.pixel(x.round() as u32, y.round() as u32).expect("on the pixmap");
                u32::from(p.red()) + u32::from(p.green()) + u32::from(p.blue()) < 3 * 128 && p.alpha() > 200
            };
            for (j, &at) in &read.origins {
                assert!(ink(at), "{file} {}: no ink at the origin of frame {j} {at:?}", view.name());
            }
            let drawn = pixmap.pixels().iter().filter(|p| p.red() < 200 || p.green() < 200 || p.blue() < 200).count();
            assert!(drawn > 2000, "{file} {}: {drawn} pixels drawn", view.name());
        }
    }
}

#[test]
fn loops_drawn_open_show_the_gap_between_cut_and_closure() {
    let sr400 = robot("std/robots/sr400.symo");
    let values = geometric_values(&sr400);
    // q = 0: θ3 = π/2 − θ2 + θ7 is not 0, so the parallelogram is open
    let (read, _) = check(&sr400, &values, View::Iso, false);
    let lp = &sr400.loops[0];
    let (a, b) = (read.origins[&lp.cut], read.origins[&lp.closure]);
    assert!((a.0 - b.0).hypot(a.1 - b.1) > 10.0, "the cut and closure origins are apart: {a:?} {b:?}");
    assert_eq!(read.loop_marks, ["polyline", "text"], "a dashed line joins them, and the loop is named");
    assert!(read.q.values().all(|&v| v == 0.0));
    // closed (away from the flat parallelogram of t2 = t7): the passive joints solved, the ring
    let mut values = values;
    values.extend([("t2".to_string(), 0.3), ("t7".to_string(), -0.5)]);
    let (read, _) = check(&sr400, &values, View::Iso, true);
    assert_eq!(read.loop_marks, ["circle", "text"]);
    let t3 = std::f64::consts::FRAC_PI_2 - 0.3 - 0.5;
    assert!((read.q["t3"] - t3).abs() < 1e-9, "θ3 = π/2 − θ2 + θ7 (Appendix 3): {:?}", read.q);
}

#[test]
fn a_robot_with_symbolic_lengths_needs_their_values() {
    let sr400 = robot("std/robots/sr400.symo");
    let err = draw(&sr400, &HashMap::new(), &Options::default()).unwrap_err();
    assert_eq!(err, DrawError::MissingValues(["d2", "d3", "d4", "RL4", "d8"].map(String::from).to_vec()));
    assert!(err.hint().unwrap().contains("--values"));
    let mut some = geometric_values(&sr400);
    some.remove("d8");
    assert_eq!(draw(&sr400, &some, &Options::default()).unwrap_err(), DrawError::MissingValues(vec!["d8".into()]));
}
