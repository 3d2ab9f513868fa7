//! The CPU renderer: primary visibility by ray casting, then LTC shading of every light at the
//! hit point (no shadows: LTC integrates each whole light).
//!
//! At a hit with position `p`, unit normal `n` and material (diffuse colour `c_d`, Schlick
//! `f0`, GGX `alpha`), the view is `v = normalize(eye - p)` and the radiance toward the eye is
//!
//! `L = sum_lights L_e (c_d E + S)`, with
//! - `E = (1/pi) ∫_light max(0, L.z) dL`, the clipped form factor: the Lambertian BRDF `c_d/pi`
//!   integrated against the cosine gives `c_d E` for unit emitted radiance `L_e`;
//! - `S = I (f0 norm + (1 - f0) fresnel)` per channel, `I` the LTC integral of the table's lobe
//!   (light clipped to the horizon first) and `norm`, `fresnel` the table's albedo terms: the
//!   specular of [`polylight::shade()`], with the integral computed once for all three channels.
//!
//! Both are evaluated in the local frame `polylight::ShadingFrame::new(n, v)`, the light's
//! world vertices taken relative to `p`. A view at or below the horizon (`n.v <= 0`) shades to
//! black, as does a ray that hits nothing.
//!
//! The other lights, with the same lobe and albedos:
//! - **shape lights** (tubes, disks, ellipses, spheres; Heitz and Hill 2017): the shape moved
//!   to the local frame (`Shape::relative_to`), `I = Shape::integrate(M^-1)` and
//!   `E = Shape::integrate(identity)`;
//! - **textured quads** (Heitz et al. 2016, section 5.2, eq. 14): `I` and `E` each times the
//!   prefiltered texture fetched under its own lobe (`polylight::texture::textured_form_factor`),
//!   so both are RGB.
//!
//! [`render_cpu`] shades the untextured polygons in its f32 kernel, the shape lights in f64
//! lanes with the core's math ([`crate::simd::shapes`]), and adds the textured quads through the
//! same f64 calls as [`shade_point`]; each point's frame and lobe are set up once for all of
//! them.

use crate::camera_ray::{CameraRays, RayRows};
use crate::hdr_image::HdrImage;
use crate::intersect::{Hit, RowHits, RowScratch, SceneGeometry};
use crate::simd::{
    GBuffer, KernelLight, LaneShapeLight, MaterialTables, ShapeMaterials, shade_gbuffer, shade_shape_row,
};
use crate::visibility_cache::VisibilityCache;
use crate::{Light, LightTexture, Scene, ShapeLight};
use glam::{DMat3, DVec3};
use polylight::horizon::transformed_sphere_form_factor;
use polylight::polygon::form_factor;
use polylight::texture::{TexturedQuad, textured_form_factor};
use polylight::{
    Horizon, LtcTable, PerLightLobe, Polygon, ShadingFrame, ShadingOptions, Sides, SpecularLobe, SpecularMode,
    TableEntry,
};
use rayon::prelude::*;

/// A CPU-rendered image and what went wrong while making it.
#[derive(Clone, Debug, PartialEq)]
pub struct CpuRender {
    /// Linear HDR radiance.
    pub image: HdrImage,
    /// Pixels whose radiance was not finite, written as 0 (expected: none).
    pub non_finite_pixels: usize,
}

/// Renders `scene` at `width x height` shaded as `options` say, rows in parallel (rayon):
/// each row's primary visibility fills a G-buffer ([`visibility_row`]), which the f32 SIMD
/// kernel ([`crate::simd::shade_gbuffer`]) shades while it is still in cache. The kernel
/// computes [`shade_point`] in f32 (see [`crate::simd`] for how close it is), with either
/// horizon treatment (the sphere approximation by [`crate::simd::clipless`], within the
/// kernel's tolerance of [`shade_point`]).
///
/// The kernel shades the table's specular only: options whose polygon specular is per light
/// ([`ShadingOptions::polygon_specular`]) are rendered by [`render_cpu_f64`] instead (exact,
/// not real time).
#[must_use]
pub fn render_cpu(scene: &Scene, width: u32, height: u32, options: &ShadingOptions) -> CpuRender {
    if options.polygon_specular() != SpecularMode::TABLE {
        return render_cpu_f64(scene, width, height, options);
    }
    render(scene, width, height, None, options)
}

/// [`render_cpu`] that keeps the G-buffer rows in `cache` and shades the stored ones again
/// while the camera, the objects, the meshes and the size are those they were cast for (an
/// edit of lights or materials only), and writes into an image handed back by
/// [`VisibilityCache::recycle`] when it has this size. The same image as [`render_cpu`], bit
/// for bit (per-light specular goes to [`render_cpu_f64`] and leaves `cache` alone).
#[must_use]
pub fn render_cpu_reusing(
    scene: &Scene,
    width: u32,
    height: u32,
    options: &ShadingOptions,
    cache: &mut VisibilityCache,
) -> CpuRender {
    if options.polygon_specular() != SpecularMode::TABLE {
        return render_cpu_f64(scene, width, height, options);
    }
    render(scene, width, height, Some(cache), options)
}

fn render(
    scene: &Scene,
    width: u32,
    height: u32,
    mut cache: Option<&mut VisibilityCache>,
    options: &ShadingOptions,
) -> CpuRender {
    let (table, horizon) = (options.table(), options.horizon());
    let tables = MaterialTables::new(table, &scene.materials);
    // Textured quads are shaded with the scalar core calls, like the shape lights.
    let lights: Vec<KernelLight> = scene
        .lights
        .iter()
        .filter(|l| l.texture.is_none())
        .map(|l| KernelLight::new(l, scene.camera.position).with_horizon(horizon))
        .collect();
    let shapes: Vec<LaneShapeLight> = scene.shape_lights.iter().map(LaneShapeLight::new).collect();
    let shape_materials = ShapeMaterials::new(&scene.materials);
    let others = Others { scene, table, tables: &tables, materials: &shape_materials, shapes: &shapes };
    let scalar_only = has_scalar_only_lights(scene);
    let shading = RowShading { tables: &tables, lights: &lights, others: &others, scalar_only };
    let eye = scene.camera.position;
    // Every pixel is written below (each row is shaded whole), so a recycled image serves.
    let spare = cache.as_mut().and_then(|c| c.take_spare(width, height));
    let mut image = spare.unwrap_or_else(|| HdrImage::black(width, height));
    let row_len = width.max(1) as usize;
    let rows = image.pixels.par_chunks_mut(row_len);
    let non_finite_pixels = match cache {
        None => {
            let geometry = SceneGeometry::new(scene);
            let rays = RayRows::new(CameraRays::new(&scene.camera, width, height));
            rows.enumerate()
                .map_init(
                    || {
                        let buffers = (GBuffer::with_capacity(row_len), RowScratch::default());
                        (buffers, Vec::with_capacity(row_len), OtherLights::default())
                    },
                    |((gbuffer, scratch), hits, other), (y, row)| {
                        let keep = scalar_only.then_some(&mut *hits);
                        let buffers = (&mut *gbuffer, &mut *scratch);
                        crate::simd::dispatch::visibility_row(
                            &geometry,
                            &rays,
                            eye,
                            y as u32,
                            row.len() as u32,
                            buffers,
                            keep,
                        );
                        shading.row(gbuffer, hits, other, row)
                    },
                )
                .sum()
        }
        Some(cache) => {
            let stale = cache.prepare(scene, width, height, scalar_only);
            let rays = stale.is_some().then(|| RayRows::new(CameraRays::new(&scene.camera, width, height)));
            let VisibilityCache { geometry, rows: cached_rows, .. } = &mut *cache;
            let geometry = geometry.as_ref().map(|g| &g.geometry);
            let fresh = geometry.zip(rays.as_ref());
            let non_finite = rows
                .zip(cached_rows.par_iter_mut())
                .enumerate()
                .map_init(
                    || (RowScratch::default(), OtherLights::default()),
                    |(scratch, other), (y, (row, cached))| {
                        if let Some((geometry, rays)) = fresh {
                            let keep = scalar_only.then_some(&mut cached.hits);
                            let buffers = (&mut cached.gbuffer, &mut *scratch);
                            crate::simd::dispatch::visibility_row(
                                geometry,
                                rays,
                                eye,
                                y as u32,
                                row.len() as u32,
                                buffers,
                                keep,
                            );
                        }
                        shading.row(&cached.gbuffer, &cached.hits, other, row)
                    },
                )
                .sum();
            if let Some(view) = stale {
                cache.commit(view);
            }
            non_finite
        }
    };
    CpuRender { image, non_finite_pixels }
}

/// What shades a row's G-buffer: the polygon kernel, then the lights it leaves out.
struct RowShading<'a> {
    tables: &'a MaterialTables,
    lights: &'a [KernelLight],
    others: &'a Others<'a>,
    /// Whether the scene has lights the kernel leaves out (then the rows keep their hits).
    scalar_only: bool,
}

impl RowShading<'_> {
    /// Shades `row` from its `gbuffer` (and `hits`, when the scene needs them); returns the
    /// count of non-finite pixels (written as 0).
    fn row(&self, gbuffer: &GBuffer, hits: &[Option<Hit>], other: &mut OtherLights, row: &mut [[f32; 3]]) -> usize {
        let mut non_finite = shade_gbuffer(gbuffer, self.tables, self.lights, row);
        if self.scalar_only {
            non_finite += other.add(self.others, hits, self.others.scene.camera.position, row);
        }
        non_finite
    }
}

/// What [`render_cpu`] needs for the lights its polygon kernel leaves out.
struct Others<'a> {
    scene: &'a Scene,
    table: &'a LtcTable,
    tables: &'a MaterialTables,
    materials: &'a ShapeMaterials,
    shapes: &'a [LaneShapeLight],
}

/// A row's buffer for the lights the polygon kernel leaves out (reused from row to row).
#[derive(Default)]
struct OtherLights {
    extra: Vec<DVec3>,
}

impl OtherLights {
    /// Adds the lights the kernel leaves out to the kernel's `row`, at the `hits` of its pixels:
    /// the shape lights in f64 lanes ([`shade_shape_row`]), the textured quads by the scalar core
    /// calls; what [`shade_point_scalar_only`] computes, up to rounding. A non-finite sum writes
    /// 0 and counts (the return value; a pixel both parts found non-finite counts twice, and
    /// none is expected).
    fn add(&mut self, others: &Others<'_>, hits: &[Option<Hit>], eye: DVec3, row: &mut [[f32; 3]]) -> usize {
        let scene = others.scene;
        self.extra.clear();
        if scene.lights.iter().any(|l| l.texture.is_some()) {
            let textured = |hit: &Option<Hit>| {
                let point = hit.as_ref().and_then(|h| PointShading::new(scene, others.table, h, eye));
                point.map_or(DVec3::ZERO, |p| p.textured_lights(scene))
            };
            self.extra.extend(hits.iter().map(textured));
        } else {
            self.extra.resize(hits.len(), DVec3::ZERO);
        }
        shade_shape_row(hits, eye, others.tables, others.materials, others.shapes, &mut self.extra);
        add_rows(row, hits, &self.extra)
    }
}

/// Adds `extra` to the pixels of `row` that have a hit; a non-finite sum writes 0 and counts.
fn add_rows(row: &mut [[f32; 3]], hits: &[Option<Hit>], extra: &[DVec3]) -> usize {
    let mut non_finite = 0;
    for ((pixel, hit), extra) in row.iter_mut().zip(hits).zip(extra) {
        if hit.is_none() {
            continue;
        }
        let sum = [0, 1, 2].map(|c| pixel[c] + extra[c] as f32);
        if sum.iter().all(|c| c.is_finite()) {
            *pixel = sum;
        } else {
            *pixel = [0.0; 3];
            non_finite += 1;
        }
    }
    non_finite
}

/// Primary visibility of image row `y` (pixels `0..width`): casts the pixel-centre rays (a
/// row at a time, [`SceneGeometry::intersect_row`], with `scratch` its reusable buffers) and
/// writes the hits, relative to `eye`, into `gbuffer` (cleared first, padded after).
pub fn visibility_row(
    geometry: &SceneGeometry,
    rays: &RayRows,
    eye: DVec3,
    y: u32,
    width: u32,
    gbuffer: &mut GBuffer,
    scratch: &mut RowScratch,
) {
    crate::simd::dispatch::visibility_row(geometry, rays, eye, y, width, (gbuffer, scratch), None);
}

/// [`visibility_row`] that also keeps the f64 hits (one per pixel) in `hits` when given.
/// Inlined, with what it calls, into [`crate::simd::dispatch::visibility_row`]'s AVX2 function,
/// where LLVM vectorises the row loops four f64 wide.
#[inline(always)]
pub(crate) fn visibility_row_keeping(
    geometry: &SceneGeometry,
    rays: &RayRows,
    eye: DVec3,
    y: u32,
    width: u32,
    (gbuffer, scratch): (&mut GBuffer, &mut RowScratch),
    mut hits: Option<&mut Vec<Option<Hit>>>,
) {
    gbuffer.reset(width as usize);
    if let Some(hits) = hits.as_deref_mut() {
        hits.clear();
    }
    geometry.intersect_row(rays, y, width, scratch, &mut GBufferRow { gbuffer, eye, hits });
}

/// A row's hits into its G-buffer (and kept, when asked).
struct GBufferRow<'a> {
    gbuffer: &'a mut GBuffer,
    eye: DVec3,
    hits: Option<&'a mut Vec<Option<Hit>>>,
}

impl RowHits for GBufferRow<'_> {
    #[inline(always)]
    fn hit(&mut self, x: usize, hit: Option<Hit>) {
        self.gbuffer.set(x, hit.as_ref(), self.eye);
        if let Some(hits) = self.hits.as_deref_mut() {
            hits.push(hit);
        }
    }
}

/// The f64 renderer: [`shade_point`] at every pixel, rows in parallel. The reference that
/// [`render_cpu`]'s kernel is tested against, the baseline of its benchmark, and the renderer
/// of per-light specular: for accuracy studies and offline images, not real time.
#[must_use]
pub fn render_cpu_f64(scene: &Scene, width: u32, height: u32, options: &ShadingOptions) -> CpuRender {
    let rays = CameraRays::new(&scene.camera, width, height);
    let geometry = SceneGeometry::new(scene);
    let mut image = HdrImage::black(width, height);
    let non_finite_pixels = image
        .pixels
        .par_chunks_mut(width.max(1) as usize)
        .enumerate()
        .map(|(y, row)| {
            let mut non_finite = 0;
            for (x, pixel) in row.iter_mut().enumerate() {
                let ray = rays.ray(x as u32, y as u32);
                let Some(hit) = geometry.intersect(&ray) else { continue };
                let rgb = shade_point(scene, options, &hit, ray.origin).as_vec3().to_array();
                if rgb.iter().all(|c| c.is_finite()) {
                    *pixel = rgb;
                } else {
                    non_finite += 1;
                }
            }
            non_finite
        })
        .sum();
    CpuRender { image, non_finite_pixels }
}

/// Linear RGB radiance toward `eye` at `hit` from every light of `scene` (see the
/// [module docs](self)), in f64, shaded as `options` say.
///
/// - Untextured polygon lights: with [`Horizon::Clip`] clipped to the horizon (exact); with
///   [`Horizon::SphereApproximation`] their unclipped transformed form-factor vector through
///   the horizon-clipped sphere (`polylight::horizon`), specular and diffuse alike, as the GPU
///   renderer's sphere mode does. In both, a one-sided light seen from behind and a light
///   wholly below the horizon give exactly 0 (so the approximation cannot leak light from below
///   the surface). Their specular is the table's split, or per light
///   ([`ShadingOptions::polygon_specular`]): `polylight::PerLightLobe` per light, set up once per
///   point from the point's own table lookup, its Schlick weight and lobe ratio applied per
///   colour channel.
/// - Textured quads and shape lights: clipped, with the table's specular, in every mode.
#[must_use]
pub fn shade_point(scene: &Scene, options: &ShadingOptions, hit: &Hit, eye: DVec3) -> DVec3 {
    let Some(point) = PointShading::new(scene, options.table(), hit, eye) else { return DVec3::ZERO };
    let untextured = scene.lights.iter().filter(|l| l.texture.is_none());
    let mode = options.polygon_specular();
    let mut radiance = DVec3::ZERO;
    if mode == SpecularMode::TABLE {
        for light in untextured {
            radiance += point.polygon(light, options.horizon());
        }
    } else {
        let material = &scene.materials[hit.material];
        let lobe = PerLightLobe::from_lookup(point.lobe, point.entry, material.alpha(), point.local_view);
        let f0 = material.f0();
        for light in untextured {
            let Some((polygon, sides)) = point.local_polygon(light) else { continue };
            let terms = lobe.integrate(&polygon, sides, mode);
            let specular = f0.to_array().map(|f0| terms.specular(f0));
            radiance +=
                light.radiance() * (point.diffuse_color * form_factor(&polygon, sides) + DVec3::from_array(specular));
        }
    }
    radiance + point.scalar_only_lights(scene)
}

/// What [`render_cpu`]'s kernel leaves out, at one point: the textured quads and shape lights of
/// `scene`, in f64 exactly as [`shade_point`] computes them (0 when there are none).
#[must_use]
pub fn shade_point_scalar_only(scene: &Scene, options: &ShadingOptions, hit: &Hit, eye: DVec3) -> DVec3 {
    PointShading::new(scene, options.table(), hit, eye).map_or(DVec3::ZERO, |point| point.scalar_only_lights(scene))
}

/// Whether `scene` has lights that [`render_cpu`] shades outside its kernel.
fn has_scalar_only_lights(scene: &Scene) -> bool {
    !scene.shape_lights.is_empty() || scene.lights.iter().any(|l| l.texture.is_some())
}

/// One shading point: its frame, the material's lobe and albedos, shared by every light.
struct PointShading {
    position: DVec3,
    to_local: DMat3,
    lobe: SpecularLobe,
    /// The table entry `lobe` came from (per-light shading reuses the lookup).
    entry: TableEntry,
    /// The unit view in the local frame.
    local_view: DVec3,
    /// `f0 norm + (1 - f0) fresnel` per channel.
    specular_albedo: DVec3,
    diffuse_color: DVec3,
}

impl PointShading {
    /// `None` when the view is at or below the horizon (black).
    fn new(scene: &Scene, table: &LtcTable, hit: &Hit, eye: DVec3) -> Option<Self> {
        let frame = ShadingFrame::new(hit.normal, eye - hit.position).ok()?;
        let material = &scene.materials[hit.material];
        // The lobe depends on the view and material only: one lookup per point, whose `norm` and
        // `fresnel` give the specular albedo per colour channel.
        let (lobe, entry) = SpecularLobe::unit(table, material.alpha(), frame.local_view());
        let (norm, fresnel) = (f64::from(entry.norm), f64::from(entry.fresnel));
        let f0 = material.f0();
        Some(Self {
            position: hit.position,
            to_local: frame.to_local_matrix(),
            lobe,
            entry,
            local_view: frame.local_view(),
            specular_albedo: f0 * norm + (DVec3::ONE - f0) * fresnel,
            diffuse_color: material.diffuse_color(),
        })
    }

    /// An untextured polygon light in the local frame, or `None` where it gives exactly 0.
    fn local_polygon(&self, light: &Light) -> Option<(Polygon, Sides)> {
        let sides = if light.two_sided { Sides::Two } else { Sides::One };
        // One-sided and seen from behind or edge-on: exactly 0, as polylight gives.
        if sides == Sides::One && (self.position - light.vertices[0]).dot(light.normal()) <= 0.0 {
            return None;
        }
        let polygon = light.polygon.relative_to(self.position, self.to_local);
        // Entirely below the horizon: exactly 0 too.
        if polygon.vertices().iter().all(|v| v.z <= 0.0) {
            return None;
        }
        Some((polygon, sides))
    }

    /// An untextured polygon light.
    fn polygon(&self, light: &Light, horizon: Horizon) -> DVec3 {
        let Some((polygon, sides)) = self.local_polygon(light) else { return DVec3::ZERO };
        let integral = self.lobe.integrate_with(&polygon, sides, horizon);
        let diffuse = match horizon {
            Horizon::Clip => form_factor(&polygon, sides),
            Horizon::SphereApproximation => transformed_sphere_form_factor(&polygon, sides, DMat3::IDENTITY),
        };
        light.radiance() * (self.diffuse_color * diffuse + self.specular_albedo * integral)
    }

    /// A textured quad (Heitz et al. 2016, section 5.2, eq. 14): the LTC integral (the horizon
    /// clipped first, as for untextured lights) times the prefiltered texture under the lobe,
    /// and the clipped form factor times the texture under the cosine.
    fn textured(&self, light: &Light, texture: &LightTexture) -> DVec3 {
        // Validated when the scene was read (4 vertices, convex); a rigid motion keeps it so.
        let Ok(quad) = TexturedQuad::new(light.polygon.relative_to(self.position, self.to_local)) else {
            return DVec3::ZERO;
        };
        let sides = if light.two_sided { Sides::Two } else { Sides::One };
        let texture = &*texture.texture;
        let specular = textured_form_factor(&quad, sides, self.lobe.m_inv, true, texture);
        let diffuse = textured_form_factor(&quad, sides, DMat3::IDENTITY, false, texture);
        light.radiance() * (self.diffuse_color * diffuse + self.specular_albedo * specular)
    }

    /// A tube, disk, ellipse or sphere light (Heitz and Hill 2017, `polylight::shape`).
    fn shape(&self, light: &ShapeLight) -> DVec3 {
        let shape = light.shape.relative_to(self.position, self.to_local);
        let specular = shape.integrate(self.lobe.m_inv);
        let diffuse = shape.integrate(DMat3::IDENTITY);
        light.radiance() * (self.diffuse_color * diffuse + self.specular_albedo * specular)
    }

    /// The textured quads and shape lights of `scene`.
    fn scalar_only_lights(&self, scene: &Scene) -> DVec3 {
        self.textured_lights(scene) + scene.shape_lights.iter().map(|l| self.shape(l)).sum::<DVec3>()
    }

    /// The textured quads of `scene`.
    fn textured_lights(&self, scene: &Scene) -> DVec3 {
        scene.lights.iter().filter_map(|l| l.texture.as_ref().map(|t| self.textured(l, t))).sum()
    }
}
