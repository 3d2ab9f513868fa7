//! The fast CPU shading path: a structure-of-arrays f32 kernel over eight pixels at a time
//! (`wide::f32x8`), computing what [`crate::shade_point`] computes in f64.
//!
//! - [`gbuffer`]: primary visibility's output (eye-relative position, normal, material).
//! - [`table`]: the LTC table pre-filtered per material and looked up per lane, bit-exact with
//!   [`polylight::LtcTable::lookup`].
//! - [`clip`]: horizon clipping of a streamed contour without per-lane branches.
//! - [`edge`]: the fast edge integral.
//! - [`kernel`]: the shading of a G-buffer by every light.
//! - [`shapes`]: the shape lights (tube, disk, ellipse, sphere) in f64 lanes ([`lanes64`]):
//!   [`mod@line`], [`ellipse`], [`sphere`], [`horizon`], the core's math four points at a time.
//!
//! Accuracy against the f64 path is set by f32 (vertex directions carry a few roundings, which
//! `M^-1` amplifies by its condition number) and by the fast edge integral (1.5e-6 relative per
//! edge); the tests state the bound.

pub mod clip;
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

pub use gbuffer::{GBuffer, MISS};
pub use kernel::{shade_chunk, shade_gbuffer};
pub use light::KernelLight;
pub use shapes::{LaneShapeLight, ShapeMaterials, shade_shape_row};
pub use table::MaterialTables;
