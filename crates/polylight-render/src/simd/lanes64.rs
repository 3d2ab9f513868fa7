//! Four f64 lanes of scalars, 3-vectors and 3x3 matrices: the unit of the shape-light pass,
//! which computes `polylight::shape` in the core's own precision (f64), four points at a time.

pub use wide::f64x4 as D;

/// Points per shape-light step.
pub const LANES64: usize = 4;

/// A lane mask with every bit set.
pub const ALL64: D = D::from_bits(wide::u64x4::new([u64::MAX; 4]));

/// The lanes where `mask` is false.
#[inline(always)]
#[must_use]
pub fn not64(mask: D) -> D {
    mask ^ ALL64
}

/// `x` with NaN lanes replaced by `value`.
#[inline(always)]
#[must_use]
pub fn nan_to(x: D, value: D) -> D {
    x.is_nan().select(value, x)
}

/// One 3-vector per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct D3 {
    /// x of each lane.
    pub x: D,
    /// y of each lane.
    pub y: D,
    /// z of each lane.
    pub z: D,
}

impl D3 {
    /// The same vector in every lane.
    #[inline(always)]
    #[must_use]
    pub fn splat(v: glam::DVec3) -> Self {
        Self { x: D::splat(v.x), y: D::splat(v.y), z: D::splat(v.z) }
    }

    /// Lane `l` is `v[l]`.
    #[must_use]
    pub fn from_lanes(v: [glam::DVec3; LANES64]) -> Self {
        Self { x: D::new(v.map(|v| v.x)), y: D::new(v.map(|v| v.y)), z: D::new(v.map(|v| v.z)) }
    }

    /// Lane `l` as a vector.
    #[must_use]
    pub fn lane(self, l: usize) -> glam::DVec3 {
        glam::DVec3::new(self.x.to_array()[l], self.y.to_array()[l], self.z.to_array()[l])
    }

    /// Lane-wise `self + o`.
    #[inline(always)]
    #[must_use]
    pub fn plus(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }

    /// Lane-wise `self - o`.
    #[inline(always)]
    #[must_use]
    pub fn minus(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }

    /// Lane-wise `self * s`.
    #[inline(always)]
    #[must_use]
    pub fn scale(self, s: D) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// Lane-wise dot product.
    #[inline(always)]
    #[must_use]
    pub fn dot(self, o: Self) -> D {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise cross product.
    #[inline(always)]
    #[must_use]
    pub fn cross(self, o: Self) -> Self {
        Self { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }

    /// Lane-wise length.
    #[inline(always)]
    #[must_use]
    pub fn length(self) -> D {
        self.dot(self).sqrt()
    }

    /// The largest absolute component of each lane.
    #[inline(always)]
    #[must_use]
    pub fn max_abs(self) -> D {
        self.x.abs().max(self.y.abs()).max(self.z.abs())
    }

    /// `a` where `mask` is set, `b` elsewhere.
    #[inline(always)]
    #[must_use]
    pub fn select(mask: D, a: Self, b: Self) -> Self {
        Self { x: mask.select(a.x, b.x), y: mask.select(a.y, b.y), z: mask.select(a.z, b.z) }
    }
}

/// One 3x3 matrix per lane, by columns (as glam's `DMat3`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct M3 {
    /// The columns.
    pub cols: [D3; 3],
}

impl M3 {
    /// The same matrix in every lane.
    #[must_use]
    pub fn splat(m: glam::DMat3) -> Self {
        Self { cols: [D3::splat(m.x_axis), D3::splat(m.y_axis), D3::splat(m.z_axis)] }
    }

    /// Lane `l` is `m[l]`.
    #[must_use]
    pub fn from_lanes(m: [glam::DMat3; LANES64]) -> Self {
        Self {
            cols: [
                D3::from_lanes(m.map(|m| m.x_axis)),
                D3::from_lanes(m.map(|m| m.y_axis)),
                D3::from_lanes(m.map(|m| m.z_axis)),
            ],
        }
    }

    /// Lane-wise `self * v`.
    #[inline(always)]
    #[must_use]
    pub fn mul(&self, v: D3) -> D3 {
        let [a, b, c] = self.cols;
        D3 {
            x: a.x * v.x + b.x * v.y + c.x * v.z,
            y: a.y * v.x + b.y * v.y + c.y * v.z,
            z: a.z * v.x + b.z * v.y + c.z * v.z,
        }
    }

    /// Lane-wise determinant (glam's order: `z . (x x y)`).
    #[inline(always)]
    #[must_use]
    pub fn determinant(&self) -> D {
        let [a, b, c] = self.cols;
        c.dot(a.cross(b))
    }
}
