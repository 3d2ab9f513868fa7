//! The viridis colour map (van der Walt and Smith, matplotlib 2.0, 2015): perceptually uniform
//! and readable in grey and by colour-blind readers. The one colour map of the workspace: the
//! fit report's heat maps, `polylight compare`'s heat map and the viewer's difference mode
//! (whose WGSL `viridis` is generated from [`STOPS`]) all draw with it.

/// matplotlib's viridis (`matplotlib._cm_listed._viridis_data`, the 256-entry listed map) at
/// `s = 0, 0.1, ..., 1`, sRGB-encoded in [0, 1]; linear in between, which stays within about
/// one 8-bit level of the 256-entry map.
pub const STOPS: [[f64; 3]; 11] = [
    [0.267004, 0.004874, 0.329415],
    [0.282623, 0.140926, 0.457517],
    [0.253935, 0.265254, 0.529983],
    [0.206756, 0.371758, 0.553117],
    [0.163625, 0.471133, 0.558148],
    [0.127568, 0.566949, 0.550556],
    [0.134692, 0.658636, 0.517649],
    [0.266941, 0.748751, 0.440573],
    [0.477504, 0.821444, 0.318195],
    [0.741388, 0.873449, 0.149561],
    [0.993248, 0.906157, 0.143936],
];

/// The colour of `s` in [0, 1] (clamped; NaN gives the low end), 8-bit sRGB: [`STOPS`]
/// interpolated linearly, then rounded.
#[must_use]
pub fn viridis(s: f64) -> [u8; 3] {
    let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
    let x = s * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (lo, hi) = (STOPS[i], STOPS[i + 1]);
    std::array::from_fn(|k| ((lo[k] + (hi[k] - lo[k]) * f) * 255.0).round() as u8)
}

/// The `s` in [0, 1] whose colour is nearest to `rgb` (a search over 4096 steps): inverts
/// [`viridis`] up to its 8-bit rounding, to read values back from an image.
#[must_use]
pub fn viridis_inverse(rgb: [u8; 3]) -> f64 {
    const STEPS: usize = 4096;
    let distance = |c: [u8; 3]| -> i32 { (0..3).map(|k| (i32::from(c[k]) - i32::from(rgb[k])).pow(2)).sum() };
    let best = (0..=STEPS).min_by_key(|&i| distance(viridis(i as f64 / STEPS as f64))).unwrap_or(0);
    best as f64 / STEPS as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_round_trip() {
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        for k in 0..=20 {
            let s = k as f64 / 20.0;
            // One 8-bit level moves s by at most about 0.004 (the map's slowest stretch changes
            // its colour by about 1 per unit s): 0.01 is two and a half levels.
            assert!((viridis_inverse(viridis(s)) - s).abs() <= 0.01, "{s}");
        }
    }
}
