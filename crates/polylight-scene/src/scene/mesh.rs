//! [`TriangleMesh`]: an indexed triangle mesh in an object's local space (from a glTF file).

use glam::DVec3;

/// An indexed triangle mesh in its object's local space, placed in the world by the object's
/// [`crate::Transform`] like the primitives ([`crate::ObjectShape::Mesh`] indexes
/// [`crate::Scene::meshes`]).
///
/// Triangles are counter-clockwise seen from their front side (glTF's convention). `normals`
/// has one unit normal per vertex: the file's, or, when the file has none, area-weighted face
/// normals (the sum of the cross products of the triangles sharing the vertex, normalised).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions, local space.
    pub positions: Vec<DVec3>,
    /// Unit vertex normals, local space, one per position.
    pub normals: Vec<DVec3>,
    /// Vertex indices of each triangle, counter-clockwise seen from the front.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Area-weighted vertex normals: each vertex gets the normalised sum of `(b - a) x (c - a)`
    /// over the triangles `[a, b, c]` that use it (the cross product is twice the triangle's
    /// vector area, so larger faces weigh more; Max, "Weights for computing vertex normals from
    /// facet normals", JGT 1999, compares this with other weights). A vertex no triangle with
    /// area uses gets `+z`: it lies on no visible surface. Indices must be in range.
    #[must_use]
    pub fn area_weighted_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
        let mut sums = vec![DVec3::ZERO; positions.len()];
        for &[a, b, c] in triangles {
            let (pa, pb, pc) = (positions[a as usize], positions[b as usize], positions[c as usize]);
            let area2 = (pb - pa).cross(pc - pa);
            for i in [a, b, c] {
                sums[i as usize] += area2;
            }
        }
        sums.into_iter().map(|n| n.try_normalize().unwrap_or(DVec3::Z)).collect()
    }
}
