//! [`Session`]: what the viewer shows and edits (scene, camera, selection, mode), changed only
//! through [`Action`]s, which the mouse, the keyboard, the panel and scripts all produce.
//! No window or GPU here, so all of it is testable headless.

use crate::light_edit::{self, EditError};
use crate::orbit::OrbitCamera;
use crate::shape_edit;
use glam::DVec3;
use polylight_render::{Light, Scene, ShapeLight};

/// What the view shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// LTC shading on the GPU, every frame.
    #[default]
    Ltc,
    /// The progressive Monte Carlo reference of the same view.
    Reference,
    /// `|LTC - reference| / reference` as a heat map.
    Difference,
}

impl Mode {
    /// The name scripts and the panel use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ltc => "ltc",
            Self::Reference => "reference",
            Self::Difference => "difference",
        }
    }
}

/// How a light is clipped to the horizon before integration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Clipping {
    /// Exact polygon clipping (`polylight::Horizon::Clip`).
    #[default]
    Exact,
    /// The sphere approximation of the horizon for polygon lights
    /// (`polylight::Horizon::SphereApproximation`, `GpuFrame::set_horizon`).
    Sphere,
}

/// Which processor shades the LTC view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LtcBackend {
    /// The wgpu renderer on the window's adapter (`polylight_gpu`); the image stays on the
    /// device.
    #[default]
    Gpu,
    /// The CPU renderer's SIMD kernel (`polylight_render::render_cpu`, either horizon
    /// treatment), uploaded as a texture: several times faster than a software adapter such as
    /// lavapipe.
    Cpu,
}

impl LtcBackend {
    /// The name scripts, the panel and `--shading` use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Gpu => "gpu",
            Self::Cpu => "cpu",
        }
    }
}

/// Something selected for editing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Index into `scene.lights` (polygon lights, textured or not).
    Light(usize),
    /// Index into `scene.shape_lights` (tubes, disks, ellipses, spheres).
    ShapeLight(usize),
    /// Index into `scene.objects` (its material is edited).
    Object(usize),
}

/// One change to the session.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Orbit by mouse pixels.
    Orbit(f64, f64),
    /// Pan by mouse pixels (in a view of the current height).
    Pan(f64, f64),
    /// Zoom by scroll steps.
    Zoom(f64),
    /// Back to the scene's camera.
    ResetCamera,
    /// Change the selection (`None` clears it).
    Select(Option<Selection>),
    /// Move the selected light (world space).
    MoveLight(DVec3),
    /// Rotate the selected light about its centroid: axis, degrees.
    RotateLight(DVec3, f64),
    /// Scale the selected light about its centroid.
    ScaleLight(f64),
    /// Replace the selected light by a regular polygon of this many vertices.
    LightSides(usize),
    /// Move vertex `.0` of the selected light to plane coordinates `.1`.
    LightVertex(usize, [f64; 2]),
    /// Linear colour of the selected light.
    LightColor(DVec3),
    /// Intensity of the selected light.
    LightIntensity(f64),
    /// One- or two-sided selected light (polygon, disk or ellipse).
    TwoSided(bool),
    /// Radius of the selected shape light (an ellipse: its longer semi-axis).
    LightRadius(f64),
    /// Endpoint `.0` (0 or 1) of the selected tube moved to `.1`.
    TubeEnd(usize, DVec3),
    /// End caps of the selected tube.
    TubeCaps(bool),
    /// Normal (emitting side) of the selected disk.
    DiskNormal(DVec3),
    /// Roughness of the selected object's material.
    Roughness(f64),
    /// Metalness of the selected object's material.
    Metallic(f64),
    /// Base colour of the selected object's material.
    BaseColor(DVec3),
    /// Exposure in stops.
    Exposure(f64),
    /// The view mode.
    SetMode(Mode),
    /// The clipping mode.
    SetClipping(Clipping),
    /// The specular of polygon lights clipped exactly (`polylight::SpecularMode`).
    SetSpecular(polylight::SpecularMode),
    /// Which processor shades the LTC view.
    SetBackend(LtcBackend),
}

/// Why an action was refused (the session is unchanged).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActionError {
    /// A light or material action with nothing suitable selected.
    #[error("select a {0} first")]
    NothingSelected(&'static str),
    /// An index past the end of the scene's list.
    #[error("there is no {what} {index} (the scene has {count})")]
    NoSuchItem {
        /// "light" or "object".
        what: &'static str,
        /// The index asked for.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// The light edit made an invalid light.
    #[error(transparent)]
    Edit(#[from] EditError),
    /// A value out of its range.
    #[error("{0}")]
    Value(String),
}

/// The viewer's state.
#[derive(Clone, Debug)]
pub struct Session {
    /// The scene as edited (its camera is [`Session::camera`]'s, see [`Session::scene_for_render`]).
    pub scene: Scene,
    /// The view.
    pub camera: OrbitCamera,
    /// What the panel edits.
    pub selection: Option<Selection>,
    /// What the view shows.
    pub mode: Mode,
    /// Horizon clipping mode.
    pub clipping: Clipping,
    /// The specular of polygon lights with exact clipping: the table's (the default) or per
    /// light (`GpuFrame::set_specular`; the CPU shades it with its f64 renderer, not real time).
    pub specular: polylight::SpecularMode,
    /// Which processor shades the LTC view.
    pub backend: LtcBackend,
    /// Bumped by every change to what is rendered (camera, scene, exposure excluded), so the
    /// renderers know when to start over.
    pub revision: u64,
    /// View height in pixels (for panning).
    pub view_height: f64,
}

impl Session {
    /// A session on `scene`, viewed from its camera.
    #[must_use]
    pub fn new(scene: Scene) -> Self {
        let camera = OrbitCamera::new(scene.camera);
        Self {
            scene,
            camera,
            selection: None,
            mode: Mode::Ltc,
            clipping: Clipping::Exact,
            specular: polylight::SpecularMode::TABLE,
            backend: LtcBackend::Gpu,
            revision: 0,
            view_height: 720.0,
        }
    }

    /// The scene with the current camera: what every renderer draws and what is saved.
    #[must_use]
    pub fn scene_for_render(&self) -> Scene {
        let mut scene = self.scene.clone();
        scene.camera = self.camera.camera;
        scene
    }

    /// The selected light, if a light is selected.
    #[must_use]
    pub fn selected_light(&self) -> Option<(usize, &Light)> {
        match self.selection {
            Some(Selection::Light(i)) => self.scene.lights.get(i).map(|l| (i, l)),
            _ => None,
        }
    }

    /// The selected shape light, if one is selected.
    #[must_use]
    pub fn selected_shape_light(&self) -> Option<(usize, &ShapeLight)> {
        match self.selection {
            Some(Selection::ShapeLight(i)) => self.scene.shape_lights.get(i).map(|l| (i, l)),
            _ => None,
        }
    }

    /// The centre of the selected light of either kind (what mouse moves keep at depth).
    #[must_use]
    pub fn selected_light_centre(&self) -> Option<DVec3> {
        self.selected_light()
            .map(|(_, l)| light_edit::centroid(l))
            .or_else(|| self.selected_shape_light().map(|(_, l)| shape_edit::centre(&l.shape)))
    }

    fn shape_light_mut(&mut self) -> Result<&mut ShapeLight, ActionError> {
        match self.selection {
            Some(Selection::ShapeLight(i)) if i < self.scene.shape_lights.len() => Ok(&mut self.scene.shape_lights[i]),
            _ => Err(ActionError::NothingSelected("shape light")),
        }
    }

    fn edit_shape(
        &mut self,
        edit: impl FnOnce(&ShapeLight) -> Result<ShapeLight, EditError>,
    ) -> Result<(), ActionError> {
        let light = self.shape_light_mut()?;
        *light = edit(light)?;
        Ok(())
    }

    /// A polygon light edit or a shape light edit, whichever kind is selected.
    fn edit_any(
        &mut self,
        polygon: impl FnOnce(&Light) -> Result<Light, EditError>,
        shape: impl FnOnce(&ShapeLight) -> Result<ShapeLight, EditError>,
    ) -> Result<(), ActionError> {
        if self.selected_shape_light().is_some() { self.edit_shape(shape) } else { self.edit_light(polygon) }
    }

    /// The colour and intensity of the selected light of either kind.
    fn emission_mut(&mut self) -> Result<(&mut DVec3, &mut f64), ActionError> {
        if self.selected_shape_light().is_some() {
            let l = self.shape_light_mut()?;
            return Ok((&mut l.color, &mut l.intensity));
        }
        let l = self.light_mut()?;
        Ok((&mut l.color, &mut l.intensity))
    }

    fn light_mut(&mut self) -> Result<&mut Light, ActionError> {
        match self.selection {
            Some(Selection::Light(i)) if i < self.scene.lights.len() => Ok(&mut self.scene.lights[i]),
            _ => Err(ActionError::NothingSelected("light")),
        }
    }

    fn edit_light(&mut self, edit: impl FnOnce(&Light) -> Result<Light, EditError>) -> Result<(), ActionError> {
        let light = self.light_mut()?;
        *light = edit(light)?;
        Ok(())
    }

    fn material_mut(&mut self) -> Result<&mut polylight_render::Material, ActionError> {
        match self.selection {
            Some(Selection::Object(i)) if i < self.scene.objects.len() => {
                let m = self.scene.objects[i].material;
                Ok(&mut self.scene.materials[m])
            }
            _ => Err(ActionError::NothingSelected("object")),
        }
    }

    /// Applies `action`; a refused action leaves the session as it was.
    pub fn apply(&mut self, action: &Action) -> Result<(), ActionError> {
        let unit = |x: f64, what: &str| {
            if (0.0..=1.0).contains(&x) {
                Ok(x)
            } else {
                Err(ActionError::Value(format!("{what} must be in [0, 1], got {x}")))
            }
        };
        let color = |c: DVec3, max: Option<f64>, what: &str| {
            let ok = c.is_finite() && c.min_element() >= 0.0 && max.is_none_or(|m| c.max_element() <= m);
            if ok {
                Ok(c)
            } else {
                Err(ActionError::Value(format!(
                    "{what} components must be finite and >= 0{}, got {c}",
                    max.map_or(String::new(), |m| format!(" and <= {m}"))
                )))
            }
        };
        match action {
            Action::Orbit(dx, dy) => self.camera.orbit(*dx, *dy),
            Action::Pan(dx, dy) => self.camera.pan(*dx, *dy, self.view_height),
            Action::Zoom(steps) => self.camera.zoom(*steps),
            Action::ResetCamera => self.camera.reset(),
            Action::Select(selection) => {
                if let Some(s) = selection {
                    let (what, index, count) = match *s {
                        Selection::Light(i) => ("light", i, self.scene.lights.len()),
                        Selection::ShapeLight(i) => ("shape light", i, self.scene.shape_lights.len()),
                        Selection::Object(i) => ("object", i, self.scene.objects.len()),
                    };
                    if index >= count {
                        return Err(ActionError::NoSuchItem { what, index, count });
                    }
                }
                self.selection = *selection;
                return Ok(());
            }
            Action::MoveLight(d) => {
                self.edit_any(|l| light_edit::translate(l, *d), |l| shape_edit::translate(l, *d))?;
            }
            Action::RotateLight(axis, deg) => {
                self.edit_any(|l| light_edit::rotate(l, *axis, *deg), |l| shape_edit::rotate(l, *axis, *deg))?
            }
            Action::ScaleLight(f) => self.edit_any(|l| light_edit::scale(l, *f), |l| shape_edit::scale(l, *f))?,
            Action::LightRadius(r) => self.edit_shape(|l| shape_edit::set_radius(l, *r))?,
            Action::TubeEnd(end, p) => self.edit_shape(|l| shape_edit::set_tube_end(l, *end, *p))?,
            Action::TubeCaps(caps) => self.edit_shape(|l| shape_edit::set_caps(l, *caps))?,
            Action::DiskNormal(n) => self.edit_shape(|l| shape_edit::set_disk_normal(l, *n))?,
            Action::LightSides(n) => self.edit_light(|l| light_edit::regular(l, *n))?,
            Action::LightVertex(i, uv) => self.edit_light(|l| light_edit::set_vertex_in_plane(l, *i, *uv))?,
            Action::LightColor(c) => {
                let c = color(*c, None, "light colour")?;
                *self.emission_mut()?.0 = c;
            }
            Action::LightIntensity(x) => {
                if !(x.is_finite() && *x >= 0.0) {
                    return Err(ActionError::Value(format!("intensity must be finite and >= 0, got {x}")));
                }
                *self.emission_mut()?.1 = *x;
            }
            Action::TwoSided(t) => {
                if self.selected_shape_light().is_some() {
                    self.edit_shape(|l| shape_edit::set_two_sided(l, *t))?;
                } else {
                    self.light_mut()?.two_sided = *t;
                }
            }
            Action::Roughness(r) => {
                let r = unit(*r, "roughness")?;
                self.material_mut()?.roughness = r;
            }
            Action::Metallic(m) => {
                let m = unit(*m, "metallic")?;
                self.material_mut()?.metallic = m;
            }
            Action::BaseColor(c) => {
                let c = color(*c, Some(1.0), "base colour")?;
                self.material_mut()?.base_color = c;
            }
            Action::Exposure(ev) => {
                if !ev.is_finite() {
                    return Err(ActionError::Value(format!("exposure must be finite, got {ev}")));
                }
                // Exposure is applied at display time: no re-render.
                self.camera.camera.exposure_ev = *ev;
                return Ok(());
            }
            Action::SetMode(m) => {
                self.mode = *m;
                return Ok(());
            }
            // A new revision: the LTC image is re-rendered with the other horizon treatment.
            Action::SetClipping(c) => self.clipping = *c,
            // Likewise, with the other specular.
            Action::SetSpecular(m) => self.specular = *m,
            // Likewise, by the other renderer.
            Action::SetBackend(b) => self.backend = *b,
        }
        self.revision += 1;
        Ok(())
    }
}
