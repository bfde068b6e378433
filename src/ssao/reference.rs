//! The CPU reference of the whole chain, line for line with the GLSL (glsl/include/*.glsl
//! and the pass shaders): linear depth, normals, AO in every mode with either estimator
//! (with a deinterleaved mode's snapping of samples to layer texels), re-interleave, blur,
//! power. It starts from the
//! GPU's hardware depth, the one input the CPU cannot reproduce bit for bit. Where a frame
//! gives each pixel's far side (`AoDesc::far_side`), its linear depth comes as a grid of
//! its own, read where each sample's depth is (the far-side layers at its texel, the
//! reduced far side at its texel and level).
//!
//! Intermediate formats are modelled: RGBA8 normals, R16F AO layers, RG16F (AO, z); the
//! shaders truncate to f16 themselves, so the result does not hang on a GPU's rounding.

use glam::{Vec2, Vec3};

use super::estimator::Estimator;
use super::interface::{
    PassConstants, BITMASK_SECTORS, BLUR_RADIUS, FLAG_FINITE_FAR, FLAG_LINEAR_DEPTH, FLAG_STANDARD_Z, GTAO_SLICES, NUM_DIRECTIONS, NUM_STEPS,
};
use super::interleave::{jitter_index, Interleave};
use super::jitter::{first_direction, Jitter, JitterTable, UNRANDOMIZED};
use super::mode::{Layout, Mode, Order, Taps};
use super::history::{HistoryTexel, TemporalData};
use super::params::AoParams;

/// The same f32 values as the literals of glsl/include/ao.glsl.
const S: f32 = std::f32::consts::FRAC_1_SQRT_2;
const DIRECTIONS: [Vec2; NUM_DIRECTIONS as usize] = [
    Vec2::new(1.0, 0.0),
    Vec2::new(S, S),
    Vec2::new(0.0, 1.0),
    Vec2::new(-S, S),
    Vec2::new(-1.0, 0.0),
    Vec2::new(-S, -S),
    Vec2::new(0.0, -1.0),
    Vec2::new(S, -S),
];
const BLUR_FALLOFF: f32 = 1.0 / (2.0 * 1.5 * 1.5);

/// A W x H image of `T`, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<T> {
    pub width: u32,
    pub height: u32,
    pub data: Vec<T>,
}

impl<T: Copy> Grid<T> {
    pub fn from_fn(width: u32, height: u32, f: impl Fn(i32, i32) -> T) -> Grid<T> {
        let data = (0..height as i32).flat_map(|y| (0..width as i32).map(move |x| (x, y))).map(|(x, y)| f(x, y)).collect();
        Grid { width, height, data }
    }
    pub fn at(&self, x: i32, y: i32) -> T {
        self.data[(y as u32 * self.width + x as u32) as usize]
    }
    /// Clamp-to-edge fetch.
    pub fn clamped(&self, x: i32, y: i32) -> T {
        self.at(x.clamp(0, self.width as i32 - 1), y.clamp(0, self.height as i32 - 1))
    }
}

/// `quantize_f16` of glsl/include/common.glsl: drop the mantissa bits f16 lacks.
pub fn quantize_f16(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0xFFFF_E000)
}

/// `view_pos` of glsl/include/common.glsl, in the same folded form.
pub fn view_pos(c: &PassConstants, x: i32, y: i32, z: f32) -> Vec3 {
    let (inv, tan) = (Vec2::from(c.inv_full_size), Vec2::from(c.tan_half));
    let scale = 2.0 * inv * tan;
    let bias = (inv - 1.0) * tan;
    let xy = Vec2::new(x as f32, y as f32) * scale + bias;
    let xy = if c.orthographic() { xy } else { xy * z };
    Vec3::new(xy.x, xy.y, z)
}

/// `screen_radius` of glsl/include/common.glsl: the AO radius in texels 1/scale pixels
/// apart, at view depth z.
pub fn screen_radius(c: &PassConstants, scale: f32, z: f32) -> f32 {
    let r = c.radius * c.radius_to_screen * scale;
    if c.orthographic() {
        r
    } else {
        r / z
    }
}

/// `linear_depth` of glsl/include/common.glsl.
pub fn linear_depth(c: &PassConstants, d: f32) -> f32 {
    if c.flag(FLAG_LINEAR_DEPTH) {
        return d.min(c.far_z);
    }
    let r = if c.flag(FLAG_STANDARD_Z) { 1.0 - d } else { d };
    if r <= 0.0 {
        c.far_z
    } else if c.orthographic() {
        c.far_z - r * (c.far_z - c.near_z)
    } else if c.flag(FLAG_FINITE_FAR) {
        c.near_z * c.far_z / (c.near_z + r * (c.far_z - c.near_z))
    } else {
        (c.near_z / r).min(c.far_z)
    }
}

pub fn linearize(depth: &Grid<f32>, c: &PassConstants) -> Grid<f32> {
    Grid::from_fn(depth.width, depth.height, |x, y| linear_depth(c, depth.at(x, y)))
}

fn shorter_difference(view_z: &Grid<f32>, c: &PassConstants, p: Vec3, (x, y): (i32, i32), axis: (i32, i32)) -> Vec3 {
    let (extent, coord) = if axis.0 != 0 { (view_z.width as i32, x) } else { (view_z.height as i32, y) };
    let has_fwd = coord + 1 < extent;
    let has_back = coord > 0;
    let at = |dx: i32, dy: i32| view_pos(c, x + dx, y + dy, view_z.at(x + dx, y + dy));
    let fwd = if has_fwd { at(axis.0, axis.1) - p } else { Vec3::ZERO };
    let back = if has_back { p - at(-axis.0, -axis.1) } else { Vec3::ZERO };
    if !has_fwd {
        return back;
    }
    if !has_back {
        return fwd;
    }
    if fwd.dot(fwd) < back.dot(back) {
        fwd
    } else {
        back
    }
}

pub fn normal_at(view_z: &Grid<f32>, c: &PassConstants, x: i32, y: i32) -> Vec3 {
    let p = view_pos(c, x, y, view_z.at(x, y));
    let dx = shorter_difference(view_z, c, p, (x, y), (1, 0));
    let dy = shorter_difference(view_z, c, p, (x, y), (0, 1));
    let n = dy.cross(dx);
    let len2 = n.dot(n);
    if len2 > 0.0 {
        n / len2.sqrt()
    } else {
        Vec3::new(0.0, 0.0, -1.0)
    }
}

pub fn normals(view_z: &Grid<f32>, c: &PassConstants) -> Grid<Vec3> {
    Grid::from_fn(view_z.width, view_z.height, |x, y| normal_at(view_z, c, x, y))
}

pub fn encode_normal(n: Vec3) -> [u8; 4] {
    let e = ((n * 0.5 + 0.5) * 255.0).round().clamp(Vec3::ZERO, Vec3::splat(255.0));
    [e.x as u8, e.y as u8, e.z as u8, 255]
}

pub fn decode_normal(e: [u8; 4]) -> Vec3 {
    Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32) / 255.0 * 2.0 - 1.0
}

fn ao_contribution(c: &PassConstants, p: Vec3, n: Vec3, s: Vec3) -> f32 {
    let v = s - p;
    let v_dot_v = v.dot(v);
    let n_dot_v = n.dot(v) / v_dot_v.sqrt();
    let [neg_inv_r2, bias, ..] = c.estimator;
    (n_dot_v - bias).clamp(0.0, 1.0) * (v_dot_v * neg_inv_r2 + 1.0).clamp(0.0, 1.0)
}

/// A sample: its view position and the full-resolution pixel it stands for.
type Sample = (Vec3, (i32, i32));

/// The far side's linear depth per full-resolution pixel, where the frame gives one.
pub type FarSide<'a> = Option<&'a Grid<f32>>;

/// The far side of the sample placed last, by the full-resolution pixel it stands for
/// (glsl/include/ao.glsl's `ao_sample_far_z`: a reduced depth's sample reads the reduced
/// far side at its texel and level), where the frame gives one.
pub type FarAt<'a> = Option<&'a dyn Fn((i32, i32)) -> f32>;

/// How one pixel samples: its jitter entry, the direction (disk) or slice (GTAO) it starts
/// at (0: the sectored order), and the estimator.
#[derive(Clone, Copy, Debug)]
pub struct Sampling {
    pub jitter: Jitter,
    pub first_direction: usize,
    pub estimator: Estimator,
    /// glsl/include/ao.glsl's `g_snap`: an offset rounds to floor(v + snap).
    pub snap: Vec2,
}

/// The estimators of glsl/include/ao.glsl; `sample` gives the (clamped) sample `offset`
/// texels from the centre pixel `centre`, `ray_px` along its direction; the bitmask reads
/// `far` at each sample just placed.
pub fn estimate_ao(
    c: &PassConstants,
    centre: Sample,
    n: Vec3,
    sampling: Sampling,
    radius_px: f32,
    (sample, far): (impl Fn(Vec2, f32) -> Sample, FarAt),
) -> f32 {
    if radius_px < 1.0 {
        return 1.0;
    }
    match sampling.estimator {
        Estimator::Disk => estimate_disk(c, centre, n, (sampling.jitter, sampling.first_direction, sampling.snap), radius_px, sample),
        Estimator::Gtao => estimate_gtao(c, centre, n, (sampling.jitter, sampling.first_direction, sampling.snap), radius_px, sample),
        Estimator::Bitmask => {
            estimate_bitmask(c, centre, n, (sampling.jitter, sampling.first_direction, sampling.snap), radius_px, (sample, far))
        }
    }
}

fn rotate(d: Vec2, jitter: Jitter) -> Vec2 {
    Vec2::new(d.x * jitter[0] - d.y * jitter[1], d.x * jitter[1] + d.y * jitter[0])
}

fn estimate_disk(
    c: &PassConstants,
    (p, centre): Sample,
    n: Vec3,
    (jitter, first_direction, snap): (Jitter, usize, Vec2),
    radius_px: f32,
    sample: impl Fn(Vec2, f32) -> Sample,
) -> f32 {
    let step_px = radius_px / (NUM_STEPS + 1) as f32;
    let mut sum = 0.0;
    for k in 0..DIRECTIONS.len() {
        let dir = rotate(DIRECTIONS[(k + first_direction) % DIRECTIONS.len()], jitter);
        let mut ray_px = jitter[2] * step_px + 1.0;
        for _ in 0..NUM_STEPS {
            let offset = (ray_px * dir + snap).floor();
            let (s, pixel) = sample(offset, ray_px);
            if pixel != centre {
                sum += ao_contribution(c, p, n, s);
            }
            ray_px += step_px;
        }
    }
    sum *= c.estimator[2] / (NUM_DIRECTIONS * NUM_STEPS) as f32;
    (1.0 - 2.0 * sum).clamp(0.0, 1.0)
}

/// glsl/include/ao.glsl's PI literal, 3.14159265, is this f32.
const PI: f32 = std::f32::consts::PI;

/// `gtao_acos` of glsl/include/ao.glsl.
fn gtao_acos(x: f32) -> f32 {
    let a = x.abs();
    let r = (1.0 - a).sqrt() * (1.5707288 + a * (-0.2121144 + a * (0.0742610 + a * -0.0187293)));
    if x < 0.0 {
        PI - r
    } else {
        r
    }
}

fn gtao_arc(h: f32, gamma: f32, cos_gamma: f32, sin_gamma: f32) -> f32 {
    (cos_gamma + 2.0 * h * sin_gamma - (2.0 * h - gamma).cos()) * 0.25
}

fn gtao_horizon(c: &PassConstants, p: Vec3, view: Vec3, sample_pos: Vec3, low: f32) -> f32 {
    let delta = sample_pos - p;
    let dist = delta.length();
    let [falloff_mul, falloff_add, thin, _] = c.estimator;
    let compensated = Vec3::new(delta.x, delta.y, delta.z * thin).length();
    let weight = (compensated * falloff_mul + falloff_add).clamp(0.0, 1.0);
    low * (1.0 - weight) + delta.dot(view) / dist * weight
}

/// `Slice` of glsl/include/ao.glsl: the normal projected into the slice plane through the
/// view vector and `dir`.
#[derive(Clone, Copy)]
struct Slice {
    projected_length: f32,
    cos_gamma: f32,
    gamma: f32,
    sin_gamma: f32,
}

/// `gtao_slice` of glsl/include/ao.glsl.
fn gtao_slice(n: Vec3, view: Vec3, dir: Vec2) -> Slice {
    let along = Vec3::new(dir.x, dir.y, 0.0) - dir.dot(Vec2::new(view.x, view.y)) * view;
    let axis = along.cross(view).normalize();
    let projected = n - axis * n.dot(axis);
    let projected_length = projected.length();
    let cos_gamma = (projected.dot(view) / projected_length).clamp(0.0, 1.0);
    let gamma = if along.dot(projected) < 0.0 { -1.0 } else { 1.0 } * gtao_acos(cos_gamma);
    Slice { projected_length, cos_gamma, gamma, sin_gamma: gamma.sin() }
}

/// The slices' rotation and the slice direction of glsl/include/ao.glsl
/// (`gtao_rotation`, `gtao_direction`): direction k of `slices`.
fn gtao_direction(k: usize, slices: usize, jitter: Jitter) -> Vec2 {
    let table = slices == GTAO_SLICES as usize;
    let turn = jitter[1].atan2(jitter[0]) * GTAO_SLICES as f32 / slices as f32;
    let rotation = if table { jitter } else { [turn.cos(), turn.sin(), jitter[2], jitter[3]] };
    let at = std::f32::consts::PI * k as f32 / slices as f32;
    rotate(if table { DIRECTIONS[k] } else { Vec2::new(at.cos(), at.sin()) }, rotation)
}

/// `gtao_step_px` of glsl/include/ao.glsl.
fn gtao_step_px(s: usize, steps: usize, k: usize, slices: usize, jitter: Jitter, radius_px: f32) -> f32 {
    let noise = (jitter[2] + (k + s * slices) as f32 * 0.618034).fract();
    let t = (s as f32 + noise) / steps as f32;
    t * t * radius_px + 1.0
}

/// GTAO's sampling, which the bitmask shares: for each slice (from `first_slice` on), its
/// frame and its samples off the centre pixel (per step, the one toward the slice's
/// direction, side 1, then the one away, side -1), folded by `slice_visibility` into the
/// slice's visibility; their mean, clamped.
fn mean_over_slices(
    c: &PassConstants,
    (p, centre): Sample,
    n: Vec3,
    (jitter, first_slice, snap): (Jitter, usize, Vec2),
    radius_px: f32,
    sample: impl Fn(Vec2, f32) -> Sample,
    slice_visibility: impl Fn(&Slice, Vec3, &mut dyn Iterator<Item = (f32, Sample)>) -> f32,
) -> f32 {
    let view = if c.orthographic() { Vec3::new(0.0, 0.0, -1.0) } else { (-p).normalize() };
    let mut visibility = 0.0;
    let (slices, steps) = (c.params.gtao_slices as usize, c.params.gtao_steps as usize);
    for slice in 0..slices {
        let k = (slice + first_slice) % slices;
        let dir = gtao_direction(k, slices, jitter);
        let mut samples = (0..steps)
            .flat_map(|s| {
                let ray_px = gtao_step_px(s, steps, k, slices, jitter, radius_px);
                [(1.0, ray_px * dir, ray_px), (-1.0, -ray_px * dir, ray_px)]
            })
            .filter_map(|(side, offset, ray_px)| {
                let (pos, pixel) = sample((offset + snap).floor(), ray_px);
                (pixel != centre).then_some((side, (pos, pixel)))
            });
        visibility += slice_visibility(&gtao_slice(n, view, dir), view, &mut samples);
    }
    (visibility / slices as f32).clamp(0.0, 1.0)
}

/// `estimate_gtao` of glsl/include/ao.glsl.
fn estimate_gtao(
    c: &PassConstants,
    centre: Sample,
    n: Vec3,
    sampling: (Jitter, usize, Vec2),
    radius_px: f32,
    sample: impl Fn(Vec2, f32) -> Sample,
) -> f32 {
    let p = centre.0;
    mean_over_slices(c, centre, n, sampling, radius_px, sample, |sl, view, samples| {
        let Slice { projected_length, cos_gamma, gamma, sin_gamma } = *sl;
        let (low_pos, low_neg) = (-sin_gamma, sin_gamma);
        let (mut horizon_pos, mut horizon_neg) = (low_pos, low_neg);
        for (side, (pos, _)) in samples {
            if side > 0.0 {
                horizon_pos = horizon_pos.max(gtao_horizon(c, p, view, pos, low_pos));
            } else {
                horizon_neg = horizon_neg.max(gtao_horizon(c, p, view, pos, low_neg));
            }
        }
        let (h_pos, h_neg) = (gtao_acos(horizon_pos), -gtao_acos(horizon_neg));
        projected_length * (gtao_arc(h_pos, gamma, cos_gamma, sin_gamma) + gtao_arc(h_neg, gamma, cos_gamma, sin_gamma))
    })
}

const HALF_PI: f32 = std::f32::consts::FRAC_PI_2;

/// `BitmaskSlice` of glsl/include/ao.glsl.
struct BitmaskSlice {
    gamma: f32,
    cos_gamma: f32,
    sin_gamma: f32,
    low: f32,
    total: f32,
}

/// `bitmask_slice` of glsl/include/ao.glsl.
fn bitmask_slice(sl: &Slice) -> BitmaskSlice {
    let (gamma, cos_gamma) = (sl.gamma, sl.cos_gamma);
    let sin_gamma = if gamma < 0.0 { -1.0 } else { 1.0 } * (1.0 - cos_gamma * cos_gamma).max(0.0).sqrt();
    let low = (2.0 * cos_gamma + (2.0 * gamma - PI) * sin_gamma) * 0.25;
    BitmaskSlice { gamma, cos_gamma, sin_gamma, low, total: cos_gamma + gamma * sin_gamma }
}

/// `bitmask_position` of glsl/include/ao.glsl.
fn bitmask_position(c: f32, side: f32, b: &BitmaskSlice) -> f32 {
    let h = side * gtao_acos(c);
    if h >= b.gamma + HALF_PI {
        return 1.0;
    }
    if h <= b.gamma - HALF_PI {
        return 0.0;
    }
    let sin_h = side * (1.0 - c * c).max(0.0).sqrt();
    let cos_2h_gamma = (2.0 * c * c - 1.0) * b.cos_gamma + 2.0 * sin_h * c * b.sin_gamma;
    let from_view = (b.cos_gamma + 2.0 * h * b.sin_gamma - cos_2h_gamma) * 0.25;
    ((b.low + side * from_view) / b.total).clamp(0.0, 1.0)
}

/// `BITMASK_SLIVER` of glsl/include/ao.glsl.
const BITMASK_SLIVER: f32 = 0.05;

/// `bitmask_sectors` of glsl/include/ao.glsl.
fn bitmask_sectors(a: f32, b: f32) -> u32 {
    let sectors = BITMASK_SECTORS as f32;
    let first = (a * sectors + BITMASK_SLIVER).floor().clamp(0.0, sectors) as u32;
    let end = (b * sectors - BITMASK_SLIVER).ceil().clamp(0.0, sectors) as u32;
    if end <= first {
        return 0;
    }
    let below_end = if end >= 32 { u32::MAX } else { (1 << end) - 1 };
    below_end & !((1u32 << first) - 1)
}

/// `bitmask_back` of glsl/include/ao.glsl: where the occluder the sample at `sample_pos`
/// sees ends (relative to the centre p), its far side's linear depth `far_z` where the
/// frame gives one.
fn bitmask_back(c: &PassConstants, p: Vec3, (sample_pos, far_z): (Vec3, Option<f32>), front: Vec3) -> Vec3 {
    let [_, _, thickness, scale] = c.estimator;
    if let Some(far_z) = far_z {
        let depth = far_z - sample_pos.z;
        if depth > 0.0 && depth <= c.radius {
            let back_z = sample_pos.z + depth * scale;
            let back_pos = if c.orthographic() { Vec3::new(sample_pos.x, sample_pos.y, back_z) } else { sample_pos * (back_z / sample_pos.z) };
            return back_pos - p;
        }
    }
    let away = if c.orthographic() { Vec3::new(0.0, 0.0, 1.0) } else { sample_pos.normalize() };
    front + away * thickness
}

/// `bitmask_sample` of glsl/include/ao.glsl.
fn bitmask_sample(c: &PassConstants, (p, view): (Vec3, Vec3), (sample_pos, far_z): (Vec3, Option<f32>), side: f32, b: &BitmaskSlice) -> u32 {
    let front = sample_pos - p;
    let dist = front.length();
    let [falloff_mul, falloff_add, ..] = c.estimator;
    if dist * falloff_mul + falloff_add <= 0.0 {
        return 0;
    }
    let back = bitmask_back(c, p, (sample_pos, far_z), front);
    let front_at = bitmask_position((front.dot(view) / dist).clamp(-1.0, 1.0), side, b);
    let back_at = bitmask_position((back.dot(view) / back.length()).clamp(-1.0, 1.0), side, b);
    bitmask_sectors(front_at.min(back_at), front_at.max(back_at))
}

/// `estimate_bitmask` of glsl/include/ao.glsl.
fn estimate_bitmask(
    c: &PassConstants,
    centre: Sample,
    n: Vec3,
    sampling: (Jitter, usize, Vec2),
    radius_px: f32,
    sample: (impl Fn(Vec2, f32) -> Sample, FarAt),
) -> f32 {
    bitmask_indirect(c, centre, n, sampling, radius_px, sample, |_| Vec3::ZERO).0
}

/// `estimate_bitmask` of glsl/include/ao.glsl with INDIRECT defined: the AO, and the
/// one-bounce light gathered from `radiance` at each sample's pixel (its radiance over
/// the sectors it is the first to occupy, weighted as the free sectors are).
fn bitmask_indirect(
    c: &PassConstants,
    centre: Sample,
    n: Vec3,
    sampling: (Jitter, usize, Vec2),
    radius_px: f32,
    (sample, far): (impl Fn(Vec2, f32) -> Sample, FarAt),
    radiance: impl Fn((i32, i32)) -> Vec3,
) -> (f32, Vec3) {
    let p = centre.0;
    let light = std::cell::Cell::new(Vec3::ZERO);
    let slices = c.params.gtao_slices as f32;
    let ao = mean_over_slices(c, centre, n, sampling, radius_px, sample, |sl, view, samples| {
        let b = bitmask_slice(sl);
        let mut slice_light = Vec3::ZERO;
        let occupied = samples.fold(0u32, |mask, (side, (pos, pixel))| {
            let sectors = bitmask_sample(c, (p, view), (pos, far.map(|f| f(pixel))), side, &b);
            let fresh = sectors & !mask;
            if fresh != 0 {
                slice_light += radiance(pixel) * fresh.count_ones() as f32;
            }
            mask | sectors
        });
        let measure = sl.projected_length * b.total;
        light.set(light.get() + slice_light * (measure / BITMASK_SECTORS as f32));
        measure * (1.0 - occupied.count_ones() as f32 / BITMASK_SECTORS as f32)
    });
    (ao, light.get() / slices)
}

/// Where a pixel's samples are: the sample `offset` texels away, `ray_px` along its
/// direction.
type SampleAt<'a> = &'a dyn Fn(Vec2, f32) -> Sample;

/// What one pixel's estimate gets: the constants, the centre, its normal, how it samples,
/// its radius in texels, where its samples are and their far side.
type Estimate<'a, T> = &'a dyn Fn(&PassConstants, Sample, Vec3, Sampling, f32, SampleAt, FarAt) -> T;

/// The one bounce the bitmask gathers in `mode` (its layout) from `radiance` (rgb, full
/// resolution), as the indirect passes write it: a full-resolution layout's pass reads each
/// tap's radiance at its pixel, a deinterleaved one's from the radiance layers (the same
/// pixels). Normals reconstructed; `c` and `far` as for the AO.
pub fn indirect(mode: Mode, (view_z, far): (&Grid<f32>, FarSide), c: &PassConstants, radiance: &Grid<Vec3>) -> Grid<Vec3> {
    let table = if c.randomize() { JitterTable::randomized().for_frame(c.jitter_frame as u32) } else { JitterTable::uniform() };
    // The one-bounce light of the bitmask's samples (below one texel of radius: none).
    let estimate = |c: &PassConstants, centre, n, s: Sampling, radius_px: f32, sample: SampleAt, far: FarAt| {
        if radius_px < 1.0 {
            return Vec3::ZERO;
        }
        let sampling = (s.jitter, s.first_direction, s.snap);
        let light = bitmask_indirect(c, centre, n, sampling, radius_px, (sample, far), |(x, y)| radiance.at(x, y)).1;
        Vec3::new(quantize_f16(light.x), quantize_f16(light.y), quantize_f16(light.z))
    };
    match mode.layout() {
        Layout::FullRes { order, .. } => {
            let far = far.map(|f| (f, &TapSource::FullRes));
            ao_full_by((view_z, None), c, &table, (&TapSource::FullRes, far), order, &estimate)
        }
        Layout::Deinterleaved(il) => {
            let n = normals(view_z, c);
            let encoded = Grid { width: n.width, height: n.height, data: n.data.iter().map(|&n| encode_normal(n)).collect() };
            let layers = ao_layers_by((&deinterleave(view_z, il), far), &encoded, c, &table, il, &estimate);
            reinterleave(&layers, view_z.width, view_z.height, il)
        }
    }
}

/// glsl/include/pass/downsample.glsl: texel q of the coarser level is texel
/// (2q.x + (q.y & 1), 2q.y + (q.x & 1)) of `finer`, clamped to it.
pub fn downsample(finer: &Grid<f32>) -> Grid<f32> {
    Grid::from_fn((finer.width / 2).max(1), (finer.height / 2).max(1), |x, y| finer.clamped(2 * x + (y & 1), 2 * y + (x & 1)))
}

/// The depth mip chain: level 0 is `view_z`, every next level its downsample.
pub fn mips(view_z: &Grid<f32>, levels: u32) -> Vec<Grid<f32>> {
    let mut chain = vec![view_z.clone()];
    for _ in 1..levels {
        let next = downsample(chain.last().unwrap_or(view_z));
        chain.push(next);
    }
    chain
}

/// What a full-resolution mode reduces an image to for its taps.
enum Reduced {
    Full,
    Half(Grid<f32>),
    Mips(Vec<Grid<f32>>),
}

impl Reduced {
    fn source(&self) -> TapSource<'_> {
        match self {
            Reduced::Full => TapSource::FullRes,
            Reduced::Half(half) => TapSource::HalfRes(half),
            Reduced::Mips(chain) => TapSource::Mips(chain),
        }
    }
}

/// Where a full-resolution mode's taps read depth.
pub enum TapSource<'a> {
    FullRes,
    HalfRes(&'a Grid<f32>),
    /// SAO's chain: each tap at `tap_level` of its distance.
    Mips(&'a [Grid<f32>]),
}

/// glsl/include/strategy.glsl's `tap_level`: floor(log2(distance)) - 3, clamped.
pub fn tap_level(ray_px: f32, max_level: i32) -> usize {
    let n = ray_px as i32;
    let msb = if n > 0 { 31 - n.leading_zeros() as i32 } else { -1 };
    (msb - 3).clamp(0, max_level) as usize
}

/// A full-resolution mode: per-pixel jitter, taps from `taps`, normals inline (or the
/// G-buffer's `given` ones), directions in `order`; with a far side, its full-resolution
/// linear depth and what the taps read of it (reduced as the depth is).
pub fn ao_full(
    (view_z, given): (&Grid<f32>, Option<&Grid<[u8; 4]>>),
    c: &PassConstants,
    (table, estimator): (&JitterTable, Estimator),
    (taps, far): (&TapSource, Option<(&Grid<f32>, &TapSource)>),
    order: Order,
) -> Grid<f32> {
    let estimate = |c: &PassConstants, centre, n, s: Sampling, r, sample: SampleAt, far: FarAt| {
        estimate_ao(c, centre, n, Sampling { estimator, ..s }, r, (sample, far))
    };
    ao_full_by((view_z, given), c, table, (taps, far), order, &estimate)
}

/// Texel (x, y) of a full-resolution image as a mode's taps read it, at the level a tap
/// `ray_px` along its direction reads (the mip chain's; 0 elsewhere).
fn tap_texel(source: &TapSource, full: &Grid<f32>, (x, y): (i32, i32), level: usize) -> f32 {
    match source {
        TapSource::FullRes => full.at(x, y),
        TapSource::HalfRes(half) => half.clamped(x >> 1, y >> 1),
        TapSource::Mips(chain) => chain[level].clamped(x >> level, y >> level),
    }
}

/// `ao_full` with `estimate` per pixel.
fn ao_full_by<T: Copy>(
    (view_z, given): (&Grid<f32>, Option<&Grid<[u8; 4]>>),
    c: &PassConstants,
    table: &JitterTable,
    (taps, far): (&TapSource, Option<(&Grid<f32>, &TapSource)>),
    order: Order,
    estimate: Estimate<T>,
) -> Grid<T> {
    let randomize = c.randomize();
    // The mip level the sample placed last read, where its far side is read too.
    let level = &std::cell::Cell::new(0);
    let tap_z = |sx: i32, sy: i32, ray_px: f32| {
        level.set(if matches!(taps, TapSource::Mips(_)) { tap_level(ray_px, c.max_mip_level()) } else { 0 });
        tap_texel(taps, view_z, (sx, sy), level.get())
    };
    let far_at = far.map(|(full, source)| move |pixel: (i32, i32)| tap_texel(source, full, pixel, level.get()));
    let far_at: FarAt = far_at.as_ref().map(|f| f as &dyn Fn((i32, i32)) -> f32);
    Grid::from_fn(view_z.width, view_z.height, |x, y| {
        let z = view_z.at(x, y);
        let p = view_pos(c, x, y, z);
        let n = given.map_or_else(|| normal_at(view_z, c, x, y), |g| decode_normal(g.at(x, y)));
        let index = jitter_index(x as u32, y as u32);
        let jitter = if randomize { table.entry(index) } else { UNRANDOMIZED };
        let first_direction = if randomize && order == Order::Shuffled { first_direction(index) } else { 0 };
        // The estimate names its own estimator.
        let sampling = Sampling { jitter, first_direction, estimator: Estimator::Bitmask, snap: Vec2::splat(0.5) };
        let sample = |o: Vec2, ray_px| {
            let (sx, sy) = (x + o.x as i32, y + o.y as i32);
            let (sx, sy) = (sx.clamp(0, view_z.width as i32 - 1), sy.clamp(0, view_z.height as i32 - 1));
            (view_pos(c, sx, sy, tap_z(sx, sy, ray_px)), (sx, sy))
        };
        estimate(c, (p, (x, y)), n, sampling, screen_radius(c, 1.0, z), &sample, far_at)
    })
}

/// Layer `l` holds the full-res texels `interleave.pixel_of(l, qx, qy)`, clamped to the edge.
pub fn deinterleave<T: Copy>(full: &Grid<T>, interleave: Interleave) -> Vec<Grid<T>> {
    let (lw, lh) = interleave.layer_size(full.width, full.height);
    (0..interleave.layers())
        .map(|l| {
            Grid::from_fn(lw, lh, |qx, qy| {
                let (x, y) = interleave.pixel_of(l, qx as u32, qy as u32);
                full.clamped(x as i32, y as i32)
            })
        })
        .collect()
}

/// Full-res pixel (x, y) reads its texel of its layer.
pub fn reinterleave<T: Copy>(layers: &[Grid<T>], width: u32, height: u32, interleave: Interleave) -> Grid<T> {
    Grid::from_fn(width, height, |x, y| {
        let (qx, qy) = interleave.texel_of(x as u32, y as u32);
        layers[interleave.layer_of(x as u32, y as u32) as usize].at(qx as i32, qy as i32)
    })
}

/// The layer passes. A texel's jitter is that of the (unclamped) pixel it stands for; a
/// sample's far side is `far` at the full-resolution pixel its texel holds (the far-side
/// layers are deinterleaved as the depth is).
pub fn ao_layers(
    (layer_z, far): (&[Grid<f32>], FarSide),
    normals: &Grid<[u8; 4]>,
    c: &PassConstants,
    (table, estimator): (&JitterTable, Estimator),
    interleave: Interleave,
) -> Vec<Grid<f32>> {
    let estimate = |c: &PassConstants, centre, n, s: Sampling, r, sample: SampleAt, far: FarAt| {
        estimate_ao(c, centre, n, Sampling { estimator, ..s }, r, (sample, far))
    };
    ao_layers_by((layer_z, far), normals, c, table, interleave, &estimate)
}

/// `ao_layers` with `estimate` per texel.
fn ao_layers_by<T: Copy>(
    (layer_z, far): (&[Grid<f32>], FarSide),
    normals: &Grid<[u8; 4]>,
    c: &PassConstants,
    table: &JitterTable,
    interleave: Interleave,
    estimate: Estimate<T>,
) -> Vec<Grid<T>> {
    let (w, h) = (normals.width as i32, normals.height as i32);
    let randomize = c.randomize();
    let shift = c.layer_shift(interleave);
    // A tap rounds to the lattice of the layer it comes from (glsl/include/ao.glsl g_snap).
    let snap = Vec2::splat(0.5) - Vec2::new(shift.0 as f32, shift.1 as f32) / interleave.factor() as f32;
    // The far-side layers hold the far side of the pixels the depth layers' texels do.
    let far_at = far.map(|f| move |(x, y): (i32, i32)| f.at(x, y));
    let far_at: FarAt = far_at.as_ref().map(|f| f as &dyn Fn((i32, i32)) -> f32);
    (0..interleave.layers())
        .map(|l| {
            let lz = &layer_z[l as usize];
            // The taps' layer: this one, or the one this frame's shift names.
            let (tap, (cx, cy)) = interleave.tap_layer(l, shift);
            let tz = &layer_z[tap as usize];
            let unclamped = |qx: i32, qy: i32| interleave.pixel_of(l, qx as u32, qy as u32);
            let clamp_pixel = |(x, y): (u32, u32)| ((x as i32).min(w - 1), (y as i32).min(h - 1));
            let full_pixel = |qx: i32, qy: i32| clamp_pixel(unclamped(qx, qy));
            let tap_pixel = |tx: i32, ty: i32| clamp_pixel(interleave.pixel_of(tap, tx as u32, ty as u32));
            Grid::from_fn(lz.width, lz.height, |qx, qy| {
                let (px, py) = full_pixel(qx, qy);
                let z = lz.at(qx, qy);
                let n = decode_normal(normals.at(px, py));
                let (ux, uy) = unclamped(qx, qy);
                let jitter = if randomize { table.entry(jitter_index(ux, uy)) } else { UNRANDOMIZED };
                let radius_px = screen_radius(c, 1.0 / interleave.factor() as f32, z);
                // The estimate names its own estimator.
                let sampling = Sampling { jitter, first_direction: 0, estimator: Estimator::Bitmask, snap };
                let sample = |o: Vec2, _| {
                    let (sx, sy) = ((qx + o.x as i32 + cx).clamp(0, lz.width as i32 - 1), (qy + o.y as i32 + cy).clamp(0, lz.height as i32 - 1));
                    let (fx, fy) = tap_pixel(sx, sy);
                    (view_pos(c, fx, fy, tz.at(sx, sy)), (fx, fy))
                };
                estimate(c, (view_pos(c, px, py, z), (px, py)), n, sampling, radius_px, &sample, far_at)
            })
        })
        .collect()
}

fn blur_weight(c: &PassConstants, r: i32, dz: f32) -> f32 {
    let d = dz * c.sharpness;
    (-((r * r) as f32) * BLUR_FALLOFF - d * d).exp2()
}

/// One axis of the cross-bilateral blur over (AO, z) in RG16F.
pub fn blur(ao_z: &Grid<[f32; 2]>, c: &PassConstants, axis: (i32, i32)) -> Grid<[f32; 2]> {
    Grid::from_fn(ao_z.width, ao_z.height, |x, y| {
        let centre = ao_z.at(x, y);
        let (mut sum, mut weight_sum) = (centre[0], 1.0);
        for r in 1..=BLUR_RADIUS {
            let a = ao_z.clamped(x + axis.0 * r, y + axis.1 * r);
            let b = ao_z.clamped(x - axis.0 * r, y - axis.1 * r);
            let wa = blur_weight(c, r, a[1] - centre[1]);
            let wb = blur_weight(c, r, b[1] - centre[1]);
            sum += wa * a[0] + wb * b[0];
            weight_sum += wa + wb;
        }
        [quantize_f16(sum / weight_sum), centre[1]]
    })
}

/// `normal_from` of glsl/include/pass/history.glsl, from the linear depth `z`: from the
/// next neighbour on each axis; None on the last column or row (`has_normal`), which has
/// none.
fn normal_from(z: &Grid<f32>, c: &PassConstants, (x, y): (i32, i32), p: Vec3) -> Option<Vec3> {
    if x + 1 >= z.width as i32 || y + 1 >= z.height as i32 {
        return None;
    }
    let dx = view_pos(c, x + 1, y, z.at(x + 1, y)) - p;
    let dy = view_pos(c, x, y + 1, z.at(x, y + 1)) - p;
    let n = dy.cross(dx);
    let len2 = n.dot(n);
    Some(if len2 > 0.0 { n * (1.0 / len2.sqrt()) } else { Vec3::new(0.0, 0.0, -1.0) })
}

/// A history texel's (AO, frames).
type Held = [f32; 2];

/// The history pass (glsl/include/pass/history.glsl): this frame's (AO, z) blended into
/// `previous`, the history's texels and the linear depth of the frame that wrote them
/// (None: nothing to read, as a reset), by the camera's motion (or, where
/// `data.state[1]` says so, `velocity`'s motion vectors) and the limits from `data`.
/// Returns the texels (`HistoryTexel`) as the R16_UINT history holds them.
pub fn history(
    (ao_z, view_z): (&Grid<[f32; 2]>, &Grid<f32>),
    previous: Option<(&Grid<u16>, &Grid<f32>)>,
    velocity: Option<&Grid<[f32; 2]>>,
    data: &TemporalData,
    c: &PassConstants,
) -> Grid<u16> {
    let reproject = glam::Mat4::from_cols_array_2d(&data.reproject);
    let [most, margin, depth_tolerance, least_cosine] = data.limits;
    let (w, h) = (ao_z.width as i32, ao_z.height as i32);
    Grid::from_fn(ao_z.width, ao_z.height, |x, y| {
        let now = ao_z.at(x, y);
        let z = view_z.at(x, y);
        let p = view_pos(c, x, y, z);
        let n = normal_from(view_z, c, (x, y), p);
        let (mut lo, mut hi) = (now[0], now[0]);
        let gamma = data.motion[1];
        if gamma > 0.0 {
            let (mut sum, mut sum2) = (0.0f32, 0.0f32);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let a = ao_z.clamped(x + dx, y + dy)[0];
                    sum += a;
                    sum2 += a * a;
                }
            }
            let mean = sum / 9.0;
            let deviation = (sum2 / 9.0 - mean * mean).max(0.0).sqrt();
            (lo, hi) = (mean - gamma * deviation, mean + gamma * deviation);
        } else {
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let a = ao_z.clamped(x + dx, y + dy)[0];
                lo = lo.min(a);
                hi = hi.max(a);
            }
        }
        let (mut weight, mut then_ao, mut then_frames) = (0.0f32, 0.0f32, 0.0f32);
        let mut most = most;
        let q = reproject.transform_point3(p);
        if let (0, Some((texels, then_z)), true) = (data.state[0], previous, c.orthographic() || q.z > 0.0) {
            let (inv, tan) = (Vec2::from(c.inv_full_size), Vec2::from(c.tan_half));
            let (scale, bias) = (2.0 * inv * tan, (inv - 1.0) * tan);
            let xy = if c.orthographic() { Vec2::new(q.x, q.y) } else { Vec2::new(q.x, q.y) / q.z };
            let at = match (data.state[1], velocity) {
                (0, _) | (_, None) => (xy - bias) / scale,
                (_, Some(v)) => Vec2::new(x as f32, y as f32) + Vec2::from(v.at(x, y)) * Vec2::new(data.velocity[0], data.velocity[1]),
            };
            let base = at.floor();
            let f = at - base;
            most = (most / (1.0 + data.motion[0] * (at - Vec2::new(x as f32, y as f32)).length())).max(1.0);
            let n_then = n.map(|n| glam::Mat3::from_mat4(reproject) * n);
            let tap = |(dx, dy): (i32, i32)| -> Option<Held> {
                let (tx, ty) = (base.x as i32 + dx, base.y as i32 + dy);
                if tx < 0 || ty < 0 || tx >= w || ty >= h {
                    return None;
                }
                let t = HistoryTexel::unpack(texels.at(tx, ty));
                let z = then_z.at(tx, ty);
                // The normal's test where both have one; the depth's alone elsewhere.
                let same_normal = || match (n_then, normal_from(then_z, c, (tx, ty), view_pos(c, tx, ty, z))) {
                    (Some(a), Some(b)) => a.dot(b) >= least_cosine,
                    _ => true,
                };
                let same = t.frames >= 1 && (z - q.z).abs() <= depth_tolerance * q.z && same_normal();
                same.then_some([t.ao, t.frames as f32])
            };
            let mut centre = [None; 4];
            for (i, kept) in centre.iter_mut().enumerate() {
                let (ox, oy) = ((i & 1) as i32, (i >> 1) as i32);
                *kept = tap((ox, oy));
                let wt = (if ox == 1 { f.x } else { 1.0 - f.x }) * (if oy == 1 { f.y } else { 1.0 - f.y });
                if let (Some(t), true) = (*kept, wt > 0.0) {
                    weight += wt;
                    then_ao += wt * t[0];
                    then_frames += wt * t[1];
                }
            }
            if data.motion[3] > 0.0 {
                if let Some(sharp) = catmull_rom_mean(centre, f, tap) {
                    then_ao = sharp * weight;
                }
            }
        }
        let valid = weight >= 0.25;
        let frames = if valid { (then_frames / weight + 1.0).min(most) } else { 1.0 };
        let ao = if valid {
            let kept = (then_ao / weight).clamp(lo - margin, hi + margin);
            kept + (now[0] - kept) / frames
        } else {
            now[0]
        };
        HistoryTexel::pack(ao, frames)
    })
}

/// The Catmull-Rom weights of the texels at -1, 0, 1, 2 for a point t past 0.
fn catmull_rom(t: f32) -> [f32; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [-0.5 * t + t2 - 0.5 * t3, 1.0 - 2.5 * t2 + 1.5 * t3, 0.5 * t + 2.0 * t2 - 1.5 * t3, 0.5 * (t3 - t2)]
}

/// The history's sharp resampling: the Catmull-Rom mean of the 4 x 4 around the
/// reprojected point less its corners, clamped to the four nearest, where every tap saw the
/// surface (`tap` gives a texel that did); None elsewhere.
fn catmull_rom_mean(centre: [Option<Held>; 4], f: Vec2, tap: impl Fn((i32, i32)) -> Option<Held>) -> Option<f32> {
    const OUTER: [(i32, i32); 8] = [(-1, 0), (-1, 1), (2, 0), (2, 1), (0, -1), (1, -1), (0, 2), (1, 2)];
    let (wx, wy) = (catmull_rom(f.x), catmull_rom(f.y));
    let centre = centre.map(|t| t.map(|t| t[0]));
    let centre: [f32; 4] = [centre[0]?, centre[1]?, centre[2]?, centre[3]?];
    let (mut sum, mut total) = (0.0f32, 0.0f32);
    for (i, ao) in centre.iter().enumerate() {
        let wt = wx[1 + (i & 1)] * wy[1 + (i >> 1)];
        sum += wt * ao;
        total += wt;
    }
    for (dx, dy) in OUTER {
        let ao = tap((dx, dy))?[0];
        let wt = wx[(dx + 1) as usize] * wy[(dy + 1) as usize];
        sum += wt * ao;
        total += wt;
    }
    let (lo, hi) = centre.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &a| (lo.min(a), hi.max(a)));
    Some((sum / total).clamp(lo, hi))
}

/// `history_ao_z` of glsl/include/history_texel.glsl over the image: what the blur that
/// follows the history reads, its AO (NaN where a texel holds no frame, so unwritten)
/// beside this frame's linear depth truncated to f16.
pub fn history_ao_z(history: &Grid<u16>, view_z: &Grid<f32>) -> Grid<[f32; 2]> {
    Grid::from_fn(history.width, history.height, |x, y| {
        let t = HistoryTexel::unpack(history.at(x, y));
        [if t.frames >= 1 { t.ao } else { f32::NAN }, quantize_f16(view_z.at(x, y))]
    })
}

/// glsl/include/pass/history_ao.glsl: the history's (AO, z) as the AO result where no blur
/// follows, a pixel younger than `data.motion[2]` frames averaged with its neighbours of the
/// same surface.
pub fn history_ao(history: &Grid<u16>, view_z: &Grid<f32>, data: &TemporalData) -> Grid<[f32; 2]> {
    let young = data.motion[2];
    let ao_z = history_ao_z(history, view_z);
    Grid::from_fn(history.width, history.height, |x, y| {
        let h = ao_z.at(x, y);
        let frames = HistoryTexel::unpack(history.at(x, y)).frames as f32;
        if frames >= young {
            return h;
        }
        let strength = ((young - frames) / (young - 1.0).max(1.0)).clamp(0.0, 1.0);
        let (mut sum, mut weight) = (h[0], 1.0f32);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if (dx, dy) == (0, 0) {
                    continue;
                }
                let n = ao_z.clamped(x + dx, y + dy);
                let w = if (n[1] - h[1]).abs() <= data.limits[2] * h[1] { strength } else { 0.0 };
                sum += w * n[0];
                weight += w;
            }
        }
        [quantize_f16(sum / weight), h[1]]
    })
}

/// Everything the reference computes for one mode.
pub struct Reference {
    pub view_z: Grid<f32>,
    /// RGBA8 normals, as the deinterleaved path stores them.
    pub normals: Grid<[u8; 4]>,
    /// (AO, z) as RG16F after the AO stage, before the blur.
    pub ao_z: Grid<[f32; 2]>,
    /// The final AO after blur (if on) and power.
    pub ao: Grid<f32>,
}

/// The reference of `mode` with `params` (its estimator and blur; `c` holds the rest) from
/// hardware depth, normals reconstructed.
pub fn run(mode: Mode, depth: &Grid<f32>, c: &PassConstants, params: &AoParams) -> Reference {
    run_from_view_z(mode, linearize(depth, c), None, c, params)
}

/// The reference of `mode` with `params` from linear depth (one MSAA sample's, say) and,
/// with G-buffer normals, the encoded normals the AO passes read.
pub fn run_from_view_z(mode: Mode, view_z: Grid<f32>, gbuffer: Option<&Grid<[u8; 4]>>, c: &PassConstants, params: &AoParams) -> Reference {
    run_with_far_side(mode, (view_z, None), gbuffer, c, params)
}

/// `run_from_view_z` where the frame gives the far side's linear depth too (`far`).
pub fn run_with_far_side(
    mode: Mode,
    (view_z, far): (Grid<f32>, FarSide),
    gbuffer: Option<&Grid<[u8; 4]>>,
    c: &PassConstants,
    params: &AoParams,
) -> Reference {
    let (estimator, blur_on) = (params.estimator, params.blur);
    let table = if c.randomize() { JitterTable::randomized().for_frame(c.jitter_frame as u32) } else { JitterTable::uniform() };
    let normals = match gbuffer {
        Some(g) => g.clone(),
        None => {
            let n = normals(&view_z, c);
            Grid { width: n.width, height: n.height, data: n.data.iter().map(|&n| encode_normal(n)).collect() }
        }
    };
    let (width, height) = (view_z.width, view_z.height);
    let ao = match mode.layout() {
        Layout::FullRes { taps, order } => {
            // The far side is reduced as the depth is, each level from the same texels.
            let reduced = |full: &Grid<f32>| match taps {
                Taps::FullRes => Reduced::Full,
                Taps::HalfRes => Reduced::Half(downsample(full)),
                Taps::MipChain => Reduced::Mips(mips(full, c.max_mip_level() as u32 + 1)),
            };
            let (depth_taps, far_taps) = (reduced(&view_z), far.map(reduced));
            let far_source = far_taps.as_ref().map(Reduced::source);
            ao_full((&view_z, gbuffer), c, (&table, estimator), (&depth_taps.source(), far.zip(far_source.as_ref())), order)
        }
        Layout::Deinterleaved(il) => {
            let layers = ao_layers((&deinterleave(&view_z, il), far), &normals, c, (&table, estimator), il);
            let layers: Vec<Grid<f32>> = layers
                .into_iter()
                .map(|g| Grid { width: g.width, height: g.height, data: g.data.into_iter().map(quantize_f16).collect() })
                .collect();
            reinterleave(&layers, width, height, il)
        }
    };
    let ao_z = Grid::from_fn(width, height, |x, y| [quantize_f16(ao.at(x, y)), quantize_f16(view_z.at(x, y))]);
    let blurred = if blur_on { blur(&blur(&ao_z, c, (1, 0)), c, (0, 1)) } else { ao_z.clone() };
    let ao = Grid { width, height, data: blurred.data.iter().map(|v| v[0].powf(c.power)).collect() };
    Reference { view_z, normals, ao_z, ao }
}
