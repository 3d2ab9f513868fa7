//! # polylight-validation
//!
//! Cross-crate checks of polylight's LTC shading against the independent Monte Carlo and
//! quadrature ground truth of `polylight-reference`. The core crate and the ground-truth crate
//! stay independent of each other; only this crate (not published) sees both.
//!
//! ## Example
//!
//! polylight's closed-form diffuse against the reference's quadrature on seeded configurations
//! (the check `tests/diffuse.rs` runs on 4000):
//!
//! ```
//! use polylight_reference::diffuse_quadrature;
//! use polylight_validation::generate_configs;
//!
//! for config in generate_configs(32, 11) {
//!     let ours = polylight::polygon::form_factor(&config.polygon()?, config.sides());
//!     let truth = diffuse_quadrature(&config.vertices, config.two_sided)?;
//!     assert!((ours - truth).abs() <= 1e-5 * truth.max(1e-7), "{config}");
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! - [`published`]: the authors' published 64x64 GGX table, loaded from a path for
//!   cross-checks only (never shipped).
//! - [`configs`]: a broad, seeded, deterministic set of shading configurations.
//! - [`horizon_leak`]: light from below the horizon that each horizon treatment lets
//!   through, by alpha and view bucket.
//! - [`accuracy`]: relative error of LTC specular by roughness and view bucket, for our table
//!   and the published one side by side, and polylight's diffuse against quadrature.
//!
//! Conventions are polylight's (see its crate docs): local frame with normal +z, view in the
//! xz-plane, GGX `alpha = roughness^2`, lights of unit radiance.

pub mod accuracy;
pub mod configs;
pub mod horizon_leak;
pub mod mutate;
pub mod published;

pub use accuracy::{
    AccuracyReport, BucketRow, ConfigOutcome, ErrorStats, Status, reference_outcomes, run_accuracy, score, score_with,
};
pub use configs::{Config, Placement, generate_configs};
pub use horizon_leak::{LeakConfig, LeakReport, Treatment, generate_leak_configs, run_leak};
pub use published::{PublishedTableError, load_published_table, published_table_path, shipped_and_published_tables};
