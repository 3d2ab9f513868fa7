//! Accuracy of LTC shading against the Monte Carlo ground truth, by roughness and view bucket.
//!
//! For each [`Config`], [`run_accuracy`] computes, once, the reference specular integral
//! ([`polylight_reference::specular_mis`], the estimator behind `reference(..).specular`, with
//! `samples` per technique and a per-config seed) and the reference diffuse form factor
//! ([`polylight_reference::diffuse_quadrature`]), then evaluates [`polylight::shade()`] with the
//! table under test and, if given, with the published table, against the same numbers.
//!
//! ## Rules
//! - **Specular relative error** `|S - ref| / ref`, where `ref` is the reference mean.
//! - **Skipped**: configs with `ref < 1e-6` ([`REFERENCE_FLOOR`]: nothing meaningful to be
//!   relative to; the dark placements give exactly 0) and configs whose reference relative
//!   standard error exceeds 1% ([`MAX_REFERENCE_REL_STDERR`]: too noisy to judge an LTC error
//!   of a few per cent). Both counts are reported, and so is the distribution of the relative
//!   standard error of the configs kept, to show the noise is well below the LTC error.
//! - **Buckets**: alpha `< 0.1`, `0.1..=0.4`, `> 0.4`; view `< 60`, `60..=80`, `> 80` degrees.
//!   Each of the nine cells, each row and column of the grid, and the whole set get a median
//!   and a 90th percentile (linear interpolation between order statistics, Hyndman and Fan
//!   type 7, as numpy's default).
//! - **Diffuse**: `|D - Q| / Q` against the quadrature `Q` for `Q >= 1e-7`
//!   ([`DIFFUSE_SMALL`]), the absolute error `|D - Q|` below that; and whether both are exactly
//!   0 together.

use crate::configs::{ALPHA_BUCKETS, Config, Placement, VIEW_BUCKETS_DEG, mix};
use polylight::polygon::form_factor;
use polylight::{LtcTable, SpecularMode, specular_with};
use polylight_reference::{Estimate, diffuse_quadrature, directional_albedo, specular_mis};
use rayon::prelude::*;
use std::fmt;
use std::time::{Duration, Instant};

/// Configs whose reference specular is below this are skipped.
pub const REFERENCE_FLOOR: f64 = 1e-6;

/// Configs whose reference relative standard error (`stderr / mean`) exceeds this are skipped.
pub const MAX_REFERENCE_REL_STDERR: f64 = 0.01;

/// Below this quadrature value the diffuse error is measured absolutely rather than
/// relatively (and should stay below `1e-5 * 1e-7 = 1e-12`): the contour sum's rounding error
/// does not shrink with the result (measured up to about 4e-17 absolute on slivers left above
/// the horizon, see `tests/diffuse.rs`), so the relative error of a small enough sliver grows
/// without bound even though nothing visible is wrong.
pub const DIFFUSE_SMALL: f64 = 1e-7;

/// Why a config did not enter the specular statistics.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Compared.
    Compared,
    /// Reference below [`REFERENCE_FLOOR`].
    BelowFloor,
    /// Reference relative standard error above [`MAX_REFERENCE_REL_STDERR`].
    Noisy,
    /// polylight or the reference rejected the config (a bug in the config set).
    Invalid(String),
}

/// Everything measured for one config.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigOutcome {
    /// Index of the config in its set.
    pub index: usize,
    /// The config's description (`Config`'s Display).
    pub description: String,
    /// GGX alpha.
    pub alpha: f64,
    /// View angle in degrees.
    pub theta_deg: f64,
    /// Where the light sits.
    pub placement: Placement,
    /// Reference specular.
    pub reference: Estimate,
    /// Reference directional albedo of the lobe (with the config's Fresnel): what a light
    /// covering the whole upper hemisphere would give.
    pub albedo: Estimate,
    /// Specular with the table under test.
    pub ours: f64,
    /// Specular with the published table.
    pub published: Option<f64>,
    /// polylight's diffuse (closed-form clipped form factor).
    pub diffuse: f64,
    /// The reference's quadrature of the diffuse form factor.
    pub diffuse_quadrature: f64,
    /// Whether the specular entered the statistics.
    pub status: Status,
}

impl ConfigOutcome {
    /// `|ours - ref| / ref`.
    #[must_use]
    pub fn ours_error(&self) -> f64 {
        (self.ours - self.reference.mean).abs() / self.reference.mean
    }

    /// `|published - ref| / ref`.
    #[must_use]
    pub fn published_error(&self) -> Option<f64> {
        self.published.map(|p| (p - self.reference.mean).abs() / self.reference.mean)
    }

    /// `ref / albedo`: the fraction of the lobe's energy the light receives. Small values are
    /// lights in the lobe's tail, where LTC's relative error is large but its absolute error
    /// small.
    #[must_use]
    pub fn coverage(&self) -> f64 {
        self.reference.mean / self.albedo.mean
    }

    /// `stderr / ref`.
    #[must_use]
    pub fn reference_rel_stderr(&self) -> f64 {
        self.reference.stderr / self.reference.mean
    }

    /// Alpha bucket index (0, 1, 2).
    #[must_use]
    pub fn alpha_bucket(&self) -> usize {
        alpha_bucket(self.alpha)
    }

    /// View bucket index (0, 1, 2).
    #[must_use]
    pub fn view_bucket(&self) -> usize {
        view_bucket(self.theta_deg)
    }
}

/// Alpha bucket of `alpha`: `< 0.1`, `0.1..=0.4`, `> 0.4`.
#[must_use]
pub fn alpha_bucket(alpha: f64) -> usize {
    if alpha < ALPHA_BUCKETS[0].1 {
        0
    } else if alpha <= ALPHA_BUCKETS[1].1 {
        1
    } else {
        2
    }
}

/// View bucket of `theta_deg`: `< 60`, `60..=80`, `> 80`.
#[must_use]
pub fn view_bucket(theta_deg: f64) -> usize {
    if theta_deg < VIEW_BUCKETS_DEG[0].1 {
        0
    } else if theta_deg <= VIEW_BUCKETS_DEG[1].1 {
        1
    } else {
        2
    }
}

/// Names of the alpha buckets.
pub const ALPHA_BUCKET_NAMES: [&str; 3] = ["alpha<0.1", "alpha 0.1-0.4", "alpha>0.4"];

/// Names of the view buckets.
pub const VIEW_BUCKET_NAMES: [&str; 3] = ["view<60", "view 60-80", "view>80"];

/// Median, 90th percentile and maximum of a set of errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStats {
    /// How many values.
    pub count: usize,
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// Maximum.
    pub max: f64,
}

impl ErrorStats {
    /// The statistics of `values` (NaN for an empty set).
    #[must_use]
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        Self {
            count: v.len(),
            median: percentile(&v, 0.5),
            p90: percentile(&v, 0.9),
            max: v.last().copied().unwrap_or(f64::NAN),
        }
    }
}

/// Percentile `q` in `[0, 1]` of sorted values, linear interpolation between order statistics
/// (Hyndman and Fan type 7). NaN for an empty slice.
#[must_use]
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n => {
            let h = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// One row of the report: a bucket (or a marginal, or everything) with both tables' errors.
#[derive(Clone, Debug, PartialEq)]
pub struct BucketRow {
    /// Row label.
    pub name: String,
    /// Alpha bucket, `None` for all.
    pub alpha: Option<usize>,
    /// View bucket, `None` for all.
    pub view: Option<usize>,
    /// Errors of the table under test.
    pub ours: ErrorStats,
    /// Errors of the published table.
    pub published: Option<ErrorStats>,
    /// Relative standard error of the references in the row: the noise floor of its errors.
    pub noise: ErrorStats,
}

impl BucketRow {
    /// Whether the table under test is no worse than the published one in both median and p90
    /// (true when there is no published table; false for an empty bucket).
    #[must_use]
    pub fn ours_no_worse(&self) -> bool {
        self.published.is_none_or(|p| self.ours.median <= p.median && self.ours.p90 <= p.p90)
    }
}

/// polylight's diffuse against the quadrature.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffuseSummary {
    /// Configs with quadrature `>= DIFFUSE_SMALL`, compared relatively.
    pub compared: usize,
    /// Largest relative error among those.
    pub max_rel_error: f64,
    /// The config where it occurs.
    pub worst_rel: Option<usize>,
    /// Configs with `0 < quadrature < DIFFUSE_SMALL` (or polylight nonzero and quadrature 0).
    pub small: usize,
    /// Largest absolute error among the small ones.
    pub max_abs_error_small: f64,
    /// Configs where both are exactly 0.
    pub both_zero: usize,
    /// Configs where exactly one of the two is 0.
    pub zero_mismatches: Vec<usize>,
}

/// The result of [`run_accuracy`].
#[derive(Clone, Debug, PartialEq)]
pub struct AccuracyReport {
    /// Provenance of the table under test.
    pub table: String,
    /// [`table_fingerprint`] of the table under test: which cells were measured.
    pub table_fingerprint: u64,
    /// Provenance of the published table.
    pub published: Option<String>,
    /// How both tables' specular was shaded (Fresnel and lobe, the table's or per light).
    pub mode: SpecularMode,
    /// Reference samples per technique.
    pub samples: u32,
    /// Base seed.
    pub seed: u64,
    /// Per-config results, in config order.
    pub outcomes: Vec<ConfigOutcome>,
    /// The nine cells (alpha-major), then the three alpha rows, the three view columns, and
    /// the overall row last.
    pub rows: Vec<BucketRow>,
    /// The same statistics by placement (informational: not buckets of the contract).
    pub by_placement: Vec<(Placement, BucketRow)>,
    /// The same statistics by coverage ([`ConfigOutcome::coverage`]; informational).
    pub by_coverage: Vec<BucketRow>,
    /// Relative standard error of the references compared.
    pub reference_noise: ErrorStats,
    /// Diffuse summary.
    pub diffuse: DiffuseSummary,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

impl AccuracyReport {
    /// The overall row.
    #[must_use]
    pub fn overall(&self) -> &BucketRow {
        self.rows.last().expect("run_accuracy always adds the overall row")
    }

    /// The rows (cells, marginals, overall) where the table under test is worse than the
    /// published one in median or p90.
    #[must_use]
    pub fn losses(&self) -> Vec<&BucketRow> {
        self.rows.iter().filter(|r| !r.ours_no_worse()).collect()
    }

    /// Number of configs with this status kind.
    #[must_use]
    pub fn count(&self, status: &Status) -> usize {
        self.outcomes.iter().filter(|o| std::mem::discriminant(&o.status) == std::mem::discriminant(status)).count()
    }

    /// The compared configs.
    pub fn compared(&self) -> impl Iterator<Item = &ConfigOutcome> {
        self.outcomes.iter().filter(|o| o.status == Status::Compared)
    }

    /// The `k` compared configs with the largest error for the table under test, worst first.
    #[must_use]
    pub fn worst(&self, k: usize) -> Vec<&ConfigOutcome> {
        let mut v: Vec<_> = self.compared().collect();
        v.sort_by(|a, b| b.ours_error().total_cmp(&a.ours_error()));
        v.truncate(k);
        v
    }

    /// The `k` compared configs where the table under test loses most to the published one
    /// (largest `ours_error - published_error`, positive only), worst first.
    #[must_use]
    pub fn worst_against_published(&self, k: usize) -> Vec<&ConfigOutcome> {
        let gap = |o: &ConfigOutcome| o.published_error().map_or(f64::NEG_INFINITY, |p| o.ours_error() - p);
        let mut v: Vec<_> = self.compared().filter(|o| gap(o) > 0.0).collect();
        v.sort_by(|a, b| gap(b).total_cmp(&gap(a)));
        v.truncate(k);
        v
    }
}

/// Runs the accuracy comparison of `table` (and `published`, if given) on `configs`, with
/// `samples` reference samples per technique and reference seeds derived from `seed` and each
/// config's index. Parallel over configs (rayon); deterministic. The same as
/// [`reference_outcomes`] then [`score`].
#[must_use]
pub fn run_accuracy(
    table: &LtcTable,
    published: Option<&LtcTable>,
    configs: &[Config],
    samples: u32,
    seed: u64,
) -> AccuracyReport {
    let start = Instant::now();
    let references = reference_outcomes(configs, samples, seed);
    let mut report = score(table, published, configs, &references, samples, seed);
    report.elapsed = start.elapsed();
    report
}

/// The ground-truth half of [`run_accuracy`] (the slow part): each config's reference specular,
/// albedo, diffuse quadrature and status, with `ours`, `published` and `diffuse` left at 0 /
/// `None`. [`score`] then judges any number of tables against them.
#[must_use]
pub fn reference_outcomes(configs: &[Config], samples: u32, seed: u64) -> Vec<ConfigOutcome> {
    configs.par_iter().map(|c| reference_outcome(c, samples, mix(seed, c.index as u64))).collect()
}

/// The table half of [`run_accuracy`]: shades every config with `table` (and `published`)
/// against `references` (from [`reference_outcomes`] for the same `configs`, `samples` and
/// `seed`, which the report records) and builds the bucket statistics.
///
/// # Panics
/// If `references` does not hold one outcome per config, in config order.
#[must_use]
pub fn score(
    table: &LtcTable,
    published: Option<&LtcTable>,
    configs: &[Config],
    references: &[ConfigOutcome],
    samples: u32,
    seed: u64,
) -> AccuracyReport {
    score_with(table, published, configs, references, samples, seed, SpecularMode::TABLE)
}

/// [`score`] with both tables' specular shaded in `mode`.
///
/// # Panics
/// As [`score`].
#[must_use]
pub fn score_with(
    table: &LtcTable,
    published: Option<&LtcTable>,
    configs: &[Config],
    references: &[ConfigOutcome],
    samples: u32,
    seed: u64,
    mode: SpecularMode,
) -> AccuracyReport {
    let start = Instant::now();
    assert!(
        references.len() == configs.len() && references.iter().zip(configs).all(|(r, c)| r.index == c.index),
        "references do not match the configs"
    );
    let outcomes: Vec<ConfigOutcome> =
        configs.par_iter().zip(references).map(|(c, r)| shade_outcome(c, r.clone(), table, published, mode)).collect();

    let compared: Vec<&ConfigOutcome> = outcomes.iter().filter(|o| o.status == Status::Compared).collect();
    let row = |name: String, alpha: Option<usize>, view: Option<usize>, keep: &dyn Fn(&ConfigOutcome) -> bool| {
        let members: Vec<&&ConfigOutcome> = compared
            .iter()
            .filter(|o| alpha.is_none_or(|a| o.alpha_bucket() == a) && view.is_none_or(|v| o.view_bucket() == v))
            .filter(|o| keep(o))
            .collect();
        let ours: Vec<f64> = members.iter().map(|o| o.ours_error()).collect();
        let published = published.map(|_| {
            let errs: Vec<f64> = members.iter().filter_map(|o| o.published_error()).collect();
            ErrorStats::of(&errs)
        });
        let noise: Vec<f64> = members.iter().map(|o| o.reference_rel_stderr()).collect();
        BucketRow { name, alpha, view, ours: ErrorStats::of(&ours), published, noise: ErrorStats::of(&noise) }
    };
    let all = |_: &ConfigOutcome| true;
    let mut rows = Vec::new();
    for (a, alpha_name) in ALPHA_BUCKET_NAMES.iter().enumerate() {
        for (v, view_name) in VIEW_BUCKET_NAMES.iter().enumerate() {
            rows.push(row(format!("{alpha_name} {view_name}"), Some(a), Some(v), &all));
        }
    }
    for (a, alpha_name) in ALPHA_BUCKET_NAMES.iter().enumerate() {
        rows.push(row(format!("{alpha_name} all views"), Some(a), None, &all));
    }
    for (v, view_name) in VIEW_BUCKET_NAMES.iter().enumerate() {
        rows.push(row(format!("all alpha {view_name}"), None, Some(v), &all));
    }
    rows.push(row("overall".into(), None, None, &all));
    let coverage_rows =
        [(0.1, f64::INFINITY, "coverage >= 10%"), (0.01, 0.1, "coverage 1-10%"), (0.0, 0.01, "coverage < 1%")]
            .into_iter()
            .map(|(lo, hi, name)| row(name.into(), None, None, &|o: &ConfigOutcome| (lo..hi).contains(&o.coverage())))
            .collect();
    let mut placements: Vec<Placement> = compared.iter().map(|o| o.placement).collect();
    placements.sort();
    placements.dedup();
    let by_placement = placements
        .into_iter()
        .map(|p| (p, row(format!("placement {p}"), None, None, &|o: &ConfigOutcome| o.placement == p)))
        .collect();

    let noise: Vec<f64> = compared.iter().map(|o| o.reference_rel_stderr()).collect();
    let diffuse = summarise_diffuse(&outcomes);
    AccuracyReport {
        table: table.provenance().to_string(),
        table_fingerprint: table_fingerprint(table),
        published: published.map(|p| p.provenance().to_string()),
        mode,
        samples,
        seed,
        rows,
        by_placement,
        by_coverage: coverage_rows,
        reference_noise: ErrorStats::of(&noise),
        diffuse,
        outcomes,
        elapsed: start.elapsed(),
    }
}

/// FNV-1a (64-bit) of a table's size and the bits of every cell value: tells apart reports made
/// with different tables that share a provenance string.
#[must_use]
pub fn table_fingerprint(table: &LtcTable) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u32| {
        for b in x.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(table.size() as u32);
    for c in table.cells() {
        for v in [c.m_inv[0], c.m_inv[1], c.m_inv[2], c.m_inv[3], c.norm, c.fresnel] {
            eat(v.to_bits());
        }
    }
    h
}

fn reference_outcome(config: &Config, samples: u32, seed: u64) -> ConfigOutcome {
    let mut outcome = ConfigOutcome {
        index: config.index,
        description: config.to_string(),
        alpha: config.alpha,
        theta_deg: config.theta_deg,
        placement: config.placement,
        reference: Estimate::ZERO,
        albedo: Estimate::ZERO,
        ours: 0.0,
        published: None,
        diffuse: 0.0,
        diffuse_quadrature: 0.0,
        status: Status::Compared,
    };
    if let Err(e) = config.polygon() {
        outcome.status = Status::Invalid(format!("polylight rejects the light: {e}"));
        return outcome;
    }
    let reference = specular_mis(&config.query(), samples, seed).and_then(|r| {
        // VNDF sampling of the albedo: weights F G2 / G1 in [0, 1], a quarter of the samples
        // is plenty for the coverage, which is only used to group configs.
        let albedo = directional_albedo(config.alpha, config.view, config.f0, (samples / 4).max(1), seed ^ 1)?;
        Ok((r, albedo, diffuse_quadrature(&config.vertices, config.two_sided)?))
    });
    let (reference, albedo, quadrature) = match reference {
        Ok(r) => r,
        Err(e) => {
            outcome.status = Status::Invalid(format!("the reference rejects the config: {e}"));
            return outcome;
        }
    };
    outcome.albedo = albedo;
    outcome.reference = reference;
    outcome.diffuse_quadrature = quadrature;
    // The reference crate never returns NaN, so plain comparisons decide.
    outcome.status = if reference.mean < REFERENCE_FLOOR {
        Status::BelowFloor
    } else if reference.stderr > MAX_REFERENCE_REL_STDERR * reference.mean {
        Status::Noisy
    } else {
        Status::Compared
    };
    outcome
}

/// Fills in the shading of `table` (and `published`) into a [`reference_outcome`].
fn shade_outcome(
    config: &Config,
    mut outcome: ConfigOutcome,
    table: &LtcTable,
    published: Option<&LtcTable>,
    mode: SpecularMode,
) -> ConfigOutcome {
    // An invalid polygon was recorded by the reference half.
    let Ok(polygon) = config.polygon() else { return outcome };
    if matches!(outcome.status, Status::Invalid(_)) {
        return outcome;
    }
    let (alpha, f0, view, sides) = (config.alpha, config.f0, config.view, config.sides());
    outcome.ours = specular_with(table, alpha, f0, view, &polygon, sides, mode);
    outcome.diffuse = form_factor(&polygon, sides);
    outcome.published = published.map(|t| specular_with(t, alpha, f0, view, &polygon, sides, mode));
    outcome
}

fn summarise_diffuse(outcomes: &[ConfigOutcome]) -> DiffuseSummary {
    let mut s = DiffuseSummary {
        compared: 0,
        max_rel_error: 0.0,
        worst_rel: None,
        small: 0,
        max_abs_error_small: 0.0,
        both_zero: 0,
        zero_mismatches: Vec::new(),
    };
    for o in outcomes.iter().filter(|o| !matches!(o.status, Status::Invalid(_))) {
        let (d, q) = (o.diffuse, o.diffuse_quadrature);
        if d == 0.0 && q == 0.0 {
            s.both_zero += 1;
            continue;
        }
        if (d == 0.0) != (q == 0.0) {
            s.zero_mismatches.push(o.index);
        }
        if q >= DIFFUSE_SMALL {
            s.compared += 1;
            let rel = (d - q).abs() / q;
            // NaN cannot occur (q >= DIFFUSE_SMALL > 0 and both are finite), but would count.
            if rel.is_nan() || rel > s.max_rel_error {
                s.max_rel_error = rel;
                s.worst_rel = Some(o.index);
            }
        } else {
            s.small += 1;
            s.max_abs_error_small = s.max_abs_error_small.max((d - q).abs());
        }
    }
    s
}

fn pct(x: f64) -> String {
    if x.is_nan() { "-".into() } else { format!("{:.3}%", 100.0 * x) }
}

fn ratio(ours: f64, published: f64) -> String {
    if ours.is_nan() || published.is_nan() || published == 0.0 {
        "-".into()
    } else {
        format!("{:.2}", ours / published)
    }
}

fn short(provenance: &str) -> String {
    let line = provenance.lines().next().unwrap_or("");
    if line.chars().count() > 90 { format!("{}...", line.chars().take(87).collect::<String>()) } else { line.into() }
}

impl fmt::Display for AccuracyReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.outcomes.len();
        let invalid: Vec<&ConfigOutcome> =
            self.outcomes.iter().filter(|o| matches!(o.status, Status::Invalid(_))).collect();
        writeln!(f, "LTC specular accuracy against Monte Carlo ground truth")?;
        writeln!(f, "  ours:      {} (cells fnv1a {:#018x})", short(&self.table), self.table_fingerprint)?;
        if let Some(p) = &self.published {
            writeln!(f, "  published: {}", short(p))?;
        }
        writeln!(
            f,
            "  {n} configs: {} compared, skipped {} with ref < {REFERENCE_FLOOR:e}, {} with ref rel. stderr > {}%, {} invalid",
            self.count(&Status::Compared),
            self.count(&Status::BelowFloor),
            self.count(&Status::Noisy),
            100.0 * MAX_REFERENCE_REL_STDERR,
            invalid.len()
        )?;
        writeln!(
            f,
            "  reference: specular MIS, {} samples per technique, seed {}; rel. stderr of compared refs: median {}, p90 {}, max {}",
            self.samples,
            self.seed,
            pct(self.reference_noise.median),
            pct(self.reference_noise.p90),
            pct(self.reference_noise.max)
        )?;
        writeln!(f, "  specular: {} (both tables)", self.mode)?;
        writeln!(f, "  time: {:.1} s", self.elapsed.as_secs_f64())?;
        writeln!(f)?;
        writeln!(
            f,
            "relative error |S - ref| / ref (ratio = ours / published; '!' marks a row where ours is worse; \
             med noise = median reference stderr / ref)"
        )?;
        writeln!(
            f,
            "{:<28} {:>5} | {:>9} {:>9} {:>6} | {:>9} {:>9} {:>6} | {:>9} {:>9} | {:>9}",
            "bucket",
            "n",
            "med ours",
            "med pub",
            "ratio",
            "p90 ours",
            "p90 pub",
            "ratio",
            "max ours",
            "max pub",
            "med noise"
        )?;
        let placement_rows = self.by_placement.iter().map(|(_, r)| r);
        let coverage_start = 16 + self.by_placement.len();
        for (i, r) in self.rows.iter().chain(placement_rows).chain(&self.by_coverage).enumerate() {
            if [9, 12, 15, 16, coverage_start].contains(&i) {
                writeln!(f, "{}", "-".repeat(124))?;
            }
            if i == 16 {
                writeln!(f, "by placement (informational, not asserted)")?;
            }
            if i == coverage_start {
                writeln!(f, "by coverage = ref / directional albedo (informational, not asserted)")?;
            }
            let (pm, pp, px) = r.published.map_or((f64::NAN, f64::NAN, f64::NAN), |p| (p.median, p.p90, p.max));
            writeln!(
                f,
                "{:<28} {:>5} | {:>9} {:>9} {:>6} | {:>9} {:>9} {:>6} | {:>9} {:>9} | {:>9} {}",
                r.name,
                r.ours.count,
                pct(r.ours.median),
                pct(pm),
                ratio(r.ours.median, pm),
                pct(r.ours.p90),
                pct(pp),
                ratio(r.ours.p90, pp),
                pct(r.ours.max),
                pct(px),
                pct(r.noise.median),
                if r.ours_no_worse() { "" } else { "!" }
            )?;
        }
        writeln!(f)?;
        let d = &self.diffuse;
        writeln!(
            f,
            "diffuse vs quadrature: {} compared, max rel. error {:.3e}{}; {} small (< {DIFFUSE_SMALL:e}), max abs. error {:.3e}; {} exactly 0 in both; {} zero mismatches {:?}",
            d.compared,
            d.max_rel_error,
            d.worst_rel.map_or(String::new(), |i| format!(" (config #{i})")),
            d.small,
            d.max_abs_error_small,
            d.both_zero,
            d.zero_mismatches.len(),
            d.zero_mismatches
        )?;
        writeln!(f)?;
        writeln!(f, "worst configs for ours:")?;
        write_outcomes(f, &self.worst(12))?;
        if self.published.is_some() {
            let losses = self.worst_against_published(8);
            if !losses.is_empty() {
                writeln!(f, "configs where ours loses most to published (ours error - published error):")?;
                write_outcomes(f, &losses)?;
            }
        }
        for o in invalid {
            writeln!(f, "invalid: {}: {:?}", o.description, o.status)?;
        }
        Ok(())
    }
}

fn write_outcomes(f: &mut fmt::Formatter<'_>, outcomes: &[&ConfigOutcome]) -> fmt::Result {
    for o in outcomes {
        writeln!(
            f,
            "  err {:>8} (pub {:>8})  ref {:.5e} +- {:.1e}  coverage {:>8}  ours {:.5e}  pub {}  {}",
            pct(o.ours_error()),
            o.published_error().map_or("-".into(), pct),
            o.reference.mean,
            o.reference.stderr,
            pct(o.coverage()),
            o.ours,
            o.published.map_or("-".into(), |p| format!("{p:.5e}")),
            o.description
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert!((percentile(&v, 0.9) - 4.6).abs() < 1e-12);
        assert_eq!(percentile(&v, 1.0), 5.0);
        assert_eq!(percentile(&[2.0], 0.9), 2.0);
        assert!(percentile(&[], 0.5).is_nan());
    }

    #[test]
    fn a_table_compared_with_itself_ties_everywhere() {
        let table = LtcTable::ggx();
        let configs = crate::configs::generate_configs(36, 9);
        let report = run_accuracy(table, Some(table), &configs, 2048, 9);
        assert_eq!(report.rows.len(), 16);
        assert_eq!(report.outcomes.len(), 36);
        assert!(report.losses().is_empty(), "{report}");
        for r in &report.rows {
            assert_eq!(Some(r.ours), r.published, "{}", r.name);
        }
        assert_eq!(report.overall().ours.count, report.count(&Status::Compared));
        let text = report.to_string();
        assert!(text.contains("overall") && text.contains("worst configs"), "{text}");
        // Deterministic.
        let again = run_accuracy(table, Some(table), &configs, 2048, 9);
        assert_eq!(report.outcomes, again.outcomes);
    }

    #[test]
    fn without_a_published_table_only_ours_is_reported() {
        let configs = crate::configs::generate_configs(9, 4);
        let report = run_accuracy(LtcTable::ggx(), None, &configs, 1024, 4);
        assert!(report.published.is_none() && report.rows.iter().all(|r| r.published.is_none()));
        assert!(report.losses().is_empty());
    }

    #[test]
    fn buckets_follow_the_stated_bounds() {
        assert_eq!([alpha_bucket(0.099), alpha_bucket(0.1), alpha_bucket(0.4), alpha_bucket(0.41)], [0, 1, 1, 2]);
        assert_eq!([view_bucket(59.9), view_bucket(60.0), view_bucket(80.0), view_bucket(80.1)], [0, 1, 1, 2]);
    }
}
