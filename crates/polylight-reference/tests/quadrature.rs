//! `diffuse_quadrature` against closed forms: the rectangle form factor of
//! Howell's catalogue (B-3) and Lambert's contour formula (implemented here,
//! test-local, never used by the crate).

mod common;

use common::{facing_origin, l_hexagon, partly_below, rot_x, rot_y, square_overhead, square_towards, tilted_triangle};
use glam::DVec3;
use polylight_reference::diffuse_quadrature;
use std::f64::consts::PI;

/// Form factor from a differential area to a parallel a x b rectangle at
/// height h whose corner lies on the normal (Howell, "A Catalog of Radiation
/// Heat Transfer Configuration Factors", B-3):
/// `F = 1/(2 pi) [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))]`.
fn corner_form_factor(a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// Lambert's contour formula for the polygon clipped to z >= 0:
/// `E = 1/(2 pi) |sum_i angle(w_i, w_i+1) normalize(w_i x w_i+1) . z|`.
fn contour_form_factor(vertices: &[DVec3]) -> f64 {
    // Sutherland–Hodgman against z >= 0 (bridges along z = 0 cancel).
    let n = vertices.len();
    let mut clipped = Vec::new();
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        if a.z >= 0.0 {
            clipped.push(a);
        }
        if (a.z >= 0.0) != (b.z >= 0.0) {
            let mut p = a + (b - a) * (a.z / (a.z - b.z));
            p.z = 0.0;
            clipped.push(p);
        }
    }
    let m = clipped.len();
    let mut sum = 0.0;
    for i in 0..m {
        let (a, b) = (clipped[i].normalize(), clipped[(i + 1) % m].normalize());
        let c = a.cross(b);
        let s = c.length();
        if s > 0.0 {
            sum += s.atan2(a.dot(b)) * c.z / s;
        }
    }
    (sum / (2.0 * PI)).abs()
}

fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn rectangle_corner_matches_howell_b3() {
    for &(a, b, h) in &[(1.0, 1.0, 1.0), (0.3, 2.0, 0.7), (5.0, 0.1, 2.0), (1e-3, 1e-3, 1.0), (50.0, 80.0, 1.0)] {
        let rect = facing_origin(vec![
            DVec3::new(0.0, 0.0, h),
            DVec3::new(a, 0.0, h),
            DVec3::new(a, b, h),
            DVec3::new(0.0, b, h),
        ]);
        let q = diffuse_quadrature(&rect, false).unwrap();
        let exact = corner_form_factor(a, b, h);
        println!("a {a} b {b}: rel {:.2e}", rel_err(q, exact));
        assert!(rel_err(q, exact) < 1e-9, "a {a} b {b} h {h}: quadrature {q:.15e} vs Howell {exact:.15e}");
    }
}

#[test]
fn centred_square_is_four_corners() {
    for &(half, h) in &[(1.0, 2.0), (0.05, 1.0), (20.0, 1.0), (1e4, 1.0)] {
        let q = diffuse_quadrature(&square_overhead(half, h), false).unwrap();
        let exact = 4.0 * corner_form_factor(half, half, h);
        println!("half {half}: rel {:.2e}", rel_err(q, exact));
        assert!(rel_err(q, exact) < 1e-9, "half {half} h {h}: quadrature {q:.15e} vs 4 x Howell {exact:.15e}");
    }
}

#[test]
fn matches_contour_formula() {
    let cases: Vec<(&str, Vec<DVec3>)> = vec![
        ("tilted triangle", tilted_triangle()),
        ("L hexagon", l_hexagon()),
        ("partly below horizon", partly_below()),
        ("tiny grazing", square_towards(DVec3::new(-1.0, 0.2, 0.1), 1.0, 0.03)),
        ("near the shading point", square_towards(DVec3::new(0.3, 0.1, 1.0), 1e-3, 1.0)),
        ("straddling the horizon, tilted", {
            let v: Vec<DVec3> = partly_below().iter().map(|&p| rot_y(rot_x(p, 20.0), 10.0)).collect();
            facing_origin(v)
        }),
        ("non-convex star", {
            let v: Vec<DVec3> = (0..16)
                .map(|i| {
                    let t = 2.0 * PI * i as f64 / 16.0;
                    let r = if i % 2 == 0 { 1.0 } else { 0.4 };
                    rot_x(DVec3::new(r * t.cos(), r * t.sin(), 0.0), 50.0) + DVec3::new(0.3, 0.5, 0.6)
                })
                .collect();
            facing_origin(v)
        }),
    ];
    for (name, v) in cases {
        let q = diffuse_quadrature(&v, false).unwrap();
        let c = contour_form_factor(&v);
        assert!(q > 0.0, "{name}: {q}");
        println!("{name}: rel {:.2e}", rel_err(q, c));
        assert!(rel_err(q, c) < 1e-9, "{name}: quadrature {q:.15e} vs contour {c:.15e}");
    }
}

#[test]
fn invariant_under_vertex_order() {
    let v = l_hexagon();
    let base = diffuse_quadrature(&v, false).unwrap();
    for shift in 1..v.len() {
        let mut s = v.clone();
        s.rotate_left(shift);
        let q = diffuse_quadrature(&s, false).unwrap();
        assert!(rel_err(q, base) < 1e-11, "shift {shift}: {q} vs {base}");
    }
    // Reversed winding: one-sided now faces away, two-sided unchanged.
    let mut r = v.clone();
    r.reverse();
    assert_eq!(diffuse_quadrature(&r, false).unwrap(), 0.0);
    let q = diffuse_quadrature(&r, true).unwrap();
    assert!(rel_err(q, base) < 1e-11, "reversed two-sided: {q} vs {base}");
}
