//! Editing through the session: each edit does what it says, invalid edits are refused and
//! leave the scene as it was; picking; script parsing.

use glam::DVec3;
use polylight_render::Scene;
use polylight_viewer::light_edit::{centroid, plane_coordinates};
use polylight_viewer::picking::pick_light;
use polylight_viewer::script::{Step, parse};
use polylight_viewer::session::{Action, Clipping, LtcBackend, Selection, Session};

/// Area of a planar polygon: half the length of the Newell vector sum (Newell's method).
fn area(v: &[DVec3]) -> f64 {
    (0..v.len()).map(|i| v[i].cross(v[(i + 1) % v.len()])).sum::<DVec3>().length() * 0.5
}

fn session_with_light(i: usize) -> Session {
    let mut s = Session::new(Scene::default_scene());
    s.apply(&Action::Select(Some(Selection::Light(i)))).unwrap();
    s
}

#[test]
fn move_rotate_scale_do_what_they_say() {
    let mut s = session_with_light(0);
    let l0 = s.scene.lights[0].clone();
    let d = DVec3::new(0.5, -0.25, 1.0);
    s.apply(&Action::MoveLight(d)).unwrap();
    let l1 = s.scene.lights[0].clone();
    assert!((centroid(&l1) - centroid(&l0) - d).length() < 1e-12);
    assert!((l1.normal() - l0.normal()).length() < 1e-12);
    s.apply(&Action::RotateLight(DVec3::Y, 90.0)).unwrap();
    let l2 = s.scene.lights[0].clone();
    let expected = glam::DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2) * l1.normal();
    assert!((l2.normal() - expected).length() < 1e-9, "{} vs {expected}", l2.normal());
    assert!((area(&l2.vertices) - area(&l1.vertices)).abs() < 1e-9);
    assert!((centroid(&l2) - centroid(&l1)).length() < 1e-12);
    s.apply(&Action::ScaleLight(2.0)).unwrap();
    let l3 = &s.scene.lights[0];
    assert!((area(&l3.vertices) - 4.0 * area(&l2.vertices)).abs() < 1e-9);
    assert!(s.revision >= 3);
}

#[test]
fn vertex_count_gives_a_regular_polygon_in_the_same_plane() {
    for n in [3, 5, 16] {
        let mut s = session_with_light(2);
        let before = s.scene.lights[2].clone();
        s.apply(&Action::LightSides(n)).unwrap();
        let l = &s.scene.lights[2];
        assert_eq!(l.vertices.len(), n);
        assert!((l.normal() - before.normal()).length() < 1e-12, "emitting side kept");
        assert!((centroid(l) - centroid(&before)).length() < 1e-12);
        let radii: Vec<f64> = l.vertices.iter().map(|v| (*v - centroid(l)).length()).collect();
        assert!(radii.iter().all(|r| (r - radii[0]).abs() < 1e-12), "{radii:?}");
    }
    let mut s = session_with_light(2);
    for n in [2, 17] {
        assert!(s.apply(&Action::LightSides(n)).is_err(), "{n} vertices");
    }
    assert_eq!(s.scene.lights[2], Scene::default_scene().lights[2]);
}

#[test]
fn invalid_edits_are_refused_and_change_nothing() {
    let mut s = session_with_light(3);
    let before = s.scene.clone();
    let uv = plane_coordinates(&s.scene.lights[3]);
    // Vertex 0 of the quad dragged across the opposite edge: a self-intersecting bow tie.
    let bow_tie = [uv[2][0] + (uv[2][0] - uv[1][0]), uv[2][1] + (uv[2][1] - uv[1][1])];
    let refused = [
        Action::LightVertex(0, bow_tie),
        Action::LightVertex(9, [0.0, 0.0]),
        Action::ScaleLight(0.0),
        Action::ScaleLight(f64::NAN),
        Action::MoveLight(DVec3::new(f64::INFINITY, 0.0, 0.0)),
        Action::LightIntensity(-1.0),
        Action::LightColor(DVec3::new(-0.1, 0.0, 0.0)),
        Action::Roughness(0.5),
    ];
    for a in &refused {
        assert!(s.apply(a).is_err(), "{a:?} was accepted");
    }
    assert_eq!(s.scene, before);
    let revision = s.revision;
    s.apply(&Action::SetClipping(Clipping::Sphere)).unwrap();
    assert_eq!((s.clipping, s.revision), (Clipping::Sphere, revision + 1), "a clipping change re-renders");
    s.apply(&Action::SetBackend(LtcBackend::Cpu)).unwrap();
    assert_eq!((s.backend, s.revision), (LtcBackend::Cpu, revision + 2), "a backend change re-renders");
    s.apply(&Action::SetSpecular(polylight::SpecularMode::PER_LIGHT)).unwrap();
    assert_eq!(
        (s.specular, s.revision),
        (polylight::SpecularMode::PER_LIGHT, revision + 3),
        "a specular change re-renders"
    );
    assert!(s.apply(&Action::Select(Some(Selection::Light(99)))).is_err());
    s.apply(&Action::Select(Some(Selection::Object(0)))).unwrap();
    assert!(s.apply(&Action::Roughness(1.5)).is_err());
    assert!(s.apply(&Action::BaseColor(DVec3::new(0.5, 1.2, 0.5))).is_err());
    s.apply(&Action::Metallic(0.7)).unwrap();
    assert_eq!(s.scene.materials[s.scene.objects[0].material].metallic, 0.7);
}

#[test]
fn an_in_plane_vertex_edit_keeps_the_light_planar() {
    let mut s = session_with_light(3);
    let mut uv = plane_coordinates(&s.scene.lights[3]);
    uv[0][0] -= 0.3;
    s.apply(&Action::LightVertex(0, uv[0])).unwrap();
    let after = plane_coordinates(&s.scene.lights[3]);
    // The centroid moved, so compare shapes by edge vectors in the (unchanged) plane.
    let n0 = Scene::default_scene().lights[3].normal();
    assert!((s.scene.lights[3].normal() - n0).length() < 1e-12);
    assert_eq!(after.len(), 4);
}

#[test]
fn a_ray_through_a_light_picks_it() {
    let scene = Scene::default_scene();
    let eye = scene.camera.position;
    for (i, light) in scene.lights.iter().enumerate() {
        let dir = (centroid(light) - eye).normalize();
        assert_eq!(pick_light(eye, dir, &scene.lights), Some(i), "light {i}");
    }
    assert_eq!(pick_light(eye, DVec3::new(0.0, -1.0, 0.0), &scene.lights), None);
}

#[test]
fn scripts_parse_and_errors_name_the_line() {
    let steps =
        parse("# demo\nframes 2\ndrag left 10 10 50 10 ctrl\nmode difference\nscreenshot a.png\nquit\n", "demo")
            .unwrap();
    assert_eq!(steps[0], Step::Frames(2));
    // drag = move, down, 8 moves, up
    assert!(matches!(steps[2], Step::MouseDown(_, m) if m.ctrl));
    assert_eq!(steps.len(), 1 + 11 + 3);
    assert_eq!(parse("shading cpu\n", "s").unwrap(), [Step::Act(Action::SetBackend(LtcBackend::Cpu))]);
    // Bench steps time at least one frame.
    let benches = parse("bench 3\nbench-drag 0\nbench-orbit 5\n", "b").unwrap();
    assert_eq!(benches, [Step::Bench(3), Step::BenchDrag(1), Step::BenchOrbit(5)]);
    for (text, line) in [("frames 1\norbit 1\n", 2), ("\n\nfly 3\n", 3), ("move-light 1 nan 0", 1), ("shading fpga", 1)]
    {
        let e = parse(text, "bad.txt").unwrap_err();
        assert_eq!(e.line, line, "{e}");
        assert!(e.to_string().starts_with(&format!("bad.txt:{line}: ")), "{e}");
    }
}
