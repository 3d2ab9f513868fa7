//! # polylight
//!
//! Shading with polygonal area lights by Linearly Transformed Cosines (LTC): Heitz, Dupuy,
//! Hill and Neubelt, "Real-Time Polygonal-Light Shading with Linearly Transformed Cosines",
//! ACM Transactions on Graphics 35(4) (SIGGRAPH 2016).
//!
//! ## Example
//!
//! A 1 m square light 2 m above a floor point, facing down, seen at 45 degrees:
//!
//! ```
//! use glam::DVec3;
//! use polylight::{LtcTable, Polygon, ShadingFrame, Sides, shade};
//!
//! let frame = ShadingFrame::new(DVec3::Y, DVec3::new(0.0, 1.0, 1.0))?; // normal, view
//! let corners = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]; // counter-clockwise from below
//! let world = corners.map(|[x, z]| DVec3::new(x, 2.0, z)); // relative to the shading point
//! let light = Polygon::new(&world.map(|p| frame.to_local(p)))?;
//! let alpha = 0.5 * 0.5; // perceptual roughness 0.5; f0 = 0.04 (dielectric)
//! let s = shade(LtcTable::ggx(), alpha, 0.04, frame.local_view(), &light, Sides::One);
//! assert!(s.specular > 0.0 && s.diffuse > 0.0 && s.diffuse < 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Conventions (stated once, used everywhere)
//! - **Local shading frame**: normal +z, shading point at the origin, view `V` in the
//!   xz-plane with `V.x >= 0` and `V.z > 0`. [`ShadingFrame`] builds it from world vectors.
//! - **Roughness**: `alpha` is the GGX parameter; `roughness` is perceptual and
//!   `alpha = roughness^2`. Alpha is valid in `[1e-4, 1]` ([`brdf::Ggx::ALPHA_MIN`] says why).
//! - **BRDF**: isotropic GGX with height-correlated Smith masking-shadowing
//!   `G2 = 1 / (1 + Lambda(V) + Lambda(L))`. The fitted lobe is `f cos = D G2 / (4 V.z)` with
//!   Fresnel 1; Schlick's Fresnel enters through two table terms:
//!   `specular = LTC integral * (f0 norm + (1 - f0) fresnel)`. [`SpecularMode::PER_LIGHT`]
//!   ([`per_light`]) is an option of the f64 API (and of `polylight-gpu`'s WGSL) that takes the
//!   Fresnel weight and the true lobe's ratio to the LTC at each light.
//! - **Lights** emit radiance 1 per unit colour. A one-sided light emits toward its normal,
//!   the right-hand-rule (Newell) normal of its vertex order: its vertices appear
//!   counter-clockwise from the lit side. Two-sided lights emit on both sides. Positions are
//!   relative to the shading point.
//! - **Tables**: `size x size` (default 64) over perceptual roughness (columns, fastest) and
//!   `sqrt(1 - cos theta_V)` (rows), storing `M^-1` normalised by its middle element in the
//!   frame `(T1, T2, N)`, `norm` and `fresnel`: the layout engines read. See [`table`].
//!
//! ## One shading description
//! [`ShadingOptions`] holds what every renderer shades with: the table (the shipped one or
//! any fitted or loaded [`LtcTable`]), the horizon treatment ([`Horizon`]) and the specular
//! mode ([`SpecularMode`]). `polylight-render`'s CPU renderer, `polylight-gpu`'s renderer, the
//! viewer and `polylight eval` take it.
//!
//! ## Totality
//! The math is total: degenerate input gives a documented finite result (a light whose plane
//! contains the shading point gives 0, a one-sided light seen from behind gives 0, a light
//! below the horizon gives exactly 0). Validation of user input ([`Polygon::new`],
//! [`ShadingFrame::new`], [`brdf::Ggx::try_new`], table files) returns errors naming the
//! offending value.

pub mod brdf;
pub mod fit;
pub mod frame;
pub mod horizon;
pub mod ltc;
pub mod per_light;
pub mod polygon;
pub mod shade;
pub mod shading_options;
pub mod shape;
pub mod table;
pub mod texture;
pub mod viridis;

pub use frame::{FrameError, ShadingFrame};
pub use ltc::Ltc;
pub use per_light::{Fresnel, LightTerms, LobeShape, PerLightLobe, SpecularMode, specular_with};
pub use polygon::{Polygon, PolygonError, Sides};
pub use shade::{Horizon, Shading, SpecularLobe, shade, shade_with};
pub use shading_options::{ShadingOptions, ShadingOptionsError};
pub use shape::{Ellipse, Shape, ShapeError, Sphere, Tube, shade_shape};
pub use table::{LtcTable, TableEntry};
