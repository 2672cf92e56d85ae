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
    /// A camera showing the box `bounds` from `view`, for fragments flying along −Z (the
    /// built-in scenes' charges stand on +Z).
    pub fn framing(bounds: (Vec3, Vec3), view: View) -> Self {
        Self::framing_along(bounds, view, [0.0, -1.0])
    }

    /// A camera showing the box `bounds` from `view`, for fragments flying along the
    /// horizontal unit direction `flight` = `[x, z]` ([`View::yaw_pitch`]).
    pub fn framing_along(bounds: (Vec3, Vec3), view: View, flight: [f32; 2]) -> Self {
        let (lo, hi) = bounds;
        let center = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(0.5);
        let fov_y = 40f32.to_radians();
        // Fit the box's bounding sphere into the vertical field of view.
        let distance = radius / (fov_y * 0.5).tan();
        let (yaw, pitch) = view.yaw_pitch(flight);
        Self {
            target: center.to_array(),
            yaw,
            pitch,
            distance,
            fov_y,
        }
    }

    /// A camera looking from `view` that fits `points` (m) into a picture of `aspect` (width /
    /// height), perspective included, each point grown by `pad` (m) and the whole by a 6 %
    /// margin. Robust: the most outlying `trim` (a fraction, e.g. 0.05) of the points on each
    /// side may fall outside, so a few far-flung fragments do not shrink the picture.
    /// Each of `keep_ahead` (centre, radius, m) is kept in front of the eye, no taller than a
    /// tenth of the picture, and wholly in it if its centre is (a charge marker between the
    /// camera and the scene is not cut by the picture's edge).
    ///
    /// With no points this is [`OrbitCamera::framing`] of a unit box at the origin.
    pub fn fitting(
        points: &[Vec3],
        pad: f32,
        trim: f32,
        keep_ahead: &[(Vec3, f32)],
        view: View,
        aspect: f32,
    ) -> Self {
        Self::fitting_along(points, pad, trim, keep_ahead, view, [0.0, -1.0], aspect)
    }

    /// [`OrbitCamera::fitting`] for fragments flying along the horizontal unit direction
    /// `flight` = `[x, z]`.
    pub fn fitting_along(
        points: &[Vec3],
        pad: f32,
        trim: f32,
        keep_ahead: &[(Vec3, f32)],
        view: View,
        flight: [f32; 2],
        aspect: f32,
    ) -> Self {
        let mut cam = Self::framing_along((Vec3::splat(-0.5), Vec3::splat(0.5)), view, flight);
        if points.is_empty() {
            return cam;
        }
        let back = cam.back();
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        let trim = trim.clamp(0.0, 0.49);
        let percentile = |mut v: Vec<f32>, q: f32| {
            v.sort_by(f32::total_cmp);
            v[((v.len() - 1) as f32 * q).round() as usize]
        };
        let along = |axis: Vec3| -> Vec<f32> { points.iter().map(|p| p.dot(axis)).collect() };
        let (r, u, b) = (along(right), along(up), along(back));
        // The picture's centre: the middle of the trimmed extent across and up.
        let rc = (percentile(r.clone(), trim) + percentile(r.clone(), 1.0 - trim)) * 0.5;
        let uc = (percentile(u.clone(), trim) + percentile(u.clone(), 1.0 - trim)) * 0.5;
        let bc = percentile(b.clone(), 0.5);
        // How far back along `back` the eye must be for each point to fall inside the frustum.
        let tan_y = (cam.fov_y * 0.5).tan() / 1.06;
        let tan_x = tan_y * aspect.max(1e-3);
        let needed: Vec<f32> = (0..points.len())
            .map(|i| {
                let across = ((r[i] - rc).abs() + pad) / tan_x;
                let high = ((u[i] - uc).abs() + pad) / tan_y;
                b[i] + pad + across.max(high)
            })
            .collect();
        let mut eye = percentile(needed, 1.0 - trim);
        for &(c, radius) in keep_ahead {
            let (cr, cu, cb) = (
                (c.dot(right) - rc).abs(),
                (c.dot(up) - uc).abs(),
                c.dot(back),
            );
            // No taller than a tenth of the picture.
            eye = eye.max(cb + radius * 10.0 / (cam.fov_y * 0.5).tan());
            // Whole or not at all: a marker whose centre is in the picture is moved wholly in.
            let depth = eye - cb;
            if cr <= depth * tan_x && cu <= depth * tan_y {
                eye = eye.max(cb + ((cr + radius) / tan_x).max((cu + radius) / tan_y));
            }
        }
        // The orbit target at the points' median depth (so orbiting turns about the cloud).
        let distance = (eye - bc).max(0.2);
        cam.target = (right * rc + up * uc + back * bc).to_array();
        cam.distance = distance;
        cam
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
        // Fragments fly along −Z: the front view stands in the room (−Z), the back one on the
        // charge's side, the side one on +X (they cross the picture left to right).
        let front = OrbitCamera::framing(b, View::Front);
        assert!(
            front.eye().z < -1.0 && front.eye().x.abs() < 1e-4,
            "{}",
            front.eye()
        );
        let back = OrbitCamera::framing(b, View::Back);
        assert!(
            back.eye().z > 1.0 && back.eye().x.abs() < 1e-4,
            "{}",
            back.eye()
        );
        // The side view: on +X, turned 30° towards the room.
        let side = OrbitCamera::framing(b, View::Side);
        let across = side.back().x.atan2(-side.back().z).to_degrees();
        assert!(
            side.eye().x > 1.0 && side.eye().z < 0.0 && (across - 60.0).abs() < 1.0,
            "{}",
            side.eye()
        );
        let aspect = 1.5;
        let vp = side.view_proj(aspect);
        let (from, to) = (
            vp.project_point3(Vec3::new(0.0, 1.0, 0.0)),
            vp.project_point3(Vec3::new(0.0, 1.0, -1.0)),
        );
        assert!(to.x > from.x, "left to right: {from} {to}");
        // Flying along +X instead, the front view stands on +X.
        let along = OrbitCamera::framing_along(b, View::Front, [1.0, 0.0]);
        assert!(
            along.eye().x > 1.0 && along.eye().z.abs() < 1e-3,
            "{}",
            along.eye()
        );
    }

    #[test]
    fn fitting_keeps_the_points_in_view_and_drops_outliers() {
        let mut points: Vec<Vec3> = (0..100)
            .map(|i| Vec3::new(0.0, 1.0 + (i % 10) as f32 * 0.1, -(i / 10) as f32 * 0.3))
            .collect();
        points.push(Vec3::new(0.0, 50.0, -200.0));
        let aspect = 4.0 / 3.0;
        let cam = OrbitCamera::fitting(&points, 0.05, 0.02, &[], View::Side, aspect);
        let vp = cam.view_proj(aspect);
        for p in &points[..100] {
            let ndc = vp.project_point3(*p);
            assert!(ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0, "{p} at {ndc}");
        }
        // Tight: the cloud (2.7 m deep, seen at 60° to its length) fills most of the width.
        let (a, b) = (vp.project_point3(points[0]), vp.project_point3(points[99]));
        assert!((a.x - b.x).abs() > 1.3, "{a} {b}");
        // A charge in front is kept ahead of the eye (the back view stands on its side).
        let charge = (Vec3::new(0.0, 1.25, 3.0), 0.07);
        let front = OrbitCamera::fitting(&points, 0.05, 0.02, &[charge], View::Back, aspect);
        let depth = (front.eye() - charge.0).dot(front.back());
        assert!(
            depth >= 0.07 * 10.0 / (front.fov_y * 0.5).tan() - 1e-3,
            "{depth}"
        );
        let ndc = front
            .view_proj(aspect)
            .project_point3(charge.0 + Vec3::Y * charge.1);
        assert!(
            ndc.y.abs() <= 1.0,
            "the marker's top is in the picture: {ndc}"
        );
    }

    #[test]
    fn the_centre_ray_hits_the_target() {
        let c = OrbitCamera::default();
        let (o, d) = c.ray([0.0, 0.0], 1.5);
        let to_target = (Vec3::from_array(c.target) - o).normalize();
        assert!(d.dot(to_target) > 0.9999);
    }
}
