//! The `#[repr(C)]` structs shared with the WGSL shaders, and their construction from a
//! [`Scene`] (all the f64 set-up happens here, on the host).
//!
//! Each struct's size and field offsets are tested against the WGSL struct of the same name as
//! naga lays it out (`tests/layout.rs`): `vec3<f32>` is 16-aligned, so every `[f32; 3]` is
//! followed by a 4-byte scalar, and `mat3x3<f32>` is three 16-byte columns.

use bytemuck::{Pod, Zeroable};
use glam::{DAffine3, DMat3, DVec3};
use polylight::brdf::Ggx;
use polylight::polygon::MAX_VERTICES;
use polylight_render::{Camera, Light, Material, Scene, Shape};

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
}

impl FrameUniform {
    /// The camera basis exactly as `CameraRays::new` computes it (in f64), rounded to f32.
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32, light_count: u32) -> Self {
        let (forward, right, up, tan_half_fov) = camera_basis(camera);
        Self {
            eye: f32x3(camera.position),
            tan_half_fov: tan_half_fov as f32,
            forward: f32x3(forward),
            width: width.max(1) as f32,
            right: f32x3(right),
            height: height.max(1) as f32,
            up: f32x3(up),
            light_count,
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
    /// Padding to the WGSL struct size (128).
    pub pad: [u32; 3],
}

/// WGSL `Material`: `polylight_render::Material` as the shading needs it.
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

/// WGSL `Light`: a polygon of up to 16 vertices stored as offsets from its centroid.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightData {
    /// Emitted radiance `color * intensity`.
    pub radiance: [f32; 3],
    /// Number of vertices (3..=16).
    pub vertex_count: u32,
    /// Unit Newell normal (the emitting side of a one-sided light).
    pub normal: [f32; 3],
    /// 1 if two-sided.
    pub two_sided: u32,
    /// Mean of the vertices.
    pub centroid: [f32; 3],
    /// Padding.
    pub pad0: u32,
    /// `vertex - centroid` (f64 difference rounded to f32), `w = 0`.
    pub offsets: [[f32; 4]; MAX_VERTICES],
}

impl LightData {
    /// From a scene light.
    #[must_use]
    pub fn new(light: &Light) -> Self {
        let n = light.vertices.len().min(MAX_VERTICES);
        let centroid = light.vertices[..n].iter().copied().sum::<DVec3>() / n as f64;
        let mut offsets = [[0.0; 4]; MAX_VERTICES];
        for (o, v) in offsets.iter_mut().zip(&light.vertices) {
            let d = *v - centroid;
            *o = [d.x as f32, d.y as f32, d.z as f32, 0.0];
        }
        Self {
            radiance: f32x3(light.radiance()),
            vertex_count: n as u32,
            normal: f32x3(light.normal()),
            two_sided: u32::from(light.two_sided),
            centroid: f32x3(centroid),
            pad0: 0,
            offsets,
        }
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

/// How much the proxies of the analytic primitives are grown (relative, in local space) so
/// that rasterisation never drops a pixel whose ray hits the primitive: the fragment's
/// analytic test decides coverage, as the CPU's ray cast does.
pub const PROXY_GROWTH: f64 = 1e-3;

/// Everything the two passes read, built from a scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneData {
    /// One per object.
    pub objects: Vec<ObjectData>,
    /// One per material.
    pub materials: Vec<MaterialData>,
    /// One per light.
    pub lights: Vec<LightData>,
    /// Triangle list of every object's proxy, in object order (so depth ties go to the
    /// first object, as in the CPU's scan).
    pub vertices: Vec<Vertex>,
}

impl SceneData {
    /// Builds the buffers' contents for `scene` (eye at `scene.camera.position`).
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let eye = scene.camera.position;
        let mut objects = Vec::with_capacity(scene.objects.len());
        let mut vertices = Vec::new();
        for (index, object) in scene.objects.iter().enumerate() {
            let m = object.transform.matrix();
            let world_to_local = m.inverse();
            let normal_to_world = m.matrix3.inverse().transpose();
            let shape = match object.shape {
                Shape::Plane => shape_code::PLANE,
                Shape::Box => shape_code::BOX,
                Shape::Sphere => shape_code::SPHERE,
                Shape::Mesh(_) => shape_code::MESH,
            };
            objects.push(ObjectData {
                world_to_local: columns(world_to_local.matrix3),
                normal_to_world: columns(normal_to_world),
                local_eye: f32x3(world_to_local.transform_point3(eye)),
                shape,
                material: object.material as u32,
                pad: [0; 3],
            });
            let object_index = index as u32;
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
                Shape::Plane => {
                    let k = 1.0 + PROXY_GROWTH;
                    let c =
                        [(-k, -k), (k, -k), (k, k), (-k, k)].map(|(x, z)| m.transform_point3(DVec3::new(x, 0.0, z)));
                    for i in [0, 1, 2, 0, 2, 3] {
                        push(c[i], DVec3::ZERO, DVec3::ZERO);
                    }
                }
                Shape::Box | Shape::Sphere => {
                    for p in cube_triangles(1.0 + PROXY_GROWTH) {
                        push(m.transform_point3(p), DVec3::ZERO, DVec3::ZERO);
                    }
                }
                Shape::Mesh(i) => {
                    if let Some(mesh) = scene.meshes.get(i) {
                        push_mesh(mesh, &m, &normal_to_world, &mut push);
                    }
                }
            }
        }
        Self {
            objects,
            materials: scene.materials.iter().map(MaterialData::new).collect(),
            lights: scene.lights.iter().map(LightData::new).collect(),
            vertices,
        }
    }
}

/// A mesh's triangles in world space, normals by the inverse transpose, each with its world
/// geometric normal (f64 cross product). Out-of-range indices (which the scene loader rejects)
/// are skipped rather than panicking.
fn push_mesh(
    mesh: &polylight_render::TriangleMesh,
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

/// The 12 triangles of the cube `[-k, k]^3`.
fn cube_triangles(k: f64) -> impl Iterator<Item = DVec3> {
    // Each face: axis, sign; two triangles over its 4 corners.
    (0..3).flat_map(move |axis| {
        [-1.0, 1.0].into_iter().flat_map(move |sign| {
            let corner = move |a: f64, b: f64| {
                let mut p = [0.0; 3];
                p[axis] = sign * k;
                p[(axis + 1) % 3] = a * k;
                p[(axis + 2) % 3] = b * k;
                DVec3::from_array(p)
            };
            let c = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
            [0, 1, 2, 0, 2, 3].map(|i| c[i])
        })
    })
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
