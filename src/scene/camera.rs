//! The camera: from the glTF, framed from the scene's bounds, or given on the command line.
//! Perspective has an infinite far plane unless asked for one (reversed-Z, d = near / z,
//! keeps D32's precision where it matters and makes the linear depth a single division);
//! orthographic lies between near and far.

use glam::{Mat4, Vec3};

use crate::projection::Projection;

/// The field of view of a framed view, and of an orthographic camera's perspective twin.
pub const DEFAULT_FOV_DEG: f32 = 40.0;

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Camera {
    pub eye: Vec3,
    pub forward: Vec3,
    pub up: Vec3,
    /// Vertical field of view, degrees (of the perspective view; kept while orthographic).
    pub fov_y_deg: f32,
    /// Orthographic: half the view's height in scene units (glTF's ymag); None: perspective.
    #[serde(default)]
    pub ortho: Option<f32>,
    pub near: f32,
    /// The depth the background is given (and beyond which nothing is occluded).
    pub far: f32,
    /// A perspective projection with a far plane at `far` rather than none (`--finite-far`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub finite_far: bool,
}

impl Camera {
    /// The sample's 40 degree view, framed so the whole bounding sphere is in sight.
    pub fn framing(min: Vec3, max: Vec3) -> Camera {
        let center = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-3);
        let fov_y_deg = DEFAULT_FOV_DEG;
        let distance = radius / (fov_y_deg.to_radians() * 0.5).sin();
        let dir = Vec3::new(0.55, 0.45, 1.0).normalize();
        let eye = center + dir * distance;
        Camera::look_at(eye, center, fov_y_deg, radius)
    }

    /// A camera at `eye` looking at `target`; `scene_radius` sets near and far.
    pub fn look_at(eye: Vec3, target: Vec3, fov_y_deg: f32, scene_radius: f32) -> Camera {
        let forward = (target - eye).try_normalize().unwrap_or(Vec3::NEG_Z);
        let up = if forward.cross(Vec3::Y).length_squared() < 1e-6 { Vec3::Z } else { Vec3::Y };
        let (near, far) = Camera::planes(scene_radius);
        Camera { eye, forward, up, fov_y_deg, ortho: None, near, far, finite_far: false }
    }

    pub fn planes(scene_radius: f32) -> (f32, f32) {
        let r = scene_radius.max(1e-3);
        // Far stays below f16's largest value: the blur reads depth as RG16F.
        ((r * 1e-3).max(1e-4), (r * 100.0).min(60000.0))
    }

    /// Whether the box `min`..`max` lies at least partly inside the view's depth range and
    /// in front of it; why not otherwise.
    pub fn sees(&self, min: Vec3, max: Vec3) -> Result<(), String> {
        let nearest = self.eye.clamp(min, max);
        let distance = (nearest - self.eye).length();
        if !distance.is_finite() || distance > self.far {
            return Err(format!("the scene is {distance} units away, beyond the far plane at {}", self.far));
        }
        let forward = self.forward.normalize_or_zero();
        let ahead = (0..8)
            .map(|i| Vec3::new([min.x, max.x][i & 1], [min.y, max.y][i >> 1 & 1], [min.z, max.z][i >> 2]))
            .map(|corner| (corner - self.eye).dot(forward))
            .fold(f32::MIN, f32::max);
        if ahead < self.near {
            return Err("the scene is behind the camera".into());
        }
        Ok(())
    }

    pub fn view(&self) -> Mat4 {
        Mat4::look_to_rh(self.eye, self.forward, self.up)
    }

    /// What the camera projects with: infinite in perspective unless `finite_far` (then
    /// `far` is the far plane), between near and far when orthographic.
    pub fn projection(&self) -> Projection {
        match self.ortho {
            Some(half_height) => Projection::Orthographic { half_height, near: self.near, far: self.far },
            None => {
                Projection::Perspective { fov_y: self.fov_y_deg.to_radians(), near: self.near, far: self.far, infinite: !self.finite_far }
            }
        }
    }

    /// The view's vertical half extent at view depth 1 (perspective: tan(fov/2)) or
    /// everywhere (orthographic: ymag).
    pub fn half_extent_y(&self) -> f32 {
        self.ortho.unwrap_or_else(|| self.tan_half_fov_y())
    }

    /// The orthographic view that shows what this perspective one shows at `distance`.
    pub fn orthographic_at(&self, distance: f32) -> Camera {
        Camera { ortho: Some(self.tan_half_fov_y() * distance.max(self.near)), ..*self }
    }

    pub fn tan_half_fov_y(&self) -> f32 {
        (self.fov_y_deg.to_radians() * 0.5).tan()
    }
}
