mod common;
use common::robots_of;
use robotc_models::inverse_geometric::{Request, Elements, paul, problem};

#[test]
fn debug() {
    for (file, name, link, known, sat) in [
        ("std/robots/rx90.symo", "RX90", None, vec![], None),
        ("std/robots/puma560.symo", "PUMA560", None, vec![], None),
        ("std/robots/stanford.symo", "Stanford", None, vec![], None),
        ("std/robots/ur5.symo", "UR5", None, vec![], None),
        ("std/robots/kuka_iiwa7.symo", "IIWA7", None, vec!["t3".to_string()], None),
        ("tests/fixtures/igm/robots.symo", "Planar2R", None, vec![], Some("P")),
        ("tests/fixtures/igm/robots.symo", "Planar3R", None, vec![], Some("s,P")),
        ("std/robots/akr3000.symo", "AKR3000", None, vec![], None),
    ] {
        let rs = robots_of(&common::workspace().join(file));
        let r = rs.into_iter().find(|r| r.name == name).unwrap();
        let req = Request { terminal: link, known, satisfy: sat.map(|s| Elements::parse(s).unwrap()) };
        let p = problem(&r, &req).unwrap();
        let t = std::time::Instant::now();
        let m = paul::paul(&p).unwrap();
        let steps: Vec<String> = m.steps.iter().map(|s| format!("{}:{:?}:{}", s.solves.iter().map(|&k| m.unknowns[k].name.clone()).collect::<Vec<_>>().join("+"), s.equation, s.source)).collect();
        eprintln!("{name} {:?} {}", t.elapsed(), steps.join(" | "));
    }
}
