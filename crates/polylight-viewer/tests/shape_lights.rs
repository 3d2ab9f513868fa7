//! Shape lights in the viewer: the ray tests of `shape_edit`, a click through the mouse path,
//! and the script commands that edit them.

use glam::DVec3;
use polylight::Sides;
use polylight::shape::{Ellipse, Shape, Sphere, Tube};
use polylight_render::{Scene, ShapeLight};
use polylight_viewer::controls::{Button, Mouse};
use polylight_viewer::script::{Step, parse};
use polylight_viewer::session::{Action, Selection, Session};
use polylight_viewer::shape_edit::{centre, ray_shape};

#[test]
fn rays_hit_and_miss_each_shape_where_they_should() {
    let o = DVec3::new(0.0, 0.0, 5.0);
    let down = DVec3::NEG_Z;
    let sphere = Shape::Sphere(Sphere::new(DVec3::ZERO, 0.5).unwrap());
    assert!((ray_shape(o, down, &sphere).unwrap() - 4.5).abs() < 1e-12);
    assert!(ray_shape(o + DVec3::X * 0.51, down, &sphere).is_none());
    // From inside, the far side.
    assert!((ray_shape(DVec3::ZERO, down, &sphere).unwrap() - 0.5).abs() < 1e-12);
    let disk = Shape::Ellipse(Ellipse::disk(DVec3::ZERO, DVec3::Z, 1.0, Sides::One).unwrap());
    assert!((ray_shape(o + DVec3::X * 0.99, down, &disk).unwrap() - 5.0).abs() < 1e-12);
    assert!(ray_shape(o + DVec3::X * 1.01, down, &disk).is_none());
    let ellipse = Shape::Ellipse(Ellipse::new(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 0.5, Sides::Two).unwrap());
    assert!(ray_shape(o + DVec3::X * 1.9, down, &ellipse).is_some());
    assert!(ray_shape(o + DVec3::Y * 0.6, down, &ellipse).is_none());
    let tube = Shape::Tube(Tube::new(DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), 0.1, false).unwrap());
    // Closest approach at the axis: t = 5 (within the radius: a hit).
    assert!((ray_shape(o + DVec3::Y * 0.05, down, &tube).unwrap() - 5.0).abs() < 1e-12);
    assert!(ray_shape(o + DVec3::Y * 0.15, down, &tube).is_none());
    assert!(ray_shape(o + DVec3::X * 1.2, down, &tube).is_none());
    // Behind the ray's origin: no hit.
    assert!(ray_shape(o, DVec3::Z, &sphere).is_none());
}

#[test]
fn a_click_on_a_shape_light_selects_it() {
    let mut scene = Scene::default_scene();
    let camera = scene.camera;
    // A sphere light straight ahead of the camera, nearer than anything in the scene.
    let at = camera.position + camera.forward() * 1.0;
    scene.shape_lights.push(ShapeLight {
        shape: Shape::Sphere(Sphere::new(at, 0.05).unwrap()),
        color: DVec3::ONE,
        intensity: 1.0,
    });
    let index = scene.shape_lights.len() - 1;
    let mut session = Session::new(scene);
    let view = (640.0, 360.0);
    let (x, y) = session.camera.project(at, view.0, view.1).unwrap();
    let mut mouse = Mouse::default();
    mouse.moved(x, y, &session, view);
    mouse.press(Button::Left);
    let actions = mouse.release(Button::Left, &session, view, &|_, _| Some(0));
    assert_eq!(actions, vec![Action::Select(Some(Selection::ShapeLight(index)))]);
    session.apply(&actions[0]).unwrap();
    // A ctrl-drag then moves it.
    let before = centre(&session.scene.shape_lights[index].shape);
    mouse.modifiers.ctrl = true;
    mouse.press(Button::Left);
    for a in mouse.moved(x + 20.0, y, &session, view) {
        session.apply(&a).unwrap();
    }
    let after = centre(&session.scene.shape_lights[index].shape);
    assert!((after - before).length() > 1e-3, "the drag moved the light: {before} -> {after}");
}

#[test]
fn shape_light_script_commands_parse_and_bad_ones_name_the_line() {
    let steps =
        parse("select-shape-light 2\nlight-radius 0.25\ntube-end 1 0 2 0.5\ntube-caps true\ndisk-normal 0 -1 0\n", "s")
            .unwrap();
    assert_eq!(
        steps,
        vec![
            Step::Act(Action::Select(Some(Selection::ShapeLight(2)))),
            Step::Act(Action::LightRadius(0.25)),
            Step::Act(Action::TubeEnd(1, DVec3::new(0.0, 2.0, 0.5))),
            Step::Act(Action::TubeCaps(true)),
            Step::Act(Action::DiskNormal(DVec3::NEG_Y)),
        ]
    );
    for (bad, what) in
        [("tube-end 2 0 0 0", "endpoint 0 or 1"), ("tube-caps maybe", "true or false"), ("light-radius", "needs 1")]
    {
        let e = parse(&format!("frames 1\n{bad}\n"), "s").unwrap_err();
        assert_eq!(e.line, 2, "{bad}");
        assert!(e.message.contains(what), "{bad}: {}", e.message);
    }
}
