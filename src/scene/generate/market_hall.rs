//! `scenes/market-hall.gltf`: a barrel-vaulted market hall in centimetres, the held-out
//! scene. A nave under a vault of 9 m radius between arcades of columns, side aisles under
//! a gallery with a railing of thin bars, an entrance arch; stalls down the nave with
//! counters, crates and cloth canopies, cloth hung behind them; plants in hanging baskets
//! from the gallery's edge.
//!
//! Frozen: no fit has seen it, and `tests/scenes.rs` holds its files to a fixed hash.
//! Change it and the held-out measure measures something else.

use std::f32::consts::FRAC_PI_2;

use glam::{Quat, Vec3};
use serde_json::Value;

use super::parts::{self, Arch};
use super::{Builder, Look};

const TERRAZZO: Look = Look::solid("terrazzo", [0.50, 0.47, 0.42]);
const BRICK: Look = Look::solid("brick", [0.45, 0.22, 0.14]);
const STUCCO: Look = Look::solid("stucco", [0.80, 0.76, 0.68]);
const CAST_IRON: Look = Look::solid("cast iron", [0.12, 0.14, 0.13]);
const PINE: Look = Look::solid("pine", [0.52, 0.38, 0.22]);
const WICKER: Look = Look::solid("wicker", [0.48, 0.36, 0.20]);
const CANVAS: [Look; 2] = [Look::cloth("striped canvas", [0.60, 0.55, 0.40]), Look::cloth("red canvas", [0.50, 0.10, 0.08])];
const FERN: Look = Look::leaves("fern", [0.14, 0.36, 0.10]);

const LENGTH: f32 = 40.0;
const NAVE: f32 = 9.0;
const AISLE: f32 = 5.0;

/// One side of the hall (the aisle at +z), its arcade at z = NAVE.
fn side(b: &mut Builder, yaw: Quat, name: &str) -> usize {
    let bay = 5.0;
    let bays = (LENGTH / bay) as u32;
    let outer = NAVE + AISLE + 0.25;
    let mut parts = vec![
        b.cube(("outer wall", BRICK), Vec3::new(0.0, 4.25, outer), Vec3::new(LENGTH, 8.5, 0.5), 0.0),
        b.cube(("gallery floor", STUCCO), Vec3::new(0.0, 5.65, NAVE + AISLE * 0.5), Vec3::new(LENGTH, 0.3, AISLE + 0.6), 0.0),
        b.cube(("aisle roof", STUCCO), Vec3::new(0.0, 8.65, NAVE + AISLE * 0.5), Vec3::new(LENGTH, 0.3, AISLE + 0.6), 0.0),
        b.cube(("gallery rail", CAST_IRON), Vec3::new(0.0, 6.85, NAVE + 0.2), Vec3::new(LENGTH, 0.05, 0.05), 0.0),
    ];
    for i in 0..=bays {
        let x = -LENGTH * 0.5 + bay * i as f32;
        parts.push(b.cube(("column", CAST_IRON), Vec3::new(x, 4.0, NAVE), Vec3::new(0.45, 8.0, 0.45), 0.0));
        parts.push(b.cube(("capital", CAST_IRON), Vec3::new(x, 5.3, NAVE), Vec3::new(0.8, 0.25, 0.8), 0.0));
    }
    for i in 0..bays {
        let x = -LENGTH * 0.5 + bay * (i as f32 + 0.5);
        let arch = Arch { look: CAST_IRON, inner: bay * 0.5 - 0.35, outer: bay * 0.5 - 0.1, depth: 0.3, segments: 13 };
        parts.push(arch.build(b, "arcade arch", Vec3::new(x, 5.45, NAVE), Quat::IDENTITY));
        let bars = 30;
        for k in 0..bars {
            let bx = x - bay * 0.5 + bay * (k as f32 + 0.5) / bars as f32;
            parts.push(b.cube(("gallery bar", CAST_IRON), Vec3::new(bx, 6.3, NAVE + 0.2), Vec3::new(0.025, 1.1, 0.025), 0.0));
        }
        if i % 2 == 1 {
            // A basket hung from the gallery's edge on a chain, a fern spilling from it.
            parts.push(b.cube(("chain", CAST_IRON), Vec3::new(x, 4.75, NAVE + 0.6), Vec3::new(0.02, 1.5, 0.02), 0.0));
            parts.push(parts::plant(b, (FERN, WICKER, Some(WICKER)), Vec3::new(x, 3.6, NAVE + 0.6), (0.3, 0.55), 10));
        }
        // Shelves of crates in the aisle against the wall.
        if i % 3 != 2 {
            parts.push(parts::table(b, PINE, Vec3::new(x, 0.0, outer - 0.75), Vec3::new(3.6, 0.9, 0.9), 0.0));
            parts.push(parts::crates(b, PINE, Vec3::new(x - 1.6, 0.9, outer - 0.75), 4));
        }
    }
    b.group(name, Vec3::ZERO, yaw, parts)
}

/// A stall: a counter with crates on and before it, four posts, a canvas canopy sloping to
/// the front and a canvas hung at the back.
fn stall(b: &mut Builder, at: Vec3, yaw_deg: f32, canvas: Look) -> usize {
    let mut parts = vec![
        parts::table(b, PINE, Vec3::new(0.0, 0.0, 0.6), Vec3::new(3.0, 1.0, 0.95), 0.0),
        parts::crates(b, PINE, Vec3::new(-1.4, 0.95, 0.6), 4),
        parts::crates(b, PINE, Vec3::new(-1.0, 0.0, 1.5), 3),
        parts::hanging(b, (canvas, PINE), Vec3::new(0.0, 1.4, -0.45), (3.2, 2.2), Quat::IDENTITY),
    ];
    for (x, z, h) in [(-1.6, -0.5, 2.8), (1.6, -0.5, 2.8), (-1.6, 1.3, 2.4), (1.6, 1.3, 2.4)] {
        parts.push(b.cube(("stall post", PINE), Vec3::new(x, h * 0.5, z), Vec3::new(0.08, h, 0.08), 0.0));
    }
    let slope = Quat::from_rotation_x(-FRAC_PI_2 + 0.22);
    parts.push(b.quad(("canopy", canvas), Vec3::new(0.0, 2.6, 0.4), (3.5, 2.0), slope));
    b.group("stall", at, Quat::from_rotation_y(yaw_deg.to_radians()), parts)
}

/// The scene as glTF JSON and its binary buffer.
pub fn market_hall() -> (Value, Vec<u8>) {
    let mut b = Builder::new(100.0, 0x4a11);
    let width = 2.0 * (NAVE + AISLE + 0.5);
    let mut roots = vec![b.cube(("floor", TERRAZZO), Vec3::new(0.0, -0.1, 0.0), Vec3::new(LENGTH + 1.0, 0.2, width), 0.0)];
    roots.push(side(&mut b, Quat::IDENTITY, "south side"));
    roots.push(side(&mut b, Quat::from_rotation_y(std::f32::consts::PI), "north side"));
    // The nave's vault springs from the arcades' wall, its axis along x.
    roots.push(b.cube(("clerestory wall", BRICK), Vec3::new(0.0, 8.6, NAVE), Vec3::new(LENGTH, 1.2, 0.4), 0.0));
    roots.push(b.cube(("clerestory wall", BRICK), Vec3::new(0.0, 8.6, -NAVE), Vec3::new(LENGTH, 1.2, 0.4), 0.0));
    let vault = Arch { look: STUCCO, inner: NAVE, outer: NAVE + 0.4, depth: LENGTH, segments: 28 };
    roots.push(vault.build(&mut b, "vault", Vec3::new(0.0, 9.2, 0.0), Quat::from_rotation_y(FRAC_PI_2)));
    // The end walls, the west one pierced by the entrance arch.
    let end = LENGTH * 0.5 + 0.25;
    roots.push(b.cube(("east wall", BRICK), Vec3::new(end, 9.5, 0.0), Vec3::new(0.5, 19.0, width), 0.0));
    roots.push(b.cube(("west wall", BRICK), Vec3::new(-end, 9.5, -(width * 0.25 + 1.6)), Vec3::new(0.5, 19.0, width * 0.5 - 3.2), 0.0));
    roots.push(b.cube(("west wall", BRICK), Vec3::new(-end, 9.5, width * 0.25 + 1.6), Vec3::new(0.5, 19.0, width * 0.5 - 3.2), 0.0));
    roots.push(b.cube(("west wall", BRICK), Vec3::new(-end, 12.5, 0.0), Vec3::new(0.5, 13.0, 6.4), 0.0));
    let entrance = Arch { look: STUCCO, inner: 2.6, outer: 3.2, depth: 0.8, segments: 15 };
    roots.push(entrance.build(&mut b, "entrance arch", Vec3::new(-end, 3.4, 0.0), Quat::from_rotation_y(FRAC_PI_2)));
    for (k, x) in [-14.0, -6.0, 2.0, 10.0].into_iter().enumerate() {
        roots.push(stall(&mut b, Vec3::new(x, 0.0, 4.8), 180.0, CANVAS[k % 2]));
        roots.push(stall(&mut b, Vec3::new(x + 2.0, 0.0, -4.8), 0.0, CANVAS[(k + 1) % 2]));
    }
    // From inside the entrance, down the nave.
    b.finish(("market hall", "market-hall.bin"), roots, (Vec3::new(-18.0, 1.7, 2.0), Vec3::new(10.0, 3.5, -1.0), 60.0, 0.05))
}
