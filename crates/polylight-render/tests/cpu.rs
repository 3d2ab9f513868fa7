//! The CPU renderer against `polylight::shade` computed by hand at the hit points, misses,
//! one-sided lights, the default scene, primitive intersections and the image files.

use glam::DVec3;
use polylight::{LtcTable, Polygon, ShadingFrame, Sides, shade};
use polylight_render::image_out::{aces_fitted, srgb_oetf};
use polylight_render::{CameraRays, HdrImage, Ray, Scene, SceneGeometry, render_cpu, write_image};
use std::path::PathBuf;

/// A grey-blue half-metal floor (the square |x|, |z| <= 3) under a 1 m x 0.6 m panel 2 m up
/// facing down, seen from above at an angle; the far rows of the image see past the floor.
const FLOOR_AND_PANEL: &str = r#"[camera]
position = [0, 2, 4]
look_at = [0, 0, 0]
fov_y_deg = 40

[[material]]
name = "floor"
base_color = [0.5, 0.6, 0.7]
roughness = 0.5
metallic = 0.3

[[object]]
shape = "plane"
scale = [3, 1, 3]
material = "floor"

[[light]]
shape = "rectangle"
translation = [0.3, 2, -0.2]
rotation_deg = [90, 0, 0]
scale = [0.5, 0.3, 1]
color = [1, 0.9, 0.7]
intensity = 5
"#;

const W: u32 = 32;
const H: u32 = 18;

/// The expected radiance at the floor point seen along `ray`, straight from
/// `polylight::shade` per channel (or `None` if the ray misses the floor square).
fn expected_floor(scene: &Scene, ray: &Ray) -> Option<DVec3> {
    let t = -ray.origin.y / ray.dir.y;
    let p = ray.at(t);
    if !(t > 0.0 && p.x.abs() <= 3.0 && p.z.abs() <= 3.0) {
        return None;
    }
    let material = &scene.materials[0];
    let frame = ShadingFrame::new(DVec3::Y, ray.origin - p).unwrap();
    let mut total = DVec3::ZERO;
    for light in &scene.lights {
        let local: Vec<DVec3> = light.vertices.iter().map(|v| frame.to_local(*v - p)).collect();
        let polygon = Polygon::new(&local).unwrap();
        let sides = if light.two_sided { Sides::Two } else { Sides::One };
        let radiance = light.radiance().to_array();
        let (f0, diffuse_color) = (material.f0().to_array(), material.diffuse_color().to_array());
        let rgb: [f64; 3] = std::array::from_fn(|c| {
            let s = shade(LtcTable::ggx(), material.alpha(), f0[c], frame.local_view(), &polygon, sides);
            radiance[c] * (diffuse_color[c] * s.diffuse + s.specular)
        });
        total += DVec3::from_array(rgb);
    }
    Some(total)
}

#[test]
fn floor_pixels_match_polylight_shade_and_misses_are_black() {
    let scene = Scene::parse(FLOOR_AND_PANEL, "floor.toml").unwrap();
    let render = render_cpu(&scene, W, H, &polylight::ShadingOptions::default());
    assert_eq!(render.non_finite_pixels, 0);
    let rays = CameraRays::new(&scene.camera, W, H);
    let (mut checked, mut lit, mut missed) = (0, 0, 0);
    for y in 0..H {
        for x in 0..W {
            let got = DVec3::from_array(render.image.pixel(x, y).map(f64::from));
            match expected_floor(&scene, &rays.ray(x, y)) {
                Some(want) => {
                    let err = (got - want).abs().max_element();
                    assert!(err <= 1e-5 * want.max_element().max(1e-3), "pixel ({x}, {y}): {got} vs {want}");
                    checked += 1;
                    lit += usize::from(want.min_element() > 1e-3);
                }
                None => {
                    assert_eq!(got, DVec3::ZERO, "pixel ({x}, {y}) sees nothing");
                    missed += 1;
                }
            }
        }
    }
    assert!(checked > 200 && lit > 200 && missed >= W as usize, "checked {checked}, lit {lit}, missed {missed}");
}

/// The floor and panel scene with the panel replaced by `light` (a `[[light]]` table body).
fn floor_with(light: &str) -> String {
    let at = FLOOR_AND_PANEL.find("[[light]]").unwrap();
    format!("{}[[light]]\n{light}\n", &FLOOR_AND_PANEL[..at])
}

/// Every shape light, rendered by `render_cpu` over the floor, against `polylight::shape::shade_shape`
/// per channel at the floor points (the shape moved to each point's local frame by hand).
#[test]
fn floor_pixels_match_polylight_shade_shape_for_every_shape() {
    use polylight::shape::{Shape, shade_shape};
    let lights = [
        "shape = \"tube\"\np0 = [-0.6, 1.5, -0.3]\np1 = [0.7, 1.8, 0.2]\nradius = 0.05\nintensity = 30",
        "shape = \"tube\"\np0 = [-0.6, 0.3, -0.3]\np1 = [0.7, 1.2, -0.4]\nradius = 0.08\ncaps = true\nintensity = 20",
        "shape = \"disk\"\ncenter = [0.3, 1.6, -0.2]\nnormal = [0.3, -1, 0.2]\nradius = 0.4\nintensity = 5\ncolor = [1, 0.5, 0.2]",
        "shape = \"ellipse\"\ncenter = [0, 0.4, -1]\naxis_u = [0.8, 0, 0]\naxis_v = [0, 0.6, 0.1]\ntwo_sided = true\nintensity = 5",
        "shape = \"sphere\"\ncenter = [-0.5, 0.5, 0.3]\nradius = 0.3\nintensity = 5",
    ];
    for text in lights {
        let scene = Scene::parse(&floor_with(text), "floor.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((scene.lights.len(), scene.shape_lights.len()), (0, 1));
        let light = &scene.shape_lights[0];
        let render = render_cpu(&scene, W, H, &polylight::ShadingOptions::default());
        assert_eq!(render.non_finite_pixels, 0);
        let rays = CameraRays::new(&scene.camera, W, H);
        let material = &scene.materials[0];
        let (f0, diffuse_color) = (material.f0().to_array(), material.diffuse_color().to_array());
        let mut lit = 0;
        for y in 0..H {
            for x in 0..W {
                let ray = rays.ray(x, y);
                let t = -ray.origin.y / ray.dir.y;
                let p = ray.at(t);
                if !(t > 0.0 && p.x.abs() <= 3.0 && p.z.abs() <= 3.0) {
                    continue;
                }
                let frame = ShadingFrame::new(DVec3::Y, ray.origin - p).unwrap();
                let local: Shape = light.shape.relative_to(p, frame.to_local_matrix());
                let radiance = light.radiance().to_array();
                let want = DVec3::from_array(std::array::from_fn(|c| {
                    let s = shade_shape(LtcTable::ggx(), material.alpha(), f0[c], frame.local_view(), &local);
                    radiance[c] * (diffuse_color[c] * s.diffuse + s.specular)
                }));
                let got = DVec3::from_array(render.image.pixel(x, y).map(f64::from));
                // f32 output: half an ulp, 6e-8 relative.
                let err = (got - want).abs().max_element();
                assert!(err <= 1e-6 * want.max_element().max(1e-3), "{text}: pixel ({x}, {y}): {got} vs {want}");
                lit += usize::from(want.min_element() > 1e-3);
            }
        }
        assert!(lit > 200, "{text}: {lit} lit pixels");
    }
}

/// A quad with a constant-colour texture shades exactly as the untextured quad of that colour
/// (polylight::texture's guarantee, through the renderer's textured path), and a two-colour
/// texture puts each colour where its half of the light is.
#[test]
fn textured_quads_shade_with_their_texture() {
    use polylight_render::cpu::render_cpu_f64;
    let dir = tempfile::tempdir().unwrap();
    // sRGB 188 is linear 0.50289; 0 and 255 are exact.
    image::RgbImage::from_pixel(4, 4, image::Rgb([255, 188, 0])).save(dir.path().join("flat.png")).unwrap();
    let halves = image::RgbImage::from_fn(8, 8, |x, _| image::Rgb(if x < 4 { [255, 0, 0] } else { [0, 0, 255] }));
    halves.save(dir.path().join("halves.png")).unwrap();
    let parse = |text: &str| Scene::parse_in(text, "floor.toml", dir.path()).unwrap_or_else(|e| panic!("{e}"));
    let panel = &FLOOR_AND_PANEL[FLOOR_AND_PANEL.find("shape = \"rectangle\"").unwrap()..];
    let panel = panel.replace("color = [1, 0.9, 0.7]\n", "");
    let textured = parse(&floor_with(&format!("{panel}texture = \"flat.png\"")));
    let srgb_188 = ((188.0 / 255.0 + 0.055) / 1.055f64).powf(2.4) as f32;
    let plain = parse(&floor_with(&format!("{panel}color = [1, {}, 0]", f64::from(srgb_188))));
    let (a, b) = (
        render_cpu_f64(&textured, W, H, &polylight::ShadingOptions::default()),
        render_cpu_f64(&plain, W, H, &polylight::ShadingOptions::default()),
    );
    let mut lit = 0;
    for (p, q) in a.image.pixels.iter().zip(&b.image.pixels) {
        for c in 0..3 {
            assert!((p[c] - q[c]).abs() <= 1e-6 * q[c].abs().max(1e-3), "{p:?} vs {q:?}");
        }
        lit += usize::from(q[0] > 1e-3);
    }
    assert!(lit > 200, "{lit}");
    // u runs along the rectangle's local x (vertex 0 at local (-1, -1), vertex 1 at (1, -1)):
    // with rotation_deg = [90, 0, 0] that is world x, so red lights the floor at smaller x.
    // Low and wide, so that the floor under it sees a sharp footprint.
    let low = "shape = \"rectangle\"\ntranslation = [0, 0.3, 0]\nrotation_deg = [90, 0, 0]\nscale = [1.5, 1.5, 1]\nintensity = 5";
    let halves = parse(&floor_with(&format!("{low}\ntexture = \"halves.png\"")));
    let render = render_cpu(&halves, W, H, &polylight::ShadingOptions::default());
    let rays = CameraRays::new(&halves.camera, W, H);
    // The lookup is blurred, so the floor is purple near the middle: compare the red share of
    // the two sides.
    let (mut left, mut right) = ([0.0f64; 2], [0.0f64; 2]);
    for y in 0..H {
        for x in 0..W {
            let ray = rays.ray(x, y);
            let p = ray.at(-ray.origin.y / ray.dir.y);
            let [r, _, blue] = render.image.pixel(x, y).map(f64::from);
            let side = if p.x < 0.0 { &mut left } else { &mut right };
            if p.z.abs() < 3.0 && p.x.abs() < 3.0 {
                side[0] += r;
                side[1] += blue;
            }
        }
    }
    let (red_left, red_right) = (left[0] / (left[0] + left[1]), right[0] / (right[0] + right[1]));
    assert!(red_left > red_right + 0.05, "red share left {red_left:.3}, right {red_right:.3}");
}

#[test]
fn a_one_sided_light_seen_from_behind_contributes_nothing() {
    // Light A: the panel. Light B: a world-space quad at y = 1.5, lit side down (clockwise seen
    // from +y, so its right-hand normal is -y); B flipped faces up, away from the floor.
    let b_down =
        "[[light]]\nvertices = [[-1, 1.5, 0.5], [-0.4, 1.5, 0.5], [-0.4, 1.5, 1.2], [-1, 1.5, 1.2]]\nintensity = 3\n";
    let b_up =
        "[[light]]\nvertices = [[-1, 1.5, 1.2], [-0.4, 1.5, 1.2], [-0.4, 1.5, 0.5], [-1, 1.5, 0.5]]\nintensity = 3\n";
    let render = |extra: &str| {
        render_cpu(
            &Scene::parse(&format!("{FLOOR_AND_PANEL}{extra}"), "t.toml").unwrap(),
            W,
            H,
            &polylight::ShadingOptions::default(),
        )
    };
    let only_a = render("").image;
    let both = render(b_down).image;
    let flipped = render(b_up).image;
    assert_eq!(flipped, only_a, "the flipped light adds exactly 0");
    let scene_b = FLOOR_AND_PANEL.split("[[light]]").next().unwrap().to_owned() + b_down;
    let only_b =
        render_cpu(&Scene::parse(&scene_b, "b.toml").unwrap(), W, H, &polylight::ShadingOptions::default()).image;
    let mut darker = 0;
    for ((f, a), (b, both)) in flipped.pixels.iter().zip(&only_a.pixels).zip(only_b.pixels.iter().zip(&both.pixels)) {
        for c in 0..3 {
            assert!((both[c] - f[c] - b[c]).abs() <= 1e-6 * both[c].max(1e-3), "{both:?} - {f:?} != {b:?}");
            assert_eq!(f[c], a[c]);
        }
        darker += usize::from(b[0] > 1e-3);
    }
    assert!(darker > 100, "light B lights {darker} pixels");
}

#[test]
fn default_scene_renders_finite_non_negative_and_lit() {
    let render = render_cpu(&Scene::default_scene(), 64, 36, &polylight::ShadingOptions::default());
    assert_eq!(render.non_finite_pixels, 0);
    assert_eq!(render.image.pixels.len(), 64 * 36);
    assert!(render.image.pixels.iter().flatten().all(|c| c.is_finite() && *c >= 0.0));
    let lit = render.image.pixels.iter().filter(|p| p.iter().any(|c| *c > 0.01)).count();
    assert!(lit > 64 * 36 / 2, "{lit} lit pixels");
}

#[test]
fn primitives_intersect_where_their_transforms_put_them() {
    let text = r#"[camera]
position = [0, 0, 10]
look_at = [0, 0, 0]
fov_y_deg = 40
[[material]]
name = "m"
base_color = [0.5, 0.5, 0.5]
roughness = 0.5
[[object]]
shape = "sphere"
translation = [0, 0, 1]
scale = [2, 2, 2]
material = "m"
[[object]]
shape = "box"
translation = [5, 0, 0]
rotation_deg = [0, 45, 0]
scale = [1, 1, 1]
material = "m"
[[object]]
shape = "plane"
translation = [0, -3, 0]
rotation_deg = [180, 0, 0]
material = "m"
"#;
    let geometry = SceneGeometry::new(&Scene::parse(text, "p.toml").unwrap());
    let cast = |origin: [f64; 3], dir: [f64; 3]| {
        geometry.intersect(&Ray { origin: DVec3::from_array(origin), dir: DVec3::from_array(dir).normalize() })
    };
    let sphere = cast([0.0, 0.0, 10.0], [0.0, 0.0, -1.0]).unwrap();
    assert!((sphere.t - 7.0).abs() < 1e-12 && sphere.normal.distance(DVec3::Z) < 1e-12);
    // The cube turned 45 degrees about y shows an edge at x = 5 - sqrt 2 to a ray along +x.
    let edge = cast([2.5, 0.5, 0.0], [1.0, 0.0, 0.0]).unwrap();
    assert!((edge.t - (2.5 - 2f64.sqrt())).abs() < 1e-9, "{edge:?}");
    let face = cast([5.0 - 3.0, 0.0, 3.0], [1.0, 0.0, -1.0]).unwrap();
    assert!(face.normal.distance(DVec3::new(-1.0, 0.0, 1.0).normalize()) < 1e-9, "{face:?}");
    // The plane flipped upside down still faces a ray from above; seen from below, it faces down.
    assert!(cast([0.5, -2.5, -0.5], [0.0, -1.0, 0.0]).unwrap().normal.distance(DVec3::Y) < 1e-12);
    assert!(cast([0.5, -5.0, -0.5], [0.0, 1.0, 0.0]).unwrap().normal.distance(-DVec3::Y) < 1e-12);
    assert!(cast([0.0, 5.0, 0.0], [0.0, 1.0, 0.0]).is_none());
}

/// A path under the system temporary folder, unique to this process.
fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("polylight-render-{}-{name}", std::process::id()))
}

#[test]
fn exr_round_trips_and_png_has_the_right_size() {
    let image = HdrImage {
        width: 5,
        height: 3,
        pixels: (0..15).map(|i| [i as f32 * 0.37, 1e-6 * i as f32, 100.0 + i as f32]).collect(),
    };
    let exr_path = temp_path("round.exr");
    write_image(&exr_path, &image, 0.0).unwrap();
    let read = exr::prelude::read_first_rgba_layer_from_file(
        &exr_path,
        |res, _| HdrImage::black(res.width() as u32, res.height() as u32),
        |img: &mut HdrImage, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            img.pixels[pos.x() + pos.y() * img.width as usize] = [r, g, b];
        },
    )
    .unwrap();
    std::fs::remove_file(&exr_path).unwrap();
    assert_eq!(read.layer_data.channel_data.pixels, image);

    let png_path = temp_path("size.png");
    write_image(&png_path, &image, 1.0).unwrap();
    let png = image::open(&png_path).unwrap();
    std::fs::remove_file(&png_path).unwrap();
    assert_eq!((png.width(), png.height()), (5, 3));
    // Pixel 0 is (0, 0, 100): black, black, far above white.
    assert_eq!(png.to_rgb8().get_pixel(0, 0).0, [0, 0, 255]);

    let err = write_image(&temp_path("x.jpg"), &image, 0.0).unwrap_err();
    assert!(err.to_string().contains("unknown image extension"), "{err}");
}

#[test]
fn tonemap_and_oetf_are_the_stated_curves() {
    assert_eq!(aces_fitted(0.0), 0.0);
    assert_eq!(aces_fitted(-1.0), 0.0);
    assert_eq!(aces_fitted(f64::NAN), 0.0);
    assert_eq!(aces_fitted(1e9), 1.0);
    // f(1) = 2.54 / 3.16.
    assert!((aces_fitted(1.0) - 2.54 / 3.16).abs() < 1e-15);
    assert!((srgb_oetf(1.0) - 1.0).abs() < 1e-15);
    assert!((srgb_oetf(0.002) - 0.02584).abs() < 1e-12);
    assert!((srgb_oetf(0.18) - 0.461_356).abs() < 1e-6);
}

// ---------------------------------------------------------------------------------------------
// The f32 SIMD kernel (what `render_cpu` uses) against the scalar f64 `shade_point`.

mod kernel {
    use glam::DVec3;
    use polylight::{Horizon, LtcTable, Polygon, ShadingFrame, SpecularLobe};
    use polylight_render::cpu::render_cpu_f64;
    use polylight_render::simd::{GBuffer, KernelLight, MaterialTables, shade_gbuffer};
    use polylight_render::{CameraRays, Hit, Scene, SceneGeometry, render_cpu, shade_point};

    /// SplitMix64: a seeded, dependency-free source of test configurations.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
        fn unit(&mut self) -> DVec3 {
            loop {
                let v = DVec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
                if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                    return v.normalize();
                }
            }
        }
    }

    /// The kernel's radiance at `hits` (seen from `eye`), one G-buffer lane each.
    fn kernel(scene: &Scene, hits: &[Option<Hit>], eye: DVec3) -> (Vec<DVec3>, usize) {
        let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
        let lights: Vec<_> = scene.lights.iter().map(|l| KernelLight::new(l, eye)).collect();
        let mut gbuffer = GBuffer::with_capacity(hits.len());
        gbuffer.reset(hits.len());
        for (i, hit) in hits.iter().enumerate() {
            gbuffer.set(i, hit.as_ref(), eye);
        }
        let mut out = vec![[f32::NAN; 3]; hits.len()];
        let non_finite = shade_gbuffer(&gbuffer, &tables, &lights, &mut out);
        (out.iter().map(|c| DVec3::from_array(c.map(f64::from))).collect(), non_finite)
    }

    /// How far the kernel may be from `shade_point` at `hit`, per channel: a bound built from
    /// where f32 and the fast edge integral lose accuracy (eps = f32::EPSILON):
    /// - each vertex direction seen from the point carries a few roundings of its eye-relative
    ///   coordinates (G-buffer position, light vertex, difference, rotation): 8 eps relative
    ///   to `|p| + |L|`, i.e. `8 eps (|p| + |L|) / |L - p|` radians. Near the light's plane
    ///   (height `h`) the edges' great circles through nearly opposite vertices turn by that
    ///   over `h / |L - p|`, so the divisor is `min(h, |L - p|)`;
    /// - `M^-1` amplifies direction errors by its condition number `kappa`;
    /// - moving every vertex of a spherical polygon by `delta` changes its cosine-weighted
    ///   solid angle / pi by at most `delta` per edge (each edge's integral is theta/(2 pi) of
    ///   a unit vector pair, Lipschitz with constant <= 1 in each endpoint); a 16-gon clipped
    ///   twice has at most `2 n + 4` edges;
    /// - the fast edge integral is within 1.5e-6 relative of the exact one per edge (the core's
    ///   `fast_edge_integral_error_over_all_angles`), and an edge's integral is at most 1/2;
    /// - the table row coordinate `sqrt(1 - cos)` turns `cos`'s 2 eps rounding into
    ///   `eps / sqrt(1 - cos)`; a 64-row table's entries change by at most their range per row,
    ///   i.e. `63 * range` per unit coordinate, relative to `M^-1` that is within `kappa`, and
    ///   the integral follows the matrix's relative change times 2 (both endpoints).
    fn tolerance(scene: &Scene, hit: &Hit, eye: DVec3) -> DVec3 {
        tolerance_with(scene, LtcTable::ggx(), hit, eye)
    }

    /// [`tolerance`] for shading with `table` (its size sets the lookup's uv scale).
    fn tolerance_with(scene: &Scene, table: &LtcTable, hit: &Hit, eye: DVec3) -> DVec3 {
        let eps = f64::from(f32::EPSILON);
        let Ok(frame) = ShadingFrame::new(hit.normal, eye - hit.position) else { return DVec3::ZERO };
        let material = &scene.materials[hit.material];
        let (lobe, entry) = SpecularLobe::unit(table, material.alpha(), frame.local_view());
        let svd = |m: glam::DMat3| {
            // Singular values of the 2x2 block in the xz-plane (the middle one is 1).
            let (a, b, c, d) = (m.x_axis.x, m.z_axis.x, m.x_axis.z, m.z_axis.z);
            let (s, q) = (a * a + b * b + c * c + d * d, (a * d - b * c).abs());
            let root = (s * s - 4.0 * q * q).max(0.0).sqrt();
            let (big, small) = (((s + root) / 2.0).sqrt(), ((s - root) / 2.0).max(0.0).sqrt());
            big.max(1.0) / small.min(1.0)
        };
        let kappa = svd(lobe.m_inv);
        let table_term = 2.0 * kappa * (table.size() - 1) as f64 * eps / (1.0 - frame.cos_theta()).max(eps).sqrt();
        let albedo = material.f0() * f64::from(entry.norm) + (DVec3::ONE - material.f0()) * f64::from(entry.fresnel);
        let p = hit.position - eye;
        let mut tol = DVec3::ZERO;
        // Textured quads and shape lights are not in the f32 kernel: render_cpu adds them in f64
        // (shade_point's own calls, and the shape lights' f64 lanes of the same math, within
        // 1e-9 relative: tests/simd_shapes.rs), so they add only the final f32 rounding (in the
        // caller's `want.abs() * 1e-6`).
        for light in scene.lights.iter().filter(|l| l.texture.is_none()) {
            let h = (hit.position - light.vertices[0]).dot(light.normal()).abs();
            let reach = light.vertices.iter().map(|v| (*v - eye).length()).fold(0.0, f64::max) + p.length();
            let nearest = light.vertices.iter().map(|v| v.distance(hit.position)).fold(f64::INFINITY, f64::min);
            let delta = 8.0 * eps * reach / h.min(nearest);
            let edges = (2 * light.vertices.len() + 4) as f64;
            let diffuse = edges * (delta + 0.75e-6);
            let specular = edges * (kappa * delta + 0.75e-6) + table_term;
            tol += light.radiance() * (material.diffuse_color() * diffuse + albedo * specular);
        }
        tol
    }

    /// Replaces the default scene's materials and lights.
    fn scene_with(material: (f64, f64, DVec3), lights: Vec<(Vec<DVec3>, bool)>) -> Scene {
        let mut scene = Scene::default_scene();
        let mut m = scene.materials[0].clone();
        (m.roughness, m.metallic, m.base_color) = material;
        scene.materials = vec![m];
        let template = scene.lights[0].clone();
        scene.lights = lights
            .into_iter()
            .map(|(vertices, two_sided)| {
                let mut light = template.clone();
                light.polygon = Polygon::new(&vertices).unwrap();
                light.vertices = vertices;
                light.two_sided = two_sided;
                light.color = DVec3::ONE;
                light.intensity = 1.0;
                light
            })
            .collect();
        scene
    }

    /// 4000 seeded shading points, each with its own light (3 to 16 vertices, regular or
    /// star-shaped hence non-convex, anywhere within 4 m and any orientation: above, straddling
    /// and below the horizon, seen from the front or the back, one- or two-sided), material
    /// (roughness 0..1, metallic, colour) and view (up to 0.01 degrees from grazing).
    #[test]
    fn kernel_matches_shade_point_on_random_configurations() {
        let mut rng = Rng(7);
        let eye = DVec3::new(0.3, 1.7, 5.0);
        let (mut straddling, mut below, mut lit, mut non_convex, mut worst) = (0, 0, 0, 0, 0.0f64);
        for i in 0..4000 {
            let roughness = match i % 10 {
                0 => 0.0,
                1 => 1.0,
                _ => rng.next(),
            };
            let material = (roughness, rng.next(), DVec3::new(rng.next(), rng.next(), rng.next()));
            let p = rng.unit() * rng.range(0.5, 5.0);
            let v = -p.normalize();
            let (u1, u2) = v.any_orthonormal_pair();
            let phi = rng.range(0.0, std::f64::consts::TAU);
            let theta = if i % 7 == 0 { rng.range(1.55, 1.5706) } else { rng.range(0.0, 1.5706) };
            let n = v * theta.cos() + (u1 * phi.cos() + u2 * phi.sin()) * theta.sin();
            let count = 3 + i % 14;
            let star = count >= 6 && i % 2 == 0;
            let centre = p + rng.unit() * rng.range(0.3, 4.0);
            let (a1, a2) = rng.unit().any_orthonormal_pair();
            let size = rng.range(0.1, 2.0);
            let vertices: Vec<DVec3> = (0..count)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / count as f64;
                    let r = if star && k % 2 == 1 { 0.4 * size } else { size };
                    eye + centre + (a1 * angle.cos() + a2 * angle.sin()) * r
                })
                .collect();
            let heights: Vec<f64> = vertices.iter().map(|w| (*w - eye - p).dot(n)).collect();
            straddling += usize::from(heights.iter().any(|h| *h > 0.0) && heights.iter().any(|h| *h < 0.0));
            below += usize::from(heights.iter().all(|h| *h < 0.0));
            non_convex += usize::from(star);
            let scene = scene_with(material, vec![(vertices, i % 3 == 0)]);
            let hit = Hit { t: p.length(), position: eye + p, normal: n, material: 0 };
            let want = shade_point(&scene, &polylight::ShadingOptions::default(), &hit, eye);
            let (got, non_finite) = kernel(&scene, &[Some(hit)], eye);
            assert_eq!(non_finite, 0);
            let tol = tolerance(&scene, &hit, eye) + want.abs() * 1e-6;
            let err = (got[0] - want).abs();
            assert!(err.cmple(tol).all(), "config {i}: kernel {} vs shade_point {want}, tolerance {tol}", got[0]);
            worst = worst.max((err / tol.max(DVec3::splat(1e-30))).max_element());
            lit += usize::from(want.max_element() > 1e-3);
        }
        println!("worst error / tolerance {worst:.3e}; {straddling} straddling, {below} below, {lit} lit");
        assert!(straddling > 500 && below > 200 && lit > 1500 && non_convex > 1000, "{straddling} {below} {lit}");
    }

    /// Small lights far away (1 to 5 cm across, 1 to 8 m off, 20 to 1600 times their size,
    /// fully above the horizon and lit from the front): the kernel within 2e-3 of
    /// `shade_point`, relative to the result. Each edge term is of order `s / d` and their sum
    /// `(s / d)^2`, so a direction error per vertex is amplified by `d / s`: from the edge vectors
    /// and one rounded image of the centroid (`integrals_n`) the kernel loses about
    /// `2^-24 d / s` (1e-4 at the far end), and measured at most 6.4e-4 over these 400; from two
    /// rounded unit vectors per edge it lost `2^-24 (d / s)^2`, measured up to 5.6e-2, failing
    /// this test (1.1e-2 at its config 6).
    #[test]
    fn small_far_lights_keep_their_relative_accuracy() {
        let mut rng = Rng(11);
        let eye = DVec3::new(0.3, 1.7, 5.0);
        let mut worst = 0.0f64;
        for i in 0..400 {
            let material = (rng.range(0.05, 1.0), rng.next(), DVec3::new(rng.next(), rng.next(), rng.next()));
            let p = rng.unit() * rng.range(0.5, 5.0);
            let v = -p.normalize();
            let (u1, u2) = v.any_orthonormal_pair();
            let (phi, theta) = (rng.range(0.0, std::f64::consts::TAU), rng.range(0.0, 1.3));
            let n = v * theta.cos() + (u1 * phi.cos() + u2 * phi.sin()) * theta.sin();
            // The light's direction: at least 10 degrees above the horizon.
            let (t1, t2) = n.any_orthonormal_pair();
            let (light_phi, light_theta) = (rng.range(0.0, std::f64::consts::TAU), rng.range(0.0, 1.39));
            let towards = n * light_theta.cos() + (t1 * light_phi.cos() + t2 * light_phi.sin()) * light_theta.sin();
            let centre = p + towards * rng.range(1.0, 8.0);
            let size = rng.range(0.005, 0.025);
            // Facing the point, tilted up to 45 degrees, wound counter-clockwise from its front.
            let facing = (-towards + rng.unit() * 0.7).normalize();
            let (a1, a2) = facing.any_orthonormal_pair();
            let count = 3 + i % 6;
            let vertices: Vec<DVec3> = (0..count)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / count as f64;
                    eye + centre + (a1 * angle.cos() + a2 * angle.sin()) * size
                })
                .collect();
            let scene = scene_with(material, vec![(vertices, true)]);
            let hit = Hit { t: p.length(), position: eye + p, normal: n, material: 0 };
            let want = shade_point(&scene, &polylight::ShadingOptions::default(), &hit, eye);
            assert!(want.min_element() > 0.0, "config {i}: the light is lit and above the horizon");
            let (got, non_finite) = kernel(&scene, &[Some(hit)], eye);
            assert_eq!(non_finite, 0);
            let relative = ((got[0] - want).abs() / want).max_element();
            assert!(relative < 2e-3, "config {i}: kernel {} vs shade_point {want}: {relative:.2e}", got[0]);
            worst = worst.max(relative);
        }
        println!("worst relative error {worst:.2e}");
    }

    /// The per-material table equals `LtcTable::lookup` bit for bit, in every lane, including
    /// out-of-range and NaN inputs.
    #[test]
    fn table_lookup_is_bit_exact() {
        let mut rng = Rng(3);
        let mut scene = Scene::default_scene();
        let template = scene.materials[0].clone();
        scene.materials = (0..16)
            .map(|k| {
                let mut m = template.clone();
                m.roughness = if k == 0 {
                    0.0
                } else if k == 1 {
                    1.0
                } else {
                    rng.next()
                };
                m
            })
            .collect();
        let table = LtcTable::ggx();
        let tables = MaterialTables::new(table, &scene.materials);
        for round in 0..500 {
            let material: [u32; 8] = std::array::from_fn(|l| ((round * 8 + l) % 16) as u32);
            let cos: [f32; 8] = std::array::from_fn(|l| match (round + l) % 13 {
                0 => 1.0,
                1 => 0.0,
                2 => -0.5,
                3 => 1.5,
                4 => f32::NAN,
                _ => rng.next() as f32,
            });
            let lanes = tables.lookup(material, wide::f32x8::new(cos));
            for l in 0..8 {
                let m = &scene.materials[material[l] as usize];
                let roughness = polylight::brdf::Ggx::new(m.alpha()).alpha().sqrt() as f32;
                let want = table.lookup(roughness, cos[l]);
                let got = [
                    lanes.m_inv.map(|c| c.to_array()[l]).to_vec(),
                    vec![lanes.norm.to_array()[l], lanes.fresnel.to_array()[l]],
                ]
                .concat();
                let want = [want.m_inv.to_vec(), vec![want.norm, want.fresnel]].concat();
                assert_eq!(got, want, "material {} cos {}", material[l], cos[l]);
            }
        }
    }

    /// `render_cpu` (the kernel) against `render_cpu_f64` (`shade_point` per pixel) on the
    /// default scene: every pixel within its tolerance, misses identical.
    #[test]
    fn default_scene_matches_the_scalar_renderer() {
        kernel_matches_the_f64_renderer(&Scene::default_scene(), &polylight::ShadingOptions::default());
    }

    /// The same with a table of another size (the shipped one resampled at 32x32 cells): both
    /// renderers read the table they are given, and its image is not the shipped table's.
    #[test]
    fn another_table_matches_the_scalar_renderer_and_changes_the_image() {
        let table = LtcTable::ggx().resampled(32).unwrap();
        let options = polylight::ShadingOptions::default().with_table(table).unwrap();
        let scene = Scene::default_scene();
        kernel_matches_the_f64_renderer(&scene, &options);
        let (w, h) = (160, 90);
        let (ours, default) = (
            render_cpu(&scene, w, h, &options).image,
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default()).image,
        );
        let changed = ours.pixels.iter().zip(&default.pixels).filter(|(a, b)| a != b).count();
        assert!(changed > (w * h / 4) as usize, "the 32x32 table changed only {changed} pixels");
    }

    fn kernel_matches_the_f64_renderer(scene: &Scene, options: &polylight::ShadingOptions) {
        let (w, h) = (160, 90);
        let (fast, slow) = (render_cpu(scene, w, h, options), render_cpu_f64(scene, w, h, options));
        assert_eq!((fast.non_finite_pixels, slow.non_finite_pixels), (0, 0));
        let rays = CameraRays::new(&scene.camera, w, h);
        let geometry = SceneGeometry::new(scene);
        let mut lit = 0;
        for y in 0..h {
            for x in 0..w {
                let (got, want) = (fast.image.pixel(x, y), slow.image.pixel(x, y));
                let (got, want) = (DVec3::from_array(got.map(f64::from)), DVec3::from_array(want.map(f64::from)));
                let ray = rays.ray(x, y);
                let tol = match geometry.intersect(&ray) {
                    Some(hit) => tolerance_with(scene, options.table(), &hit, ray.origin) + want.abs() * 1e-6,
                    None => DVec3::ZERO,
                };
                assert!((got - want).abs().cmple(tol).all(), "pixel ({x}, {y}): {got} vs {want}, tolerance {tol}");
                lit += usize::from(want.max_element() > 0.01);
            }
        }
        assert!(lit > (w * h / 2) as usize, "{lit} lit pixels");
    }

    /// Per-light specular is not in the kernel: `render_cpu` and `render_cpu_reusing` hand
    /// it to the f64 renderer, bit for bit.
    #[test]
    fn per_light_specular_renders_through_the_f64_renderer() {
        use polylight::SpecularMode;
        use polylight_render::{VisibilityCache, render_cpu_reusing};
        let scene = Scene::default_scene();
        let options = polylight::ShadingOptions::default().with_specular(SpecularMode::PER_LIGHT).unwrap();
        let want = render_cpu_f64(&scene, 64, 36, &options);
        assert!(render_cpu(&scene, 64, 36, &options) == want);
        assert!(render_cpu_reusing(&scene, 64, 36, &options, &mut VisibilityCache::default()) == want);
        assert!(want != render_cpu_f64(&scene, 64, 36, &polylight::ShadingOptions::default()));
    }

    /// `render_cpu` against `render_cpu_f64` on `scenes/shapes.toml` (one light of every
    /// shape, a textured quad and a plain quad): every pixel within the kernel's tolerance for
    /// the plain quad, the rest exact but for f32 rounding; and the shape lights do light it.
    #[test]
    fn shapes_scene_matches_the_scalar_renderer() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shapes.toml");
        let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let (w, h) = (160, 90);
        let (fast, slow) = (
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default()),
            render_cpu_f64(&scene, w, h, &polylight::ShadingOptions::default()),
        );
        assert_eq!((fast.non_finite_pixels, slow.non_finite_pixels), (0, 0));
        let rays = CameraRays::new(&scene.camera, w, h);
        let geometry = SceneGeometry::new(&scene);
        let mut polygons_only = scene.clone();
        polygons_only.shape_lights.clear();
        polygons_only.lights.retain(|l| l.texture.is_none());
        let (mut lit, mut brighter) = (0, 0);
        for y in 0..h {
            for x in 0..w {
                let (got, want) = (fast.image.pixel(x, y), slow.image.pixel(x, y));
                let (got, want) = (DVec3::from_array(got.map(f64::from)), DVec3::from_array(want.map(f64::from)));
                let ray = rays.ray(x, y);
                let hit = geometry.intersect(&ray);
                let tol = match hit {
                    Some(hit) => tolerance(&scene, &hit, ray.origin) + want.abs() * 1e-6,
                    None => DVec3::ZERO,
                };
                assert!((got - want).abs().cmple(tol).all(), "pixel ({x}, {y}): {got} vs {want}, tolerance {tol}");
                lit += usize::from(want.max_element() > 0.01);
                if let Some(hit) = hit {
                    let plain = shade_point(&polygons_only, &polylight::ShadingOptions::default(), &hit, ray.origin);
                    brighter += usize::from(want.max_element() > 2.0 * plain.max_element() + 1e-3);
                }
            }
        }
        assert!(lit > (w * h / 2) as usize, "{lit} lit pixels");
        assert!(brighter > (w * h / 4) as usize, "the shape and textured lights light {brighter} pixels");
    }

    /// Degenerate lanes give finite, non-negative radiance and no non-finite count: views at
    /// and just above the horizon, points on a light's plane and on its vertex and edge, and a
    /// light edge-on; a view below the horizon and a miss are black.
    #[test]
    fn degenerate_points_are_finite() {
        let quad = vec![
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(-1.0, 1.0, 1.0),
        ];
        let down: Vec<DVec3> = quad.iter().rev().copied().collect();
        let scene = scene_with((0.3, 0.0, DVec3::splat(0.5)), vec![(quad.clone(), true), (down, false)]);
        let eye = DVec3::new(0.0, 3.0, 4.0);
        let at = |position: DVec3, normal: DVec3| Some(Hit { t: 1.0, position, normal, material: 0 });
        let floor = DVec3::ZERO;
        let view = (eye - floor).normalize();
        let grazing = view.cross(DVec3::X).normalize();
        let hits = [
            at(floor, grazing),                             // view exactly at the horizon
            at(floor, (grazing + view * 1e-7).normalize()), // just above it
            at(floor, -DVec3::Y),                           // view below the horizon
            at(DVec3::new(0.2, 1.0, 0.3), DVec3::Y),        // on both lights' plane
            at(DVec3::new(1.0, 1.0, 1.0), (eye - DVec3::new(1.0, 1.0, 1.0)).normalize()), // on a vertex
            at(DVec3::new(0.0, 1.0, 1.0), DVec3::Z),        // on an edge
            at(DVec3::new(3.0, 1.0, 0.0), DVec3::X),        // the lights edge-on
            None,
            at(DVec3::new(0.0, 1.0 - 1e-6, 0.0), DVec3::Y), // just under the two-sided light
        ];
        let (got, non_finite) = kernel(&scene, &hits, eye);
        assert_eq!(non_finite, 0);
        for (i, c) in got.iter().enumerate() {
            assert!(c.is_finite() && c.min_element() >= 0.0, "hit {i}: {c}");
        }
        assert_eq!(got[0], DVec3::ZERO, "a view at the horizon is black");
        assert_eq!(got[2], DVec3::ZERO, "a view below the horizon is black");
        assert_eq!(got[7], DVec3::ZERO, "a miss is black");
        // Just under a two-sided emitter the diffuse form factor is nearly 1 (the quad fills
        // most of the hemisphere), as in the scalar path.
        let want = shade_point(&scene, &polylight::ShadingOptions::default(), &hits[8].unwrap(), eye);
        let tol = tolerance(&scene, &hits[8].unwrap(), eye);
        assert!((got[8] - want).abs().cmple(tol).all() && want.min_element() > 0.1, "{} vs {want}", got[8]);
    }

    /// `render_cpu(.., SphereApproximation)` (the kernel's clipless path) against
    /// `shade_point(.., SphereApproximation)` at every pixel of `scene`; returns the lit
    /// pixels and the worst error over its tolerance. The tolerance is the clipped path's
    /// ([`tolerance`]: the vertices' f32 rounding, the fast edge fit, the table) times 3, the
    /// clipped cap's slope in the vector form factor away from `|F| = 1` (its area and centre
    /// move with `F`, each by at most a perimeter's worth; `tests/simd_clipless.rs`), plus the
    /// f32 cap's own 2e-6 per light.
    fn check_sphere_mode(scene: &Scene, w: u32, h: u32) -> (usize, f64) {
        let fast =
            render_cpu(scene, w, h, &polylight::ShadingOptions::default().with_horizon(Horizon::SphereApproximation));
        assert_eq!(fast.non_finite_pixels, 0);
        let rays = CameraRays::new(&scene.camera, w, h);
        let geometry = SceneGeometry::new(scene);
        let cap: DVec3 = scene.lights.iter().map(|l| l.radiance() * 2.0 * 2e-6).sum();
        let (mut lit, mut worst) = (0, 0.0f64);
        for y in 0..h {
            for x in 0..w {
                let got = DVec3::from_array(fast.image.pixel(x, y).map(f64::from));
                let ray = rays.ray(x, y);
                let (want, tol) = match geometry.intersect(&ray) {
                    Some(hit) => {
                        let want = shade_point(
                            scene,
                            &polylight::ShadingOptions::default().with_horizon(Horizon::SphereApproximation),
                            &hit,
                            ray.origin,
                        );
                        (want, 3.0 * tolerance(scene, &hit, ray.origin) + cap + want.abs() * 1e-6)
                    }
                    None => (DVec3::ZERO, DVec3::ZERO),
                };
                let err = (got - want).abs();
                assert!(err.cmple(tol).all(), "pixel ({x}, {y}): {got} vs {want}, tolerance {tol}");
                worst = worst.max((err / tol.max(DVec3::splat(f64::MIN_POSITIVE))).max_element());
                lit += usize::from(want.max_element() > 0.01);
            }
        }
        (lit, worst)
    }

    /// The sphere mode on the default scene matches the scalar path, and differs from the
    /// exact mode where the scene's light crosses the floor's horizon (the approximation is not
    /// exact there), agreeing elsewhere.
    #[test]
    fn sphere_mode_matches_shade_point_on_the_default_scene() {
        let scene = Scene::default_scene();
        let (w, h) = (160, 90);
        let (lit, worst) = check_sphere_mode(&scene, w, h);
        assert!(lit > (w * h / 2) as usize, "{lit} lit pixels");
        let (exact, sphere) = (
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default()),
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default().with_horizon(Horizon::SphereApproximation)),
        );
        let value = |p: [f32; 3]| DVec3::from_array(p.map(f64::from));
        let differ = exact
            .image
            .pixels
            .iter()
            .zip(&sphere.image.pixels)
            .filter(|(p, q)| {
                let (p, q) = (value(**p), value(**q));
                (p - q).abs().max_element() > 0.01 * p.max(q).max_element().max(1e-3)
            })
            .count();
        println!(
            "worst error / tolerance {worst:.3e}; {differ} of {} pixels differ by over 1% from the exact mode",
            w * h
        );
        assert!(differ > 0, "the sphere approximation gave the exact image");
        assert!(differ < (w * h / 2) as usize, "{differ} pixels differ by more than 1%");
    }

    /// The sphere mode on `scenes/shapes.toml`: its plain quad by the kernel's clipless path,
    /// the other lights as in the exact mode.
    #[test]
    fn sphere_mode_matches_shade_point_on_the_shapes_scene() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shapes.toml");
        let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let (lit, worst) = check_sphere_mode(&scene, 160, 90);
        println!("worst error / tolerance {worst:.3e}");
        assert!(lit > 160 * 90 / 2, "{lit} lit pixels");
    }

    /// Switching modes through one cache gives each mode's fresh image, bit for bit.
    #[test]
    fn switching_horizon_modes_through_the_cache_gives_the_fresh_images() {
        use polylight_render::{VisibilityCache, render_cpu_reusing};
        let scene = Scene::default_scene();
        let (w, h) = (96, 54);
        let fresh_clip = render_cpu(&scene, w, h, &polylight::ShadingOptions::default());
        let fresh_sphere =
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default().with_horizon(Horizon::SphereApproximation));
        assert_eq!(
            fresh_clip.image,
            render_cpu(&scene, w, h, &polylight::ShadingOptions::default().with_horizon(Horizon::Clip)).image
        );
        let mut cache = VisibilityCache::default();
        for horizon in [Horizon::Clip, Horizon::SphereApproximation, Horizon::Clip, Horizon::SphereApproximation] {
            let render = render_cpu_reusing(
                &scene,
                w,
                h,
                &polylight::ShadingOptions::default().with_horizon(horizon),
                &mut cache,
            );
            let want = if horizon == Horizon::Clip { &fresh_clip } else { &fresh_sphere };
            assert_eq!(render.image, want.image, "{horizon:?}");
            cache.recycle(render.image);
        }
    }
}
