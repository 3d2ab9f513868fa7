// polylight::horizon's sphere approximation for polygon lights (Heitz and Hill, "Real-Time
// Line- and Disk-Light Shading with Linearly Transformed Cosines", SIGGRAPH 2017 course: the
// clipless horizon), i.e. polylight::horizon::transformed_sphere_form_factor: the unclipped
// polygon's vector form factor, under I and under M^-1, taken as that of a spherical cap whose
// horizon-clipped form factor has a closed form (horizon.wesl). Pure functions: feed each edge
// o -> next (vertices times the set-up's `local`) to sphere_approximation_edge, starting from
// sphere_approximation_start, then sphere_approximation_finish; or sphere_approximation_integrals
// for a whole Light.

import package::table::apply_m_inv;
import package::polygon::{Light, LightSetup, light_setup};
import package::horizon::{edge_vector_from, sphere_form_factor};

// The unclipped contour's vector form factors so far, and whether a vertex is above the horizon.
struct SphereApproximation {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    above: bool,
}

fn sphere_approximation_start() -> SphereApproximation {
    return SphereApproximation(vec3<f32>(0.0), vec3<f32>(0.0), false);
}

fn sphere_approximation_edge(s: SphereApproximation, setup: LightSetup, m_inv: vec4<f32>, o: vec3<f32>, next: vec3<f32>) -> SphereApproximation {
    var out = s;
    let e = next - o;
    out.above = out.above || setup.base.z + o.z > 0.0;
    out.diffuse += edge_vector_from(setup.base + o, e);
    out.specular += edge_vector_from(setup.specular_base + apply_m_inv(m_inv, o), apply_m_inv(m_inv, e));
    return out;
}

// (diffuse, specular), oriented toward the emitting side, through sphere_form_factor. The zeros
// of the clipped path: a one-sided light seen from behind or edge-on, and a light with no
// vertex above the horizon (shade_point's early-outs), give exactly 0.
fn sphere_approximation_finish(s: SphereApproximation, setup: LightSetup) -> vec2<f32> {
    let lit = setup.lit && s.above && setup.largest > 0.0;
    // Seen from the origin, a light lit from its front is counter-clockwise: flip it.
    let orientation = select(1.0, -1.0, setup.side > 0.0);
    let result = vec2<f32>(sphere_form_factor(orientation * s.diffuse), sphere_form_factor(orientation * s.specular));
    return select(vec2<f32>(0.0), result, lit);
}

// (diffuse, specular) of `light` at p in the frame (t1, t2, n), m_inv the table's M^-1.
fn sphere_approximation_integrals(light: Light, p: vec3<f32>, t1: vec3<f32>, t2: vec3<f32>, n: vec3<f32>, m_inv: vec4<f32>) -> vec2<f32> {
    let count = min(light.vertex_count, 16u);
    let setup = light_setup(light.two_sided != 0u, light.centroid, light.normal, light.offsets[0].xyz, light.radius, p, t1, t2, n, m_inv);
    var s = sphere_approximation_start();
    var o = setup.local * light.offsets[0].xyz;
    // Do-while: a light has at least 3 vertices.
    var k = 0u;
    loop {
        let next = setup.local * light.offsets[select(k + 1u, 0u, k + 1u == count)].xyz;
        s = sphere_approximation_edge(s, setup, m_inv, o, next);
        o = next;
        continuing {
            k++;
            break if k >= count;
        }
    }
    return sphere_approximation_finish(s, setup);
}
