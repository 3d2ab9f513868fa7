//! [`VisibilityCache`]: primary visibility kept between CPU renders, so that an edit of lights
//! or materials reshades the stored hits instead of casting every ray again (about a third of
//! a default-scene frame), and a camera move casts its rays without rebuilding the mesh BVH
//! ([`crate::cpu::render_cpu_reusing`]). It also takes back the caller's last image
//! ([`VisibilityCache::recycle`]), so a frame reuses its memory instead of allocating and
//! zeroing a new one.

use crate::intersect::{Hit, SceneGeometry};
use crate::scene::{Camera, Object, TriangleMesh};
use crate::simd::GBuffer;
use crate::{HdrImage, Scene};

/// The prepared geometry and G-buffer rows of the last view rendered through it, and what
/// they were made for.
#[derive(Default)]
pub struct VisibilityCache {
    pub(crate) geometry: Option<CachedGeometry>,
    view: Option<CachedView>,
    pub(crate) rows: Vec<CachedRow>,
    reused: bool,
    /// An image the caller gave back, for the next render of its size to write into.
    spare: Option<HdrImage>,
}

impl std::fmt::Debug for VisibilityCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VisibilityCache")
            .field("view", &self.view)
            .field("rows", &self.rows.len())
            .field("reused", &self.reused)
            .finish_non_exhaustive()
    }
}

/// The objects and meshes, and the ray-casting structures built from them.
pub(crate) struct CachedGeometry {
    objects: Vec<Object>,
    meshes: Vec<TriangleMesh>,
    pub(crate) geometry: SceneGeometry,
}

/// What the rows were cast for besides the geometry: the camera (but its exposure) and the
/// image size.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CachedView {
    camera: Camera,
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
    /// An empty cache: the first render through it builds the geometry and casts every ray.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets everything and its memory, so the next render starts afresh (a benchmark of
    /// whole frames, or a viewer that stops shading on the CPU).
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Forgets the view and the geometry but keeps the memory (rows and any spare image): the
    /// next render builds the geometry and casts every ray, as a first one does (a benchmark
    /// of whole frames).
    pub fn forget(&mut self) {
        self.geometry = None;
        self.view = None;
        self.reused = false;
    }

    /// Takes back an image of an earlier render that the caller no longer needs: the next
    /// render through the cache at its size overwrites every pixel of it instead of allocating
    /// a new zeroed one (at 1280x720, 11 MB that the allocator zeroes on one thread when it
    /// reuses freed memory, before the rows start). An image whose pixels do not match its
    /// size is dropped.
    pub fn recycle(&mut self, image: HdrImage) {
        self.spare = Some(image);
    }

    /// The spare image if it is `width x height`, for a render to overwrite.
    pub(crate) fn take_spare(&mut self, width: u32, height: u32) -> Option<HdrImage> {
        let len = width as usize * height as usize;
        self.spare.take().filter(|i| (i.width, i.height) == (width, height) && i.pixels.len() == len)
    }

    /// Whether the last render through the cache reused its rows.
    #[must_use]
    pub fn reused(&self) -> bool {
        self.reused
    }

    /// Whether the rows show `scene`'s view at `width x height` (with the hits when
    /// `with_hits`). If not, the view is forgotten (a render that stops half-way leaves no
    /// stale rows behind), the geometry is rebuilt unless the objects and meshes are those it
    /// was built from, the rows are sized one per image row, and the view to
    /// [`Self::commit`] once they are cast is returned.
    pub(crate) fn prepare(&mut self, scene: &Scene, width: u32, height: u32, with_hits: bool) -> Option<CachedView> {
        let same_geometry =
            self.geometry.as_ref().is_some_and(|g| g.objects == scene.objects && g.meshes == scene.meshes);
        let view = CachedView { camera: rays_of(&scene.camera), size: (width, height), with_hits };
        let holds = same_geometry
            && self
                .view
                .as_ref()
                .is_some_and(|v| v.size == view.size && v.camera == view.camera && (v.with_hits || !with_hits));
        self.reused = holds;
        if holds {
            return None;
        }
        self.view = None;
        if !same_geometry {
            // The old copy's vectors are reused for the new one.
            let (mut objects, mut meshes) = self.geometry.take().map(|g| (g.objects, g.meshes)).unwrap_or_default();
            objects.clone_from(&scene.objects);
            meshes.clone_from(&scene.meshes);
            self.geometry = Some(CachedGeometry { objects, meshes, geometry: SceneGeometry::new(scene) });
        }
        self.rows.resize_with(height as usize, CachedRow::default);
        Some(view)
    }

    /// Records that the rows now show `view` (from [`Self::prepare`]).
    pub(crate) fn commit(&mut self, view: CachedView) {
        self.view = Some(view);
    }
}
