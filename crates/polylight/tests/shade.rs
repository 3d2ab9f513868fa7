//! Shading: invariance to the view's azimuth, linearity in f0, the diffuse term, exact zeros,
//! the white furnace over the whole table, and the specular term against a brute-force
//! integral of the GGX BRDF.

mod common;

use glam::{DMat3, DVec3};
use polylight::brdf::Ggx;
use polylight::polygon::form_factor;
use polylight::{LtcTable, Polygon, Sides, SpecularLobe, shade};
use std::f64::consts::TAU;

fn polygon(vertices: &[DVec3]) -> Polygon {
    Polygon::new(vertices).unwrap_or_else(|e| panic!("invalid test polygon {vertices:?}: {e}"))
}

fn view(theta_deg: f64, phi_deg: f64) -> DVec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

/// Test lights (vertices, kernel for area quadrature): overhead, in the specular direction of
/// a 45-degree view, and one cut by the horizon.
fn lights() -> Vec<(&'static str, Vec<DVec3>, DVec3)> {
    vec![
        (
            "overhead",
            vec![
                DVec3::new(-0.4, -0.3, 1.0),
                DVec3::new(-0.4, 0.5, 1.0),
                DVec3::new(0.6, 0.5, 1.0),
                DVec3::new(0.6, -0.3, 1.0),
            ],
            DVec3::new(0.1, 0.1, 1.0),
        ),
        (
            // Around the mirror direction (-sin 45, 0, cos 45) of a view at azimuth 0, facing the origin.
            "specular direction",
            {
                let c = DVec3::new(-1.0, 0.0, 1.0) * 1.5;
                let (e1, e2) = (DVec3::new(1.0, 0.0, 1.0).normalize(), DVec3::Y);
                vec![c - 0.3 * e1 - 0.3 * e2, c - 0.3 * e1 + 0.3 * e2, c + 0.3 * e1 + 0.3 * e2, c + 0.3 * e1 - 0.3 * e2]
            },
            DVec3::new(-1.5, 0.0, 1.5),
        ),
        (
            "across the horizon",
            vec![
                DVec3::new(-2.0, -0.5, -0.4),
                DVec3::new(-2.0, 0.7, -0.4),
                DVec3::new(-2.0, 0.7, 0.9),
                DVec3::new(-2.0, -0.5, 0.9),
            ],
            DVec3::new(-2.0, 0.1, 0.2),
        ),
    ]
}

#[test]
fn shading_is_invariant_to_the_view_azimuth() {
    let table = LtcTable::ggx();
    let mut worst: f64 = 0.0;
    for (name, vertices, _) in lights() {
        for alpha in [0.01, 0.2, 0.7] {
            for theta in [1.0, 30.0, 75.0] {
                let base = shade(table, alpha, 0.04, view(theta, 0.0), &polygon(&vertices), Sides::One);
                assert!(base.specular > 0.0 && base.diffuse > 0.0, "{name}: {base:?}");
                for phi in [17.0, 90.0, 180.0, 251.0, -33.0] {
                    let r = DMat3::from_rotation_z(f64::to_radians(phi));
                    let rotated: Vec<DVec3> = vertices.iter().map(|v| r * *v).collect();
                    let s = shade(table, alpha, 0.04, view(theta, phi), &polygon(&rotated), Sides::One);
                    // The table entry is the same (it depends on V.z only); what differs is the
                    // rounding of the rotations and of the contour sum (terms up to 1/2 each).
                    for (what, got, want) in
                        [("specular", s.specular, base.specular), ("diffuse", s.diffuse, base.diffuse)]
                    {
                        let err = (got - want).abs() / want;
                        worst = worst.max(err);
                        assert!(
                            (got - want).abs() <= 1e-12 * want + 1e-15,
                            "{name}, alpha {alpha}, view {theta} deg: {what} at azimuth {phi} is {got:.15e}, at 0 {want:.15e}"
                        );
                    }
                }
            }
        }
    }
    println!("azimuth invariance: worst relative difference {worst:.1e}");
}

/// At normal incidence the GGX lobe is isotropic, so rotating the light alone about z must not
/// change the shading. The view carries no azimuth there, so this checks the table's first
/// row: its fitted `M^-1` should be `[[x, 0, z], [0, 1, 0], [y, 0, w]]` with `x = 1` and
/// `y = z = 0`, all exact in f32, which would make the shading invariant to rounding (1e-12).
/// Asserted at an f32-table level of 1e-6, for the row and for the shading. Measured on the
/// shipped table: `x` is off by up to 6.1e-6 and `z` by 2.4e-6 (the fitter's Nelder-Mead
/// tolerance; nothing constrains the t = 0 row to be isotropic), which moves the shading by up
/// to 4.4e-6 relative.
#[test]
fn normal_incidence_is_isotropic() {
    let table = LtcTable::ggx();
    let (mut row_worst, mut row_cell) = (0.0f32, table.cell(0, 0));
    for a in 0..table.size() {
        let e = table.cell(a, 0);
        let deviation = (e.m_inv[0] - 1.0).abs().max(e.m_inv[1].abs()).max(e.m_inv[2].abs());
        if deviation > row_worst {
            (row_worst, row_cell) = (deviation, e);
        }
    }
    let (mut worst, mut at) = (0.0f64, String::new());
    for (name, vertices, _) in lights() {
        for alpha in [0.01, 0.2, 0.7] {
            let base = shade(table, alpha, 0.04, DVec3::Z, &polygon(&vertices), Sides::One);
            for phi in [17.0, 90.0, 180.0, 251.0] {
                let r = DMat3::from_rotation_z(f64::to_radians(phi));
                let rotated: Vec<DVec3> = vertices.iter().map(|v| r * *v).collect();
                let s = shade(table, alpha, 0.04, DVec3::Z, &polygon(&rotated), Sides::One);
                let err = (s.specular - base.specular).abs() / base.specular;
                if err > worst {
                    worst = err;
                    at = format!(
                        "{name}, alpha {alpha}, light rotated by {phi} deg: specular {} vs {}",
                        s.specular, base.specular
                    );
                }
                assert!((s.diffuse - base.diffuse).abs() <= 1e-15, "{name}: diffuse {} vs {}", s.diffuse, base.diffuse);
            }
        }
    }
    println!("normal incidence: row 0 anisotropy up to {row_worst:.1e}; shading changes by up to {worst:.1e} ({at})");
    assert!(row_worst <= 1e-6, "table row 0 is not isotropic: deviation {row_worst:.1e} in {row_cell:?}");
    assert!(worst <= 1e-6, "{at}: relative change {worst:.1e}");
}

#[test]
fn specular_is_affine_in_f0_and_diffuse_is_the_form_factor() {
    let table = LtcTable::ggx();
    for (name, vertices, _) in lights() {
        let p = polygon(&vertices);
        for alpha in [1e-4, 0.05, 0.3, 1.0] {
            for v in [view(0.0, 0.0), view(45.0, 0.0), view(80.0, 120.0)] {
                let (s0, s1) =
                    (shade(table, alpha, 0.0, v, &p, Sides::Two), shade(table, alpha, 1.0, v, &p, Sides::Two));
                for f0 in [0.02, 0.04, 0.5, 0.9] {
                    let s = shade(table, alpha, f0, v, &p, Sides::Two);
                    let want = f0 * s1.specular + (1.0 - f0) * s0.specular;
                    assert!(
                        (s.specular - want).abs() <= 1e-14 * want + 1e-17,
                        "{name}, alpha {alpha}, f0 {f0}: specular {:.17e}, affine combination {want:.17e}",
                        s.specular
                    );
                    assert_eq!(s.diffuse, form_factor(&p, Sides::Two), "{name}: diffuse must be the form factor");
                }
                // The two table terms: f0 = 1 weighs norm, f0 = 0 the Schlick term, so s0 <= s1.
                assert!(
                    s0.specular <= s1.specular,
                    "{name}, alpha {alpha}: fresnel term {} > norm term {}",
                    s0.specular,
                    s1.specular
                );
            }
        }
    }
}

#[test]
fn alpha_is_clamped_like_ggx() {
    let table = LtcTable::ggx();
    let (_, vertices, _) = &lights()[1];
    let p = polygon(vertices);
    let v = view(45.0, 0.0);
    assert_eq!(shade(table, 0.0, 0.5, v, &p, Sides::One), shade(table, Ggx::ALPHA_MIN, 0.5, v, &p, Sides::One));
    assert_eq!(shade(table, f64::NAN, 0.5, v, &p, Sides::One), shade(table, Ggx::ALPHA_MIN, 0.5, v, &p, Sides::One));
    assert_eq!(shade(table, 7.0, 0.5, v, &p, Sides::One), shade(table, 1.0, 0.5, v, &p, Sides::One));
}

#[test]
fn lights_below_the_horizon_or_behind_give_exactly_zero() {
    let table = LtcTable::ggx();
    let below = [
        DVec3::new(-1.0, -1.0, -0.2),
        DVec3::new(1.0, -1.0, -0.2),
        DVec3::new(1.0, 1.0, -0.2),
        DVec3::new(-1.0, 1.0, -0.2),
    ];
    let (_, front, _) = &lights()[0];
    let back: Vec<DVec3> = front.iter().rev().copied().collect();
    for alpha in [1e-4, 0.1, 0.5, 1.0] {
        for v in [view(0.0, 0.0), view(60.0, 0.0), view(89.0, 45.0)] {
            for sides in [Sides::One, Sides::Two] {
                let s = shade(table, alpha, 0.04, v, &polygon(&below), sides);
                assert_eq!((s.specular, s.diffuse), (0.0, 0.0), "below the horizon, alpha {alpha}, {sides:?}: {s:?}");
            }
            let s = shade(table, alpha, 0.04, v, &polygon(&back), Sides::One);
            assert_eq!((s.specular, s.diffuse), (0.0, 0.0), "one-sided light seen from behind, alpha {alpha}: {s:?}");
        }
    }
}

/// White furnace: a two-sided square of half-size 1e4 at height 1 covers all but a 1e-4 rad
/// band above the horizon. Diffuse is its form factor (1 - 1e-8), and specular is the lobe's
/// albedo times the LTC's upper-hemisphere mass, `(1 + a.z) / 2` with `a` the unit last row
/// of `M` (closed form, see ltc.rs), up to the mass of the missing band. Checked at every
/// texel centre of the shipped table. With f0 = 1 the albedo is `norm`, so `norm - specular`
/// is the table's loss to its lobes' leak below the horizon: measured and bounded here
/// (specular is the LTC integral clipped to the true horizon).
#[test]
fn white_furnace_over_the_whole_table() {
    let table = LtcTable::ggx();
    let h = 1e4;
    let square =
        polygon(&[DVec3::new(-h, -h, 1.0), DVec3::new(h, -h, 1.0), DVec3::new(h, h, 1.0), DVec3::new(-h, h, 1.0)]);
    let huge = 1e12;
    let whole = polygon(&[
        DVec3::new(-huge, -huge, 1.0),
        DVec3::new(huge, -huge, 1.0),
        DVec3::new(huge, huge, 1.0),
        DVec3::new(-huge, huge, 1.0),
    ]);
    // The square's form factor, four corner rectangles (polygon.rs checks the formula).
    let square_ff = {
        let x: f64 = h;
        let sx = (1.0 + x * x).sqrt();
        4.0 * 2.0 * (x / sx * (x / sx).atan()) / TAU
    };
    let size = table.size();
    let (mut worst_band, mut worst_closed, mut worst_leak, mut leak_at) = (0.0f64, 0.0f64, 0.0f64, (0, 0));
    for t in 0..size {
        for a in 0..size {
            let roughness = a as f64 / (size - 1) as f64;
            let cos = (1.0 - (t as f64 / (size - 1) as f64).powi(2)).max(1e-3);
            let v = DVec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
            let alpha = roughness * roughness;
            let s = shade(table, alpha, 1.0, v, &square, Sides::Two);
            assert!((s.diffuse - 1.0).abs() <= 1e-3, "cell ({a}, {t}): diffuse {}", s.diffuse);
            assert!(
                (s.diffuse - square_ff).abs() <= 1e-15,
                "cell ({a}, {t}): diffuse {} vs 4 corner(1e4, 1e4) = {square_ff}",
                s.diffuse
            );
            let lobe = SpecularLobe::new(table, alpha, 1.0, v);
            let m = lobe.m_inv.inverse();
            let mass = (1.0 + m.row(2).normalize().z) / 2.0;
            let want = lobe.albedo * mass;
            // The 1e4 square: the missing band's mass only.
            assert!(
                s.specular <= want * (1.0 + 1e-12),
                "cell ({a}, {t}): specular {} above albedo x mass {want}",
                s.specular
            );
            worst_band = worst_band.max((want - s.specular) / want);
            // The 1e12 square: the closed form to rounding.
            let whole_s = shade(table, alpha, 1.0, v, &whole, Sides::Two).specular;
            worst_closed = worst_closed.max((whole_s - want).abs() / want);
            assert!(
                (whole_s - want).abs() <= 1e-10 * want,
                "cell ({a}, {t}): specular {whole_s:.12} vs albedo x upper mass {want:.12}"
            );
            let norm = f64::from(table.lookup(roughness as f32, cos as f32).norm);
            let leak = (norm - whole_s) / norm;
            if leak > worst_leak {
                (worst_leak, leak_at) = (leak, (a, t));
            }
        }
    }
    println!(
        "furnace: 1e4 square misses at most {worst_band:.2e} of albedo x mass; 1e12 square matches the closed form to {worst_closed:.1e}; \
         specular falls short of norm by up to {:.2}% (cell {leak_at:?})",
        100.0 * worst_leak
    );
    // Measured: 1.9e-3 (grazing rows, whose lobes hug the horizon) and 37.4% (cell (16, 63),
    // roughness 0.25 at cos theta_V = 1e-3: the fitted LTC puts over a third of its mass below
    // the horizon there). The worst leak per row is 0.4% at cos theta_V = 0.91, 1.2% at 0.64,
    // 1.3% at 0.32, 10.8% at 0.09 (the stage-2 tilt is constrained never to raise it; before
    // the tilt it was 1.3%, 4.9%, 8.1%, 14.5% and 32.3% in the last row).
    assert!(worst_band <= 2.5e-3, "the 1e-4 rad band holds {worst_band:.3e} of the specular mass");
    assert!(worst_leak <= 0.40, "the table's lobes leak {worst_leak:.4} of their mass below the horizon");
}

/// With f0 = 1 the LTC specular term approximates the GGX integral `∫_light f cos dL`,
/// computed here by area quadrature over the light, for three lights (overhead, in the mirror
/// direction, across the horizon), three roughnesses and two view azimuths. The difference is
/// the fit's approximation error: measured up to 12.3% (the horizon-crossing light at
/// alpha 0.15), asserted at 13%. A wrong convention (mirrored or transposed lobe, azimuth
/// rotated the wrong way, table axes swapped) is off by far more.
#[test]
fn specular_approximates_the_brdf_integral() {
    let table = LtcTable::ggx();
    let mut worst: f64 = 0.0;
    for (name, vertices, kernel) in lights() {
        let n = polylight::polygon::newell_normal(&vertices).normalize();
        for alpha in [0.15, 0.4, 0.8] {
            for phi in [0.0, 140.0] {
                let v = view(45.0, phi);
                // The test lights sit at azimuth 0 of the view; rotate them with it.
                let r = DMat3::from_rotation_z(f64::to_radians(phi));
                let rotated: Vec<DVec3> = vertices.iter().map(|q| r * *q).collect();
                let p_rot = polygon(&rotated);
                let g = Ggx::new(alpha);
                let v0 = view(45.0, 0.0);
                let want = common::integrate_polygon_area(&vertices, kernel, &[DVec3::Z], 16, 10, |q| {
                    let d = q.length();
                    g.eval_cos(v0, q / d) * n.dot(q).abs() / (d * d * d)
                });
                let got = shade(table, alpha, 1.0, v, &p_rot, Sides::One).specular;
                let err = (got - want).abs() / want;
                println!(
                    "{name:20} alpha {alpha:4}, azimuth {phi:5}: LTC {got:.5e}, BRDF {want:.5e}, relative error {err:.3}"
                );
                worst = worst.max(err);
                assert!(
                    err <= 0.13,
                    "{name}, alpha {alpha}, view azimuth {phi}: LTC specular {got:.5e}, BRDF integral {want:.5e}"
                );
            }
        }
    }
    println!("specular vs BRDF: worst relative error {worst:.3}");
}
