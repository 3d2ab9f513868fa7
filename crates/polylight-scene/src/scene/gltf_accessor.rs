//! Bounds-checked reading of glTF 2.0 accessors (positions, normals, indices).
//!
//! The `gltf` crate's readers assume a file whose byte ranges and component types are right
//! (they panic or debug-assert otherwise), so the few accessors a mesh needs are read here
//! directly from the buffer bytes, checking every range with overflow-checked arithmetic
//! (glTF 2.0 spec, section 3.6.2 "Accessors": an element `k` starts at
//! `view.byteOffset + accessor.byteOffset + k * stride`, stride defaulting to the element size).

use glam::DVec3;
use gltf::accessor::{DataType, Dimensions};

/// The bytes of each element of `accessor`, checked to lie inside its buffer view and buffer.
fn elements<'b>(
    accessor: &gltf::Accessor<'_>,
    buffers: &'b [gltf::buffer::Data],
    element_size: usize,
) -> Result<Vec<&'b [u8]>, String> {
    if accessor.sparse().is_some() {
        return Err("sparse accessors are not supported".into());
    }
    let Some(view) = accessor.view() else {
        return Err("has no bufferView".into());
    };
    let count = accessor.count();
    if count == 0 {
        return Err("is empty (count 0)".into());
    }
    let stride = view.stride().unwrap_or(element_size);
    if stride < element_size {
        return Err(format!("byteStride {stride} is smaller than its element ({element_size} bytes)"));
    }
    let buffer = buffers
        .get(view.buffer().index())
        .ok_or_else(|| format!("refers to missing buffer {}", view.buffer().index()))?;
    let view_bytes =
        view.offset().checked_add(view.length()).and_then(|end| buffer.get(view.offset()..end)).ok_or_else(|| {
            format!(
                "bufferView {} (bytes {}..+{}) lies outside buffer {} ({} bytes)",
                view.index(),
                view.offset(),
                view.length(),
                view.buffer().index(),
                buffer.len()
            )
        })?;
    let end = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(element_size))
        .and_then(|n| n.checked_add(accessor.offset()));
    let bytes = end.and_then(|end| view_bytes.get(accessor.offset()..end)).ok_or_else(|| {
        format!(
            "{count} elements of {element_size} bytes (stride {stride}, offset {}) overrun bufferView {} ({} bytes)",
            accessor.offset(),
            view.index(),
            view_bytes.len()
        )
    })?;
    Ok((0..count).map(|k| &bytes[k * stride..k * stride + element_size]).collect())
}

/// A `VEC3` of `FLOAT`s (glTF's required type for `POSITION` and `NORMAL`), widened to f64;
/// non-finite values are errors.
pub(crate) fn read_vec3(accessor: &gltf::Accessor<'_>, buffers: &[gltf::buffer::Data]) -> Result<Vec<DVec3>, String> {
    if accessor.data_type() != DataType::F32 || accessor.dimensions() != Dimensions::Vec3 {
        return Err(format!("must be VEC3 of FLOAT, got {:?} of {:?}", accessor.dimensions(), accessor.data_type()));
    }
    elements(accessor, buffers, 12)?
        .into_iter()
        .enumerate()
        .map(|(k, e)| {
            let c = |i: usize| f64::from(f32::from_le_bytes([e[4 * i], e[4 * i + 1], e[4 * i + 2], e[4 * i + 3]]));
            let v = DVec3::new(c(0), c(1), c(2));
            if v.is_finite() { Ok(v) } else { Err(format!("element {k} is not finite: {:?}", v.to_array())) }
        })
        .collect()
}

/// A `SCALAR` of `UNSIGNED_BYTE`, `UNSIGNED_SHORT` or `UNSIGNED_INT` (glTF's index types).
pub(crate) fn read_indices(accessor: &gltf::Accessor<'_>, buffers: &[gltf::buffer::Data]) -> Result<Vec<u32>, String> {
    let size = match (accessor.dimensions(), accessor.data_type()) {
        (Dimensions::Scalar, DataType::U8) => 1,
        (Dimensions::Scalar, DataType::U16) => 2,
        (Dimensions::Scalar, DataType::U32) => 4,
        (d, t) => return Err(format!("must be SCALAR of an unsigned integer type, got {d:?} of {t:?}")),
    };
    Ok(elements(accessor, buffers, size)?
        .into_iter()
        .map(|e| match size {
            1 => u32::from(e[0]),
            2 => u32::from(u16::from_le_bytes([e[0], e[1]])),
            _ => u32::from_le_bytes([e[0], e[1], e[2], e[3]]),
        })
        .collect())
}
