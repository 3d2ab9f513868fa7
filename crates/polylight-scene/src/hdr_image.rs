//! [`HdrImage`]: the renderers' output, linear HDR RGB.

/// A linear RGB image in f32 (radiance, W/(sr m^2) per unit colour), row-major from the
/// top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width * height` pixels, pixel `(x, y)` at `x + y * width`.
    pub pixels: Vec<[f32; 3]>,
}

impl HdrImage {
    /// A black image.
    #[must_use]
    pub fn black(width: u32, height: u32) -> Self {
        Self { width, height, pixels: vec![[0.0; 3]; width as usize * height as usize] }
    }

    /// Pixel `(x, y)`, row `y` from the top.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[x as usize + y as usize * self.width as usize]
    }
}
