//! Furnace checks: a huge two-sided quad over the surface (half-side 1000 at height 1).
//!
//! - **Diffuse** must be its exact form factor `(4/pi) u atan(u)`, `u = x / sqrt(1 + x^2)`,
//!   `x` = half-side / height (four corner rectangles, Howell's catalogue C-11), which is
//!   `1 - 8.18e-7` here: diffuse -> 1 within the quad's analytic deficit of 8.2e-7, and matches
//!   the closed form to 1e-12 (measured 1.1e-16).
//! - **Specular** against the reference directional albedo `A` (VNDF sampling, `2^18` samples,
//!   standard error `sigma`), on a grid of 10 view angles x 7 alphas x 3 f0. The LTC furnace
//!   value is `S = T m`, the table's albedo `T = f0 norm + (1 - f0) fresnel` times the mass `m`
//!   the LTC puts above the true horizon (shading clips the light to the horizon first, so the
//!   part of the lobe that leaks below it is lost). Checked separately:
//!   1. `|T - A| <= 4 sigma + albedo_bound(theta) A`: the table's norm and fresnel;
//!   2. `m <= 1` (the LTC is normalised) and `1 - m <= leak_bound(theta)`;
//!   3. `|S - A| <= 4 sigma + ltc_bound(theta) A`: the furnace itself.
//!
//! The bounds are measured (worst over alpha and f0, shipped table) and set about 10% above the
//! measurement; see `BOUNDS` for the numbers. The leak grows to ~25% at 89 degrees: the furnace
//! error at grazing views is the LTC's below-horizon mass, not the table's albedo.

use glam::DVec3;
use polylight::shade::SpecularLobe;
use polylight::{LtcTable, Polygon, Sides, shade};
use polylight_reference::directional_albedo;
use polylight_validation::{load_published_table, published_table_path};
use rayon::prelude::*;
use std::f64::consts::PI;

const HALF_SIDE: f64 = 1000.0;
const SAMPLES: u32 = 1 << 18;
const ALPHAS: [f64; 7] = [0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0];
const F0S: [f64; 3] = [0.04, 0.5, 1.0];

/// `(theta_deg, albedo_bound, leak_bound, ltc_bound)`, relative. Measured worst values for the
/// shipped table (cells fnv1a 0xf93810bc911ccd7a) as |T/A - 1| (largest |T - A| / sigma), leak,
/// |S/A - 1|: 0: 0.36% (z 2.2), 0.0%, 0.36%; 30: 0.16% (1.9), 1.7%, 1.8%; 45: 0.14% (2.8), 3.4%,
/// 3.6%; 60: 0.35% (8.8), 5.5%, 5.6%; 70: 0.36% (3.0), 8.5%, 8.5%; 75: 0.27% (7.0), 10.2%, 10.3%;
/// 80: 0.35% (4.3), 12.0%, 12.0%; 85: 0.49% (9.3), 14.6%, 14.8%; 88: 0.38% (7.1), 21.0%, 20.9%;
/// 89: 5.0% (112), 25.2%, 25.2%. Up to 45 degrees the table's albedo is within noise; the
/// relative figures there come from the small albedo at f0 = 0.04. At 89 degrees and
/// alpha = 0.02 the albedo changes fast between the last two table rows and bilinear
/// interpolation misses it. (The published table, printed for comparison: albedo off by 1.0%
/// at normal incidence, z = 52, and up to 5.3% at grazing; leak 17.2% at 88 and 18.5% at 89.)
const BOUNDS: [(f64, f64, f64, f64); 10] = [
    (0.0, 0.001, 0.0001, 0.001),
    (30.0, 0.001, 0.019, 0.019),
    (45.0, 0.001, 0.038, 0.038),
    (60.0, 0.003, 0.061, 0.062),
    (70.0, 0.002, 0.094, 0.094),
    (75.0, 0.003, 0.113, 0.113),
    (80.0, 0.0025, 0.132, 0.133),
    (85.0, 0.004, 0.161, 0.162),
    (88.0, 0.0055, 0.231, 0.230),
    (89.0, 0.055, 0.278, 0.278),
];

fn huge_quad() -> [DVec3; 4] {
    let a = HALF_SIDE;
    [DVec3::new(-a, -a, 1.0), DVec3::new(a, -a, 1.0), DVec3::new(a, a, 1.0), DVec3::new(-a, a, 1.0)]
}

/// Form factor of a square of half-side `x` centred above the point at height 1, parallel to it.
fn centred_square_form_factor(x: f64) -> f64 {
    let u = x / (1.0 + x * x).sqrt();
    4.0 / PI * u * u.atan()
}

#[test]
fn diffuse_furnace_is_one_up_to_the_finite_quad() {
    let exact = centred_square_form_factor(HALF_SIDE);
    let deficit = 1.0 - exact;
    assert!((deficit - 8.18e-7).abs() < 1e-9, "{deficit:e}");
    let mut quad = huge_quad();
    for pass in 0..2 {
        let d = polylight::polygon::form_factor(&Polygon::new(&quad).unwrap(), Sides::Two);
        println!(
            "diffuse furnace (winding {pass}): {d:.15} exact {exact:.15} (1 - exact = {deficit:.3e}), error {:.1e}",
            d - exact
        );
        assert!((d - exact).abs() <= 1e-12, "diffuse {d:.15} vs exact {exact:.15}");
        assert!((1.0 - d).abs() <= 8.2e-7, "diffuse {d:.15} is not within the quad's deficit of 1");
        let q = polylight_reference::diffuse_quadrature(&quad, true).unwrap();
        assert!((q - exact).abs() <= 1e-9, "quadrature {q:.15} vs exact {exact:.15}");
        quad.reverse();
    }
}

struct Cell {
    theta: f64,
    alpha: f64,
    f0: f64,
    albedo: f64,
    sigma: f64,
    table_albedo: f64,
    furnace: f64,
}

fn furnace_grid(table: &LtcTable) -> Vec<Cell> {
    let quad = huge_quad();
    let polygon = Polygon::new(&quad).unwrap();
    let grid: Vec<(f64, f64, f64)> =
        BOUNDS.iter().flat_map(|b| ALPHAS.iter().flat_map(move |&a| F0S.iter().map(move |&f| (b.0, a, f)))).collect();
    grid.par_iter()
        .enumerate()
        .map(|(i, &(theta, alpha, f0))| {
            let t = theta.to_radians();
            let view = DVec3::new(t.sin(), 0.0, t.cos());
            let a = directional_albedo(alpha, view, f0, SAMPLES, 1000 + i as u64).unwrap();
            Cell {
                theta,
                alpha,
                f0,
                albedo: a.mean,
                sigma: a.stderr,
                table_albedo: SpecularLobe::new(table, alpha, f0, view).albedo,
                furnace: shade(table, alpha, f0, view, &polygon, Sides::Two).specular,
            }
        })
        .collect()
}

/// Per view angle: worst relative albedo error, leak and furnace error, printed as a table.
fn summarise(name: &str, cells: &[Cell]) {
    println!(
        "{name}: worst over alpha and f0 of |T/A - 1| (table albedo; z = |T - A| / sigma), 1 - m (LTC leak), \
         |S/A - 1| (furnace)"
    );
    for b in BOUNDS {
        let row: Vec<&Cell> = cells.iter().filter(|c| c.theta == b.0).collect();
        let worst = |f: &dyn Fn(&Cell) -> f64| row.iter().map(|c| f(c)).fold(0.0f64, f64::max);
        println!(
            "  theta {:>4}: albedo {:>7.3}% (max z {:>5.1})  leak {:>7.3}%  furnace {:>7.3}%",
            b.0,
            100.0 * worst(&|c| (c.table_albedo / c.albedo - 1.0).abs()),
            worst(&|c| (c.table_albedo - c.albedo).abs() / c.sigma),
            100.0 * worst(&|c| 1.0 - c.furnace / c.table_albedo),
            100.0 * worst(&|c| (c.furnace / c.albedo - 1.0).abs())
        );
    }
}

#[test]
fn specular_furnace_matches_the_directional_albedo_within_the_ltc_bound() {
    let cells = furnace_grid(LtcTable::ggx());
    summarise("shipped table", &cells);
    if let Some(path) = published_table_path() {
        // Informational: the published table's albedo is off by up to ~1% at normal incidence.
        summarise("published table (not asserted)", &furnace_grid(&load_published_table(&path).unwrap()));
    }
    let mut failures = Vec::new();
    for c in &cells {
        let &(_, albedo_bound, leak_bound, ltc_bound) = BOUNDS.iter().find(|b| b.0 == c.theta).unwrap();
        let what = format!(
            "theta {} alpha {} f0 {}: A {:.6} +- {:.1e}, table albedo {:.6}, furnace {:.6}",
            c.theta, c.alpha, c.f0, c.albedo, c.sigma, c.table_albedo, c.furnace
        );
        let mass = c.furnace / c.table_albedo;
        if (c.table_albedo - c.albedo).abs() > 4.0 * c.sigma + albedo_bound * c.albedo {
            failures.push(format!("{what}: table albedo off by {:.3}%", 100.0 * (c.table_albedo / c.albedo - 1.0)));
        }
        if !(mass <= 1.0 + 1e-12 && 1.0 - mass <= leak_bound) {
            failures.push(format!("{what}: LTC mass above the horizon {mass:.6}"));
        }
        if (c.furnace - c.albedo).abs() > 4.0 * c.sigma + ltc_bound * c.albedo {
            failures.push(format!("{what}: furnace off by {:.3}%", 100.0 * (c.furnace / c.albedo - 1.0)));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
