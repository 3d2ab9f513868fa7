//! The egui side: the control panel, the frame-time overlay and the light outlines. It only
//! reads the [`Session`] and returns [`Action`]s (and file requests) for the app to apply.

use crate::light_edit::{centroid, plane_coordinates};
use crate::session::{Action, Clipping, LtcBackend, Mode, Selection, Session};
use crate::shape_edit;
use glam::DVec3;
use polylight::shape::Shape;
use polylight_render::{ObjectShape, ShapeLight};

/// What the overlay shows.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Mean time of the recent frames (ms), start of one redraw to the next.
    pub frame_ms: f64,
    /// The last LTC render (ms), 0 when none was needed.
    pub ltc_ms: f64,
    /// The GPU adapter's name and backend.
    pub adapter: String,
    /// What shaded the last LTC frame.
    pub ltc_on: &'static str,
    /// What put the last frame's view into the window: "host bytes" (a CPU-shaded LTC view
    /// tonemapped on the host, [`crate::finished_frame`]) or "the present pass".
    pub presented_by: &'static str,
    /// Samples per pixel of the reference shown (0: none yet).
    pub reference_samples: u32,
    /// Mean relative error LTC vs reference (the difference mode's mean), if known.
    pub mean_relative_error: Option<f64>,
    /// The reference's mean relative standard error.
    pub reference_stderr: Option<f64>,
}

/// Panel state that is not part of the session.
#[derive(Clone, Debug)]
pub struct PanelState {
    /// Where "Screenshot" writes.
    pub screenshot_path: String,
    /// Where "Save scene" writes.
    pub scene_path: String,
    /// Top of the heat map's scale (relative error).
    pub heat_max: f64,
    /// The last message (saved files, refused edits).
    pub status: String,
    /// `H`: nothing drawn over the view (panel, overlay and outlines hidden).
    pub hidden: bool,
}

/// Requests from the panel besides session actions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Request {
    /// Save a screenshot to the panel's path.
    Screenshot,
    /// Save the scene to the panel's path.
    SaveScene,
}

/// Draws everything for one frame; `view` is the view size in pixels.
pub fn ui(
    ctx: &egui::Context,
    session: &Session,
    state: &mut PanelState,
    stats: &Stats,
    view: (f64, f64),
) -> (Vec<Action>, Vec<Request>) {
    let mut actions = Vec::new();
    let mut requests = Vec::new();
    if state.hidden {
        return (actions, requests);
    }
    outlines(ctx, session, view);
    overlay(ctx, session, stats);
    egui::Window::new("polylight").anchor(egui::Align2::RIGHT_TOP, [-8.0, 8.0]).default_width(260.0).show(ctx, |ui| {
        egui::ScrollArea::vertical().max_height(view.1 as f32 - 60.0).show(ui, |ui| {
            view_section(ui, session, state, &mut actions);
            ui.separator();
            light_section(ui, session, &mut actions);
            ui.separator();
            object_section(ui, session, &mut actions);
            ui.separator();
            ui.horizontal(|ui| {
                if ui.button("Screenshot").clicked() {
                    requests.push(Request::Screenshot);
                }
                ui.text_edit_singleline(&mut state.screenshot_path);
            });
            ui.horizontal(|ui| {
                if ui.button("Save scene").clicked() {
                    requests.push(Request::SaveScene);
                }
                ui.text_edit_singleline(&mut state.scene_path);
            });
            if !state.status.is_empty() {
                ui.label(&state.status);
            }
            ui.small("Drag: orbit · right/shift drag: pan · wheel: zoom · click: select · ctrl+drag: move light · ctrl+right drag: rotate · ctrl+wheel: scale · R reset · 1/2/3 modes · H hide the panel · P screenshot · ctrl+S save");
        });
    });
    (actions, requests)
}

fn overlay(ctx: &egui::Context, session: &Session, stats: &Stats) {
    egui::Area::new(egui::Id::unique("polylight frame time")).anchor(egui::Align2::LEFT_TOP, [8.0, 8.0]).show(
        ctx,
        |ui| {
            egui::Frame::new().fill(egui::Color32::from_black_alpha(160)).inner_margin(6.0).show(ui, |ui| {
                let fps = if stats.frame_ms > 0.0 { 1000.0 / stats.frame_ms } else { 0.0 };
                ui.colored_label(
                    egui::Color32::WHITE,
                    format!(
                        "{:.1} ms/frame ({fps:.0} fps), LTC {:.1} ms on {}, shown by {}",
                        stats.frame_ms, stats.ltc_ms, stats.ltc_on, stats.presented_by
                    ),
                );
                ui.colored_label(egui::Color32::WHITE, &stats.adapter);
                let mut line = format!("mode: {}", session.mode.name());
                if session.mode != Mode::Ltc {
                    line += &format!(", reference {} spp", stats.reference_samples);
                    if let Some(e) = stats.reference_stderr {
                        line += &format!(" (noise {:.1}%)", 100.0 * e);
                    }
                }
                if let (Mode::Difference, Some(e)) = (session.mode, stats.mean_relative_error) {
                    line += &format!(", mean error {:.1}%", 100.0 * e);
                }
                ui.colored_label(egui::Color32::WHITE, line);
            });
        },
    );
}

/// Each light's polygon outlined in its colour, the selected one thicker and yellow.
fn outlines(ctx: &egui::Context, session: &Session, view: (f64, f64)) {
    let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::unique("polylight lights")));
    let ppp = f64::from(ctx.pixels_per_point());
    for (i, light) in session.scene.lights.iter().enumerate() {
        let points: Option<Vec<egui::Pos2>> = light
            .vertices
            .iter()
            .map(|v| {
                session.camera.project(*v, view.0, view.1).map(|(x, y)| egui::pos2((x / ppp) as f32, (y / ppp) as f32))
            })
            .collect();
        let Some(points) = points else { continue };
        let selected = session.selection == Some(Selection::Light(i));
        let c = (light.color / light.color.max_element().max(1e-6)).as_vec3() * 255.0;
        let color =
            if selected { egui::Color32::YELLOW } else { egui::Color32::from_rgb(c.x as u8, c.y as u8, c.z as u8) };
        painter.add(egui::Shape::closed_line(points, egui::Stroke::new(if selected { 2.5 } else { 1.0 }, color)));
    }
    let (right, up) = session.camera.basis();
    for (i, light) in session.scene.shape_lights.iter().enumerate() {
        let Some(points) = shape_outline(&light.shape, right, up)
            .into_iter()
            .map(|v| {
                session.camera.project(v, view.0, view.1).map(|(x, y)| egui::pos2((x / ppp) as f32, (y / ppp) as f32))
            })
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        let selected = session.selection == Some(Selection::ShapeLight(i));
        let c = (light.color / light.color.max_element().max(1e-6)).as_vec3() * 255.0;
        let color =
            if selected { egui::Color32::YELLOW } else { egui::Color32::from_rgb(c.x as u8, c.y as u8, c.z as u8) };
        painter.add(egui::Shape::closed_line(points, egui::Stroke::new(if selected { 2.5 } else { 1.0 }, color)));
    }
}

/// A closed world-space outline of a shape light: an ellipse's rim, a sphere's silhouette
/// circle in the camera's plane, a tube's outline seen across its axis.
fn shape_outline(shape: &Shape, right: DVec3, up: DVec3) -> Vec<DVec3> {
    let ring = |c: DVec3, u: DVec3, v: DVec3| -> Vec<DVec3> {
        (0..32)
            .map(|k| {
                let phi = std::f64::consts::TAU * f64::from(k) / 32.0;
                c + u * phi.cos() + v * phi.sin()
            })
            .collect()
    };
    match shape {
        Shape::Ellipse(e) => ring(e.center(), e.axis_u(), e.axis_v()),
        Shape::Sphere(s) => ring(s.center(), right * s.radius(), up * s.radius()),
        Shape::Tube(t) => {
            let axis = (t.p1() - t.p0()).normalize_or_zero();
            let across = axis.cross(right.cross(up)).try_normalize().unwrap_or(up) * t.radius();
            vec![t.p0() - across, t.p1() - across, t.p1() + across, t.p0() + across]
        }
    }
}

fn view_section(ui: &mut egui::Ui, session: &Session, state: &mut PanelState, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        for mode in [Mode::Ltc, Mode::Reference, Mode::Difference] {
            if ui.selectable_label(session.mode == mode, mode.name()).clicked() {
                actions.push(Action::SetMode(mode));
            }
        }
    });
    if session.mode == Mode::Difference {
        ui.add(egui::Slider::new(&mut state.heat_max, 0.01..=1.0).logarithmic(true).text("heat map top (rel. error)"));
    }
    ui.horizontal(|ui| {
        ui.label("clipping:");
        for (clipping, label) in [(Clipping::Exact, "exact"), (Clipping::Sphere, "sphere approx.")] {
            if ui.selectable_label(session.clipping == clipping, label).clicked() {
                actions.push(Action::SetClipping(clipping));
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("specular:");
        let modes = [(polylight::SpecularMode::TABLE, "table"), (polylight::SpecularMode::PER_LIGHT, "per light")];
        for (mode, label) in modes {
            if ui.selectable_label(session.specular == mode, label).clicked() {
                actions.push(Action::SetSpecular(mode));
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("LTC shaded on:");
        for backend in [LtcBackend::Gpu, LtcBackend::Cpu] {
            if ui.selectable_label(session.backend == backend, backend.name()).clicked() {
                actions.push(Action::SetBackend(backend));
            }
        }
    });
    let mut ev = session.camera.camera.exposure_ev;
    if ui.add(egui::Slider::new(&mut ev, -6.0..=6.0).text("exposure (EV)")).changed() {
        actions.push(Action::Exposure(ev));
    }
    if ui.button("Reset camera (R)").clicked() {
        actions.push(Action::ResetCamera);
    }
}

fn drag3(ui: &mut egui::Ui, v: DVec3, speed: f64, range: Option<(f64, f64)>) -> Option<DVec3> {
    let mut a = v.to_array();
    let mut changed = false;
    ui.horizontal(|ui| {
        for x in &mut a {
            let mut d = egui::DragValue::new(x).speed(speed).max_decimals(3);
            if let Some((lo, hi)) = range {
                d = d.range(lo..=hi);
            }
            changed |= ui.add(d).changed();
        }
    });
    changed.then(|| DVec3::from_array(a))
}

fn light_section(ui: &mut egui::Ui, session: &Session, actions: &mut Vec<Action>) {
    ui.label("Lights");
    ui.horizontal_wrapped(|ui| {
        for (i, l) in session.scene.lights.iter().enumerate() {
            let selected = session.selection == Some(Selection::Light(i));
            let textured = if l.texture.is_some() { " (textured)" } else { "" };
            if ui.selectable_label(selected, format!("{i}: {}-gon{textured}", l.vertices.len())).clicked() {
                actions.push(Action::Select((!selected).then_some(Selection::Light(i))));
            }
        }
        for (i, l) in session.scene.shape_lights.iter().enumerate() {
            let selected = session.selection == Some(Selection::ShapeLight(i));
            if ui.selectable_label(selected, format!("s{i}: {}", shape_edit::kind(&l.shape))).clicked() {
                actions.push(Action::Select((!selected).then_some(Selection::ShapeLight(i))));
            }
        }
    });
    if let Some((_, light)) = session.selected_shape_light() {
        shape_light_section(ui, light, actions);
        return;
    }
    let Some((_, light)) = session.selected_light() else { return };
    if let Some(t) = &light.texture {
        ui.label(format!("texture `{}` ({}x{})", t.path, t.texture.width(), t.texture.height()));
    }
    let c = centroid(light);
    ui.label("position (centroid)");
    if let Some(p) = drag3(ui, c, 0.02, None) {
        actions.push(Action::MoveLight(p - c));
    }
    rotate_buttons(ui, actions);
    ui.horizontal(|ui| {
        ui.label("scale:");
        if ui.small_button("×0.9").clicked() {
            actions.push(Action::ScaleLight(0.9));
        }
        if ui.small_button("×1.1").clicked() {
            actions.push(Action::ScaleLight(1.1));
        }
    });
    emission_ui(ui, light.color, light.intensity, actions);
    let mut sides = light.vertices.len();
    if ui.add(egui::Slider::new(&mut sides, 3..=16).text("vertices (regular)")).changed() {
        actions.push(Action::LightSides(sides));
    }
    let mut two = light.two_sided;
    if ui.checkbox(&mut two, "two-sided").changed() {
        actions.push(Action::TwoSided(two));
    }
    egui::CollapsingHeader::new("edit vertices (in the light's plane)").show(ui, |ui| {
        for (k, uv) in plane_coordinates(light).into_iter().enumerate() {
            let mut e = uv;
            let mut changed = false;
            ui.horizontal(|ui| {
                ui.label(format!("{k}"));
                changed |= ui.add(egui::DragValue::new(&mut e[0]).speed(0.01).max_decimals(3)).changed();
                changed |= ui.add(egui::DragValue::new(&mut e[1]).speed(0.01).max_decimals(3)).changed();
            });
            if changed {
                actions.push(Action::LightVertex(k, e));
            }
        }
    });
}

/// Colour and intensity of the selected light (polygon or shape).
fn emission_ui(ui: &mut egui::Ui, color: DVec3, intensity: f64, actions: &mut Vec<Action>) {
    ui.label("colour (linear)");
    if let Some(col) = drag3(ui, color, 0.01, Some((0.0, 100.0))) {
        actions.push(Action::LightColor(col));
    }
    let mut intensity = intensity;
    if ui.add(egui::DragValue::new(&mut intensity).speed(0.05).range(0.0..=1e6).prefix("intensity ")).changed() {
        actions.push(Action::LightIntensity(intensity));
    }
}

/// The selected light's rotate buttons: ±15° about the world x, y and z axes, through its centre.
fn rotate_buttons(ui: &mut egui::Ui, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.label("rotate 15°:");
        for (name, axis) in [("x", DVec3::X), ("y", DVec3::Y), ("z", DVec3::Z)] {
            if ui.small_button(format!("+{name}")).clicked() {
                actions.push(Action::RotateLight(axis, 15.0));
            }
            if ui.small_button(format!("-{name}")).clicked() {
                actions.push(Action::RotateLight(axis, -15.0));
            }
        }
    });
}

/// Move, rotate, scale, radius, tube endpoints and caps, disk normal, colour, intensity and
/// sidedness of a tube, disk, ellipse or sphere light.
fn shape_light_section(ui: &mut egui::Ui, light: &ShapeLight, actions: &mut Vec<Action>) {
    let c = shape_edit::centre(&light.shape);
    ui.label(format!("{} light, position (centre)", shape_edit::kind(&light.shape)));
    if let Some(p) = drag3(ui, c, 0.02, None) {
        actions.push(Action::MoveLight(p - c));
    }
    rotate_buttons(ui, actions);
    let mut r = shape_edit::radius(&light.shape);
    if ui.add(egui::DragValue::new(&mut r).speed(0.005).range(1e-4..=1e4).prefix("radius ")).changed() {
        actions.push(Action::LightRadius(r));
    }
    match &light.shape {
        Shape::Tube(t) => {
            for (end, p) in [(0, t.p0()), (1, t.p1())] {
                ui.label(format!("endpoint p{end}"));
                if let Some(q) = drag3(ui, p, 0.02, None) {
                    actions.push(Action::TubeEnd(end, q));
                }
            }
            let mut caps = t.caps();
            if ui.checkbox(&mut caps, "end caps").changed() {
                actions.push(Action::TubeCaps(caps));
            }
        }
        Shape::Ellipse(e) => {
            if let Some((normal, _)) = shape_edit::disk(e) {
                ui.label("normal (emitting side)");
                if let Some(n) = drag3(ui, normal, 0.01, None) {
                    actions.push(Action::DiskNormal(n));
                }
            }
            let mut two = shape_edit::two_sided(&light.shape);
            if ui.checkbox(&mut two, "two-sided").changed() {
                actions.push(Action::TwoSided(two));
            }
        }
        Shape::Sphere(_) => {}
    }
    emission_ui(ui, light.color, light.intensity, actions);
}

fn object_section(ui: &mut egui::Ui, session: &Session, actions: &mut Vec<Action>) {
    ui.label("Objects (click one in the view)");
    ui.horizontal_wrapped(|ui| {
        for (i, o) in session.scene.objects.iter().enumerate() {
            let shape = match o.shape {
                ObjectShape::Plane => "plane",
                ObjectShape::Box => "box",
                ObjectShape::Sphere => "sphere",
                ObjectShape::Mesh(_) => "mesh",
            };
            let selected = session.selection == Some(Selection::Object(i));
            if ui.selectable_label(selected, format!("{i}: {shape}")).clicked() {
                actions.push(Action::Select((!selected).then_some(Selection::Object(i))));
            }
        }
    });
    let Some(Selection::Object(i)) = session.selection else { return };
    let Some(object) = session.scene.objects.get(i) else { return };
    let m = &session.scene.materials[object.material];
    let users = session.scene.objects.iter().filter(|o| o.material == object.material).count();
    ui.label(format!("material `{}` (used by {users} object{})", m.name, if users == 1 { "" } else { "s" }));
    let mut r = m.roughness;
    if ui.add(egui::Slider::new(&mut r, 0.0..=1.0).text("roughness")).changed() {
        actions.push(Action::Roughness(r));
    }
    let mut metal = m.metallic;
    if ui.add(egui::Slider::new(&mut metal, 0.0..=1.0).text("metallic")).changed() {
        actions.push(Action::Metallic(metal));
    }
    ui.label("base colour (linear)");
    if let Some(c) = drag3(ui, m.base_color, 0.01, Some((0.0, 1.0))) {
        actions.push(Action::BaseColor(c));
    }
}
