//! The views: orthographic projections of frame 0 onto the drawing plane, (u, v) with u to the
//! right and v up (the SVG's y is −v).

use crate::pose::Vec3;

/// A view of the robot, named by where the viewer stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// Isometric: the viewer on the diagonal (1, 1, 1) of frame 0, z0 up;
    /// u = (y − x)/√2, v = (2z − x − y)/√6.
    Iso,
    /// From the front, the viewer on −y0 looking along +y0: u = x, v = z.
    Front,
    /// From the side, the viewer on +x0 looking along −x0: u = y, v = z.
    Side,
    /// From above, the viewer on +z0 looking down: u = x, v = y.
    Top,
}

impl View {
    /// Every view, in the order the documentation lists them.
    pub const ALL: [View; 4] = [View::Iso, View::Front, View::Side, View::Top];

    /// The view's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            View::Iso => "iso",
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
        }
    }

    /// The view of a name of [`View::name`].
    pub fn from_name(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }

    /// The projection in words, for the legend.
    pub fn describe(self) -> &'static str {
        match self {
            View::Iso => "isometric view from (1, 1, 1), z0 up",
            View::Front => "front view from -y0: x0 right, z0 up",
            View::Side => "side view from +x0: y0 right, z0 up",
            View::Top => "top view from +z0: x0 right, y0 up",
        }
    }

    /// (u, v) of a point of frame 0.
    pub fn project(self, [x, y, z]: Vec3) -> (f64, f64) {
        match self {
            View::Iso => ((y - x) / 2f64.sqrt(), (2.0 * z - x - y) / 6f64.sqrt()),
            View::Front => (x, z),
            View::Side => (y, z),
            View::Top => (x, y),
        }
    }

    /// The component of a direction towards the viewer (positive: it points at the viewer).
    pub fn depth(self, [x, y, z]: Vec3) -> f64 {
        match self {
            View::Iso => (x + y + z) / 3f64.sqrt(),
            View::Front => -y,
            View::Side => x,
            View::Top => z,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each projection is orthographic: the screen axes and the direction to the viewer are
    /// an orthonormal, right-handed basis (u × v = towards the viewer).
    #[test]
    fn projections_are_orthonormal_and_right_handed() {
        for view in View::ALL {
            let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let u: Vec<f64> = e.iter().map(|&p| view.project(p).0).collect();
            let v: Vec<f64> = e.iter().map(|&p| view.project(p).1).collect();
            let w: Vec<f64> = e.iter().map(|&p| view.depth(p)).collect();
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            for (a, b, want) in [(&u, &u, 1.0), (&v, &v, 1.0), (&w, &w, 1.0), (&u, &v, 0.0), (&u, &w, 0.0)] {
                assert!((dot(a, b) - want).abs() < 1e-15, "{view:?}");
            }
            let cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
            assert!((dot(&cross, &w) - 1.0).abs() < 1e-15, "{view:?}");
            assert_eq!(View::from_name(view.name()), Some(view));
        }
    }
}
