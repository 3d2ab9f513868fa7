//! [`LightTexture`]: the image of a textured quad light, loaded and prefiltered once per file.
//!
//! PNG files are sRGB-encoded and EXR files linear, read by [`crate::image_in`] (the loader
//! `polylight prefilter` and `polylight eval` use too); `.pltex` files are already prefiltered
//! (`polylight prefilter`). The prefiltering is
//! [`PrefilteredTexture::new`] (Heitz et al. 2016, section 5.2), the same as `polylight eval`'s.

use crate::image_in::read_texture_image;
use polylight::texture::PrefilteredTexture;
use std::path::Path;
use std::sync::Arc;

/// The texture of a textured quad light (`texture = "FILE"` in a `[[light]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct LightTexture {
    /// The path as written in the scene file (for saving the scene back).
    pub path: String,
    /// Prefiltered levels (polylight::texture::PrefilteredTexture), shared.
    pub texture: Arc<PrefilteredTexture>,
}

impl LightTexture {
    /// Loads `path` (as written) relative to `base_dir` and prefilters it; the error names the
    /// file and says what is wrong with it.
    pub fn load(path: &str, base_dir: &Path) -> Result<Self, String> {
        let file = base_dir.join(path);
        let texture = load_prefiltered(&file).map_err(|e| format!("cannot use texture `{}`: {e}", file.display()))?;
        Ok(Self { path: path.to_owned(), texture: Arc::new(texture) })
    }

    /// The largest texel channel of the image (level 0).
    #[must_use]
    pub fn brightest_texel(&self) -> f32 {
        self.texture.levels()[0].texels().iter().flatten().fold(0.0, |m: f32, &c| m.max(c))
    }

    /// The original image, unfiltered: level 0 of the prefiltered set (blur 0) without its
    /// border. What the Monte Carlo reference samples.
    #[must_use]
    pub fn unfiltered(&self) -> (usize, usize, Vec<[f32; 3]>) {
        let (width, height) = (self.texture.width(), self.texture.height());
        let level = &self.texture.levels()[0];
        // Level 0 is the image with `b` border texels on each side (polylight::texture::BORDER).
        let (bx, by) = ((level.width() - width) / 2, (level.height() - height) / 2);
        let texels = (0..height)
            .flat_map(|y| {
                let row = (y + by) * level.width() + bx;
                level.texels()[row..row + width].iter().copied()
            })
            .collect();
        (width, height, texels)
    }
}

/// The file's prefiltered levels, by extension (`.pltex`) or else by content (PNG or EXR).
fn load_prefiltered(file: &Path) -> Result<PrefilteredTexture, String> {
    if file.extension().is_some_and(|e| e.eq_ignore_ascii_case("pltex")) {
        return PrefilteredTexture::read(file).map_err(|e| e.to_string());
    }
    Ok(PrefilteredTexture::new(&read_texture_image(file).map_err(|e| e.message)?))
}
