//! The fixed oblique view of the storyboard: an orthographic projection of the world (z up) seen
//! from the corner `(+x, -y, +z)`, fitted into a panel. Screen coordinates are SVG pixels (y down).

use nalgebra::Vector3;

/// Orthographic projection from a fixed direction, scaled and shifted into a panel.
#[derive(Debug, Clone)]
pub struct Projection {
    /// Unit vector from the scene toward the viewer (world).
    pub toward_viewer: Vector3<f64>,
    right: Vector3<f64>,
    up: Vector3<f64>,
    /// Pixels per metre.
    pub scale: f64,
    offset: (f64, f64),
}

impl Projection {
    /// The view from `(0.55, -0.75, 0.45)`, fitted so that every point of `points` (world, m) lies
    /// inside the box `(x, y, width, height)` (px), centred, the same scale on both axes.
    pub fn fit(points: &[Vector3<f64>], frame: (f64, f64, f64, f64)) -> Projection {
        let toward_viewer = Vector3::new(0.55, -0.75, 0.45).normalize();
        let right = Vector3::z().cross(&toward_viewer).normalize();
        let up = toward_viewer.cross(&right);
        let mut p = Projection {
            toward_viewer,
            right,
            up,
            scale: 1.0,
            offset: (0.0, 0.0),
        };
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for q in points {
            let (x, y) = p.raw(q);
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        if !lo.0.is_finite() {
            lo = (0.0, 0.0);
            hi = (1.0, 1.0);
        }
        let (x, y, w, h) = frame;
        let extent = ((hi.0 - lo.0).max(1e-12), (hi.1 - lo.1).max(1e-12));
        p.scale = (w / extent.0).min(h / extent.1);
        let centre = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
        p.offset = (
            x + w / 2.0 - centre.0 * p.scale,
            y + h / 2.0 - centre.1 * p.scale,
        );
        p
    }

    fn raw(&self, q: &Vector3<f64>) -> (f64, f64) {
        (q.dot(&self.right), -q.dot(&self.up))
    }

    /// A world point (m) on the panel (px).
    pub fn screen(&self, q: &Vector3<f64>) -> (f64, f64) {
        let (x, y) = self.raw(q);
        (
            x * self.scale + self.offset.0,
            y * self.scale + self.offset.1,
        )
    }

    /// Whether a surface with outward normal `n` (world) faces the viewer.
    pub fn faces_viewer(&self, n: &Vector3<f64>) -> bool {
        n.dot(&self.toward_viewer) > 1e-9
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_points_stay_inside_the_frame_and_up_is_up() {
        let pts = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(-1.0, 0.5, 0.0),
        ];
        let p = Projection::fit(&pts, (10.0, 20.0, 200.0, 100.0));
        for q in &pts {
            let (x, y) = p.screen(q);
            assert!((10.0 - 1e-9..=210.0 + 1e-9).contains(&x), "{x}");
            assert!((20.0 - 1e-9..=120.0 + 1e-9).contains(&y), "{y}");
        }
        // Higher points are drawn higher (smaller y).
        let (_, y0) = p.screen(&Vector3::zeros());
        let (_, y1) = p.screen(&Vector3::new(0.0, 0.0, 1.0));
        assert!(y1 < y0);
        assert!(p.faces_viewer(&Vector3::z()));
        assert!(!p.faces_viewer(&-Vector3::z()));
    }
}
