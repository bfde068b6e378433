//! An object that moves on its own, for the history's motion vectors: the draws of one
//! named node slide to and fro along the world's x axis and turn about the vertical through
//! their centre, frame by frame. Loaded scenes keep no hierarchy (transforms are baked in),
//! so the object is moved as a whole, in world space, about where it stands in the file.

use glam::{Mat4, Quat, Vec3};

use super::Scene;
use crate::error::{Error, Result};

/// Frames of one slide there and back.
const PERIOD_FRAMES: f32 = 48.0;
/// How far the object slides either way, in metres.
const SLIDE_METRES: f32 = 0.75;
/// How far it turns a frame.
const TURN_DEG_PER_FRAME: f32 = 3.0;

/// The moving object: which draws it is, and where it stands.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// The node's name.
    pub node: String,
    /// Indices into the scene's draws.
    draws: Vec<usize>,
    /// The centre of its bounds in the file (it turns about the vertical through it).
    centre: Vec3,
    /// Scene units per metre (the slide is in metres).
    units_per_metre: f32,
}

impl Animation {
    /// The draws of every node named `node` in `scene`; an error naming the scene's nodes
    /// where none is.
    pub fn new(scene: &Scene, node: &str, units_per_metre: f32) -> Result<Animation> {
        let draws: Vec<usize> = scene.draw_nodes.iter().enumerate().filter(|(_, n)| n.as_str() == node).map(|(i, _)| i).collect();
        if draws.is_empty() {
            let mut names: Vec<&str> = scene.draw_nodes.iter().map(String::as_str).filter(|n| !n.is_empty()).collect();
            names.sort_unstable();
            names.dedup();
            let known = if names.is_empty() { "it names none".to_string() } else { format!("it has {}", names.join(", ")) };
            return Err(Error::Scene {
                path: scene.path.clone(),
                message: format!("has no node named {node:?} with triangles to animate ({known})"),
            });
        }
        let (mut min, mut max) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for &d in &draws {
            let r = scene.draws[d];
            for &i in &scene.indices[r.first_index as usize..(r.first_index + r.index_count) as usize] {
                min = min.min(scene.positions[i as usize]);
                max = max.max(scene.positions[i as usize]);
            }
        }
        Ok(Animation { node: node.to_string(), draws, centre: (min + max) * 0.5, units_per_metre })
    }

    /// Whether draw `d` of the scene moves.
    pub fn moves(&self, d: usize) -> bool {
        self.draws.contains(&d)
    }

    /// The object's transform at frame `k` (world to world; frame 0 is where the file puts
    /// it).
    pub fn transform(&self, k: u64) -> Mat4 {
        let phase = k as f32 / PERIOD_FRAMES * std::f32::consts::TAU;
        let slide = Vec3::X * (SLIDE_METRES * self.units_per_metre * phase.sin());
        let turn = Quat::from_rotation_y((TURN_DEG_PER_FRAME * k as f32).to_radians());
        Mat4::from_translation(self.centre + slide) * Mat4::from_quat(turn) * Mat4::from_translation(-self.centre)
    }

    /// The object alone, as it stands at frame `k`.
    pub fn posed_alone(&self, scene: &Scene, k: u64) -> Scene {
        let posed = self.posed(scene, k);
        let draws: Vec<_> = self.draws.iter().map(|&d| posed.draws[d]).collect();
        let indices: Vec<u32> = draws.iter().flat_map(|r| posed.indices[r.first_index as usize..(r.first_index + r.index_count) as usize].iter().copied()).collect();
        let mut first = 0;
        let draws = draws
            .iter()
            .map(|r| {
                first += r.index_count;
                super::DrawRange { first_index: first - r.index_count, index_count: r.index_count }
            })
            .collect();
        Scene { indices, draws, draw_nodes: vec![self.node.clone(); self.draws.len()], ..posed }
    }

    /// `scene` as it stands at frame `k`: the object's vertices moved (what the ray tracer
    /// sees).
    pub fn posed(&self, scene: &Scene, k: u64) -> Scene {
        let m = self.transform(k);
        let normal = glam::Mat3::from_mat4(m);
        let mut posed = scene.clone();
        let mut moved = vec![false; scene.positions.len()];
        for &d in &self.draws {
            let r = scene.draws[d];
            for &i in &scene.indices[r.first_index as usize..(r.first_index + r.index_count) as usize] {
                let i = i as usize;
                if !std::mem::replace(&mut moved[i], true) {
                    posed.positions[i] = m.transform_point3(scene.positions[i]);
                    posed.normals[i] = scene.normals[i].map(|n| normal * n);
                }
            }
        }
        for p in &posed.positions {
            posed.min = posed.min.min(*p);
            posed.max = posed.max.max(*p);
        }
        posed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_0_is_where_the_file_puts_it_and_the_centre_only_slides() {
        let a = Animation { node: "x".into(), draws: vec![0], centre: Vec3::new(1.0, 2.0, 3.0), units_per_metre: 1.0 };
        assert!(a.transform(0).abs_diff_eq(Mat4::IDENTITY, 1e-6));
        let quarter = a.transform(12).transform_point3(a.centre);
        assert!((quarter - (a.centre + Vec3::X * SLIDE_METRES)).length() < 1e-4, "{quarter}");
    }
}
