//! Property tests of the shading math (proptest): what must hold for every light, view and
//! roughness, not only for the configurations the other tests pick.
//!
//! - invariance under a rotation about the normal (light and view together), and under a
//!   rotation of the whole configuration (light, view and normal, through `ShadingFrame`);
//! - invariance under a cyclic shift of the vertices; reversing them swaps the lit side;
//! - two-sided = one-sided + one-sided of the reversed polygon;
//! - additivity over a split polygon: diffuse and table-mode specular of the two halves sum to
//!   the whole's;
//! - linearity in f0;
//! - bounds: `0 <= diffuse <= 1`, `0 <= specular <= the lobe's albedo`.
//!
//! Lights are convex polygons of 3 to 8 vertices on an ellipse in a random plane, anywhere
//! around the shading point (above, below or across the horizon); views cover 0 to 89 degrees.
//! Each property runs `CASES` cases in the default suite; `POLYLIGHT_PROPTEST_CASES` raises it.

use glam::{DMat3, DQuat, DVec3};
use polylight::{LtcTable, Polygon, ShadingFrame, Sides, shade};
use proptest::prelude::*;

/// Cases per property in the default suite.
const CASES: u32 = 2000;

fn config() -> ProptestConfig {
    let cases = std::env::var("POLYLIGHT_PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(CASES);
    ProptestConfig { cases, ..ProptestConfig::default() }
}

/// A unit vector from two uniforms (uniform on the sphere).
fn unit(u: f64, v: f64) -> DVec3 {
    let z = 2.0 * u - 1.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f64::consts::TAU * v;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// A convex polygon: `n` vertices on an ellipse of semi-axes `(a, b)` centred `distance` along
/// `direction`, in the plane of normal `plane` (counter-clockwise seen from that normal's side).
#[derive(Clone, Debug)]
struct Light {
    vertices: Vec<DVec3>,
}

fn light() -> impl Strategy<Value = Light> {
    light_of(3..=8)
}

/// [`light`] with a number of vertices in `counts`.
fn light_of(counts: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Light> {
    (
        counts,
        (0.0..1.0f64, 0.0..1.0f64),
        (0.0..1.0f64, 0.0..1.0f64),
        0.3..5.0f64,
        0.05..2.0f64,
        0.05..2.0f64,
        0.0..1.0f64,
    )
        .prop_map(|(n, (du, dv), (pu, pv), distance, a, b, phase)| {
            let centre = unit(du, dv) * distance;
            let normal = unit(pu, pv);
            let t1 = normal.any_orthonormal_vector();
            let t2 = normal.cross(t1);
            let vertices = (0..n)
                .map(|k| {
                    let angle = std::f64::consts::TAU * (k as f64 + phase) / n as f64;
                    centre + t1 * (a * angle.cos()) + t2 * (b * angle.sin())
                })
                .collect();
            Light { vertices }
        })
}

/// A view from 0 to 89 degrees off the normal, in the xz-plane (the conventions' local view).
fn view() -> impl Strategy<Value = DVec3> {
    (0.0..89.0f64).prop_map(|deg| {
        let t = deg.to_radians();
        DVec3::new(t.sin(), 0.0, t.cos())
    })
}

/// GGX alpha over the table's range (perceptual roughness 0.05 to 1).
fn alpha() -> impl Strategy<Value = f64> {
    (0.05..1.0f64).prop_map(|r| r * r)
}

fn polygon(vertices: &[DVec3]) -> Option<Polygon> {
    Polygon::new(vertices).ok()
}

/// `|a - b| <= rel * max(|a|, |b|) + abs`. Both integrals are at most 1 (specular at most its
/// albedo), so `abs` is an absolute error: a light that barely clears the horizon is cut where
/// its edge meets z = 0, and its tiny remainder (1e-11 and below) keeps only absolute
/// precision, of order 1e-16 times the conditioning of the cut.
fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + abs
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn rotation_about_the_normal_changes_nothing(light in light(), view in view(), alpha in alpha(), turn in 0.0..std::f64::consts::TAU) {
        let Some(p) = polygon(&light.vertices) else { return Ok(()) };
        let rotation = DMat3::from_rotation_z(turn);
        let turned: Vec<DVec3> = light.vertices.iter().map(|v| rotation * *v).collect();
        let Some(q) = polygon(&turned) else { return Ok(()) };
        let table = LtcTable::ggx();
        for sides in [Sides::One, Sides::Two] {
            let (a, b) = (shade(table, alpha, 0.04, view, &p, sides), shade(table, alpha, 0.04, rotation * view, &q, sides));
            prop_assert!(close(a.diffuse, b.diffuse, 1e-9, 1e-12), "diffuse {} vs {}", a.diffuse, b.diffuse);
            prop_assert!(close(a.specular, b.specular, 1e-9, 1e-12), "specular {} vs {}", a.specular, b.specular);
        }
    }

    #[test]
    fn a_rotated_configuration_shades_the_same(light in light(), view in view(), alpha in alpha(),
        axis in (0.0..1.0f64, 0.0..1.0f64), angle in 0.0..std::f64::consts::PI) {
        let Some(p) = polygon(&light.vertices) else { return Ok(()) };
        let rotation = DQuat::from_axis_angle(unit(axis.0, axis.1), angle);
        // The same configuration in a world whose normal is rotation * z (positions relative to
        // the shading point, as ShadingFrame takes them).
        let frame = ShadingFrame::new(rotation * DVec3::Z, rotation * view).expect("a view above the surface");
        let local: Vec<DVec3> = light.vertices.iter().map(|v| frame.to_local(rotation * *v)).collect();
        let Some(q) = polygon(&local) else { return Ok(()) };
        let table = LtcTable::ggx();
        let (a, b) = (shade(table, alpha, 0.5, view, &p, Sides::Two), shade(table, alpha, 0.5, frame.local_view(), &q, Sides::Two));
        prop_assert!(close(a.diffuse, b.diffuse, 1e-9, 1e-12), "diffuse {} vs {}", a.diffuse, b.diffuse);
        prop_assert!(close(a.specular, b.specular, 1e-9, 1e-12), "specular {} vs {}", a.specular, b.specular);
    }

    #[test]
    fn vertex_order_cyclic_shift_and_reversal(light in light(), view in view(), alpha in alpha(), shift in 0usize..8) {
        let Some(p) = polygon(&light.vertices) else { return Ok(()) };
        let n = light.vertices.len();
        let shifted: Vec<DVec3> = (0..n).map(|k| light.vertices[(k + shift) % n]).collect();
        let reversed: Vec<DVec3> = light.vertices.iter().rev().copied().collect();
        let (Some(s), Some(r)) = (polygon(&shifted), polygon(&reversed)) else { return Ok(()) };
        let table = LtcTable::ggx();
        let base = shade(table, alpha, 0.04, view, &p, Sides::One);
        let moved = shade(table, alpha, 0.04, view, &s, Sides::One);
        prop_assert!(close(base.diffuse, moved.diffuse, 1e-9, 1e-12) && close(base.specular, moved.specular, 1e-9, 1e-12),
            "shift {shift}: {base:?} vs {moved:?}");
        // One-sided of the polygon and of its reversal: the two sides; together the two-sided light.
        let back = shade(table, alpha, 0.04, view, &r, Sides::One);
        let both = shade(table, alpha, 0.04, view, &p, Sides::Two);
        prop_assert!(close(base.diffuse + back.diffuse, both.diffuse, 1e-9, 1e-12), "{base:?} + {back:?} vs {both:?}");
        prop_assert!(close(base.specular + back.specular, both.specular, 1e-9, 1e-12), "{base:?} + {back:?} vs {both:?}");
        prop_assert!(base.diffuse == 0.0 || back.diffuse == 0.0, "a planar light lights one side: {base:?} {back:?}");
        let reversed_two = shade(table, alpha, 0.04, view, &r, Sides::Two);
        prop_assert!(close(reversed_two.diffuse, both.diffuse, 1e-9, 1e-12) && close(reversed_two.specular, both.specular, 1e-9, 1e-12));
    }

    #[test]
    fn diffuse_and_table_specular_add_over_a_split_polygon(light in light_of(4..=8), view in view(), alpha in alpha(), cut in 0.0..1.0f64) {
        let n = light.vertices.len();
        // The diagonal from vertex 0 to vertex k splits the convex polygon in two convex ones.
        let k = 2 + ((n - 3) as f64 * cut) as usize;
        let first: Vec<DVec3> = light.vertices[..=k].to_vec();
        let second: Vec<DVec3> = std::iter::once(light.vertices[0]).chain(light.vertices[k..].iter().copied()).collect();
        let (Some(whole), Some(a), Some(b)) = (polygon(&light.vertices), polygon(&first), polygon(&second)) else { return Ok(()) };
        let table = LtcTable::ggx();
        for sides in [Sides::One, Sides::Two] {
            let (w, x, y) = (shade(table, alpha, 0.04, view, &whole, sides), shade(table, alpha, 0.04, view, &a, sides), shade(table, alpha, 0.04, view, &b, sides));
            prop_assert!(close(x.diffuse + y.diffuse, w.diffuse, 1e-9, 1e-12), "diffuse {} + {} vs {}", x.diffuse, y.diffuse, w.diffuse);
            prop_assert!(close(x.specular + y.specular, w.specular, 1e-9, 1e-12), "specular {} + {} vs {}", x.specular, y.specular, w.specular);
        }
    }

    #[test]
    fn specular_is_linear_in_f0_and_within_bounds(light in light(), view in view(), alpha in alpha(), f0 in 0.0..1.0f64) {
        let Some(p) = polygon(&light.vertices) else { return Ok(()) };
        let table = LtcTable::ggx();
        let (zero, one, at) = (shade(table, alpha, 0.0, view, &p, Sides::Two), shade(table, alpha, 1.0, view, &p, Sides::Two), shade(table, alpha, f0, view, &p, Sides::Two));
        let mixed = f0 * one.specular + (1.0 - f0) * zero.specular;
        prop_assert!(close(at.specular, mixed, 1e-12, 1e-15), "f0 {f0}: {} vs {mixed}", at.specular);
        prop_assert!((0.0..=1.0).contains(&at.diffuse), "diffuse {}", at.diffuse);
        let entry = table.lookup(alpha.sqrt() as f32, view.z as f32);
        prop_assert!(at.specular >= 0.0 && at.specular <= entry.albedo(f0) * (1.0 + 1e-9), "specular {} > albedo {}", at.specular, entry.albedo(f0));
    }
}
