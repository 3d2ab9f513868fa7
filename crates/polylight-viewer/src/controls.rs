//! Mouse and keyboard to [`Action`]s: the same mapping for real winit events and scripted
//! ones.
//!
//! - Left drag: orbit. Right drag, or shift + left drag: pan. Wheel: zoom.
//! - Left click: select the light under the mouse, else the object (its material), else nothing.
//! - With a light selected: ctrl + left drag moves it in the plane facing the camera through
//!   its centroid; ctrl + right drag rotates it (horizontal: about the camera's up axis,
//!   vertical: about its right axis); ctrl + wheel scales it.

use crate::picking::{pick_light, ray_light};
use crate::session::{Action, Selection, Session};
use crate::shape_edit::pick_shape_light;

/// Degrees of light rotation per pixel of ctrl + right drag.
const ROTATE_DEGREES_PER_PIXEL: f64 = 0.4;
/// Light scale factor per ctrl + wheel step.
const SCALE_PER_STEP: f64 = 1.1;
/// A press and release closer than this (pixels) is a click, not a drag.
const CLICK_SLOP: f64 = 3.0;

/// A mouse button the viewer uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    /// Primary.
    Left,
    /// Secondary.
    Right,
}

/// Modifier keys held.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Modifiers {
    /// Shift.
    pub shift: bool,
    /// Control.
    pub ctrl: bool,
}

/// Mouse state between events.
#[derive(Clone, Debug, Default)]
pub struct Mouse {
    /// Cursor position in pixels (y down).
    pub cursor: (f64, f64),
    pressed: Option<(Button, (f64, f64), f64)>,
    /// Modifiers now.
    pub modifiers: Modifiers,
}

/// The picked object under a pixel, from the renderer's object buffer (0 = none).
pub type ObjectAt<'a> = &'a dyn Fn(f64, f64) -> Option<usize>;

impl Mouse {
    /// Button pressed at the cursor.
    pub fn press(&mut self, button: Button) {
        self.pressed = Some((button, self.cursor, 0.0));
    }

    /// Cursor moved to `(x, y)`: the actions of a drag in progress.
    pub fn moved(&mut self, x: f64, y: f64, session: &Session, view: (f64, f64)) -> Vec<Action> {
        let (dx, dy) = (x - self.cursor.0, y - self.cursor.1);
        self.cursor = (x, y);
        let Some((button, _, travel)) = &mut self.pressed else { return Vec::new() };
        *travel += dx.abs() + dy.abs();
        let light = session.selected_light_centre().is_some();
        match (*button, self.modifiers) {
            (Button::Left, Modifiers { ctrl: true, .. }) if light => move_light(session, dx, dy, view),
            (Button::Right, Modifiers { ctrl: true, .. }) if light => {
                let (right, up) = session.camera.basis();
                vec![
                    Action::RotateLight(up, dx * ROTATE_DEGREES_PER_PIXEL),
                    Action::RotateLight(right, dy * ROTATE_DEGREES_PER_PIXEL),
                ]
            }
            (Button::Left, Modifiers { shift: false, .. }) => vec![Action::Orbit(dx, dy)],
            _ => vec![Action::Pan(dx, dy)],
        }
    }

    /// Button released: a click selects what is under the cursor.
    pub fn release(
        &mut self,
        button: Button,
        session: &Session,
        view: (f64, f64),
        object_at: ObjectAt<'_>,
    ) -> Vec<Action> {
        let Some((pressed, _, travel)) = self.pressed.take() else { return Vec::new() };
        if pressed != button || button != Button::Left || travel > CLICK_SLOP {
            return Vec::new();
        }
        let (x, y) = self.cursor;
        let dir = session.camera.ray_direction(x, y, view.0, view.1);
        let eye = session.camera.camera.position;
        // The nearest light of either kind, else the object under the mouse.
        let polygon = pick_light(eye, dir, &session.scene.lights)
            .and_then(|i| ray_light(eye, dir, &session.scene.lights[i]).map(|t| (Selection::Light(i), t)));
        let shape = pick_shape_light(eye, dir, &session.scene.shape_lights).map(|(i, t)| (Selection::ShapeLight(i), t));
        let selection = match (polygon, shape) {
            (Some(a), Some(b)) => Some(if b.1 < a.1 { b.0 } else { a.0 }),
            (a, b) => a.or(b).map(|(s, _)| s),
        }
        .or_else(|| object_at(x, y).map(Selection::Object));
        vec![Action::Select(selection)]
    }

    /// Wheel by `steps` (positive: away from the user, zoom in).
    #[must_use]
    pub fn scroll(&self, steps: f64, session: &Session) -> Vec<Action> {
        if self.modifiers.ctrl && session.selected_light_centre().is_some() {
            vec![Action::ScaleLight(SCALE_PER_STEP.powf(steps))]
        } else {
            vec![Action::Zoom(steps)]
        }
    }
}

/// The world offset that keeps the selected light's centroid under the mouse: a pixel at the
/// centroid's depth `z` spans `2 z tan(fov/2) / height` metres.
fn move_light(session: &Session, dx: f64, dy: f64, view: (f64, f64)) -> Vec<Action> {
    let Some(centre) = session.selected_light_centre() else { return Vec::new() };
    let cam = &session.camera.camera;
    let depth = (centre - cam.position).dot(cam.forward()).max(1e-3);
    let metres = 2.0 * depth * (cam.fov_y_deg.to_radians() * 0.5).tan() / view.1.max(1.0);
    let (right, up) = session.camera.basis();
    vec![Action::MoveLight((right * dx - up * dy) * metres)]
}
