//! The reader on the four real URDFs of `tests/fixtures/urdf/real/` (example-robot-data 6.0.0):
//! no error, and the elements read as the files write them.

// The files write π/2 and 2π to 11 digits; the reader must keep exactly what they write.
#![allow(clippy::approx_constant)]

use std::path::PathBuf;

use robotc_urdf::model::{Geometry, JointKind, Urdf};

fn real(name: &str) -> Urdf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf/real").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    match robotc_urdf::read(&text) {
        Ok(urdf) => urdf,
        Err(errors) => panic!("{name}: {errors:#?}"),
    }
}

fn joint<'u>(urdf: &'u Urdf, name: &str) -> &'u robotc_urdf::model::UrdfJoint {
    urdf.joints.iter().find(|j| j.name == name).unwrap_or_else(|| panic!("no joint {name}"))
}

fn link<'u>(urdf: &'u Urdf, name: &str) -> &'u robotc_urdf::model::UrdfLink {
    urdf.links.iter().find(|l| l.name == name).unwrap_or_else(|| panic!("no link {name}"))
}

#[test]
fn ur5() {
    let urdf = real("ur5_robot.urdf");
    assert_eq!(urdf.name, "ur5");
    assert_eq!(urdf.links[urdf.root].name, "world");
    assert_eq!((urdf.links.len(), urdf.joints.len()), (11, 10));
    let lift = joint(&urdf, "shoulder_lift_joint");
    assert_eq!(lift.kind, JointKind::Revolute);
    assert_eq!(urdf.links[lift.parent].name, "shoulder_link");
    assert_eq!(urdf.links[lift.child].name, "upper_arm_link");
    assert_eq!(lift.origin.xyz, [0.0, 0.13585, 0.0]);
    assert_eq!(lift.origin.rpy, [0.0, 1.57079632679, 0.0]);
    assert_eq!(lift.axis, [0.0, 1.0, 0.0]);
    let limit = lift.limit.expect("limit");
    assert_eq!((limit.lower, limit.upper), (Some(-6.28318530718), Some(6.28318530718)));
    assert_eq!((limit.effort, limit.velocity), (Some(150.0), Some(3.15)));
    assert_eq!(lift.pos.line, 83);
    let upper_arm = link(&urdf, "upper_arm_link").inertial.expect("inertial");
    assert_eq!(upper_arm.mass, 8.393);
    assert_eq!(upper_arm.origin.xyz, [0.0, 0.0, 0.28]);
    assert_eq!(upper_arm.inertia, [0.22689067591, 0.0, 0.0, 0.22689067591, 0.0, 0.0151074]);
    // A fixed joint's axis is not read (urdfdom ignores it): the default.
    assert_eq!(joint(&urdf, "ee_fixed_joint").axis, [1.0, 0.0, 0.0]);
    let ee = link(&urdf, "ee_link");
    assert_eq!(ee.collisions[0].geometry, Geometry::Box { size: [0.01, 0.01, 0.01] });
    assert_eq!(ee.collisions[0].origin.xyz, [-0.01, 0.0, 0.0]);
    assert!(link(&urdf, "world").inertial.is_none());
    let Geometry::Mesh { filename, scale } = &link(&urdf, "forearm_link").visuals[0].geometry else {
        panic!("forearm visual is not a mesh");
    };
    assert!(filename.ends_with("ur5/visual/forearm.dae"));
    assert_eq!(*scale, [1.0; 3]);
}

#[test]
fn panda() {
    let urdf = real("panda.urdf");
    let finger2 = joint(&urdf, "panda_finger_joint2");
    assert_eq!(finger2.kind, JointKind::Prismatic);
    let mimic = finger2.mimic.as_ref().expect("mimic");
    assert_eq!((mimic.joint.as_str(), mimic.multiplier, mimic.offset), ("panda_finger_joint1", 1.0, 0.0));
    let dynamics = finger2.dynamics.expect("dynamics");
    assert_eq!((dynamics.damping, dynamics.friction), (0.3, 0.0));
    let j4 = joint(&urdf, "panda_joint4").limit.expect("limit");
    assert_eq!((j4.lower, j4.upper), (Some(-3.0718), Some(-0.0698)));
    assert_eq!(joint(&urdf, "panda_joint1").dynamics.expect("dynamics").damping, 0.003);
}

#[test]
fn two_dofs() {
    let urdf = real("TwoDofs.urdf");
    assert_eq!(urdf.links[urdf.root].name, "world");
    // `<axis xyz="0 0 0"/>` on its fixed joints is not an error: urdfdom does not read it.
    assert_eq!(joint(&urdf, "ground_fixed").kind, JointKind::Fixed);
    assert_eq!(joint(&urdf, "ground_fixed").origin.rpy, [0.0, 0.0, -1.57]);
    assert_eq!(link(&urdf, "ground").visuals.len(), 3);
}

#[test]
fn double_pendulum() {
    let urdf = real("double_pendulum_continuous.urdf");
    assert_eq!(urdf.name, "2dof_planar");
    assert!(urdf.joints.iter().all(|j| j.kind == JointKind::Continuous || j.kind == JointKind::Fixed));
    let base = link(&urdf, "base_link").inertial.expect("inertial");
    assert_eq!(base.inertia, [2.636E-05, -1.007E-16, -2.3835E-06, 1.8042E-05, -4.6617E-09, 1.8795E-05]);
    assert_eq!(base.origin.xyz, [0.0030299, 2.6279E-13, 0.02912]);
    for j in &urdf.joints {
        let norm = j.axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "{}: {:?}", j.name, j.axis);
    }
}
