//! Which light is under the mouse: the nearest light polygon the pixel's camera ray crosses.

use crate::light_edit::{centroid, plane_axes};
use glam::DVec3;
use polylight_render::Light;

/// Distance along the unit ray `origin + t dir` (t > 0) to where it crosses `light`'s
/// polygon, if it does (either side).
#[must_use]
pub fn ray_light(origin: DVec3, dir: DVec3, light: &Light) -> Option<f64> {
    let n = light.normal();
    let c = centroid(light);
    let denom = dir.dot(n);
    if denom.abs() < 1e-12 {
        return None;
    }
    let t = (c - origin).dot(n) / denom;
    if !(t > 0.0 && t.is_finite()) {
        return None;
    }
    let p = origin + dir * t;
    let (u, v) = plane_axes(light);
    let to2 = |q: DVec3| ((q - c).dot(u), (q - c).dot(v));
    let (px, py) = to2(p);
    // Even-odd crossing test (Shimrat, "Algorithm 112: Position of point relative to
    // polygon", CACM 1962), exact for the simple polygons lights are.
    let mut inside = false;
    let points: Vec<_> = light.vertices.iter().map(|q| to2(*q)).collect();
    for (i, &(ax, ay)) in points.iter().enumerate() {
        let (bx, by) = points[(i + 1) % points.len()];
        if (ay > py) != (by > py) && px < ax + (py - ay) * (bx - ax) / (by - ay) {
            inside = !inside;
        }
    }
    inside.then_some(t)
}

/// The index of the nearest light crossed by the ray, if any.
#[must_use]
pub fn pick_light(origin: DVec3, dir: DVec3, lights: &[Light]) -> Option<usize> {
    lights
        .iter()
        .enumerate()
        .filter_map(|(i, l)| ray_light(origin, dir, l).map(|t| (i, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}
