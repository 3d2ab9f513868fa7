//! Scene files: every shipped scene parses, the default scene shows what it should, shape
//! lights land where their transform says, and every bad input names file, line and field.

use glam::DVec3;
use polylight_render::{Scene, SceneError, Shape};
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// A small valid scene; tests append or replace lines to break it.
const BASE: &str = r#"[camera]
position = [0, 2, 6]
look_at = [0, 0.5, 0]
fov_y_deg = 40

[[material]]
name = "grey"
base_color = [0.5, 0.5, 0.5]
roughness = 0.5

[[object]]
shape = "plane"
scale = [10, 1, 10]
material = "grey"
"#;

/// 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("{needle:?} not in text")) + 1
}

/// Parses `text` as `bad.toml`, expects an error at the line containing `needle`, naming
/// `field`, with a message containing `message`.
fn expect_error(text: &str, needle: &str, field: &str, message: &str) {
    let err = Scene::parse(text, "scenes/bad.toml").expect_err("scene should be rejected");
    let shown = err.to_string();
    let line = line_of(text, needle);
    assert_eq!(err.field(), Some(field), "{shown}");
    assert_eq!(err.line(), Some(line), "{shown}");
    assert!(shown.starts_with(&format!("scenes/bad.toml:{line}: {field}: ")), "{shown}");
    assert!(shown.contains(message), "{shown:?} should mention {message:?}");
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-12
}

#[test]
fn every_scene_in_the_folder_parses_and_validates() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(!scene.lights.is_empty(), "{} has no lights", path.display());
            // Every one-sided light shines on something: some object's origin is on its lit side.
            for (i, light) in scene.lights.iter().enumerate().filter(|(_, l)| !l.two_sided) {
                let centroid = light.vertices.iter().sum::<DVec3>() / light.vertices.len() as f64;
                let lit = |o: &polylight_render::Object| (o.transform.translation - centroid).dot(light.normal()) > 0.0;
                assert!(scene.objects.iter().any(lit), "{}: light[{i}] faces away from every object", path.display());
            }
            count += 1;
        }
    }
    assert!(count >= 5, "expected default, grazing, tiny, huge and many; found {count}");
    assert_eq!(Scene::load(scenes_dir().join("many.toml")).unwrap().lights.len(), 64);
}

#[test]
fn default_scene_has_varied_lights_and_one_crossing_a_surface() {
    let scene = Scene::default_scene();
    assert_eq!(scene, Scene::load(scenes_dir().join("default.toml")).unwrap());
    let mut counts: Vec<_> = scene.lights.iter().map(|l| l.vertices.len()).collect();
    counts.sort_unstable();
    counts.dedup();
    assert!(scene.lights.len() >= 3 && counts.len() >= 3, "vertex counts {counts:?}");
    let roughness: Vec<_> = scene.materials.iter().map(|m| m.roughness).collect();
    for r in [0.1, 0.4, 0.8] {
        assert!(roughness.contains(&r), "no material of roughness {r}");
    }
    assert!(scene.materials.iter().any(|m| m.metallic == 1.0));
    // Some light has vertices strictly on both sides of some plane object.
    let crosses = scene.objects.iter().filter(|o| o.shape == Shape::Plane).any(|plane| {
        let m = plane.transform.matrix();
        let normal = m.matrix3.inverse().transpose() * DVec3::Y;
        let origin = m.translation;
        scene.lights.iter().any(|l| {
            let sides: Vec<_> = l.vertices.iter().map(|v| (*v - origin).dot(normal)).collect();
            sides.iter().any(|&s| s > 0.0) && sides.iter().any(|&s| s < 0.0)
        })
    });
    assert!(crosses, "no light crosses a surface's horizon");
}

#[test]
fn shape_lights_land_where_the_transform_says_with_the_right_winding() {
    let text = format!(
        "{BASE}
[[light]]
shape = \"rectangle\"
translation = [1, 2, 3]
rotation_deg = [90, 0, 0]
scale = [2, 0.5, 1]
intensity = 2
color = [1, 0.5, 0.25]

[[light]]   # mirrored in x: still emits toward the image of local +z
shape = \"rectangle\"
rotation_deg = [90, 0, 0]
scale = [-2, 0.5, 1]
intensity = 1

[[light]]
shape = \"polygon\"
sides = 6
intensity = 1

[[light]]
shape = \"triangle\"
rotation_deg = [0, 90, 0]
intensity = 1
two_sided = true
"
    );
    let scene = Scene::parse(&text, "t.toml").unwrap();
    let rect = &scene.lights[0];
    // local (x, y, 0) -> scale (2x, 0.5y, 0) -> Rx(90) (2x, 0, 0.5y) -> + (1, 2, 3)
    let expected = [[-1.0, 2.0, 2.5], [3.0, 2.0, 2.5], [3.0, 2.0, 3.5], [-1.0, 2.0, 3.5]].map(DVec3::from_array);
    for (v, e) in rect.vertices.iter().zip(expected) {
        assert!(close(*v, e), "{v} vs {e}");
    }
    assert!(close(rect.normal(), DVec3::NEG_Y), "faces down: {}", rect.normal());
    assert!(close(rect.radiance(), DVec3::new(2.0, 1.0, 0.5)));
    assert!(!rect.two_sided);
    assert!(close(scene.lights[1].normal(), DVec3::NEG_Y), "mirrored: {}", scene.lights[1].normal());
    let hex = &scene.lights[2];
    assert_eq!(hex.vertices.len(), 6);
    assert!(close(hex.vertices[0], DVec3::Y) && hex.vertices.iter().all(|v| (v.length() - 1.0).abs() < 1e-12));
    assert!(close(hex.normal(), DVec3::Z));
    let tri = &scene.lights[3];
    assert_eq!(tri.vertices.len(), 3);
    assert!(close(tri.normal(), DVec3::X) && tri.two_sided);
}

#[test]
fn materials_derive_diffuse_and_f0_the_gltf_way() {
    let text =
        format!("{BASE}\n[[material]]\nname = \"m\"\nbase_color = [1, 0.5, 0]\nroughness = 0.2\nmetallic = 0.5\n");
    let m = &Scene::parse(&text, "t.toml").unwrap().materials[1];
    assert!(close(m.diffuse_color(), DVec3::new(0.5, 0.25, 0.0)));
    assert!(close(m.f0(), DVec3::new(0.52, 0.27, 0.02)));
    assert!((m.alpha() - 0.04).abs() < 1e-15);
}

#[test]
fn missing_field_is_named() {
    let text = BASE.replace("roughness = 0.5\n", "");
    let err = Scene::parse(&text, "scenes/bad.toml").unwrap_err();
    let shown = err.to_string();
    assert_eq!(err.field(), Some("material[0].roughness"), "{shown}");
    assert!(shown.contains("missing field `roughness`"), "{shown}");
    let line = err.line().unwrap();
    assert!((line_of(&text, "[[material]]")..line_of(&text, "[[object]]")).contains(&line), "{shown}");
}

#[test]
fn nan_is_rejected() {
    let text =
        format!("{BASE}\n[[light]]\nvertices = [\n  [0, 1, 0],\n  [1, nan, 0],\n  [0, 1, 1],\n]\nintensity = 1\n");
    expect_error(&text, "nan", "light[0].vertices[1]", "must be finite");
    let text = BASE.replace("fov_y_deg = 40", "fov_y_deg = inf");
    expect_error(&text, "fov_y_deg", "camera.fov_y_deg", "must be finite");
}

#[test]
fn light_with_two_vertices_is_rejected() {
    let text = format!("{BASE}\n[[light]]\nintensity = 1\nvertices = [[0, 1, 0], [1, 1, 0]]\n");
    expect_error(&text, "vertices", "light[0].vertices", "needs at least 3 vertices, got 2");
}

#[test]
fn unknown_material_is_rejected() {
    let text = BASE.replace("material = \"grey\"", "material = \"gray\"");
    expect_error(&text, "\"gray\"", "object[0].material", "unknown material `gray` (defined: grey)");
}

#[test]
fn out_of_range_values_are_rejected() {
    expect_error(
        &BASE.replace("roughness = 0.5", "roughness = 1.5"),
        "roughness",
        "material[0].roughness",
        "[0, 1], got 1.5",
    );
    let metal = BASE.replace("roughness = 0.5", "roughness = 0.5\nmetallic = -0.1");
    expect_error(&metal, "metallic", "material[0].metallic", "[0, 1]");
    expect_error(&BASE.replace("= 40", "= 180"), "fov_y_deg", "camera.fov_y_deg", "(0, 180)");
}

#[test]
fn unknown_key_is_rejected() {
    let text = BASE.replace("fov_y_deg = 40", "fov_y_deg = 40\nfov = 40");
    expect_error(&text, "fov = 40", "camera.fov", "unknown field `fov`");
    let text = format!("{BASE}\n[[light]]\nshape = \"triangle\"\nintensity = 1\nradius = 2\n");
    expect_error(&text, "radius", "light[0].radius", "unknown field `radius`");
    let text = format!("{BASE}\n[[lights]]\nshape = \"triangle\"\n");
    expect_error(&text, "[[lights]]", "lights", "unknown field `lights`");
}

#[test]
fn toml_errors_inside_multi_line_values_name_the_key() {
    let text =
        format!("{BASE}\n[[light]]\nintensity = 1\nvertices = [ # [ in a comment\n  [0, 1, 0],\n  [1, \"a\", 0],\n]\n");
    expect_error(&text, "\"a\"", "light[0].vertices", "invalid type");
    let text = BASE.replace("look_at = [0, 0.5, 0]", "look_at = [0, 0.5]");
    expect_error(&text, "look_at", "camera.look_at", "invalid length 2");
}

#[test]
fn invalid_lights_are_rejected() {
    let bent = format!("{BASE}\n[[light]]\nintensity = 1\nvertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]]\n");
    expect_error(&bent, "vertices", "light[0].vertices", "not planar");
    let line = format!("{BASE}\n[[light]]\nintensity = 1\nvertices = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\n");
    expect_error(&line, "vertices", "light[0].vertices", "degenerate");
    let sides = format!("{BASE}\n[[light]]\nintensity = 1\nshape = \"polygon\"\nsides = 17\n");
    expect_error(&sides, "sides", "light[0].sides", "3 to 16, got 17");
    let neither = format!("{BASE}\n[[light]]\nintensity = 1\n");
    expect_error(&neither, "[[light]]", "light[0]", "needs `vertices");
    let negative = format!("{BASE}\n[[light]]\nshape = \"rectangle\"\nintensity = -1\n");
    expect_error(&negative, "intensity", "light[0].intensity", ">= 0");
}

#[test]
fn missing_gltf_file_names_the_path_key() {
    let text = BASE.replace("shape = \"plane\"", "shape = \"gltf\"\npath = \"no-such-file.glb\"");
    expect_error(&text, "path =", "object[0].path", "cannot read glTF `no-such-file.glb`");
}

#[test]
fn missing_file_names_the_path() {
    let path = scenes_dir().join("no-such-scene.toml");
    let err = Scene::load(&path).unwrap_err();
    assert!(matches!(err, SceneError::Read { .. }));
    assert!(err.to_string().starts_with(&format!("{}: cannot read scene file", path.display())), "{err}");
}

#[test]
fn the_crate_docs_example_parses() {
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let lines: Vec<_> =
        lib.lines().map(|l| l.strip_prefix("//!").map_or(l, |l| l.strip_prefix(' ').unwrap_or(l))).collect();
    let start = lines.iter().position(|l| *l == "```toml").unwrap() + 1;
    let end = start + lines[start..].iter().position(|l| *l == "```").unwrap();
    let scene = Scene::parse(&lines[start..end].join("\n"), "lib.rs example").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.lights.len(), 2);
    assert!(close(scene.lights[0].normal(), DVec3::NEG_Y) && close(scene.lights[1].normal(), DVec3::Z));
}
