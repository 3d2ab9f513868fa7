//! The CPU renderer's sphere-approximation mode (`render_cpu_with(.., Horizon::SphereApproximation)`)
//! against `shade_point_with` per pixel, and the mode through the visibility cache.

use glam::DVec3;
use polylight::{Horizon, LtcTable};
use polylight_render::cpu::shade_point_with;
use polylight_render::{
    CameraRays, HdrImage, Scene, SceneGeometry, VisibilityCache, render_cpu, render_cpu_reusing_with, render_cpu_with,
};

const W: u32 = 160;
const H: u32 = 90;

/// The scene's summed radiance over every light and channel: every integral is in [0, 1] and
/// every albedo and diffuse colour at most 1, so it bounds a pixel.
fn radiance_bound(scene: &Scene) -> f64 {
    let polygons: f64 = scene.lights.iter().map(|l| l.radiance().element_sum()).sum();
    let shapes: f64 = scene.shape_lights.iter().map(|l| l.radiance().element_sum()).sum();
    2.0 * (polygons + shapes)
}

/// Checks `image` against `shade_point_with(.., SphereApproximation)` at every pixel: the lanes
/// compute the scalar path's f64 formulas, so they differ by the f32 output's rounding (the
/// `1e-6` relative term) and the lanes' own rounding, amplified at most 1e-9 relative to the
/// integral's range (`tests/simd_shapes.rs`'s bound for the clipped cap and `wide`'s `atan2`),
/// here times the scene's radiance bound. Misses are black in both. Returns the pixels lit.
fn check_against_scalar(scene: &Scene, image: &HdrImage) -> usize {
    let rays = CameraRays::new(&scene.camera, W, H);
    let geometry = SceneGeometry::new(scene);
    let floor = 1e-9 * radiance_bound(scene);
    let mut lit = 0;
    for y in 0..H {
        for x in 0..W {
            let got = DVec3::from_array(image.pixel(x, y).map(f64::from));
            let ray = rays.ray(x, y);
            let want = geometry.intersect(&ray).map_or(DVec3::ZERO, |hit| {
                shade_point_with(scene, LtcTable::ggx(), &hit, ray.origin, Horizon::SphereApproximation)
            });
            let tol = want.abs() * 1e-6 + DVec3::splat(floor);
            assert!((got - want).abs().cmple(tol).all(), "pixel ({x}, {y}): {got} vs {want}, tolerance {tol}");
            lit += usize::from(want.max_element() > 0.01);
        }
    }
    lit
}

/// Pixels where the two images differ by more than 1% of the brighter.
fn differing_pixels(a: &HdrImage, b: &HdrImage) -> usize {
    let value = |p: [f32; 3]| DVec3::from_array(p.map(f64::from));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(p, q)| {
            let (p, q) = (value(**p), value(**q));
            (p - q).abs().max_element() > 0.01 * p.max(q).max_element().max(1e-3)
        })
        .count()
}

#[test]
fn sphere_mode_matches_shade_point_with_on_the_default_scene() {
    let scene = Scene::default_scene();
    let sphere = render_cpu_with(&scene, W, H, Horizon::SphereApproximation);
    assert_eq!(sphere.non_finite_pixels, 0);
    let lit = check_against_scalar(&scene, &sphere.image);
    assert!(lit > (W * H / 2) as usize, "{lit} lit pixels");
    // The default scene has a light partly below a surface's horizon: the modes must differ
    // there (the approximation is not exact), and agree elsewhere.
    let exact = render_cpu(&scene, W, H);
    let differ = differing_pixels(&exact.image, &sphere.image);
    assert!(differ > 0, "the sphere approximation gave the exact image");
    assert!(differ < (W * H / 2) as usize, "{differ} pixels differ by more than 1%");
    println!("{differ} of {} pixels differ by more than 1% between the modes", W * H);
}

#[test]
fn sphere_mode_matches_shade_point_with_on_the_shapes_scene() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shapes.toml");
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let sphere = render_cpu_with(&scene, W, H, Horizon::SphereApproximation);
    assert_eq!(sphere.non_finite_pixels, 0);
    let lit = check_against_scalar(&scene, &sphere.image);
    assert!(lit > (W * H / 2) as usize, "{lit} lit pixels");
}

/// Switching modes through one cache (kept rays, kept hits) gives each mode's fresh image, bit
/// for bit: the clip mode keeps no hits, the sphere mode needs them, so the switch recasts.
#[test]
fn switching_modes_through_the_cache_gives_the_fresh_images() {
    let scene = Scene::default_scene();
    let fresh_clip = render_cpu_with(&scene, W, H, Horizon::Clip);
    let fresh_sphere = render_cpu_with(&scene, W, H, Horizon::SphereApproximation);
    assert_eq!(fresh_clip.image, render_cpu(&scene, W, H).image);
    let mut cache = VisibilityCache::default();
    for horizon in [Horizon::Clip, Horizon::SphereApproximation, Horizon::Clip, Horizon::SphereApproximation] {
        let render = render_cpu_reusing_with(&scene, W, H, &mut cache, horizon);
        let want = if horizon == Horizon::Clip { &fresh_clip } else { &fresh_sphere };
        assert_eq!(render.image, want.image, "{horizon:?}");
        cache.recycle(render.image);
    }
}
