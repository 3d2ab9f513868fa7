//! A broad, seeded, deterministic set of shading configurations in the local frame.
//!
//! Config `i` of a set depends only on `(seed, i)`, so a longer set with the same seed extends a
//! shorter one. Configs cycle through the nine (alpha, view) buckets of [`crate::accuracy`] so
//! each bucket gets the same share:
//! - `alpha` in `[0.02, 0.1)`, `[0.1, 0.4]` or `(0.4, 1]`, drawn log-uniformly or uniformly
//!   (alternately) within its bucket; 0.02..1 overall;
//! - view `theta` in `[0, 60)`, `[60, 80]` or `(80, 89]` degrees, uniform within the bucket,
//!   `V = (sin theta, 0, cos theta)`;
//! - `f0` in {0.04, 0.5, 1.0};
//! - lights: quads (rectangles and general convex quads), triangles, and N-gons with 5..=16
//!   vertices (regular, irregular convex, and irregular star-shaped, often non-convex); one- or
//!   two-sided (a two-sided light gets a random winding);
//! - placements ([`Placement`]): near the mirror direction, near the lobe's dominant direction,
//!   off its peak, far in its tail, straddling the horizon, tiny (solid angle about 1e-4 sr,
//!   near the peak), huge (a ceiling or a wall much larger than its distance), and a few that
//!   contribute exactly nothing (entirely below the horizon, or one-sided and facing away).
//!
//! Every polygon is planar by construction (vertices `c + r (x u + y v)` on a plane with unit
//! basis `u, v`), simple (star-shaped about its centre with increasing angles), and one-sided
//! lights are wound counter-clockwise as seen from the shading point, so they face it.

use glam::{DVec2, DVec3};
use polylight::{Polygon, PolygonError, Sides};
use polylight_reference::Query;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{PI, TAU};
use std::fmt;

/// The possible `f0` values.
pub const F0_VALUES: [f64; 3] = [0.04, 0.5, 1.0];

/// Alpha bucket bounds: `[0.02, 0.1)`, `[0.1, 0.4]`, `(0.4, 1]`.
pub const ALPHA_BUCKETS: [(f64, f64); 3] = [(0.02, 0.1), (0.1, 0.4), (0.4, 1.0)];

/// View-angle bucket bounds in degrees: `[0, 60)`, `[60, 80]`, `(80, 89]`.
pub const VIEW_BUCKETS_DEG: [(f64, f64); 3] = [(0.0, 60.0), (60.0, 80.0), (80.0, 89.0)];

/// Where a light sits relative to the specular lobe and the horizon.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Placement {
    /// Centre within `alpha` radians of the mirror direction.
    Mirror,
    /// Centre within `alpha` radians of the lobe's dominant direction ([`dominant_direction`]:
    /// the mirror direction bent toward the normal as alpha grows).
    Peak,
    /// Centre 1 to 2.5 lobe widths (`2 alpha`, at least 0.05 rad) from the dominant direction.
    OffPeak,
    /// Centre far in the lobe's tail: 4 lobe widths (at least 0.5 rad) from the dominant
    /// direction, plus up to 0.8 rad.
    Tail,
    /// Centre between 6 degrees below and 10 above the horizon (three in four on the mirror
    /// side); the light is usually cut by it.
    Horizon,
    /// Solid angle 3e-5 to 3e-4 sr, centre within `alpha / 2` of the dominant direction.
    Tiny,
    /// A ceiling or a wall 3 to 30 times larger than its distance.
    Huge,
    /// Entirely below the horizon: contributes exactly 0.
    BelowHorizon,
    /// One-sided and facing away from the shading point: contributes exactly 0.
    BackFacing,
}

impl Placement {
    /// Short lower-case name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Mirror => "mirror",
            Self::Peak => "peak",
            Self::OffPeak => "off-peak",
            Self::Tail => "tail",
            Self::Horizon => "horizon",
            Self::Tiny => "tiny",
            Self::Huge => "huge",
            Self::BelowHorizon => "below-horizon",
            Self::BackFacing => "back-facing",
        }
    }

    /// Whether the light is built to contribute exactly nothing.
    #[must_use]
    pub fn is_dark(self) -> bool {
        matches!(self, Self::BelowHorizon | Self::BackFacing)
    }
}

impl fmt::Display for Placement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One shading configuration in the local frame (normal +z, view in the xz-plane).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Position in its set.
    pub index: usize,
    /// Light vertices relative to the shading point.
    pub vertices: Vec<DVec3>,
    /// Unit view `(sin theta, 0, cos theta)`.
    pub view: DVec3,
    /// View angle in degrees.
    pub theta_deg: f64,
    /// GGX alpha.
    pub alpha: f64,
    /// Schlick f0.
    pub f0: f64,
    /// Whether the light emits on both sides.
    pub two_sided: bool,
    /// Where the light sits.
    pub placement: Placement,
    /// Human-readable labels: shape, placement, sides and any special trait.
    pub labels: Vec<String>,
}

impl Config {
    /// The query for the reference crate.
    #[must_use]
    pub fn query(&self) -> Query {
        Query {
            vertices: self.vertices.clone(),
            view: self.view,
            alpha: self.alpha,
            f0: self.f0,
            two_sided: self.two_sided,
        }
    }

    /// The light as a polylight polygon.
    pub fn polygon(&self) -> Result<Polygon, PolygonError> {
        Polygon::new(&self.vertices)
    }

    /// polylight's [`Sides`].
    #[must_use]
    pub fn sides(&self) -> Sides {
        if self.two_sided { Sides::Two } else { Sides::One }
    }

    /// The labels joined by commas.
    #[must_use]
    pub fn label(&self) -> String {
        self.labels.join(",")
    }
}

impl fmt::Display for Config {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "#{} alpha={:.4} theta={:.2}deg f0={} [{}]",
            self.index,
            self.alpha,
            self.theta_deg,
            self.f0,
            self.label()
        )
    }
}

/// `count` configurations from `seed` (config `i` depends only on `seed` and `i`).
#[must_use]
pub fn generate_configs(count: usize, seed: u64) -> Vec<Config> {
    (0..count).map(|i| generate_config(i, seed)).collect()
}

/// Config `index` of the set with `seed`.
#[must_use]
pub fn generate_config(index: usize, seed: u64) -> Config {
    let mut rng = Pcg64::seed_from_u64(mix(seed, index as u64));
    let (alpha_lo, alpha_hi) = ALPHA_BUCKETS[index % 3];
    let alpha = if index.is_multiple_of(2) {
        (alpha_lo.ln() + rng.random::<f64>() * (alpha_hi.ln() - alpha_lo.ln())).exp()
    } else {
        alpha_lo + rng.random::<f64>() * (alpha_hi - alpha_lo)
    };
    let (theta_lo, theta_hi) = VIEW_BUCKETS_DEG[(index / 3) % 3];
    let theta_deg = theta_lo + rng.random::<f64>() * (theta_hi - theta_lo);
    let theta = theta_deg.to_radians();
    let view = DVec3::new(theta.sin(), 0.0, theta.cos());
    let f0 = F0_VALUES[rng.random_range(0..F0_VALUES.len())];
    let two_sided = rng.random::<f64>() < 0.3;
    let placement = pick_placement(&mut rng);

    let (shape_name, outline) = pick_shape(&mut rng);
    let mirror = DVec3::new(-view.x, 0.0, view.z);
    let dominant = dominant_direction(alpha, view);
    let mut labels = vec![shape_name, placement.name().to_string()];
    let mut vertices = match placement {
        Placement::Mirror | Placement::Peak | Placement::BackFacing => {
            let centre = if placement == Placement::Peak { dominant } else { mirror };
            let dir = perturb(centre, alpha * rng.random::<f64>(), &mut rng);
            let rho = log_uniform(&mut rng, 0.05, 0.6);
            place(&outline, dir, rho, &mut rng)
        }
        Placement::OffPeak => {
            let width = lobe_width(alpha);
            let dir = direction_from(dominant, |r| (width * (1.0 + 1.5 * r.random::<f64>())).min(1.3), &mut rng);
            let rho = log_uniform(&mut rng, 0.05, 0.5);
            place(&outline, dir, rho, &mut rng)
        }
        Placement::Tail => {
            let start = (4.0 * lobe_width(alpha)).max(0.5);
            let dir = direction_from(dominant, |r| (start + 0.8 * r.random::<f64>()).min(2.5), &mut rng);
            let rho = log_uniform(&mut rng, 0.05, 0.5);
            place(&outline, dir, rho, &mut rng)
        }
        Placement::Horizon => {
            let elevation = (-6.0 + 16.0 * rng.random::<f64>()).to_radians();
            // Three in four on the mirror side, where the lobe meets the horizon.
            let azimuth =
                if rng.random::<f64>() < 0.75 { mirror_side_azimuth(&mut rng) } else { TAU * rng.random::<f64>() };
            let dir = spherical(elevation, azimuth);
            let rho = log_uniform(&mut rng, 0.15, 0.7);
            place(&outline, dir, rho, &mut rng)
        }
        Placement::Tiny => {
            let dir = perturb(dominant, 0.5 * alpha * rng.random::<f64>(), &mut rng);
            let solid_angle = log_uniform(&mut rng, 3e-5, 3e-4);
            labels.push(format!("omega~{solid_angle:.1e}sr"));
            place(&outline, dir, (solid_angle / PI).sqrt(), &mut rng)
        }
        Placement::Huge => huge(&outline, &mut rng, &mut labels),
        Placement::BelowHorizon => {
            let elevation = -(0.35 + 0.8 * rng.random::<f64>());
            let dir = spherical(elevation, TAU * rng.random::<f64>());
            // Angular radius below the depth, and no tilt, so every vertex is below z = 0.
            let rho = (-elevation - 0.1).min(0.5) * (0.4 + 0.6 * rng.random::<f64>());
            place_untilted(&outline, dir, rho, 1.0 + 3.0 * rng.random::<f64>())
        }
    };
    if placement == Placement::BackFacing {
        vertices.reverse();
    } else if two_sided && rng.random::<bool>() {
        // Either side emits: the winding must not matter.
        vertices.reverse();
        labels.push("reversed".into());
    }
    // A back-facing light is one-sided by definition.
    let two_sided = two_sided && placement != Placement::BackFacing;
    labels.push(if two_sided { "two-sided" } else { "one-sided" }.into());
    if vertices.iter().any(|v| v.z < 0.0) && vertices.iter().any(|v| v.z > 0.0) {
        labels.push("crosses-horizon".into());
    }
    Config { index, vertices, view, theta_deg, alpha, f0, two_sided, placement, labels }
}

/// SplitMix64 finaliser of `seed` and `index`: decorrelated per-config seeds.
#[must_use]
pub fn mix(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn pick_placement(rng: &mut Pcg64) -> Placement {
    let x = rng.random::<f64>();
    match x {
        x if x < 0.20 => Placement::Mirror,
        x if x < 0.40 => Placement::Peak,
        x if x < 0.58 => Placement::OffPeak,
        x if x < 0.63 => Placement::Tail,
        x if x < 0.72 => Placement::Horizon,
        x if x < 0.83 => Placement::Tiny,
        x if x < 0.95 => Placement::Huge,
        x if x < 0.975 => Placement::BelowHorizon,
        _ => Placement::BackFacing,
    }
}

fn log_uniform(rng: &mut Pcg64, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// An azimuth within 60 degrees of the mirror direction's (pi: the view has azimuth 0).
fn mirror_side_azimuth(rng: &mut Pcg64) -> f64 {
    PI + (120f64.to_radians()) * (rng.random::<f64>() - 0.5)
}

/// Unit direction at `elevation` above the xy-plane and `azimuth` about +z.
fn spherical(elevation: f64, azimuth: f64) -> DVec3 {
    DVec3::new(elevation.cos() * azimuth.cos(), elevation.cos() * azimuth.sin(), elevation.sin())
}

/// `dir` (unit) rotated by `angle` towards a random perpendicular direction.
fn perturb(dir: DVec3, angle: f64, rng: &mut Pcg64) -> DVec3 {
    let (a, b) = dir.any_orthonormal_pair();
    let phi = TAU * rng.random::<f64>();
    let towards = a * phi.cos() + b * phi.sin();
    (dir * angle.cos() + towards * angle.sin()).normalize()
}

/// Angular width of the reflected lobe, about `2 alpha` (the half-vector spread doubles),
/// at least 0.05 rad.
fn lobe_width(alpha: f64) -> f64 {
    (2.0 * alpha).max(0.05)
}

/// The dominant direction of the GGX lobe, approximately: the mirror direction `R` pulled
/// toward the normal, `normalize(lerp(N, R, s (sqrt(s) + alpha)))` with `s = 1 - alpha`
/// (Lagarde and de Rousiers, "Moving Frostbite to Physically Based Rendering", SIGGRAPH 2014
/// course notes, `getSpecularDominantDir`). Only used to place lights.
#[must_use]
pub fn dominant_direction(alpha: f64, view: DVec3) -> DVec3 {
    let mirror = DVec3::new(-view.x, -view.y, view.z);
    let s = (1.0 - alpha).clamp(0.0, 1.0);
    DVec3::Z.lerp(mirror, s * (s.sqrt() + alpha)).normalize()
}

/// A direction at an angle drawn by `angle` from `centre`, at least 8 degrees above the horizon
/// (32 tries, then lifted to 11.5 degrees).
fn direction_from(centre: DVec3, angle: impl Fn(&mut Pcg64) -> f64, rng: &mut Pcg64) -> DVec3 {
    let min_z = 8f64.to_radians().sin();
    let mut dir = centre;
    for _ in 0..32 {
        let a = angle(rng);
        dir = perturb(centre, a, rng);
        if dir.z > min_z {
            return dir;
        }
    }
    DVec3::new(dir.x, dir.y, dir.z.abs().max(0.2)).normalize()
}

/// The 2D outline of a random shape (counter-clockwise, inside the unit disc, star-shaped about
/// the origin) and its label.
fn pick_shape(rng: &mut Pcg64) -> (String, Vec<DVec2>) {
    let x = rng.random::<f64>();
    if x < 0.3 {
        if rng.random::<f64>() < 0.6 {
            let aspect = 0.25 + 0.75 * rng.random::<f64>();
            let rot = TAU * rng.random::<f64>();
            let corners = [(1.0, aspect), (-1.0, aspect), (-1.0, -aspect), (1.0, -aspect)];
            let scale = 1.0 / (1.0 + aspect * aspect).sqrt();
            let outline =
                corners.iter().map(|&(x, y)| DVec2::from_angle(rot).rotate(DVec2::new(x, y)) * scale).collect();
            ("quad-rect".into(), outline)
        } else {
            ("quad".into(), on_circle(rng, 4, 0.35))
        }
    } else if x < 0.5 {
        ("triangle".into(), on_circle(rng, 3, 0.35))
    } else {
        let n = rng.random_range(5..=16);
        let y = rng.random::<f64>();
        if y < 0.35 {
            let phase = TAU * rng.random::<f64>();
            (format!("{n}-gon-regular"), (0..n).map(|k| DVec2::from_angle(phase + TAU * k as f64 / n as f64)).collect())
        } else if y < 0.65 {
            (format!("{n}-gon-irregular"), on_circle(rng, n, 0.0))
        } else {
            // Star-shaped: jittered angles, radii alternating between long and short spokes
            // (or random), which makes most of them non-convex.
            let phase = TAU * rng.random::<f64>();
            let alternate = rng.random::<bool>();
            let outline: Vec<DVec2> = (0..n)
                .map(|k| {
                    let angle = phase + TAU * (k as f64 + 0.35 * (rng.random::<f64>() - 0.5)) / n as f64;
                    let r = if alternate && k % 2 == 1 {
                        0.3 + 0.4 * rng.random::<f64>()
                    } else if alternate {
                        1.0
                    } else {
                        0.35 + 0.65 * rng.random::<f64>()
                    };
                    DVec2::from_angle(angle) * r
                })
                .collect();
            let kind = if is_convex(&outline) { "irregular" } else { "non-convex" };
            (format!("{n}-gon-{kind}"), outline)
        }
    }
}

/// `n` points on the unit circle in counter-clockwise order: jittered around a regular n-gon,
/// consecutive angles at least `min_gap` apart (for `min_gap > 0`).
fn on_circle(rng: &mut Pcg64, n: usize, min_gap: f64) -> Vec<DVec2> {
    let phase = TAU * rng.random::<f64>();
    let step = TAU / n as f64;
    let jitter = if min_gap > 0.0 { 0.5 * (step - min_gap) / step } else { 0.4 };
    (0..n).map(|k| DVec2::from_angle(phase + step * (k as f64 + jitter * (2.0 * rng.random::<f64>() - 1.0)))).collect()
}

fn is_convex(points: &[DVec2]) -> bool {
    let n = points.len();
    (0..n).all(|i| {
        let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        (b - a).perp_dot(c - b) > 0.0
    })
}

/// Places `outline` at distance 1..4 in direction `dir`, with angular radius about `rho`, its
/// plane tilted by up to 50 degrees from facing the origin.
fn place(outline: &[DVec2], dir: DVec3, rho: f64, rng: &mut Pcg64) -> Vec<DVec3> {
    let distance = 1.0 + 3.0 * rng.random::<f64>();
    let tilt = 50f64.to_radians() * rng.random::<f64>();
    let facing = perturb(-dir, tilt, rng);
    polygon_in_plane(outline, dir * distance, facing, distance * rho.min(1.2).tan())
}

fn place_untilted(outline: &[DVec2], dir: DVec3, rho: f64, distance: f64) -> Vec<DVec3> {
    polygon_in_plane(outline, dir * distance, -dir, distance * rho.tan())
}

/// A huge light: a ceiling above the surface, or a wall through the horizon (on the mirror side
/// seven times in ten), 3 to 30 times larger than its distance.
fn huge(outline: &[DVec2], rng: &mut Pcg64, labels: &mut Vec<String>) -> Vec<DVec3> {
    let ratio = log_uniform(rng, 3.0, 30.0);
    if rng.random::<f64>() < 0.6 {
        labels.push("ceiling".into());
        let height = 0.5 + rng.random::<f64>();
        let centre = DVec3::new(2.0 * rng.random::<f64>() - 1.0, 2.0 * rng.random::<f64>() - 1.0, 1.0) * height;
        let facing = perturb(-DVec3::Z, 25f64.to_radians() * rng.random::<f64>(), rng);
        polygon_in_plane(outline, centre, facing, ratio * height)
    } else {
        labels.push("wall".into());
        let distance = 0.5 + rng.random::<f64>();
        let azimuth = if rng.random::<f64>() < 0.7 { mirror_side_azimuth(rng) } else { TAU * rng.random::<f64>() };
        let out = DVec3::new(azimuth.cos(), azimuth.sin(), 0.0);
        let centre = out * distance + DVec3::Z * distance * (rng.random::<f64>() - 0.3);
        let facing = perturb(-out, 20f64.to_radians() * rng.random::<f64>(), rng);
        polygon_in_plane(outline, centre, facing, ratio * distance)
    }
}

/// `centre + radius (x u + y v)` for each outline point, with `(u, v, facing)` right-handed: the
/// polygon's Newell normal is `facing`, so it emits toward `facing` (one-sided).
fn polygon_in_plane(outline: &[DVec2], centre: DVec3, facing: DVec3, radius: f64) -> Vec<DVec3> {
    let n = facing.normalize();
    let u = n.any_orthonormal_vector();
    // u x (n x u) = n: right-handed.
    let v = n.cross(u);
    outline.iter().map(|p| centre + radius * (p.x * u + p.y * v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn deterministic_and_prefix_stable() {
        let a = generate_configs(60, 7);
        let b = generate_configs(90, 7);
        assert_eq!(a[..], b[..60]);
        assert_ne!(generate_configs(10, 8), a[..10]);
    }

    #[test]
    fn every_config_is_a_valid_polylight_polygon_and_faces_as_labelled() {
        let mut placements = BTreeMap::new();
        for c in generate_configs(3000, 1) {
            let p = c.polygon().unwrap_or_else(|e| panic!("{c}: {e}"));
            assert!((3..=16).contains(&c.vertices.len()));
            assert!((0.02..=1.0).contains(&c.alpha) && (0.0..=89.0).contains(&c.theta_deg), "{c}");
            if !c.two_sided {
                // origin_side > 0: the shading point is on the emitting side.
                let faces = p.origin_side() > 0.0;
                assert_eq!(faces, c.placement != Placement::BackFacing, "{c}");
            }
            if c.placement == Placement::BelowHorizon {
                assert!(c.vertices.iter().all(|v| v.z < 0.0), "{c}");
            }
            *placements.entry(c.placement).or_insert(0) += 1;
        }
        assert_eq!(placements.len(), 9, "{placements:?}");
    }

    #[test]
    fn buckets_are_balanced() {
        let mut counts = [[0; 3]; 3];
        for c in generate_configs(900, 3) {
            let a = ALPHA_BUCKETS.iter().position(|&(lo, hi)| (lo..=hi).contains(&c.alpha)).unwrap();
            let v = VIEW_BUCKETS_DEG.iter().position(|&(lo, hi)| (lo..=hi).contains(&c.theta_deg)).unwrap();
            counts[a][v] += 1;
        }
        assert_eq!(counts, [[100; 3]; 3]);
    }

    #[test]
    fn tiny_lights_have_tiny_solid_angles() {
        for c in generate_configs(2000, 5).into_iter().filter(|c| c.placement == Placement::Tiny) {
            // Solid angle of a small planar polygon: area * cos / d^2.
            let n = polylight::polygon::newell_normal(&c.vertices);
            let centroid = c.vertices.iter().copied().sum::<DVec3>() / c.vertices.len() as f64;
            let omega = 0.5 * n.dot(-centroid.normalize()) / centroid.length_squared();
            assert!((5e-6..5e-4).contains(&omega.abs()), "{c}: omega {omega}");
        }
    }
}
