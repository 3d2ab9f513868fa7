//! Saving scenes: `Scene::parse(to_toml(scene)) == scene`, for every shipped scene and edits.

use glam::DVec3;
use polylight_render::{Object, ObjectShape, Scene, Transform};
use polylight_viewer::scene_toml::{SaveError, save_from, to_toml};
use polylight_viewer::session::{Action, Selection, Session};
use std::path::{Path, PathBuf};

/// Texture paths in a scene file are relative to its folder.
fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn round_trip(scene: &Scene, name: &str) {
    let text = to_toml(scene).expect("saves");
    let back = Scene::parse_in(&text, name, &scenes_dir()).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    assert_eq!(&back, scene, "{name}:\n{text}");
}

#[test]
fn every_shipped_scene_round_trips() {
    let dir = scenes_dir();
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scene = Scene::load(&path).unwrap();
            // Mesh objects are refused (tested below); every other scene must round-trip.
            if scene.objects.iter().all(|o| !matches!(o.shape, ObjectShape::Mesh(_))) {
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
    scene.objects.push(Object { shape: ObjectShape::Mesh(0), transform: Transform::default(), material: 0 });
    let i = scene.objects.len() - 1;
    match to_toml(&scene) {
        Err(SaveError::Mesh(j)) => assert_eq!(j, i),
        other => panic!("expected a mesh error, got {other:?}"),
    }
}

/// The shapes scene (every shape light and a textured quad) edited through the session:
/// shape lights moved, rotated, scaled, resized, a tube's end and caps, a disk's normal and
/// sides, a textured quad moved; then saved and read back.
#[test]
fn an_edited_shapes_scene_round_trips() {
    let scene = Scene::load(scenes_dir().join("shapes.toml")).unwrap();
    assert!(scene.lights.iter().any(|l| l.texture.is_some()), "shapes.toml has a textured quad");
    let kinds: Vec<&str> = scene.shape_lights.iter().map(|l| polylight_viewer::shape_edit::kind(&l.shape)).collect();
    for kind in ["tube", "disk", "ellipse", "sphere"] {
        assert!(kinds.contains(&kind), "shapes.toml has no {kind} light: {kinds:?}");
    }
    let index = |kind: &str| kinds.iter().position(|k| *k == kind).unwrap();
    let textured = scene.lights.iter().position(|l| l.texture.is_some()).unwrap();
    let mut s = Session::new(scene.clone());
    let edits = [
        Action::Select(Some(Selection::ShapeLight(index("tube")))),
        Action::MoveLight(DVec3::new(0.1, 0.2, -0.3)),
        Action::TubeEnd(1, DVec3::new(0.5, 2.0, 0.1)),
        Action::TubeCaps(true),
        Action::LightRadius(0.07),
        Action::RotateLight(DVec3::Y, 20.0),
        Action::Select(Some(Selection::ShapeLight(index("disk")))),
        Action::DiskNormal(DVec3::new(0.2, -1.0, 0.1)),
        Action::TwoSided(true),
        Action::LightColor(DVec3::new(0.9, 0.1, 0.4)),
        Action::Select(Some(Selection::ShapeLight(index("ellipse")))),
        Action::ScaleLight(1.3),
        Action::RotateLight(DVec3::new(1.0, 0.0, 1.0), 33.0),
        Action::Select(Some(Selection::ShapeLight(index("sphere")))),
        Action::LightRadius(0.21),
        Action::LightIntensity(3.5),
        Action::Select(Some(Selection::Light(textured))),
        Action::MoveLight(DVec3::new(-0.2, 0.1, 0.0)),
    ];
    for a in &edits {
        s.apply(a).unwrap_or_else(|e| panic!("{a:?}: {e}"));
    }
    let edited = s.scene_for_render();
    assert_ne!(edited.shape_lights, scene.shape_lights, "the edits changed the shape lights");
    round_trip(&edited, "edited shapes");
    // Saved elsewhere, the texture path is made absolute and the file still loads the same.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("elsewhere.toml");
    save_from(&edited, &path, Some(&scenes_dir())).unwrap();
    let mut back = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    for (b, e) in back.lights.iter_mut().zip(&edited.lights) {
        if let (Some(bt), Some(et)) = (&mut b.texture, &e.texture) {
            assert!(Path::new(&bt.path).is_absolute(), "{}", bt.path);
            bt.path.clone_from(&et.path);
        }
    }
    assert_eq!(back, edited);
}

/// Invalid shape edits are refused and leave the light as it was.
#[test]
fn invalid_shape_edits_are_refused() {
    let scene = Scene::load(scenes_dir().join("shapes.toml")).unwrap();
    let tube = scene.shape_lights.iter().position(|l| matches!(l.shape, polylight::Shape::Tube(_))).unwrap();
    let sphere = scene.shape_lights.iter().position(|l| matches!(l.shape, polylight::Shape::Sphere(_))).unwrap();
    let mut s = Session::new(scene.clone());
    s.apply(&Action::Select(Some(Selection::ShapeLight(tube)))).unwrap();
    let polylight::Shape::Tube(t) = scene.shape_lights[tube].shape else { unreachable!() };
    for bad in [
        Action::LightRadius(0.0),
        Action::LightRadius(f64::NAN),
        Action::TubeEnd(1, t.p0()),
        Action::DiskNormal(DVec3::Z),
        Action::TwoSided(true),
        Action::LightSides(5),
    ] {
        assert!(s.apply(&bad).is_err(), "{bad:?} was accepted");
    }
    s.apply(&Action::Select(Some(Selection::ShapeLight(sphere)))).unwrap();
    assert!(s.apply(&Action::TubeCaps(true)).is_err());
    assert!(s.apply(&Action::Select(Some(Selection::ShapeLight(99)))).is_err());
    assert_eq!(s.scene, scene);
}
