// The shape-light math without any binding (polylight::{horizon, line, ellipse, shapes}): what
// polylight_gpu::shaders::SHAPE_FUNCTIONS_WGSL composes, for test kernels to append their
// own entry point to.

import polylight::horizon::{clipped_cap_form_factor, edge_vector_from};
import polylight::line::line_integral;
import polylight::shapes::shape_integrate;
