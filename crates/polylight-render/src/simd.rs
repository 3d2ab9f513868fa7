//! The fast CPU shading path: a structure-of-arrays f32 kernel over eight pixels at a time
//! (`wide::f32x8`), computing what [`crate::shade_point`] computes in f64.
//!
//! - [`gbuffer`]: primary visibility's output (eye-relative position, normal, material).
//! - [`table`]: the LTC table pre-filtered per material and looked up per lane, bit-exact with
//!   [`polylight::LtcTable::lookup`].
//! - [`clip`]: horizon clipping of a streamed contour without per-lane branches.
//! - [`edge`]: the fast edge integral.
//! - [`kernel`]: the shading of a G-buffer by every light.
//!
//! Accuracy against the f64 path is set by f32 (vertex directions carry a few roundings, which
//! `M^-1` amplifies by its condition number) and by the fast edge integral (1.5e-6 relative per
//! edge); the tests state the bound.

pub mod clip;
pub mod edge;
pub mod gbuffer;
pub mod kernel;
pub mod lanes;
pub mod light;
pub mod table;

pub use gbuffer::{GBuffer, MISS};
pub use kernel::{shade_chunk, shade_gbuffer};
pub use light::KernelLight;
pub use table::MaterialTables;
