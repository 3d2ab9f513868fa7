// The scene's shape lights in the shading pass (binding 8), shaded by polylight::shapes'
// per-kind *_light_integrals, as polylight_render::shade_point does with Shape::relative_to +
// Shape::{specular, diffuse}.

import package::common::frame;
import polylight::frame::frame_to_local;
import polylight::table::ltc_matrix;
import polylight::shapes::{ShapeLight, ellipse_light_integrals, sphere_light_integrals, tube_light_integrals};


@group(0) @binding(8) var<storage, read> shape_lights: array<ShapeLight>;

// Sum over shape lights of L_e (c_d E + S): E = Shape::diffuse (M = I), S = specular_albedo
// times Shape::integrate(M^-1), in the frame (t1, t2, n) at p; m is the table's M^-1
// [[x, 0, z], [0, 1, 0], [y, 0, w]] (rows) as ltc_lookup returns it. One loop per kind over its
// range of the (sorted) buffer, in do-while form and skipped when empty, with no branch on the
// kind inside: on llvmpipe a branch inside a loop costs both of its sides (cast_analytic).
// Each kind's loop is compiled in only for frames with such lights (SHADE_* overrides).
override SHADE_TUBE_LIGHTS: bool = true;
override SHADE_ELLIPSE_LIGHTS: bool = true;
override SHADE_SPHERE_LIGHTS: bool = true;

fn shade_shape_lights(
    p: vec3<f32>,
    t1: vec3<f32>,
    t2: vec3<f32>,
    n: vec3<f32>,
    m: vec4<f32>,
    diffuse: vec3<f32>,
    specular_albedo: vec3<f32>,
) -> vec3<f32> {
    let m_inv = ltc_matrix(m);
    let to_local = frame_to_local(t1, t2, n);
    var radiance = vec3<f32>(0.0);
    if SHADE_TUBE_LIGHTS && frame.tube_end > 0u {
        var i = 0u;
        loop {
            let s = shape_lights[i];
            let e = tube_light_integrals(s, p, to_local, m_inv);
            radiance += s.radiance * (diffuse * e.diffuse + specular_albedo * e.specular);
            continuing {
                i++;
                break if i >= frame.tube_end;
            }
        }
    }
    if SHADE_ELLIPSE_LIGHTS && frame.ellipse_end > frame.tube_end {
        var i = frame.tube_end;
        loop {
            let s = shape_lights[i];
            let e = ellipse_light_integrals(s, p, to_local, m_inv);
            radiance += s.radiance * (diffuse * e.diffuse + specular_albedo * e.specular);
            continuing {
                i++;
                break if i >= frame.ellipse_end;
            }
        }
    }
    if SHADE_SPHERE_LIGHTS && frame.shape_lights > frame.ellipse_end {
        var i = frame.ellipse_end;
        loop {
            let s = shape_lights[i];
            let e = sphere_light_integrals(s, p, to_local, m_inv);
            radiance += s.radiance * (diffuse * e.diffuse + specular_albedo * e.specular);
            continuing {
                i++;
                break if i >= frame.shape_lights;
            }
        }
    }
    return radiance;
}
