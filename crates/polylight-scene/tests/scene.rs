//! Scene files: every shipped scene parses, the default scene shows what it should, shape
//! lights land where their transform says, and every bad input names file, line and field.

use glam::DVec3;
use polylight_scene::{ObjectShape, Scene, SceneError};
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
                let lit = |o: &polylight_scene::Object| (o.transform.translation - centroid).dot(light.normal()) > 0.0;
                assert!(scene.objects.iter().any(lit), "{}: light[{i}] faces away from every object", path.display());
            }
            count += 1;
        }
    }
    assert!(count >= 5, "expected default, grazing, tiny, huge and many; found {count}");
    assert_eq!(Scene::load(scenes_dir().join("many.toml")).unwrap().lights.len(), 64);
}

#[test]
fn built_in_default_scene_is_the_repository_one() {
    // The crate ships its own copy (a packaged crate cannot include files outside its folder).
    let shipped = std::fs::read_to_string(scenes_dir().join("default.toml")).unwrap();
    assert_eq!(
        polylight_scene::scene::DEFAULT_SCENE_TOML,
        shipped,
        "crates/polylight-scene/scenes/default.toml must be a copy of scenes/default.toml"
    );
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
    let crosses = scene.objects.iter().filter(|o| o.shape == ObjectShape::Plane).any(|plane| {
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
    let text = format!("{BASE}\n[[light]]\nshape = \"triangle\"\nintensity = 1\nwidth = 2\n");
    expect_error(&text, "width", "light[0].width", "unknown field `width`");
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

/// A scene with one `[[light]]` table of `body` appended to [`BASE`].
fn with_light(body: &str) -> String {
    format!("{BASE}\n[[light]]\nintensity = 1\n{body}\n")
}

#[test]
fn shape_lights_parse_into_world_space_shapes() {
    use polylight::shape::Shape as CoreShape;
    let text = format!(
        "{}{}{}{}",
        with_light(
            "shape = \"tube\"\np0 = [-1, 2, 0]\np1 = [1, 2, 0]\nradius = 0.05\ncaps = true\ncolor = [1, 0.5, 0.25]"
        ),
        "\n[[light]]\nshape = \"disk\"\ncenter = [0, 2, 1]\nnormal = [0, -1, 0]\nradius = 0.3\nintensity = 2\n",
        "\n[[light]]\nshape = \"ellipse\"\ncenter = [0, 1, -1]\naxis_u = [0.5, 0, 0]\naxis_v = [0, 0.2, 0]\n\
         two_sided = true\nintensity = 3\n",
        "\n[[light]]\nshape = \"sphere\"\ncenter = [2, 1, 0]\nradius = 0.25\nintensity = 4\n\
         \n[[light]]\nshape = \"triangle\"\nintensity = 1\n",
    );
    let scene = Scene::parse(&text, "t.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.lights.len(), 1, "only the triangle is a polygon light");
    assert_eq!(scene.shape_lights.len(), 4);
    let [tube, disk, ellipse, sphere] = &scene.shape_lights[..] else { unreachable!() };
    let CoreShape::Tube(t) = tube.shape else { panic!("{tube:?}") };
    assert!(close(t.p0(), DVec3::new(-1.0, 2.0, 0.0)) && close(t.p1(), DVec3::new(1.0, 2.0, 0.0)));
    assert!(t.caps() && (t.radius() - 0.05).abs() < 1e-15);
    assert!(close(tube.radiance(), DVec3::new(1.0, 0.5, 0.25)));
    let CoreShape::Ellipse(d) = disk.shape else { panic!("{disk:?}") };
    assert!(close(d.axis_u().cross(d.axis_v()).normalize(), DVec3::NEG_Y), "emits toward normal");
    assert!((d.axis_u().length() - 0.3).abs() < 1e-12 && d.sides() == polylight::Sides::One);
    let CoreShape::Ellipse(e) = ellipse.shape else { panic!("{ellipse:?}") };
    assert!(close(e.axis_u(), DVec3::new(0.5, 0.0, 0.0)) && e.sides() == polylight::Sides::Two);
    let CoreShape::Sphere(s) = sphere.shape else { panic!("{sphere:?}") };
    assert!(close(s.center(), DVec3::new(2.0, 1.0, 0.0)) && sphere.intensity == 4.0);
}

#[test]
fn invalid_shape_lights_name_the_field() {
    let tube = "shape = \"tube\"\np0 = [0, 1, 0]\np1 = [1, 1, 0]";
    expect_error(&with_light(&format!("{tube}\nradius = 0")), "radius", "light[0].radius", "finite and positive");
    expect_error(&with_light(&format!("{tube}\nradius = nan")), "radius", "light[0].radius", "must be finite");
    expect_error(
        &with_light("shape = \"tube\"\np0 = [0, 1, 0]\np1 = [0, 1, 0]\nradius = 0.1"),
        "p1 =",
        "light[0].p1",
        "no length",
    );
    expect_error(
        &with_light("shape = \"tube\"\np0 = [0, nan, 0]\np1 = [1, 1, 0]\nradius = 0.1"),
        "p0 =",
        "light[0].p0",
        "must be finite",
    );
    expect_error(
        &with_light(&format!("{tube}\nradius = 0.1\ntranslation = [0, 1, 0]")),
        "translation",
        "light[0].translation",
        "not for shape = \"tube\"",
    );
    expect_error(
        &with_light(&format!("{tube}\nradius = 0.1\nscale = [1, 1, 1]")),
        "scale = [1, 1, 1]",
        "light[0].scale",
        "world-space",
    );
    expect_error(&with_light(tube), "[[light]]", "light[0].radius", "needs `radius`");
    expect_error(
        &with_light(&format!("{tube}\nradius = 0.1\ncenter = [0, 0, 0]")),
        "center",
        "light[0].center",
        "not for shape = \"tube\"",
    );
    expect_error(
        &with_light(&format!("{tube}\nradius = 0.1\ntwo_sided = true")),
        "two_sided",
        "light[0].two_sided",
        "not for shape",
    );
    expect_error(
        &with_light("shape = \"ellipse\"\ncenter = [0, 1, 0]\naxis_u = [1, 0, 0]\naxis_v = [2, 0, 0]"),
        "axis_v",
        "light[0].axis_v",
        "parallel",
    );
    expect_error(
        &with_light("shape = \"disk\"\ncenter = [0, 1, 0]\nnormal = [0, 0, 0]\nradius = 1"),
        "normal",
        "light[0].normal",
        "zero length",
    );
    expect_error(
        &with_light("shape = \"sphere\"\ncenter = [0, 1, 0]\nradius = -1"),
        "radius",
        "light[0].radius",
        "finite and positive",
    );
    expect_error(
        &with_light("shape = \"sphere\"\ncenter = [0, 1, 0]\nradius = 1\ntexture = \"glass.png\""),
        "texture",
        "light[0].texture",
        "only a quad light",
    );
    expect_error(
        &with_light("shape = \"sphere\"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nradius = 1"),
        "vertices",
        "light[0].vertices",
        "not for shape = \"sphere\"",
    );
    // Shape keys on a polygon light.
    expect_error(
        &with_light("shape = \"rectangle\"\nradius = 2"),
        "radius",
        "light[0].radius",
        "only for shape = \"tube\"",
    );
}

/// Writes a 2x2 sRGB PNG (red, green / blue, white) into a fresh folder.
fn texture_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let image = image::RgbImage::from_raw(2, 2, vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 188, 188, 188]).unwrap();
    image.save(dir.path().join("glass.png")).unwrap();
    std::fs::write(dir.path().join("broken.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    dir
}

#[test]
fn textured_quads_load_their_texture_relative_to_the_scene() {
    let dir = texture_dir();
    let text = format!(
        "{}\n[[light]]\nshape = \"rectangle\"\ntexture = \"glass.png\"\nintensity = 2\n",
        with_light("vertices = [[0, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]]\ntexture = \"glass.png\"")
    );
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (scene.lights[0].texture.as_ref().unwrap(), scene.lights[1].texture.as_ref().unwrap());
    assert_eq!(a.path, "glass.png");
    assert!(std::sync::Arc::ptr_eq(&a.texture, &b.texture), "one file, loaded once");
    let (width, height, texels) = a.unfiltered();
    assert_eq!((width, height), (2, 2));
    // sRGB 255 -> 1, 0 -> 0, 188 -> 0.5029 (IEC 61966-2-1).
    assert_eq!(texels[0], [1.0, 0.0, 0.0]);
    assert_eq!(texels[2], [0.0, 0.0, 1.0]);
    assert!((texels[3][0] - 0.502_886).abs() < 1e-5, "{:?}", texels[3]);
}

#[test]
fn invalid_textures_name_the_field_and_file() {
    let dir = texture_dir();
    let parse = |body: &str| {
        let text = with_light(body);
        (Scene::parse_in(&text, "scenes/bad.toml", dir.path()).expect_err("should be rejected"), text)
    };
    let check = |body: &str, message: &str| {
        let (err, text) = parse(body);
        let shown = err.to_string();
        assert_eq!(err.field(), Some("light[0].texture"), "{shown}");
        assert_eq!(err.line(), Some(line_of(&text, "texture")), "{shown}");
        assert!(shown.contains(message), "{shown:?} should mention {message:?}");
    };
    check("shape = \"triangle\"\ntexture = \"glass.png\"", "quad of 4 vertices, this polygon has 3");
    check("vertices = [[0, 1, 0], [1, 1, 0], [0.2, 1.2, 0], [0, 2, 0]]\ntexture = \"glass.png\"", "must be convex");
    check("shape = \"rectangle\"\ntexture = \"missing.png\"", "missing.png");
    check("shape = \"rectangle\"\ntexture = \"broken.png\"", "broken.png");
    check("shape = \"rectangle\"\ntexture = \"broken.png\"", "not a readable PNG");
}

/// Fixed-length arrays take exactly their length: extra or missing elements are errors naming
/// the key, not silently dropped or read as the first three.
#[test]
fn arrays_of_the_wrong_length_are_rejected() {
    let position = BASE.replace("position = [0, 2, 6]", "position = [0.0, 2.0, 6.5, \"junk\"]");
    expect_error(&position, "position", "camera.position", "expected f64");
    let position = BASE.replace("position = [0, 2, 6]", "position = [0.0, 2.0, 6.5, 1.0]");
    expect_error(&position, "position", "camera.position", "invalid length 4, expected an array of 3 numbers");
    let colour = BASE.replace("base_color = [0.5, 0.5, 0.5]", "base_color = [0.5, 0.5]");
    expect_error(&colour, "base_color", "material[0].base_color", "invalid length 2");
    let light = |body: &str| format!("{BASE}\n[[light]]\n{body}\nintensity = 1\n");
    let colour = light("shape = \"rectangle\"\ncolor = [1, 0.75, 0.5, 0.0]");
    expect_error(&colour, "color = [1", "light[0].color", "invalid length 4");
    let vertex = light("vertices = [[0, 1, 0], [1, 1, 0, 7], [0, 1, 1]]");
    expect_error(&vertex, "vertices", "light[0].vertices", "invalid length 4");
    // Integers still count as numbers, and the well-formed scene still parses.
    assert!(Scene::parse(&light("vertices = [[0, 1, 0], [1, 1, 0], [0, 1, 1]]"), "ok.toml").is_ok());
}

/// Values whose renders would overflow f32 are refused by name: coordinates, scales and radii
/// beyond ±1e12, radiance (colour x intensity) beyond 1e15, and transformed points beyond 1e12.
#[test]
fn values_beyond_what_f32_renderers_hold_are_refused() {
    let light = |body: &str| format!("{BASE}\n[[light]]\n{body}\n");
    let quad = "shape = \"rectangle\"\ntranslation = [0, 2, 0]\nrotation_deg = [90, 0, 0]";
    expect_error(&light(&format!("{quad}\nintensity = 1e39")), "intensity", "light[0].intensity", "reaches 1e39");
    let bright = light(&format!("{quad}\ncolor = [20, 1, 1]\nintensity = 1e14"));
    expect_error(&bright, "intensity", "light[0].intensity", "more than the 1e15");
    assert!(Scene::parse(&light(&format!("{quad}\nintensity = 1e14")), "ok.toml").is_ok());
    let huge = light(&format!("{quad}\nscale = [1e20, 1e20, 1]\nintensity = 1"));
    expect_error(&huge, "scale = [1e20", "light[0].scale", "within ±1e12");
    let disk = light("shape = \"disk\"\ncenter = [0, 2, 0]\nnormal = [0, -1, 0]\nradius = 1e300\nintensity = 1");
    expect_error(&disk, "radius", "light[0].radius", "within ±1e12");
    let camera = BASE.replace("position = [0, 2, 6]", "position = [1e300, 2, 6.5]");
    expect_error(&camera, "position", "camera.position", "within ±1e12");
    // Each key in range, their product not: the transformed light is refused as a whole.
    let far = light("shape = \"rectangle\"\ntranslation = [1e12, 0, 0]\nscale = [1e11, 1e11, 1]\nintensity = 1");
    expect_error(&far, "[[light]]", "light[0]", "beyond the ±1e12 a scene may span");
}

/// A file that is not UTF-8 is an error at the line (and column) of the first bad byte.
#[test]
fn invalid_utf8_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("latin1.toml");
    let mut bytes = BASE.as_bytes().to_vec();
    let at = BASE.find("name = \"grey\"").unwrap() + "name = \"gr".len();
    bytes[at] = 0xE9; // 'é' in Latin-1, never valid alone in UTF-8
    std::fs::write(&path, &bytes).unwrap();
    let err = Scene::load(&path).expect_err("not UTF-8");
    let line = line_of(BASE, "name = \"grey\"");
    assert_eq!(err.line(), Some(line), "{err}");
    assert!(err.to_string().contains("not valid UTF-8") && err.to_string().contains("column 11"), "{err}");
}

/// `Scene::load` reads regular files only, of at most `MAX_SCENE_BYTES`.
#[test]
fn only_regular_scene_files_of_bounded_size_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let err = Scene::load(dir.path()).expect_err("a directory").to_string();
    assert!(err.contains("not a regular file"), "{err}");
    let big = dir.path().join("big.toml");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(polylight_scene::MAX_SCENE_BYTES + 1).unwrap();
    let err = Scene::load(&big).expect_err("too large").to_string();
    assert!(err.contains("more than the 67108864 a scene file may have"), "{err}");
}
