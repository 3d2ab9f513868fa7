//! [`VisibilityCache`]: primary visibility kept between CPU renders of one view, so that an
//! edit of lights or materials reshades the stored hits instead of casting every ray again
//! (about a third of a default-scene frame; [`crate::cpu::render_cpu_reusing`]).

use crate::Scene;
use crate::intersect::Hit;
use crate::scene::{Camera, Object, TriangleMesh};
use crate::simd::GBuffer;

/// The G-buffer rows of the last view rendered through it, and what they were cast for.
#[derive(Debug, Default)]
pub struct VisibilityCache {
    view: Option<CachedView>,
    pub(crate) rows: Vec<CachedRow>,
    reused: bool,
}

/// Everything primary visibility depends on: the camera, the geometry and the image size.
/// Whether the f64 hits were kept (the shape lights and textured quads shade from them).
#[derive(Debug, PartialEq)]
struct CachedView {
    camera: Camera,
    objects: Vec<Object>,
    meshes: Vec<TriangleMesh>,
    size: (u32, u32),
    with_hits: bool,
}

/// One image row's visibility.
#[derive(Debug, Default)]
pub(crate) struct CachedRow {
    pub(crate) gbuffer: GBuffer,
    /// The row's hits, one a pixel; empty unless the view was cast with hits.
    pub(crate) hits: Vec<Option<Hit>>,
}

impl VisibilityCache {
    /// An empty cache: the first render through it casts every ray.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the stored view, so the next render casts every ray (a benchmark of whole
    /// frames, or memory to give back).
    pub fn clear(&mut self) {
        self.view = None;
        self.rows = Vec::new();
    }

    /// Whether the last render through the cache reused its rows.
    #[must_use]
    pub fn reused(&self) -> bool {
        self.reused
    }

    /// Makes the rows hold `scene`'s view at `width x height` (with the hits when `with_hits`):
    /// true when they must be cast afresh (the rows are then sized, one per image row), false
    /// when the stored ones show it already.
    pub(crate) fn prepare(&mut self, scene: &Scene, width: u32, height: u32, with_hits: bool) -> bool {
        let holds = self.view.as_ref().is_some_and(|v| {
            v.size == (width, height)
                && (v.with_hits || !with_hits)
                && v.camera == scene.camera
                && v.objects == scene.objects
                && v.meshes == scene.meshes
        });
        self.reused = holds;
        if holds {
            return false;
        }
        self.view = Some(CachedView {
            camera: scene.camera,
            objects: scene.objects.clone(),
            meshes: scene.meshes.clone(),
            size: (width, height),
            with_hits,
        });
        self.rows.resize_with(height as usize, CachedRow::default);
        true
    }
}
