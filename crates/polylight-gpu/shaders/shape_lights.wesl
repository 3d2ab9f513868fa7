// The scene's shape lights in the shading pass (binding 8): moved to the shading point's local
// frame and integrated by shapes.wgsl, as polylight_render::shade_point does with
// Shape::relative_to + Shape::{specular, diffuse}.

import package::common::frame;
import polylight::shapes::{ShapeLight, SHAPE_LIGHT_TWO_SIDED, shape_clamp, tube_integrate};
import polylight::ellipse::{ellipse_integrate, sphere_diffuse, sphere_integrate};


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
    let m_inv = mat3x3<f32>(vec3<f32>(m.x, 0.0, m.y), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(m.z, 0.0, m.w));
    let identity = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    let to_local = transpose(mat3x3<f32>(t1, t2, n));
    var radiance = vec3<f32>(0.0);
    if SHADE_TUBE_LIGHTS && frame.tube_end > 0u {
        var i = 0u;
        loop {
            let s = shape_lights[i];
            let p0 = to_local * (s.a - p);
            let p1 = p0 + to_local * s.b;
            let specular = shape_clamp(tube_integrate(p0, p1, s.radius, m_inv));
            let form_factor = shape_clamp(tube_integrate(p0, p1, s.radius, identity));
            radiance += s.radiance * (diffuse * form_factor + specular_albedo * specular);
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
            let center = to_local * (s.a - p);
            let u = to_local * s.b;
            let v = to_local * s.c;
            let two_sided = (s.flags & SHAPE_LIGHT_TWO_SIDED) != 0u;
            let specular = shape_clamp(ellipse_integrate(center, u, v, two_sided, m_inv));
            let form_factor = shape_clamp(ellipse_integrate(center, u, v, two_sided, identity));
            radiance += s.radiance * (diffuse * form_factor + specular_albedo * specular);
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
            let center = to_local * (s.a - p);
            let specular = shape_clamp(sphere_integrate(center, s.radius, m_inv));
            let form_factor = shape_clamp(sphere_diffuse(center, s.radius));
            radiance += s.radiance * (diffuse * form_factor + specular_albedo * specular);
            continuing {
                i++;
                break if i >= frame.shape_lights;
            }
        }
    }
    return radiance;
}
