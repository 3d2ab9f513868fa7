//! Clipping a closed contour to the upper half-space `z >= 0` while it streams past, a chunk of
//! lanes at a time, with no per-lane branches.
//!
//! A contour arrives as its segments in order; in each lane the segments whose `present` mask is
//! set form one closed loop. The clipped contour is what Sutherland and Hodgman's algorithm
//! ("Reentrant Polygon Clipping", CACM 1974) outputs, here produced segment by segment: the part
//! of each segment above the plane, and a closing segment on `z = 0` from each exit crossing to
//! the next entry crossing in contour order (the last exit closes to the first entry, remembered
//! for the wrap-around). For non-convex contours the closing segments are back-and-forth
//! pieces on one line, which cancel in the contour integral, so the integral is exactly that
//! of the clipped region (see `polylight::polygon::clip_to_upper_hemisphere`).

use super::edge::edge_z;
use super::lanes::{Lane, V3, not};

/// A consumer of contour segments `a -> b`, present in the lanes of a mask.
pub trait SegmentSink<L: Lane> {
    /// Takes the segment `a -> b` in the lanes where `present` is set.
    fn segment(&mut self, a: V3<L>, b: V3<L>, present: L);
}

/// The z component of the vector form factor of the segments received, unclipped: each
/// segment's endpoints are normalised and its edge integral added ([`edge_z`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct EdgeSum<L> {
    /// Sum of the edge integrals so far (lanes without a segment add 0).
    pub sum: L,
}

impl<L: Lane> SegmentSink<L> for EdgeSum<L> {
    #[inline(always)]
    fn segment(&mut self, a: V3<L>, b: V3<L>, present: L) {
        let e = edge_z(a.normalize_or_zero(), b.normalize_or_zero());
        self.sum += present.select(e, L::ZERO);
    }
}

/// Passes every segment to two sinks.
#[derive(Debug)]
pub struct Tee<'a, A, B>(pub &'a mut A, pub &'a mut B);

impl<L: Lane, A: SegmentSink<L>, B: SegmentSink<L>> SegmentSink<L> for Tee<'_, A, B> {
    #[inline(always)]
    fn segment(&mut self, a: V3<L>, b: V3<L>, present: L) {
        self.0.segment(a, b, present);
        self.1.segment(a, b, present);
    }
}

/// The streaming clipper's state: the pending exit crossing and the first entry crossing, per lane.
#[derive(Clone, Copy, Debug, Default)]
pub struct HorizonClip<L> {
    pending_exit: V3<L>,
    has_pending: L,
    first_entry: V3<L>,
    has_first: L,
}

/// Where the segment `a -> b` meets `z = 0`, `t = a.z / (a.z - b.z)` from `a` as in the scalar
/// clipper (meaningful in the lanes where exactly one end is below).
#[inline(always)]
fn crossing<L: Lane>(a: V3<L>, b: V3<L>) -> V3<L> {
    let t = a.z / (a.z - b.z);
    V3 { x: a.x + (b.x - a.x) * t, y: a.y + (b.y - a.y) * t, z: L::ZERO }
}

impl<L: Lane> HorizonClip<L> {
    /// A clipper at the start of a contour.
    #[must_use]
    pub fn new() -> Self {
        Self { has_pending: L::ZERO, has_first: L::ZERO, ..Self::default() }
    }

    /// Clips the next segment of the contour and passes the clipped contour's segments on to
    /// `sink` (a closing segment first when the contour re-enters).
    #[inline(always)]
    pub fn segment<S: SegmentSink<L>>(&mut self, a: V3<L>, b: V3<L>, present: L, sink: &mut S) {
        let zero = L::ZERO;
        let a_in = a.z.simd_ge(zero) & present;
        let b_in = b.z.simd_ge(zero) & present;
        let crosses = a_in ^ b_in;
        // The whole chunk on one side: pass it on (or drop it) as it is.
        if crosses.none() {
            sink.segment(a, b, a_in & b_in);
            return;
        }
        let x = crossing(a, b);
        let entry = b_in & not(a_in);
        let exit = a_in & not(b_in);
        if entry.any() {
            let close = entry & self.has_pending;
            if close.any() {
                sink.segment(self.pending_exit, x, close);
            }
            // An entry with no exit before it is the contour's first event (its start is
            // below): the last exit will close to it.
            let first = entry & not(self.has_pending);
            self.first_entry = V3::select(first, x, self.first_entry);
            self.has_first |= first;
            self.has_pending &= not(entry);
        }
        sink.segment(V3::select(a_in, a, x), V3::select(b_in, b, x), a_in | b_in);
        if exit.any() {
            self.pending_exit = V3::select(exit, x, self.pending_exit);
            self.has_pending |= exit;
        }
    }

    /// Ends the contour: closes the last exit to the first entry where the contour started
    /// below the plane.
    #[inline(always)]
    pub fn finish<S: SegmentSink<L>>(&mut self, sink: &mut S) {
        let close = self.has_pending & self.has_first;
        if close.any() {
            sink.segment(self.pending_exit, self.first_entry, close);
        }
    }
}

/// `M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]]` per lane (the table's layout), then the clip to
/// `z >= 0`, then the contour integral: the second half of the LTC integral (Heitz et al. 2016,
/// eq. 10), fed with the light already clipped to the true horizon.
#[derive(Clone, Copy, Debug)]
pub struct LtcClipSum<L> {
    /// `(x, y, z, w)` of `M^-1` per lane.
    pub m_inv: [L; 4],
    clip: HorizonClip<L>,
    /// The clipped image's edge integrals.
    pub sum: EdgeSum<L>,
}

impl<L: Lane> LtcClipSum<L> {
    /// A fresh integral under `m_inv`.
    #[must_use]
    pub fn new(m_inv: [L; 4]) -> Self {
        Self { m_inv, clip: HorizonClip::new(), sum: EdgeSum::default() }
    }

    /// `M^-1 p`.
    #[inline(always)]
    #[must_use]
    pub fn transform(&self, p: V3<L>) -> V3<L> {
        let [x, y, z, w] = self.m_inv;
        V3 { x: x * p.x + z * p.z, y: p.y, z: y * p.x + w * p.z }
    }

    /// Clips an already transformed segment.
    #[inline(always)]
    pub fn transformed_segment(&mut self, a: V3<L>, b: V3<L>, present: L) {
        self.clip.segment(a, b, present, &mut self.sum);
    }

    /// Closes the contour and returns the sum of edge integrals.
    #[inline(always)]
    pub fn finish(mut self) -> L {
        self.clip.finish(&mut self.sum);
        self.sum.sum
    }
}

impl<L: Lane> SegmentSink<L> for LtcClipSum<L> {
    #[inline(always)]
    fn segment(&mut self, a: V3<L>, b: V3<L>, present: L) {
        let (a, b) = (self.transform(a), self.transform(b));
        self.transformed_segment(a, b, present);
    }
}
