//! The text being parsed: turns byte spans into lines and builds [`SceneError`]s, and the
//! small value checks (finite numbers, ranges) every table shares.

use super::{MAX_COORDINATE, MAX_RADIANCE, SceneError};
use glam::DVec3;
use std::ops::Range;
use toml::Spanned;

/// A scene file's name and text.
pub(crate) struct Source<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    /// 1-based line containing byte `offset`.
    fn line_of(&self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        self.text.as_bytes()[..offset].iter().filter(|&&b| b == b'\n').count() + 1
    }

    /// An error at `span` about `field`.
    pub fn error(&self, span: Range<usize>, field: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            file: self.name.to_owned(),
            line: self.line_of(span.start),
            field: field.into(),
            message: message.into(),
        }
    }

    /// A TOML syntax or deserialisation error. toml gives a span but no key path, so the field
    /// is recovered from the text: the last `[table]` / `[[table]]` header before the error's
    /// line (values spanning several lines are skipped by bracket depth), and the key named by
    /// the message (missing and unknown fields) or else the last `key =` at or before the error
    /// in that table. Dotted keys and inline tables give the outermost key; an unknown table is
    /// named by its header.
    pub fn toml_error(&self, error: &toml::de::Error) -> SceneError {
        let span = error.span().unwrap_or(0..0);
        let message = error.message().trim().to_owned();
        let error_line = self.line_of(span.start);
        let mut table = String::new();
        let mut key = None;
        let mut counts = std::collections::HashMap::<String, usize>::new();
        let mut depth = 0i64;
        // A missing field is reported at its table's header, which then is the context.
        let missing = message.starts_with("missing field");
        for (number, line) in self.text.lines().enumerate().take(error_line) {
            let code = strip_comment(line);
            let code = code.trim();
            let is_error_line = number + 1 == error_line;
            if depth == 0 {
                if let Some(name) = header(code) {
                    if is_error_line && !missing {
                        // An unknown or malformed table: its header is its full path.
                        table.clear();
                        key = Some(name.to_owned());
                    } else if code.starts_with("[[") {
                        let n = counts.entry(name.to_owned()).or_default();
                        table = format!("{name}[{n}]");
                        *n += 1;
                        key = None;
                    } else {
                        table = name.to_owned();
                        key = None;
                    }
                } else if let Some((k, _)) = code.split_once('=') {
                    key = Some(k.trim().split('.').next().unwrap_or("").trim().to_owned());
                }
            }
            if !is_error_line {
                depth += code
                    .chars()
                    .map(|c| i64::from(matches!(c, '[' | '{')) - i64::from(matches!(c, ']' | '}')))
                    .sum::<i64>();
            }
        }
        let named = ["missing field `", "unknown field `"]
            .iter()
            .find_map(|p| message.strip_prefix(p).and_then(|m| m.split('`').next()).map(str::to_owned));
        let key = named.or(key).filter(|k| !k.is_empty());
        let field = match (table.is_empty(), key) {
            (true, Some(k)) => k,
            (true, None) => "(top level)".to_owned(),
            (false, Some(k)) => format!("{table}.{k}"),
            (false, None) => table,
        };
        self.error(span, field, message)
    }

    /// A finite number.
    pub fn finite(&self, value: &Spanned<f64>, field: &str) -> Result<f64, SceneError> {
        let v = *value.get_ref();
        if v.is_finite() { Ok(v) } else { Err(self.error(value.span(), field, format!("must be finite, got {v}"))) }
    }

    /// A finite number in `[lo, hi]`.
    pub fn in_range(&self, value: &Spanned<f64>, field: &str, lo: f64, hi: f64) -> Result<f64, SceneError> {
        let v = self.finite(value, field)?;
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.error(value.span(), field, format!("must be in [{lo}, {hi}], got {v}")))
        }
    }

    /// A geometric vector (position, direction, scale, angles): three finite numbers within
    /// [`MAX_COORDINATE`] of 0.
    pub fn vec3(&self, value: &Spanned<[f64; 3]>, field: &str) -> Result<DVec3, SceneError> {
        let v = self.finite3(value, field)?;
        if v.abs().max_element() <= MAX_COORDINATE {
            Ok(v)
        } else {
            Err(self.error(value.span(), field, format!("must be within ±{MAX_COORDINATE:e}, got {:?}", v.to_array())))
        }
    }

    /// A length (a radius): a finite number within [`MAX_COORDINATE`] of 0.
    pub fn length(&self, value: &Spanned<f64>, field: &str) -> Result<f64, SceneError> {
        let v = self.finite(value, field)?;
        if v.abs() <= MAX_COORDINATE {
            Ok(v)
        } else {
            Err(self.error(value.span(), field, format!("must be within ±{MAX_COORDINATE:e}, got {v:e}")))
        }
    }

    fn finite3(&self, value: &Spanned<[f64; 3]>, field: &str) -> Result<DVec3, SceneError> {
        let v = DVec3::from_array(*value.get_ref());
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(value.span(), field, format!("must be finite, got {:?}", value.get_ref())))
        }
    }

    /// A light's `intensity`: finite, >= 0, and with the light's colour and brightest texel
    /// (`texel`, 1 without a texture) at most [`MAX_RADIANCE`].
    pub fn intensity(&self, value: &Spanned<f64>, color: DVec3, texel: f64, field: &str) -> Result<f64, SceneError> {
        let intensity = self.finite(value, field)?;
        if intensity < 0.0 {
            return Err(self.error(value.span(), field, format!("must be >= 0, got {intensity}")));
        }
        match radiance_error(color, intensity, texel) {
            Some(message) => Err(self.error(value.span(), field, message)),
            None => Ok(intensity),
        }
    }

    /// A colour: three finite numbers, none negative.
    pub fn color(&self, value: &Spanned<[f64; 3]>, field: &str) -> Result<DVec3, SceneError> {
        let v = self.finite3(value, field)?;
        if v.min_element() < 0.0 {
            return Err(self.error(
                value.span(),
                field,
                format!("colour components must be >= 0, got {:?}", v.to_array()),
            ));
        }
        Ok(v)
    }
}

/// `line` without a trailing `# comment` (a `#` inside a quoted string is kept), and with the
/// contents of strings blanked so that brackets in them are not counted.
fn strip_comment(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut quote = None;
    let mut escaped = false;
    for c in line.chars() {
        match quote {
            Some(q) => {
                if c == q && !escaped {
                    quote = None;
                    out.push(c);
                } else {
                    out.push('_');
                }
                escaped = c == '\\' && !escaped && q == '"';
            }
            None if c == '#' => break,
            None => {
                if c == '"' || c == '\'' {
                    quote = Some(c);
                }
                out.push(c);
            }
        }
    }
    out
}

/// The name of a `[table]` or `[[table]]` header line (comment stripped), or `None`.
fn header(code: &str) -> Option<&str> {
    let inner = code
        .strip_prefix("[[")
        .and_then(|c| c.strip_suffix("]]"))
        .or_else(|| code.strip_prefix('[')?.strip_suffix(']'))?;
    let name = inner.trim();
    let bare =
        !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | ' '));
    bare.then_some(name)
}

/// Why a light of `color`, `intensity` and brightest texel `texel` (1 without a texture) is
/// too bright for the renderers ([`MAX_RADIANCE`]), or None.
pub(crate) fn radiance_error(color: DVec3, intensity: f64, texel: f64) -> Option<String> {
    let brightest = color.max_element() * intensity * texel;
    (brightest > MAX_RADIANCE).then(|| {
        format!(
            "the light's radiance (colour x intensity{}) reaches {brightest:e}, more than the {MAX_RADIANCE:e} \
             a light may have (f32 images and their variances must stay finite)",
            if texel == 1.0 { "" } else { " x brightest texel" }
        )
    })
}
