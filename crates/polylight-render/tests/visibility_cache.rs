//! `render_cpu_reusing`: stored visibility is reshaded only while it shows the view, the
//! geometry kept only while the objects and meshes are those it was built from, and the image
//! is always `render_cpu`'s, bit for bit.

use glam::DVec3;
use polylight_render::{HdrImage, Scene, VisibilityCache, render_cpu, render_cpu_reusing};
use std::path::Path;

const SIZE: (u32, u32) = (96, 54);

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes").join(name);
    Scene::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `scene` through `cache`; checks the image against `render_cpu` and that the rows
/// were reused exactly when `expect_reuse`; then gives the image back to the cache filled with
/// NaN, so the next render must overwrite every pixel of it (or, at another size, ignore it).
fn check(cache: &mut VisibilityCache, scene: &Scene, size: (u32, u32), expect_reuse: bool, what: &str) {
    let mut got = render_cpu_reusing(scene, size.0, size.1, &polylight::ShadingOptions::default(), cache);
    assert_eq!(cache.reused(), expect_reuse, "{what}: reused {}", cache.reused());
    assert!(
        got == render_cpu(scene, size.0, size.1, &polylight::ShadingOptions::default()),
        "{what}: the image is not render_cpu's"
    );
    got.image.pixels.fill([f32::NAN; 3]);
    cache.recycle(got.image);
}

#[test]
fn light_and_material_edits_reuse_visibility_and_view_edits_recast() {
    // The default scene (polygon lights only), shapes.toml (its shape lights and textured
    // quad shade from the kept f64 hits) and mesh.toml (glTF meshes).
    for name in ["default.toml", "shapes.toml", "mesh.toml"] {
        let mut scene = scene(name);
        let mut cache = VisibilityCache::new();
        check(&mut cache, &scene, SIZE, false, &format!("{name}: first render"));
        check(&mut cache, &scene, SIZE, true, &format!("{name}: unchanged"));
        // Lights and materials: reshaded from the stored rows.
        scene.lights[0].intensity *= 1.7;
        scene.lights[0].color = DVec3::new(0.2, 0.9, 0.4);
        scene.lights.pop();
        scene.materials[0].roughness = 0.81;
        scene.materials[0].base_color = DVec3::new(0.9, 0.1, 0.1);
        check(&mut cache, &scene, SIZE, true, &format!("{name}: lights and a material edited"));
        scene.camera.exposure_ev += 1.5;
        check(&mut cache, &scene, SIZE, true, &format!("{name}: exposure changed"));
        // What visibility depends on: cast again.
        scene.camera.position += DVec3::new(0.05, 0.02, 0.0);
        check(&mut cache, &scene, SIZE, false, &format!("{name}: camera moved"));
        let other = (scene.objects[0].material + 1) % scene.materials.len();
        scene.objects[0].material = other;
        check(&mut cache, &scene, SIZE, false, &format!("{name}: an object's material swapped"));
        check(&mut cache, &scene, (SIZE.0 + 8, SIZE.1), false, &format!("{name}: resized"));
        if let Some(mesh) = scene.meshes.first_mut() {
            // Every vertex of the first mesh moved: its BVH must be built again.
            mesh.positions.iter_mut().for_each(|p| *p *= 1.3);
            check(&mut cache, &scene, (SIZE.0 + 8, SIZE.1), false, &format!("{name}: a mesh grew"));
        }
        cache.forget();
        check(&mut cache, &scene, (SIZE.0 + 8, SIZE.1), false, &format!("{name}: forgotten"));
        cache.clear();
        check(&mut cache, &scene, (SIZE.0 + 8, SIZE.1), false, &format!("{name}: cleared"));
    }
}

/// Recycled images (NaN-filled by `check`) are overwritten where the polygon kernel has no
/// light: only shape lights and textured quads, and no light at all.
#[test]
fn recycled_images_are_overwritten_without_kernel_lights() {
    let mut shapes = scene("shapes.toml");
    shapes.lights.retain(|l| l.texture.is_some());
    let mut dark = scene("default.toml");
    dark.lights.clear();
    dark.shape_lights.clear();
    for (what, scene) in [("shape lights and textured quads", &shapes), ("no light", &dark)] {
        let mut cache = VisibilityCache::new();
        check(&mut cache, scene, SIZE, false, &format!("{what}: first render"));
        check(&mut cache, scene, SIZE, true, &format!("{what}: into the recycled image"));
        cache.forget();
        check(&mut cache, scene, SIZE, false, &format!("{what}: forgotten, into the recycled image"));
    }
    // An image whose pixels do not match its size is not written into.
    let scene = scene("default.toml");
    let mut cache = VisibilityCache::new();
    let pixels = vec![[f32::NAN; 3]; (SIZE.0 * (SIZE.1 + 1)) as usize];
    cache.recycle(HdrImage { width: SIZE.0, height: SIZE.1, pixels });
    let got = render_cpu_reusing(&scene, SIZE.0, SIZE.1, &polylight::ShadingOptions::default(), &mut cache);
    assert!(
        got == render_cpu(&scene, SIZE.0, SIZE.1, &polylight::ShadingOptions::default()),
        "an inconsistent recycled image was used"
    );
}

#[test]
fn rows_cast_without_hits_are_cast_again_when_a_shape_light_appears() {
    let mut scene = scene("shapes.toml");
    let shape_lights = std::mem::take(&mut scene.shape_lights);
    scene.lights.retain(|l| l.texture.is_none());
    let mut cache = VisibilityCache::new();
    check(&mut cache, &scene, SIZE, false, "polygon lights only");
    scene.shape_lights = shape_lights;
    check(&mut cache, &scene, SIZE, false, "shape lights added");
    check(&mut cache, &scene, SIZE, true, "unchanged");
}

#[test]
fn an_empty_image_is_empty() {
    let mut cache = VisibilityCache::new();
    let scene = Scene::default_scene();
    for size in [(0, 0), (0, 5), (5, 0)] {
        let render = render_cpu_reusing(&scene, size.0, size.1, &polylight::ShadingOptions::default(), &mut cache);
        assert_eq!(render.image.pixels.len(), 0, "{size:?}");
    }
}
