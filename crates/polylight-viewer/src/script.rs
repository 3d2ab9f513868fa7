//! Scripted input (`polylight view --script FILE`): one command per line, run in order, one
//! step per presented frame, so that tests and demos drive the real event path.
//!
//! ```text
//! # comments and blank lines are skipped
//! frames 3                     # present 3 frames
//! drag left 640 360 700 380    # press, move in 8 steps, release (add ctrl or shift)
//! click 640 400                # left click (selects)
//! scroll 2 [ctrl]              # wheel steps
//! key r                        # a key, as typed in the window (see `crate::app` keys)
//! orbit 40 -10 | pan 10 5 | zoom 1 | reset-camera
//! select-light 1 | select-object 2 | select-shape-light 0 | deselect
//! light-radius 0.1 | tube-end 1 0 2 0 | tube-caps true | disk-normal 0 -1 0   # shape lights
//! move-light 0.5 0 0 | rotate-light 0 1 0 30 | scale-light 1.2 | light-sides 5
//! light-vertex 0 0.2 0.9 | light-color 1 0.5 0.2 | light-intensity 8 | two-sided true
//! roughness 0.3 | metallic 1 | base-color 0.9 0.9 0.9 | exposure -1
//! mode ltc|reference|difference | clipping exact|sphere | shading gpu|cpu
//! specular table|per-light     # polygon lights' specular (with exact clipping)
//! wait-samples 16              # until the reference holds 16 samples per pixel
//! screenshot out.png | save-scene edited.toml
//! window-shot win.png          # the next frame as the window shows it, panel included
//! bench 60                     # re-render LTC for 60 frames, print the frame time
//! bench-drag 60               # the same, the selected light moved back and forth each frame
//! bench-orbit 60              # the same, the camera orbited back and forth (rays cast again)
//! quit
//! ```

use crate::controls::{Button, Modifiers};
use crate::session::{Action, Clipping, LtcBackend, Mode, Selection};
use glam::DVec3;
use std::path::PathBuf;

/// One scripted step.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Present this many frames.
    Frames(u32),
    /// A session action, as the panel would send it.
    Act(Action),
    /// Cursor to `(x, y)`.
    MouseMove(f64, f64),
    /// Button down at the cursor.
    MouseDown(Button, Modifiers),
    /// Button up.
    MouseUp(Button),
    /// Wheel steps.
    Scroll(f64, Modifiers),
    /// A key by name (`r`, `1`, `tab`, ...).
    Key(String),
    /// Wait until the reference holds this many samples per pixel.
    WaitSamples(u32),
    /// Save the view as a PNG.
    Screenshot(PathBuf),
    /// Save the next frame as the window shows it (panel included) as a PNG.
    WindowShot(PathBuf),
    /// Save the scene as TOML.
    SaveScene(PathBuf),
    /// Re-render LTC for this many frames and print the mean frame time.
    Bench(u32),
    /// Move the selected light back and forth for this many frames (each one a re-render)
    /// and print the mean frame time.
    BenchDrag(u32),
    /// Orbit the camera back and forth for this many frames (each one casts every ray again)
    /// and print the mean frame time.
    BenchOrbit(u32),
    /// Close the viewer.
    Quit,
}

/// A script line that could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScriptError {
    /// The script's name.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Parses a whole script; `name` is used in errors.
pub fn parse(text: &str, name: &str) -> Result<Vec<Step>, ScriptError> {
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        parse_line(line, &mut steps).map_err(|message| ScriptError { file: name.to_owned(), line: i + 1, message })?;
    }
    Ok(steps)
}

fn parse_line(line: &str, steps: &mut Vec<Step>) -> Result<(), String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let (cmd, args) = (words[0], &words[1..]);
    let nums = |n: usize| -> Result<Vec<f64>, String> {
        let values: Vec<f64> = args
            .iter()
            .take(n)
            .map(|a| {
                a.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("`{a}` is not a finite number"))
            })
            .collect::<Result<_, _>>()?;
        if values.len() < n {
            return Err(format!("`{cmd}` needs {n} numbers, got {}", values.len()));
        }
        Ok(values)
    };
    let count = |what: &str| -> Result<u32, String> {
        args.first()
            .and_then(|a| a.parse::<u32>().ok())
            .ok_or_else(|| format!("`{cmd}` needs {what} (a whole number >= 0)"))
    };
    let path = || -> Result<PathBuf, String> {
        args.first().map(PathBuf::from).ok_or_else(|| format!("`{cmd}` needs a file path"))
    };
    let modifiers = |from: usize| Modifiers {
        shift: args.iter().skip(from).any(|a| *a == "shift"),
        ctrl: args.iter().skip(from).any(|a| *a == "ctrl"),
    };
    let button = |a: Option<&&str>| match a.copied() {
        Some("left") => Ok(Button::Left),
        Some("right") => Ok(Button::Right),
        other => Err(format!("`{cmd}` needs `left` or `right`, got {other:?}")),
    };
    let v3 = |v: &[f64]| DVec3::new(v[0], v[1], v[2]);
    let act = |a: Action| Step::Act(a);
    let step = match cmd {
        "frames" | "frame" => Step::Frames(count("a frame count")?),
        "wait-samples" => Step::WaitSamples(count("a sample count")?),
        "bench" => Step::Bench(count("a frame count")?.max(1)),
        "bench-drag" => Step::BenchDrag(count("a frame count")?.max(1)),
        "bench-orbit" => Step::BenchOrbit(count("a frame count")?.max(1)),
        "screenshot" => Step::Screenshot(path()?),
        "window-shot" => Step::WindowShot(path()?),
        "save-scene" => Step::SaveScene(path()?),
        "quit" => Step::Quit,
        "key" => Step::Key(args.first().ok_or("`key` needs a key name")?.to_ascii_lowercase()),
        "mouse-move" => {
            let v = nums(2)?;
            Step::MouseMove(v[0], v[1])
        }
        "mouse-down" => Step::MouseDown(button(args.first())?, modifiers(1)),
        "mouse-up" => Step::MouseUp(button(args.first())?),
        "scroll" => Step::Scroll(nums(1)?[0], modifiers(1)),
        "click" => {
            let v = nums(2)?;
            steps.extend([
                Step::MouseMove(v[0], v[1]),
                Step::MouseDown(Button::Left, Modifiers::default()),
                Step::MouseUp(Button::Left),
            ]);
            return Ok(());
        }
        "drag" => {
            let b = button(args.first())?;
            let v: Vec<f64> = args
                .iter()
                .skip(1)
                .take(4)
                .map(|a| {
                    a.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| format!("`{a}` is not a finite number"))
                })
                .collect::<Result<_, _>>()?;
            if v.len() < 4 {
                return Err("`drag` needs a button and x0 y0 x1 y1".into());
            }
            steps.push(Step::MouseMove(v[0], v[1]));
            steps.push(Step::MouseDown(b, modifiers(5)));
            // In steps, as a hand would, so each move is one frame's worth of drag.
            const STEPS: usize = 8;
            for k in 1..=STEPS {
                let f = k as f64 / STEPS as f64;
                steps.push(Step::MouseMove(v[0] + (v[2] - v[0]) * f, v[1] + (v[3] - v[1]) * f));
            }
            steps.push(Step::MouseUp(b));
            return Ok(());
        }
        "orbit" => {
            let v = nums(2)?;
            act(Action::Orbit(v[0], v[1]))
        }
        "pan" => {
            let v = nums(2)?;
            act(Action::Pan(v[0], v[1]))
        }
        "zoom" => act(Action::Zoom(nums(1)?[0])),
        "reset-camera" => act(Action::ResetCamera),
        "select-light" => act(Action::Select(Some(Selection::Light(count("a light index")? as usize)))),
        "select-object" => act(Action::Select(Some(Selection::Object(count("an object index")? as usize)))),
        "select-shape-light" => {
            act(Action::Select(Some(Selection::ShapeLight(count("a shape light index")? as usize))))
        }
        "light-radius" => act(Action::LightRadius(nums(1)?[0])),
        "tube-end" => {
            let v = nums(4)?;
            if !(v[0] == 0.0 || v[0] == 1.0) {
                return Err(format!("`tube-end` needs endpoint 0 or 1, got {}", v[0]));
            }
            act(Action::TubeEnd(v[0] as usize, DVec3::new(v[1], v[2], v[3])))
        }
        "tube-caps" => match args.first().copied() {
            Some("true" | "on") => act(Action::TubeCaps(true)),
            Some("false" | "off") => act(Action::TubeCaps(false)),
            other => return Err(format!("`tube-caps` needs true or false, got {other:?}")),
        },
        "disk-normal" => act(Action::DiskNormal(v3(&nums(3)?))),
        "deselect" => act(Action::Select(None)),
        "move-light" => act(Action::MoveLight(v3(&nums(3)?))),
        "rotate-light" => {
            let v = nums(4)?;
            act(Action::RotateLight(v3(&v), v[3]))
        }
        "scale-light" => act(Action::ScaleLight(nums(1)?[0])),
        "light-sides" => act(Action::LightSides(count("a vertex count")? as usize)),
        "light-vertex" => {
            let v = nums(3)?;
            if v[0] < 0.0 || v[0].fract() != 0.0 {
                return Err(format!("`light-vertex` needs a vertex index, got {}", v[0]));
            }
            act(Action::LightVertex(v[0] as usize, [v[1], v[2]]))
        }
        "light-color" => act(Action::LightColor(v3(&nums(3)?))),
        "light-intensity" => act(Action::LightIntensity(nums(1)?[0])),
        "two-sided" => match args.first().copied() {
            Some("true" | "on") => act(Action::TwoSided(true)),
            Some("false" | "off") => act(Action::TwoSided(false)),
            other => return Err(format!("`two-sided` needs true or false, got {other:?}")),
        },
        "roughness" => act(Action::Roughness(nums(1)?[0])),
        "metallic" => act(Action::Metallic(nums(1)?[0])),
        "base-color" => act(Action::BaseColor(v3(&nums(3)?))),
        "exposure" => act(Action::Exposure(nums(1)?[0])),
        "mode" => act(Action::SetMode(match args.first().copied() {
            Some("ltc") => Mode::Ltc,
            Some("reference") => Mode::Reference,
            Some("difference") => Mode::Difference,
            other => return Err(format!("`mode` needs ltc, reference or difference, got {other:?}")),
        })),
        "clipping" => act(Action::SetClipping(match args.first().copied() {
            Some("exact") => Clipping::Exact,
            Some("sphere") => Clipping::Sphere,
            other => return Err(format!("`clipping` needs exact or sphere, got {other:?}")),
        })),
        "specular" => act(Action::SetSpecular(match args.first().copied() {
            Some("table") => polylight::SpecularMode::TABLE,
            Some("per-light") => polylight::SpecularMode::PER_LIGHT,
            other => return Err(format!("`specular` needs table or per-light, got {other:?}")),
        })),
        "shading" => act(Action::SetBackend(match args.first().copied() {
            Some("gpu") => LtcBackend::Gpu,
            Some("cpu") => LtcBackend::Cpu,
            other => return Err(format!("`shading` needs gpu or cpu, got {other:?}")),
        })),
        other => return Err(format!("unknown command `{other}`")),
    };
    steps.push(step);
    Ok(())
}
