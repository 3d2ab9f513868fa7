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

/// Everything primary visibility depends on: the camera (but its exposure), the geometry and
/// the image size.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CachedView {
    camera: Camera,
    objects: Vec<Object>,
    meshes: Vec<TriangleMesh>,
    size: (u32, u32),
    /// Whether the f64 hits were kept (the shape lights and textured quads shade from them).
    with_hits: bool,
}

/// One image row's visibility.
#[derive(Debug, Default)]
pub(crate) struct CachedRow {
    pub(crate) gbuffer: GBuffer,
    /// The row's hits, one a pixel; empty unless the view was cast with hits.
    pub(crate) hits: Vec<Option<Hit>>,
}

/// The camera as visibility sees it: the exposure only scales the picture.
fn rays_of(camera: &Camera) -> Camera {
    Camera { exposure_ev: 0.0, ..*camera }
}

impl VisibilityCache {
    /// An empty cache: the first render through it casts every ray.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the stored view and its memory, so the next render casts every ray (a
    /// benchmark of whole frames, or a viewer that stops shading on the CPU).
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Whether the last render through the cache reused its rows.
    #[must_use]
    pub fn reused(&self) -> bool {
        self.reused
    }

    /// Whether the rows show `scene`'s view at `width x height` (with the hits when
    /// `with_hits`). If not, the view is forgotten (a render that stops half-way leaves no
    /// stale rows behind), the rows are sized one per image row, and the view to
    /// [`Self::commit`] once they are cast is returned.
    pub(crate) fn prepare(&mut self, scene: &Scene, width: u32, height: u32, with_hits: bool) -> Option<CachedView> {
        let camera = rays_of(&scene.camera);
        let holds = self.view.as_ref().is_some_and(|v| {
            v.size == (width, height)
                && (v.with_hits || !with_hits)
                && v.camera == camera
                && v.objects == scene.objects
                && v.meshes == scene.meshes
        });
        self.reused = holds;
        if holds {
            return None;
        }
        // The old view's vectors are reused for the new one's copy.
        let (mut objects, mut meshes) = self.view.take().map(|v| (v.objects, v.meshes)).unwrap_or_default();
        objects.clone_from(&scene.objects);
        meshes.clone_from(&scene.meshes);
        let view = CachedView { camera, objects, meshes, size: (width, height), with_hits };
        self.rows.resize_with(height as usize, CachedRow::default);
        Some(view)
    }

    /// Records that the rows now show `view` (from [`Self::prepare`]).
    pub(crate) fn commit(&mut self, view: CachedView) {
        self.view = Some(view);
    }
}
