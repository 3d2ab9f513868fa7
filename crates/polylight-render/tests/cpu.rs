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
    let render = render_cpu(&scene, W, H);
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

#[test]
fn a_one_sided_light_seen_from_behind_contributes_nothing() {
    // Light A: the panel. Light B: a world-space quad at y = 1.5, lit side down (clockwise seen
    // from +y, so its right-hand normal is -y); B flipped faces up, away from the floor.
    let b_down =
        "[[light]]\nvertices = [[-1, 1.5, 0.5], [-0.4, 1.5, 0.5], [-0.4, 1.5, 1.2], [-1, 1.5, 1.2]]\nintensity = 3\n";
    let b_up =
        "[[light]]\nvertices = [[-1, 1.5, 1.2], [-0.4, 1.5, 1.2], [-0.4, 1.5, 0.5], [-1, 1.5, 0.5]]\nintensity = 3\n";
    let render = |extra: &str| render_cpu(&Scene::parse(&format!("{FLOOR_AND_PANEL}{extra}"), "t.toml").unwrap(), W, H);
    let only_a = render("").image;
    let both = render(b_down).image;
    let flipped = render(b_up).image;
    assert_eq!(flipped, only_a, "the flipped light adds exactly 0");
    let scene_b = FLOOR_AND_PANEL.split("[[light]]").next().unwrap().to_owned() + b_down;
    let only_b = render_cpu(&Scene::parse(&scene_b, "b.toml").unwrap(), W, H).image;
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
    let render = render_cpu(&Scene::default_scene(), 64, 36);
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
