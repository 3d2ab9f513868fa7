//! [`FinishedFrame`]: a CPU-shaded LTC view tonemapped on the host into the window's own
//! bytes and copied into the window's texture, so no present pass runs.
//!
//! On a software adapter the present pass is a full-screen shader run by the CPU. The host
//! already holds the CPU renderer's image, and a `polylight_render::tonemap_table::TonemapTable`
//! encodes it without a division or a `pow` per channel, into the PNG writer's bytes.

use crate::readback::ChannelOrder;
use polylight_render::HdrImage;
use polylight_render::tonemap_table::TonemapTable;
use rayon::prelude::*;

/// What the bytes show: the caller's number for the image, `exposure_ev`'s bits, and the size.
type FinishedKey = (u64, u64, u32, u32);

/// The finished bytes of the last CPU-shaded LTC view, for a window of one format.
pub struct FinishedFrame {
    order: ChannelOrder,
    key: Option<FinishedKey>,
    /// The table of the last exposure shown.
    table: Option<TonemapTable>,
    /// One texel a pixel, in the window's channel order, alpha 255, rows from the top.
    texels: Vec<[u8; 4]>,
}

impl FinishedFrame {
    /// The texture usages a window needs for [`FinishedFrame::write`].
    pub const USAGE: wgpu::TextureUsages = wgpu::TextureUsages::COPY_DST;

    /// A finished frame for a window of `format` that allows `usages`; `None` where the window
    /// cannot take our bytes (not 8-bit RGBA or BGRA with a linear store, or no copies into it).
    #[must_use]
    pub fn for_window(format: wgpu::TextureFormat, usages: wgpu::TextureUsages) -> Option<Self> {
        // An sRGB format would encode our already encoded bytes again.
        let order = ChannelOrder::of(format).filter(|_| !format.is_srgb())?;
        usages.contains(Self::USAGE).then_some(Self { order, key: None, table: None, texels: Vec::new() })
    }

    /// Tonemaps `image` at `exposure_ev` unless the bytes already show it; `image_id` tells
    /// images apart (a new one for every render, even of the same view).
    pub fn update(&mut self, image_id: u64, image: &HdrImage, exposure_ev: f64) {
        let key = (image_id, exposure_ev.to_bits(), image.width, image.height);
        if self.key == Some(key) {
            return;
        }
        let table = match &mut self.table {
            Some(t) if t.exposure_ev().to_bits() == exposure_ev.to_bits() => t,
            slot => slot.insert(TonemapTable::new(exposure_ev)),
        };
        let table = &*table;
        let order = self.order;
        self.texels.resize(image.pixels.len(), [0; 4]);
        // A row per task: the lookups inline into one loop (per pixel, rayon called the
        // closure out of line).
        let row = image.width.max(1) as usize;
        self.texels.par_chunks_mut(row).zip(image.pixels.par_chunks(row)).for_each(|(texels, pixels)| {
            for (t, &p) in texels.iter_mut().zip(pixels) {
                *t = order.texel(table.pixel(p));
            }
        });
        self.key = Some(key);
    }

    /// Whether the bytes show image `image_id` at `exposure_ev` in a `width x height` window.
    #[must_use]
    pub fn shows(&self, image_id: u64, exposure_ev: f64, width: u32, height: u32) -> bool {
        self.key == Some((image_id, exposure_ev.to_bits(), width, height))
    }

    /// Copies the bytes into `target`, a window texture of their size (nothing for another size).
    pub fn write(&self, queue: &wgpu::Queue, target: &wgpu::Texture) {
        let Some((_, _, width, height)) = self.key else { return };
        if (target.width(), target.height()) != (width, height) {
            return;
        }
        queue.write_texture(
            target.as_image_copy(),
            bytemuck::cast_slice(&self.texels),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * 4), rows_per_image: Some(height) },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
    }

    /// The bytes as a screenshot: width, height and RGB rows from the top (the PNG's bytes).
    #[must_use]
    pub fn rgb(&self) -> Option<(u32, u32, Vec<u8>)> {
        let (_, _, width, height) = self.key?;
        let rgb = self.texels.iter().flat_map(|&t| self.order.rgb(t)).collect();
        Some((width, height, rgb))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use polylight_render::image_out::tonemap_to_srgb8;

    fn image() -> HdrImage {
        let (width, height) = (7, 3);
        let pixels = (0..width * height).map(|i| [i as f32 * 0.1, 0.5 / (1.0 + i as f32), f32::NAN]).collect();
        HdrImage { width, height, pixels }
    }

    #[test]
    fn both_orders_give_the_png_bytes() {
        let image = image();
        for format in [wgpu::TextureFormat::Rgba8Unorm, wgpu::TextureFormat::Bgra8Unorm] {
            let mut frame = FinishedFrame::for_window(format, FinishedFrame::USAGE).expect("8-bit format");
            frame.update(4, &image, -0.5);
            assert!(frame.shows(4, -0.5, 7, 3));
            assert!(!frame.shows(5, -0.5, 7, 3) && !frame.shows(4, 0.0, 7, 3));
            let (w, h, rgb) = frame.rgb().expect("updated");
            assert_eq!((w, h), (7, 3));
            assert_eq!(rgb, tonemap_to_srgb8(&image, -0.5), "{format:?}");
        }
    }

    #[test]
    fn other_windows_get_the_present_pass() {
        let all = wgpu::TextureUsages::all();
        assert!(FinishedFrame::for_window(wgpu::TextureFormat::Bgra8UnormSrgb, all).is_none());
        assert!(FinishedFrame::for_window(wgpu::TextureFormat::Rgb10a2Unorm, all).is_none());
        assert!(
            FinishedFrame::for_window(wgpu::TextureFormat::Bgra8Unorm, wgpu::TextureUsages::RENDER_ATTACHMENT)
                .is_none()
        );
    }
}
