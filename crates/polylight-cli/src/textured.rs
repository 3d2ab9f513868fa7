//! Textured quad lights in `polylight eval`: each texture file is loaded and prefiltered once
//! per run (on first use, whichever thread gets there), and shaded per channel.

use glam::DVec3;
use polylight::texture::{PrefilteredTexture, TexturedQuad, shade_textured};
use polylight::{LtcTable, Polygon, Sides};
use polylight_reference::{Estimate, TextureImage, TexturedError, textured_reference};
use serde::Serialize;
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

/// A texture ready for both sides: prefiltered for the LTC fetch, and the original image for
/// the reference, which samples it unfiltered.
pub struct LoadedTexture {
    prefiltered: PrefilteredTexture,
    image: TextureImage,
}

type Slot = Arc<OnceLock<Result<Arc<LoadedTexture>, String>>>;

/// The textures of one run, by the path as written in the queries.
#[derive(Default)]
pub struct TextureCache {
    files: Mutex<HashMap<String, Slot>>,
}

impl TextureCache {
    /// The texture at `path` (relative to the working directory), loaded and prefiltered on
    /// first use; a file that cannot be used gives the same error on every line naming it.
    pub fn get(&self, path: &str) -> Result<Arc<LoadedTexture>, String> {
        let slot = {
            let mut files = self.files.lock().unwrap_or_else(PoisonError::into_inner);
            files.entry(path.to_owned()).or_default().clone()
        };
        slot.get_or_init(|| load(path)).clone()
    }
}

fn load(path: &str) -> Result<Arc<LoadedTexture>, String> {
    let image =
        polylight_render::image_in::read_texture_image(Path::new(path)).map_err(|e| format!("field `texture`: {e}"))?;
    let prefiltered = PrefilteredTexture::new(&image);
    let image = TextureImage::new(image.width(), image.height(), image.texels().to_vec())
        .map_err(|e| format!("field `texture`: {path}: {e}"))?;
    Ok(Arc::new(LoadedTexture { prefiltered, image }))
}

/// A result field: one number, or an RGB triple for a textured light.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Channels {
    /// Untextured lights.
    Scalar(f64),
    /// Textured lights: linear R, G, B.
    Rgb([f64; 3]),
}

impl From<f64> for Channels {
    fn from(x: f64) -> Self {
        Channels::Scalar(x)
    }
}

impl From<DVec3> for Channels {
    fn from(v: DVec3) -> Self {
        Channels::Rgb(v.to_array())
    }
}

impl Channels {
    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Channels::Scalar(x) => x.is_finite(),
            Channels::Rgb(v) => v.iter().all(|x| x.is_finite()),
        }
    }
}

/// The LTC answer for a textured quad: specular and diffuse RGB.
pub struct TexturedAnswer {
    pub specular: Channels,
    pub diffuse: Channels,
}

/// The reference answer for a textured quad: means and standard errors per channel.
pub struct TexturedReferenceAnswer {
    pub specular: Channels,
    pub specular_stderr: Channels,
    pub diffuse: Channels,
    pub diffuse_stderr: Channels,
}

/// Shades the validated light `polygon` (local frame) with the texture: the quad checks name
/// the `texture` field.
pub fn shade(
    table: &LtcTable,
    texture: &LoadedTexture,
    alpha: f64,
    f0: f64,
    view: DVec3,
    polygon: Polygon,
    sides: Sides,
) -> Result<TexturedAnswer, String> {
    let quad = TexturedQuad::new(polygon).map_err(|e| format!("field `texture`: {e}"))?;
    let s = shade_textured(table, alpha, f0, view, &quad, sides, &texture.prefiltered);
    Ok(TexturedAnswer { specular: s.specular.into(), diffuse: s.diffuse.into() })
}

/// The textured ground truth (MIS, `samples` per technique, `seed`).
pub fn reference(
    query: &polylight_reference::Query,
    texture: &LoadedTexture,
    samples: u32,
    seed: u64,
) -> Result<TexturedReferenceAnswer, TexturedError> {
    let r = textured_reference(query, &texture.image, samples, seed)?;
    let means = |e: [Estimate; 3]| Channels::Rgb(e.map(|x| x.mean));
    let errors = |e: [Estimate; 3]| Channels::Rgb(e.map(|x| x.stderr));
    Ok(TexturedReferenceAnswer {
        specular: means(r.specular),
        specular_stderr: errors(r.specular),
        diffuse: means(r.diffuse),
        diffuse_stderr: errors(r.diffuse),
    })
}
