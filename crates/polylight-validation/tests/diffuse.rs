//! polylight's diffuse (the closed-form contour integral of the horizon-clipped light) against
//! the reference's adaptive Gauss-Legendre area quadrature, which shares no code or method
//! with it.
//!
//! Tolerance: relative 1e-5 where the quadrature is at least `DIFFUSE_SMALL` = 1e-7; below that
//! the error is measured absolutely, at most 1e-5 * 1e-7 = 1e-12. Why a floor: the contour sum
//! adds edge terms of size up to 1/2 whose rounding does not shrink with the result (measured
//! here: absolute errors up to about 4e-17 on slivers left above the horizon, whose relative
//! error grows as 1/value: 1.6e-10 at a form factor of 2e-7, 1e-8 at 1e-9), so a small enough
//! sliver cannot be matched to 1e-5 relative by any f64 contour sum. 1e-12 absolute is far
//! below anything visible. Measured on the config set: max relative error about 4e-11.

use glam::DVec3;
use polylight::{LtcTable, Polygon, Sides, shade};
use polylight_reference::{Query, diffuse_quadrature, specular_mis};
use polylight_validation::accuracy::DIFFUSE_SMALL;
use polylight_validation::generate_configs;

const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = REL_TOL * DIFFUSE_SMALL;

fn polylight_diffuse(vertices: &[DVec3], sides: Sides) -> f64 {
    polylight::polygon::form_factor(&Polygon::new(vertices).expect("valid light"), sides)
}

/// Checks one light; returns (relative error if compared relatively, absolute error).
fn compare(vertices: &[DVec3], two_sided: bool, what: &str) -> (Option<f64>, f64) {
    let sides = if two_sided { Sides::Two } else { Sides::One };
    let d = polylight_diffuse(vertices, sides);
    let q = diffuse_quadrature(vertices, two_sided).unwrap_or_else(|e| panic!("{what}: {e}"));
    let abs = (d - q).abs();
    assert_eq!(d == 0.0, q == 0.0, "{what}: exactly one of polylight {d:e} and quadrature {q:e} is 0");
    if q >= DIFFUSE_SMALL {
        let rel = abs / q;
        assert!(rel <= REL_TOL, "{what}: polylight {d:.15e} vs quadrature {q:.15e}: relative error {rel:.3e}");
        (Some(rel), abs)
    } else {
        assert!(abs <= ABS_FLOOR, "{what}: polylight {d:.15e} vs quadrature {q:.15e}: absolute error {abs:.3e}");
        (None, abs)
    }
}

#[test]
fn diffuse_matches_quadrature_on_the_config_set() {
    let configs = generate_configs(4000, 11);
    let (mut max_rel, mut worst, mut max_abs_small, mut small, mut zeros) = (0.0f64, 0, 0.0f64, 0, 0);
    for c in &configs {
        let (rel, abs) = compare(&c.vertices, c.two_sided, &c.to_string());
        match rel {
            Some(rel) if rel > max_rel => (max_rel, worst) = (rel, c.index),
            Some(_) => {}
            None if abs == 0.0 && polylight_diffuse(&c.vertices, c.sides()) == 0.0 => zeros += 1,
            None => (max_abs_small, small) = (max_abs_small.max(abs), small + 1),
        }
        if c.placement.is_dark() {
            assert_eq!(polylight_diffuse(&c.vertices, c.sides()), 0.0, "{c}");
        }
    }
    println!(
        "diffuse vs quadrature on {} configs: max relative error {max_rel:.3e} (config #{worst}); \
         {small} below {DIFFUSE_SMALL:e}, max absolute error {max_abs_small:.3e}; {zeros} exactly 0 in both",
        configs.len()
    );
    assert!(zeros > 0, "the set should contain dark lights");
}

#[test]
fn light_entirely_below_the_horizon_gives_exactly_zero_in_both() {
    let lights: [(&str, Vec<DVec3>); 4] = [
        // A floor below the surface facing up (toward the shading point).
        (
            "floor facing up",
            vec![
                DVec3::new(-1.0, -1.0, -1.0),
                DVec3::new(1.0, -1.0, -1.0),
                DVec3::new(1.0, 1.0, -1.0),
                DVec3::new(-1.0, 1.0, -1.0),
            ],
        ),
        // A vertical wall reaching up to z = -1e-9.
        (
            "wall just below",
            vec![
                DVec3::new(1.0, -1.0, -2.0),
                DVec3::new(1.0, 1.0, -2.0),
                DVec3::new(1.0, 1.0, -1e-9),
                DVec3::new(1.0, -1.0, -1e-9),
            ],
        ),
        // A huge tilted triangle, all below.
        (
            "huge tilted triangle",
            vec![DVec3::new(-50.0, -50.0, -0.5), DVec3::new(50.0, -50.0, -0.5), DVec3::new(0.0, 50.0, -30.0)],
        ),
        // Touching the horizon plane along an edge: zero area above it.
        (
            "wall touching z = 0",
            vec![
                DVec3::new(1.0, -1.0, -2.0),
                DVec3::new(1.0, 1.0, -2.0),
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(1.0, -1.0, 0.0),
            ],
        ),
    ];
    let view = DVec3::new(0.6, 0.0, 0.8);
    for (name, mut vertices) in lights {
        for two_sided in [false, true] {
            for pass in 0..2 {
                let what = format!("{name} (two-sided {two_sided}, reversed {})", pass == 1);
                let sides = if two_sided { Sides::Two } else { Sides::One };
                let polygon = Polygon::new(&vertices).expect("valid light");
                let s = shade(LtcTable::ggx(), 0.3, 0.5, view, &polygon, sides);
                let q = diffuse_quadrature(&vertices, two_sided).unwrap_or_else(|e| panic!("{what}: {e}"));
                assert_eq!((s.diffuse, q), (0.0, 0.0), "{what}");
                assert_eq!(s.specular, 0.0, "{what}: polylight specular");
                let query = Query { vertices: vertices.clone(), view, alpha: 0.3, f0: 0.5, two_sided };
                let r = specular_mis(&query, 1024, 1).unwrap_or_else(|e| panic!("{what}: {e}"));
                assert_eq!((r.mean, r.stderr), (0.0, 0.0), "{what}: reference specular");
                vertices.reverse();
            }
        }
    }
}

#[test]
fn slivers_above_the_horizon_and_tiny_lights() {
    // A wall from z = -1 up to z = eps: the form factor above the horizon shrinks like eps^2.
    let mut report = Vec::new();
    for eps in [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
        let wall = [
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(1.0, -1.0, eps),
            DVec3::new(1.0, 1.0, eps),
        ];
        // Wound counter-clockwise seen from the origin: faces it.
        let (rel, abs) = compare(&wall, false, &format!("sliver eps {eps:e}"));
        report.push(format!("eps {eps:e}: rel {rel:?} abs {abs:.2e}"));
    }
    // Tiny squares straight up and at 80 degrees, side 1e-2 .. 1e-5 at distance 1.
    for h in [1e-2, 1e-3, 1e-4, 1e-5] {
        for tilt in [0.0f64, 80.0] {
            let t = tilt.to_radians();
            let (c, u, v) = (DVec3::new(t.sin(), 0.0, t.cos()), DVec3::new(t.cos(), 0.0, -t.sin()), DVec3::Y);
            // u x v = c and the order is clockwise in (u, v): the Newell normal is -c, toward
            // the origin.
            let sq = [c - u * h - v * h, c - u * h + v * h, c + u * h + v * h, c + u * h - v * h];
            let (rel, abs) = compare(&sq, false, &format!("square side {:e} at {tilt} deg", 2.0 * h));
            report.push(format!("square {:e} at {tilt}: rel {rel:?} abs {abs:.2e}", 2.0 * h));
        }
    }
    println!("{}", report.join("\n"));
}
