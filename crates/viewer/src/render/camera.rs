//! An orbit camera (Y-up, right-handed, like glTF) with the paper's front and side views.

use glam::{Mat4, Vec3};

pub use bake::sheet::View;

/// An orbit camera: a target point, yaw and pitch (radians) and a distance (m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// The point orbited, m.
    pub target: [f32; 3],
    /// Rotation about +Y, radians; 0 looks along −Z.
    pub yaw: f32,
    /// Elevation, radians, in (−π/2, π/2).
    pub pitch: f32,
    /// Distance from the target, m.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: [0.0, 1.0, 0.0],
            yaw: 0.0,
            pitch: 0.15,
            distance: 6.0,
            fov_y: 45f32.to_radians(),
        }
    }
}

impl OrbitCamera {
    /// A camera showing the box `bounds` from `view`.
    pub fn framing(bounds: (Vec3, Vec3), view: View) -> Self {
        let (lo, hi) = bounds;
        let center = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(0.5);
        let fov_y = 40f32.to_radians();
        // Fit the box's bounding sphere into the vertical field of view.
        let distance = radius / (fov_y * 0.5).tan();
        let (yaw, pitch) = match view {
            View::Front => (0.0, 0.08),
            View::Side => (std::f32::consts::FRAC_PI_2, 0.05),
            View::Back => (std::f32::consts::PI, 0.12),
            View::Perspective => (0.7, 0.35),
        };
        Self {
            target: center.to_array(),
            yaw,
            pitch,
            distance,
            fov_y,
        }
    }

    /// The direction from the target to the eye (unit).
    pub fn back(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    /// The eye position, m.
    pub fn eye(&self) -> Vec3 {
        Vec3::from_array(self.target) + self.back() * self.distance
    }

    /// World-to-view matrix.
    pub fn view_matrix(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), Vec3::from_array(self.target), Vec3::Y)
    }

    /// View-to-clip matrix for `aspect` = width / height (wgpu depth range 0..1).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.01).max(0.01);
        // wgpu's clip space is DirectX's: y up, depth 0..1.
        glam::camera::rh::proj::directx::perspective(
            self.fov_y,
            aspect.max(1e-3),
            near,
            self.distance * 50.0 + 100.0,
        )
    }

    /// World-to-clip matrix.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view_matrix()
    }

    /// Orbits by `dx`, `dy` radians.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx;
        self.pitch = (self.pitch + dy).clamp(-1.55, 1.55);
    }

    /// Pans by a screen-space fraction of the view (`dx`, `dy` in units of the view height).
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let back = self.back();
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let scale = 2.0 * self.distance * (self.fov_y * 0.5).tan();
        let t = Vec3::from_array(self.target) + (-right * dx + up * dy) * scale;
        self.target = t.to_array();
    }

    /// Zooms by `factor` (> 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(0.05, 1000.0);
        }
    }

    /// The world-space ray through normalised device coordinates (`x`, `y` in −1..1, y up).
    pub fn ray(&self, ndc: [f32; 2], aspect: f32) -> (Vec3, Vec3) {
        let inv = self.view_proj(aspect).inverse();
        let near = inv.project_point3(Vec3::new(ndc[0], ndc[1], 0.0));
        let far = inv.project_point3(Vec3::new(ndc[0], ndc[1], 1.0));
        (near, (far - near).normalize_or(Vec3::NEG_Z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_look_from_front_and_side() {
        let b = (Vec3::new(-1.0, 0.0, -0.1), Vec3::new(1.0, 2.0, 0.1));
        let front = OrbitCamera::framing(b, View::Front);
        assert!(front.eye().z > 1.0 && front.eye().x.abs() < 1e-4);
        let side = OrbitCamera::framing(b, View::Side);
        assert!(side.eye().x > 1.0 && side.eye().z.abs() < 1e-3);
    }

    #[test]
    fn the_centre_ray_hits_the_target() {
        let c = OrbitCamera::default();
        let (o, d) = c.ray([0.0, 0.0], 1.5);
        let to_target = (Vec3::from_array(c.target) - o).normalize();
        assert!(d.dot(to_target) > 0.9999);
    }
}
