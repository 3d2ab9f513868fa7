//! Integration tests of `polylight eval`: the binary is run on JSON Lines and its answers read
//! back.

use glam::{DMat3, DVec3};
use serde_json::{Value, json};
use std::f64::consts::PI;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

mod common;

/// What one run of the binary gave.
struct Run {
    lines: Vec<Value>,
    status: i32,
    stderr: String,
}

/// Runs `polylight eval ARGS` with `input` on stdin (fed from a thread so large inputs cannot
/// deadlock against a full stdout pipe).
fn eval_with_env(args: &[&str], env: &[(&str, &str)], input: impl Into<Vec<u8>>) -> Run {
    let output = common::run_with_stdin(&[&["eval"][..], args].concat(), None, env, input.into());
    let stdout = String::from_utf8(output.stdout).expect("stdout is UTF-8");
    let lines = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("output line {l:?} is not JSON: {e}")))
        .collect();
    Run {
        lines,
        status: output.status.code().expect("exit code"),
        stderr: String::from_utf8_lossy(&output.stderr).into(),
    }
}

fn eval(args: &[&str], input: impl Into<Vec<u8>>) -> Run {
    eval_with_env(args, &[], input)
}

/// JSON Lines text of `queries`.
fn jsonl(queries: &[Value]) -> String {
    queries.iter().map(|q| format!("{q}\n")).collect()
}

fn num(answer: &Value, field: &str) -> f64 {
    answer[field].as_f64().unwrap_or_else(|| panic!("answer {answer} has no number `{field}`"))
}

fn error(answer: &Value) -> &str {
    answer["error"].as_str().unwrap_or_else(|| panic!("answer {answer} is not an error"))
}

/// A unit square at height 1 centred over the shading point, wound counter-clockwise as seen
/// from the origin below it, so a one-sided light faces the point.
fn facing_square() -> Vec<[f64; 3]> {
    vec![[-0.5, -0.5, 1.0], [-0.5, 0.5, 1.0], [0.5, 0.5, 1.0], [0.5, -0.5, 1.0]]
}

fn reversed(polygon: &[[f64; 3]]) -> Vec<[f64; 3]> {
    polygon.iter().rev().copied().collect()
}

/// Form factor from a point to a parallel `X h x Y h` rectangle at height `h` with one corner
/// straight above the point (the classic corner formula, e.g. Howell's catalogue, C-11).
fn corner_form_factor(x: f64, y: f64) -> f64 {
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

fn square_query(id: Value, polygon: &[[f64; 3]], two_sided: bool) -> Value {
    json!({"id": id, "alpha": 0.25, "view": [0.3, 0.1, 0.9], "polygon": polygon, "two_sided": two_sided})
}

#[test]
fn facing_square_diffuse_is_the_analytic_form_factor() {
    let run = eval(&[], jsonl(&[square_query(json!(1), &facing_square(), false)]));
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.lines.len(), 1);
    let answer = &run.lines[0];
    // Four 0.5 x 0.5 quadrants at height 1, each with a corner above the point.
    let expected = 4.0 * corner_form_factor(0.5, 0.5);
    let diffuse = num(answer, "diffuse");
    assert!((diffuse - expected).abs() < 1e-6, "diffuse {diffuse}, analytic {expected}");
    let specular = num(answer, "specular");
    assert!(specular.is_finite() && specular > 0.0 && specular < 1.0, "specular {specular}");
    assert_eq!(answer.as_object().unwrap().len(), 3, "exactly id, specular, diffuse: {answer}");
}

#[test]
fn reversed_winding_is_dark_one_sided_and_lit_two_sided() {
    let facing = facing_square();
    let back = reversed(&facing);
    let run = eval(
        &[],
        jsonl(&[
            square_query(json!("front"), &facing, false),
            square_query(json!("back"), &back, false),
            square_query(json!("back two-sided"), &back, true),
            square_query(json!("front two-sided"), &facing, true),
        ]),
    );
    assert_eq!(run.status, 0, "{}", run.stderr);
    let [front, back, back2, front2] = &run.lines[..] else { panic!("4 answers expected: {:?}", run.lines) };
    assert_eq!(num(back, "specular"), 0.0);
    assert_eq!(num(back, "diffuse"), 0.0);
    for field in ["specular", "diffuse"] {
        assert!(num(front, field) > 0.0);
        assert!((num(back2, field) - num(front, field)).abs() < 1e-12, "{field}: {back2} vs {front}");
        assert!((num(front2, field) - num(front, field)).abs() < 1e-12, "{field}: {front2} vs {front}");
    }
}

#[test]
fn id_is_echoed_whatever_its_type() {
    let ids = [
        json!("a string"),
        json!(42),
        json!(-1.5),
        json!({"scene": "x", "n": [1, 2]}),
        json!([1, "two"]),
        json!(null),
        json!(true),
    ];
    let mut queries: Vec<Value> = ids.iter().map(|id| square_query(id.clone(), &facing_square(), false)).collect();
    // Absent id: echoed as null.
    let mut no_id = square_query(json!(0), &facing_square(), false);
    no_id.as_object_mut().unwrap().remove("id");
    queries.push(no_id);
    // Error lines echo the id too.
    queries.push(json!({"id": {"k": "bad"}, "alpha": 7, "view": [0, 0, 1], "polygon": facing_square()}));
    let run = eval(&[], jsonl(&queries));
    assert_eq!(run.lines.len(), queries.len());
    for (id, answer) in ids.iter().zip(&run.lines) {
        assert_eq!(&answer["id"], id);
        assert!(answer.get("specular").is_some(), "{answer}");
    }
    let no_id = &run.lines[ids.len()];
    assert_eq!(no_id.get("id"), Some(&Value::Null), "{no_id}");
    assert_eq!(run.lines[ids.len() + 1]["id"], json!({"k": "bad"}));
    assert_eq!(run.status, 1);
}

#[test]
fn roughness_is_the_square_root_of_alpha_and_f0_defaults_to_one() {
    let base = json!({"view": [0.5, 0.0, 0.8], "polygon": facing_square()});
    let with = |pairs: &[(&str, Value)]| {
        let mut q = base.clone();
        for (k, v) in pairs {
            q[*k] = v.clone();
        }
        q
    };
    let run = eval(
        &[],
        jsonl(&[
            with(&[("alpha", json!(0.25))]),
            with(&[("roughness", json!(0.5))]),
            with(&[("alpha", json!(0.25)), ("f0", json!(1.0))]),
            with(&[("alpha", json!(0.25)), ("f0", json!(0.04))]),
            with(&[("roughness", json!(0.01))]),
            with(&[("alpha", json!(1e-4))]),
        ]),
    );
    assert_eq!(run.status, 0, "{:?}", run.lines);
    let [alpha, roughness, f0_one, f0_small, r_min, a_min] = &run.lines[..] else { panic!("{:?}", run.lines) };
    assert_eq!(alpha, roughness);
    assert_eq!(alpha, f0_one);
    assert!(num(f0_small, "specular") < 0.5 * num(f0_one, "specular"), "{f0_small} vs {f0_one}");
    assert_eq!(num(f0_small, "diffuse"), num(f0_one, "diffuse"));
    assert_eq!(r_min, a_min, "roughness 0.01 is alpha 1e-4");
}

/// Rotation taking +z to `normal`-ish directions; the whole configuration is rotated.
fn rotated(query: &Value, rotation: DMat3, view_scale: f64) -> Value {
    let v = |x: &Value| {
        let p = rotation * DVec3::new(x[0].as_f64().unwrap(), x[1].as_f64().unwrap(), x[2].as_f64().unwrap());
        json!([p.x, p.y, p.z])
    };
    let mut q = query.clone();
    q["normal"] = v(&json!([0.0, 0.0, 1.0]));
    q["view"] = v(&query["view"]);
    q["view"] =
        json!(q["view"].as_array().unwrap().iter().map(|c| c.as_f64().unwrap() * view_scale).collect::<Vec<_>>());
    q["polygon"] = json!(query["polygon"].as_array().unwrap().iter().map(v).collect::<Vec<_>>());
    q
}

#[test]
fn rotating_the_whole_configuration_changes_nothing() {
    let base = [
        // A tilted quadrilateral in the plane z = 1.2 + 0.1 x - 0.2 y.
        json!({"alpha": 0.2, "f0": 0.5, "view": [0.4, -0.3, 0.8], "polygon": reversed(&[[-1.0, 0.2, 1.06], [0.3, -0.4, 1.31], [1.0, 0.6, 1.18], [-0.2, 1.0, 0.98]])}),
        json!({"roughness": 0.7, "view": [0.9, 0.2, 0.3], "polygon": reversed(&[[-2.0, -1.0, 0.5], [2.0, -1.0, 0.5], [2.0, 1.0, -0.4], [-2.0, 1.0, -0.4]]), "two_sided": true}),
        json!({"roughness": 0.4, "view": [0.1, 0.0, 1.0], "polygon": facing_square()}),
    ];
    let rotations = [
        DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 1.1),
        DMat3::from_axis_angle(DVec3::X, PI / 2.0),
        DMat3::from_axis_angle(DVec3::new(-0.3, 0.9, 0.1).normalize(), 2.9),
    ];
    let mut queries = base.to_vec();
    for (i, rotation) in rotations.iter().enumerate() {
        queries.extend(base.iter().map(|q| rotated(q, *rotation, [1.0, 3.5, 0.02][i])));
    }
    let run = eval(&[], jsonl(&queries));
    assert_eq!(run.status, 0, "{:?}", run.lines);
    assert_eq!(run.lines.len(), queries.len());
    for (i, answer) in run.lines.iter().enumerate().skip(base.len()) {
        let reference = &run.lines[i % base.len()];
        for field in ["specular", "diffuse"] {
            let (a, b) = (num(answer, field), num(reference, field));
            assert!(b > 0.0, "query {} is not lit", i % base.len());
            assert!((a - b).abs() < 1e-9, "{field} of rotated query {i}: {a} vs {b}");
        }
    }
}

#[test]
fn scale_extremes_give_the_same_finite_answers() {
    let view = [0.3, 0.2, 0.9];
    let polygon = [[-0.4, -0.3, 1.0], [-0.1, 0.6, 1.2], [0.7, 0.2, 1.1]];
    let scaled = |s: f64, id: u32| json!({"id": id, "roughness": 0.5, "view": view.map(|c| c * s), "polygon": polygon.map(|p| p.map(|c| c * s))});
    let scales = [1.0, 1e300, 1e-300, 1e150, 1e-200];
    let run = eval(&[], jsonl(&scales.iter().enumerate().map(|(i, s)| scaled(*s, i as u32)).collect::<Vec<_>>()));
    assert_eq!(run.status, 0, "{:?}", run.lines);
    let first = &run.lines[0];
    for answer in &run.lines {
        for field in ["specular", "diffuse"] {
            let (a, b) = (num(answer, field), num(first, field));
            assert!(b > 0.0 && (a - b).abs() <= 1e-12 * b, "{field}: {a} vs {b} ({answer})");
        }
    }
}

/// `(line, substrings its error must contain, expected id)`.
fn bad_cases() -> Vec<(String, Vec<&'static str>, Value)> {
    let sq = serde_json::to_string(&facing_square()).unwrap();
    let good =
        |extra: &str| format!(r#"{{"id": "x", "alpha": 0.25, "view": [0.3, 0.0, 0.9], "polygon": {sq}{extra}}}"#);
    let with = |id: &str, body: &str| format!(r#"{{"id": "{id}", {body}}}"#);
    let v = r#""view": [0.3, 0.0, 0.9]"#;
    let p = format!(r#""polygon": {sq}"#);
    vec![
        ("this is not JSON".into(), vec!["not valid JSON"], json!(null)),
        ("[1, 2, 3]".into(), vec!["JSON object"], json!(null)),
        ("42".into(), vec!["JSON object"], json!(null)),
        (good("").replace("}", "} trailing"), vec!["not valid JSON"], json!("x")),
        (
            with("missing polygon", &format!(r#""alpha": 0.25, {v}"#)),
            vec!["missing field `polygon`"],
            json!("missing polygon"),
        ),
        (with("missing view", &format!(r#""alpha": 0.25, {p}"#)), vec!["missing field `view`"], json!("missing view")),
        (good(r#", "colour": "red""#).replace(r#""x""#, r#""extra""#), vec!["unknown field `colour`"], json!("extra")),
        (
            with("dup", &format!(r#""alpha": 0.25, "alpha": 0.5, {v}, {p}"#)),
            vec!["duplicate field `alpha`"],
            json!("dup"),
        ),
        (
            with("both", &format!(r#""alpha": 0.25, "roughness": 0.5, {v}, {p}"#)),
            vec!["`alpha`", "`roughness`"],
            json!("both"),
        ),
        (with("neither", &format!("{v}, {p}")), vec!["`alpha`", "`roughness`"], json!("neither")),
        (with("alpha 0", &format!(r#""alpha": 0, {v}, {p}"#)), vec!["field `alpha`"], json!("alpha 0")),
        (with("alpha big", &format!(r#""alpha": 1.5, {v}, {p}"#)), vec!["field `alpha`"], json!("alpha big")),
        (with("alpha small", &format!(r#""alpha": 5e-5, {v}, {p}"#)), vec!["field `alpha`"], json!("alpha small")),
        (
            with("alpha str", &format!(r#""alpha": "0.25", {v}, {p}"#)),
            vec!["field `alpha`", "number"],
            json!("alpha str"),
        ),
        (with("alpha NaN", &format!(r#""alpha": NaN, {v}, {p}"#)), vec!["field `alpha`"], json!("alpha NaN")),
        (with("alpha 'NaN'", &format!(r#""alpha": "NaN", {v}, {p}"#)), vec!["field `alpha`"], json!("alpha 'NaN'")),
        (
            with("alpha null", &format!(r#""alpha": null, {v}, {p}"#)),
            vec!["field `alpha`", "null"],
            json!("alpha null"),
        ),
        (with("r small", &format!(r#""roughness": 0.005, {v}, {p}"#)), vec!["field `roughness`"], json!("r small")),
        (with("r big", &format!(r#""roughness": 1.01, {v}, {p}"#)), vec!["field `roughness`"], json!("r big")),
        (with("f0 neg", &format!(r#""alpha": 0.25, "f0": -0.1, {v}, {p}"#)), vec!["field `f0`"], json!("f0 neg")),
        (with("f0 big", &format!(r#""alpha": 0.25, "f0": 1.5, {v}, {p}"#)), vec!["field `f0`"], json!("f0 big")),
        (
            with("view zero", &format!(r#""alpha": 0.25, "view": [0, 0, 0], {p}"#)),
            vec!["field `view`", "zero"],
            json!("view zero"),
        ),
        (
            with("view below", &format!(r#""alpha": 0.25, "view": [1, 0, -0.2], {p}"#)),
            vec!["field `view`", "horizon"],
            json!("view below"),
        ),
        (
            with("view grazing", &format!(r#""alpha": 0.25, "view": [1, 0, 0], {p}"#)),
            vec!["field `view`", "horizon"],
            json!("view grazing"),
        ),
        (
            with("view 2", &format!(r#""alpha": 0.25, "view": [1, 0], {p}"#)),
            vec!["field `view`", "3 numbers"],
            json!("view 2"),
        ),
        (
            with("view str", &format!(r#""alpha": 0.25, "view": "up", {p}"#)),
            vec!["field `view`", "3 numbers"],
            json!("view str"),
        ),
        (
            with("view NaN", &format!(r#""alpha": 0.25, "view": [1, "NaN", 2], {p}"#)),
            vec!["field `view`", "element 1 is the string \"NaN\""],
            json!("view NaN"),
        ),
        (
            with("view inf", &format!(r#""alpha": 0.25, "view": [0, 0, Infinity], {p}"#)),
            vec!["field `view`"],
            json!("view inf"),
        ),
        (
            with("view 1e999", &format!(r#""alpha": 0.25, "view": [0, 0, 1e999], {p}"#)),
            vec!["field `view`", "out of range"],
            json!("view 1e999"),
        ),
        (
            format!(r#"{{"alpha": -1e999, {v}, {p}, "id": "id after 1e999"}}"#),
            vec!["field `alpha`", "out of range"],
            json!("id after 1e999"),
        ),
        (format!(r#"{{"id": 1e999, "alpha": 0.25, {v}, {p}}}"#), vec!["field `id`", "out of range"], json!(null)),
        (
            with("poly 2", &format!(r#""alpha": 0.25, {v}, "polygon": [[0, 0, 1], [1, 0, 1]]"#)),
            vec!["field `polygon`", "2 vertices"],
            json!("poly 2"),
        ),
        (
            with("poly 0", &format!(r#""alpha": 0.25, {v}, "polygon": []"#)),
            vec!["field `polygon`", "0 vertices"],
            json!("poly 0"),
        ),
        (
            with("poly obj", &format!(r#""alpha": 0.25, {v}, "polygon": {{"a": 1}}"#)),
            vec!["field `polygon`"],
            json!("poly obj"),
        ),
        (
            with("poly vertex", &format!(r#""alpha": 0.25, {v}, "polygon": [[0, 0, 1], [1, 0], [1, 1, 1]]"#)),
            vec!["field `polygon`", "vertex 1", "3 numbers"],
            json!("poly vertex"),
        ),
        (
            with(
                "non-planar",
                &format!(r#""alpha": 0.25, {v}, "polygon": [[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1.5]]"#),
            ),
            vec!["field `polygon`", "not planar", "vertex"],
            json!("non-planar"),
        ),
        (
            with("collinear", &format!(r#""alpha": 0.25, {v}, "polygon": [[0, 0, 1], [1, 0, 1], [2, 0, 1]]"#)),
            vec!["field `polygon`", "degenerate"],
            json!("collinear"),
        ),
        (
            with(
                "at origin",
                &format!(r#""alpha": 0.25, {v}, "polygon": [[1, 0, 1], [0, 1, 1], [0, 0, 0], [1, 1, 1]]"#),
            ),
            vec!["field `polygon`", "vertex 2", "shading point"],
            json!("at origin"),
        ),
        (
            with("poly 1e999", &format!(r#""alpha": 0.25, {v}, "polygon": [[1, 0, 1], [0, 1, 1], [-1e999, 0, 1]]"#)),
            vec!["field `polygon`", "out of range"],
            json!("poly 1e999"),
        ),
        (
            with("two-sided", &format!(r#""alpha": 0.25, {v}, {p}, "two_sided": "yes""#)),
            vec!["field `two_sided`"],
            json!("two-sided"),
        ),
        (
            with("normal zero", &format!(r#""alpha": 0.25, {v}, {p}, "normal": [0, 0, 0]"#)),
            vec!["field `normal`"],
            json!("normal zero"),
        ),
        (
            with("normal flips view", &format!(r#""alpha": 0.25, {v}, {p}, "normal": [0, 0, -1]"#)),
            vec!["field `view`", "horizon"],
            json!("normal flips view"),
        ),
    ]
}

#[test]
fn bad_lines_give_error_lines_naming_the_field_and_the_rest_is_answered() {
    let cases = bad_cases();
    let good = |i: usize| square_query(json!(format!("good {i}")), &facing_square(), false).to_string();
    let mut input = String::new();
    for (i, (line, _, _)) in cases.iter().enumerate() {
        input += &format!("{}\n{line}\n", good(i));
    }
    input += &format!("{}\n", good(cases.len()));
    let run = eval(&[], input);
    assert_eq!(run.status, 1);
    assert_eq!(run.lines.len(), 2 * cases.len() + 1, "{:#?}", run.lines);
    for (i, (line, expected, id)) in cases.iter().enumerate() {
        let good_answer = &run.lines[2 * i];
        assert_eq!(good_answer["id"], json!(format!("good {i}")));
        assert!(good_answer["specular"].as_f64().is_some_and(f64::is_finite), "{good_answer}");
        let answer = &run.lines[2 * i + 1];
        let message = error(answer);
        for word in expected {
            assert!(message.contains(word), "error for {line:?} is {message:?}, which lacks {word:?}");
        }
        assert_eq!(&answer["id"], id, "id of {line:?}: {answer}");
        assert_eq!(answer.as_object().unwrap().len(), 2, "only id and error: {answer}");
    }
    assert!(run.lines.last().unwrap()["specular"].is_f64());
}

#[test]
fn too_many_vertices_and_invalid_utf8_are_error_lines() {
    let many: Vec<[f64; 3]> =
        (0..17).map(|i| f64::from(i) * 2.0 * PI / 17.0).map(|t| [t.cos(), -t.sin(), 1.0]).collect();
    let mut input = json!({"id": 1, "alpha": 0.3, "view": [0, 0, 1], "polygon": many}).to_string().into_bytes();
    input.extend_from_slice(b"\n{\"id\": \"bytes \xff\xfe\", \"alpha\": 0.3}\n");
    input.extend_from_slice(
        json!({"id": 3, "alpha": 0.3, "view": [0, 0, 1], "polygon": facing_square()}).to_string().as_bytes(),
    );
    let run = eval(&[], input);
    assert_eq!(run.status, 1);
    assert_eq!(run.lines.len(), 3);
    assert!(
        error(&run.lines[0]).contains("field `polygon`") && error(&run.lines[0]).contains("17 vertices"),
        "{}",
        run.lines[0]
    );
    assert!(error(&run.lines[1]).contains("UTF-8"), "{}", run.lines[1]);
    assert!(run.lines[2]["specular"].is_f64(), "last line (no final newline) answered: {}", run.lines[2]);
}

#[test]
fn good_lines_only_exit_zero_and_blank_lines_are_skipped() {
    let q = |id: u32| square_query(json!(id), &facing_square(), false).to_string();
    let input = format!("\n{}\r\n   \n\t\n{}\n\n{}\r\n\n", q(1), q(2), q(3));
    let run = eval(&[], input);
    assert_eq!(run.status, 0, "{:?} {}", run.lines, run.stderr);
    let ids: Vec<_> = run.lines.iter().map(|a| a["id"].clone()).collect();
    assert_eq!(ids, [json!(1), json!(2), json!(3)]);
    let empty = eval(&[], "");
    assert_eq!((empty.status, empty.lines.len()), (0, 0));
}

#[test]
fn reference_adds_ground_truth_that_agrees_with_the_ltc() {
    // Moderately rough (roughness 0.5), the light in the mirror direction and straight above.
    let mirror: Vec<[f64; 3]> = facing_square().iter().map(|p| [p[0] - 1.0, p[1], p[2]]).collect();
    let view30 = [0.5, 0.0, 0.75f64.sqrt()];
    let queries = [
        json!({"id": "mirror", "roughness": 0.5, "view": view30, "polygon": mirror}),
        json!({"id": "overhead", "roughness": 0.5, "f0": 0.5, "view": [0, 0, 1], "polygon": facing_square()}),
        json!({"id": "back", "roughness": 0.5, "view": view30, "polygon": reversed(&mirror)}),
    ];
    let run = eval(&["--reference"], jsonl(&queries));
    assert_eq!(run.status, 0, "{:?} {}", run.lines, run.stderr);
    for answer in &run.lines[..2] {
        let (s, s_ref, s_err) = (num(answer, "specular"), num(answer, "specular_ref"), num(answer, "specular_stderr"));
        let (d, d_ref, d_err) = (num(answer, "diffuse"), num(answer, "diffuse_ref"), num(answer, "diffuse_stderr"));
        assert!(s_err > 0.0 && d_err > 0.0, "{answer}");
        // The LTC is a fitted approximation of the GGX lobe, not the lobe: with the shipped
        // table it is off by up to about 2% for such lights (1.8% overhead at normal
        // incidence, 0.3% for the 30-degree mirror case), far beyond 5 standard errors at
        // 65536 samples (about 0.2%). 3% of the reference absorbs that fitting error while a
        // real defect (Fresnel, frame, azimuth or winding mistakes) moves it by far more.
        assert!(
            (s - s_ref).abs() <= 5.0 * s_err + 0.03 * s_ref,
            "specular {s} vs reference {s_ref} +- {s_err}: {answer}"
        );
        // The diffuse term is exact (closed form), so only the Monte Carlo error remains.
        assert!((d - d_ref).abs() <= 5.0 * d_err + 1e-9, "diffuse {d} vs reference {d_ref} +- {d_err}: {answer}");
    }
    let back = &run.lines[2];
    for field in ["specular", "specular_ref", "specular_stderr", "diffuse", "diffuse_ref", "diffuse_stderr"] {
        assert_eq!(num(back, field), 0.0, "{field} of a light seen from behind: {back}");
    }
    let plain = eval(&[], jsonl(&queries));
    for (with_ref, without) in run.lines.iter().zip(&plain.lines) {
        assert_eq!(with_ref["specular"], without["specular"]);
        assert!(without.get("specular_ref").is_none());
    }
}

#[test]
fn reference_is_deterministic_per_line_and_independent_of_threads() {
    let queries: Vec<Value> = (0..24)
        .map(|i| {
            let x = f64::from(i) * 0.1 - 1.2;
            json!({"id": i, "roughness": 0.6, "view": [0.4, 0.1, 0.9], "polygon": facing_square().iter().map(|p| [p[0] + x, p[1], p[2]]).collect::<Vec<_>>()})
        })
        .collect();
    let input = jsonl(&queries);
    let args = ["--reference", "--samples", "2048", "--seed", "7"];
    let one = eval_with_env(&args, &[("RAYON_NUM_THREADS", "1")], input.clone());
    let four = eval_with_env(&args, &[("RAYON_NUM_THREADS", "4")], input.clone());
    assert_eq!(one.status, 0, "{}", one.stderr);
    assert_eq!(one.lines, four.lines);
    let other_seed = eval(&["--reference", "--samples", "2048", "--seed", "8"], input.clone());
    assert_ne!(one.lines[0]["specular_ref"], other_seed.lines[0]["specular_ref"]);
    // Lines with equal queries get different seeds.
    let same = jsonl(&[queries[5].clone(), queries[5].clone()]);
    let twice = eval(&args, same);
    assert_ne!(twice.lines[0]["specular_ref"], twice.lines[1]["specular_ref"]);
    // --samples without --reference, or under 2 samples, is a usage error.
    assert_ne!(eval(&["--samples", "100"], input.clone()).status, 0);
    assert_ne!(eval(&["--reference", "--samples", "1"], input).status, 0);
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("eval-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn table_option_reads_tables_and_rejects_bad_files() {
    let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../polylight/tables/ggx_64.pltc");
    let bytes = std::fs::read(&shipped).expect("the shipped table");
    let input = jsonl(&[square_query(json!(1), &facing_square(), false)]);
    let default = eval(&[], input.clone());
    let same = eval(&["--table", shipped.to_str().unwrap()], input.clone());
    assert_eq!(same.status, 0, "{}", same.stderr);
    assert_eq!(same.lines, default.lines);

    let missing = scratch("no-such-table.pltc");
    let run = eval(&["--table", missing.to_str().unwrap()], input.clone());
    assert_ne!(run.status, 0);
    assert!(run.lines.is_empty());
    assert!(run.stderr.contains("--table") && run.stderr.contains("no-such-table.pltc"), "{}", run.stderr);

    let mut flipped = bytes.clone();
    let last = flipped.len() - 3;
    flipped[last] ^= 0x40;
    let corrupt = scratch("corrupt.pltc");
    std::fs::write(&corrupt, &flipped).unwrap();
    let run = eval(&["--table", corrupt.to_str().unwrap()], input.clone());
    assert_ne!(run.status, 0);
    assert!(run.lines.is_empty());
    assert!(run.stderr.contains("corrupt.pltc") && run.stderr.contains("corrupt"), "{}", run.stderr);

    let junk = scratch("junk.pltc");
    std::fs::write(&junk, b"this is not a table at all, just some text that is long enough").unwrap();
    let run = eval(&["--table", junk.to_str().unwrap()], input.clone());
    assert_ne!(run.status, 0);
    assert!(run.stderr.contains("not a polylight table"), "{}", run.stderr);

    let truncated = scratch("truncated.pltc");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let run = eval(&["--table", truncated.to_str().unwrap()], input);
    assert_ne!(run.status, 0);
    assert!(run.stderr.contains("truncated"), "{}", run.stderr);
}

#[test]
fn a_hundred_thousand_queries_come_back_in_order() {
    const N: u32 = 100_000;
    let mut input = String::with_capacity(N as usize * 150);
    for i in 0..N {
        let t = f64::from(i);
        let (theta, phi) = ((t * 0.618).fract() * 1.5, (t * 0.377).fract() * 2.0 * PI);
        let (cx, cy, h) = ((t * 0.123).fract() * 2.0 - 1.0, (t * 0.571).fract() * 2.0 - 1.0, 0.3 + (t * 0.77).fract());
        input += &format!(
            r#"{{"id":{i},"roughness":{r},"f0":{f0},"view":[{vx},{vy},{vz}],"polygon":[[{x0},{y0},{h}],[{x0},{y1},{h}],[{x1},{y1},{h}],[{x1},{y0},{h}]],"two_sided":{ts}}}"#,
            r = 0.05 + (t * 0.911).fract() * 0.95,
            f0 = (t * 0.29).fract(),
            vx = theta.sin() * phi.cos(),
            vy = theta.sin() * phi.sin(),
            vz = theta.cos(),
            x0 = cx - 0.4,
            x1 = cx + 0.4,
            y0 = cy - 0.3,
            y1 = cy + 0.3,
            ts = i % 3 == 0,
        );
        input.push('\n');
    }
    let run = eval(&[], input);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.lines.len(), N as usize);
    for (i, answer) in run.lines.iter().enumerate() {
        assert_eq!(answer["id"], json!(i), "line {i}");
        assert!(num(answer, "specular") >= 0.0 && num(answer, "diffuse") > 0.0, "{answer}");
    }
}

#[test]
fn help_documents_the_format() {
    let output = Command::new(env!("CARGO_BIN_EXE_polylight")).args(["eval", "--help"]).output().unwrap();
    assert!(output.status.success());
    let help = String::from_utf8(output.stdout).unwrap();
    for word in [
        "JSON Lines",
        "blank",
        "alpha",
        "roughness",
        "f0",
        "view",
        "polygon",
        "two_sided",
        "normal",
        "specular",
        "diffuse",
        "error",
        "--reference",
        "--samples",
        "--seed",
        "--table",
        "specular_ref",
        "diffuse_stderr",
    ] {
        assert!(help.contains(word), "help lacks {word:?}:\n{help}");
    }
}

/// A small light near the mirror direction of an 82-degree view, f0 = 0.04: the table's split
/// gives it the lobe's average Fresnel weight, several times too small there; `--fresnel
/// per-light` must land much nearer the Monte Carlo reference. Shapes and textures are refused
/// by name in that mode.
#[test]
fn per_light_fresnel_is_nearer_the_reference_at_grazing_views() {
    let theta = 82f64.to_radians();
    let view = [theta.sin(), 0.0, theta.cos()];
    // A 0.2 x 0.2 square 1 away toward elevation 12 degrees on the mirror side, facing the origin.
    let e = 12f64.to_radians();
    let c = DVec3::new(-e.cos(), 0.0, e.sin());
    let u = DVec3::Y * 0.1;
    let w = c.cross(DVec3::Y).normalize() * 0.1;
    let polygon: Vec<[f64; 3]> = [c - u - w, c + u - w, c + u + w, c - u + w].iter().map(|p| p.to_array()).collect();
    let query = json!({ "alpha": 0.3, "f0": 0.04, "view": view, "polygon": polygon, "two_sided": true });
    let args = ["--reference", "--samples", "262144"];
    let split = eval(&args, jsonl(std::slice::from_ref(&query)));
    let per_light = eval(&[&args[..], &["--fresnel", "per-light"]].concat(), jsonl(&[query]));
    assert_eq!((split.status, per_light.status), (0, 0), "{} {}", split.stderr, per_light.stderr);
    let (s, p) = (&split.lines[0], &per_light.lines[0]);
    let reference = num(s, "specular_ref");
    assert!(num(s, "specular_stderr") < 0.01 * reference, "noisy reference: {s}");
    assert_eq!(num(s, "diffuse"), num(p, "diffuse"), "the diffuse must not change");
    let (split_error, per_light_error) =
        ((num(s, "specular") / reference - 1.0).abs(), (num(p, "specular") / reference - 1.0).abs());
    println!("split error {split_error:.3}, per-light error {per_light_error:.3}");
    assert!(per_light_error < 0.5 * split_error, "split {s} per-light {p}");

    let sphere = json!({ "alpha": 0.3, "view": view, "shape": "sphere", "center": [0.0, 0.0, 3.0], "radius": 1.0 });
    let textured = json!({ "alpha": 0.3, "view": view, "polygon": facing_square(), "texture": "any.png" });
    let refused = eval(&["--fresnel", "per-light"], jsonl(&[sphere, textured]));
    assert_eq!(refused.status, 1);
    assert!(error(&refused.lines[0]).contains("field `shape`"), "{}", refused.lines[0]);
    assert!(error(&refused.lines[1]).contains("field `texture`: --fresnel per-light"), "{}", refused.lines[1]);
}

/// A small light beside the lobe (azimuth 90 degrees, elevation 30) of a 70-degree view, alpha
/// 0.3, f0 = 1 so Fresnel plays no part: the table's LTC is 68% off there (measured), `--lobe
/// per-light` must land much nearer the Monte Carlo reference. Shapes are refused by name.
#[test]
fn per_light_lobe_is_nearer_the_reference_beside_the_lobe() {
    let theta = 70f64.to_radians();
    let view = [theta.sin(), 0.0, theta.cos()];
    let e = 30f64.to_radians();
    let c = DVec3::new(0.0, e.cos(), e.sin());
    let u = DVec3::X * 0.1;
    let w = c.cross(DVec3::X).normalize() * 0.1;
    let polygon: Vec<[f64; 3]> = [c - u - w, c + u - w, c + u + w, c - u + w].iter().map(|p| p.to_array()).collect();
    let query = json!({ "alpha": 0.3, "f0": 1.0, "view": view, "polygon": polygon, "two_sided": true });
    let args = ["--reference", "--samples", "262144"];
    let ltc = eval(&args, jsonl(std::slice::from_ref(&query)));
    let per_light = eval(&[&args[..], &["--lobe", "per-light"]].concat(), jsonl(&[query]));
    assert_eq!((ltc.status, per_light.status), (0, 0), "{} {}", ltc.stderr, per_light.stderr);
    let (l, p) = (&ltc.lines[0], &per_light.lines[0]);
    let reference = num(l, "specular_ref");
    assert!(num(l, "specular_stderr") < 0.01 * reference, "noisy reference: {l}");
    assert_eq!(num(l, "diffuse"), num(p, "diffuse"), "the diffuse must not change");
    let (ltc_error, per_light_error) =
        ((num(l, "specular") / reference - 1.0).abs(), (num(p, "specular") / reference - 1.0).abs());
    println!("LTC error {ltc_error:.3}, per-light lobe error {per_light_error:.3}");
    assert!(ltc_error > 0.3, "the LTC alone is already near: {l}");
    assert!(per_light_error < 0.25 * ltc_error, "LTC {l} per-light lobe {p}");

    let sphere = json!({ "alpha": 0.3, "view": view, "shape": "sphere", "center": [0.0, 0.0, 3.0], "radius": 1.0 });
    let textured = json!({ "alpha": 0.3, "view": view, "polygon": facing_square(), "texture": "any.png" });
    let refused = eval(&["--lobe", "per-light"], jsonl(&[sphere.clone(), textured]));
    assert_eq!(refused.status, 1);
    assert!(error(&refused.lines[0]).contains("field `shape`: --lobe per-light shades"), "{}", refused.lines[0]);
    assert!(error(&refused.lines[1]).contains("field `texture`: --lobe per-light shades"), "{}", refused.lines[1]);
    let both = eval(&["--fresnel", "per-light", "--lobe", "per-light"], jsonl(&[sphere]));
    assert!(error(&both.lines[0]).contains("--fresnel per-light and --lobe per-light shade"), "{}", both.lines[0]);
}

/// A client that writes one query and waits for its answer (stdin kept open) gets it: each
/// answer is written and flushed once its line is read, not held for a batch or end of input.
#[test]
fn each_answer_comes_while_stdin_stays_open() {
    use std::io::{BufRead, BufReader};
    let mut child = Command::new(env!("CARGO_BIN_EXE_polylight"))
        .arg("eval")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start polylight");
    let mut stdin = child.stdin.take().expect("stdin");
    let (sender, receiver) = std::sync::mpsc::channel();
    let stdout = child.stdout.take().expect("stdout");
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            if sender.send(line.expect("stdout")).is_err() {
                return;
            }
        }
    });
    for id in 0..3 {
        let query = json!({"id": id, "roughness": 0.5, "view": [0, 0, 1], "two_sided": true,
            "polygon": [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]]});
        writeln!(stdin, "{query}").unwrap();
        stdin.flush().unwrap();
        let answer = receiver.recv_timeout(std::time::Duration::from_secs(60)).unwrap_or_else(|e| {
            let _ = child.kill();
            panic!("no answer to query {id} within 60 s while stdin is open: {e}")
        });
        let answer: Value = serde_json::from_str(&answer).unwrap();
        assert_eq!(answer["id"], id, "{answer}");
        assert!(num(&answer, "specular") > 0.0, "{answer}");
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
}

/// A line longer than the limit is answered with an error naming the limit (its id recovered
/// when it comes first); the lines around it are answered as usual.
#[test]
fn an_overlong_line_is_an_error_and_the_next_line_is_answered() {
    let good = json!({"id": "after", "roughness": 0.5, "view": [0, 0, 1],
        "polygon": [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]]});
    let long = format!("{{\"id\": \"long\", \"pad\": \"{}\"}}\n", "x".repeat(2 << 20));
    let run = eval(&[], format!("{long}{good}\n"));
    assert_eq!(run.lines.len(), 2, "{:?}", run.lines);
    let error = run.lines[0]["error"].as_str().expect("an error");
    assert!(error.contains("line 1 is longer than the 1048576 bytes"), "{error}");
    assert_eq!(run.lines[0]["id"], "long");
    assert_eq!(run.lines[1]["id"], "after");
    assert!(run.lines[1]["specular"].is_number(), "{}", run.lines[1]);
    assert_eq!(run.status, 1, "an error line makes the exit status 1");
}
