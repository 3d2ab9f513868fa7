//! Configurations whose radiance is exactly 0 by construction: no lights, a one-sided light
//! seen from behind, a light entirely below the horizon. The GPU must give exactly 0 there
//! (the early-outs of shade_point, not small numbers) in every specular mode, agree with the CPU's f64 reference, and
//! never produce NaN. Skips without a GPU adapter (fails with `POLYLIGHT_REQUIRE_GPU=1`).

mod common;

use polylight::SpecularMode;
use polylight_render::Scene;
use polylight_render::cpu::render_cpu_f64;

const CAMERA_AND_FLOOR: &str = r#"
[camera]
position = [0, 2, 5]
look_at = [0, 0, 0]
fov_y_deg = 50

[[material]]
name = "floor"
base_color = [0.5, 0.5, 0.5]
roughness = 0.3

[[object]]
shape = "plane"
scale = [4, 1, 4]
material = "floor"
"#;

fn check_black(name: &str, lights: &str) {
    let Some(gpu) = common::renderer(name) else { return };
    let scene = Scene::parse(&format!("{CAMERA_AND_FLOOR}{lights}"), name).unwrap();
    // In every specular mode: per light, an unlit light must not become NaN or a small number.
    for mode in [SpecularMode::TABLE, SpecularMode::PER_LIGHT, SpecularMode::PER_LIGHT_LOBE] {
        let g = gpu
            .clone()
            .with_shading(&polylight::ShadingOptions::default().with_specular(mode).unwrap())
            .render_detailed(&scene, 64, 36)
            .unwrap();
        let floor_pixels = g.objects.iter().filter(|&&o| o == 1).count();
        assert!(floor_pixels > 64 * 36 / 4, "{name}: the floor covers only {floor_pixels} pixels");
        assert_eq!(g.non_finite_pixels, 0, "{name} ({mode})");
        assert!(g.image.pixels.iter().flatten().all(|&c| c == 0.0), "{name} ({mode}): GPU image is not exactly black");
    }
    let cpu = render_cpu_f64(&scene, 64, 36, &polylight::ShadingOptions::default());
    assert!(cpu.image.pixels.iter().flatten().all(|&c| c == 0.0), "{name}: CPU image is not black");
}

#[test]
fn no_lights_give_black() {
    check_black("no lights", "");
}

#[test]
fn a_one_sided_light_seen_from_behind_gives_black() {
    // 1 m above the floor, emitting up (local +z turned to +y by -90 degrees about x).
    check_black(
        "light behind",
        "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 1, 0]\nrotation_deg = [-90, 0, 0]\nintensity = 50\n",
    );
}

#[test]
fn a_light_below_the_horizon_gives_black() {
    // Two-sided, under the (two-sided) floor, whose visible side faces the camera (+y).
    check_black(
        "light below the horizon",
        "[[light]]\nshape = \"polygon\"\nsides = 5\ntranslation = [0, -0.5, 0]\nrotation_deg = [90, 0, 0]\nintensity = 50\ntwo_sided = true\n",
    );
}

/// The light straddling the floor's plane is clipped, not dropped: the part above lights it.
#[test]
fn a_light_crossing_the_horizon_is_clipped_not_dropped() {
    let Some(gpu) = common::renderer("crossing") else { return };
    let light = "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 0, -1]\nintensity = 5\ntwo_sided = true\n";
    let scene = Scene::parse(&format!("{CAMERA_AND_FLOOR}{light}"), "crossing").unwrap();
    let g = gpu.render_detailed(&scene, 64, 36).unwrap();
    assert_eq!(g.non_finite_pixels, 0);
    let lit = g.image.pixels.iter().filter(|p| p[0] > 0.0).count();
    assert!(lit > 64 * 36 / 8, "only {lit} lit pixels");
    assert!(g.image.pixels.iter().flatten().all(|c| c.is_finite() && *c >= 0.0));
}
