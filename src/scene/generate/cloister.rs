//! `scenes/cloister.gltf`: a two-storey cloister in centimetres. Four walks around an open
//! garth, each behind an arcade of deep arches (70 cm soffits) on piers and under a gallery
//! of small arches; cloth hung 6 cm before the walls and in the arches; potted plants of
//! alpha-masked leaf cards; benches, tables, chairs and crates; a well and two trees in
//! the garth.

use std::f32::consts::FRAC_PI_2;

use glam::{Quat, Vec3};
use serde_json::Value;

use super::parts::{self, Arch};
use super::{Builder, Look};

const LIMESTONE: Look = Look::solid("limestone", [0.66, 0.62, 0.55]);
const PLASTER: Look = Look::solid("plaster", [0.78, 0.72, 0.62]);
const FLAGSTONE: Look = Look::solid("flagstone", [0.42, 0.40, 0.37]);
const LAWN: Look = Look::solid("lawn", [0.16, 0.25, 0.09]);
const OAK: Look = Look::solid("oak", [0.33, 0.21, 0.11]);
const TERRACOTTA: Look = Look::solid("terracotta", [0.55, 0.27, 0.15]);
const TAPESTRY: Look = Look::cloth("tapestry", [0.45, 0.12, 0.10]);
const BANNER: Look = Look::cloth("banner", [0.12, 0.20, 0.45]);
const LEAVES: Look = Look::leaves("leaves", [0.20, 0.42, 0.12]);

/// The garth's half width, the walks' width, the arcade's bays per side, metres.
const GARTH: f32 = 7.0;
const WALK: f32 = 3.6;
const BAYS: u32 = 5;

/// One walk, in a frame where its arcade runs along x at z = GARTH and its wall stands
/// behind it at z = GARTH + WALK; `side` picks its furniture.
fn walk(b: &mut Builder, side: u32) -> usize {
    let bay = 2.0 * GARTH / BAYS as f32;
    let wall_z = GARTH + WALK + 0.25;
    let length = 2.0 * (GARTH + WALK + 0.5);
    let mut parts = vec![
        b.cube(("walk floor", FLAGSTONE), Vec3::new(0.0, -0.225, GARTH + WALK * 0.5), Vec3::new(length, 0.45, WALK + 0.8), 0.0),
        b.cube(("outer wall", PLASTER), Vec3::new(0.0, 4.5, wall_z), Vec3::new(length, 9.0, 0.5), 0.0),
        b.cube(("dwarf wall", LIMESTONE), Vec3::new(0.0, 0.25, GARTH), Vec3::new(2.0 * GARTH + 0.7, 0.5, 0.8), 0.0),
        // The gallery's floor is the walk's vault, the roof above both.
        b.cube(("walk ceiling", LIMESTONE), Vec3::new(0.0, 5.15, GARTH + WALK * 0.5), Vec3::new(length, 0.3, WALK + 0.9), 0.0),
        b.cube(("roof", OAK), Vec3::new(0.0, 8.75, GARTH + WALK * 0.5), Vec3::new(length, 0.3, WALK + 0.9), 0.0),
        b.cube(("spandrel wall", LIMESTONE), Vec3::new(0.0, 4.55, GARTH), Vec3::new(2.0 * GARTH + 0.7, 0.9, 0.7), 0.0),
        b.cube(("gallery wall", PLASTER), Vec3::new(0.0, 8.2, GARTH), Vec3::new(2.0 * GARTH + 0.7, 0.8, 0.4), 0.0),
    ];
    for i in 0..=BAYS {
        let x = -GARTH + bay * i as f32;
        parts.push(b.cube(("pier", LIMESTONE), Vec3::new(x, 1.55, GARTH), Vec3::new(0.7, 2.1, 0.7), 0.0));
        parts.push(b.cube(("spandrel", LIMESTONE), Vec3::new(x, 3.6, GARTH), Vec3::new(1.6, 1.0, 0.55), 0.0));
    }
    for i in 0..BAYS {
        let x = -GARTH + bay * (i as f32 + 0.5);
        let inner = (bay - 0.7) * 0.5;
        let arch = Arch { look: LIMESTONE, inner, outer: inner + 0.45, depth: 0.7, segments: 11 };
        parts.push(arch.build(b, "arch", Vec3::new(x, 2.6, GARTH), Quat::IDENTITY));
        // The gallery: two small arches a bay over a balustrade.
        for k in 0..2 {
            let gx = x + bay * (k as f32 - 0.5) * 0.5;
            let small = Arch { look: LIMESTONE, inner: bay * 0.25 - 0.15, outer: bay * 0.25 + 0.02, depth: 0.35, segments: 7 };
            parts.push(small.build(b, "gallery arch", Vec3::new(gx, 7.1, GARTH), Quat::IDENTITY));
            parts.push(b.cube(("gallery column", LIMESTONE), Vec3::new(gx - bay * 0.25, 6.2, GARTH), Vec3::new(0.3, 1.8, 0.3), 0.0));
        }
        parts.push(b.cube(("balustrade", LIMESTONE), Vec3::new(x, 5.75, GARTH), Vec3::new(bay, 0.9, 0.2), 0.0));
        let wall_face = GARTH + WALK - 0.06;
        match (side, i % 2) {
            (0 | 2, 1) => parts.push(parts::hanging(b, (TAPESTRY, OAK), Vec3::new(x, 2.4, wall_face), (2.0, 2.8), Quat::from_rotation_y(std::f32::consts::PI))),
            (1, _) if i != 2 => parts.push(parts::hanging(b, (BANNER, OAK), Vec3::new(x, 2.7, GARTH + 0.5), (1.0, 1.9), Quat::IDENTITY)),
            (1 | 3, 0) => parts.push(parts::bench(b, OAK, Vec3::new(x, 0.0, wall_face - 0.3), 2.0, 0.0)),
            _ => {}
        }
        if (side == 0 || side == 3) && i % 2 == 0 {
            parts.push(parts::plant(b, (LEAVES, OAK, Some(TERRACOTTA)), Vec3::new(x - bay * 0.5 + 0.3, 0.0, GARTH + 0.75), (0.9, 0.45), 9));
        }
    }
    match side {
        2 => {
            for x in [-3.0, 2.5] {
                parts.push(parts::table(b, OAK, Vec3::new(x, 0.0, GARTH + WALK * 0.55), Vec3::new(1.8, 0.85, 0.76), 0.0));
                for (dx, dz, turn) in [(-0.5, 0.7, 180.0), (0.5, 0.7, 180.0), (-0.5, -0.7, 0.0), (0.4, -0.75, 15.0)] {
                    parts.push(parts::chair(b, OAK, Vec3::new(x + dx, 0.0, GARTH + WALK * 0.55 + dz), turn));
                }
            }
        }
        3 => parts.push(parts::crates(b, OAK, Vec3::new(1.0, 0.0, GARTH + WALK - 0.5), 6)),
        _ => {}
    }
    b.group(&format!("walk {side}"), Vec3::ZERO, Quat::from_rotation_y(side as f32 * FRAC_PI_2), parts)
}

/// The scene as glTF JSON and its binary buffer.
pub fn cloister() -> (Value, Vec<u8>) {
    let mut b = Builder::new(100.0, 0x5eed_c105);
    let mut roots = vec![b.cube(("garth", LAWN), Vec3::new(0.0, -0.45, 0.0), Vec3::new(2.0 * GARTH, 0.3, 2.0 * GARTH), 0.0)];
    roots.extend((0..4).map(|side| walk(&mut b, side)));
    // The well: a ring of blocks under a roof on two posts.
    let mut well: Vec<usize> = (0..8)
        .map(|k| {
            let a = k as f32 * std::f32::consts::FRAC_PI_4;
            b.cube(("well ring", LIMESTONE), Vec3::new(a.cos() * 0.7, 0.4, a.sin() * 0.7), Vec3::new(0.3, 0.8, 0.6), -(a.to_degrees()))
        })
        .collect();
    well.push(b.cube(("well post", OAK), Vec3::new(-0.8, 1.1, 0.0), Vec3::new(0.12, 2.2, 0.12), 0.0));
    well.push(b.cube(("well post", OAK), Vec3::new(0.8, 1.1, 0.0), Vec3::new(0.12, 2.2, 0.12), 0.0));
    well.push(b.cube(("well roof", OAK), Vec3::new(0.0, 2.25, 0.0), Vec3::new(2.0, 0.1, 1.2), 0.0));
    roots.push(b.group("well", Vec3::new(0.0, -0.3, 0.0), Quat::IDENTITY, well));
    roots.push(parts::tree(&mut b, (LEAVES, OAK), Vec3::new(-4.0, -0.3, -3.5), (2.6, 1.4, 0.9), 36));
    roots.push(parts::tree(&mut b, (LEAVES, OAK), Vec3::new(4.2, -0.3, 3.8), (3.0, 1.6, 0.9), 40));
    // Along the first walk, the arcade on the left.
    b.finish(("cloister", "cloister.bin"), roots, (Vec3::new(-9.5, 1.6, GARTH + 2.6), Vec3::new(3.0, 2.0, GARTH + 0.4), 60.0, 0.05))
}
