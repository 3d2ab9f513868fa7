//! The authors' published 64x64 GGX table (Heitz, Dupuy, Hill, Neubelt 2016; `selfshadow/ltc_code`,
//! `fit/results/ltc.js`), read from the JSON copy in `../shared/reference/` for cross-checks.
//!
//! It is never shipped: it is loaded at run time from a path, and a clone without the file
//! simply has no published table to compare with ([`published_table_path`] returns `None`).
//!
//! The JSON holds `size` and two arrays of `size * size` entries in the order `a + t * size`
//! (roughness fastest), the same layout and the same `M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]]`
//! convention as [`polylight::LtcTable`]; so a cell maps one to one:
//! `TableEntry { m_inv: ltc_1 (x, y, z, w), norm: ltc_2[0], fresnel: ltc_2[1] }`.

use polylight::table::TableError;
use polylight::{LtcTable, TableEntry};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// File name of the published table.
pub const PUBLISHED_TABLE_FILE: &str = "ltc_ggx_heitz2016.json";

/// Environment variable that overrides where the published table is looked for.
pub const PUBLISHED_TABLE_ENV: &str = "POLYLIGHT_PUBLISHED_TABLE";

/// What is wrong with a published-table file.
#[derive(Debug, thiserror::Error)]
pub enum PublishedTableError {
    /// The file could not be read (missing, unreadable).
    #[error("published LTC table {path}: cannot read it: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("published LTC table {path}: not valid JSON: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
    /// The JSON does not have the expected shape.
    #[error("published LTC table {path}: {what}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is missing or malformed, naming the field and entry.
        what: String,
    },
    /// The values do not make a valid [`LtcTable`] (size, count, non-finite value).
    #[error("published LTC table {path}: {source}")]
    Table {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: TableError,
    },
}

/// Where the published table is: the path in `POLYLIGHT_PUBLISHED_TABLE` if that is set and
/// not empty (returned even if nothing is there, so that loading it reports the mistake rather
/// than silently skipping), else `<workspace root>/../shared/reference/ltc_ggx_heitz2016.json`
/// if that file exists, else `None` (a user's clone has no `../shared`).
#[must_use]
pub fn published_table_path() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os(PUBLISHED_TABLE_ENV).filter(|p| !p.is_empty()) {
        return Some(PathBuf::from(path));
    }
    // CARGO_MANIFEST_DIR is crates/polylight-validation; the workspace root is two levels up
    // and `shared/` sits beside the workspace root.
    let default = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference").join(PUBLISHED_TABLE_FILE);
    default.is_file().then_some(default)
}

/// The shipped GGX table, then the published one where [`published_table_path`] finds it
/// (otherwise a `SKIPPED` line on stderr says why it is missing), labelled for reports.
pub fn shipped_and_published_tables() -> Result<Vec<(String, LtcTable)>, PublishedTableError> {
    let mut tables = vec![("shipped table".to_owned(), LtcTable::ggx().clone())];
    match published_table_path() {
        Some(path) => tables.push(("published table".to_owned(), load_published_table(&path)?)),
        None => eprintln!(
            "SKIPPED (published half): the published LTC table is not available (no \
             ../shared/reference/{PUBLISHED_TABLE_FILE} beside the workspace, and {PUBLISHED_TABLE_ENV} is not set)"
        ),
    }
    Ok(tables)
}

/// Loads the published table from `path` into an [`LtcTable`] whose provenance names the file
/// and the JSON's `source` field.
pub fn load_published_table(path: &Path) -> Result<LtcTable, PublishedTableError> {
    let text = std::fs::read_to_string(path).map_err(|source| PublishedTableError::Io { path: path.into(), source })?;
    let json: Value =
        serde_json::from_str(&text).map_err(|source| PublishedTableError::Json { path: path.into(), source })?;
    parse_published_table(&json, &path.display().to_string()).map_err(|e| match e {
        ParseError::Format(what) => PublishedTableError::Format { path: path.into(), what },
        ParseError::Table(source) => PublishedTableError::Table { path: path.into(), source },
    })
}

/// Why a JSON value is not a published table (without the path, which the caller adds).
#[derive(Debug)]
enum ParseError {
    Format(String),
    Table(TableError),
}

fn parse_published_table(json: &Value, origin: &str) -> Result<LtcTable, ParseError> {
    let fmt = |s: String| ParseError::Format(s);
    let size = json
        .get("size")
        .and_then(Value::as_u64)
        .ok_or_else(|| fmt("field `size` is missing or not a non-negative integer".into()))?;
    let size = usize::try_from(size).map_err(|_| fmt(format!("size {size} does not fit in usize")))?;
    let expected = size.checked_mul(size).ok_or_else(|| fmt(format!("size {size} is too large")))?;
    let ltc_1 = array_field(json, "ltc_1", expected)?;
    let ltc_2 = array_field(json, "ltc_2", expected)?;
    let mut cells = Vec::with_capacity(expected);
    for (i, (m, n)) in ltc_1.iter().zip(ltc_2).enumerate() {
        let m = numbers(m, "ltc_1", i, 4)?;
        let n = numbers(n, "ltc_2", i, 2)?;
        // f64 -> f32: the file has 6 significant digits, well within f32.
        cells.push(TableEntry {
            m_inv: [m[0] as f32, m[1] as f32, m[2] as f32, m[3] as f32],
            norm: n[0] as f32,
            fresnel: n[1] as f32,
        });
    }
    let source = json.get("source").and_then(Value::as_str).unwrap_or("source not stated");
    let provenance = format!("published GGX LTC table (Heitz et al. 2016), loaded from {origin}: {source}");
    LtcTable::new(size, cells, provenance).map_err(ParseError::Table)
}

fn array_field<'a>(json: &'a Value, name: &str, expected: usize) -> Result<&'a [Value], ParseError> {
    let array = json
        .get(name)
        .and_then(Value::as_array)
        .ok_or_else(|| ParseError::Format(format!("field `{name}` is missing or not an array")))?;
    if array.len() != expected {
        return Err(ParseError::Format(format!(
            "field `{name}` has {} entries, expected size * size = {expected}",
            array.len()
        )));
    }
    Ok(array)
}

/// The first `count` numbers of entry `index` of array `name` (each entry is an array of numbers).
fn numbers(entry: &Value, name: &str, index: usize, count: usize) -> Result<Vec<f64>, ParseError> {
    let bad = |why: &str| ParseError::Format(format!("`{name}[{index}]` {why}: {entry}"));
    let values = entry.as_array().ok_or_else(|| bad("is not an array"))?;
    if values.len() < count {
        return Err(bad(&format!("has {} values, expected at least {count}", values.len())));
    }
    values[..count].iter().map(|v| v.as_f64().ok_or_else(|| bad("holds a value that is not a number"))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny_json(size: usize) -> Value {
        let n = size * size;
        serde_json::json!({
            "size": size,
            "source": "test",
            "ltc_1": vec![[1.0, 0.0, 0.0, 1.0]; n],
            "ltc_2": vec![[0.9, 0.1, 0.0, 1.0]; n],
        })
    }

    #[test]
    fn parses_a_well_formed_table() {
        let table = parse_published_table(&tiny_json(8), "mem").unwrap();
        assert_eq!(table.size(), 8);
        let c = table.cell(3, 5);
        assert_eq!(c.m_inv, [1.0, 0.0, 0.0, 1.0]);
        assert_eq!((c.norm, c.fresnel), (0.9, 0.1));
        assert!(table.provenance().contains("mem"));
    }

    #[test]
    fn names_the_bad_entry() {
        let mut json = tiny_json(8);
        json["ltc_1"][17] = serde_json::json!([1.0, "x", 0.0, 1.0]);
        let err = parse_published_table(&json, "mem").unwrap_err();
        let ParseError::Format(msg) = err else { panic!("wrong error {err:?}") };
        assert!(msg.contains("ltc_1[17]"), "{msg}");
    }

    #[test]
    fn rejects_a_wrong_count() {
        let mut json = tiny_json(8);
        json["ltc_2"].as_array_mut().unwrap().pop();
        let err = parse_published_table(&json, "mem").unwrap_err();
        let ParseError::Format(msg) = err else { panic!("wrong error {err:?}") };
        assert!(msg.contains("ltc_2") && msg.contains("63"), "{msg}");
    }

    #[test]
    fn missing_file_is_an_io_error_naming_the_path() {
        let path = Path::new("/nonexistent/polylight/ltc.json");
        let err = load_published_table(path).unwrap_err();
        assert!(matches!(err, PublishedTableError::Io { .. }), "{err}");
        assert!(err.to_string().contains("/nonexistent/polylight/ltc.json"), "{err}");
    }

    #[test]
    fn corrupt_file_is_a_json_error() {
        let dir = std::env::temp_dir().join(format!("polylight-validation-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("corrupt.json");
        std::fs::write(&path, "{\"size\": 64, \"ltc_1\": [[1, 0,").unwrap();
        let err = load_published_table(&path).unwrap_err();
        std::fs::remove_file(&path).ok();
        assert!(matches!(err, PublishedTableError::Json { .. }), "{err}");
    }
}
