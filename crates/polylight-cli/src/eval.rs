//! `polylight eval`: shade queries read as JSON Lines on stdin, one answer line per query.

mod query;
mod shape;

use crate::textured::{self, Channels, TextureCache};
use anyhow::{Context, Result};
use glam::DVec3;
use polylight::{FrameError, Fresnel, LobeShape, LtcTable, Polygon, ShadingFrame, ShadingOptions, Sides, SpecularMode};
use polylight_reference::ReferenceError;
use polylight_reference::TexturedError;
use query::Query;
use rayon::prelude::*;
use serde::Serialize;
use serde_json::Value;
use std::io::{self, BufRead, Write};
use std::panic::{self, AssertUnwindSafe};
use std::path::PathBuf;
use std::process::ExitCode;

/// At most this many lines are answered in parallel as one batch; a batch holds only the lines
/// already read when the previous one was answered, so a client that writes one query and waits
/// gets its answer at once.
const CHUNK_LINES: usize = 8192;

/// The longest query line, in bytes (newline excluded); a longer line is answered with an error
/// and read to its end without being stored.
pub const MAX_LINE_BYTES: usize = 1 << 20;

const FORMAT_HELP: &str = "\
Input: JSON Lines on stdin, one query object per line; blank (all-whitespace) lines are skipped
silently and produce no output. Fields:
  id          any JSON value, echoed in the answer (optional; null when absent)
  alpha       GGX alpha in [1e-4, 1]              } exactly one of the two;
  roughness   perceptual roughness in [0.01, 1]   } alpha = roughness^2
  f0          Schlick Fresnel reflectance at normal incidence, in [0, 1] (default 1)
  view        [x, y, z] toward the viewer, any length, above the surface
  polygon     [[x, y, z], ...] 3 to 16 vertices of a planar light, relative to the shading
              point; a one-sided light emits toward the side from which its vertices are seen
              counter-clockwise
  two_sided   true or false (default false)
  normal      [x, y, z] surface normal, any length (default [0, 0, 1])
  texture     a PNG (sRGB-encoded, decoded to linear) or EXR (linear) file, relative to the
              working directory, on a convex 4-vertex polygon: texture coordinate (0,0) at
              vertex 0, (1,0) at vertex 1, (1,1) at vertex 2, (0,1) at vertex 3, v = 0 the
              image's top row; the light emits the texture's colour. Prefiltered once per file
              per run. The result fields are then [R, G, B] triples.
  shape       \"polygon\" (the default: the fields above), or one of these lights, each surface
              emitting radiance 1 (positions relative to the shading point):
                \"tube\"     p0, p1 [x, y, z] the axis' ends, radius r, caps true/false (default
                           false): a cylinder, both walls emitting (an open tube's inner wall
                           is seen through its ends)
                \"disk\"     center, normal, radius, two_sided: a one-sided disk emits toward
                           `normal`; for a disk `normal` is the disk's and the surface normal
                           is [0, 0, 1]
                \"ellipse\"  center, axis_u, axis_v (semi-axis vectors, not parallel), two_sided:
                           a one-sided ellipse emits toward axis_u x axis_v
                \"sphere\"   center, radius (from inside or on it: the whole hemisphere emits)
              A field of another shape (`polygon` on a sphere, `radius` on a polygon) is an error.
Unknown or duplicate fields are errors.

Output: one JSON line per query, in input order:
  {\"id\": ..., \"specular\": S, \"diffuse\": D}
S is the LTC estimate of the integral over the light of f_GGX cos (Schlick Fresnel from f0, weighed
as --fresnel says; the lobe as --lobe says), D is (1/pi) times the integral of cos over the light
clipped to the hemisphere; the light has radiance 1. With --reference the answer also holds \"specular_ref\", \"specular_stderr\", \"diffuse_ref\" and
\"diffuse_stderr\": Monte Carlo ground truth and its standard error (MIS, --samples per
technique, the seed of line n derived from --seed and n, so the output does not depend on the
number of threads).
A line that cannot be answered gives {\"id\": ..., \"error\": \"...\"} naming the field (id null when
it cannot be recovered); the other lines are still answered and the exit status is 1. A line
longer than 1 MiB is such an error. Answers are written and flushed as soon as their lines are
read, so a client may write one query and wait for its answer.";

/// Arguments of `polylight eval`.
#[derive(clap::Args)]
#[command(after_help = FORMAT_HELP)]
pub struct EvalArgs {
    /// Also compute Monte Carlo ground truth (polylight-reference) for every query: the GGX
    /// lobe's, so refused with a table fitted to another BRDF.
    #[arg(long)]
    reference: bool,
    /// Samples per technique for --reference (at least 2, so a standard error exists).
    #[arg(long, default_value_t = 65536, requires = "reference", value_parser = clap::value_parser!(u32).range(2..))]
    samples: u32,
    /// Base seed for --reference.
    #[arg(long, default_value_t = 1, requires = "reference")]
    seed: u64,
    /// LTC table file (.pltc) to use instead of the built-in 64x64 GGX table.
    #[arg(long, value_name = "FILE")]
    table: Option<PathBuf>,
    /// How the specular weighs Schlick Fresnel: `split`, the table's two terms for every light
    /// (what engines do), or `per-light`, the weight at the light's own direction (polygon
    /// lights only, untextured; more accurate at grazing views).
    #[arg(long, value_enum, default_value_t = FresnelArg::Split)]
    fresnel: FresnelArg,
    /// What the specular takes for the lobe: `ltc`, the table's LTC alone (what engines do), or
    /// `per-light`, the LTC scaled by the true GGX lobe's ratio to it at the light's direction
    /// (polygon lights only, untextured; more accurate off the peak, in the tail and at the
    /// horizon).
    #[arg(long, value_enum, default_value_t = LobeArg::Ltc)]
    lobe: LobeArg,
}

/// `--fresnel` (clap needs its own value enum beside `polylight::Fresnel`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FresnelArg {
    /// The table's split: `f0 norm + (1 - f0) fresnel`.
    #[default]
    Split,
    /// Per-light Fresnel (`polylight::Fresnel::PerLight`).
    PerLight,
}

/// `--lobe` (beside `polylight::LobeShape`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum LobeArg {
    /// The table's LTC alone.
    #[default]
    Ltc,
    /// The LTC times the true lobe's ratio to it at the light (`polylight::LobeShape::PerLight`).
    PerLight,
}

impl EvalArgs {
    fn mode(&self) -> SpecularMode {
        let fresnel = match self.fresnel {
            FresnelArg::Split => Fresnel::Split,
            FresnelArg::PerLight => Fresnel::PerLight,
        };
        let lobe = match self.lobe {
            LobeArg::Ltc => LobeShape::Ltc,
            LobeArg::PerLight => LobeShape::PerLight,
        };
        SpecularMode { fresnel, lobe }
    }
}

pub fn run(args: &EvalArgs) -> Result<ExitCode> {
    let mut shading = ShadingOptions::default();
    if let Some(path) = &args.table {
        let table =
            LtcTable::read(path).with_context(|| format!("--table {}: cannot use this table", path.display()))?;
        shading = shading.with_table(table).with_context(|| format!("--table {}", path.display()))?;
    }
    let shading = shading.with_specular(args.mode()).context("--fresnel/--lobe per-light with --table")?;
    // The reference integrates the GGX lobe: with another BRDF's table it would answer a
    // different question than the LTC columns.
    let brdf = shading.table().brdf();
    if args.reference && brdf.kind() != Some(polylight::brdf::BrdfKind::Ggx) {
        anyhow::bail!(
            "--reference integrates the GGX lobe, but --table {} is fitted to {brdf}; drop --reference or use a GGX table",
            args.table.as_deref().unwrap_or(std::path::Path::new("")).display()
        );
    }
    let reference = args.reference.then_some(ReferenceSettings { samples: args.samples, seed: args.seed });
    let evaluator = Evaluator { shading, reference, textures: TextureCache::default() };

    // A reader thread hands over lines as they arrive; each batch is what has arrived by the
    // time the previous batch was written, answered in parallel, written and flushed.
    let (sender, receiver) = std::sync::mpsc::sync_channel::<io::Result<InputLine>>(CHUNK_LINES);
    std::thread::spawn(move || {
        let mut input = io::stdin().lock();
        let mut number = 0u64;
        loop {
            let mut bytes = Vec::new();
            let line = match read_line_limited(&mut input, MAX_LINE_BYTES, &mut bytes) {
                Ok(None) => return,
                Ok(Some(too_long)) => {
                    number += 1;
                    Ok(InputLine { number, bytes, too_long })
                }
                Err(e) => Err(e),
            };
            let failed = line.is_err();
            if sender.send(line).is_err() || failed {
                return;
            }
        }
    });
    let mut output = io::stdout().lock();
    let mut all_ok = true;
    let mut batch: Vec<InputLine> = Vec::with_capacity(CHUNK_LINES);
    while let Ok(first) = receiver.recv() {
        batch.clear();
        batch.push(first.context("reading stdin")?);
        while batch.len() < CHUNK_LINES {
            match receiver.try_recv() {
                Ok(line) => batch.push(line.context("reading stdin")?),
                Err(_) => break,
            }
        }
        let answers: Vec<Option<Answer>> = batch.par_iter().map(|line| evaluator.answer(line)).collect();
        let mut text = String::new();
        for answer in answers.into_iter().flatten() {
            all_ok &= answer.ok;
            text.push_str(&answer.json);
            text.push('\n');
        }
        output.write_all(text.as_bytes()).context("writing stdout")?;
        output.flush().context("writing stdout")?;
    }
    Ok(if all_ok { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// One input line: its 1-based number, its bytes (newline included) and whether it was longer
/// than [`MAX_LINE_BYTES`] (then `bytes` holds its start only).
struct InputLine {
    number: u64,
    bytes: Vec<u8>,
    too_long: bool,
}

/// Reads one line into `bytes`, keeping at most `max` bytes of it (the rest is read and
/// dropped): None at the end of input, else whether the line was longer than `max`.
fn read_line_limited(input: &mut impl BufRead, max: usize, bytes: &mut Vec<u8>) -> io::Result<Option<bool>> {
    let (mut read_any, mut too_long) = (false, false);
    loop {
        let buffer = match input.fill_buf() {
            Ok(buffer) => buffer,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if buffer.is_empty() {
            return Ok(read_any.then_some(too_long));
        }
        read_any = true;
        let (used, done) = match buffer.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (buffer.len(), false),
        };
        let room = (max + 1).saturating_sub(bytes.len());
        bytes.extend_from_slice(&buffer[..used.min(room)]);
        input.consume(used);
        too_long |= bytes.strip_suffix(b"\n").map_or(bytes.len(), <[u8]>::len) > max;
        if done {
            return Ok(Some(too_long));
        }
    }
}

#[derive(Clone, Copy)]
struct ReferenceSettings {
    samples: u32,
    seed: u64,
}

struct Evaluator {
    /// The table and specular mode (the horizon is always clipped here).
    shading: ShadingOptions,
    reference: Option<ReferenceSettings>,
    textures: TextureCache,
}

/// One output line (no newline) and whether it is a result rather than an error.
struct Answer {
    json: String,
    ok: bool,
}

/// The numbers of one answer.
struct Numbers {
    specular: Channels,
    diffuse: Channels,
    reference: Option<ReferenceFields>,
}

#[derive(Serialize)]
struct Success<'a> {
    id: &'a Value,
    specular: Channels,
    diffuse: Channels,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    reference: Option<&'a ReferenceFields>,
}

#[derive(Serialize)]
struct ReferenceFields {
    specular_ref: Channels,
    specular_stderr: Channels,
    diffuse_ref: Channels,
    diffuse_stderr: Channels,
}

#[derive(Serialize)]
struct Failure<'a> {
    id: &'a Value,
    error: &'a str,
}

impl Evaluator {
    /// The answer to an input line, None for a blank line; a line longer than
    /// [`MAX_LINE_BYTES`] is an error. Total: a panic in the libraries becomes an error line
    /// rather than taking the other lines down with it.
    fn answer(&self, line: &InputLine) -> Option<Answer> {
        let number = line.number;
        let bytes = line.bytes.strip_suffix(b"\n").unwrap_or(&line.bytes);
        let bytes = bytes.strip_suffix(b"\r").unwrap_or(bytes);
        let respond = || {
            if line.too_long {
                let message = format!("line {number} is longer than the {MAX_LINE_BYTES} bytes a query may have");
                return Some((query::recover_id(&String::from_utf8_lossy(bytes)), Err(message)));
            }
            self.respond(number, bytes)
        };
        let (id, result) = match panic::catch_unwind(AssertUnwindSafe(respond)) {
            Ok(Some(response)) => response,
            Ok(None) => return None,
            Err(_) => (
                query::recover_id(&String::from_utf8_lossy(bytes)),
                Err("internal error: evaluating this line panicked; please report it".into()),
            ),
        };
        let json = match &result {
            Ok(n) => serde_json::to_string(&Success {
                id: &id,
                specular: n.specular,
                diffuse: n.diffuse,
                reference: n.reference.as_ref(),
            }),
            Err(message) => serde_json::to_string(&Failure { id: &id, error: message }),
        };
        // Serialising a `Value` and finite floats cannot fail; stay total anyway.
        let json = json.unwrap_or_else(|_| r#"{"id":null,"error":"internal error: cannot write the answer"}"#.into());
        Some(Answer { json, ok: result.is_ok() })
    }

    /// The id and outcome of one line, None for a blank line.
    fn respond(&self, number: u64, bytes: &[u8]) -> Option<(Value, Result<Numbers, String>)> {
        match std::str::from_utf8(bytes) {
            Ok(line) if line.trim().is_empty() => None,
            Ok(line) => {
                let (id, query) = query::parse(line);
                Some((id, query.and_then(|q| self.evaluate(number, &q))))
            }
            Err(error) => Some((
                query::recover_id(&String::from_utf8_lossy(bytes)),
                Err(format!("line is not valid UTF-8 (invalid byte at offset {})", error.valid_up_to())),
            )),
        }
    }

    /// Shades one query: world space to the shading frame, core validation, LTC, reference.
    fn evaluate(&self, number: u64, query: &Query) -> Result<Numbers, String> {
        let frame = ShadingFrame::new(tame(query.normal), tame(query.view)).map_err(|e| match e {
            FrameError::Normal(_) => format!("field `normal`: {e}"),
            FrameError::View(_) | FrameError::BelowHorizon { .. } => format!("field `view`: {e}"),
        })?;
        let flags = match (self.shading.specular().fresnel, self.shading.specular().lobe) {
            (Fresnel::PerLight, LobeShape::PerLight) => "--fresnel per-light and --lobe per-light shade",
            (Fresnel::PerLight, _) => "--fresnel per-light shades",
            _ => "--lobe per-light shades",
        };
        let per_light_only = |what: &str| format!("{flags} polygon lights only, not {what}");
        if let Some(shape) = &query.shape {
            if self.shading.specular() != SpecularMode::TABLE {
                return Err(format!("field `shape`: {}", per_light_only("shapes")));
            }
            return self.shape(number, query, shape, &frame);
        }
        let local = to_local(&frame, &query.polygon);
        if let Some(i) = local.iter().position(|p| *p == DVec3::ZERO) {
            return Err(format!("field `polygon`: vertex {i} is at the shading point (0, 0, 0)"));
        }
        let polygon = Polygon::new(&local).map_err(|e| format!("field `polygon`: {e}"))?;
        let alpha = query.alpha;
        let sides = if query.two_sided { Sides::Two } else { Sides::One };
        let view = frame.local_view();
        if let Some(path) = &query.texture {
            if self.shading.specular() != SpecularMode::TABLE {
                return Err(format!("field `texture`: {}", per_light_only("textured lights")));
            }
            return self.textured(number, query, path, polygon, local, sides, view);
        }
        let specular = polylight::specular_with(
            self.shading.table(),
            alpha,
            query.f0,
            view,
            &polygon,
            sides,
            self.shading.specular(),
        );
        let diffuse = polylight::polygon::form_factor(&polygon, sides);
        let reference = match self.reference {
            None => None,
            Some(settings) => {
                let reference_query = polylight_reference::Query {
                    vertices: local,
                    view,
                    alpha,
                    f0: query.f0,
                    two_sided: query.two_sided,
                };
                let r = polylight_reference::reference(
                    &reference_query,
                    settings.samples,
                    line_seed(settings.seed, number),
                )
                .map_err(reference_error)?;
                Some(ReferenceFields {
                    specular_ref: r.specular.mean.into(),
                    specular_stderr: r.specular.stderr.into(),
                    diffuse_ref: r.diffuse.mean.into(),
                    diffuse_stderr: r.diffuse.stderr.into(),
                })
            }
        };
        finite(Numbers { specular: specular.into(), diffuse: diffuse.into(), reference })
    }

    /// Shades a textured quad (the texture loaded on first use): RGB results.
    #[allow(clippy::too_many_arguments)]
    fn textured(
        &self,
        number: u64,
        query: &Query,
        path: &str,
        polygon: Polygon,
        local: Vec<DVec3>,
        sides: Sides,
        view: DVec3,
    ) -> Result<Numbers, String> {
        let texture = self.textures.get(path)?;
        let shading = textured::shade(self.shading.table(), &texture, query.alpha, query.f0, view, polygon, sides)?;
        let reference = match self.reference {
            None => None,
            Some(settings) => {
                let reference_query = polylight_reference::Query {
                    vertices: local,
                    view,
                    alpha: query.alpha,
                    f0: query.f0,
                    two_sided: query.two_sided,
                };
                let r =
                    textured::reference(&reference_query, &texture, settings.samples, line_seed(settings.seed, number))
                        .map_err(|e| match e {
                            TexturedError::Query(e) => reference_error(e),
                            other => format!("field `texture`: the reference rejects this query: {other}"),
                        })?;
                Some(ReferenceFields {
                    specular_ref: r.specular,
                    specular_stderr: r.specular_stderr,
                    diffuse_ref: r.diffuse,
                    diffuse_stderr: r.diffuse_stderr,
                })
            }
        };
        finite(Numbers { specular: shading.specular, diffuse: shading.diffuse, reference })
    }
}

/// The numbers, or an internal error naming the first field that is not finite.
fn finite(n: Numbers) -> Result<Numbers, String> {
    {
        let mut numbers = vec![("specular", n.specular), ("diffuse", n.diffuse)];
        if let Some(r) = &n.reference {
            numbers.extend([
                ("specular_ref", r.specular_ref),
                ("specular_stderr", r.specular_stderr),
                ("diffuse_ref", r.diffuse_ref),
                ("diffuse_stderr", r.diffuse_stderr),
            ]);
        }
        if let Some((name, value)) = numbers.iter().find(|(_, value)| !value.is_finite()) {
            return Err(format!("internal error: `{name}` came out as {value:?}; please report this query"));
        }
    }
    Ok(n)
}

/// Directions and positions far outside `[1e-100, 1e100]` would overflow or underflow in
/// lengths and cross products; everything computed is invariant to a common positive scale,
/// so such input is brought to unit size first. Ordinary input is left bit for bit as given.
fn scale_of(max_abs: f64) -> f64 {
    if max_abs > 1e100 || (max_abs > 0.0 && max_abs < 1e-100) { max_abs } else { 1.0 }
}

fn tame(v: DVec3) -> DVec3 {
    v / scale_of(v.abs().max_element())
}

fn to_local(frame: &ShadingFrame, polygon: &[DVec3]) -> Vec<DVec3> {
    let scale = scale_of(polygon.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max));
    polygon.iter().map(|p| frame.to_local(*p / scale)).collect()
}

/// The reference seed of input line `number`: a function of `(seed, number)` only, so the
/// output does not depend on how lines are spread over threads.
fn line_seed(seed: u64, number: u64) -> u64 {
    splitmix64(seed ^ splitmix64(number))
}

/// SplitMix64's output function (Steele, Lea and Flood, "Fast Splittable Pseudorandom Number
/// Generators", OOPSLA 2014).
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn reference_error(error: ReferenceError) -> String {
    let field = match error {
        ReferenceError::TooFewVertices { .. }
        | ReferenceError::NonFiniteVertex { .. }
        | ReferenceError::NonPlanar { .. }
        | ReferenceError::SelfIntersecting { .. }
        | ReferenceError::TriangulationFailed { .. } => "field `polygon`: ",
        ReferenceError::NonFiniteView { .. } | ReferenceError::ViewBelowHorizon { .. } => "field `view`: ",
        ReferenceError::AlphaOutOfRange { .. } => "field `alpha`: ",
        ReferenceError::F0OutOfRange { .. } => "field `f0`: ",
        ReferenceError::ZeroSamples => "--samples: ",
        _ => "",
    };
    format!("{field}the reference rejects this query: {error}")
}
