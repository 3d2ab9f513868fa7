//! Emissive glTF surfaces as polygonal lights (`emissive_lights = true`).
//!
//! Each triangle of an emissive surface is a one-sided light emitting toward its front (glTF's
//! counter-clockwise side, which is also polylight's right-hand-rule side). Coplanar
//! triangles of one surface that share edges are merged into one polygon where the merged
//! region is bounded by a single simple loop of at most 16 vertices: a light's integral is
//! linear in its region, so the merged light shades exactly like the sum of its triangles, at
//! a fraction of the cost (a quad panel made of two triangles becomes one quad). Groups that
//! do not reduce to such a loop (holes, more than 16 corners, non-manifold edges) stay one
//! light per triangle. Triangles with no area emit nothing and are dropped.

use super::Light;
use glam::DVec3;
use polylight::polygon::{MAX_VERTICES, newell_normal};
use std::collections::HashMap;

/// Normals of triangles merged into one polygon differ by less than this in `1 - cos`
/// (about 1.4e-5 rad): coplanar up to the rounding of f32 glTF positions.
const COPLANAR_COS: f64 = 1e-10;

/// Lights for the world-space `triangles` (indices into `positions`, counter-clockwise seen
/// from the emitting side) of one surface emitting `color * intensity`.
pub(crate) fn emissive_lights(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    color: DVec3,
    intensity: f64,
) -> Result<Vec<Light>, String> {
    let corner = |t: &[u32; 3]| t.map(|i| positions[i as usize]);
    // Welded vertex ids: glTF meshes often duplicate vertices along seams.
    let mut ids = HashMap::new();
    let weld: Vec<u32> = positions
        .iter()
        .map(|p| {
            let next = ids.len() as u32;
            *ids.entry(p.to_array().map(f64::to_bits)).or_insert(next)
        })
        .collect();
    let tris: Vec<([u32; 3], DVec3)> = triangles
        .iter()
        .filter_map(|t| {
            let [a, b, c] = corner(t);
            let n = (b - a).cross(c - a).try_normalize()?;
            // Too thin for a polygon (see `Polygon::new`): emits nothing.
            Light::from_world(vec![a, b, c], color, intensity, false).ok()?;
            Some((t.map(|i| weld[i as usize]), n))
        })
        .collect();
    // Union-find over triangles joined by a manifold, consistently oriented, coplanar edge.
    let mut edges: HashMap<(u32, u32), Vec<(usize, bool)>> = HashMap::new();
    for (k, (t, _)) in tris.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push((k, a < b));
        }
    }
    let mut parent: Vec<usize> = (0..tris.len()).collect();
    fn root(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    for users in edges.values() {
        if let [(i, di), (j, dj)] = users[..]
            && di != dj
            && 1.0 - tris[i].1.dot(tris[j].1) < COPLANAR_COS
        {
            let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
            parent[ri] = rj;
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for k in 0..tris.len() {
        let r = root(&mut parent, k);
        groups.entry(r).or_default().push(k);
    }
    let mut groups: Vec<Vec<usize>> = groups.into_values().collect();
    groups.sort_unstable_by_key(|g| g[0]);
    let welded: Vec<DVec3> = {
        let mut v = vec![DVec3::ZERO; ids.len()];
        for (p, &w) in positions.iter().zip(&weld) {
            v[w as usize] = *p;
        }
        v
    };
    let mut lights = Vec::new();
    for group in groups {
        if group.len() > 1
            && let Some(outline) = merged_outline(&group, &tris, &welded)
            && let Ok(light) = Light::from_world(outline, color, intensity, false)
        {
            lights.push(light);
            continue;
        }
        for k in group {
            let vertices = tris[k].0.iter().map(|&i| welded[i as usize]).collect();
            lights.push(Light::from_world(vertices, color, intensity, false)?);
        }
    }
    Ok(lights)
}

/// The boundary of the union of `group`'s triangles as one counter-clockwise loop without
/// collinear vertices, if it is a single loop of at most [`MAX_VERTICES`] vertices enclosing
/// the triangles' total area (so no overlap or hole hides in it).
fn merged_outline(group: &[usize], tris: &[([u32; 3], DVec3)], welded: &[DVec3]) -> Option<Vec<DVec3>> {
    let directed: std::collections::HashSet<(u32, u32)> =
        group.iter().flat_map(|&k| (0..3).map(move |e| (tris[k].0[e], tris[k].0[(e + 1) % 3]))).collect();
    let mut next = HashMap::new();
    for &(a, b) in &directed {
        if !directed.contains(&(b, a)) && next.insert(a, b).is_some() {
            return None; // two boundary edges leave one vertex: a pinch, not a simple loop
        }
    }
    let start = *next.keys().min()?;
    let mut ring = vec![start];
    let mut v = next[&start];
    while v != start {
        ring.push(v);
        if ring.len() > next.len() {
            return None;
        }
        v = *next.get(&v)?;
    }
    if ring.len() != next.len() {
        return None; // more than one loop: a hole or disjoint pieces
    }
    let points: Vec<DVec3> = ring.iter().map(|&i| welded[i as usize]).collect();
    // Drop vertices where the boundary runs straight on (relative to the edge lengths).
    let n = points.len();
    let corners: Vec<DVec3> = (0..n)
        .filter(|&i| {
            let (a, b) = (points[i] - points[(i + n - 1) % n], points[(i + 1) % n] - points[i]);
            a.cross(b).length() > 1e-12 * a.length() * b.length() || a.dot(b) < 0.0
        })
        .map(|i| points[i])
        .collect();
    if corners.len() < 3 || corners.len() > MAX_VERTICES {
        return None;
    }
    let area: f64 = group
        .iter()
        .map(|&k| {
            let [a, b, c] = tris[k].0.map(|i| welded[i as usize]);
            (b - a).cross(c - a).length()
        })
        .sum();
    let outline = newell_normal(&corners);
    // Equal areas and the same facing, to rounding (a few ulps per triangle).
    ((outline.length() - area).abs() <= 1e-9 * area && outline.dot(tris[group[0]].1) > 0.0).then_some(corners)
}
