//! An orbit camera: yaw and pitch around a target, a distance, and panning of the target.

use glam::Vec3;
use ltc_render::{Camera, Projection};

/// Orbit-camera state, convertible to a [`Camera`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Point orbited around.
    pub target: Vec3,
    /// Azimuth around +y, radians.
    pub yaw: f32,
    /// Elevation, radians, in (−89°, 89°).
    pub pitch: f32,
    /// Distance from the target.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// The scene camera's projection; an orthographic view's size follows the distance (zooming
    /// scales it).
    pub projection: Projection,
    home: (Vec3, f32, f32, f32),
}

impl OrbitCamera {
    /// An orbit camera that starts at (and resets to) a scene's camera.
    ///
    /// ```
    /// let c = ltc_render::Scene::sphere_grid().camera;
    /// let o = viewer::OrbitCamera::from_camera(&c);
    /// assert!((o.camera().position - c.position).length() < 1e-4);
    /// ```
    pub fn from_camera(c: &Camera) -> Self {
        let d = c.position - c.target;
        let distance = d.length().max(1e-3);
        let yaw = d.x.atan2(d.z);
        let pitch = (d.y / distance).clamp(-1.0, 1.0).asin();
        Self {
            target: c.target,
            yaw,
            pitch,
            distance,
            fov_y: c.fov_y,
            projection: c.projection,
            home: (c.target, yaw, pitch, distance),
        }
    }

    /// Back to the scene's framing.
    pub fn reset(&mut self) {
        (self.target, self.yaw, self.pitch, self.distance) = self.home;
    }

    /// Rotates by a mouse drag in pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-1.55, 1.55);
    }

    /// Moves the target in the view plane by a mouse drag in pixels.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let c = self.camera();
        let f = (c.target - c.position).normalize();
        let r = f.cross(Vec3::Y).normalize();
        let u = r.cross(f);
        let k = self.distance * 0.0015;
        self.target += (-r * dx + u * dy) * k;
    }

    /// Zooms by scroll steps (positive: closer).
    pub fn zoom(&mut self, steps: f32) {
        let home = self.home.3;
        self.distance = (self.distance * (-steps * 0.1).exp()).clamp(home * 0.066, home * 22.0);
    }

    /// The camera for rendering; near and far planes follow the distance, in proportion to the
    /// scene's framing (so a 7 mm scene behaves as a 10 m one).
    pub fn camera(&self) -> Camera {
        let dir =
            Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos());
        let zoom = self.distance / self.home.3;
        let projection = match self.projection {
            Projection::Orthographic { xmag, ymag } => {
                Projection::Orthographic { xmag: xmag * zoom, ymag: ymag * zoom }
            }
            p => p,
        };
        Camera {
            position: self.target + dir * self.distance,
            target: self.target,
            fov_y: self.fov_y,
            near: (self.distance * 0.05).clamp(self.home.3 * 0.0055, self.home.3 * 0.055),
            far: self.distance * 4.0 + self.home.3 * 2.2,
            projection,
        }
    }
}
