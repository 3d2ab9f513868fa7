//! The f32 lanes of the sphere approximation (`polylight_render::simd::clipless`) against f64:
//! Cephes' `acos` and `atan` polynomials over their whole ranges, the fast edge vector against
//! the exact edge integral, and the clipped cap against `polylight::horizon`.

use glam::DVec3;
use polylight::horizon::{clipped_cap_form_factor, sphere_form_factor};
use polylight::polygon::edge_integral_exact;
use polylight_render::simd::clipless::{self, acos, atan_nonnegative, edge_vector};
use polylight_render::simd::lanes::{Lane, Lanes, V3};
use std::f64::consts::TAU;

fn lanes(v: f32) -> Lanes {
    Lanes::splat(v)
}

fn first(l: Lanes) -> f64 {
    f64::from(l.to_lanes()[0])
}

/// Cephes' single-precision `acosf` is within a few f32 ulps of pi: 1e-6 absolute bounds it
/// over [-1, 1] (the worst seen is printed).
#[test]
fn acos_is_within_a_few_ulps_over_its_range() {
    let mut worst: f64 = 0.0;
    for i in 0..=200_000 {
        let y = -1.0 + 2.0 * f64::from(i) / 200_000.0;
        let y32 = y as f32;
        let err = (first(acos(lanes(y32))) - f64::from(y32).acos()).abs();
        worst = worst.max(err);
    }
    println!("acos: worst absolute error {worst:.3e}");
    assert!(worst < 1e-6, "acos error {worst:.3e}");
}

/// `atanf` over [0, 1e6] and at +inf: within 1e-6 absolute and 3e-7 relative (f32 rounding
/// of results up to pi/2, and the polynomial's own 2^-24).
#[test]
fn atan_is_within_a_few_ulps_over_its_range() {
    let (mut worst_abs, mut worst_rel): (f64, f64) = (0.0, 0.0);
    for i in 0..=200_000 {
        // Log-spaced from 1e-6 to 1e6, and 0.
        let t = if i == 0 { 0.0 } else { 10f64.powf(-6.0 + 12.0 * f64::from(i) / 200_000.0) };
        let t32 = t as f32;
        let (got, want) = (first(atan_nonnegative(lanes(t32))), f64::from(t32).atan());
        worst_abs = worst_abs.max((got - want).abs());
        if want > 0.0 {
            worst_rel = worst_rel.max((got - want).abs() / want);
        }
    }
    let at_inf = first(atan_nonnegative(lanes(f32::INFINITY)));
    println!("atan: worst absolute {worst_abs:.3e}, relative {worst_rel:.3e}; atan(inf) = {at_inf}");
    assert!(worst_abs < 1e-6 && worst_rel < 3e-7, "atan error {worst_abs:.3e} / {worst_rel:.3e}");
    assert!((at_inf - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
}

/// A small deterministic generator (64-bit LCG, top bits), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(2.0 * self.next() - 1.0, 2.0 * self.next() - 1.0, 2.0 * self.next() - 1.0);
            if let Some(u) = v.try_normalize().filter(|_| v.length() <= 1.0) {
                return u;
            }
        }
    }
}

fn v3(v: DVec3) -> V3<Lanes> {
    V3::splat(v.as_vec3().to_array())
}

fn unlane(v: V3<Lanes>) -> DVec3 {
    DVec3::new(first(v.x), first(v.y), first(v.z))
}

/// The fast edge vector against `theta normalize(a x b) / (2 pi)`: the fit's error (the same
/// 0.75e-6 bound as the z component's, `polylight`'s fast-edge test) plus f32 rounding, in every
/// component, for random pairs of unit vectors at every angle.
#[test]
fn edge_vector_matches_the_exact_edge_integral() {
    let mut rng = Rng(7);
    let mut worst: f64 = 0.0;
    for _ in 0..100_000 {
        let (a, b) = (rng.unit(), rng.unit());
        let (a32, b32) = (a.as_vec3().as_dvec3(), b.as_vec3().as_dvec3());
        let want = edge_integral_exact(a32.normalize(), b32.normalize()) / TAU;
        let got = unlane(edge_vector(v3(a), v3(b)));
        worst = worst.max((got - want).abs().max_element());
    }
    println!("edge vector: worst component error {worst:.3e}");
    assert!(worst < 1.5e-6, "edge vector error {worst:.3e}");
}

/// The clipped cap in f32 against the core's f64 closed form, over caps of every size at
/// every elevation (wholly above, straddling, wholly below): within 2e-6 absolute (each term of
/// the straddling form is at most pi, rounded to f32, and the polynomials add 1e-6).
#[test]
fn clipped_cap_matches_the_core() {
    let mut worst: f64 = 0.0;
    for i in 0..=400 {
        let cos_theta = -1.0 + 2.0 * f64::from(i) / 400.0;
        for j in 0..=400 {
            let sin2_sigma = f64::from(j) / 400.0;
            let (c32, s32) = (cos_theta as f32, sin2_sigma as f32);
            let want = clipped_cap_form_factor(f64::from(c32), f64::from(s32));
            let got = first(clipless::clipped_cap_form_factor(lanes(c32), lanes(s32)));
            worst = worst.max((got - want).abs());
        }
    }
    let nan = first(clipless::clipped_cap_form_factor(lanes(f32::NAN), lanes(f32::NAN)));
    println!("clipped cap: worst absolute error {worst:.3e}");
    assert!(worst < 2e-6, "clipped cap error {worst:.3e}");
    assert_eq!(nan, 0.0);
}

/// `sphere_form_factor` of random vectors against the core's; zero and non-finite vectors
/// give 0. Lengths 1e-6 to 1 - 1e-4: within 2e-6 absolute, as the cap. Nearer `|f| = 1` (caps
/// filling nearly the whole sphere: lights all around the point) the cap's
/// `x = sqrt(1 / |f| - 1)` has a square-root singularity: `|f|` is known to f32's `4 eps`
/// (its dot product and square root), which moves `x` by up to `sqrt(2 * 4 eps) = 1e-3`, and
/// the result moves by at most `x`'s change over pi times the terms' slopes (each below pi): the
/// bound there is 1e-3 absolute (measured 2.2e-4).
#[test]
fn sphere_form_factor_matches_the_core() {
    let mut rng = Rng(11);
    let (mut worst, mut worst_near_one): (f64, f64) = (0.0, 0.0);
    for _ in 0..100_000 {
        let near_one = rng.next() < 0.5;
        let len = if near_one { 1.0 - 10f64.powf(-4.0 - 4.0 * rng.next()) } else { 10f64.powf(-6.0 * rng.next()) };
        let len = len.min(1.0 - 1e-4 * f64::from(u8::from(!near_one)));
        let f = (rng.unit() * len).as_vec3().as_dvec3();
        let err = (first(clipless::sphere_form_factor(v3(f))) - sphere_form_factor(f)).abs();
        if near_one {
            worst_near_one = worst_near_one.max(err);
        } else {
            worst = worst.max(err);
        }
    }
    println!("sphere form factor: worst absolute error {worst:.3e}, {worst_near_one:.3e} near |f| = 1");
    assert!(worst < 2e-6, "sphere form factor error {worst:.3e}");
    assert!(worst_near_one < 1e-3, "sphere form factor error near |f| = 1: {worst_near_one:.3e}");
    for bad in [DVec3::ZERO, DVec3::new(f64::NAN, 0.0, 1.0), DVec3::new(0.0, f64::INFINITY, 0.0)] {
        assert_eq!(first(clipless::sphere_form_factor(v3(bad))), 0.0, "{bad}");
    }
}

/// Whole polygons: `sphere_integrals` (diffuse under the identity, specular under a table
/// `M^-1`) against the core's `transformed_sphere_form_factor` for random quads and hexagons
/// above, across and below the horizon, at distances 1 to 4 from the point (so the f32 vertices
/// are well conditioned). Bound: each edge's vector within 1.5e-6 (the edge test above), the
/// cap's slope in `F` at most 3 (`tests/cpu.rs`'s sphere-mode tolerance), the cap's own 2e-6.
#[test]
fn sphere_integrals_match_the_core_on_random_polygons() {
    use polylight::LtcTable;
    use polylight::brdf::Ggx;
    use polylight::horizon::transformed_sphere_form_factor;
    use polylight::polygon::{Polygon, Sides};
    let mut rng = Rng(13);
    let mut worst: f64 = 0.0;
    let mut straddling = 0;
    for i in 0..20_000 {
        let count = if i % 2 == 0 { 4 } else { 6 };
        let centre = rng.unit() * (1.0 + 3.0 * rng.next());
        let normal = rng.unit();
        let u = normal.any_orthonormal_vector();
        let v = normal.cross(u);
        let (a, b) = (0.1 + 1.5 * rng.next(), 0.1 + 1.5 * rng.next());
        let vertices: Vec<DVec3> = (0..count)
            .map(|k| {
                let phi = TAU * k as f64 / count as f64;
                (centre + u * (a * phi.cos()) + v * (b * phi.sin())).as_vec3().as_dvec3()
            })
            .collect();
        let Ok(polygon) = Polygon::new(&vertices) else { continue };
        let alpha = 0.02 + 0.98 * rng.next();
        let cos_theta = 0.02 + 0.98 * rng.next();
        let entry = LtcTable::ggx().lookup(Ggx::new(alpha).alpha().sqrt() as f32, cos_theta as f32);
        let m_inv_lanes = entry.m_inv.map(Lanes::splat);
        let side = -(vertices.iter().copied().sum::<DVec3>() / count as f64).dot(polygon.normal());
        let orientation = Lanes::splat(if side > 0.0 { -1.0 } else { 1.0 });
        let local: Vec<V3<Lanes>> = vertices.iter().map(|p| v3(*p)).collect();
        let (diffuse, specular) = clipless::sphere_integrals(&local, m_inv_lanes, orientation);
        let want_diffuse = transformed_sphere_form_factor(&polygon, Sides::Two, glam::DMat3::IDENTITY);
        let want_specular = transformed_sphere_form_factor(&polygon, Sides::Two, entry.m_inv_matrix());
        let bound = 3.0 * count as f64 * 1.5e-6 + 2e-6;
        let err = (first(diffuse) - want_diffuse).abs().max((first(specular) - want_specular).abs());
        assert!(
            err <= bound,
            "polygon {i}: diffuse {} vs {want_diffuse}, specular {} vs {want_specular}",
            first(diffuse),
            first(specular)
        );
        worst = worst.max(err / bound);
        straddling += usize::from(vertices.iter().any(|p| p.z < 0.0) && vertices.iter().any(|p| p.z > 0.0));
    }
    println!("polygons: worst error / bound {worst:.3e}; {straddling} straddling the horizon");
    assert!(straddling > 1000, "{straddling} straddling polygons");
}
