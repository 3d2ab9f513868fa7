//! The shape-light lanes (`polylight_render::simd::{line, ellipse, sphere, horizon}`) against the
//! core's f64 functions (`polylight::shape`, `polylight::horizon`) on random configurations, lane
//! by lane.
//!
//! Both compute the same f64 formulas; they differ only in rounding: the lanes' trig-free Jacobi
//! rotation (the core takes `0.5 atan2`), `wide`'s `atan`/`acos` (a few ulps, against libm's
//! one), and the order of a few products. Those 1e-16-relative differences are amplified by the
//! conditioning of each step: the condition number of `M^-1` (up to about 1e3 for the shipped
//! table's narrowest lobes), the Newton root's stop at 1e-15 relative, and the clipped cap's
//! cancellation for caps just touching the horizon. Hence the tolerance `TOL` below, relative
//! to the integral's size (each integral is in `[0, 1]`) plus a floor for results near 0.

use glam::{DMat3, DVec3};
use polylight::horizon::{clipped_cap_form_factor, sphere_form_factor};
use polylight::polygon::Sides;
use polylight::shape::{Ellipse, Sphere, Tube, line::line_integral};
use polylight::{LtcTable, SpecularLobe};
use polylight_render::simd::ellipse::ellipse_integrate;
use polylight_render::simd::horizon as lanes_horizon;
use polylight_render::simd::lanes64::{D, D3, LANES64, M3};
use polylight_render::simd::line::{TubeLanes, line_integral as lanes_line, tube_integrate};
use polylight_render::simd::sphere::sphere_integrate;

/// Relative tolerance (module docs): 1e-16 rounding times the amplifications above. The worst
/// seen on these configurations (printed by each test) is 2.2e-10 (line integral: the core's
/// antiderivative differenced at the two ends, two `atan`s that cancel), 4e-12 for ellipses and
/// spheres.
const TOL: f64 = 1e-9;

/// A small deterministic generator (64-bit LCG, top bits), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn vec(&mut self, scale: f64) -> DVec3 {
        DVec3::new(self.range(-scale, scale), self.range(-scale, scale), self.range(-scale, scale))
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.vec(1.0);
            if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }
    /// A lobe's `M^-1` from the shipped table (random roughness and view), or the identity.
    fn m_inv(&mut self) -> DMat3 {
        if self.next() < 0.2 {
            return DMat3::IDENTITY;
        }
        let alpha = self.range(0.02, 1.0);
        let cos = self.range(0.02, 1.0);
        let view = DVec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
        SpecularLobe::unit(LtcTable::ggx(), alpha, view).0.m_inv
    }
    /// A point above or near the horizon, 0.3 to 5 away.
    fn position(&mut self) -> DVec3 {
        let d = self.unit() * self.range(0.3, 5.0);
        DVec3::new(d.x, d.y, d.z.abs() * 1.5 - 0.5)
    }
}

/// Runs `case` for `count` batches of four lanes, compares each lane to the core's value and
/// returns the worst error / tolerance; also asserts that a fair share of lanes is non-zero.
fn check(name: &str, count: usize, mut case: impl FnMut(&mut Rng) -> ([f64; LANES64], [f64; LANES64])) {
    let mut rng = Rng(0x5eed_0000 + name.len() as u64);
    let (mut worst, mut lit) = (0.0f64, 0);
    for i in 0..count {
        let (got, want) = case(&mut rng);
        for l in 0..LANES64 {
            let err = (got[l] - want[l]).abs();
            let tol = TOL * want[l].abs().max(1e-6);
            assert!(
                got[l].is_finite() && err <= tol,
                "{name} batch {i} lane {l}: lanes {} vs core {}",
                got[l],
                want[l]
            );
            worst = worst.max(err / tol);
            lit += usize::from(want[l] > 1e-6);
        }
    }
    println!("{name}: worst error / tolerance {worst:.3e}, {lit} of {} lanes lit", count * LANES64);
    assert!(lit > count * LANES64 / 4, "{name}: only {lit} lanes lit");
}

fn lanes(values: [DVec3; LANES64]) -> D3 {
    D3::from_lanes(values)
}

#[test]
fn clipped_cap_lanes_match_the_core() {
    check("clipped cap", 500, |rng| {
        let cos: [f64; 4] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let sin2: [f64; 4] = std::array::from_fn(|l| if l == 3 { 1.0 } else { rng.next().powi(2) });
        let got = lanes_horizon::clipped_cap_form_factor(D::new(cos), D::new(sin2)).to_array();
        (got, std::array::from_fn(|l| clipped_cap_form_factor(cos[l], sin2[l])))
    });
}

#[test]
fn sphere_form_factor_lanes_match_the_core() {
    check("sphere form factor", 500, |rng| {
        let f: [DVec3; 4] = std::array::from_fn(|l| if l == 3 { DVec3::ZERO } else { rng.unit() * rng.next() });
        let got = lanes_horizon::sphere_form_factor(lanes(f)).to_array();
        (got, f.map(sphere_form_factor))
    });
}

#[test]
fn line_integral_lanes_match_the_core() {
    check("line integral", 1000, |rng| {
        let m: [DMat3; 4] = std::array::from_fn(|_| rng.m_inv());
        let p0: [DVec3; 4] = std::array::from_fn(|_| rng.position());
        let p1: [DVec3; 4] = std::array::from_fn(|l| p0[l] + rng.unit() * rng.range(0.1, 3.0));
        let got = lanes_line(lanes(p0), lanes(p1), &M3::from_lanes(m)).to_array();
        // Units 1 / length: scaled by the distance to the segment, it is a solid-angle density.
        let scale: [f64; 4] = std::array::from_fn(|l| p0[l].length().min(p1[l].length()));
        let want = std::array::from_fn(|l| line_integral(p0[l], p1[l], m[l]) * scale[l]);
        (std::array::from_fn(|l| got[l] * scale[l]), want)
    });
}

#[test]
fn ellipse_lanes_match_the_core() {
    check("ellipse", 1000, |rng| {
        let m: [DMat3; 4] = std::array::from_fn(|_| rng.m_inv());
        let two_sided = rng.next() < 0.5;
        let sides = if two_sided { Sides::Two } else { Sides::One };
        let e: [Ellipse; 4] = std::array::from_fn(|_| {
            loop {
                let (c, u, v) = (rng.position(), rng.vec(1.0), rng.vec(1.0));
                if let Ok(e) = Ellipse::new(c, u, v, sides) {
                    break e;
                }
            }
        });
        let got = ellipse_integrate(
            lanes(e.map(|e| e.center())),
            lanes(e.map(|e| e.axis_u())),
            lanes(e.map(|e| e.axis_v())),
            two_sided,
            &M3::from_lanes(m),
        )
        .to_array();
        (got, std::array::from_fn(|l| e[l].integrate(m[l])))
    });
}

#[test]
fn sphere_lanes_match_the_core() {
    check("sphere", 1000, |rng| {
        let identity = rng.next() < 0.3;
        let m: [DMat3; 4] = std::array::from_fn(|_| if identity { DMat3::IDENTITY } else { rng.m_inv() });
        let radius = rng.range(0.05, 1.0);
        // One lane in four inside or on the sphere.
        let s: [Sphere; 4] = std::array::from_fn(|l| {
            let c = if l == 3 { rng.unit() * radius * rng.next() } else { rng.position() };
            Sphere::new(c, radius).unwrap()
        });
        let got = sphere_integrate(lanes(s.map(|s| s.center())), radius, &M3::from_lanes(m), identity).to_array();
        (got, std::array::from_fn(|l| s[l].integrate(m[l])))
    });
}

#[test]
fn tube_lanes_match_the_core() {
    check("tube", 1000, |rng| {
        let m: [DMat3; 4] = std::array::from_fn(|_| rng.m_inv());
        let radius = rng.range(0.01, 0.2);
        let t: [Tube; 4] = std::array::from_fn(|_| {
            let p0 = rng.position();
            Tube::new(p0, p0 + rng.unit() * rng.range(0.2, 3.0), radius, true).unwrap()
        });
        let end = |k: usize| {
            let disks = t.map(|t| t.end_disks()[k]);
            (lanes(disks.map(|d| d.center())), lanes(disks.map(|d| d.axis_u())), lanes(disks.map(|d| d.axis_v())))
        };
        let tube =
            TubeLanes { p0: lanes(t.map(|t| t.p0())), p1: lanes(t.map(|t| t.p1())), radius, ends: [end(0), end(1)] };
        let got = tube_integrate(&tube, &M3::from_lanes(m)).to_array();
        (got, std::array::from_fn(|l| t[l].integrate(m[l])))
    });
}

/// [`shade_shape_row`] (the per-point set-up in lanes, then every shape light) against the scalar
/// `shade_point_scalar_only` at random points of `scenes/shapes.toml`'s lights: rows of odd
/// lengths with misses, views below the horizon and random normals and materials. Within `TOL`
/// relative (the lanes' rounding, above) plus 1e-12 absolute for black points.
#[test]
fn shape_row_matches_the_scalar_shading() {
    use polylight_render::cpu::shade_point_scalar_only;
    use polylight_render::simd::{LaneShapeLight, MaterialTables, ShapeMaterials, shade_shape_row};
    use polylight_render::{Hit, Scene};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shapes.toml");
    let mut scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    // Only the shape lights: the textured quad is not the lanes' business.
    scene.lights.clear();
    let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
    let materials = ShapeMaterials::new(&scene.materials);
    let lights: Vec<LaneShapeLight> = scene.shape_lights.iter().map(LaneShapeLight::new).collect();
    let eye = scene.camera.position;
    let mut rng = Rng(7);
    let (mut lit, mut black, mut worst) = (0, 0, 0.0f64);
    for len in [1usize, 5, 8, 13, 29] {
        for _ in 0..20 {
            let hits: Vec<Option<Hit>> = (0..len)
                .map(|_| {
                    (rng.next() > 0.15).then(|| Hit {
                        t: 1.0,
                        position: DVec3::new(rng.range(-3.0, 3.0), rng.range(0.0, 2.5), rng.range(-2.5, 2.5)),
                        normal: rng.unit(),
                        material: (rng.next() * scene.materials.len() as f64) as usize % scene.materials.len(),
                    })
                })
                .collect();
            let mut out = vec![DVec3::splat(0.25); len];
            shade_shape_row(&hits, eye, &tables, &materials, &lights, &mut out);
            for (k, hit) in hits.iter().enumerate() {
                let want = DVec3::splat(0.25)
                    + hit.as_ref().map_or(DVec3::ZERO, |h| {
                        shade_point_scalar_only(&scene, &polylight::ShadingOptions::default(), h, eye)
                    });
                let err = (out[k] - want).abs().max_element();
                let tol = TOL * (want - DVec3::splat(0.25)).abs().max_element() + 1e-12;
                assert!(err <= tol, "row of {len}, point {k} ({hit:?}): lanes {} vs scalar {want}", out[k]);
                worst = worst.max(err / tol);
                lit += usize::from(want.max_element() > 0.26);
                black += usize::from(hit.is_some() && want == DVec3::splat(0.25));
            }
        }
    }
    println!("shape row: worst error / tolerance {worst:.3e}, {lit} lit, {black} black hits");
    assert!(lit > 300 && black > 50, "{lit} lit, {black} black hits");
}
