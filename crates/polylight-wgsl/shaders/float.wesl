// polylight::float: f32 classification that holds under compilers assuming finite floats.

// Inf or NaN, by the exponent bits (robust to compilers that assume finite floats).
fn not_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}
