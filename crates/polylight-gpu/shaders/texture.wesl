// Textured quad lights (Heitz, Dupuy, Hill and Neubelt 2016, section 5.2 "Textured lights",
// eq. 14): the LTC integral of the quad times its prefiltered texture fetched under the lobe,
// the same math as polylight::texture::{shade_textured, TextureFetch, PrefilteredTexture::sample}
// (f64 there, f32 here). Specular and diffuse each get their own fetch. Host twin:
// polylight_gpu::light_texture.
//
// Texels: every level of every distinct texture, row-major from the top of the padded domain,
// concatenated in one storage buffer of rgb (w unused); each light names its texture's levels
// by (first texel, width, height). Filtering is done here (bilinear within a level, linear
// between levels), exactly as PrefilteredTexture::sample does in f64: no sampler, so no
// float32-filterable requirement and no 8-bit filter weights.

import polylight::float::not_finite;
import polylight::table::apply_m_inv;
import polylight::polygon::{Light, convex_clip_edge, convex_clip_finish, convex_clip_start, light_setup};
import polylight::texture::tex_fetch;

// One textured quad: its polygon as an untextured light (vertices in texture-coordinate order)
// and where its texture's levels are. Host twin: light_texture::TexturedLightData.
struct TexturedLight {
    light: Light,
    // max(W, H) of the original image in texels (PrefilteredTexture::level_of's scale).
    max_side: f32,
    // The border on each side as a fraction of the image, bx / W and by / H (sample_level).
    pad_u: f32,
    pad_v: f32,
    level_count: u32,
    // Level k: (first texel in `light_texels`, width, height, 0).
    levels: array<vec4<u32>, 32>,
}

// Host twin: light_texture::TexturedHeader, then the lights.
struct TexturedLights {
    count: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
    lights: array<TexturedLight>,
}

@group(0) @binding(12) var<storage, read> textured: TexturedLights;
@group(0) @binding(13) var<storage, read> light_texels: array<vec4<f32>>;

// PrefilteredTexture::sample_level: level k of light i's texture at uv, bilinear between texel
// centres, clamp to edge, written a + t (b - a) so equal texels give exactly that texel.
fn tex_sample_level(i: u32, k: u32, uv_in: vec2<f32>) -> vec3<f32> {
    let level = textured.lights[i].levels[k];
    var uv = uv_in;
    if not_finite(uv.x) || not_finite(uv.y) {
        uv = vec2<f32>(0.5);
    }
    let pad = vec2<f32>(textured.lights[i].pad_u, textured.lights[i].pad_v);
    let s = (uv + pad) / (1.0 + 2.0 * pad);
    let size = vec2<f32>(f32(level.y), f32(level.z));
    let x = clamp(s * size - 0.5, vec2<f32>(0.0), size - 1.0);
    let x0 = floor(x);
    let t = x - x0;
    let i0 = vec2<u32>(x0);
    let i1 = min(i0 + 1u, level.yz - 1u);
    let row0 = level.x + i0.y * level.y;
    let row1 = level.x + i1.y * level.y;
    let a = light_texels[row0 + i0.x].xyz;
    let b = light_texels[row0 + i1.x].xyz;
    let c = light_texels[row1 + i0.x].xyz;
    let d = light_texels[row1 + i1.x].xyz;
    let top = a + t.x * (b - a);
    let bottom = c + t.x * (d - c);
    return top + t.y * (bottom - top);
}

// PrefilteredTexture::sample: the level of blur sigma (uv units) by level_of (linear in sigma
// up to one texel, then 1 + log2), clamped to the last level; trilinear between the two levels
// around it.
fn tex_sample(i: u32, uv: vec2<f32>, sigma: f32) -> vec3<f32> {
    let count = max(textured.lights[i].level_count, 1u);
    let texels = sigma * textured.lights[i].max_side;
    var lod = max(texels, 0.0);
    if texels > 1.0 {
        lod = 1.0 + log2(texels);
    }
    lod = min(lod, f32(count - 1u));
    let k = u32(floor(lod));
    let a = tex_sample_level(i, k, uv);
    let t = lod - f32(k);
    if k + 1u >= count || t == 0.0 {
        return a;
    }
    return a + t * (tex_sample_level(i, k + 1u, uv) - a);
}

// A textured quad's response at a point: the diffuse form factor and the LTC specular integral,
// each times the texture fetched for its own lobe (no albedo, no radiance).
struct TexturedResponse {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    // Each fetch's (u, v, sigma), 0 where the integral is 0: only the texture test reads them.
    // They cost shade nothing: shade_textured_lights reads only diffuse and specular, so after
    // inlining these are dead stores, which the driver's compiler (LLVM on llvmpipe) removes.
    diffuse_fetch: vec3<f32>,
    specular_fetch: vec3<f32>,
}

// textured_form_factor(quad, sides, I, false) and textured_form_factor(quad, sides, m_inv, true)
// (= polylight::texture::integral_and_fetch, then the fetch) for textured light i at p in the
// frame (t1, t2, n): integrate_convex's clipping and zeros with vector sums, so the integrals
// are its z components and the fetch directions the sums themselves.
fn textured_response(i: u32, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> TexturedResponse {
    let count = min(textured.lights[i].light.vertex_count, 16u);
    let setup = light_setup(
        textured.lights[i].light.two_sided != 0u,
        textured.lights[i].light.centroid,
        textured.lights[i].light.normal,
        textured.lights[i].light.offsets[0].xyz,
        textured.lights[i].light.radius,
        p, t1, t2, n, m_inv,
    );
    var clip = convex_clip_start();
    var a = setup.local * textured.lights[i].light.offsets[0].xyz;
    var k = 0u;
    loop {
        let b = setup.local * textured.lights[i].light.offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
        clip = convex_clip_edge(clip, setup, m_inv, a, b, true);
        a = b;
        continuing {
            k++;
            break if k >= count;
        }
    }
    let sums = convex_clip_finish(clip, setup, m_inv, true);
    let ok = sums.lit;
    // The lobes' average directions, pointing to the light.
    let d_dir = sums.orientation * sums.diffuse;
    let s_dir = sums.orientation * sums.specular;
    let d_integral = select(0.0, max(d_dir.z, 0.0), ok);
    let s_integral = select(0.0, max(s_dir.z, 0.0), ok);
    let local = setup.local;
    let base = setup.base;
    let specular_base = setup.specular_base;
    var out = TexturedResponse(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    // The quad in both spaces (texture-coordinate order: the light's first four vertices).
    let r0 = local * textured.lights[i].light.offsets[0].xyz;
    let r1 = local * textured.lights[i].light.offsets[1].xyz;
    let r2 = local * textured.lights[i].light.offsets[2].xyz;
    let r3 = local * textured.lights[i].light.offsets[3].xyz;
    if d_integral > 0.0 {
        let fetch = tex_fetch(base, r0, r1, r2, r3, d_dir);
        out.diffuse = d_integral * tex_sample(i, fetch.uv, fetch.sigma);
        out.diffuse_fetch = vec3<f32>(fetch.uv, fetch.sigma);
    }
    if s_integral > 0.0 {
        let q0 = apply_m_inv(m_inv, r0);
        let q1 = apply_m_inv(m_inv, r1);
        let q2 = apply_m_inv(m_inv, r2);
        let q3 = apply_m_inv(m_inv, r3);
        let fetch = tex_fetch(specular_base, q0, q1, q2, q3, s_dir);
        out.specular = s_integral * tex_sample(i, fetch.uv, fetch.sigma);
        out.specular_fetch = vec3<f32>(fetch.uv, fetch.sigma);
    }
    return out;
}

// Every textured light's L_e (c_d E_tex + albedo S_tex) at p (shade's light loops).
fn shade_textured_lights(
    p: vec3<f32>,
    t1: vec3<f32>,
    t2: vec3<f32>,
    n: vec3<f32>,
    m_inv: vec4<f32>,
    diffuse_color: vec3<f32>,
    specular_albedo: vec3<f32>,
) -> vec3<f32> {
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < textured.count; i++) {
        let r = textured_response(i, p, t1, t2, n, m_inv);
        radiance += textured.lights[i].light.radiance * (diffuse_color * r.diffuse + specular_albedo * r.specular);
    }
    return radiance;
}
