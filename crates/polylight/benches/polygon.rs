//! Polygon integrations per second: the diffuse form factor and the LTC specular integral for
//! an unclipped quad, a quad straddling the horizon and an unclipped 8-gon, plus the edge
//! integral (exact vs fast) per edge; the specular integral also with the sphere approximation
//! in place of horizon clipping, and the whole specular (lookup and integral) in each
//! [`SpecularMode`]: the table's, per-light Fresnel, Fresnel and lobe per light.
//!
//! Each iteration integrates a batch of [`BATCH`] shading points, each with its own jittered
//! light and (for the specular lobe) its own view and roughness, so nothing is constant-folded.

use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime};
use glam::DVec3;
use polylight::polygon::{self, Contour, clip_to_upper_hemisphere, edge_integral_exact, edge_integral_fast};
use polylight::{Horizon, LtcTable, Polygon, Sides, SpecularLobe, SpecularMode, specular_with};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use std::time::Duration;

/// Shading points (or edges) per iteration.
const BATCH: usize = 1024;

/// The light shapes benchmarked.
#[derive(Clone, Copy)]
enum Shape {
    /// A unit square 2 above the surface, facing down: entirely above the horizon.
    Quad,
    /// A vertical 1 x 1.3 rectangle at x = 1.5, from z = -0.5 to 0.8: clipped by the horizon.
    QuadClipped,
    /// A regular octagon of radius 0.7, 1.5 above the surface, slightly tilted.
    Octagon,
}

impl Shape {
    const ALL: [(Self, &'static str); 3] =
        [(Self::Quad, "quad"), (Self::QuadClipped, "quad_clipped"), (Self::Octagon, "octagon")];

    /// The light for one shading point, jittered by `rng`, facing the origin.
    fn polygon(self, rng: &mut Pcg64) -> Polygon {
        let jitter = DVec3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.1..0.1));
        let vertices: Vec<DVec3> = match self {
            Self::Quad => [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
                .iter()
                .map(|&(x, y)| DVec3::new(x, y, 2.0) + jitter)
                .collect(),
            Self::QuadClipped => [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.8), (-0.5, 0.8)]
                .iter()
                .map(|&(y, z)| DVec3::new(1.5, y, z) + jitter)
                .collect(),
            Self::Octagon => (0..8)
                .map(|k| {
                    let phi = std::f64::consts::TAU * k as f64 / 8.0;
                    let (x, y) = (0.7 * phi.cos(), 0.7 * phi.sin());
                    DVec3::new(x, y, 1.5 + 0.2 * x) + jitter
                })
                .collect(),
        };
        let polygon = Polygon::new(&vertices).expect("valid light");
        // Wind it so that the origin is on the emitting side.
        let polygon = if polygon.origin_side() > 0.0 {
            polygon
        } else {
            let reversed: Vec<DVec3> = vertices.iter().rev().copied().collect();
            Polygon::new(&reversed).expect("valid light")
        };
        let mut clipped = Contour::new();
        clip_to_upper_hemisphere(polygon.vertices(), &mut clipped);
        let straddles = clipped.points() != polygon.vertices();
        assert_eq!(straddles, matches!(self, Self::QuadClipped), "horizon clipping as intended");
        polygon
    }
}

/// A random unit local view with `cos theta` in [0.05, 1] and any azimuth.
fn random_view(rng: &mut Pcg64) -> DVec3 {
    let cos_theta: f64 = rng.random_range(0.05..1.0);
    let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

fn configure(group: &mut BenchmarkGroup<'_, WallTime>) {
    group
        .throughput(Throughput::Elements(BATCH as u64))
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
}

fn bench_diffuse(c: &mut Criterion) {
    let mut group = c.benchmark_group("polygon/diffuse_form_factor");
    configure(&mut group);
    for (shape, name) in Shape::ALL {
        let mut rng = Pcg64::seed_from_u64(1);
        let lights: Vec<Polygon> = (0..BATCH).map(|_| shape.polygon(&mut rng)).collect();
        assert!(lights.iter().all(|p| polygon::form_factor(p, Sides::One) > 0.0));
        group.bench_function(name, |b| {
            b.iter(|| {
                let lights = black_box(&lights);
                let mut sum = 0.0;
                for light in lights {
                    sum += polygon::form_factor(light, Sides::One);
                }
                black_box(sum)
            });
        });
    }
    group.finish();
}

fn bench_specular(c: &mut Criterion) {
    let table = LtcTable::ggx();
    let mut group = c.benchmark_group("polygon/specular_ltc");
    configure(&mut group);
    for (shape, name) in Shape::ALL {
        let mut rng = Pcg64::seed_from_u64(2);
        let points: Vec<(SpecularLobe, Polygon)> = (0..BATCH)
            .map(|_| {
                let roughness: f64 = rng.random_range(0.1..1.0);
                let lobe = SpecularLobe::new(table, roughness * roughness, 0.04, random_view(&mut rng));
                (lobe, shape.polygon(&mut rng))
            })
            .collect();
        group.bench_function(name, |b| {
            b.iter(|| {
                let points = black_box(&points);
                let mut sum = 0.0;
                for (lobe, light) in points {
                    sum += lobe.integrate(light, Sides::One);
                }
                black_box(sum)
            });
        });
        // The same with the sphere approximation in place of both clips.
        group.bench_function(format!("{name}_sphere_approximation"), |b| {
            b.iter(|| {
                let points = black_box(&points);
                let mut sum = 0.0;
                for (lobe, light) in points {
                    sum += lobe.integrate_with(light, Sides::One, Horizon::SphereApproximation);
                }
                black_box(sum)
            });
        });
    }
    group.finish();
}

fn bench_shade(c: &mut Criterion) {
    let table = LtcTable::ggx();
    let mut group = c.benchmark_group("polygon/shade_full");
    configure(&mut group);
    // The whole per-point cost: table lookup, view rotation, specular and diffuse integrals.
    for (shape, name) in Shape::ALL {
        let mut rng = Pcg64::seed_from_u64(3);
        let points: Vec<(f64, DVec3, Polygon)> = (0..BATCH)
            .map(|_| {
                let roughness: f64 = rng.random_range(0.1..1.0);
                (roughness * roughness, random_view(&mut rng), shape.polygon(&mut rng))
            })
            .collect();
        group.bench_function(name, |b| {
            b.iter(|| {
                let points = black_box(&points);
                let mut sum = 0.0;
                for (alpha, view, light) in points {
                    let s = polylight::shade(table, *alpha, 0.04, *view, light, Sides::One);
                    sum += s.specular + s.diffuse;
                }
                black_box(sum)
            });
        });
    }
    group.finish();
}

fn bench_specular_mode(c: &mut Criterion) {
    let table = LtcTable::ggx();
    let mut group = c.benchmark_group("polygon/specular_mode");
    configure(&mut group);
    // Lookup and specular integral per point; the per-light modes add the direction, the
    // Schlick weight and (for the lobe) a GGX evaluation and an LTC density per light.
    for (shape, name) in Shape::ALL {
        let mut rng = Pcg64::seed_from_u64(4);
        let points: Vec<(f64, DVec3, Polygon)> = (0..BATCH)
            .map(|_| {
                let roughness: f64 = rng.random_range(0.1..1.0);
                (roughness * roughness, random_view(&mut rng), shape.polygon(&mut rng))
            })
            .collect();
        for mode in [SpecularMode::TABLE, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT] {
            group.bench_function(format!("{name}_{mode}"), |b| {
                b.iter(|| {
                    let points = black_box(&points);
                    let mut sum = 0.0;
                    for (alpha, view, light) in points {
                        sum += specular_with(table, *alpha, 0.04, *view, light, Sides::One, mode);
                    }
                    black_box(sum)
                });
            });
        }
    }
    group.finish();
}

fn bench_edge(c: &mut Criterion) {
    let mut group = c.benchmark_group("polygon/edge_integral");
    configure(&mut group);
    // Edges as a clipped light's contour has them: unit vertices 0 to about 100 degrees apart.
    let mut rng = Pcg64::seed_from_u64(4);
    let unit = |rng: &mut Pcg64| {
        DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.0..1.0))
            .normalize_or(DVec3::Z)
    };
    let edges: Vec<(DVec3, DVec3)> = (0..BATCH)
        .map(|_| {
            let a = unit(&mut rng);
            let b = (a + unit(&mut rng) * rng.random_range(0.05..1.2)).normalize();
            (a, b)
        })
        .collect();
    group.bench_function("exact", |b| {
        b.iter(|| {
            let edges = black_box(&edges);
            let mut sum = DVec3::ZERO;
            for &(a, b) in edges {
                sum += edge_integral_exact(a, b);
            }
            black_box(sum)
        });
    });
    group.bench_function("fast", |b| {
        b.iter(|| {
            let edges = black_box(&edges);
            let mut sum = DVec3::ZERO;
            for &(a, b) in edges {
                sum += edge_integral_fast(a, b);
            }
            black_box(sum)
        });
    });
    group.finish();
}

criterion_group!(benches, bench_diffuse, bench_specular, bench_shade, bench_specular_mode, bench_edge);
criterion_main!(benches);
