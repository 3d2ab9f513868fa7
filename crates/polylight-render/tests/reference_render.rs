//! The Monte Carlo reference renderer: unbiased against closed forms, honest standard errors,
//! determinism, the EXR it writes, and the LTC renderer measured against it.

use glam::DVec3;
use polylight::SpecularMode;
use polylight::polygon::form_factor;
use polylight::{ShadingFrame, Sides};
use polylight_reference::{Query, specular_mis};
use polylight_render::cpu::render_cpu_f64;
use polylight_render::reference_render::{SIGNIFICANT_FRACTION, Terms, luminance, mean_luminance};
use polylight_render::{
    CameraRays, HdrImage, ReferenceRender, ReferenceSettings, Scene, SceneGeometry, render_cpu, render_reference,
    write_reference_exr,
};

/// A grey-blue floor seen from above under three lights: a one-sided panel facing down, a
/// two-sided coloured triangle standing on the floor and crossing it (part of it below every
/// floor point's horizon), and a one-sided panel facing up, away from the floor (it must add
/// nothing). The far rows see past the floor.
const FLOOR_SCENE: &str = r#"[camera]
position = [0, 2.5, 4]
look_at = [0, 0, 0]
fov_y_deg = 45

[[material]]
name = "floor"
base_color = [0.5, 0.6, 0.7]
roughness = 0.5

[[object]]
shape = "plane"
scale = [3, 1, 3]
material = "floor"

[[light]]
shape = "rectangle"
translation = [0.3, 1.5, -0.2]
rotation_deg = [90, 0, 0]
scale = [0.6, 0.4, 1]
color = [1, 0.9, 0.7]
intensity = 4

[[light]]
vertices = [[-1.5, -0.3, -0.5], [-0.5, -0.3, -0.5], [-1.0, 0.8, -0.4]]
color = [0.4, 0.7, 1.0]
intensity = 3
two_sided = true

[[light]]
shape = "rectangle"
translation = [0.0, 1.0, 1.0]
rotation_deg = [-90, 0, 0]
scale = [0.5, 0.5, 1]
intensity = 10
"#;

const W: u32 = 48;
const H: u32 = 32;

/// The closed-form answer per pixel (`None` where the ray misses the floor): the Lambertian
/// term `sum L_e c_d E` with `E` the exact clipped form factor (`polylight::polygon::form_factor`,
/// Lambert's contour formula) at the floor point the renderer hits.
fn exact_diffuse(scene: &Scene) -> Vec<Option<DVec3>> {
    let rays = CameraRays::new(&scene.camera, W, H);
    let geometry = SceneGeometry::new(scene);
    let diffuse_color = scene.materials[0].diffuse_color();
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| {
            let ray = rays.ray(x, y);
            let hit = geometry.intersect(&ray)?;
            let frame = ShadingFrame::new(hit.normal, ray.origin - hit.position).ok()?;
            let mut total = DVec3::ZERO;
            for light in &scene.lights {
                let polygon = light.polygon.relative_to(hit.position, frame.to_local_matrix());
                let sides = if light.two_sided { Sides::Two } else { Sides::One };
                total += light.radiance() * diffuse_color * form_factor(&polygon, sides);
            }
            Some(total)
        })
        .collect()
}

/// z-scores `(estimate - expected) / sqrt(variance)` of one channel over the pixels where the
/// expected value is known and positive.
fn z_scores(render: &ReferenceRender, expected: &[Option<(DVec3, DVec3)>], channel: usize) -> Vec<f64> {
    render
        .mean
        .pixels
        .iter()
        .zip(&render.variance.pixels)
        .zip(expected)
        .filter_map(|((m, v), e)| {
            let (value, extra_variance) = (*e)?;
            let variance = f64::from(v[channel]) + extra_variance[channel];
            (value[channel] > 0.0).then(|| (f64::from(m[channel]) - value[channel]) / variance.sqrt())
        })
        .collect()
}

/// The checks of an unbiased estimate with honest standard errors, on `z` (one channel, one
/// value per pixel, independent across pixels): for a normal z, 4.55% of |z| exceed 2 and
/// 0.27% exceed 3, and the mean of n scores has standard deviation 1/sqrt(n).
///
/// Bounds: the count beyond 2 must lie in [2%, 8%] of n (with n about 1000, 46 expected with a
/// standard deviation of 6.6: both ends are more than 3.5 standard deviations away, and a
/// standard error off by 30% either way would leave the range); beyond 3 at most 1% (2.7
/// expected, P(>= 10) < 1e-3 for a Poisson of that mean); no |z| over 6 (a bias of several
/// standard errors in one pixel); |mean z| at most 4/sqrt(n) (a bias of 0.1 standard errors
/// shared by all pixels shows).
fn assert_unbiased(name: &str, z: &[f64]) {
    let n = z.len() as f64;
    assert!(n >= 800.0, "{name}: only {n} pixels to test");
    let beyond = |k: f64| z.iter().filter(|v| v.abs() > k).count() as f64 / n;
    let mean = z.iter().sum::<f64>() / n;
    let worst = z.iter().fold(0.0f64, |w, v| w.max(v.abs()));
    eprintln!(
        "{name}: {n} pixels, |z| > 2: {:.2}%, |z| > 3: {:.2}%, max |z| {worst:.2}, mean z {mean:+.3}",
        100.0 * beyond(2.0),
        100.0 * beyond(3.0)
    );
    assert!((0.02..=0.08).contains(&beyond(2.0)), "{name}: {:.4} of |z| > 2", beyond(2.0));
    assert!(beyond(3.0) <= 0.01, "{name}: {:.4} of |z| > 3", beyond(3.0));
    assert!(worst <= 6.0, "{name}: max |z| = {worst}");
    assert!(mean.abs() <= 4.0 / n.sqrt(), "{name}: mean z = {mean}");
}

fn settings(spp: u32, terms: Terms) -> ReferenceSettings {
    ReferenceSettings { width: W, height: H, samples_per_pixel: spp, terms, ..ReferenceSettings::default() }
}

#[test]
fn diffuse_is_unbiased_against_the_exact_form_factor() {
    let scene = Scene::parse(FLOOR_SCENE, "floor.toml").unwrap();
    let render = render_reference(&scene, &settings(256, Terms::Diffuse), |_| {}).unwrap();
    assert_eq!((render.non_finite_samples, render.light_failures), (0, 0));
    let exact = exact_diffuse(&scene);
    // Misses are black with no variance.
    for (e, (m, v)) in exact.iter().zip(render.mean.pixels.iter().zip(&render.variance.pixels)) {
        if e.is_none() {
            assert_eq!((*m, *v), ([0.0; 3], [0.0; 3]));
        }
    }
    let expected: Vec<_> = exact.iter().map(|e| e.map(|v| (v, DVec3::ZERO))).collect();
    for channel in 0..3 {
        assert_unbiased(&format!("diffuse, channel {channel}"), &z_scores(&render, &expected, channel));
    }
    // The up-facing panel is in the expected values with exactly 0 (one-sided, facing away);
    // a renderer that lit the floor from its back (intensity 10) would fail the z-tests by far.
    let brightest = exact.iter().flatten().map(|v| v.max_element()).fold(0.0, f64::max);
    assert!(brightest > 0.1, "the scene is lit: {brightest}");
}

#[test]
fn specular_matches_the_reference_crates_point_estimator() {
    // The GGX term per pixel against `polylight_reference::specular_mis` at the same points
    // (its own samples, 1024 per light, so its error adds to the variance): checks the frames,
    // the Fresnel per channel and the sum over lights, which no closed form covers.
    let scene = Scene::parse(FLOOR_SCENE, "floor.toml").unwrap();
    let render = render_reference(&scene, &settings(256, Terms::Specular), |_| {}).unwrap();
    let rays = CameraRays::new(&scene.camera, W, H);
    let geometry = SceneGeometry::new(&scene);
    let material = &scene.materials[0];
    let expected: Vec<Option<(DVec3, DVec3)>> = (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| {
            let ray = rays.ray(x, y);
            let hit = geometry.intersect(&ray)?;
            let frame = ShadingFrame::new(hit.normal, ray.origin - hit.position).ok()?;
            let (mut mean, mut variance) = (DVec3::ZERO, DVec3::ZERO);
            for (i, light) in scene.lights.iter().enumerate() {
                let f0 = material.f0();
                assert_eq!((f0.x, f0.y), (f0.y, f0.z), "a grey f0: one estimate serves all channels");
                let query = Query {
                    vertices: light.vertices.iter().map(|v| frame.to_local(*v - hit.position)).collect(),
                    view: frame.local_view(),
                    alpha: material.alpha(),
                    f0: f0.x,
                    two_sided: light.two_sided,
                };
                let e = specular_mis(&query, 1024, u64::from(x + y * W) * 8 + i as u64).unwrap();
                mean += light.radiance() * e.mean;
                variance += light.radiance() * light.radiance() * e.stderr * e.stderr;
            }
            Some((mean, variance))
        })
        .collect();
    for channel in 0..3 {
        assert_unbiased(&format!("specular, channel {channel}"), &z_scores(&render, &expected, channel));
    }
}

#[test]
fn all_terms_are_the_sum_of_the_parts_and_renders_are_deterministic() {
    let scene = Scene::parse(FLOOR_SCENE, "floor.toml").unwrap();
    let s = |terms| ReferenceSettings { width: 16, height: 12, samples_per_pixel: 8, ..settings(8, terms) };
    let all = render_reference(&scene, &s(Terms::All), |_| {}).unwrap();
    let diffuse = render_reference(&scene, &s(Terms::Diffuse), |_| {}).unwrap();
    let specular = render_reference(&scene, &s(Terms::Specular), |_| {}).unwrap();
    // The terms draw the same random numbers, so the parts add up to the whole.
    for ((a, d), sp) in all.mean.pixels.iter().zip(&diffuse.mean.pixels).zip(&specular.mean.pixels) {
        for c in 0..3 {
            let sum = d[c] + sp[c];
            assert!((a[c] - sum).abs() <= 1e-5 * sum.max(1e-3), "{a:?} vs {d:?} + {sp:?}");
        }
    }
    // The same seed gives the same image on any thread count; another seed another image.
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let again = one_thread.install(|| render_reference(&scene, &s(Terms::All), |_| {}).unwrap());
    assert_eq!(all, again);
    let other = render_reference(&scene, &ReferenceSettings { seed: 1, ..s(Terms::All) }, |_| {}).unwrap();
    assert_ne!(all.mean, other.mean);
    // Progress: one call per pass, the last one at the full count.
    let mut calls = Vec::new();
    let settings = ReferenceSettings { samples_per_pass: 3, ..s(Terms::All) };
    render_reference(&scene, &settings, |p| calls.push((p.pass, p.passes, p.samples_per_pixel))).unwrap();
    assert_eq!(calls, vec![(1, 3, 3), (2, 3, 6), (3, 3, 8)]);
}

#[test]
fn bad_settings_are_errors() {
    let scene = Scene::parse(FLOOR_SCENE, "floor.toml").unwrap();
    let run = |s: ReferenceSettings| render_reference(&scene, &s, |_| {}).unwrap_err().to_string();
    let base = settings(4, Terms::All);
    assert!(run(ReferenceSettings { width: 0, ..base }).contains("at least 1x1"));
    assert!(run(ReferenceSettings { samples_per_pixel: 1, ..base }).contains("at least 2"));
    assert!(run(ReferenceSettings { samples_per_pass: 0, ..base }).contains("per pass"));
}

#[test]
fn the_exr_holds_the_mean_and_the_variance_of_the_mean() {
    let scene = Scene::parse(FLOOR_SCENE, "floor.toml").unwrap();
    let render =
        render_reference(&scene, &ReferenceSettings { width: 8, height: 6, ..settings(4, Terms::All) }, |_| {})
            .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ref.exr");
    write_reference_exr(&path, &render).unwrap();
    let image = exr::prelude::read_all_flat_layers_from_file(&path).unwrap();
    let layer = &image.layer_data[0];
    let channel = |name: &str| -> Vec<f32> {
        let c = layer.channel_data.list.iter().find(|c| c.name.to_string() == name).unwrap_or_else(|| panic!("{name}"));
        c.sample_data.values_as_f32().collect()
    };
    for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
        let want = |img: &HdrImage| img.pixels.iter().map(|p| p[c]).collect::<Vec<_>>();
        assert_eq!(channel(name), want(&render.mean), "{name}");
        assert_eq!(channel(&format!("var.{name}")), want(&render.variance), "var.{name}");
    }
    assert!(render.variance.pixels.iter().any(|v| v[1] > 0.0));
}

/// Per-pixel relative error as `polylight compare` defines it: the mean over R, G, B of
/// `|a - b| / max(|b|, eps)`, `eps = 1e-3 x` B's mean luminance.
fn relative_errors(a: &HdrImage, b: &HdrImage) -> Vec<f64> {
    let eps = 1e-3 * mean_luminance(b);
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(pa, pb)| {
            (0..3).map(|c| f64::from((pa[c] - pb[c]).abs()) / f64::from(pb[c].abs()).max(eps)).sum::<f64>() / 3.0
        })
        .collect()
}

/// Mean and nearest-rank p90 of `values`.
fn mean_p90(mut values: Vec<f64>) -> (f64, f64) {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    (values.iter().sum::<f64>() / n as f64, values[(0.9 * n as f64).ceil() as usize - 1])
}

/// Indices of the pixels of `b` with non-negligible radiance (luminance above
/// [`SIGNIFICANT_FRACTION`] of the mean).
fn significant(b: &HdrImage) -> Vec<usize> {
    let average = mean_luminance(b);
    (0..b.pixels.len()).filter(|&i| luminance(&b.pixels[i]) > SIGNIFICANT_FRACTION * average).collect()
}

fn pick(values: &[f64], indices: &[usize]) -> Vec<f64> {
    indices.iter().map(|&i| values[i]).collect()
}

/// Mean and p90 of the relative error against the reference, over the significant pixels.
#[derive(Clone, Copy, Debug)]
struct ImageError {
    mean: f64,
    p90: f64,
}

/// LTC (the CPU renderer) against the reference on the default scene, and the reference's
/// shadows. `spp` sets the reference noise (`shadow_spp` that of the shadowed reference);
/// returns the LTC error of the table's shading and of the per-light shading
/// (`SpecularMode::PER_LIGHT`, the f64 renderer).
fn ltc_against_reference(width: u32, height: u32, spp: u32, shadow_spp: u32) -> (ImageError, ImageError) {
    let scene = Scene::default_scene();
    let base = ReferenceSettings { width, height, samples_per_pixel: spp, ..ReferenceSettings::default() };
    let reference = render_reference(&scene, &base, |_| {}).unwrap();
    assert_eq!((reference.non_finite_samples, reference.light_failures), (0, 0));
    let ltc = render_cpu(&scene, width, height, &polylight::ShadingOptions::default());
    let pixels = significant(&reference.mean);
    let rel = relative_errors(&ltc.image, &reference.mean);
    let (mean, p90) = mean_p90(pick(&rel, &pixels));
    // The reference's own noise on the same pixels: its relative standard error.
    let noise: Vec<f64> = pixels
        .iter()
        .map(|&i| {
            let (m, v) = (reference.mean.pixels[i], reference.variance.pixels[i]);
            (0..3)
                .map(|c| f64::from(v[c]).sqrt() / f64::from(m[c]).max(1e-3 * mean_luminance(&reference.mean)))
                .sum::<f64>()
                / 3.0
        })
        .collect();
    let (noise_mean, noise_p90) = mean_p90(noise);
    let per_light = render_cpu_f64(
        &scene,
        width,
        height,
        &polylight::ShadingOptions::default().with_specular(SpecularMode::PER_LIGHT).unwrap(),
    );
    assert_eq!(per_light.non_finite_pixels, 0);
    let (per_light_mean, per_light_p90) = mean_p90(pick(&relative_errors(&per_light.image, &reference.mean), &pixels));
    eprintln!("per-light specular (f64 renderer): relative error mean {per_light_mean:.4}, p90 {per_light_p90:.4}");
    eprintln!(
        "default scene {width}x{height}, {spp} spp, {} of {} pixels significant: LTC relative error mean {:.4}, p90 {:.4}; \
         reference relative standard error mean {noise_mean:.4}, p90 {noise_p90:.4}",
        pixels.len(),
        rel.len(),
        mean,
        p90
    );
    // The comparison measures LTC, not noise: with noise below a third of the error, the
    // measured mean error is at most sqrt(1 + 1/9) - 1 = 5% above LTC's own.
    assert!(noise_mean < mean / 3.0, "reference noise {noise_mean} is not well below the LTC error {mean}");

    // With shadows the reference only loses light (beyond its noise), and the floor under
    // the spheres is in shadow, so LTC (which has none) is much further off there.
    let shadow_settings = ReferenceSettings { shadows: true, samples_per_pixel: shadow_spp, ..base };
    let shadowed = render_reference(&scene, &shadow_settings, |_| {}).unwrap();
    let mut region = Vec::new();
    for (i, ((s, u), (vs, vu))) in shadowed
        .mean
        .pixels
        .iter()
        .zip(&reference.mean.pixels)
        .zip(shadowed.variance.pixels.iter().zip(&reference.variance.pixels))
        .enumerate()
    {
        for c in 0..3 {
            let sigma = f64::from(vs[c] + vu[c]).sqrt();
            assert!(f64::from(s[c] - u[c]) <= 5.0 * sigma + 1e-6 * f64::from(u[c]), "pixel {i}: {s:?} > {u:?}");
        }
        if luminance(s) < 0.8 * luminance(u) && luminance(u) > SIGNIFICANT_FRACTION * mean_luminance(&reference.mean) {
            region.push(i);
        }
    }
    let rel_shadowed = relative_errors(&ltc.image, &shadowed.mean);
    let (mean_no, _) = mean_p90(pick(&rel, &region));
    let (mean_with, p90_with) = mean_p90(pick(&rel_shadowed, &region));
    let (all_with, all_p90_with) = mean_p90(pick(&rel_shadowed, &significant(&shadowed.mean)));
    eprintln!(
        "shadows: {} pixels lose over 20% of their light; LTC error there {mean_no:.4} against the unshadowed \
         reference, {mean_with:.4} (p90 {p90_with:.4}) against the shadowed one; over the whole image {all_with:.4} \
         (p90 {all_p90_with:.4})",
        region.len()
    );
    assert!(region.len() > pixels.len() / 50, "shadows are cast: {} pixels", region.len());
    (ImageError { mean, p90 }, ImageError { mean: per_light_mean, p90: per_light_p90 })
}

/// Per-light shading must beat the table's on the default scene by this, mean and p90.
const PER_LIGHT_GAIN: f64 = 0.6;

#[test]
fn ltc_is_close_to_the_reference_on_the_default_scene() {
    let (table, per_light) = ltc_against_reference(96, 54, 2048, 256);
    let ImageError { mean, p90 } = table;
    // Bounds: measured here mean 0.030, p90 0.077 (reference noise 0.006), with about 1.6x
    // margin for changes of the renderers that keep them correct. The LTC fit's own specular
    // error is 5% median, 60% p90 over its 1440 test configurations (README), most of them far
    // harsher than this scene (grazing views, slivers of lights at the horizon); diffuse is exact.
    assert!(mean < 0.05, "mean relative error {mean}");
    assert!(p90 < 0.12, "p90 relative error {p90}");
    // Per light the specular is nearer the reference (PER_LIGHT_GAIN).
    println!("table {table:?}, per light {per_light:?}");
    assert!(
        per_light.mean < PER_LIGHT_GAIN * mean && per_light.p90 < PER_LIGHT_GAIN * p90,
        "per-light {per_light:?} against the table's {table:?}"
    );
}

#[test]
#[ignore = "long: the default scene at 320x180 with 8192 spp (minutes)"]
fn ltc_is_close_to_the_reference_on_the_default_scene_long() {
    let (ImageError { mean, p90 }, _) = ltc_against_reference(320, 180, 8192, 1024);
    // The bounds of the default-suite test.
    assert!(mean < 0.05, "mean relative error {mean}");
    assert!(p90 < 0.12, "p90 relative error {p90}");
}

/// `scenes/shapes.toml` keeping only the light `keep` (an index over the polygon lights, then
/// the shape lights), or every light for `None`.
fn shapes_scene(keep: Option<usize>) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/shapes.toml");
    let mut scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    if let Some(k) = keep {
        let polygons = scene.lights.len();
        let mut i = 0;
        scene.lights.retain(|_| (i == k, i += 1).0);
        let mut j = polygons;
        scene.shape_lights.retain(|_| (j == k, j += 1).0);
    }
    scene
}

/// LTC (the CPU renderer) against the Monte Carlo reference on the shapes scene, light by light
/// and all together: the median relative error (as `polylight compare` measures it) over the
/// pixels each light visibly lights. Returns (name, median, p90, reference noise median).
fn shapes_against_reference(width: u32, height: u32, spp: u32) -> Vec<(String, f64, f64, f64)> {
    let full = shapes_scene(None);
    let names: Vec<String> = full
        .lights
        .iter()
        .map(|l| if l.texture.is_some() { "textured quad".to_owned() } else { "quad".to_owned() })
        .chain(full.shape_lights.iter().map(|l| match l.shape {
            polylight::shape::Shape::Tube(t) if t.caps() => "capped tube".to_owned(),
            polylight::shape::Shape::Tube(_) => "open tube".to_owned(),
            polylight::shape::Shape::Ellipse(e) if (e.axis_u().length() - e.axis_v().length()).abs() < 1e-12 => {
                "disk".to_owned()
            }
            polylight::shape::Shape::Ellipse(_) => "ellipse".to_owned(),
            polylight::shape::Shape::Sphere(_) => "sphere".to_owned(),
        }))
        .collect();
    let mut out = Vec::new();
    for keep in (0..names.len()).map(Some).chain([None]) {
        let scene = shapes_scene(keep);
        // The textured quad's and the tubes' references are the noisiest (the texture's lead
        // lines and colours vary per sample; a tube's light samples vary in distance and angle):
        // four times the samples halve their noise, so their bounds (median + 3x noise) stay
        // tight enough to catch a 10% error.
        let four_times = keep.is_some_and(|k| match k.checked_sub(full.lights.len()) {
            None => full.lights[k].texture.is_some(),
            Some(s) => matches!(full.shape_lights[s].shape, polylight::shape::Shape::Tube(_)),
        });
        let samples_per_pixel = if four_times { 4 * spp } else { spp };
        let settings = ReferenceSettings { width, height, samples_per_pixel, ..ReferenceSettings::default() };
        let reference = render_reference(&scene, &settings, |_| {}).unwrap();
        assert_eq!((reference.non_finite_samples, reference.light_failures), (0, 0));
        let ltc = render_cpu(&scene, width, height, &polylight::ShadingOptions::default());
        assert_eq!(ltc.non_finite_pixels, 0);
        let pixels = significant(&reference.mean);
        let rel = pick(&relative_errors(&ltc.image, &reference.mean), &pixels);
        let eps = 1e-3 * mean_luminance(&reference.mean);
        let noise: Vec<f64> = pixels
            .iter()
            .map(|&i| {
                let (m, v) = (reference.mean.pixels[i], reference.variance.pixels[i]);
                (0..3).map(|c| f64::from(v[c]).sqrt() / f64::from(m[c]).max(eps)).sum::<f64>() / 3.0
            })
            .collect();
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (_, p90) = mean_p90(rel.clone());
        let name = keep.map_or("all".to_owned(), |k| names[k].clone());
        let (m, n) = (median(rel), median(noise));
        eprintln!(
            "{name}: {} pixels, LTC relative error median {m:.4}, p90 {p90:.4}; reference noise median {n:.4}",
            pixels.len()
        );
        out.push((name, m, p90, n));
    }
    out
}

/// Bound on the median per-pixel relative error of LTC against the reference, per light of
/// the shapes scene: `bound = m + 3 n`, rounded up, with `m` the median error and `n` the
/// reference's noise median (relative standard error of the mean) measured by this test at
/// 48x27, 1024 spp (4096 for the textured quad and the tubes), seed 0; the test is
/// deterministic (per-pixel seeds), so the margin `3 n` is for changes to either renderer that
/// move the reference's samples (different sampling, seeds) but stay correct. Measured (m, n):
/// quad (0.0050, 0.0056), textured quad (0.0903, 0.0218), open tube (0.0157, 0.0203), capped
/// tube (0.0202, 0.0220), disk (0.0025, 0.0045), ellipse (0.0097, 0.0093), sphere (0.0029,
/// 0.0015), all together at 1024 spp (0.0235, 0.0285). Scaling the LTC image by 0.9 fails every
/// light's bound but the textured quad's (its 9% prefiltering error partly cancels the scale)
/// and the whole scene's (whose noise is the tubes').
const SHAPE_MEDIAN_BOUNDS: [(&str, f64); 8] = [
    ("quad", 0.022),
    ("textured quad", 0.156),
    ("open tube", 0.077),
    ("capped tube", 0.087),
    ("disk", 0.016),
    ("ellipse", 0.038),
    ("sphere", 0.008),
    ("all", 0.110),
];

#[test]
fn ltc_is_close_to_the_reference_on_the_shapes_scene() {
    let results = shapes_against_reference(48, 27, 1024);
    let mut failures = Vec::new();
    for (name, median, _, noise) in &results {
        let bound = SHAPE_MEDIAN_BOUNDS.iter().find(|b| b.0 == name).unwrap_or_else(|| panic!("no bound for {name}")).1;
        // The comparison must measure LTC, not the reference's noise.
        assert!(*noise < bound / 3.0, "{name}: reference noise {noise} not well below the bound {bound}");
        if *median > bound {
            failures.push(format!("{name}: median relative error {median:.4} above {bound}"));
        }
    }
    assert_eq!(results.len(), SHAPE_MEDIAN_BOUNDS.len(), "one light of each kind, and all together");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
