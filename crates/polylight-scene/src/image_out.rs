//! Writing an [`HdrImage`]: EXR (linear, f32) or PNG (exposed, tonemapped, sRGB), picked by
//! the file's extension.
//!
//! The PNG pipeline, per pixel and channel, from linear radiance `x`:
//! 1. exposure: `x * 2^exposure_ev` (the scene camera's `exposure_ev`);
//! 2. tonemap: the ACES filmic curve fitted by Narkowicz ("ACES Filmic Tone Mapping Curve",
//!    2016), `f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)`, clamped to [0, 1],
//!    applied per channel ([`aces_fitted`]);
//! 3. the sRGB OETF (IEC 61966-2-1): `12.92 y` for `y <= 0.0031308`, else
//!    `1.055 y^(1/2.4) - 0.055` ([`srgb_oetf`]);
//! 4. quantisation to 8 bits, `round(255 v)`.
//!
//! [`tonemap_to_srgb8`] reads the four steps from a [`TonemapTable`] (the same bytes, tested to
//! the last bit at every threshold, without a division and a `powf` per channel).

use crate::hdr_image::HdrImage;
pub use crate::tonemap::{aces_fitted, srgb_oetf};
use crate::tonemap_table::TonemapTable;
use std::path::{Path, PathBuf};

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageOutError {
    /// The extension is neither `.exr` nor `.png`.
    #[error("{}: unknown image extension; use .exr (linear HDR) or .png (tonemapped)", .0.display())]
    UnknownExtension(PathBuf),
    /// The EXR encoder failed.
    #[error("writing {}: {source}", path.display())]
    Exr {
        /// The file.
        path: PathBuf,
        /// The encoder's error.
        source: exr::error::Error,
    },
    /// The PNG encoder failed.
    #[error("writing {}: {source}", path.display())]
    Png {
        /// The file.
        path: PathBuf,
        /// The encoder's error.
        source: image::ImageError,
    },
    /// A pixel is infinite or NaN: no image file is written with one.
    #[error("writing {}: pixel ({x}, {y}) of the {what} is not finite ({value:?}); nothing was written", path.display())]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// What holds it (`image`, `variance`).
        what: &'static str,
        /// Its column.
        x: u32,
        /// Its row.
        y: u32,
        /// Its value.
        value: [f32; 3],
    },
    /// The encoded file could not be written (a full disk, a missing directory, no permission).
    #[error("writing {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
}

/// The file formats [`write_image`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// OpenEXR, linear RGB f32.
    Exr,
    /// PNG, 8-bit sRGB after exposure and tonemap.
    Png,
}

impl ImageFormat {
    /// The format `path`'s extension names (`exr` or `png`, any case).
    pub fn from_path(path: &Path) -> Result<Self, ImageOutError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("exr") => Ok(Self::Exr),
            Some("png") => Ok(Self::Png),
            _ => Err(ImageOutError::UnknownExtension(path.to_owned())),
        }
    }
}

/// Writes `image` to `path` in the format its extension names; `exposure_ev` applies to PNG
/// only (EXR keeps the linear radiance).
pub fn write_image(path: &Path, image: &HdrImage, exposure_ev: f64) -> Result<(), ImageOutError> {
    match ImageFormat::from_path(path)? {
        ImageFormat::Exr => write_exr(path, image),
        ImageFormat::Png => write_png(path, image, exposure_ev),
    }
}

/// Writes linear RGB f32 channels `R`, `G`, `B`.
pub fn write_exr(path: &Path, image: &HdrImage) -> Result<(), ImageOutError> {
    check_finite(path, image, "image")?;
    use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
    let (width, height) = (image.width as usize, image.height as usize);
    let channels = SpecificChannels::rgb(|Vec2(x, y)| {
        let [r, g, b] = image.pixels[x + y * width];
        (r, g, b)
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    Image::from_channels((width, height), channels)
        .write()
        .to_buffered(&mut bytes)
        .map_err(|source| ImageOutError::Exr { path: path.to_owned(), source })?;
    write_encoded(path, bytes.get_ref())
}

/// Writes an 8-bit sRGB PNG: exposure `2^exposure_ev`, [`aces_fitted`], [`srgb_oetf`].
pub fn write_png(path: &Path, image: &HdrImage, exposure_ev: f64) -> Result<(), ImageOutError> {
    check_finite(path, image, "image")?;
    write_rgb8_png(path, &tonemap_to_srgb8(image, exposure_ev), image.width, image.height)
}

/// Writes 8-bit RGB bytes (row-major, `width * height * 3` of them) as a PNG, every write error
/// returned (the viewer's screenshots and the fit report's heat maps write through this too).
pub fn write_rgb8_png(path: &Path, rgb: &[u8], width: u32, height: u32) -> Result<(), ImageOutError> {
    if rgb.len() as u64 != u64::from(width) * u64::from(height) * 3 {
        let kind = image::error::ParameterErrorKind::DimensionMismatch;
        let source = image::ImageError::Parameter(image::error::ParameterError::from_kind(kind));
        return Err(ImageOutError::Png { path: path.to_owned(), source });
    }
    let mut bytes = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut bytes),
        rgb,
        width,
        height,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|source| ImageOutError::Png { path: path.to_owned(), source })?;
    write_encoded(path, &bytes)
}

/// [`ImageOutError::NotFinite`] at the first pixel of `image` that is not finite (`what` names
/// the image: `image`, `variance`).
pub fn check_finite(path: &Path, image: &HdrImage, what: &'static str) -> Result<(), ImageOutError> {
    match image.pixels.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(i) => Err(ImageOutError::NotFinite {
            path: path.to_owned(),
            what,
            x: (i % image.width as usize) as u32,
            y: (i / image.width as usize) as u32,
            value: image.pixels[i],
        }),
    }
}

/// An encoded file in one write, its error returned: an encoder writing through a buffered
/// file drops the error of its last flush (a full disk gave a truncated file and success), and
/// one that removes its file on failure removed a link standing at the path.
pub fn write_encoded(path: &Path, bytes: &[u8]) -> Result<(), ImageOutError> {
    std::fs::write(path, bytes).map_err(|source| ImageOutError::Io { path: path.to_owned(), source })
}

/// The PNG's bytes, RGB row-major: the pipeline of the [module docs](self).
#[must_use]
pub fn tonemap_to_srgb8(image: &HdrImage, exposure_ev: f64) -> Vec<u8> {
    let table = TonemapTable::new(exposure_ev);
    image.pixels.iter().flat_map(|&p| table.pixel(p)).collect()
}
