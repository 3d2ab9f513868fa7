//! Per-light Fresnel (`polylight::light_fresnel`): its two limits (a light holding the whole
//! lobe shades as the table's split does; a small light gets the Schlick weight at its own
//! direction), f0 = 1 unchanged, and zeros. Its accuracy against the Monte Carlo ground truth
//! is in `polylight-validation` (`tests/accuracy.rs`) and `polylight eval` (`tests/eval.rs`).

use glam::DVec3;
use polylight::brdf::schlick_weight;
use polylight::fit::cell::horizon_mass;
use polylight::{LightFresnelLobe, LtcTable, Polygon, Sides, SpecularLobe, specular_light_fresnel};

/// A square of half-side `half` centred at unit direction `dir`, one unit away, facing the
/// origin (counter-clockwise seen from the origin, so it emits toward it).
fn square_facing_origin(dir: DVec3, half: f64) -> Polygon {
    let dir = dir.normalize();
    let helper = if dir.z.abs() < 0.9 { DVec3::Z } else { DVec3::X };
    let u = helper.cross(dir).normalize() * half;
    let v = dir.cross(u);
    let corners = [dir - u - v, dir - u + v, dir + u + v, dir + u - v];
    Polygon::new(&corners).expect("a valid square")
}

fn view(theta_deg: f64) -> DVec3 {
    view_at(theta_deg, 0.0)
}

/// The view at `theta_deg` from the normal and azimuth `phi` radians.
fn view_at(theta_deg: f64, phi: f64) -> DVec3 {
    let t = theta_deg.to_radians();
    DVec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos())
}

const CASES: [(f64, f64); 6] = [(0.05, 20.0), (0.05, 80.0), (0.3, 45.0), (0.3, 85.0), (0.8, 10.0), (0.8, 88.0)];

#[test]
fn a_light_over_the_whole_hemisphere_shades_as_the_split_does() {
    // A square 1 above the surface reaching 1e4 to each side: everything above about 0.006
    // degrees of elevation. A one-sided light facing down emits toward the origin.
    let s = 1e4;
    let ceiling = [DVec3::new(-s, -s, 1.0), DVec3::new(s, -s, 1.0), DVec3::new(s, s, 1.0), DVec3::new(-s, s, 1.0)];
    let ceiling = Polygon::new(&ceiling).unwrap();
    let table = LtcTable::ggx();
    for (alpha, theta) in CASES {
        // The share the light holds is I / h: 1 to within the uncovered sliver.
        let lobe = LightFresnelLobe::new(table, alpha, view(theta));
        let m_inv = SpecularLobe::unit(table, alpha, view(theta)).0.m_inv;
        assert_eq!(lobe.horizon_mass(), horizon_mass(m_inv), "alpha {alpha} view {theta}");
        let share = lobe.integrate(&ceiling, Sides::Two).integral / lobe.horizon_mass();
        assert!((share - 1.0).abs() < 1e-3, "alpha {alpha} view {theta}: share {share}");
        let split = SpecularLobe::new(table, alpha, 0.04, view(theta)).integrate(&ceiling, Sides::Two);
        let per_light = specular_light_fresnel(table, alpha, 0.04, view(theta), &ceiling, Sides::Two);
        let rel = (per_light - split).abs() / split;
        assert!(rel < 1e-3, "alpha {alpha} view {theta}: per-light {per_light} vs split {split} ({rel:.2e})");
    }
}

#[test]
fn a_small_light_gets_the_schlick_weight_at_its_direction() {
    let table = LtcTable::ggx();
    let mut checked = 0;
    // At azimuth 0 the table's frame is the local one; at 2.2 radians the lookup's rotation
    // about the normal must be undone exactly.
    for ((alpha, theta), phi) in CASES.into_iter().flat_map(|c| [(c, 0.0), (c, 2.2)]) {
        let v = view_at(theta, phi);
        let lobe = LightFresnelLobe::new(table, alpha, v);
        let turn = glam::DMat3::from_rotation_z(phi);
        // Mirror side near the horizon, overhead, and toward the viewer.
        for dir in [DVec3::new(-0.95, 0.1, 0.3), DVec3::new(0.1, -0.2, 1.0), DVec3::new(0.6, 0.3, 0.5)] {
            let dir = turn * dir;
            let light = square_facing_origin(dir, 1e-3);
            let got = lobe.integrate(&light, Sides::One);
            if got.integral == 0.0 {
                // Outside the LTC's half-space (narrow lobes at grazing views): no light, no
                // weight to judge.
                continue;
            }
            checked += 1;
            let h = (v + dir.normalize()).normalize();
            let expected = schlick_weight(v.dot(h));
            // The light holds a share of order 1e-6 of the lobe: the weight is its own.
            assert!(
                (got.weight - expected).abs() < 1e-4,
                "alpha {alpha} view {theta} dir {dir}: weight {} vs Schlick at the light {expected}",
                got.weight
            );
        }
    }
    assert!(checked >= 30, "only {checked} of 36 lights lit");
}

#[test]
fn f0_one_is_the_split_bit_for_bit_and_unlit_lights_give_zero() {
    let table = LtcTable::ggx();
    let light = square_facing_origin(DVec3::new(-0.7, 0.2, 0.4), 0.3);
    // Seen from behind (reversed winding), one-sided.
    let behind = {
        let mut v = light.vertices().to_vec();
        v.reverse();
        Polygon::new(&v).unwrap()
    };
    let below = square_facing_origin(DVec3::new(0.3, 0.1, -0.8), 0.2);
    for (alpha, theta) in CASES {
        let split = SpecularLobe::new(table, alpha, 1.0, view(theta)).integrate(&light, Sides::One);
        let per_light = specular_light_fresnel(table, alpha, 1.0, view(theta), &light, Sides::One);
        assert_eq!(per_light.to_bits(), split.to_bits(), "alpha {alpha} view {theta}");
        for (name, unlit) in [("behind", &behind), ("below the horizon", &below)] {
            let s = specular_light_fresnel(table, alpha, 0.04, view(theta), unlit, Sides::One);
            assert_eq!(s, 0.0, "{name}: alpha {alpha} view {theta}");
        }
    }
}
