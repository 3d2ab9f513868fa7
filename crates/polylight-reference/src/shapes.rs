//! Monte Carlo ground truth for tube, disk, ellipse and sphere lights (radiance 1 on every
//! emitting surface), with the same estimators as the polygon lights: one BRDF sample (VNDF for
//! GGX, cosine for diffuse) and one light sample per iteration, balance heuristic (Veach and
//! Guibas 1995). Never calls the core crate.
//!
//! Light sampling and ray hits per shape:
//! - **tube** ([`tube`]): uniform area sampling of its surface (the side, both of whose walls
//!   emit, and the caps when closed) with a visibility test, since a sampled point can be hidden
//!   behind the tube's near wall; the ray hit is the first intersection with the side
//!   (outer or inner wall, seen through an open end) or a cap.
//! - **disk / ellipse** ([`ellipse`]): uniform area sampling (the unit disk mapped by the
//!   semi-axes), ray-plane hit with an inside test.
//! - **sphere** ([`sphere`]): uniform sampling of the cone it subtends (solid angle), the ray
//!   hits it iff it is in the cone; from inside, every direction above the horizon.
//!
//! Parts below the horizon (`L.z <= 0`) contribute nothing: the integrands are zero there.

pub mod ellipse;
mod estimator;
pub mod sphere;
pub mod tube;

pub use estimator::{ShapeReference, shape_diffuse, shape_reference, shape_specular};

use crate::error::ReferenceError;
use glam::DVec3;

/// A light shape in the local frame (normal +z, positions relative to the shading point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReferenceShape {
    /// A cylinder of `radius` about `p0 p1`; `caps` closes its ends. Both walls emit.
    Tube {
        /// First endpoint of the axis.
        p0: DVec3,
        /// Second endpoint of the axis.
        p1: DVec3,
        /// Radius.
        radius: f64,
        /// Whether the ends are closed by emitting disks.
        caps: bool,
    },
    /// The ellipse `center + cos t axis_u + sin t axis_v`; one-sided ellipses emit toward
    /// `axis_u x axis_v`.
    Ellipse {
        /// Centre.
        center: DVec3,
        /// First semi-axis vector.
        axis_u: DVec3,
        /// Second semi-axis vector.
        axis_v: DVec3,
        /// Whether both sides emit.
        two_sided: bool,
    },
    /// A sphere.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius.
        radius: f64,
    },
}

impl ReferenceShape {
    /// A disk as an ellipse: semi-axes `radius` along two unit vectors `u`, `v` with
    /// `u x v = normal / |normal|`, so a one-sided disk emits toward `normal`.
    pub fn disk(center: DVec3, normal: DVec3, radius: f64, two_sided: bool) -> Result<Self, ReferenceError> {
        let n = check_direction("normal", normal)?;
        check_radius("radius", radius)?;
        // Any unit vector orthogonal to n (Frisvad-style choice of the smaller component).
        let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let u = n.cross(helper).normalize();
        let v = n.cross(u);
        Ok(ReferenceShape::Ellipse { center, axis_u: u * radius, axis_v: v * radius, two_sided })
    }
}

/// A shape ready for sampling and ray hits from the origin.
pub(crate) trait Emitter {
    /// One light sample from three uniforms: the unit direction and the solid-angle density of
    /// the technique there, `None` when the sampled point is hidden (it then contributes 0).
    fn sample(&self, u: [f64; 3]) -> Option<(DVec3, f64)>;
    /// The technique's solid-angle density in the unit direction `l` if the ray from the origin
    /// along `l` hits the emitter, `None` otherwise.
    fn pdf(&self, l: DVec3) -> Option<f64>;
}

/// A prepared light of any shape (`None` parts light nothing).
pub enum Prepared {
    /// A tube.
    Tube(tube::PreparedTube),
    /// An ellipse or disk.
    Ellipse(ellipse::PreparedEllipse),
    /// A sphere.
    Sphere(sphere::PreparedSphere),
}

impl Prepared {
    /// Validates and prepares `shape`; `Ok(None)` when it lights the origin not at all (a
    /// one-sided ellipse seen from behind, or a plane through the origin).
    pub fn new(shape: &ReferenceShape) -> Result<Option<Self>, ReferenceError> {
        Ok(match *shape {
            ReferenceShape::Tube { p0, p1, radius, caps } => {
                Some(Prepared::Tube(tube::PreparedTube::new(p0, p1, radius, caps)?))
            }
            ReferenceShape::Ellipse { center, axis_u, axis_v, two_sided } => {
                ellipse::PreparedEllipse::new(center, axis_u, axis_v, two_sided)?.map(Prepared::Ellipse)
            }
            ReferenceShape::Sphere { center, radius } => {
                Some(Prepared::Sphere(sphere::PreparedSphere::new(center, radius)?))
            }
        })
    }

    /// One light sample (see the module docs): direction and solid-angle density, `None` when
    /// the sampled point is hidden.
    pub fn sample(&self, u: [f64; 3]) -> Option<(DVec3, f64)> {
        self.emitter().sample(u)
    }

    /// The light technique's solid-angle density along `l` if that ray hits the light.
    pub fn pdf(&self, l: DVec3) -> Option<f64> {
        self.emitter().pdf(l)
    }

    fn emitter(&self) -> &dyn Emitter {
        match self {
            Prepared::Tube(t) => t,
            Prepared::Ellipse(e) => e,
            Prepared::Sphere(s) => s,
        }
    }
}

pub(crate) fn check_point(field: &'static str, p: DVec3) -> Result<DVec3, ReferenceError> {
    if p.is_finite() {
        Ok(p)
    } else {
        Err(ReferenceError::InvalidShape { field, reason: format!("{p} is not finite") })
    }
}

pub(crate) fn check_direction(field: &'static str, p: DVec3) -> Result<DVec3, ReferenceError> {
    let p = check_point(field, p)?;
    let largest = p.abs().max_element();
    (p / largest)
        .try_normalize()
        .filter(|_| largest > 0.0)
        .ok_or_else(|| ReferenceError::InvalidShape { field, reason: format!("{p} has zero length") })
}

pub(crate) fn check_radius(field: &'static str, r: f64) -> Result<f64, ReferenceError> {
    if r.is_finite() && r > 0.0 {
        Ok(r)
    } else {
        Err(ReferenceError::InvalidShape { field, reason: format!("{r} must be finite and positive") })
    }
}
