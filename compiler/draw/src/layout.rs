//! Scale to fit: the projected points of the drawing into the plot area, one scale for both
//! screen axes (the projection is orthographic, so lengths keep their ratios).

use crate::pose::Vec3;
use crate::svg::Px;
use crate::view::View;

/// The drawing's size in pixels: the plot, then the legend below it.
pub const WIDTH: f64 = 800.0;
pub const PLOT_HEIGHT: f64 = 560.0;
pub const LEGEND_HEIGHT: f64 = 124.0;
/// The free border around the fitted points (labels and symbols are drawn in it).
pub const MARGIN: f64 = 40.0;

/// From frame 0 to the drawing: px = origin.0 + scale·u, py = origin.1 − scale·v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Canvas {
    pub view: View,
    /// Pixels per metre (or per unit of the description's lengths).
    pub scale: f64,
    /// Where the origin of frame 0 is drawn.
    pub origin: Px,
}

impl Canvas {
    /// The canvas on which `points` fill the plot area, centred.
    pub fn fit(view: View, points: &[Vec3]) -> Canvas {
        let uv: Vec<(f64, f64)> = points.iter().map(|&p| view.project(p)).collect();
        let (mut u0, mut u1, mut v0, mut v1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(u, v) in &uv {
            (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
        }
        if uv.is_empty() {
            (u0, u1, v0, v1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (w, h) = (WIDTH - 2.0 * MARGIN, PLOT_HEIGHT - 2.0 * MARGIN);
        let (du, dv) = (u1 - u0, v1 - v0);
        let scale = match (du > 1e-12, dv > 1e-12) {
            (true, true) => (w / du).min(h / dv),
            (true, false) => w / du,
            (false, true) => h / dv,
            (false, false) => 1.0,
        };
        let origin = (MARGIN + (w - scale * du) / 2.0 - scale * u0, MARGIN + (h - scale * dv) / 2.0 + scale * v1);
        Canvas { view, scale, origin }
    }

    /// Where a point of frame 0 is drawn.
    pub fn px(&self, p: Vec3) -> Px {
        let (u, v) = self.view.project(p);
        (self.origin.0 + self.scale * u, self.origin.1 - self.scale * v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_points_stay_inside_the_margins_and_fill_one_direction() {
        let points = [[0.0, 0.0, 0.0], [0.3, -0.2, 1.1], [-0.5, 0.4, 0.2]];
        for view in View::ALL {
            let c = Canvas::fit(view, &points);
            let px: Vec<Px> = points.iter().map(|&p| c.px(p)).collect();
            let inside = |(x, y): Px| {
                (MARGIN - 1e-9..=WIDTH - MARGIN + 1e-9).contains(&x)
                    && (MARGIN - 1e-9..=PLOT_HEIGHT - MARGIN + 1e-9).contains(&y)
            };
            assert!(px.iter().all(|&p| inside(p)), "{view:?}: {px:?}");
            let span = |k: usize| {
                let xs = px.iter().map(|p| if k == 0 { p.0 } else { p.1 });
                xs.clone().fold(f64::NEG_INFINITY, f64::max) - xs.fold(f64::INFINITY, f64::min)
            };
            let filled = (span(0) - (WIDTH - 2.0 * MARGIN)).abs() < 1e-9
                || (span(1) - (PLOT_HEIGHT - 2.0 * MARGIN)).abs() < 1e-9;
            assert!(filled, "{view:?}");
        }
    }

    #[test]
    fn a_single_point_is_drawn_in_the_middle() {
        let c = Canvas::fit(View::Iso, &[[1.0, 2.0, 3.0]]);
        let (x, y) = c.px([1.0, 2.0, 3.0]);
        assert!((x - WIDTH / 2.0).abs() < 1e-9 && (y - PLOT_HEIGHT / 2.0).abs() < 1e-9);
    }
}
