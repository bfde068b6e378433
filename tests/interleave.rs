//! The interleave geometry end to end on the GPU: for every factor, on every way the
//! renderer deinterleaves (the raster draws, their compute twin, the fused normals +
//! deinterleave), a depth image goes into its layers exactly as the CPU reference lays it
//! out, and the re-interleave brings it back bit for bit. Nothing but the factor changes
//! between the runs.

mod common;

use std::sync::Arc;

use common::*;
use deinterleaved_ssao::projection::DepthDesc;
use deinterleaved_ssao::scene::Camera;
use deinterleaved_ssao::ssao::config::DEFAULT_WORKGROUP;
use deinterleaved_ssao::ssao::passes::deinterleave::DeinterleavePass;
use deinterleaved_ssao::ssao::passes::normals_deinterleave::NormalsDeinterleavePass;
use deinterleaved_ssao::ssao::passes::reinterleave::ReinterleavePass;
use deinterleaved_ssao::ssao::passes::Builder;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::targets::{Targets, Uses};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Interleave, Normals, PassConstants};
use deinterleaved_ssao::vk::commands::CommandPool;
use deinterleaved_ssao::vk::memory::Sampler;
use deinterleaved_ssao::vk::pass::Units;
use deinterleaved_ssao::vk::record::Recorder;
use deinterleaved_ssao::vk::sync::State;
use deinterleaved_ssao::vk::{readback, upload};

/// How the depth reaches its layers.
#[derive(Clone, Copy, Debug)]
enum Deinterleave {
    Draws,
    Dispatches,
    FusedWithNormals,
}

/// A depth image whose every value survives the RG16F re-interleave exactly (multiples of
/// 1/8 below 128) and differs from its neighbours.
fn depth_image(w: u32, h: u32) -> Grid<f32> {
    Grid::from_fn(w, h, |x, y| (1 + (x * 31 + y * 17) % 1000) as f32 / 8.0)
}

fn round_trip(il: Interleave, how: Deinterleave, (w, h): (u32, u32)) {
    with_gpu(|gpu| {
        let pool = CommandPool::new(gpu).expect("pool");
        let sampler = Arc::new(Sampler::nearest(gpu).expect("sampler"));
        let b = Builder { gpu, sampler: &sampler, workgroup: Some(DEFAULT_WORKGROUP) };
        let desc = AoDesc { width: w, height: h, ..AoDesc::default() }.with_everything();
        let t = Targets::new(gpu, Uses { desc: &desc, compare: false }, 0).expect("targets");
        let layers = t.layers(il).expect("layer targets");
        let depth = depth_image(w, h);
        upload::image(gpu, &pool, t.full.view_z(), bytemuck::cast_slice(&depth.data), State::ShaderSampled).expect("upload");
        let camera = Camera::framing(glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0));
        let c = PassConstants::new(&AoParams::default(), (&camera.projection(), &DepthDesc::default()), w, h).for_interleave(il);
        let deinterleave = DeinterleavePass::new(&b, il).expect("deinterleave");
        let fused = NormalsDeinterleavePass::new(&b, il, Normals::Depth).expect("normals + deinterleave");
        let reinterleave = ReinterleavePass::new(&b, il).expect("reinterleave");
        pool.run_once(|cmd| {
            let mut rec = Recorder::new(gpu, cmd, None);
            let view_z = t.full.view_z().sampled_layer(0);
            match how {
                Deinterleave::Draws => deinterleave.record(&mut rec, Units::Raster, view_z, layers.z(), &c),
                Deinterleave::Dispatches => deinterleave.record(&mut rec, Units::Compute, view_z, layers.z(), &c),
                Deinterleave::FusedWithNormals => {
                    fused.record(&mut rec, (view_z, t.full.normals().sampled()), (layers.z(), layers.normals()), &c)
                }
            }
            // The depth layers stand in for AO layers: the re-interleave reads any layers.
            reinterleave.record(&mut rec, Units::Raster, (layers.z(), view_z), t.full.ao().output_layer(0), &c);
            Ok(())
        })
        .expect("submit");

        let want = reference::deinterleave(&depth, il);
        for (i, layer) in want.iter().enumerate() {
            let got = readback::read_f32(gpu, &pool, layers.z(), i as u32).expect("readback");
            assert_eq!(got, layer.data, "{il} {how:?} {w}x{h}: layer {i}");
        }
        let back = readback::read_rg16f(gpu, &pool, t.full.ao(), 0).expect("readback");
        for (i, (got, want)) in back.iter().zip(&depth.data).enumerate() {
            assert_eq!(got[0].to_bits(), want.to_bits(), "{il} {how:?} {w}x{h}: pixel {i} came back as {}, not {want}", got[0]);
        }
    });
}

#[test]
fn every_factor_deinterleaves_and_reinterleaves_a_depth_image_bit_for_bit() {
    for il in Interleave::all() {
        for how in [Deinterleave::Draws, Deinterleave::Dispatches, Deinterleave::FusedWithNormals] {
            for size in [(1, 1), (13, 7), (101, 59)] {
                round_trip(il, how, size);
            }
        }
    }
}
