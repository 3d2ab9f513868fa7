//! The reference render's EXR: the mean and the variance of the mean in one layer.

use super::ReferenceRender;
use crate::image_out::{ImageOutError, check_finite, write_encoded};
use exr::prelude::{AnyChannel, AnyChannels, FlatSamples, Image, SmallVec, WritableImage};
use std::path::Path;

/// Channel-name prefix of the variance of the mean: `var.R`, `var.G`, `var.B`, the names
/// `polylight compare` reads as the reference's variance.
pub const VARIANCE_PREFIX: &str = "var.";

/// Writes `render` to `path` as a one-layer EXR of f32 channels: the mean radiance as `R`, `G`,
/// `B` and the per-pixel, per-channel variance of that mean as `var.R`, `var.G`, `var.B`
/// ([`VARIANCE_PREFIX`]).
///
/// A non-finite mean or variance is an error and nothing is written.
pub fn write_reference_exr(path: &Path, render: &ReferenceRender) -> Result<(), ImageOutError> {
    check_finite(path, &render.mean, "mean")?;
    check_finite(path, &render.variance, "variance")?;
    let size = (render.mean.width as usize, render.mean.height as usize);
    let mut channels = Vec::with_capacity(6);
    for (prefix, image) in [("", &render.mean), (VARIANCE_PREFIX, &render.variance)] {
        for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
            let plane = image.pixels.iter().map(|p| p[c]).collect();
            channels.push(AnyChannel::new(format!("{prefix}{name}").as_str(), FlatSamples::F32(plane)));
        }
    }
    let mut bytes = std::io::Cursor::new(Vec::new());
    Image::from_channels(size, AnyChannels::sort(SmallVec::from_vec(channels)))
        .write()
        .to_buffered(&mut bytes)
        .map_err(|source| ImageOutError::Exr { path: path.to_owned(), source })?;
    write_encoded(path, bytes.get_ref())
}
