//! The local shading frame: normal +z, view in the xz-plane with V.x >= 0.

use glam::{DMat3, DVec3};

/// What is wrong with a normal or view direction.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// The normal is zero or not finite.
    #[error("normal {0:?} is zero-length or not finite")]
    Normal([f64; 3]),
    /// The view is zero or not finite.
    #[error("view {0:?} is zero-length or not finite")]
    View([f64; 3]),
    /// The view is at or below the horizon.
    #[error("view {view:?} is at or below the horizon (cos theta = {cos_theta:.3e})")]
    BelowHorizon {
        /// The view.
        view: [f64; 3],
        /// Its cosine with the normal.
        cos_theta: f64,
    },
}

/// An orthonormal frame `(T1, T2, N)` with `T1 = normalize(V - N (N.V))`, `T2 = N x T1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingFrame {
    t1: DVec3,
    t2: DVec3,
    n: DVec3,
    view: DVec3,
}

impl ShadingFrame {
    /// The frame for surface normal `normal` and direction to the viewer `view` (neither needs
    /// unit length). At normal incidence T1 is any tangent.
    pub fn new(normal: DVec3, view: DVec3) -> Result<Self, FrameError> {
        let n = unit(normal).ok_or(FrameError::Normal(normal.to_array()))?;
        let v = unit(view).ok_or(FrameError::View(view.to_array()))?;
        let cos_theta = n.dot(v);
        if cos_theta <= 0.0 {
            return Err(FrameError::BelowHorizon { view: view.to_array(), cos_theta });
        }
        let t1 = (v - n * cos_theta).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
        let t2 = n.cross(t1);
        Ok(Self { t1, t2, n, view: v })
    }

    /// A world direction or position (relative to the shading point) in local coordinates.
    #[must_use]
    pub fn to_local(&self, p: DVec3) -> DVec3 {
        DVec3::new(p.dot(self.t1), p.dot(self.t2), p.dot(self.n))
    }

    /// The rotation that [`ShadingFrame::to_local`] applies: rows `T1`, `T2`, `N`.
    #[must_use]
    pub fn to_local_matrix(&self) -> DMat3 {
        DMat3::from_cols(self.t1, self.t2, self.n).transpose()
    }

    /// The unit view in local coordinates: `(sin theta, 0, cos theta)`.
    #[must_use]
    pub fn local_view(&self) -> DVec3 {
        self.to_local(self.view)
    }

    /// `cos theta_V`.
    #[must_use]
    pub fn cos_theta(&self) -> f64 {
        self.n.dot(self.view)
    }
}

/// `w / |w|`, dividing by the largest component first so lengths from 1e-300 to 1e300 work.
fn unit(w: DVec3) -> Option<DVec3> {
    let largest = w.abs().max_element();
    if !w.is_finite() || largest == 0.0 {
        return None;
    }
    (w / largest).try_normalize()
}
