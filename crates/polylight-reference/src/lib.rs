//! Monte Carlo ground truth for polylight.
//!
//! This crate computes reference values for polygonal area lights shaded with
//! an isotropic GGX specular lobe and a Lambertian diffuse lobe. It never uses
//! the Linearly Transformed Cosines code of the core crate: it has its own
//! `f64` GGX implementation ([`ggx`]), its own polygon geometry, and an
//! independent quadrature ([`diffuse_quadrature`]) for the diffuse term.
//!
//! # Example
//!
//! A unit square 1 m above the shading point, facing it (counter-clockwise from below):
//!
//! ```
//! use glam::DVec3;
//! use polylight_reference::{Query, diffuse_quadrature, specular_mis};
//!
//! let vertices = [[-0.5, -0.5], [-0.5, 0.5], [0.5, 0.5], [0.5, -0.5]].map(|[x, y]| DVec3::new(x, y, 1.0));
//! let view = DVec3::new(0.5, 0.0, 1.0); // normalised internally
//! let query = Query { vertices: vertices.to_vec(), view, alpha: 0.25, f0: 0.04, two_sided: false };
//! let specular = specular_mis(&query, 4096, 1)?; // seeded: the same mean every run
//! let diffuse = diffuse_quadrature(&vertices, false)?;
//! assert!(specular.mean > 0.0 && specular.stderr < 0.1 * specular.mean);
//! assert!(diffuse > 0.0 && diffuse < 1.0);
//! # Ok::<(), polylight_reference::ReferenceError>(())
//! ```
//!
//! # Conventions
//! - Local shading frame: normal `+z`, shading point at the origin; polygon
//!   vertices are positions relative to it. View `V` is a unit vector with
//!   `V.z > 0` (any azimuth). All arithmetic and accumulators are `f64`.
//! - GGX with width `alpha` in `[1e-4, 1]` (`alpha = roughness^2`):
//!   `D(m) = alpha^2 / (pi (m.z^2 (alpha^2 - 1) + 1)^2)` (Walter et al. 2007),
//!   `Lambda(w) = (-1 + sqrt(1 + alpha^2 tan^2 theta_w)) / 2`,
//!   height-correlated `G2 = 1 / (1 + Lambda(V) + Lambda(L))` (Heitz 2014),
//!   `f cos(theta_L) = D(H) G2 / (4 V.z)` for `L.z > 0`, `H = normalize(V + L)`,
//!   Fresnel `F = f0 + (1 - f0)(1 - V.H)^5` (Schlick 1994).
//! - BRDF sampling draws visible normals (Heitz 2018; spherical caps, Dupuy &
//!   Benyoub 2023): `pdf(L) = G1(V) max(0, V.H) D(H) / V.z / (4 V.H)`.
//! - Lights: planar simple polygons (convex or not), radiance 1. A one-sided
//!   light emits toward its Newell normal `n` (counter-clockwise winding seen
//!   from the lit side) and lights the origin iff `dot(n, p0) < 0`;
//!   two-sided lights emit on both sides. Parts below the horizon (`z < 0`)
//!   contribute nothing.
//! - `specular = \int_light f(V, L) cos(theta_L) F dL`,
//!   `diffuse = (1/pi) \int_light max(0, L.z) dL`.
//!
//! Estimators are seeded (`rand_pcg::Pcg64::seed_from_u64(seed)`) and
//! deterministic; each returns the mean and the standard error of the mean
//! of `samples` independent per-iteration values. Invalid input is reported
//! as a [`ReferenceError`]; nothing panics and no NaN is returned.

pub mod beckmann;
mod brdf;
pub mod burley;
pub mod charlie;
mod diffuse;
mod error;
mod estimate;
mod estimator;
pub mod ggx;
mod light;
mod polygon;
pub mod quadrature;
mod query;
pub mod shapes;
mod specular;
mod textured;

pub use brdf::{Brdf, brdf_albedo, lobe_integral};
pub use diffuse::{diffuse_cosine_sampling, diffuse_light_sampling, diffuse_mis};
pub use error::ReferenceError;
pub use estimate::Estimate;
pub use light::PreparedLight;
pub use quadrature::diffuse_quadrature;
pub use query::{ALPHA_MAX, ALPHA_MIN, Query};
pub use shapes::{ReferenceShape, ShapeReference, shape_diffuse, shape_reference, shape_specular};
pub use specular::{directional_albedo, specular_brdf_sampling, specular_light_sampling, specular_mis};
pub use textured::{QuadMap, TextureImage, TexturedError, TexturedReference, textured_reference};

/// Reference specular and diffuse values for one query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// `\int_light f_GGX cos F dL`, by [`specular_mis`].
    pub specular: Estimate,
    /// `(1/pi) \int_light max(0, L.z) dL`, by [`diffuse_mis`].
    pub diffuse: Estimate,
}

/// MIS (balance heuristic) of BRDF (VNDF / cosine) sampling and light
/// sampling for both terms; `samples` is the number of samples per
/// technique. Seeded and deterministic: equal to
/// `(specular_mis(query, samples, seed), diffuse_mis(query, samples, seed))`.
pub fn reference(query: &Query, samples: u32, seed: u64) -> Result<Reference, ReferenceError> {
    Ok(Reference { specular: specular_mis(query, samples, seed)?, diffuse: diffuse_mis(query, samples, seed)? })
}
