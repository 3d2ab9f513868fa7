//! The shading query and its validation.

use crate::error::ReferenceError;
use crate::light::PreparedLight;
use glam::DVec3;

/// Smallest accepted GGX `alpha`.
pub const ALPHA_MIN: f64 = 1e-4;
/// Largest accepted GGX `alpha`.
pub const ALPHA_MAX: f64 = 1.0;

/// One shading configuration in the local frame (normal `+z`, shading point
/// at the origin).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// Polygon vertices relative to the shading point (planar, simple,
    /// convex or not, at least 3). For a one-sided light the winding is
    /// counter-clockwise as seen from the lit side.
    pub vertices: Vec<DVec3>,
    /// View direction `V` (towards the viewer), `V.z > 0`. It is normalised
    /// internally.
    pub view: DVec3,
    /// GGX `alpha` in `[1e-4, 1]` (`alpha = roughness^2`).
    pub alpha: f64,
    /// Schlick Fresnel reflectance at normal incidence, in `[0, 1]`.
    pub f0: f64,
    /// Whether the light emits from both sides.
    pub two_sided: bool,
}

/// Validates a vertex list (count, finiteness).
pub(crate) fn check_vertices(vertices: &[DVec3]) -> Result<(), ReferenceError> {
    if vertices.len() < 3 {
        return Err(ReferenceError::TooFewVertices { count: vertices.len() });
    }
    if let Some((index, &vertex)) = vertices.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ReferenceError::NonFiniteVertex { index, vertex });
    }
    Ok(())
}

/// Validates the BRDF parameters; returns the normalised view.
pub(crate) fn check_brdf(alpha: f64, view: DVec3, f0: f64, samples: u32) -> Result<DVec3, ReferenceError> {
    if !view.is_finite() {
        return Err(ReferenceError::NonFiniteView { view });
    }
    if view.z <= 0.0 {
        return Err(ReferenceError::ViewBelowHorizon { view });
    }
    if !(ALPHA_MIN..=ALPHA_MAX).contains(&alpha) {
        return Err(ReferenceError::AlphaOutOfRange { alpha });
    }
    if !(0.0..=1.0).contains(&f0) {
        return Err(ReferenceError::F0OutOfRange { f0 });
    }
    if samples == 0 {
        return Err(ReferenceError::ZeroSamples);
    }
    // view.z > 0 and finite, so the length is positive; it may overflow for
    // huge components, so scale first.
    let scaled = view / view.abs().max_element();
    Ok(scaled.normalize())
}

/// A validated query: normalised view and the prepared light (`None` when
/// the light contributes exactly zero).
pub(crate) struct Prepared {
    pub view: DVec3,
    pub alpha: f64,
    pub f0: f64,
    pub light: Option<PreparedLight>,
}

/// Validates everything in `query` (vertices first, then the BRDF
/// parameters, then the polygon's geometry).
pub(crate) fn prepare(query: &Query, samples: u32) -> Result<Prepared, ReferenceError> {
    check_vertices(&query.vertices)?;
    let view = check_brdf(query.alpha, query.view, query.f0, samples)?;
    let light = PreparedLight::new(&query.vertices, query.two_sided)?;
    Ok(Prepared { view, alpha: query.alpha, f0: query.f0, light })
}
