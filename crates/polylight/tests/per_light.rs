//! Per-light Fresnel and lobe (`polylight::per_light`): their two limits (a light holding the
//! whole lobe shades as the table does; a small light gets the Schlick weight and the true GGX
//! lobe at its own direction, checked against a direct evaluation of the BRDF), f0 = 1
//! unchanged by the Fresnel, and zeros. Their accuracy against the Monte Carlo ground truth is
//! in `polylight-validation` (`tests/accuracy.rs`) and `polylight eval` (`tests/eval.rs`).

use glam::DVec3;
use polylight::brdf::{Ggx, schlick_weight};
use polylight::fit::cell::horizon_mass;
use polylight::{LtcTable, PerLightLobe, Polygon, Sides, SpecularLobe, SpecularMode, specular_with};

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
fn a_light_over_the_whole_hemisphere_shades_as_the_table_does() {
    // A square 1 above the surface reaching 1e4 to each side: everything above about 0.006
    // degrees of elevation. A one-sided light facing down emits toward the origin.
    let s = 1e4;
    let ceiling = [DVec3::new(-s, -s, 1.0), DVec3::new(s, -s, 1.0), DVec3::new(s, s, 1.0), DVec3::new(-s, s, 1.0)];
    let ceiling = Polygon::new(&ceiling).unwrap();
    let table = LtcTable::ggx();
    for (alpha, theta) in CASES {
        // The share the light holds is I / h: 1 to within the uncovered sliver.
        let lobe = PerLightLobe::new(table, alpha, view(theta));
        let m_inv = SpecularLobe::unit(table, alpha, view(theta)).0.m_inv;
        assert_eq!(lobe.horizon_mass(), horizon_mass(m_inv), "alpha {alpha} view {theta}");
        let terms = lobe.integrate(&ceiling, Sides::Two, SpecularMode::PER_LIGHT);
        let share = terms.integral / lobe.horizon_mass();
        assert!((share - 1.0).abs() < 1e-3, "alpha {alpha} view {theta}: share {share}");
        assert!((terms.ratio - 1.0).abs() < 1e-3, "alpha {alpha} view {theta}: lobe ratio {}", terms.ratio);
        let split = SpecularLobe::new(table, alpha, 0.04, view(theta)).integrate(&ceiling, Sides::Two);
        // The lobe ratio's weight is (1 - share^(1/3)), three times the Fresnel's near share 1.
        for (mode, tolerance) in [(SpecularMode::PER_LIGHT_FRESNEL, 1e-3), (SpecularMode::PER_LIGHT, 2e-3)] {
            let per_light = specular_with(table, alpha, 0.04, view(theta), &ceiling, Sides::Two, mode);
            let rel = (per_light - split).abs() / split;
            assert!(
                rel < tolerance,
                "alpha {alpha} view {theta} {mode}: {per_light} vs the table's {split} ({rel:.2e})"
            );
        }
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
        let lobe = PerLightLobe::new(table, alpha, v);
        let turn = glam::DMat3::from_rotation_z(phi);
        // Mirror side near the horizon, overhead, and toward the viewer.
        for dir in [DVec3::new(-0.95, 0.1, 0.3), DVec3::new(0.1, -0.2, 1.0), DVec3::new(0.6, 0.3, 0.5)] {
            let dir = turn * dir;
            let light = square_facing_origin(dir, 1e-3);
            let got = lobe.integrate(&light, Sides::One, SpecularMode::PER_LIGHT_FRESNEL);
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
    let modes = [SpecularMode::TABLE, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT];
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
        let per_light =
            specular_with(table, alpha, 1.0, view(theta), &light, Sides::One, SpecularMode::PER_LIGHT_FRESNEL);
        assert_eq!(per_light.to_bits(), split.to_bits(), "alpha {alpha} view {theta}");
        for (name, unlit) in [("behind", &behind), ("below the horizon", &below)] {
            for mode in modes {
                let s = specular_with(table, alpha, 0.04, view(theta), unlit, Sides::One, mode);
                assert_eq!(s, 0.0, "{name}: alpha {alpha} view {theta} {mode}");
            }
        }
    }
}

#[test]
fn a_small_light_gets_the_true_lobe_at_its_direction() {
    // A square of half-side 1e-4 one unit away subtends 4e-8 sr: its specular is the GGX lobe
    // times Schlick's Fresnel at its direction times that solid angle, evaluated here from the
    // BRDF directly, with no LTC. The table's LTC alone misses it by its shape error there
    // (up to several times off the peak and near the horizon); the per-light lobe must not.
    let table = LtcTable::ggx();
    let (half, f0) = (1e-4, 0.04);
    let solid_angle = (2.0 * half) * (2.0 * half);
    let (mut checked, mut table_worst) = (0, 0.0f64);
    for ((alpha, theta), phi) in CASES.into_iter().flat_map(|c| [(c, 0.0), (c, 2.2)]) {
        let v = view_at(theta, phi);
        let turn = glam::DMat3::from_rotation_z(phi);
        for dir in [DVec3::new(-0.95, 0.1, 0.3), DVec3::new(0.1, -0.2, 1.0), DVec3::new(0.6, 0.3, 0.5)] {
            let l = (turn * dir).normalize();
            let light = square_facing_origin(l, half);
            let per_light = specular_with(table, alpha, f0, v, &light, Sides::One, SpecularMode::PER_LIGHT);
            let table_only = specular_with(table, alpha, f0, v, &light, Sides::One, SpecularMode::TABLE);
            if table_only == 0.0 {
                // Outside the LTC's half-space: the LTC has no density there to correct.
                continue;
            }
            checked += 1;
            let h = (v + l).normalize();
            let direct = Ggx::new(alpha).eval_cos(v, l) * (f0 + (1.0 - f0) * schlick_weight(v.dot(h))) * solid_angle;
            let rel = (per_light - direct).abs() / direct;
            assert!(rel < 1e-2, "alpha {alpha} view {theta} dir {l}: per-light {per_light:.4e} vs BRDF {direct:.4e}");
            table_worst = table_worst.max((table_only - direct).abs() / direct);
        }
    }
    assert!(checked >= 30, "only {checked} of 36 lights lit");
    // The check has teeth: the table's own shading is far off somewhere among these lights.
    assert!(table_worst > 0.3, "the table alone is within {table_worst:.3} everywhere");
}

#[test]
fn random_lights_stay_finite_and_within_the_lobe_albedo() {
    use rand::{Rng, SeedableRng};
    // Random quads and triangles anywhere around the point (some crossing the horizon, some
    // near the normal's plane), random views and alphas: every mode gives a finite specular in
    // [0, norm] for f0 = 1 (no light reflects more than the whole lobe).
    let table = LtcTable::ggx();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let modes = [SpecularMode::TABLE, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT];
    let mut lit = 0;
    for _ in 0..4000 {
        let alpha = rng.random_range(1e-4..1.0);
        let v = view_at(rng.random_range(0.0..89.9), rng.random_range(0.0..std::f64::consts::TAU));
        let centre = DVec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-0.5..3.0));
        let count = if rng.random_bool(0.5) { 3 } else { 4 };
        let corners: Vec<DVec3> = (0..count)
            .map(|_| {
                centre
                    + DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            })
            .collect();
        let Ok(light) = Polygon::new(&corners) else { continue };
        let norm = f64::from(SpecularLobe::unit(table, alpha, v).1.norm);
        for mode in modes {
            let s = specular_with(table, alpha, 1.0, v, &light, Sides::Two, mode);
            assert!(s.is_finite() && s >= 0.0 && s <= norm * (1.0 + 1e-9), "{mode}: {s} (norm {norm}) for {light:?}");
            lit += usize::from(s > 0.0);
        }
    }
    assert!(lit > 5000, "only {lit} lit");
    // Nonsense inputs: finite, not a panic.
    let light = square_facing_origin(DVec3::new(0.2, 0.1, 1.0), 0.3);
    for (alpha, v) in [(f64::NAN, view(30.0)), (7.0, view(30.0)), (0.3, DVec3::NAN), (0.3, DVec3::ZERO)] {
        for mode in modes {
            let s = specular_with(table, alpha, 0.5, v, &light, Sides::One, mode);
            assert!(s.is_finite(), "{mode}: alpha {alpha} view {v}: {s}");
        }
    }
}

#[test]
fn a_singular_table_falls_back_to_the_table_averages() {
    // Tables are only checked finite: an all-zero M^-1 is accepted and singular everywhere.
    // Every mode must stay finite and the per-light ones give the table's shading.
    let cell = polylight::table::TableEntry { m_inv: [0.0; 4], norm: 0.5, fresnel: 0.1 };
    let table = LtcTable::new(8, vec![cell; 64], "singular".into()).unwrap();
    let light = square_facing_origin(DVec3::new(-0.5, 0.1, 0.8), 0.3);
    for (alpha, theta) in CASES {
        let base = specular_with(&table, alpha, 0.04, view(theta), &light, Sides::Two, SpecularMode::TABLE);
        assert!(base.is_finite(), "alpha {alpha} view {theta}: {base}");
        for mode in [SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT] {
            let s = specular_with(&table, alpha, 0.04, view(theta), &light, Sides::Two, mode);
            assert!(s.is_finite() && (s - base).abs() <= 1e-12 * base.abs().max(1e-300), "{mode}: {s} vs {base}");
        }
    }
}
