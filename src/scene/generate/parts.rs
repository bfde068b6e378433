//! Pieces the generated scenes share: arches and vaults, furniture, cloth, plants of
//! alpha-masked leaf cards, and the leaves' texture.

use std::f32::consts::{FRAC_PI_2, PI};

use glam::{Quat, Vec3};

use super::{Builder, Look};

/// A semicircular ring of wedge blocks (voussoirs) about z, springing at the group's
/// origin: `inner` and `outer` radii, `depth` along z.
pub struct Arch {
    pub look: Look,
    pub inner: f32,
    pub outer: f32,
    pub depth: f32,
    pub segments: u32,
}

impl Arch {
    pub fn build(&self, b: &mut Builder, name: &str, at: Vec3, rotation: Quat) -> usize {
        let mid = (self.inner + self.outer) * 0.5;
        // A little longer than the outer arc's share, so neighbouring wedges leave no gap.
        let block_len = PI * self.outer / self.segments as f32 * 1.02;
        let wedges: Vec<usize> = (0..self.segments)
            .map(|k| {
                let angle = PI * (k as f32 + 0.5) / self.segments as f32;
                let offset = Vec3::new(angle.cos() * mid, angle.sin() * mid, 0.0);
                let size = Vec3::new(block_len, self.outer - self.inner, self.depth);
                b.block(("voussoir", self.look), offset, size, Quat::from_rotation_z(angle - FRAC_PI_2))
            })
            .collect();
        b.group(name, at, rotation, wedges)
    }
}

fn yaw(deg: f32) -> Quat {
    Quat::from_rotation_y(deg.to_radians())
}

/// A table `size` (width, depth, height) standing at `at`.
pub fn table(b: &mut Builder, look: Look, at: Vec3, size: Vec3, yaw_deg: f32) -> usize {
    let (w, d, h) = (size.x, size.y, size.z);
    let mut parts = vec![b.cube(("table top", look), Vec3::new(0.0, h - 0.025, 0.0), Vec3::new(w, 0.05, d), 0.0)];
    for (sx, sz) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let leg = Vec3::new(sx * (w * 0.5 - 0.06), (h - 0.05) * 0.5, sz * (d * 0.5 - 0.06));
        parts.push(b.cube(("table leg", look), leg, Vec3::new(0.06, h - 0.05, 0.06), 0.0));
    }
    b.group("table", at, yaw(yaw_deg), parts)
}

/// A chair facing its own +z.
pub fn chair(b: &mut Builder, look: Look, at: Vec3, yaw_deg: f32) -> usize {
    let mut parts = vec![
        b.cube(("chair seat", look), Vec3::new(0.0, 0.45, 0.0), Vec3::new(0.44, 0.04, 0.42), 0.0),
        b.cube(("chair back", look), Vec3::new(0.0, 0.75, -0.2), Vec3::new(0.44, 0.5, 0.03), 0.0),
    ];
    for (sx, sz) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        parts.push(b.cube(("chair leg", look), Vec3::new(sx * 0.19, 0.215, sz * 0.18), Vec3::new(0.035, 0.43, 0.035), 0.0));
    }
    b.group("chair", at, yaw(yaw_deg), parts)
}

/// A bench `length` long along its own x.
pub fn bench(b: &mut Builder, look: Look, at: Vec3, length: f32, yaw_deg: f32) -> usize {
    let parts = vec![
        b.cube(("bench seat", look), Vec3::new(0.0, 0.43, 0.0), Vec3::new(length, 0.06, 0.38), 0.0),
        b.cube(("bench support", look), Vec3::new(-length * 0.5 + 0.15, 0.2, 0.0), Vec3::new(0.08, 0.4, 0.32), 0.0),
        b.cube(("bench support", look), Vec3::new(length * 0.5 - 0.15, 0.2, 0.0), Vec3::new(0.08, 0.4, 0.32), 0.0),
    ];
    b.group("bench", at, yaw(yaw_deg), parts)
}

/// A stack of `count` crates of random sizes against one another.
pub fn crates(b: &mut Builder, look: Look, at: Vec3, count: u32) -> usize {
    let mut parts = Vec::new();
    let mut x = 0.0;
    for _ in 0..count {
        let s = b.random(0.35, 0.8);
        let turn = b.random(-20.0, 20.0);
        let z = b.random(-0.1, 0.1);
        parts.push(b.cube(("crate", look), Vec3::new(x + s * 0.5, s * 0.5, z), Vec3::splat(s), turn));
        if b.random(0.0, 1.0) < 0.4 {
            let t = s * b.random(0.5, 0.8);
            let turn = b.random(-30.0, 30.0);
            parts.push(b.cube(("crate", look), Vec3::new(x + s * 0.5, s + t * 0.5, 0.0), Vec3::splat(t), turn));
        }
        x += s + b.random(0.02, 0.25);
    }
    b.group("crates", at, Quat::IDENTITY, parts)
}

/// A cloth `size` wide and tall hung from a rod, its centre at `at`, facing its own +z: a
/// single double-sided plane, as a tapestry, a banner or an awning is modelled.
pub fn hanging(b: &mut Builder, (cloth, rod): (Look, Look), at: Vec3, size: (f32, f32), rotation: Quat) -> usize {
    let parts = vec![
        b.quad(("cloth", cloth), Vec3::ZERO, size, Quat::IDENTITY),
        b.cube(("rod", rod), Vec3::new(0.0, size.1 * 0.5 + 0.02, 0.0), Vec3::new(size.0 + 0.1, 0.04, 0.04), 0.0),
    ];
    b.group("hanging", at, rotation, parts)
}

/// A plant of `cards` leaf cards (each `leaf` metres square) leaning out from a stem of
/// `height`, standing in a pot at `at` (no pot where `pot` is None).
pub fn plant(b: &mut Builder, (leaves, stem, pot): (Look, Look, Option<Look>), at: Vec3, (height, leaf): (f32, f32), cards: u32) -> usize {
    let base = if pot.is_some() { 0.4 } else { 0.0 };
    let mut parts = Vec::new();
    if let Some(pot) = pot {
        parts.push(b.cube(("pot", pot), Vec3::new(0.0, 0.2, 0.0), Vec3::new(0.45, 0.4, 0.45), 45.0));
    }
    parts.push(b.cube(("stem", stem), Vec3::new(0.0, base + height * 0.5, 0.0), Vec3::new(0.04, height, 0.04), 0.0));
    for k in 0..cards {
        let turn = k as f32 * 137.5 + b.random(-15.0, 15.0);
        let lean = b.random(25.0, 60.0).to_radians();
        let y = base + height * (0.35 + 0.65 * (k as f32 + 0.5) / cards as f32);
        let rotation = yaw(turn) * Quat::from_rotation_x(-lean);
        // The card's lower edge at the stem, the card leaning out along its own +y.
        let centre = Vec3::new(0.0, y, 0.0) + rotation * Vec3::new(0.0, leaf * 0.5, 0.0);
        parts.push(b.quad(("leaves", leaves), centre, (leaf, leaf), rotation));
    }
    b.group("plant", at, Quat::IDENTITY, parts)
}

/// A tree: a trunk of `height` and a crown of `cards` leaf cards (each `leaf` metres) in a
/// sphere of `crown` metres about its top.
pub fn tree(b: &mut Builder, (leaves, bark): (Look, Look), at: Vec3, (height, crown, leaf): (f32, f32, f32), cards: u32) -> usize {
    let mut parts = vec![b.cube(("trunk", bark), Vec3::new(0.0, height * 0.5, 0.0), Vec3::new(0.22, height, 0.22), 0.0)];
    for _ in 0..cards {
        let (u, v, r) = (b.random(0.0, 1.0), b.random(-1.0, 1.0), b.random(0.3, 1.0));
        let (theta, s) = (2.0 * PI * u, (1.0 - v * v).sqrt());
        let p = Vec3::new(s * theta.cos(), v * 0.7, s * theta.sin()) * crown * r + Vec3::new(0.0, height + crown * 0.4, 0.0);
        let rotation = yaw(b.random(0.0, 360.0)) * Quat::from_rotation_x(b.random(-1.2, 1.2));
        parts.push(b.quad(("leaves", leaves), p, (leaf, leaf), rotation));
    }
    b.group("tree", at, Quat::IDENTITY, parts)
}

/// The leaves' texture: 128x128 RGBA, a spray of seven leaves from the bottom centre, its
/// alpha 255 on a leaf and 0 between (PNG, as a glTF buffer view holds it).
pub fn leaf_png() -> Vec<u8> {
    const N: u32 = 128;
    let mut rgba = Vec::with_capacity((N * N * 4) as usize);
    for y in 0..N {
        for x in 0..N {
            let p = glam::Vec2::new((x as f32 + 0.5) / N as f32 - 0.5, 1.0 - (y as f32 + 0.5) / N as f32);
            let on = (0..7).any(|k| {
                let a = (-60.0 + 20.0 * k as f32).to_radians();
                let axis = glam::Vec2::new(a.sin(), a.cos());
                let length = if k == 3 { 0.95 } else { 0.75 };
                // An ellipse along the leaf's axis, from the stem outwards.
                let along = p.dot(axis) - length * 0.5;
                let across = p.perp_dot(axis);
                (along / (length * 0.5)).powi(2) + (across / 0.09).powi(2) < 1.0
            });
            let shade = 200 + (p.y * 55.0) as u8;
            rgba.extend([shade, shade, shade, if on { 255 } else { 0 }]);
        }
    }
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut png);
    // The buffer is a well-formed 128x128 RGBA8 image, which the encoder always accepts.
    if let Err(e) = image::ImageEncoder::write_image(encoder, &rgba, N, N, image::ExtendedColorType::Rgba8) {
        unreachable!("a 128x128 RGBA8 image encodes as PNG: {e}");
    }
    png
}
