//! Heat maps of one value per table cell over the table's grid (roughness across, view angle
//! up), drawn by our own code into an 8-bit RGB raster: viridis colours, a colour bar with
//! ticks, axis ticks and labels in a 5x7 bitmap font. Encoding the raster (PNG) is the
//! caller's business; the core crate does no image I/O.

use super::font::{ADVANCE, GLYPH_HEIGHT, GLYPH_WIDTH, glyph, text_width};
use crate::viridis::viridis;

/// How values map to the colour map's `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear between the smallest and the largest value.
    Linear,
    /// Logarithmic between the smallest and the largest positive value (non-positive values
    /// take the low end): for errors spanning decades.
    Log,
}

/// One value per cell of a `size` x `size` table, `a + t * size` order (`a` the roughness
/// index, `t` the view index); NaN marks a cell without a value (drawn grey).
#[derive(Clone, Debug, PartialEq)]
pub struct CellMap {
    /// File stem, e.g. `l1_distance`.
    pub name: String,
    /// Title drawn above the map.
    pub title: String,
    /// Cells per side.
    pub size: usize,
    /// The values.
    pub values: Vec<f64>,
    /// Colour scale.
    pub scale: Scale,
}

/// Median, 90th percentile and extremes of a map's finite values, with the cells `(a, t)` of
/// the extremes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapStats {
    /// Finite values.
    pub count: usize,
    /// Median (nearest rank).
    pub median: f64,
    /// 90th percentile (nearest rank).
    pub p90: f64,
    /// Smallest value and its cell.
    pub min: (f64, usize, usize),
    /// Largest value and its cell.
    pub max: (f64, usize, usize),
}

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `3 * width * height` bytes.
    pub rgb: Vec<u8>,
}

impl Raster {
    fn new(width: usize, height: usize, background: [u8; 3]) -> Self {
        Self { width, height, rgb: background.repeat(width * height) }
    }

    /// The pixel at `(x, y)`; black outside the image.
    #[must_use]
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        if x >= self.width || y >= self.height {
            return [0; 3];
        }
        let i = 3 * (x + y * self.width);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn set(&mut self, x: usize, y: usize, c: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = 3 * (x + y * self.width);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    fn fill(&mut self, x: usize, y: usize, w: usize, h: usize, c: [u8; 3]) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.set(xx, yy, c);
            }
        }
    }

    /// Sets `text` with its top-left corner at `(x, y)`, or, `vertical`, reading upward with
    /// its bottom-left corner at `(x, y)`.
    fn text(&mut self, x: usize, y: usize, text: &str, vertical: bool) {
        for (i, c) in text.chars().enumerate() {
            for (gy, row) in glyph(c).iter().enumerate() {
                for gx in 0..GLYPH_WIDTH {
                    if row >> (GLYPH_WIDTH - 1 - gx) & 1 == 1 {
                        let (along, across) = ((i * ADVANCE + gx) * FONT_SCALE, gy * FONT_SCALE);
                        let (px, py) = if vertical {
                            (x + across, y.saturating_sub(along + FONT_SCALE))
                        } else {
                            (x + along, y + across)
                        };
                        self.fill(px, py, FONT_SCALE, FONT_SCALE, INK);
                    }
                }
            }
        }
    }
}

/// A log-scale map shows at most this many decades below its largest value: the fit's L1
/// distances reach 1e-8 at the smoothest cells, which would squeeze everything that matters
/// into a few colours.
pub const LOG_DECADES: i32 = 4;

/// Font pixels are drawn as squares of this many image pixels.
const FONT_SCALE: usize = 2;
const TEXT_HEIGHT: usize = GLYPH_HEIGHT * FONT_SCALE;
const INK: [u8; 3] = [0, 0, 0];
const PAPER: [u8; 3] = [255, 255, 255];
const NO_VALUE: [u8; 3] = [160, 160, 160];
/// The plot is about this many pixels on a side (whole pixels per cell).
const PLOT_TARGET: usize = 512;
const LEFT: usize = 100;
const TOP: usize = 40;
const BOTTOM: usize = 64;
const BAR_GAP: usize = 24;
const BAR_WIDTH: usize = 24;
const RIGHT: usize = 120;
const TICK: usize = 5;

/// Where things are drawn for a table of a given size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Cells per side.
    pub size: usize,
    /// Pixels per cell side.
    pub cell_px: usize,
    /// Left edge of the plot.
    pub plot_x: usize,
    /// Top edge of the plot.
    pub plot_y: usize,
    /// Plot side in pixels.
    pub plot_side: usize,
    /// Left edge of the colour bar.
    pub bar_x: usize,
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
}

impl Layout {
    /// The layout for a `size`-cell table (`size` at least 1).
    #[must_use]
    pub fn of(size: usize) -> Self {
        let size = size.max(1);
        let cell_px = (PLOT_TARGET / size).max(1);
        let plot_side = cell_px * size;
        let bar_x = LEFT + plot_side + BAR_GAP;
        Self {
            size,
            cell_px,
            plot_x: LEFT,
            plot_y: TOP,
            plot_side,
            bar_x,
            width: bar_x + BAR_WIDTH + RIGHT,
            height: TOP + plot_side + BOTTOM,
        }
    }

    /// The image pixel at the centre of cell `(a, t)` (roughness index, view index): `a`
    /// grows to the right, `t` upward.
    #[must_use]
    pub fn cell_centre(&self, a: usize, t: usize) -> (usize, usize) {
        let x = self.plot_x + a * self.cell_px + self.cell_px / 2;
        let y = self.plot_y + self.plot_side - (t + 1) * self.cell_px + self.cell_px / 2;
        (x, y)
    }

    /// Pixel x of the continuous roughness index `a` (cell centres at integers).
    fn x_of(&self, a: f64) -> usize {
        (self.plot_x as f64 + (a + 0.5) * self.cell_px as f64).round() as usize
    }

    /// Pixel y of the continuous view index `t`.
    fn y_of(&self, t: f64) -> usize {
        ((self.plot_y + self.plot_side) as f64 - (t + 0.5) * self.cell_px as f64).round() as usize
    }
}

impl CellMap {
    /// The finite values' range (positive values only for [`Scale::Log`], and at most
    /// [`LOG_DECADES`] decades below the largest), widened when all values are equal; `None`
    /// without any. Values outside it take the nearest end's colour.
    #[must_use]
    pub fn range(&self) -> Option<(f64, f64)> {
        let usable = |v: &&f64| v.is_finite() && (self.scale == Scale::Linear || **v > 0.0);
        let (lo, hi) = self
            .values
            .iter()
            .filter(usable)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        if lo > hi {
            return None;
        }
        let lo = if self.scale == Scale::Log { lo.max(hi * 10f64.powi(-LOG_DECADES)) } else { lo };
        Some(match (lo < hi, self.scale) {
            (true, _) => (lo, hi),
            (false, Scale::Linear) => (lo - 0.5 * lo.abs().max(1e-12), hi + 0.5 * hi.abs().max(1e-12)),
            (false, Scale::Log) => (lo * 0.5, hi * 2.0),
        })
    }

    /// Where `value` falls on the colour map, in [0, 1] (`None` for a non-finite value or an
    /// empty map).
    #[must_use]
    pub fn position(&self, value: f64) -> Option<f64> {
        let (lo, hi) = self.range()?;
        if !value.is_finite() {
            return None;
        }
        let s = match self.scale {
            Scale::Linear => (value - lo) / (hi - lo),
            Scale::Log if value <= 0.0 => 0.0,
            Scale::Log => (value / lo).ln() / (hi / lo).ln(),
        };
        Some(s.clamp(0.0, 1.0))
    }

    /// The value at colour-map position `s` in [0, 1]: the inverse of [`CellMap::position`]
    /// (NaN for an empty map).
    #[must_use]
    pub fn value_at(&self, s: f64) -> f64 {
        let Some((lo, hi)) = self.range() else { return f64::NAN };
        match self.scale {
            Scale::Linear => lo + s * (hi - lo),
            Scale::Log => lo * (hi / lo).powf(s),
        }
    }

    /// The colour of `value`.
    #[must_use]
    pub fn colour(&self, value: f64) -> [u8; 3] {
        self.position(value).map_or(NO_VALUE, viridis)
    }

    /// Statistics of the finite values (`None` without any).
    #[must_use]
    pub fn stats(&self) -> Option<MapStats> {
        let mut cells: Vec<(f64, usize, usize)> = self
            .values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .map(|(i, &v)| (v, i % self.size.max(1), i / self.size.max(1)))
            .collect();
        cells.sort_by(|x, y| x.0.total_cmp(&y.0));
        if cells.is_empty() {
            return None;
        }
        let rank = |q: f64| cells[((cells.len() - 1) as f64 * q).round() as usize].0;
        Some(MapStats {
            count: cells.len(),
            median: rank(0.5),
            p90: rank(0.9),
            min: cells[0],
            max: cells[cells.len() - 1],
        })
    }

    /// Draws the map: cells, frame, roughness ticks below, view-angle ticks (degrees) on the
    /// left, the title above and the colour bar on the right.
    #[must_use]
    pub fn render(&self) -> Raster {
        let layout = Layout::of(self.size);
        let mut image = Raster::new(layout.width, layout.height, PAPER);
        for t in 0..self.size {
            for a in 0..self.size {
                let value = self.values.get(a + t * self.size).copied().unwrap_or(f64::NAN);
                let (cx, cy) = layout.cell_centre(a, t);
                let (x, y) = (cx - layout.cell_px / 2, cy - layout.cell_px / 2);
                image.fill(x, y, layout.cell_px, layout.cell_px, self.colour(value));
            }
        }
        frame(&mut image, layout.plot_x, layout.plot_y, layout.plot_side, layout.plot_side);
        let last = self.size.saturating_sub(1) as f64;
        let bottom = layout.plot_y + layout.plot_side;
        for roughness in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let x = layout.x_of(roughness * last);
            image.fill(x, bottom, 1, TICK, INK);
            let label = format_tick(roughness);
            image.text(x.saturating_sub(text_width(&label) * FONT_SCALE / 2), bottom + TICK + 3, &label, false);
        }
        let x_label = "ROUGHNESS";
        let x_mid = layout.plot_x + layout.plot_side / 2;
        image.text(x_mid - text_width(x_label) * FONT_SCALE / 2, bottom + TICK + 8 + TEXT_HEIGHT, x_label, false);
        // Rows are at sqrt(1 - cos theta) = t / (N - 1).
        for degrees in [0.0f64, 30.0, 45.0, 60.0, 70.0, 80.0, 90.0] {
            let t = (1.0 - degrees.to_radians().cos()).max(0.0).sqrt() * last;
            let y = layout.y_of(t);
            image.fill(layout.plot_x - TICK, y, TICK, 1, INK);
            let label = format_tick(degrees);
            let x = layout.plot_x - TICK - 4 - text_width(&label) * FONT_SCALE;
            image.text(x, y.saturating_sub(TEXT_HEIGHT / 2), &label, false);
        }
        let y_label = "VIEW ANGLE (DEG)";
        let y_mid = layout.plot_y + layout.plot_side / 2 + text_width(y_label) * FONT_SCALE / 2;
        image.text(layout.plot_x - TICK - 4 - 4 * ADVANCE * FONT_SCALE - 6 - TEXT_HEIGHT, y_mid, y_label, true);
        image.text(layout.plot_x, (TOP - TEXT_HEIGHT) / 2, &self.title, false);
        self.colour_bar(&mut image, &layout);
        image
    }

    fn colour_bar(&self, image: &mut Raster, layout: &Layout) {
        let (x, top, height) = (layout.bar_x, layout.plot_y, layout.plot_side);
        let Some((lo, hi)) = self.range() else {
            image.fill(x, top, BAR_WIDTH, height, NO_VALUE);
            image.text(x + BAR_WIDTH + TICK + 4, top, "NO DATA", false);
            return;
        };
        for row in 0..height {
            let s = 1.0 - (row as f64 + 0.5) / height as f64;
            image.fill(x, top + row, BAR_WIDTH, 1, viridis(s));
        }
        frame(image, x, top, BAR_WIDTH, height);
        let ticks: Vec<f64> = match self.scale {
            Scale::Linear => (0..=4).map(|k| lo + (hi - lo) * f64::from(k) / 4.0).collect(),
            Scale::Log => {
                let decades: Vec<f64> = (lo.log10().ceil() as i32..=hi.log10().floor() as i32)
                    .map(|k| 10f64.powi(k))
                    .filter(|d| (lo..=hi).contains(d))
                    .collect();
                if decades.len() >= 2 { decades } else { vec![lo, (lo * hi).sqrt(), hi] }
            }
        };
        for value in ticks {
            let s = self.position(value).unwrap_or(0.0);
            let y = top + ((1.0 - s) * (height - 1) as f64).round() as usize;
            image.fill(x + BAR_WIDTH, y, TICK, 1, INK);
            let y_text = y.saturating_sub(TEXT_HEIGHT / 2).clamp(top.saturating_sub(TEXT_HEIGHT / 2), top + height);
            image.text(x + BAR_WIDTH + TICK + 4, y_text, &format_tick(value), false);
        }
    }
}

fn frame(image: &mut Raster, x: usize, y: usize, w: usize, h: usize) {
    image.fill(x.saturating_sub(1), y.saturating_sub(1), w + 2, 1, INK);
    image.fill(x.saturating_sub(1), y + h, w + 2, 1, INK);
    image.fill(x.saturating_sub(1), y, 1, h, INK);
    image.fill(x + w, y, 1, h, INK);
}

/// A short label for a tick value: three significant digits, trailing zeros dropped, and
/// scientific notation outside `[1e-3, 1e5)`.
#[must_use]
pub fn format_tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let trim = |s: String| {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    };
    if (1e-3..1e5).contains(&v.abs()) {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        trim(format!("{v:.decimals$}"))
    } else {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}E{exponent}", trim(mantissa.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viridis::viridis_inverse;

    fn map(scale: Scale) -> CellMap {
        let size = 16;
        let values = (0..size * size).map(|i| 1e-3 * (1.0 + (i % size) as f64 + 3.0 * (i / size) as f64)).collect();
        CellMap { name: "m".into(), title: "TEST MAP".into(), size, values, scale }
    }

    #[test]
    fn a_cell_reads_back_its_value() {
        for scale in [Scale::Linear, Scale::Log] {
            let m = map(scale);
            let image = m.render();
            let layout = Layout::of(m.size);
            assert_eq!((image.width, image.height), (layout.width, layout.height));
            assert_eq!(image.rgb.len(), 3 * image.width * image.height);
            for (a, t) in [(0, 0), (15, 0), (3, 11), (15, 15)] {
                let (x, y) = layout.cell_centre(a, t);
                let value = m.values[a + t * m.size];
                let s = viridis_inverse(image.pixel(x, y));
                // viridis_inverse recovers s within 0.01 (viridis.rs's test).
                assert!((s - m.position(value).unwrap()).abs() <= 0.01, "{scale:?} ({a}, {t})");
                let back = m.value_at(s);
                let (lo, hi) = m.range().unwrap();
                let tolerance = match scale {
                    Scale::Linear => 0.01 * (hi - lo),
                    Scale::Log => value * ((hi / lo).powf(0.01) - 1.0),
                };
                assert!((back - value).abs() <= tolerance, "{scale:?} ({a}, {t}): {back} vs {value}");
            }
        }
    }

    #[test]
    fn the_lowest_cell_is_dark_the_highest_bright_and_nan_grey() {
        let mut m = map(Scale::Linear);
        m.values[5] = f64::NAN;
        let image = m.render();
        let layout = Layout::of(m.size);
        let at = |a, t| {
            let (x, y) = layout.cell_centre(a, t);
            image.pixel(x, y)
        };
        assert_eq!(at(0, 0), viridis(0.0));
        assert_eq!(at(15, 15), viridis(1.0));
        assert_eq!(at(5, 0), NO_VALUE);
        let stats = m.stats().unwrap();
        assert_eq!(stats.count, 255);
        assert_eq!((stats.max.1, stats.max.2), (15, 15));
        assert_eq!((stats.min.1, stats.min.2), (0, 0));
    }

    #[test]
    fn labels_are_drawn_outside_the_plot() {
        let m = map(Scale::Log);
        let image = m.render();
        let layout = Layout::of(m.size);
        let ink_in =
            |x0: usize, y0: usize, x1: usize, y1: usize| (y0..y1).any(|y| (x0..x1).any(|x| image.pixel(x, y) == INK));
        assert!(ink_in(0, 0, image.width, layout.plot_y - 2), "title");
        assert!(ink_in(0, layout.plot_y + layout.plot_side + 2, image.width, image.height), "x axis");
        assert!(ink_in(0, layout.plot_y, layout.plot_x - 2, layout.plot_y + layout.plot_side), "y axis");
        assert!(ink_in(layout.bar_x + BAR_WIDTH + 2, 0, image.width, image.height), "colour bar ticks");
    }

    #[test]
    fn empty_maps_and_ticks() {
        let m = CellMap { name: "e".into(), title: "E".into(), size: 8, values: vec![f64::NAN; 64], scale: Scale::Log };
        assert!(m.range().is_none() && m.stats().is_none());
        let image = m.render();
        assert_eq!(image.pixel(Layout::of(8).cell_centre(3, 3).0, Layout::of(8).cell_centre(3, 3).1), NO_VALUE);
        assert_eq!(
            [format_tick(0.0), format_tick(0.25), format_tick(1.0), format_tick(45.0), format_tick(1e-4)],
            ["0", "0.25", "1", "45", "1E-4"]
        );
        assert_eq!(format_tick(0.03912), "0.0391");
        assert_eq!(format_tick(503.4), "503");
    }
}
