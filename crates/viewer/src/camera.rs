//! An orbit camera around a target, with the build axis up: orbit, pan, zoom, fit.

use glam::{Mat4, Vec3 as V3, Vec4};
use serde::{Deserialize, Serialize};

/// Orbit camera. Angles in radians; `up` is the build axis, `(u, v)` span the horizontal
/// plane, so the layers look horizontal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitCamera {
    /// The point orbited around (model coordinates relative to the geometry origin).
    pub target: [f32; 3],
    /// Distance from the target to the eye.
    pub distance: f32,
    /// Angle around the up axis.
    pub yaw: f32,
    /// Elevation above the horizontal plane, within ±[`OrbitCamera::MAX_PITCH`].
    pub pitch: f32,
    /// Vertical field of view.
    pub fov_y: f32,
    /// The up axis (unit).
    pub up: [f32; 3],
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: [0.0; 3],
            distance: 3.0,
            yaw: -1.0,
            pitch: 0.35,
            fov_y: 40_f32.to_radians(),
            up: [0.0, 0.0, 1.0],
        }
    }
}

impl OrbitCamera {
    /// Largest elevation: just short of the pole, where the view would flip.
    pub const MAX_PITCH: f32 = 1.55;

    /// The horizontal frame `(u, v)` with `u × v = up` (the slicer's [`mls_slicer::LayerFrame`]).
    fn frame(&self) -> (V3, V3, V3) {
        let up = V3::from(self.up).normalize_or(V3::Z);
        #[allow(clippy::cast_possible_truncation)] // the frame is for drawing
        let f = mls_slicer::LayerFrame::from_axis(mls_core::Vec3::new(
            f64::from(up.x),
            f64::from(up.y),
            f64::from(up.z),
        ));
        #[allow(clippy::cast_possible_truncation)]
        let c = |w: mls_core::Vec3| V3::new(w.x as f32, w.y as f32, w.z as f32);
        (c(f.u), c(f.v), up)
    }

    /// The eye position.
    #[must_use]
    pub fn eye(&self) -> V3 {
        let (u, v, up) = self.frame();
        let dir = u * (self.pitch.cos() * self.yaw.cos())
            + v * (self.pitch.cos() * self.yaw.sin())
            + up * self.pitch.sin();
        V3::from(self.target) + dir * self.distance
    }

    /// The view-projection matrix (OpenGL clip space) for a viewport of `aspect` = w/h.
    #[must_use]
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        let (_, _, up) = self.frame();
        let view = Mat4::look_at_rh(self.eye(), V3::from(self.target), up);
        let near = (self.distance * 0.01).max(1e-6);
        let far = self.distance * 100.0;
        let proj = Mat4::perspective_rh_gl(self.fov_y, aspect.max(1e-3), near, far);
        proj * view
    }

    /// Projects a point to normalised device coordinates (x, y in [−1, 1] when visible)
    /// and its depth; `None` behind the eye.
    #[must_use]
    pub fn project(view_projection: &Mat4, p: [f32; 3]) -> Option<[f32; 3]> {
        let c = *view_projection * Vec4::new(p[0], p[1], p[2], 1.0);
        (c.w > 1e-9).then(|| [c.x / c.w, c.y / c.w, c.z / c.w])
    }

    /// Orbits by a drag of `(dx, dy)` pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
    }

    /// Pans by a drag of `(dx, dy)` pixels in a viewport `height` pixels high: the point
    /// under the cursor stays under it (at the target's depth).
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let eye = self.eye();
        let target = V3::from(self.target);
        let forward = (target - eye).normalize_or(V3::X);
        let (_, _, up) = self.frame();
        let right = forward.cross(up).normalize_or(V3::X);
        let cam_up = right.cross(forward);
        let per_pixel = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height.max(1.0);
        let t = target - right * (dx * per_pixel) + cam_up * (dy * per_pixel);
        self.target = t.to_array();
    }

    /// Zooms by `factor` (> 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(1e-6, 1e9);
        }
    }

    /// Frames a sphere of `radius` around `center` (relative coordinates).
    pub fn fit(&mut self, center: [f32; 3], radius: f32) {
        self.target = center;
        let r = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        self.distance = 1.15 * r / (0.5 * self.fov_y).sin();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-4
    }

    #[test]
    fn the_target_projects_to_the_centre() {
        let mut cam = OrbitCamera::default();
        cam.fit([1.0, 2.0, 3.0], 2.0);
        for _ in 0..5 {
            cam.orbit(37.0, -12.0);
            let ndc = OrbitCamera::project(&cam.view_projection(1.5), cam.target).unwrap();
            assert!(close(ndc[0], 0.0) && close(ndc[1], 0.0), "{ndc:?}");
        }
    }

    #[test]
    fn a_fitted_sphere_is_inside_the_view() {
        let mut cam = OrbitCamera::default();
        cam.fit([0.0; 3], 1.0);
        let vp = cam.view_projection(1.0);
        for p in [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ] {
            let ndc = OrbitCamera::project(&vp, p).unwrap();
            assert!(ndc[0].abs() < 1.0 && ndc[1].abs() < 1.0, "{p:?} → {ndc:?}");
        }
    }

    #[test]
    fn up_stays_up_and_pitch_is_clamped() {
        let mut cam = OrbitCamera::default();
        cam.fit([0.0; 3], 1.0);
        let vp = cam.view_projection(1.0);
        let top = OrbitCamera::project(&vp, [0.0, 0.0, 0.5]).unwrap();
        let bottom = OrbitCamera::project(&vp, [0.0, 0.0, -0.5]).unwrap();
        assert!(top[1] > bottom[1]);
        cam.orbit(0.0, 1e6);
        assert!(close(cam.pitch, OrbitCamera::MAX_PITCH));
    }

    #[test]
    fn zoom_and_pan_move_the_camera() {
        let mut cam = OrbitCamera::default();
        cam.fit([0.0; 3], 1.0);
        let d = cam.distance;
        cam.zoom(2.0);
        assert!(close(cam.distance, d / 2.0));
        cam.zoom(f32::NAN);
        assert!(close(cam.distance, d / 2.0));
        // Dragging right moves the scene right: the old target lands right of centre.
        let before = cam.target;
        cam.pan(100.0, 0.0, 500.0);
        let ndc = OrbitCamera::project(&cam.view_projection(1.0), before).unwrap();
        assert!(ndc[0] > 0.05, "{ndc:?}");
        assert!(close(ndc[1], 0.0));
    }

    #[test]
    fn another_up_axis_keeps_it_up() {
        let mut cam = OrbitCamera {
            up: [0.0, 1.0, 0.0],
            ..OrbitCamera::default()
        };
        cam.fit([0.0; 3], 1.0);
        let vp = cam.view_projection(1.0);
        let top = OrbitCamera::project(&vp, [0.0, 0.5, 0.0]).unwrap();
        let bottom = OrbitCamera::project(&vp, [0.0, -0.5, 0.0]).unwrap();
        assert!(top[1] > bottom[1]);
    }
}
