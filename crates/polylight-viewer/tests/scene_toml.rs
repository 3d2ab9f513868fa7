//! Saving scenes: `Scene::parse(to_toml(scene)) == scene`, for every shipped scene and edits.

use glam::DVec3;
use polylight_render::{Object, Scene, Shape, Transform};
use polylight_viewer::scene_toml::{SaveError, to_toml};
use polylight_viewer::session::{Action, Selection, Session};

fn round_trip(scene: &Scene, name: &str) {
    let text = to_toml(scene).expect("saves");
    let back = Scene::parse(&text, name).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    assert_eq!(&back, scene, "{name}:\n{text}");
}

#[test]
fn every_shipped_scene_round_trips() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path).unwrap();
            // Mesh objects are refused (tested below); every other scene must round-trip.
            if scene.objects.iter().all(|o| !matches!(o.shape, Shape::Mesh(_))) {
                round_trip(&scene, &path.display().to_string());
                n += 1;
            }
        }
    }
    assert!(n >= 5, "found {n} scenes in {}", dir.display());
}

#[test]
fn an_edited_scene_round_trips() {
    let mut s = Session::new(Scene::default_scene());
    let edits = [
        Action::Orbit(37.0, -11.0),
        Action::Zoom(0.7),
        Action::Exposure(-0.3),
        Action::Select(Some(Selection::Light(2))),
        Action::LightSides(7),
        Action::RotateLight(DVec3::new(0.3, 1.0, 0.2), 23.0),
        Action::MoveLight(DVec3::new(0.1, -0.2, 0.3)),
        Action::TwoSided(true),
        Action::LightColor(DVec3::new(0.3, 0.6, 0.9)),
        Action::Select(Some(Selection::Object(1))),
        Action::Roughness(0.123_456_789),
        Action::BaseColor(DVec3::new(0.1, 0.2, 1.0 / 3.0)),
    ];
    for a in &edits {
        s.apply(a).unwrap_or_else(|e| panic!("{a:?}: {e}"));
    }
    let mut scene = s.scene_for_render();
    scene.materials[0].name = "a \"quoted\" \\ name\twith tab".into();
    round_trip(&scene, "edited");
}

#[test]
fn mesh_objects_are_refused_with_a_reason() {
    let mut scene = Scene::default_scene();
    scene.objects.push(Object { shape: Shape::Mesh(0), transform: Transform::default(), material: 0 });
    let i = scene.objects.len() - 1;
    match to_toml(&scene) {
        Err(SaveError::Mesh(j)) => assert_eq!(j, i),
        other => panic!("expected a mesh error, got {other:?}"),
    }
}
