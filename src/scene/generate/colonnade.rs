//! The default scene, `scenes/colonnade.gltf`: a colonnade of arches on a plinth, steps,
//! walls and crates pushed against them, the creases and contact points where ambient
//! occlusion shows, in metres. Four materials (paving, plaster, stone, wood: base colours
//! only) give the lit views a scene to light.

use glam::{Quat, Vec3};
use serde_json::Value;

use super::{parts, Builder, Look, BIN_NAME};

const PAVING: Look = Look::solid("paving", [0.45, 0.40, 0.33]);
const PLASTER: Look = Look::solid("plaster", [0.72, 0.58, 0.44]);
const STONE: Look = Look::solid("stone", [0.70, 0.70, 0.66]);
const WOOD: Look = Look::solid("wood", [0.40, 0.25, 0.13]);

/// The scene as glTF JSON and its binary buffer.
pub fn colonnade() -> (Value, Vec<u8>) {
    let mut b = Builder::new(1.0, 0);
    let mut roots = Vec::new();

    roots.push(b.cube(("ground", PAVING), Vec3::new(0.0, -0.1, 0.0), Vec3::new(26.0, 0.2, 20.0), 0.0));
    roots.push(b.cube(("back wall", PLASTER), Vec3::new(0.0, 3.5, -8.25), Vec3::new(26.0, 7.0, 0.5), 0.0));
    roots.push(b.cube(("left wall", PLASTER), Vec3::new(-12.75, 3.5, 0.0), Vec3::new(0.5, 7.0, 20.0), 0.0));

    // The colonnade: a raised plinth, columns (base, shaft, capital), arches, a beam.
    let mut colonnade = vec![b.cube(("stylobate", STONE), Vec3::new(0.0, 0.15, 0.0), Vec3::new(20.0, 0.3, 2.0), 0.0)];
    let spacing = 2.5f32;
    let columns = 8;
    let x0 = -spacing * (columns - 1) as f32 * 0.5;
    for i in 0..columns {
        let parts = vec![
            b.cube(("column base", STONE), Vec3::new(0.0, 0.45, 0.0), Vec3::new(0.9, 0.3, 0.9), 0.0),
            b.cube(("column shaft", STONE), Vec3::new(0.0, 2.2, 0.0), Vec3::new(0.5, 3.2, 0.5), 0.0),
            b.cube(("column capital", STONE), Vec3::new(0.0, 3.95, 0.0), Vec3::new(0.8, 0.3, 0.8), 0.0),
        ];
        let x = x0 + spacing * i as f32;
        colonnade.push(b.group(&format!("column {i}"), Vec3::new(x, 0.0, 0.0), Quat::IDENTITY, parts));
    }
    for i in 0..columns - 1 {
        let x = x0 + spacing * (i as f32 + 0.5);
        let arch = parts::Arch { look: STONE, inner: 1.0, outer: 1.3, depth: 0.5, segments: 9 };
        colonnade.push(arch.build(&mut b, &format!("arch {i}"), Vec3::new(x, 4.1, 0.0), Quat::IDENTITY));
    }
    colonnade.push(b.cube(("entablature", STONE), Vec3::new(0.0, 5.65, 0.0), Vec3::new(19.5, 0.5, 0.8), 0.0));
    roots.push(b.group("colonnade", Vec3::new(0.0, 0.0, -4.0), Quat::IDENTITY, colonnade));

    // Steps rising toward the colonnade, on the right.
    let steps: Vec<usize> = (0..5)
        .map(|k| {
            let h = 0.18 * (k + 1) as f32;
            b.cube(("step", STONE), Vec3::new(0.0, h * 0.5, -0.6 * k as f32), Vec3::new(4.0, h, 0.6), 0.0)
        })
        .collect();
    roots.push(b.group("steps", Vec3::new(7.0, 0.0, 2.5), Quat::IDENTITY, steps));

    // Crates against the walls and one in the open, some stacked, some turned.
    let crates = vec![
        b.cube(("crate", WOOD), Vec3::new(-10.5, 0.5, -7.45), Vec3::splat(1.0), 0.0),
        b.cube(("crate", WOOD), Vec3::new(-9.2, 0.35, -7.6), Vec3::splat(0.7), 0.0),
        b.cube(("crate", WOOD), Vec3::new(-10.45, 1.3, -7.5), Vec3::splat(0.6), 20.0),
        b.cube(("crate", WOOD), Vec3::new(-11.9, 0.6, 1.5), Vec3::new(1.2, 1.2, 2.2), 0.0),
        b.cube(("bench", WOOD), Vec3::new(-12.1, 0.25, 5.0), Vec3::new(0.8, 0.5, 3.0), 0.0),
        b.cube(("crate", WOOD), Vec3::new(4.0, 0.45, -7.55), Vec3::new(2.0, 0.9, 0.9), 0.0),
        b.cube(("crate in the open", WOOD), Vec3::new(-3.0, 0.4, 2.5), Vec3::splat(0.8), 30.0),
        b.cube(("crate", WOOD), Vec3::new(-2.3, 0.25, 3.2), Vec3::splat(0.5), -15.0),
    ];
    roots.push(b.group("crates", Vec3::ZERO, Quat::IDENTITY, crates));

    // A camera looking into the colonnade from the front left.
    b.finish(("colonnade", BIN_NAME), roots, (Vec3::new(-7.5, 2.4, 8.5), Vec3::new(1.0, 2.0, -5.5), 55.0, 0.05))
}
