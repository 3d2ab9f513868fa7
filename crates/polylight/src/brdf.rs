//! BRDFs in the local shading frame (normal +z, view in the xz-plane).

pub mod fresnel;
pub mod ggx;
pub mod lambert;

pub use fresnel::{fresnel_schlick, schlick_weight};
pub use ggx::Ggx;
pub use lambert::Lambert;
