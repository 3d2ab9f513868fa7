//! Fuzz harness for `polylight eval`: generated and corrupted query lines through the binary.
//! Every non-blank line gets exactly one answer line, in order, that is JSON with an `id` and
//! either an `error` string or finite numbers; nothing panics (the binary's own panic guard
//! would answer "internal error"), and the exit status is 0 or 1.
//!
//! Lines are built from valid queries of every light kind with fields replaced by extreme
//! values (NaN and infinity as strings and as numbers beyond f64, huge and tiny magnitudes,
//! wrong types, wrong lengths, unknown fields), then a quarter of them corrupted character by
//! character. The default suite runs [`LINES`] lines; the ignored test runs [`LONG_LINES`].

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{Value, json};

mod common;

const LINES: usize = 10_000;
const LONG_LINES: usize = 1_000_000;

/// Valid queries, one per light kind.
fn seeds() -> Vec<Value> {
    let square = json!([[-1, -1, 2], [1, -1, 2], [1, 1, 2], [-1, 1, 2]]);
    vec![
        json!({"roughness": 0.5, "f0": 0.04, "view": [1, 0, 1], "polygon": square, "two_sided": true}),
        json!({"alpha": 0.1, "view": [0, 0, 1], "polygon": [[0, 0, 1], [1, 0, 1], [0, 1, 1]], "normal": [0, 0, 1]}),
        json!({"roughness": 0.3, "view": [0.3, 0, 1], "shape": "tube", "p0": [-1, 0, 2], "p1": [1, 0, 2], "radius": 0.1}),
        json!({"roughness": 0.3, "view": [0, 0, 1], "shape": "disk", "center": [0, 0, 2], "normal": [0, 0, -1], "radius": 0.5}),
        json!({"roughness": 0.7, "view": [0.5, 0, 1], "shape": "ellipse", "center": [0, 1, 2], "axis_u": [0.5, 0, 0], "axis_v": [0, 0.2, 0.1]}),
        json!({"roughness": 0.9, "view": [0, 0, 1], "shape": "sphere", "center": [0, 0, 3], "radius": 1}),
    ]
}

/// Values a field may be replaced by.
fn extreme(rng: &mut Pcg64) -> Value {
    let numbers = [0.0, -0.0, 1e308, -1e308, 1e-320, 1e39, -1.0, 1e12, 1.0, 0.5, 2.0, f64::MIN_POSITIVE];
    match rng.random_range(0..10) {
        0 => json!("NaN"),
        1 => json!(null),
        2 => json!([1, 2]),
        3 => json!([numbers[rng.random_range(0..numbers.len())], "x", 1]),
        4 => json!({"a": 1}),
        5 => json!(true),
        6 => {
            let n = rng.random_range(0..20);
            Value::Array((0..n).map(|_| json!([rng.random::<f64>(), rng.random::<f64>(), 2.0])).collect())
        }
        7 => {
            let x = numbers[rng.random_range(0..numbers.len())];
            json!([x, x, x])
        }
        _ => json!(numbers[rng.random_range(0..numbers.len())]),
    }
}

fn line(rng: &mut Pcg64, seeds: &[Value], n: usize) -> String {
    let mut query = seeds[rng.random_range(0..seeds.len())].clone();
    let object = query.as_object_mut().expect("an object");
    object.insert("id".into(), json!(n));
    for _ in 0..rng.random_range(0..4) {
        let keys: Vec<String> = object.keys().filter(|k| *k != "id").cloned().collect();
        match rng.random_range(0..5) {
            0 => {
                object.insert("unknown_field".into(), json!(1));
            }
            1 if !keys.is_empty() => {
                object.remove(&keys[rng.random_range(0..keys.len())]);
            }
            _ if !keys.is_empty() => {
                let key = keys[rng.random_range(0..keys.len())].clone();
                object.insert(key, extreme(rng));
            }
            _ => {}
        }
    }
    let mut text = query.to_string();
    // Numbers beyond f64 and bare NaN, which JSON values cannot hold, as text.
    if rng.random_range(0..8) == 0 {
        text = text.replacen(
            "0.5",
            ["1e999", "NaN", "-Infinity", "123456789012345678901234567890"][rng.random_range(0..4)],
            1,
        );
    }
    if rng.random_range(0..4) == 0 {
        let mut chars: Vec<char> = text.chars().collect();
        for _ in 0..rng.random_range(1..4) {
            let at = rng.random_range(0..chars.len().max(1));
            match rng.random_range(0..3) {
                0 if !chars.is_empty() => {
                    chars.remove(at);
                }
                1 => chars.insert(
                    at.min(chars.len()),
                    ['{', '}', '[', ']', '"', ',', ':', 'e', '-', ' '][rng.random_range(0..10)],
                ),
                _ if !chars.is_empty() => chars[at] = ['0', '9', '.', 'x', '\u{e9}'][rng.random_range(0..5)],
                _ => {}
            }
        }
        text = chars.into_iter().collect();
    }
    text
}

fn check_answer(input: &str, answer: &str) -> Result<(), String> {
    let value: Value = serde_json::from_str(answer).map_err(|e| format!("answer {answer:?} is not JSON: {e}"))?;
    if value.get("id").is_none() {
        return Err(format!("answer {answer} has no id"));
    }
    if let Some(error) = value.get("error") {
        let error = error.as_str().ok_or_else(|| format!("answer {answer}: error is not a string"))?;
        if error.contains("internal error") {
            return Err(format!("input {input:?} gave {error}"));
        }
        return Ok(());
    }
    for field in ["specular", "diffuse"] {
        let finite = match &value[field] {
            Value::Number(x) => x.as_f64().is_some_and(f64::is_finite),
            Value::Array(xs) => xs.len() == 3 && xs.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
            _ => false,
        };
        if !finite {
            return Err(format!("input {input:?}: `{field}` is not finite in {answer}"));
        }
    }
    Ok(())
}

fn fuzz_eval(lines: usize, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let seeds = seeds();
    let inputs: Vec<String> = (0..lines).map(|n| line(&mut rng, &seeds, n)).collect();
    let text: String = inputs.iter().map(|l| format!("{l}\n")).collect();
    let output = common::run_with_stdin(&["eval"], None, &[], text.into_bytes());
    let stdout = String::from_utf8(output.stdout).expect("UTF-8 answers");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "seed {seed}: {stderr}");
    assert!(matches!(output.status.code(), Some(0 | 1)), "seed {seed}: exit {:?}, {stderr}", output.status);
    let answered: Vec<&String> = inputs.iter().filter(|l| !l.trim().is_empty()).collect();
    let answers: Vec<&str> = stdout.lines().collect();
    assert_eq!(answers.len(), answered.len(), "seed {seed}: one answer per non-blank line");
    let (mut errors, mut results) = (0, 0);
    for (input, answer) in answered.iter().zip(&answers) {
        check_answer(input, answer).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        if answer.contains("\"error\"") { errors += 1 } else { results += 1 }
    }
    eprintln!("eval fuzz seed {seed}: {lines} lines, {results} answered with numbers, {errors} with errors");
    assert!(results > 0 && errors > 0, "both outcomes must occur");
}

#[test]
fn eval_answers_every_generated_line() {
    fuzz_eval(LINES, 1);
}

#[test]
#[ignore = "long: a million lines (cargo test --release -p polylight-cli --test fuzz_eval -- --ignored)"]
fn long_eval_answers_every_generated_line() {
    fuzz_eval(LONG_LINES, 2);
}
