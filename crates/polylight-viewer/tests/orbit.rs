//! Camera math: orbit, pan, zoom, projection against `polylight_render::CameraRays`.

use glam::DVec3;
use polylight_render::{CameraRays, Scene};
use polylight_viewer::orbit::{OrbitCamera, ZOOM_PER_STEP};

fn cam() -> OrbitCamera {
    OrbitCamera::new(Scene::default_scene().camera)
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

#[test]
fn orbit_keeps_distance_and_look_at_and_undoes() {
    let mut c = cam();
    let start = c.camera;
    let d0 = (start.position - start.look_at).length();
    c.orbit(120.0, 0.0);
    assert_eq!(c.camera.look_at, start.look_at);
    assert!(((c.camera.position - c.camera.look_at).length() - d0).abs() < 1e-12);
    assert!(!close(c.camera.position, start.position, 0.1), "a 120-pixel orbit must move the eye");
    // Pure yaw is about the up axis: the height above look_at is unchanged.
    assert!((c.camera.position.y - start.position.y).abs() < 1e-12);
    c.orbit(-120.0, 0.0);
    assert!(close(c.camera.position, start.position, 1e-12));
    c.orbit(0.0, 50.0);
    c.orbit(0.0, -50.0);
    assert!(close(c.camera.position, start.position, 1e-12));
}

#[test]
fn orbit_stops_short_of_the_poles() {
    for dy in [1e5, -1e5] {
        let mut c = cam();
        c.orbit(0.0, dy);
        let f = c.camera.forward();
        // The scene format needs up not parallel to the view: |f x up| >= 1e-6.
        assert!(f.cross(c.camera.up).length() > 1e-3, "dy {dy}: forward {f}");
        let polar = (c.camera.position - c.camera.look_at).normalize().dot(DVec3::Y).acos();
        assert!(polar > 0.01 && polar < std::f64::consts::PI - 0.01, "polar {polar}");
    }
}

#[test]
fn ray_direction_is_camera_rays_and_project_inverts_it() {
    let c = cam();
    let (w, h) = (64u32, 36u32);
    let rays = CameraRays::new(&c.camera, w, h);
    for (x, y) in [(0u32, 0u32), (10, 20), (63, 35), (32, 18)] {
        let d = c.ray_direction(f64::from(x) + 0.5, f64::from(y) + 0.5, f64::from(w), f64::from(h));
        assert!(close(d, rays.ray(x, y).dir, 1e-12), "pixel ({x}, {y})");
        let p = c.camera.position + d * 3.7;
        let (px, py) = c.project(p, f64::from(w), f64::from(h)).expect("in front");
        assert!((px - (f64::from(x) + 0.5)).abs() < 1e-9 && (py - (f64::from(y) + 0.5)).abs() < 1e-9);
    }
    assert!(c.project(c.camera.position - c.camera.forward(), 64.0, 36.0).is_none(), "behind the eye");
}

#[test]
fn pan_moves_the_look_at_point_with_the_mouse() {
    let mut c = cam();
    let (w, h) = (1280.0, 720.0);
    let start = c.camera;
    let before = c.project(start.look_at, w, h).unwrap();
    c.pan(40.0, -25.0, h);
    // The old look_at point follows the mouse by (40, -25) pixels.
    let after = c.project(start.look_at, w, h).unwrap();
    assert!((after.0 - before.0 - 40.0).abs() < 1e-9, "{before:?} -> {after:?}");
    assert!((after.1 - before.1 + 25.0).abs() < 1e-9, "{before:?} -> {after:?}");
    assert!(close(c.camera.position - c.camera.look_at, start.position - start.look_at, 1e-12));
}

#[test]
fn zoom_scales_the_distance_and_reset_restores() {
    let mut c = cam();
    let start = c.camera;
    let d0 = (start.position - start.look_at).length();
    c.zoom(3.0);
    let d = (c.camera.position - c.camera.look_at).length();
    assert!((d - d0 * (-3.0 * ZOOM_PER_STEP).exp()).abs() < 1e-12);
    assert!(close(c.camera.forward(), start.forward(), 1e-12));
    c.zoom(1e6);
    assert!((c.camera.position - c.camera.look_at).length() >= 1e-3 * 0.999, "never onto look_at");
    c.orbit(33.0, 12.0);
    c.reset();
    assert_eq!(c.camera, start);
}
