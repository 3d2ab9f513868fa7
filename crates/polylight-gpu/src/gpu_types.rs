//! The `#[repr(C)]` structs shared with the WGSL shaders, and their construction from a
//! [`Scene`] (all the f64 set-up happens here, on the host).
//!
//! Each struct's size and field offsets are tested against the WGSL struct of the same name as
//! naga lays it out (`tests/layout.rs`): `vec3<f32>` is 16-aligned, so every `[f32; 3]` is
//! followed by a 4-byte scalar, and `mat3x3<f32>` is three 16-byte columns.

use bytemuck::{Pod, Zeroable};
use glam::{DAffine3, DMat3, DVec3};
use polylight::brdf::Ggx;
use polylight_scene::{Camera, Light, Material, ObjectShape, Scene};
pub use polylight_wgsl::{LightData, ShapeLightData, is_convex, shape_light_flags, shape_light_kind};

/// WGSL `Frame`: the pinhole camera of `polylight_render::CameraRays` and the light count.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameUniform {
    /// Eye position.
    pub eye: [f32; 3],
    /// `tan(fov_y / 2)`.
    pub tan_half_fov: f32,
    /// Unit view direction `f`.
    pub forward: [f32; 3],
    /// Image width in pixels.
    pub width: f32,
    /// `r = normalize(f x up)`.
    pub right: [f32; 3],
    /// Image height in pixels.
    pub height: f32,
    /// `u = r x f`.
    pub up: [f32; 3],
    /// Number of lights in the light buffer.
    pub light_count: u32,
    /// Convex lights, first in the light buffer.
    pub convex_lights: u32,
    /// End of the planes in the object buffer (which holds planes, boxes, spheres, meshes).
    pub plane_end: u32,
    /// End of the boxes.
    pub box_end: u32,
    /// End of the spheres.
    pub sphere_end: u32,
    /// 1 when the visibility pass drew meshes into the G-buffer, else 0.
    pub mesh_pass: u32,
    /// Number of shape lights in the shape-light buffer: tubes, then ellipses, then spheres.
    pub shape_lights: u32,
    /// How polygon lights meet the horizon ([`horizon_code`]).
    pub horizon: u32,
    /// End of the tubes in the shape-light buffer.
    pub tube_end: u32,
    /// End of the ellipses (and disks); spheres follow up to `shape_lights`.
    pub ellipse_end: u32,
    /// Padding.
    pub pad0: u32,
    /// Padding.
    pub pad1: u32,
    /// Padding to 112 bytes.
    pub pad2: u32,
}

impl FrameUniform {
    /// The camera basis exactly as `CameraRays::new` computes it (in f64), rounded to f32,
    /// for a scene of `data`.
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32, data: &SceneData) -> Self {
        let (forward, right, up, tan_half_fov) = camera_basis(camera);
        let shape_end = |code: u32| data.objects.iter().filter(|o| o.shape <= code).count() as u32;
        let kind_end = |kind: u32| data.shape_lights.iter().filter(|l| l.kind <= kind).count() as u32;
        Self {
            eye: f32x3(camera.position),
            tan_half_fov: tan_half_fov as f32,
            forward: f32x3(forward),
            width: width.max(1) as f32,
            right: f32x3(right),
            height: height.max(1) as f32,
            up: f32x3(up),
            light_count: data.lights.len() as u32,
            convex_lights: data.lights.iter().filter(|l| l.convex != 0).count() as u32,
            plane_end: shape_end(shape_code::PLANE),
            box_end: shape_end(shape_code::BOX),
            sphere_end: shape_end(shape_code::SPHERE),
            mesh_pass: u32::from(!data.vertices.is_empty()),
            shape_lights: data.shape_lights.len() as u32,
            horizon: horizon_code::CLIP,
            tube_end: kind_end(shape_light_kind::TUBE),
            ellipse_end: kind_end(shape_light_kind::ELLIPSE),
            pad0: 0,
            pad1: 0,
            pad2: 0,
        }
    }
}

/// `(f, r, u, tan(fov_y / 2))` of `CameraRays::new`.
#[must_use]
pub fn camera_basis(camera: &Camera) -> (DVec3, DVec3, DVec3, f64) {
    let forward = camera.forward();
    let right = forward.cross(camera.up).normalize();
    let up = right.cross(forward);
    (forward, right, up, (camera.fov_y_deg.to_radians() * 0.5).tan())
}

/// WGSL `SHAPE_*` codes.
pub mod shape_code {
    /// The plane square.
    pub const PLANE: u32 = 0;
    /// The cube.
    pub const BOX: u32 = 1;
    /// The sphere (ellipsoid).
    pub const SPHERE: u32 = 2;
    /// A triangle mesh.
    pub const MESH: u32 = 3;
}

/// WGSL `Object`: one scene object.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectData {
    /// `A^-1` (columns, padded to 16 bytes): world directions to local.
    pub world_to_local: [[f32; 4]; 3],
    /// `A^-T` (columns, padded): local normals to world.
    pub normal_to_world: [[f32; 4]; 3],
    /// The eye in local space, `A^-1 (eye - t)`, computed in f64.
    pub local_eye: [f32; 3],
    /// A [`shape_code`].
    pub shape: u32,
    /// Index into the material buffer.
    pub material: u32,
    /// The object's index in `scene.objects` (the buffer is ordered by shape).
    pub index: u32,
    /// Padding to the WGSL struct size (128).
    pub pad: [u32; 2],
}

/// WGSL `Material`: `polylight_scene::Material` as the shading needs it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialData {
    /// Lambertian albedo `base_color (1 - metallic)`.
    pub diffuse: [f32; 3],
    /// `sqrt(alpha)` with alpha clamped as `SpecularLobe::unit` does: the table's u.
    pub roughness: f32,
    /// Schlick `f0 = mix(0.04, base_color, metallic)`.
    pub f0: [f32; 3],
    /// Padding.
    pub pad0: f32,
}

impl MaterialData {
    /// From a scene material.
    #[must_use]
    pub fn new(m: &Material) -> Self {
        Self {
            diffuse: f32x3(m.diffuse_color()),
            roughness: Ggx::new(m.alpha()).alpha().sqrt() as f32,
            f0: f32x3(m.f0()),
            pad0: 0.0,
        }
    }
}

/// WGSL `Light` for a scene light: [`polylight_wgsl::LightData::from_polygon`] of its
/// vertices, normal, sidedness and radiance.
#[must_use]
pub fn light_data(light: &Light) -> LightData {
    LightData::from_polygon(&light.vertices, light.normal(), light.two_sided, light.radiance())
}

/// WGSL `Frame.horizon` codes: how polygon lights meet the horizon
/// (`polylight::Horizon`).
pub mod horizon_code {
    /// Clip to the true horizon, transform, clip again (`Horizon::Clip`).
    pub const CLIP: u32 = 0;
    /// The unclipped vector form factor through the clipped-cap closed form
    /// (`Horizon::SphereApproximation`).
    pub const SPHERE_APPROXIMATION: u32 = 1;
}

/// The [`horizon_code`] of a horizon treatment.
#[must_use]
pub fn horizon_code_of(horizon: polylight::Horizon) -> u32 {
    match horizon {
        polylight::Horizon::Clip => horizon_code::CLIP,
        polylight::Horizon::SphereApproximation => horizon_code::SPHERE_APPROXIMATION,
    }
}

/// One vertex of the visibility pass (`@location(0..=2)` of `vs_main`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// World position.
    pub position: [f32; 3],
    /// Index into the object buffer.
    pub object: u32,
    /// World shading normal (meshes; unused by the analytic primitives).
    pub normal: [f32; 3],
    /// Padding.
    pub pad0: u32,
    /// The triangle's unit geometric normal, the same at its three vertices (meshes).
    pub face_normal: [f32; 3],
    /// Padding to 48 bytes.
    pub pad1: u32,
}

/// Everything the two passes read, built from a scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneData {
    /// One per object.
    pub objects: Vec<ObjectData>,
    /// One per material.
    pub materials: Vec<MaterialData>,
    /// One per light.
    pub lights: Vec<LightData>,
    /// One per shape light: tubes, then ellipses and disks, then spheres, each in scene order.
    pub shape_lights: Vec<ShapeLightData>,
    /// Triangle list of every mesh object, in object order (so depth ties go to the first
    /// object, as in the CPU's scan); empty without meshes (no visibility pass then).
    pub vertices: Vec<Vertex>,
}

impl SceneData {
    /// Builds the buffers' contents for `scene` (eye at `scene.camera.position`).
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        Self::build(scene, true)
    }

    /// [`SceneData::new`] without the mesh triangles (what a camera or light change rewrites).
    #[must_use]
    pub fn without_meshes(scene: &Scene) -> Self {
        Self::build(scene, false)
    }

    fn build(scene: &Scene, with_meshes: bool) -> Self {
        let eye = scene.camera.position;
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut vertices = Vec::new();
        // Planes, boxes, spheres, meshes: the shading pass runs one loop per analytic shape.
        let rank = |s: &ObjectShape| match s {
            ObjectShape::Plane => 0,
            ObjectShape::Box => 1,
            ObjectShape::Sphere => 2,
            ObjectShape::Mesh(_) => 3,
        };
        let mut order: Vec<usize> = (0..scene.objects.len()).collect();
        order.sort_by_key(|&i| rank(&scene.objects[i].shape));
        for (position, &index) in order.iter().enumerate() {
            let object = &scene.objects[index];
            let m = object.transform.matrix();
            let world_to_local = m.inverse();
            let normal_to_world = m.matrix3.inverse().transpose();
            let shape = match object.shape {
                ObjectShape::Plane => shape_code::PLANE,
                ObjectShape::Box => shape_code::BOX,
                ObjectShape::Sphere => shape_code::SPHERE,
                ObjectShape::Mesh(_) => shape_code::MESH,
            };
            objects.push(ObjectData {
                world_to_local: columns(world_to_local.matrix3),
                normal_to_world: columns(normal_to_world),
                local_eye: f32x3(world_to_local.transform_point3(eye)),
                shape,
                material: object.material as u32,
                index: index as u32,
                pad: [0; 2],
            });
            let object_index = position as u32;
            let mut push = |p: DVec3, n: DVec3, face: DVec3| {
                vertices.push(Vertex {
                    position: f32x3(p),
                    object: object_index,
                    normal: f32x3(n),
                    pad0: 0,
                    face_normal: f32x3(face),
                    pad1: 0,
                });
            };
            match object.shape {
                // Ray-cast by the shading pass: nothing to rasterise.
                ObjectShape::Plane | ObjectShape::Box | ObjectShape::Sphere => {}
                ObjectShape::Mesh(i) => {
                    if let Some(mesh) = scene.meshes.get(i).filter(|_| with_meshes) {
                        push_mesh(mesh, &m, &normal_to_world, &mut push);
                    }
                }
            }
        }
        Self {
            objects,
            materials: scene.materials.iter().map(MaterialData::new).collect(),
            // Convex lights first: the shading pass runs one loop per light kind.
            lights: {
                let mut lights: Vec<LightData> = scene
                    .lights
                    .iter()
                    // Textured quads have their own buffer (light_texture.rs).
                    .filter(|l| l.texture.is_none())
                    .map(light_data)
                    .collect();
                lights.sort_by_key(|l| l.convex == 0);
                lights
            },
            // Tubes, ellipses, spheres (a stable sort: scene order within a kind): the shading
            // pass runs one loop per kind, without a branch on the kind in its body.
            shape_lights: {
                let mut shapes: Vec<ShapeLightData> =
                    scene.shape_lights.iter().map(|l| ShapeLightData::new(&l.shape, l.radiance())).collect();
                shapes.sort_by_key(|s| s.kind);
                shapes
            },
            vertices,
        }
    }
}

/// A mesh's triangles in world space, normals by the inverse transpose, each with its world
/// geometric normal (f64 cross product). Out-of-range indices (which the scene loader rejects)
/// are skipped rather than panicking.
fn push_mesh(
    mesh: &polylight_scene::TriangleMesh,
    m: &DAffine3,
    normal_to_world: &DMat3,
    push: &mut impl FnMut(DVec3, DVec3, DVec3),
) {
    for tri in &mesh.triangles {
        let corners: Option<Vec<_>> = tri
            .iter()
            .map(|&i| {
                let i = i as usize;
                Some((*mesh.positions.get(i)?, mesh.normals.get(i).copied().unwrap_or(DVec3::ZERO)))
            })
            .collect();
        let Some(corners) = corners else { continue };
        let world: Vec<DVec3> = corners.iter().map(|(p, _)| m.transform_point3(*p)).collect();
        let face = (world[1] - world[0]).cross(world[2] - world[0]).normalize_or_zero();
        for ((_, n), p) in corners.into_iter().zip(world) {
            push(p, (*normal_to_world * n).normalize_or_zero(), face);
        }
    }
}

fn f32x3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

fn columns(m: DMat3) -> [[f32; 4]; 3] {
    [m.x_axis, m.y_axis, m.z_axis].map(|c| {
        let c = c.as_vec3();
        [c.x, c.y, c.z, 0.0]
    })
}

/// The bytes of `items`, or of one zeroed item when there are none.
pub(crate) fn non_empty<T: bytemuck::Pod>(items: &[T]) -> Vec<u8> {
    if items.is_empty() { vec![0; std::mem::size_of::<T>()] } else { bytemuck::cast_slice(items).to_vec() }
}
