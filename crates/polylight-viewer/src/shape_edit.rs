//! Editing a [`ShapeLight`] (tube, disk, ellipse, sphere): move, rotate, scale, radius, tube
//! endpoints and caps, disk normal, one-/two-sided. Each result is rebuilt through the
//! `polylight::shape` constructors (the checks the scene loader applies), so an edit that would
//! make an invalid shape is refused and the light stays as it was. Also the ray test that
//! picks a shape light with the mouse.

use crate::light_edit::EditError;
use glam::{DQuat, DVec3};
use polylight::Sides;
use polylight::shape::{Ellipse, Shape, ShapeError, Sphere, Tube};
use polylight_render::ShapeLight;

/// Relative tolerance for "this ellipse is a disk" (equal, orthogonal semi-axes): rounding of
/// `any_orthonormal_vector` and of a rotation stays far below it.
pub const DISK_TOLERANCE: f64 = 1e-9;

fn refused(e: ShapeError) -> EditError {
    EditError::Value(format!("the edited shape is not valid: {e}"))
}

/// The shape's name as the scene file writes it (`"tube"`, `"disk"`, `"ellipse"`, `"sphere"`).
#[must_use]
pub fn kind(shape: &Shape) -> &'static str {
    match shape {
        Shape::Tube(_) => "tube",
        Shape::Ellipse(e) if disk(e).is_some() => "disk",
        Shape::Ellipse(_) => "ellipse",
        Shape::Sphere(_) => "sphere",
    }
}

/// `(normal, radius)` if the ellipse is a disk: semi-axes of equal length and orthogonal (to
/// [`DISK_TOLERANCE`]); the normal is `axis_u x axis_v`, its emitting side.
#[must_use]
pub fn disk(e: &Ellipse) -> Option<(DVec3, f64)> {
    let (u, v) = (e.axis_u(), e.axis_v());
    let (lu, lv) = (u.length(), v.length());
    let equal = (lu - lv).abs() <= DISK_TOLERANCE * lu.max(lv);
    let orthogonal = u.dot(v).abs() <= DISK_TOLERANCE * lu * lv;
    (equal && orthogonal).then(|| (u.cross(v).normalize(), lu))
}

/// The point edits rotate and scale about (tube: the middle of its axis).
#[must_use]
pub fn centre(shape: &Shape) -> DVec3 {
    match shape {
        Shape::Tube(t) => 0.5 * (t.p0() + t.p1()),
        Shape::Ellipse(e) => e.center(),
        Shape::Sphere(s) => s.center(),
    }
}

/// The radius the panel edits: a tube's or sphere's radius, a disk's radius, an ellipse's
/// longer semi-axis.
#[must_use]
pub fn radius(shape: &Shape) -> f64 {
    match shape {
        Shape::Tube(t) => t.radius(),
        Shape::Ellipse(e) => e.axis_u().length().max(e.axis_v().length()),
        Shape::Sphere(s) => s.radius(),
    }
}

/// Whether the shape emits on both sides (tubes and spheres: their whole surface emits).
#[must_use]
pub fn two_sided(shape: &Shape) -> bool {
    matches!(shape, Shape::Ellipse(e) if e.sides() == Sides::Two)
}

fn with_shape(light: &ShapeLight, shape: Result<Shape, ShapeError>) -> Result<ShapeLight, EditError> {
    Ok(ShapeLight { shape: shape.map_err(refused)?, ..light.clone() })
}

/// The shape with every point mapped by `f` (an affine map about [`centre`]) and every
/// semi-axis by `axis`, radius times `factor`.
fn mapped(
    shape: &Shape,
    point: impl Fn(DVec3) -> DVec3,
    axis: impl Fn(DVec3) -> DVec3,
    factor: f64,
) -> Result<Shape, ShapeError> {
    Ok(match shape {
        Shape::Tube(t) => Shape::Tube(Tube::new(point(t.p0()), point(t.p1()), t.radius() * factor, t.caps())?),
        Shape::Ellipse(e) => {
            Shape::Ellipse(Ellipse::new(point(e.center()), axis(e.axis_u()), axis(e.axis_v()), e.sides())?)
        }
        Shape::Sphere(s) => Shape::Sphere(Sphere::new(point(s.center()), s.radius() * factor)?),
    })
}

/// Translated by `delta` (world space).
pub fn translate(light: &ShapeLight, delta: DVec3) -> Result<ShapeLight, EditError> {
    if !delta.is_finite() {
        return Err(EditError::Value(format!("the offset must be finite, got {delta}")));
    }
    with_shape(light, mapped(&light.shape, |p| p + delta, |a| a, 1.0))
}

/// Rotated by `degrees` about the line through [`centre`] along `axis` (right-handed).
pub fn rotate(light: &ShapeLight, axis: DVec3, degrees: f64) -> Result<ShapeLight, EditError> {
    let Some(axis) = axis.try_normalize().filter(|_| degrees.is_finite()) else {
        return Err(EditError::Value(format!("cannot rotate by {degrees} degrees about {axis}")));
    };
    let c = centre(&light.shape);
    let q = DQuat::from_axis_angle(axis, degrees.to_radians());
    with_shape(light, mapped(&light.shape, |p| c + q * (p - c), |a| q * a, 1.0))
}

/// Scaled by `factor` (> 0) about [`centre`] (size and radius).
pub fn scale(light: &ShapeLight, factor: f64) -> Result<ShapeLight, EditError> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(EditError::Value(format!("the scale factor must be finite and > 0, got {factor}")));
    }
    let c = centre(&light.shape);
    with_shape(light, mapped(&light.shape, |p| c + (p - c) * factor, |a| a * factor, factor))
}

/// A new [`radius`] (> 0): a tube's or sphere's radius; an ellipse's semi-axes scaled so the
/// longer one has this length.
pub fn set_radius(light: &ShapeLight, value: f64) -> Result<ShapeLight, EditError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(EditError::Value(format!("the radius must be finite and > 0, got {value}")));
    }
    let shape = match &light.shape {
        Shape::Tube(t) => Tube::new(t.p0(), t.p1(), value, t.caps()).map(Shape::Tube),
        Shape::Sphere(s) => Sphere::new(s.center(), value).map(Shape::Sphere),
        Shape::Ellipse(e) => {
            let f = value / radius(&light.shape);
            Ellipse::new(e.center(), e.axis_u() * f, e.axis_v() * f, e.sides()).map(Shape::Ellipse)
        }
    };
    with_shape(light, shape)
}

/// A tube's endpoint `end` (0: `p0`, 1: `p1`) moved to `p`.
pub fn set_tube_end(light: &ShapeLight, end: usize, p: DVec3) -> Result<ShapeLight, EditError> {
    let Shape::Tube(t) = &light.shape else { return Err(EditError::Value("the light is not a tube".into())) };
    let (p0, p1) = match end {
        0 => (p, t.p1()),
        1 => (t.p0(), p),
        _ => return Err(EditError::Value(format!("a tube has endpoints 0 and 1, not {end}"))),
    };
    with_shape(light, Tube::new(p0, p1, t.radius(), t.caps()).map(Shape::Tube))
}

/// A tube with or without end caps.
pub fn set_caps(light: &ShapeLight, caps: bool) -> Result<ShapeLight, EditError> {
    let Shape::Tube(t) = &light.shape else { return Err(EditError::Value("the light is not a tube".into())) };
    with_shape(light, Tube::new(t.p0(), t.p1(), t.radius(), caps).map(Shape::Tube))
}

/// A disk facing `normal` (its emitting side), same centre and radius.
pub fn set_disk_normal(light: &ShapeLight, normal: DVec3) -> Result<ShapeLight, EditError> {
    let Shape::Ellipse(e) = &light.shape else { return Err(EditError::Value("the light is not a disk".into())) };
    let Some((_, r)) = disk(e) else { return Err(EditError::Value("the ellipse is not a disk".into())) };
    with_shape(light, Ellipse::disk(e.center(), normal, r, e.sides()).map(Shape::Ellipse))
}

/// A disk or ellipse emitting on one side or both (tubes and spheres refuse: they have no back).
pub fn set_two_sided(light: &ShapeLight, two: bool) -> Result<ShapeLight, EditError> {
    let Shape::Ellipse(e) = &light.shape else {
        return Err(EditError::Value(format!("a {} emits from its whole surface", kind(&light.shape))));
    };
    let sides = if two { Sides::Two } else { Sides::One };
    with_shape(light, Ellipse::new(e.center(), e.axis_u(), e.axis_v(), sides).map(Shape::Ellipse))
}

/// Distance along the unit ray `origin + t dir` (t > 0) to the shape, if it hits: exact for
/// spheres and ellipses (plane hit inside the ellipse); a tube is tested as the capsule of its
/// axis (closest approach of the ray to the segment within the radius).
#[must_use]
pub fn ray_shape(origin: DVec3, dir: DVec3, shape: &Shape) -> Option<f64> {
    let t = match shape {
        Shape::Sphere(s) => {
            let oc = origin - s.center();
            let b = oc.dot(dir);
            let disc = b * b - (oc.length_squared() - s.radius() * s.radius());
            let root = disc.sqrt();
            if -b - root > 0.0 { -b - root } else { -b + root }
        }
        Shape::Ellipse(e) => {
            let n = e.axis_u().cross(e.axis_v());
            let t = (e.center() - origin).dot(n) / dir.dot(n);
            // (x, y) in the semi-axis basis: inside when x^2 + y^2 <= 1.
            let d = origin + dir * t - e.center();
            let (u, v) = (e.axis_u(), e.axis_v());
            let (uu, uv, vv) = (u.dot(u), u.dot(v), v.dot(v));
            let det = uu * vv - uv * uv;
            let (du, dv) = (d.dot(u), d.dot(v));
            let (x, y) = ((vv * du - uv * dv) / det, (uu * dv - uv * du) / det);
            let off_plane = (d - u * x - v * y).length() > 1e-9 * (1.0 + d.length());
            if x * x + y * y <= 1.0 && !off_plane { t } else { f64::NAN }
        }
        Shape::Tube(tube) => {
            // Closest points of the ray and the axis segment (Ericson, "Real-Time Collision
            // Detection", 2005, section 5.1.9).
            let (a, axis) = (tube.p0(), tube.p1() - tube.p0());
            let r = origin - a;
            let (aa, ad, ar, dr) = (axis.dot(axis), axis.dot(dir), axis.dot(r), dir.dot(r));
            let denom = aa - ad * ad;
            let s = if denom > 1e-12 * aa { ((ar - ad * dr) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let t = (s * ad - dr).max(0.0);
            let gap = (origin + dir * t - (a + axis * s)).length();
            if gap <= tube.radius() { t } else { f64::NAN }
        }
    };
    (t > 0.0 && t.is_finite()).then_some(t)
}

/// The index of the nearest shape light the ray hits, with its distance.
#[must_use]
pub fn pick_shape_light(origin: DVec3, dir: DVec3, lights: &[ShapeLight]) -> Option<(usize, f64)> {
    lights
        .iter()
        .enumerate()
        .filter_map(|(i, l)| ray_shape(origin, dir, &l.shape).map(|t| (i, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}
