// Shape lights: the dispatch of polylight::shape::Shape in f32 (pure functions, no bindings;
// line.wgsl, ellipse.wgsl and horizon.wgsl hold the math). Everything in the local shading
// frame (normal +z), positions relative to the shading point.

import package::ellipse::{disk_integrate, ellipse_integrate, sphere_diffuse, sphere_integrate};
import package::line::{line_integral_near_unit, line_scale};

// One tube, ellipse (disk) or sphere light, world space. Host twin: polylight_wgsl::ShapeLightData.
struct ShapeLight {
    // Emitted radiance color * intensity.
    radiance: vec3<f32>,
    // SHAPE_LIGHT_TUBE, SHAPE_LIGHT_ELLIPSE or SHAPE_LIGHT_SPHERE.
    kind: u32,
    // Tube: p0; ellipse and sphere: the centre.
    a: vec3<f32>,
    // Tube and sphere radius.
    radius: f32,
    // Tube: p1 - p0 (f64 difference on the host); ellipse: axis_u.
    b: vec3<f32>,
    // SHAPE_LIGHT_TWO_SIDED (ellipses).
    flags: u32,
    // Ellipse: axis_v.
    c: vec3<f32>,
    pad0: u32,
}

// Host twin: polylight_wgsl::shape_light_kind.
const SHAPE_LIGHT_TUBE: u32 = 0u;
const SHAPE_LIGHT_ELLIPSE: u32 = 1u;
const SHAPE_LIGHT_SPHERE: u32 = 2u;
// Flag bits (polylight_wgsl::shape_light_flags): the ellipse is two-sided. (Tubes carry no caps bit:
// see tube_integrate.)
const SHAPE_LIGHT_TWO_SIDED: u32 = 1u;

// polylight::shape::Tube::integrate (Heitz and Hill, "Real-Time Line- and Disk-Light Shading
// with Linearly Transformed Cosines", SIGGRAPH 2017 course): the side is the line integral
// times the projected diameter 2 r, the ends one-sided disks facing out along the axis. Caps
// or not, the core shades an open end as the same disk (the inner wall seen through it emits
// radiance 1 too: polylight::shape::tube explains the see-through error), so caps are not
// uploaded. The side is dimensionless (2 r times an integral of units 1 / length): r and the
// segment are divided by the same line_scale, which keeps every f32 term near 1 (line.wgsl).
fn tube_integrate(p0: vec3<f32>, p1: vec3<f32>, radius: f32, m_inv: mat3x3<f32>) -> f32 {
    let axis = normalize(p1 - p0);
    // line_scale > 0: Tube::new rejects p0 = p1 (else NaN here, as from `axis`: shape_clamp's 0).
    let inv = 1.0 / line_scale(p0, p1);
    let side = 2.0 * (radius * inv) * line_integral_near_unit(p0 * inv, p1 * inv, m_inv);
    return side + disk_integrate(p1, axis, radius, m_inv) + disk_integrate(p0, -axis, radius, m_inv);
}

// NaN by the exponent and mantissa bits (robust to compilers that assume finite floats).
fn shape_is_nan(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u;
}

// Shape::integrate's clamp: a normalised distribution integrates to at most 1 over any set of
// directions; NaN gives 0.
fn shape_clamp(value: f32) -> f32 {
    return select(clamp(value, 0.0, 1.0), 0.0, shape_is_nan(value));
}

// One shape light's diffuse form factor (M = I) and LTC specular integral (the table's
// M^-1), each clamped by shape_clamp: polylight::shade_shape's two integrals in f32.
struct ShapeIntegrals {
    diffuse: f32,
    specular: f32,
}

const SHAPE_IDENTITY: mat3x3<f32> = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));

// The per-kind entries a shader calls for a ShapeLight s in world space, seen from the world
// point p: to_local = frame::frame_to_local(t1, t2, n), m_inv = table::ltc_matrix(entry.m_inv).
// Radiance: s.radiance (diffuse_color diffuse + specular_albedo specular). One function per kind
// so that a loop over one kind's range holds no branch on the kind.
fn tube_light_integrals(s: ShapeLight, p: vec3<f32>, to_local: mat3x3<f32>, m_inv: mat3x3<f32>) -> ShapeIntegrals {
    let p0 = to_local * (s.a - p);
    let p1 = p0 + to_local * s.b;
    let specular = shape_clamp(tube_integrate(p0, p1, s.radius, m_inv));
    return ShapeIntegrals(shape_clamp(tube_integrate(p0, p1, s.radius, SHAPE_IDENTITY)), specular);
}

fn ellipse_light_integrals(s: ShapeLight, p: vec3<f32>, to_local: mat3x3<f32>, m_inv: mat3x3<f32>) -> ShapeIntegrals {
    let center = to_local * (s.a - p);
    let u = to_local * s.b;
    let v = to_local * s.c;
    let two_sided = (s.flags & SHAPE_LIGHT_TWO_SIDED) != 0u;
    let specular = shape_clamp(ellipse_integrate(center, u, v, two_sided, m_inv));
    return ShapeIntegrals(shape_clamp(ellipse_integrate(center, u, v, two_sided, SHAPE_IDENTITY)), specular);
}

fn sphere_light_integrals(s: ShapeLight, p: vec3<f32>, to_local: mat3x3<f32>, m_inv: mat3x3<f32>) -> ShapeIntegrals {
    let center = to_local * (s.a - p);
    let specular = shape_clamp(sphere_integrate(center, s.radius, m_inv));
    return ShapeIntegrals(shape_clamp(sphere_diffuse(center, s.radius)), specular);
}

// polylight::shape::Shape::integrate: ∫ D over the light for the LTC with inverse matrix m_inv
// (the identity: the diffuse form factor), clamped. Tube: a = p0, b = p1; ellipse: a = centre,
// b = axis_u, c = axis_v; sphere: a = centre. The shading pass calls the same functions in one
// loop per kind (shape_lights.wgsl); this dispatch is the test kernel's entry to them.
fn shape_integrate(kind: u32, a: vec3<f32>, radius: f32, b: vec3<f32>, c: vec3<f32>, flags: u32, m_inv: mat3x3<f32>) -> f32 {
    var value = 0.0;
    if kind == SHAPE_LIGHT_TUBE {
        value = tube_integrate(a, b, radius, m_inv);
    } else if kind == SHAPE_LIGHT_ELLIPSE {
        value = ellipse_integrate(a, b, c, (flags & SHAPE_LIGHT_TWO_SIDED) != 0u, m_inv);
    } else if all(m_inv[0] == vec3<f32>(1.0, 0.0, 0.0)) && all(m_inv[1] == vec3<f32>(0.0, 1.0, 0.0))
        && all(m_inv[2] == vec3<f32>(0.0, 0.0, 1.0)) {
        value = sphere_diffuse(a, radius);
    } else {
        value = sphere_integrate(a, radius, m_inv);
    }
    return shape_clamp(value);
}
