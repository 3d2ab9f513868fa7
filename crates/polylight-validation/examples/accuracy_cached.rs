//! The accuracy report of several tables against one ground truth, computed once and cached.
//!
//! `cargo run -p polylight-validation --release --example accuracy_cached -- CACHE.json CONFIGS
//! SAMPLES SEED [TABLE.pltc ...]`
//!
//! The reference half of the run ([`reference_outcomes`], minutes for the thorough set) is
//! written to `CACHE.json` the first time and read back afterwards (it records the configs,
//! samples and seed, and is refused if they differ); each table (the shipped one when none is
//! named) is then scored in well under a second; the name `fit` fits the default table in this
//! process first (`FIT_OUT=FILE` keeps it). Each table is scored in each specular mode
//! (`polylight::SpecularMode`: `table`, `per-light-fresnel`, `per-light-lobe`, `per-light`;
//! `SPECULAR=a,b` keeps those). `FULL=1` prints the whole report instead of the bucket table; `DUMP=PREFIX` writes
//! each table's per-config errors to `PREFIX.K.MODE.tsv`. For
//! fitter development: judge candidates on one seed, confirm on another (the per-bucket p90 of
//! about 150 configs moves by up to 0.3x of the published table's between seeds 1 and 2).

use polylight::LtcTable;
use polylight::SpecularMode;
use polylight_reference::Estimate;
use polylight_validation::{
    AccuracyReport, ConfigOutcome, Status, generate_configs, load_published_table, published_table_path,
    reference_outcomes, score_with,
};
use serde_json::{Value, json};
use std::path::Path;

fn status_to_json(s: &Status) -> Value {
    match s {
        Status::Compared => json!("compared"),
        Status::BelowFloor => json!("below-floor"),
        Status::Noisy => json!("noisy"),
        Status::Invalid(why) => json!({ "invalid": why }),
    }
}

fn status_from_json(v: &Value) -> Result<Status, String> {
    match v.as_str() {
        Some("compared") => Ok(Status::Compared),
        Some("below-floor") => Ok(Status::BelowFloor),
        Some("noisy") => Ok(Status::Noisy),
        _ => v["invalid"].as_str().map(|s| Status::Invalid(s.into())).ok_or_else(|| format!("bad status {v}")),
    }
}

fn write_cache(path: &Path, key: &Value, outcomes: &[ConfigOutcome]) -> Result<(), Box<dyn std::error::Error>> {
    let rows: Vec<Value> = outcomes
        .iter()
        .map(|o| {
            json!({
                "index": o.index,
                "reference": [o.reference.mean, o.reference.stderr],
                "albedo": [o.albedo.mean, o.albedo.stderr],
                "diffuse_quadrature": o.diffuse_quadrature,
                "status": status_to_json(&o.status),
            })
        })
        .collect();
    std::fs::write(path, serde_json::to_string(&json!({ "key": key, "outcomes": rows }))?)?;
    Ok(())
}

/// The cached references, completed from the configs (descriptions and buckets are not stored).
fn read_cache(
    path: &Path,
    key: &Value,
    configs: &[polylight_validation::Config],
) -> Result<Vec<ConfigOutcome>, Box<dyn std::error::Error>> {
    let v: Value = serde_json::from_slice(&std::fs::read(path)?)?;
    if &v["key"] != key {
        return Err(format!("{}: made for {}, not {key}", path.display(), v["key"]).into());
    }
    let rows = v["outcomes"].as_array().ok_or("no outcomes")?;
    let pair = |x: &Value| -> Result<Estimate, String> {
        let (Some(mean), Some(stderr)) = (x[0].as_f64(), x[1].as_f64()) else { return Err(format!("bad {x}")) };
        Ok(Estimate { mean, stderr })
    };
    configs
        .iter()
        .zip(rows)
        .map(|(c, r)| {
            Ok(ConfigOutcome {
                index: c.index,
                description: c.to_string(),
                alpha: c.alpha,
                theta_deg: c.theta_deg,
                placement: c.placement,
                reference: pair(&r["reference"])?,
                albedo: pair(&r["albedo"])?,
                ours: 0.0,
                published: None,
                diffuse: 0.0,
                diffuse_quadrature: r["diffuse_quadrature"].as_f64().ok_or("bad quadrature")?,
                status: status_from_json(&r["status"])?,
            })
        })
        .collect()
}

fn print_buckets(name: &str, report: &AccuracyReport) {
    println!("{name}  (cells fnv1a {:#018x})", report.table_fingerprint);
    println!(
        "  {:<28} {:>5} | {:>8} {:>8} {:>5} | {:>8} {:>8} {:>5}",
        "bucket", "n", "med", "med pub", "ratio", "p90", "p90 pub", "ratio"
    );
    let placements = report.by_placement.iter().map(|(_, r)| r);
    for r in report.rows.iter().chain(placements) {
        let p = r.published.expect("a published table");
        println!(
            "  {:<28} {:>5} | {:>7.3}% {:>7.3}% {:>5.2} | {:>7.3}% {:>7.3}% {:>5.2}",
            r.name,
            r.ours.count,
            100.0 * r.ours.median,
            100.0 * p.median,
            r.ours.median / p.median,
            100.0 * r.ours.p90,
            100.0 * p.p90,
            r.ours.p90 / p.p90
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [cache, count, samples, seed, tables @ ..] = &args[..] else {
        return Err("usage: accuracy_cached CACHE.json CONFIGS SAMPLES SEED [TABLE.pltc ...]".into());
    };
    let (count, samples, seed): (usize, u32, u64) = (count.parse()?, samples.parse()?, seed.parse()?);
    let published = load_published_table(&published_table_path().ok_or("the published table is not found")?)?;
    let configs = generate_configs(count, seed);
    let key = json!({ "configs": count, "samples": samples, "seed": seed });
    let cache = Path::new(cache);
    let references = if cache.exists() {
        read_cache(cache, &key, &configs)?
    } else {
        let references = reference_outcomes(&configs, samples, seed);
        write_cache(cache, &key, &references)?;
        references
    };
    let mut named: Vec<(String, LtcTable)> = Vec::new();
    if tables.is_empty() {
        named.push(("shipped".into(), LtcTable::ggx().clone()));
    }
    for t in tables {
        if t == "fit" {
            // Fit the default table in this process (fitter development without the CLI).
            let start = std::time::Instant::now();
            let (table, _) =
                polylight::fit::fit_table(&polylight::fit::FitOptions::default(), "fit".into(), &|_, _| {})?;
            eprintln!("fit in {:.2} s", start.elapsed().as_secs_f64());
            if let Some(out) = std::env::var_os("FIT_OUT") {
                table.write(Path::new(&out))?;
            }
            named.push(("fit".into(), table));
        } else {
            named.push((t.clone(), LtcTable::read(Path::new(t))?));
        }
    }
    let all =
        [SpecularMode::TABLE, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT_LOBE, SpecularMode::PER_LIGHT];
    let modes: Vec<SpecularMode> = match std::env::var("SPECULAR") {
        Ok(names) => names
            .split(',')
            .map(|n| {
                all.into_iter()
                    .find(|m| m.name() == n)
                    .ok_or(format!("SPECULAR={n}: expected one of {}", all.map(|m| m.name()).join(", ")))
            })
            .collect::<Result<_, _>>()?,
        Err(_) => all.to_vec(),
    };
    for (k, (name, table), mode) in named.iter().enumerate().flat_map(|(k, n)| modes.iter().map(move |m| (k, n, *m))) {
        let report = score_with(table, Some(&published), &configs, &references, samples, seed, mode);
        let name = &format!("{name} ({mode} specular)");
        if let Some(dump) = std::env::var_os("DUMP") {
            // One line per compared config, for analysis elsewhere.
            let mut text = String::from("index\talpha\ttheta\tplacement\tcoverage\tref\tours\tpublished\tlabel\n");
            for o in report.compared() {
                text += &format!(
                    "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n",
                    o.index,
                    o.alpha,
                    o.theta_deg,
                    o.placement,
                    o.coverage(),
                    o.reference.mean,
                    o.ours,
                    o.published.unwrap_or(f64::NAN),
                    o.description
                );
            }
            std::fs::write(Path::new(&dump).with_extension(format!("{k}.{mode}.tsv")), text)?;
        }
        if std::env::var_os("FULL").is_some() {
            println!("{report}");
        } else {
            print_buckets(name, &report);
        }
    }
    Ok(())
}
