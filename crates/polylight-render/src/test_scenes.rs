//! Scenes the unit tests share: every shipped scene file, and the default scene seen from
//! below its floor.

use crate::Scene;

/// The shipped `scenes/NAME.toml` of each name, then the default scene with its camera 2 m
/// below the floor.
pub(crate) fn shipped_and_below(names: &[&str]) -> Vec<Scene> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut scenes: Vec<Scene> =
        names.iter().map(|name| Scene::load(dir.join(format!("{name}.toml"))).expect("shipped scene")).collect();
    let mut below = Scene::default_scene();
    below.camera.position.y = -2.0;
    scenes.push(below);
    scenes
}
