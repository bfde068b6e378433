//! `scenes/street.gltf`: an outdoor street in metres. Terraces of houses on both sides,
//! their windows recessed into the façades, balconies with railings of thin bars, cloth
//! awnings over the shop fronts, trees of alpha-masked foliage along the pavements, parked
//! cars, lamp posts, bollards and benches.

use glam::{Quat, Vec3};
use serde_json::Value;

use super::parts;
use super::{Builder, Look};

const ASPHALT: Look = Look::solid("asphalt", [0.08, 0.08, 0.085]);
const PAVING: Look = Look::solid("paving", [0.38, 0.36, 0.33]);
const RENDER: [Look; 3] = [
    Look::solid("ochre render", [0.62, 0.45, 0.25]),
    Look::solid("white render", [0.75, 0.73, 0.68]),
    Look::solid("brick", [0.40, 0.18, 0.12]),
];
const SANDSTONE: Look = Look::solid("sandstone", [0.60, 0.52, 0.40]);
const GLASS: Look = Look::solid("window", [0.05, 0.06, 0.07]);
const IRON: Look = Look::solid("iron", [0.05, 0.05, 0.05]);
const PAINT: Look = Look::solid("car paint", [0.35, 0.05, 0.04]);
const TYRE: Look = Look::solid("tyre", [0.03, 0.03, 0.03]);
const AWNING: Look = Look::cloth("awning", [0.10, 0.32, 0.18]);
const BARK: Look = Look::solid("bark", [0.20, 0.15, 0.10]);
const FOLIAGE: Look = Look::leaves("foliage", [0.16, 0.34, 0.09]);
const WOOD: Look = Look::solid("wood", [0.36, 0.22, 0.12]);

const FLOOR: f32 = 3.2;
/// Windows are this deep behind the façade.
const RECESS: f32 = 0.3;

/// A house `width` wide and `floors` high, in a frame where its façade is the plane z = 0
/// facing +z and its left edge is x = 0.
fn house(b: &mut Builder, x: f32, width: f32, floors: u32) -> usize {
    let wall = RENDER[(b.random(0.0, 3.0) as usize).min(2)];
    let height = FLOOR * floors as f32;
    let columns = ((width - 0.8) / 2.2).floor().max(1.0) as u32;
    let pitch = width / columns as f32;
    let (win_w, win_h, sill) = (1.1, 1.7, 0.9);
    // The house's mass stands behind its windows' glass; the façade is built around them.
    let mut parts = vec![b.cube(("house", GLASS), Vec3::new(width * 0.5, height * 0.5, -5.0 - RECESS), Vec3::new(width, height, 10.0), 0.0)];
    let layer = |b: &mut Builder, name: &str, x0: f32, x1: f32, y0: f32, y1: f32, look: Look| {
        b.cube((name, look), Vec3::new((x0 + x1) * 0.5, (y0 + y1) * 0.5, -RECESS * 0.5), Vec3::new(x1 - x0, y1 - y0, RECESS), 0.0)
    };
    for f in 0..floors {
        let y = FLOOR * f as f32;
        if f == 0 {
            // The shop front: a wide opening under an awning, a door, a stone plinth.
            parts.push(layer(b, "pier", 0.0, 0.4, 0.0, FLOOR, SANDSTONE));
            parts.push(layer(b, "pier", width - 0.4, width, 0.0, FLOOR, SANDSTONE));
            parts.push(layer(b, "stall riser", 0.4, width - 0.4, 0.0, 0.6, SANDSTONE));
            parts.push(layer(b, "fascia", 0.4, width - 0.4, FLOOR - 0.5, FLOOR, wall));
            let tilt = Quat::from_rotation_x(-1.1);
            let depth = 1.6;
            let centre = Vec3::new(width * 0.5, FLOOR - 0.55, 0.0) + tilt * Vec3::new(0.0, -depth * 0.5, 0.0);
            parts.push(b.quad(("awning", AWNING), centre, (width - 0.9, depth), tilt));
            parts.push(b.cube(("step", SANDSTONE), Vec3::new(width * 0.5, 0.075, 0.25), Vec3::new(1.4, 0.15, 0.5), 0.0));
            continue;
        }
        parts.push(layer(b, "spandrel", 0.0, width, y, y + sill, wall));
        parts.push(layer(b, "lintel", 0.0, width, y + sill + win_h, y + FLOOR, wall));
        for c in 0..=columns {
            let cx = pitch * c as f32;
            let (x0, x1) = ((cx - (pitch - win_w) * 0.5).max(0.0), (cx + (pitch - win_w) * 0.5).min(width));
            parts.push(layer(b, "pier", x0, x1, y + sill, y + sill + win_h, wall));
        }
        for c in 0..columns {
            let cx = pitch * (c as f32 + 0.5);
            parts.push(b.cube(("sill", SANDSTONE), Vec3::new(cx, y + sill - 0.04, 0.06), Vec3::new(win_w + 0.2, 0.08, 0.2), 0.0));
            if b.random(0.0, 1.0) < 0.35 {
                parts.push(balcony(b, Vec3::new(cx, y + 0.1, 0.0), win_w + 0.6));
            }
        }
    }
    parts.push(b.cube(("cornice", SANDSTONE), Vec3::new(width * 0.5, height + 0.15, 0.1), Vec3::new(width, 0.3, 0.6), 0.0));
    b.group("house", Vec3::new(x, 0.0, 0.0), Quat::IDENTITY, parts)
}

/// A balcony `width` wide before a window: a slab and a railing of thin bars.
fn balcony(b: &mut Builder, at: Vec3, width: f32) -> usize {
    let depth = 0.8;
    let mut parts = vec![
        b.cube(("balcony", SANDSTONE), Vec3::new(0.0, 0.0, depth * 0.5), Vec3::new(width, 0.12, depth), 0.0),
        b.cube(("rail", IRON), Vec3::new(0.0, 1.0, depth - 0.03), Vec3::new(width, 0.04, 0.04), 0.0),
    ];
    let bars = (width / 0.14) as u32;
    for k in 0..=bars {
        let x = -width * 0.5 + width * k as f32 / bars as f32;
        parts.push(b.cube(("bar", IRON), Vec3::new(x, 0.53, depth - 0.03), Vec3::new(0.02, 0.94, 0.02), 0.0));
    }
    for side in [-1.0, 1.0] {
        parts.push(b.cube(("rail", IRON), Vec3::new(side * (width * 0.5 - 0.02), 1.0, depth * 0.5), Vec3::new(0.04, 0.04, depth), 0.0));
    }
    b.group("balcony", at, Quat::IDENTITY, parts)
}

/// A parked car, its length along z.
fn car(b: &mut Builder, at: Vec3) -> usize {
    let mut parts = vec![
        b.cube(("car body", PAINT), Vec3::new(0.0, 0.6, 0.0), Vec3::new(1.75, 0.7, 4.2), 0.0),
        b.cube(("car cabin", GLASS), Vec3::new(0.0, 1.2, -0.2), Vec3::new(1.55, 0.55, 2.2), 0.0),
    ];
    for (x, z) in [(-0.8, -1.35), (0.8, -1.35), (-0.8, 1.35), (0.8, 1.35)] {
        parts.push(b.cube(("wheel", TYRE), Vec3::new(x, 0.32, z), Vec3::new(0.25, 0.64, 0.64), 0.0));
    }
    b.group("car", at, Quat::IDENTITY, parts)
}

/// One side of the street, in a frame where its façades are the plane z = 0 facing +z and
/// the street runs along x; its kerb is at z = 3.5.
fn side(b: &mut Builder, name: &str, yaw_deg: f32, seed: f32) -> usize {
    let mut parts = vec![b.cube(("pavement", PAVING), Vec3::new(0.0, 0.075, 1.75), Vec3::new(130.0, 0.15, 3.5), 0.0)];
    let mut x = -60.0;
    while x < 58.0 {
        let width = (b.random(7.0, 13.0) + seed).min(60.0 - x);
        let floors = b.random(3.0, 5.99) as u32;
        parts.push(house(b, x, width, floors));
        x += width;
    }
    for k in 0..10 {
        let x = -54.0 + 12.0 * k as f32 + seed;
        parts.push(parts::tree(b, (FOLIAGE, BARK), Vec3::new(x, 0.15, 2.6), (3.2, 1.8, 1.3), 44));
        parts.push(b.cube(("lamp post", IRON), Vec3::new(x + 6.0, 2.65, 3.2), Vec3::new(0.12, 5.0, 0.12), 0.0));
        parts.push(b.cube(("lamp arm", IRON), Vec3::new(x + 6.0, 5.1, 2.8), Vec3::new(0.08, 0.08, 0.8), 0.0));
        parts.push(b.cube(("bollard", IRON), Vec3::new(x + 3.0, 0.6, 3.3), Vec3::new(0.15, 0.9, 0.15), 0.0));
        if k % 3 == 1 {
            parts.push(parts::bench(b, WOOD, Vec3::new(x + 8.5, 0.15, 0.9), 1.8, 0.0));
        }
        if k % 2 == 0 {
            let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
            let car = car(b, Vec3::ZERO);
            parts.push(b.group("parked car", Vec3::new(x + 4.5, 0.0, 4.6), turn, vec![car]));
        }
    }
    b.group(name, Vec3::ZERO, Quat::from_rotation_y(yaw_deg.to_radians()), parts)
}

/// The scene as glTF JSON and its binary buffer.
pub fn street() -> (Value, Vec<u8>) {
    let mut b = Builder::new(1.0, 0x57ee7);
    let mut roots = vec![b.cube(("road", ASPHALT), Vec3::new(0.0, -0.1, 0.0), Vec3::new(30.0, 0.2, 130.0), 0.0)];
    let west = side(&mut b, "west side", 90.0, 0.0);
    roots.push(b.group("west", Vec3::new(-7.5, 0.0, 0.0), Quat::IDENTITY, vec![west]));
    let east = side(&mut b, "east side", -90.0, 1.5);
    roots.push(b.group("east", Vec3::new(7.5, 0.0, 0.0), Quat::IDENTITY, vec![east]));
    // Down the street from the middle of the road, at eye height.
    b.finish(("street", "street.bin"), roots, (Vec3::new(1.5, 1.7, -30.0), Vec3::new(-1.0, 3.0, 20.0), 55.0, 0.05))
}
