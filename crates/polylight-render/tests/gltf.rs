//! glTF meshes in scenes: parsing, node and object transforms, materials, emissive surfaces as
//! lights, the mesh BVH against brute force, a mesh cube against the box primitive, and bad
//! files (every one an error naming file, line and field; none a panic).

use glam::{DAffine3, DVec3};
use polylight_render::{ObjectShape, Ray, Scene, SceneGeometry, Transform, TriangleMesh, render_cpu};
use std::path::{Path, PathBuf};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets")
}

const CAMERA: &str = "[camera]\nposition = [0, 2, 6]\nlook_at = [0, 0.5, 0]\nfov_y_deg = 40\n\n\
    [[material]]\nname = \"grey\"\nbase_color = [0.5, 0.5, 0.5]\nroughness = 0.5\n";

/// A scene with one glTF object whose table has the extra `keys`, parsed with the assets folder
/// as base.
fn gltf_scene(file: &str, keys: &str) -> String {
    format!("{CAMERA}\n[[object]]\nshape = \"gltf\"\npath = \"{file}\"\n{keys}\n")
}

fn parse(text: &str) -> Result<Scene, polylight_render::SceneError> {
    Scene::parse_in(text, "scenes/bad.toml", &assets())
}

/// Within `tol` (per component).
fn near(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).abs().max_element() <= tol
}

/// f32 rounding of the file's numbers (a unit quaternion's sqrt(1/2), say) is 6e-8 relative.
const F32_TOL: f64 = 1e-6;

#[test]
fn lamp_file_gives_objects_materials_node_transforms_and_lights() {
    let scene = parse(&gltf_scene("lamp.gltf", "translation = [0, 0, -2]\nemissive_lights = true")).unwrap();
    // Nodes body, panel (child of lamp), tri and plain; "elsewhere" is only in scene 1.
    assert_eq!(scene.objects.len(), 4);
    assert_eq!(scene.meshes.len(), 4);
    for (i, o) in scene.objects.iter().enumerate() {
        assert_eq!(o.shape, ObjectShape::Mesh(i));
        assert_eq!(o.transform.translation, DVec3::new(0.0, 0.0, -2.0));
    }
    let names: Vec<_> = scene.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["grey", "lamp.gltf#red", "lamp.gltf#emitter", "lamp.gltf#glow", "lamp.gltf#default"]);
    let red = &scene.materials[scene.objects[0].material];
    assert_eq!(red.name, "lamp.gltf#red");
    assert!(near(red.base_color, DVec3::new(0.8, 0.1, 0.1), F32_TOL));
    assert!((red.roughness - 0.4).abs() < F32_TOL && red.metallic == 0.0);
    // glTF's default material (spec 3.9.6) for the primitive without one.
    let default = &scene.materials[scene.objects[3].material];
    assert_eq!((default.base_color, default.roughness, default.metallic), (DVec3::ONE, 1.0, 1.0));

    // The cube (node scale 0.5): 24 vertices, 12 triangles, normals the face axes.
    let cube = &scene.meshes[0];
    assert_eq!((cube.positions.len(), cube.triangles.len()), (24, 12));
    assert!(cube.positions.iter().all(|p| p.abs().max_element() == 0.5));
    assert!(cube.normals.iter().all(|n| n.abs().max_element() == 1.0 && n.length() == 1.0));
    // The panel: lamp translation (0, 3, 0), rotation 90 degrees about x, scale 0.5; the file
    // has no normals, so they are generated: the image of +z, i.e. -y.
    let panel = &scene.meshes[1];
    for p in &panel.positions {
        assert!((p.y - 3.0).abs() < F32_TOL && (p.x.abs() - 0.5).abs() < F32_TOL && (p.z.abs() - 0.5).abs() < F32_TOL);
    }
    assert!(panel.normals.iter().all(|n| near(*n, DVec3::NEG_Y, F32_TOL)));
    // The triangle, placed by a matrix.
    let tri = &scene.meshes[2];
    assert_eq!(tri.positions, [DVec3::new(3.0, 0.0, 0.0), DVec3::new(4.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 0.0)]);

    // Emissive lights: the panel's two triangles merged into one quad facing down, radiance
    // emissiveFactor * emissiveStrength; the green triangle facing +z; both in world space.
    assert_eq!(scene.lights.len(), 2);
    let quad = &scene.lights[0];
    assert_eq!(quad.vertices.len(), 4);
    assert!(near(quad.normal(), DVec3::NEG_Y, F32_TOL) && !quad.two_sided);
    assert_eq!((quad.color, quad.intensity), (DVec3::new(1.0, 0.5, 0.25), 4.0));
    for corner in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
        let expected = DVec3::new(corner.0, 3.0, corner.1 - 2.0);
        assert!(quad.vertices.iter().any(|v| near(*v, expected, F32_TOL)), "{:?} lacks {expected}", quad.vertices);
    }
    let green = &scene.lights[1];
    assert_eq!(green.vertices.len(), 3);
    assert!(near(green.normal(), DVec3::Z, 1e-12));
    assert_eq!((green.color, green.intensity), (DVec3::new(0.0, 1.0, 0.0), 1.0));
    assert!(near(green.vertices[0], DVec3::new(3.0, 0.0, -2.0), 1e-12));
}

#[test]
fn material_override_and_lights_only_on_request() {
    let scene = parse(&gltf_scene("lamp.gltf", "material = \"grey\"")).unwrap();
    assert_eq!(scene.materials.len(), 1, "no generated materials when overridden");
    assert!(scene.objects.iter().all(|o| o.material == 0));
    assert!(scene.lights.is_empty(), "emissive surfaces are lights only with emissive_lights = true");
}

#[test]
fn a_mirroring_object_transform_keeps_lights_emitting_from_the_front() {
    let scene = parse(&gltf_scene("lamp.gltf", "scale = [-1, 1, 1]\nemissive_lights = true")).unwrap();
    // x -> -x maps the triangle's front (+z) to +z: it must still emit toward +z.
    assert!(near(scene.lights[1].normal(), DVec3::Z, 1e-12));
    assert!(near(scene.lights[0].normal(), DVec3::NEG_Y, F32_TOL));
}

#[test]
fn gltf_and_glb_give_the_same_scene_and_the_object_transform_applies_on_top() {
    let keys = "translation = [1, 2, 3]\nrotation_deg = [0, 90, 0]\nscale = [2, 1, 1]";
    let a = parse(&gltf_scene("cube.gltf", keys)).unwrap();
    let b = parse(&gltf_scene("cube.glb", keys)).unwrap();
    assert_eq!(a.meshes, b.meshes);
    assert_eq!(a.objects, b.objects);
    assert_eq!(a.materials[1].base_color, b.materials[1].base_color);
    // world = translation + Ry(90) (scale * local): the cube spans x in 1 +- 1 (its local z),
    // y in 2 +- 1, z in 3 +- 2 (its local x scaled by 2). A ray down the y axis at (1.9, ., 4.9)
    // hits the top face at y = 3.
    let geometry = SceneGeometry::new(&a);
    let down = Ray { origin: DVec3::new(1.9, 10.0, 4.9), dir: DVec3::NEG_Y };
    let hit = geometry.intersect(&down).expect("hits the top");
    assert!((hit.t - 7.0).abs() < 1e-12, "t = {}", hit.t);
    assert!(near(hit.normal, DVec3::Y, 1e-12));
    assert!(geometry.intersect(&Ray { origin: DVec3::new(2.1, 10.0, 3.0), dir: DVec3::NEG_Y }).is_none());
    assert!(geometry.intersect(&Ray { origin: DVec3::new(1.0, 10.0, 5.1), dir: DVec3::NEG_Y }).is_none());
}

#[test]
fn load_resolves_paths_relative_to_the_scene_file_and_parse_to_the_current_dir() {
    let dir = std::env::temp_dir().join(format!("polylight-gltf-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::copy(assets().join("cube.gltf"), dir.join("sub/c.gltf")).unwrap();
    let text = format!("{CAMERA}\n[[object]]\nshape = \"gltf\"\npath = \"sub/c.gltf\"\n");
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    let scene = Scene::load(dir.join("s.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.meshes.len(), 1);
    // cargo runs tests in the package folder.
    let cwd = gltf_scene("tests/assets/cube.gltf", "");
    assert_eq!(Scene::parse(&cwd, "cwd.toml").unwrap().meshes, scene.meshes);
    std::fs::remove_dir_all(&dir).ok();
}

/// The mesh cube and the box primitive under the same transform, material and lights render the
/// same image: the cube's vertex normals are the face normals, so interpolation gives them
/// exactly, and both hit tests are exact in f64.
#[test]
fn mesh_cube_renders_like_the_box_primitive() {
    let lights = "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 3, 1]\nrotation_deg = [90, 0, 0]\nintensity = 5\n\n\
        [[light]]\nshape = \"triangle\"\ntranslation = [2.5, 1, 1]\nrotation_deg = [0, -60, 0]\nintensity = 3\n";
    let transform =
        "translation = [0.2, 0.5, 0]\nrotation_deg = [10, 30, 5]\nscale = [0.9, 0.7, 0.6]\nmaterial = \"grey\"";
    let boxed = format!("{CAMERA}\n[[object]]\nshape = \"box\"\n{transform}\n\n{lights}");
    let meshed = format!("{}\n{lights}", gltf_scene("cube.gltf", transform));
    let (w, h) = (64, 48);
    let a = render_cpu(&parse(&boxed).unwrap(), w, h, &polylight::ShadingOptions::default());
    let b = render_cpu(&parse(&meshed).unwrap(), w, h, &polylight::ShadingOptions::default());
    assert_eq!((a.non_finite_pixels, b.non_finite_pixels), (0, 0));
    let peak = a.image.pixels.iter().flatten().fold(0f32, |m, &c| m.max(c));
    assert!(peak > 0.0);
    let lit = a.image.pixels.iter().filter(|p| p.iter().any(|&c| c > 0.0)).count();
    assert!(lit > (w * h / 10) as usize, "the cube should cover a good part of the image ({lit} pixels)");
    // Same inputs to the shading up to f64 rounding (1e-15); the renderer's output is f32, so
    // allow a few f32 ulps of the brightest pixel.
    let tol = 1e-6 * peak;
    for (i, (pa, pb)) in a.image.pixels.iter().zip(&b.image.pixels).enumerate() {
        for c in 0..3 {
            assert!((pa[c] - pb[c]).abs() <= tol, "pixel {i}: box {pa:?} vs mesh {pb:?}");
        }
    }
}

/// A UV sphere of `rings x segments` quads (poles as triangle fans), outward CCW, with the
/// exact sphere normals.
fn uv_sphere(rings: u32, segments: u32) -> TriangleMesh {
    let mut positions = vec![DVec3::Y];
    for r in 1..rings {
        let theta = std::f64::consts::PI * f64::from(r) / f64::from(rings);
        for s in 0..segments {
            let phi = std::f64::consts::TAU * f64::from(s) / f64::from(segments);
            positions.push(DVec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()));
        }
    }
    positions.push(DVec3::NEG_Y);
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let bottom = positions.len() as u32 - 1;
    let mut triangles = Vec::new();
    for s in 0..segments {
        triangles.push([0, ring(1, s), ring(1, s + 1)]);
        triangles.push([bottom, ring(rings - 1, s + 1), ring(rings - 1, s)]);
        for r in 1..rings - 1 {
            let (a, b, c, d) = (ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), ring(r, s + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let normals = positions.clone();
    TriangleMesh { positions, normals, triangles }
}

/// Möller and Trumbore, "Fast, minimum storage ray-triangle intersection", JGT 1997: the
/// brute-force reference, independent of the crate's watertight test. Returns `t` and the
/// barycentric weights of the three vertices.
fn moller_trumbore(o: DVec3, d: DVec3, [a, b, c]: [DVec3; 3]) -> Option<(f64, [f64; 3])> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 1e-9).then_some((t, [1.0 - u - v, u, v]))
}

/// Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn vec(&mut self, lo: f64, hi: f64) -> DVec3 {
        DVec3::new(self.next(), self.next(), self.next()) * (hi - lo) + DVec3::splat(lo)
    }
}

#[test]
fn bvh_agrees_with_brute_force_on_random_rays() {
    let mut scene = Scene::parse(CAMERA, "t.toml").unwrap();
    let sphere = uv_sphere(40, 48); // 3744 triangles
    let n_tris = sphere.triangles.len();
    assert!(n_tris > 3000);
    let transform = Transform {
        translation: DVec3::new(0.3, 1.0, -0.5),
        rotation_deg: DVec3::new(20.0, 40.0, 0.0),
        scale: DVec3::new(1.5, 0.8, 1.1),
    };
    scene.meshes.push(sphere.clone());
    scene.objects.push(polylight_render::Object { shape: ObjectShape::Mesh(0), transform, material: 0 });
    let m: DAffine3 = transform.matrix();
    let world: Vec<[DVec3; 3]> =
        sphere.triangles.iter().map(|t| t.map(|i| m.transform_point3(sphere.positions[i as usize]))).collect();
    let normal_to_world = m.matrix3.inverse().transpose();
    let geometry = SceneGeometry::new(&scene);
    let mut rng = Lcg(7);
    let (mut hits, mut misses) = (0, 0);
    for k in 0..3000 {
        // Origins outside and inside; directions toward a point near the mesh, every 10th
        // along a coordinate axis (zero direction components).
        let origin = if k % 3 == 0 { m.transform_point3(rng.vec(-0.5, 0.5)) } else { rng.vec(-4.0, 4.0) };
        let mut dir = (m.transform_point3(rng.vec(-1.3, 1.3)) - origin).normalize();
        if k % 10 == 0 {
            let axis = dir.abs().max_position();
            dir = DVec3::ZERO;
            dir[axis] = 1.0;
        }
        let ray = Ray { origin, dir };
        let brute = world
            .iter()
            .enumerate()
            .filter_map(|(i, &tri)| moller_trumbore(origin, dir, tri).map(|(t, w)| (t, i, w)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match (geometry.intersect(&ray), brute) {
            (Some(hit), Some((t, i, w))) => {
                hits += 1;
                // Two f64 intersection formulas differ by rounding: 1e-12 relative.
                assert!((hit.t - t).abs() <= 1e-12 * t.max(1.0), "ray {k}: bvh t {} vs brute {t}", hit.t);
                assert!(near(hit.position, ray.at(hit.t), 0.0));
                let tri = sphere.triangles[i];
                let n = tri
                    .iter()
                    .zip(w)
                    .map(|(&v, w)| (normal_to_world * sphere.normals[v as usize]).normalize() * w)
                    .sum::<DVec3>()
                    .normalize();
                let n = if n.dot(dir) > 0.0
                    && (world[i][1] - world[i][0]).cross(world[i][2] - world[i][0]).dot(dir) > 0.0
                {
                    -n
                } else {
                    n
                };
                // Barycentrics from two formulas: agree to 1e-9 even next to edges.
                assert!(near(hit.normal, n, 1e-9), "ray {k}: normal {} vs {n}", hit.normal);
            }
            (None, None) => misses += 1,
            (a, b) => panic!("ray {k} from {origin} along {dir}: bvh {a:?} vs brute force {b:?}"),
        }
    }
    assert!(hits > 1000 && misses > 300, "{hits} hits, {misses} misses: the test should exercise both");
}

#[test]
fn rays_through_shared_vertices_never_slip_through_the_mesh() {
    // Watertightness: a ray aimed exactly at a vertex of the closed sphere mesh (shared by 4 to
    // 48 triangles) must hit it.
    let mut scene = Scene::parse(CAMERA, "t.toml").unwrap();
    let sphere = uv_sphere(12, 16);
    scene.meshes.push(sphere.clone());
    scene.objects.push(polylight_render::Object {
        shape: ObjectShape::Mesh(0),
        transform: Transform::default(),
        material: 0,
    });
    let geometry = SceneGeometry::new(&scene);
    let mut rng = Lcg(11);
    for (k, &v) in sphere.positions.iter().enumerate() {
        for _ in 0..4 {
            let origin = v + (rng.vec(-1.0, 1.0) + v * 2.0) * 2.0;
            let dir = (v - origin).normalize();
            let hit = geometry.intersect(&Ray { origin, dir }).unwrap_or_else(|| panic!("vertex {k} missed"));
            assert!(hit.t <= (v - origin).length() * (1.0 + 1e-12), "vertex {k}: hit behind it");
        }
    }
}

/// Writes `text` to a fresh file in the temp folder and returns its path.
fn temp_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("polylight-badgltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Loads a scene with one glTF object at `path` (absolute): the result, and the error's line
/// and text checked to name the `path` key.
fn load_gltf(path: &Path, keys: &str) -> Result<Scene, String> {
    let text = gltf_scene(&path.display().to_string(), keys);
    Scene::parse_in(&text, "scenes/bad.toml", Path::new("")).map_err(|e| {
        let line = text.lines().position(|l| l.starts_with("path =")).unwrap() + 1;
        let shown = e.to_string();
        assert_eq!(e.field(), Some("object[0].path"), "{shown}");
        assert!(shown.starts_with(&format!("scenes/bad.toml:{line}: object[0].path: ")), "{shown}");
        shown
    })
}

/// `cube.gltf` with its JSON edited by `edit`, loaded: the error text.
fn edited_cube_error(case: usize, edit: impl FnOnce(&mut gltf::json::Value)) -> String {
    let text = std::fs::read_to_string(assets().join("cube.gltf")).unwrap();
    let mut json: gltf::json::Value = gltf::json::deserialize::from_str(&text).unwrap();
    edit(&mut json);
    let path = temp_file(&format!("edited-{case}.gltf"), json.to_string().as_bytes());
    load_gltf(&path, "").expect_err("the edited file should be rejected")
}

/// An edit of a glTF file's JSON.
type Edit = Box<dyn FnOnce(&mut gltf::json::Value)>;

#[test]
fn unusable_gltf_content_is_an_error_naming_what() {
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|j| j["meshes"][0]["primitives"][0]["mode"] = 1.into()), "mode is Lines"),
        (Box::new(|j| j["accessors"][2]["count"] = 35.into()), "35 indices do not make whole triangles"),
        (Box::new(|j| j["accessors"][2]["count"] = 37.into()), "overrun"),
        (Box::new(|j| j["accessors"][0]["count"] = 20.into()), "only 20 vertices"),
        (Box::new(|j| j["accessors"][0]["componentType"] = 5123.into()), "must be VEC3 of FLOAT"),
        (Box::new(|j| j["bufferViews"][0]["byteLength"] = 100000.into()), "outside buffer"),
        (Box::new(|j| j["nodes"][0]["children"] = vec![0].into()), "node[0]"),
        (Box::new(|j| j["scenes"][0]["nodes"] = Vec::<u32>::new().into()), "no triangles"),
        (Box::new(|j| j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"][0] = 2.0.into()), "baseColorFactor"),
        (Box::new(|j| j["buffers"][0]["uri"] = "missing.bin".into()), "cannot read glTF"),
        (Box::new(|j| j["nodes"][0]["scale"] = vec![0.0, 1.0, 1.0].into()), "singular"),
        (Box::new(|j| j["nodes"][0]["scale"] = vec![3e38, 1.0, 1.0].into()), "beyond the ±1e12 a scene may span"),
        (Box::new(|j| j["asset"]["version"] = "1.0".into()), "only glTF 2.x files are read"),
        (Box::new(|j| j["buffers"][0]["uri"] = "/etc/passwd".into()), "buffers[0].uri `/etc/passwd`: only files in"),
        (Box::new(|j| j["buffers"][0]["uri"] = "../cube.bin".into()), "buffers[0].uri `../cube.bin`"),
        (Box::new(|j| j["buffers"][0]["uri"] = "sub/%2E%2E/../x.bin".into()), "no absolute path, scheme or `..`"),
        (Box::new(|j| j["buffers"][0]["uri"] = "file:///etc/passwd".into()), "buffers[0].uri `file:"),
    ];
    for (case, (edit, expected)) in cases.into_iter().enumerate() {
        let shown = edited_cube_error(case, edit);
        assert!(shown.contains(expected), "{shown:?} should mention {expected:?}");
        assert!(shown.contains("glTF `"), "{shown}");
    }
}

#[test]
fn missing_and_corrupt_files_are_errors_not_panics() {
    let missing = load_gltf(&assets().join("no-such.gltf"), "").unwrap_err();
    assert!(missing.contains("cannot read glTF `") && missing.contains("no-such.gltf"), "{missing}");
    let (text, glb) =
        (std::fs::read(assets().join("cube.gltf")).unwrap(), std::fs::read(assets().join("cube.glb")).unwrap());
    // Truncations fail cleanly: every length through the .glb's headers (12-byte file header,
    // 8-byte chunk header, the JSON), then a spread over the rest and over the .gltf.
    for (name, bytes, dense) in [("t.glb", &glb, 64), ("t.gltf", &text, 0)] {
        for len in (0..dense).chain((dense..bytes.len()).step_by(29)) {
            let err = load_gltf(&temp_file(name, &bytes[..len]), "").expect_err("truncated file accepted");
            assert!(err.contains("glTF `"), "{err}");
        }
    }
    // Flipped bytes anywhere in the .glb: an error or, where they only change numbers, a scene;
    // never a panic.
    let mut rng = Lcg(3);
    for _ in 0..150 {
        let mut bytes = glb.clone();
        for _ in 0..1 + (rng.next() * 3.0) as usize {
            let i = (rng.next() * bytes.len() as f64) as usize;
            bytes[i] ^= 1 << (rng.next() * 8.0) as u32;
        }
        let _ = load_gltf(&temp_file("flip.glb", &bytes), "");
    }
}

#[test]
fn gltf_keys_are_checked() {
    let no_path = format!("{CAMERA}\n[[object]]\nshape = \"gltf\"\n");
    let err = parse(&no_path).unwrap_err();
    assert_eq!(err.field(), Some("object[0].path"), "{err}");
    let no_emission = gltf_scene("cube.gltf", "emissive_lights = true");
    let err = parse(&no_emission).unwrap_err();
    assert_eq!(err.field(), Some("object[0].emissive_lights"), "{err}");
    assert_eq!(err.line(), Some(no_emission.lines().position(|l| l.starts_with("emissive_lights")).unwrap() + 1));
    let on_box = format!("{CAMERA}\n[[object]]\nshape = \"box\"\nmaterial = \"grey\"\nemissive_lights = true\n");
    assert_eq!(parse(&on_box).unwrap_err().field(), Some("object[0].emissive_lights"));
    let no_material = format!("{CAMERA}\n[[object]]\nshape = \"box\"\n");
    let err = parse(&no_material).unwrap_err();
    assert_eq!(err.field(), Some("object[0].material"), "{err}");
    assert!(err.to_string().contains("missing field `material`"), "{err}");
    let unknown = gltf_scene("cube.gltf", "material = \"nope\"");
    assert!(parse(&unknown).unwrap_err().to_string().contains("unknown material `nope`"));
}

#[test]
fn generated_normals_are_area_weighted() {
    // Two triangles sharing vertices 0 and 1: one in the xy-plane (area 1/2, cross product
    // (0, 0, 1)), one in the xz-plane (area 1, cross product (0, 2, 0)); the shared vertices
    // get the normalised sum, the others their one face's normal.
    let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(0.0, 0.0, 2.0)];
    let n = TriangleMesh::area_weighted_normals(&p, &[[0, 1, 2], [0, 3, 1]]);
    assert!(near(n[0], DVec3::new(0.0, 2.0, 1.0).normalize(), 1e-15) && n[0] == n[1]);
    assert!(near(n[2], DVec3::Z, 0.0) && near(n[3], DVec3::Y, 0.0));
}

/// Standard base64 (RFC 4648, section 4, with padding) for the generator's data URIs.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[(n >> (18 - 6 * k) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A one-mesh, one-primitive, one-material glTF file (positions, u16 indices, no normals: the
/// loader generates them) with its buffer embedded as base64.
fn write_gltf(path: &Path, name: &str, positions: &[[f32; 3]], triangles: &[[u16; 3]], material: &str) {
    let mut buffer: Vec<u8> = positions.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
    let position_bytes = buffer.len();
    buffer.extend(triangles.iter().flatten().flat_map(|i| i.to_le_bytes()));
    let index_bytes = buffer.len() - position_bytes;
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in positions {
        for k in 0..3 {
            (lo[k], hi[k]) = (lo[k].min(p[k]), hi[k].max(p[k]));
        }
    }
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "polylight-render tests/gltf.rs generate_scene_assets"}},
  "extensionsUsed": ["KHR_materials_emissive_strength"],
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"name": "{name}", "mesh": 0}}],
  "meshes": [{{"name": "{name}", "primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0}}]}}],
  "materials": [{material}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {np}, "type": "VEC3", "min": {lo:?}, "max": {hi:?}}},
    {{"bufferView": 1, "componentType": 5123, "count": {ni}, "type": "SCALAR"}}
  ],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": {position_bytes}}},
    {{"buffer": 0, "byteOffset": {position_bytes}, "byteLength": {index_bytes}}}
  ],
  "buffers": [{{"byteLength": {nb}, "uri": "data:application/octet-stream;base64,{data}"}}]
}}
"#,
        np = positions.len(),
        ni = triangles.len() * 3,
        nb = buffer.len(),
        data = base64(&buffer),
    );
    std::fs::write(path, json).unwrap();
}

/// Writes `scenes/assets/vase.gltf` (a surface of revolution, 64 x 40 quads = 5120 triangles)
/// and `scenes/assets/panel.gltf` (an emissive hexagon of 6 triangles around its centre, in its
/// local xy-plane facing +z) for `scenes/mesh.toml`. Run with `--ignored` to regenerate.
#[test]
#[ignore = "writes the committed scene assets"]
fn generate_scene_assets() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/assets");
    std::fs::create_dir_all(&dir).unwrap();
    let (segments, rings) = (64u16, 40u16);
    let mut positions = Vec::new();
    for r in 0..=rings {
        let v = f64::from(r) / f64::from(rings);
        // Profile radius: a foot, a belly and a flared neck.
        let radius =
            0.18 + 0.32 * (std::f64::consts::PI * (0.15 + 0.8 * v)).sin().powi(2) * (1.0 - 0.55 * v) + 0.12 * v.powi(6);
        for s in 0..segments {
            let phi = std::f64::consts::TAU * f64::from(s) / f64::from(segments);
            positions.push([(radius * phi.cos()) as f32, (1.3 * v) as f32, (-radius * phi.sin()) as f32]);
        }
    }
    let at = |r: u16, s: u16| r * segments + s % segments;
    let mut triangles = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            // Counter-clockwise seen from outside.
            triangles.push([at(r, s), at(r, s + 1), at(r + 1, s + 1)]);
            triangles.push([at(r, s), at(r + 1, s + 1), at(r + 1, s)]);
        }
    }
    let glaze = r#"{"name": "glaze", "pbrMetallicRoughness": {"baseColorFactor": [0.12, 0.3, 0.75, 1.0], "roughnessFactor": 0.25, "metallicFactor": 0.0}}"#;
    write_gltf(&dir.join("vase.gltf"), "vase", &positions, &triangles, glaze);

    let mut hexagon = vec![[0.0f32; 3]];
    for k in 0..6 {
        let phi = std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * f64::from(k) / 6.0;
        hexagon.push([phi.cos() as f32, phi.sin() as f32, 0.0]);
    }
    let fan: Vec<[u16; 3]> = (0..6).map(|k| [0, 1 + k, 1 + (k + 1) % 6]).collect();
    let warm = r#"{"name": "warm emitter", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1.0], "roughnessFactor": 0.9, "metallicFactor": 0.0}, "emissiveFactor": [1.0, 0.8, 0.55], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 6.0}}}"#;
    write_gltf(&dir.join("panel.gltf"), "panel", &hexagon, &fan, warm);
}

#[test]
fn mesh_scene_has_the_vase_and_a_merged_hexagon_light() {
    let scene = Scene::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/mesh.toml")).unwrap();
    assert!(scene.meshes.iter().any(|m| m.triangles.len() == 5120));
    let hexagons: Vec<_> = scene.lights.iter().filter(|l| l.vertices.len() == 6).collect();
    assert_eq!(hexagons.len(), 1, "the panel's 6 triangles should merge into one hexagon");
    assert!(hexagons[0].normal().y < -0.9, "the panel emits downward");
    let glaze = scene.materials.iter().find(|m| m.name == "assets/vase.gltf#glaze").expect("generated material");
    assert!((glaze.roughness - 0.25).abs() < F32_TOL);
}

/// Speed of the BVH against the brute-force scan of `bvh_agrees_with_brute_force_on_random_rays`
/// on the same sphere mesh at three sizes, the same rays; prints both times per ray.
#[test]
#[ignore = "timing; run in release: cargo test --release -p polylight-render --test gltf -- --ignored --nocapture"]
fn bvh_is_much_faster_than_brute_force() {
    for (rings, segments) in [(20, 24), (40, 48), (100, 120)] {
        let mut scene = Scene::parse(CAMERA, "t.toml").unwrap();
        let sphere = uv_sphere(rings, segments);
        let world: Vec<[DVec3; 3]> = sphere.triangles.iter().map(|t| t.map(|i| sphere.positions[i as usize])).collect();
        scene.meshes.push(sphere);
        scene.objects.push(polylight_render::Object {
            shape: ObjectShape::Mesh(0),
            transform: Transform::default(),
            material: 0,
        });
        let build = std::time::Instant::now();
        let geometry = SceneGeometry::new(&scene);
        let build = build.elapsed();
        let mut rng = Lcg(5);
        let rays: Vec<Ray> = (0..20_000)
            .map(|_| {
                let origin = rng.vec(-3.0, 3.0);
                Ray { origin, dir: (rng.vec(-1.2, 1.2) - origin).normalize() }
            })
            .collect();
        let start = std::time::Instant::now();
        let bvh_hits = rays.iter().filter(|r| geometry.intersect(r).is_some()).count();
        let bvh = start.elapsed().as_secs_f64() / rays.len() as f64;
        let start = std::time::Instant::now();
        let brute_hits =
            rays.iter().filter(|r| world.iter().any(|&t| moller_trumbore(r.origin, r.dir, t).is_some())).count();
        let brute = start.elapsed().as_secs_f64() / rays.len() as f64;
        assert_eq!(bvh_hits, brute_hits);
        println!(
            "{} triangles: build {:.2} ms, BVH {:.0} ns/ray, brute force {:.0} ns/ray ({:.0}x)",
            world.len(),
            build.as_secs_f64() * 1e3,
            bvh * 1e9,
            brute * 1e9,
            brute / bvh
        );
        assert!(brute / bvh > 5.0, "the BVH should beat a linear scan by far at {} triangles", world.len());
    }
}
