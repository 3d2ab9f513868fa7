//! Reading an 8-bit, four-channel texture back to the host as RGB bytes: the screenshots of
//! the view ([`crate::present`]) and of the window as presented; [`ChannelOrder`], the byte
//! order of such textures, also for the bytes written into them ([`crate::finished_frame`]).

/// The byte order of an 8-bit, four-channel texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChannelOrder {
    /// Red, green, blue, alpha.
    Rgba,
    /// Blue, green, red, alpha.
    Bgra,
}

impl ChannelOrder {
    /// The order of `format`, for the 8-bit RGBA and BGRA formats (sRGB-encoded or not).
    #[must_use]
    pub fn of(format: wgpu::TextureFormat) -> Option<Self> {
        use wgpu::TextureFormat as F;
        match format {
            F::Rgba8Unorm | F::Rgba8UnormSrgb => Some(Self::Rgba),
            F::Bgra8Unorm | F::Bgra8UnormSrgb => Some(Self::Bgra),
            _ => None,
        }
    }

    /// The texel of an RGB pixel, alpha 255.
    #[must_use]
    pub fn texel(self, [r, g, b]: [u8; 3]) -> [u8; 4] {
        match self {
            Self::Rgba => [r, g, b, 255],
            Self::Bgra => [b, g, r, 255],
        }
    }

    /// The RGB of a texel.
    #[must_use]
    pub fn rgb(self, texel: [u8; 4]) -> [u8; 3] {
        match self {
            Self::Rgba => [texel[0], texel[1], texel[2]],
            Self::Bgra => [texel[2], texel[1], texel[0]],
        }
    }
}

/// Submits `encoder` with a copy of `texture` (8-bit, four channels in `order`) appended,
/// waits for it, and returns width, height and RGB rows from the top (a PNG's bytes).
pub fn read_rgb8(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mut encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    order: ChannelOrder,
) -> Result<(u32, u32, Vec<u8>), String> {
    let (width, height) = (texture.width(), texture.height());
    let row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(height) },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        // The receiver waits below; a failed send only means it gave up.
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| e.to_string())?;
    rx.recv().map_err(|e| e.to_string())?.map_err(|e| e.to_string())?;
    let mapped = slice.get_mapped_range().map_err(|e| e.to_string())?;
    let mut rgb = Vec::with_capacity(width as usize * height as usize * 3);
    for y in 0..height as usize {
        let start = y * row as usize;
        for px in mapped[start..start + width as usize * 4].chunks_exact(4) {
            rgb.extend_from_slice(&order.rgb([px[0], px[1], px[2], px[3]]));
        }
    }
    drop(mapped);
    buffer.unmap();
    Ok((width, height, rgb))
}
