//! Keyboard and mouse: a fly camera and the keys that switch what the frame computes.

use std::collections::HashSet;

use glam::Vec3;
use winit::keyboard::KeyCode;

use crate::renderer::Frame;
use crate::scene::Camera;
use crate::ssao::params::Parameter;
use crate::ssao::{AoParams, Backend, Estimator, Mode, MsaaAo, Preset};
use crate::renderer::View;

/// The keys, as printed at start and on H.
pub fn help() -> String {
    let modes: Vec<String> = Mode::ALL.iter().enumerate().map(|(i, m)| format!("{} {}", i + 1, m.name())).collect();
    format!(
        "\
keys: W A S D move, Q E down/up, Shift faster, hold a mouse button and drag to look
      M: next mode; a mode by number: {}
      B: blur on/off    R: randomize on/off    C: raster / compute backend    T: disk / gtao estimator
      V: AO / composite / diff / depth / normals     + -: radius up/down    O: panel on/off
      X: split view on/off (drag the divider)                  L: magnifier 8x at the cursor
      K: MSAA 1 / 2 / 4 / 8             J: AO per sample / of sample 0
      Y: perspective / orthographic     G: normals from depth / G-buffer
      N: history on/off                 Backspace: forget the history     F: next preset
      P: screenshot (PNG)               H: this help           Esc: quit",
        modes.join(", ")
    )
}

/// A fly camera: yaw and pitch about world up, speed scaled to the scene.
pub struct FlyCamera {
    pub camera: Camera,
    yaw: f32,
    pitch: f32,
    speed: f32,
    held: HashSet<KeyCode>,
    pub looking: bool,
}

impl FlyCamera {
    pub fn new(camera: Camera, scene_radius: f32) -> FlyCamera {
        let f = camera.forward.normalize();
        FlyCamera {
            camera,
            yaw: f.x.atan2(-f.z),
            pitch: f.y.clamp(-1.0, 1.0).asin(),
            speed: scene_radius * 0.25,
            held: HashSet::new(),
            looking: false,
        }
    }

    pub fn key(&mut self, code: KeyCode, pressed: bool) {
        if pressed {
            self.held.insert(code);
        } else {
            self.held.remove(&code);
        }
    }

    pub fn mouse_moved(&mut self, dx: f64, dy: f64) {
        if self.looking {
            self.yaw += dx as f32 * 0.003;
            self.pitch = (self.pitch - dy as f32 * 0.003).clamp(-1.55, 1.55);
            self.apply_orientation();
        }
    }

    fn apply_orientation(&mut self) {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.camera.forward = Vec3::new(sy * cp, sp, -cy * cp);
        self.camera.up = Vec3::Y;
    }

    /// Moves by the held keys over `dt` seconds; true if the camera moved.
    pub fn update(&mut self, dt: f32) -> bool {
        let forward = self.camera.forward;
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let mut v = Vec3::ZERO;
        for (key, dir) in [
            (KeyCode::KeyW, forward),
            (KeyCode::KeyS, -forward),
            (KeyCode::KeyD, right),
            (KeyCode::KeyA, -right),
            (KeyCode::KeyE, Vec3::Y),
            (KeyCode::KeyQ, -Vec3::Y),
        ] {
            if self.held.contains(&key) {
                v += dir;
            }
        }
        if v == Vec3::ZERO {
            return false;
        }
        let fast = self.held.contains(&KeyCode::ShiftLeft) || self.held.contains(&KeyCode::ShiftRight);
        self.camera.eye += v.normalize() * self.speed * dt * if fast { 4.0 } else { 1.0 };
        true
    }
}

/// What a key press asks of the viewer beyond the frame settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    None,
    Screenshot,
    Help,
    /// The next MSAA sample count (a new renderer).
    NextMsaa,
    /// Reconstructed / G-buffer normals (a new renderer).
    ToggleNormals,
    /// Perspective / orthographic, keeping what the view shows.
    ToggleOrtho,
    TogglePanel,
    ToggleSplit,
    ToggleLens,
    /// Forget the history (the next frame starts it again).
    ResetHistory,
    Quit,
}

/// Switches to `mode`; a diff then compares with the mode it compared with before, unless
/// that is `mode` itself.
pub fn set_mode(s: &mut Frame, mode: Mode) {
    s.ao.mode = mode;
    if s.look.against == mode {
        s.look.against = mode.default_against();
    }
}

/// The next of `all` after `now` (the first after the last).
fn next<T: Copy + PartialEq>(all: &[T], now: T) -> T {
    let i = all.iter().position(|&x| x == now).map_or(0, |i| (i + 1) % all.len());
    all[i]
}

/// Applies a pressed key to the settings; returns what else it asks for.
pub fn apply_key(code: KeyCode, s: &mut Frame) -> Action {
    let p = &mut s.ao.params;
    match code {
        KeyCode::KeyM => set_mode(s, next(&Mode::ALL, s.ao.mode)),
        KeyCode::Digit1 | KeyCode::Digit2 | KeyCode::Digit3 | KeyCode::Digit4 | KeyCode::Digit5 | KeyCode::Digit6 => {
            let index = [KeyCode::Digit1, KeyCode::Digit2, KeyCode::Digit3, KeyCode::Digit4, KeyCode::Digit5, KeyCode::Digit6]
                .iter()
                .position(|&k| k == code);
            if let Some(&mode) = index.and_then(|i| Mode::ALL.get(i)) {
                set_mode(s, mode);
            }
        }
        KeyCode::KeyB => p.blur = !p.blur,
        KeyCode::KeyN => p.history = !p.history,
        KeyCode::Backspace => return Action::ResetHistory,
        KeyCode::KeyF => {
            // The bitmask keeps its own presets; the disk has none and becomes GTAO.
            let of = |preset: Preset| preset.params_for(p.estimator).unwrap_or_else(|| preset.params());
            let now = Preset::ALL.iter().position(|&preset| of(preset) == *p);
            let preset = Preset::ALL[now.map_or(0, |i| (i + 1) % Preset::ALL.len())];
            *p = AoParams { radius: p.radius, units_per_metre: p.units_per_metre, ..of(preset) };
            s.ao.mode = preset.mode();
        }
        KeyCode::KeyC => {
            s.ao.backend = match s.ao.backend {
                Backend::Raster => Backend::FusedCompute,
                _ => Backend::Raster,
            }
        }
        KeyCode::KeyR => p.randomize = !p.randomize,
        KeyCode::KeyT => *p = p.with_estimator(next(&Estimator::ALL, p.estimator)),
        KeyCode::KeyV => s.show(next(&View::ALL, s.shown())),
        KeyCode::Equal | KeyCode::NumpadAdd => p.radius = Parameter::clamped("radius", p.radius * 1.25),
        KeyCode::Minus | KeyCode::NumpadSubtract => p.radius = Parameter::clamped("radius", p.radius / 1.25),
        KeyCode::KeyJ => s.ao.msaa_ao = next(&MsaaAo::ALL, s.ao.msaa_ao),
        KeyCode::KeyK => return Action::NextMsaa,
        KeyCode::KeyG => return Action::ToggleNormals,
        KeyCode::KeyY => return Action::ToggleOrtho,
        KeyCode::KeyP => return Action::Screenshot,
        KeyCode::KeyH => return Action::Help,
        KeyCode::KeyO => return Action::TogglePanel,
        KeyCode::KeyX => return Action::ToggleSplit,
        KeyCode::KeyL => return Action::ToggleLens,
        KeyCode::Escape => return Action::Quit,
        _ => {}
    }
    Action::None
}
