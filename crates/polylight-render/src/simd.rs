//! The fast CPU shading path: a structure-of-arrays f32 kernel over four or eight pixels at a
//! time (SSE2 or, chosen at run time, AVX2 lanes), computing what [`crate::shade_point`]
//! computes in f64.
//!
//! - [`gbuffer`]: primary visibility's output (eye-relative position, normal, material).
//! - [`table`]: the LTC table pre-filtered per material and looked up per lane, bit-exact with
//!   [`polylight::LtcTable::lookup`].
//! - [`clip`]: horizon clipping of a streamed contour without per-lane branches.
//! - [`edge`]: the fast edge integral.
//! - [`clipless`]: the sphere approximation of the horizon instead of clipping
//!   ([`polylight::Horizon::SphereApproximation`], lights marked by
//!   [`KernelLight::with_horizon`]).
//! - [`kernel`]: the shading of a G-buffer by every light, generic over the lane type
//!   ([`lanes::Lane`]: `wide::f32x4` in the portable build, AVX registers on the AVX2 path), and
//!   [`dispatch`]: the run-time choice between the two.
//! - [`shapes`]: the shape lights (tube, disk, ellipse, sphere) in f64 lanes ([`lanes64`]):
//!   [`mod@line`], [`ellipse`], [`sphere`], [`horizon`], the core's math four points at a time.
//!
//! Accuracy against the f64 path is set by f32 (vertex directions carry a few roundings, which
//! `M^-1` amplifies by its condition number) and by the fast edge integral (1.5e-6 relative per
//! edge); the tests state the bound.

pub mod clip;
pub mod clipless;
pub mod dispatch;
pub mod edge;
pub mod ellipse;
pub mod gbuffer;
pub mod horizon;
pub mod kernel;
pub mod lanes;
pub mod lanes64;
pub mod light;
pub mod line;
pub mod shapes;
pub mod sphere;
pub mod table;

pub use dispatch::{KernelPath, shade_gbuffer, shade_gbuffer_on};
pub use gbuffer::{GBuffer, MISS};
pub use kernel::{shade_chunk, shade_gbuffer_lanes};
pub use light::KernelLight;
pub use shapes::{LaneShapeLight, ShapeMaterials, shade_shape_row};
pub use table::MaterialTables;
