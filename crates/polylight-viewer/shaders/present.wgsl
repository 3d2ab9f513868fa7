// polylight view: the view's final colour, one full-screen triangle.
// Mode 0 shows the LTC radiance, 1 the Monte Carlo reference, 2 their difference
// mean_c |ltc - ref| / max(|ref|, eps) through viridis (polylight compare's heat map).
// The mode and the OETF are pipeline constants, not uniforms: a software rasteriser (llvmpipe)
// runs every branch of a shader, so each pipeline holds only its own (1280x720 LTC on
// llvmpipe: the pass took about 12 ms with all branches).
// Radiance goes through the PNG pipeline of polylight_render::image_out: exposure, Narkowicz's
// ACES fit clamped to [0, 1], then the sRGB OETF (skipped when the target is an sRGB format,
// whose store applies it).

// The mode (0, 1, 2 as above) and whether to apply the sRGB OETF (false for sRGB targets).
override MODE: u32 = 0u;
override APPLY_OETF: bool = true;

struct Params {
    exposure: f32,
    heat_max: f32,
    eps: f32,
    pad: f32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var ltc_radiance: texture_2d<f32>;
@group(0) @binding(2) var reference_radiance: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// Narkowicz 2016, "ACES Filmic Tone Mapping Curve": x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14).
// From 8 on the curve is clamped to 1; returned directly, so y^2 overflowing f32 (inf / inf)
// cannot make a bright pixel black.
fn aces_fitted(x: vec3<f32>) -> vec3<f32> {
    let y = max(x, vec3<f32>(0.0));
    let curve = clamp(y * (2.51 * y + 0.03) / (y * (2.43 * y + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
    return select(curve, vec3<f32>(1.0), y >= vec3<f32>(8.0));
}

// IEC 61966-2-1: 12.92 y below 0.0031308, else 1.055 y^(1/2.4) - 0.055.
fn srgb_oetf(y: vec3<f32>) -> vec3<f32> {
    let lo = 12.92 * y;
    let hi = 1.055 * pow(max(y, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, y <= vec3<f32>(0.0031308));
}

// sRGB -> linear, for an sRGB target (so the store's OETF gives back the sRGB value).
fn srgb_eotf(v: vec3<f32>) -> vec3<f32> {
    let lo = v / 12.92;
    let hi = pow((v + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, v <= vec3<f32>(0.04045));
}

// fn viridis(t: f32) -> vec3<f32> (sRGB-encoded, t clamped to [0, 1]) is appended to this file
// by src/present_shader.rs, generated from polylight::viridis::STOPS (polylight compare's map).

@fragment
fn fs_present(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(ltc_radiance));
    let p = clamp(vec2<i32>(position.xy), vec2<i32>(0), size - 1);
    var encoded: vec3<f32>;
    if MODE == 2u {
        let a = textureLoad(ltc_radiance, p, 0).rgb;
        let b = textureLoad(reference_radiance, p, 0).rgb;
        let rel = abs(a - b) / max(abs(b), vec3<f32>(params.eps));
        encoded = viridis((rel.x + rel.y + rel.z) / 3.0 / params.heat_max);
    } else {
        var x: vec3<f32>;
        if MODE == 1u {
            x = textureLoad(reference_radiance, p, 0).rgb;
        } else {
            x = textureLoad(ltc_radiance, p, 0).rgb;
        }
        let mapped = aces_fitted(x * params.exposure);
        if !APPLY_OETF {
            return vec4<f32>(mapped, 1.0);
        }
        encoded = srgb_oetf(mapped);
    }
    if !APPLY_OETF {
        return vec4<f32>(srgb_eotf(encoded), 1.0);
    }
    return vec4<f32>(encoded, 1.0);
}
