//! The oracle itself: validation must see a real hazard and a leaked object, or a clean
//! run would prove nothing.

use ash::vk;
use deinterleaved_ssao::vk::sync::{Barriers, State};
use deinterleaved_ssao::vk::{commands::CommandPool, Gpu, GpuOptions, Image, ImageDesc};

fn validated_gpu() -> std::sync::Arc<Gpu> {
    let device = std::env::var("DSSAO_TEST_DEVICE").unwrap_or_else(|_| "llvmpipe".into());
    Gpu::new(&GpuOptions { validate: true, device: Some(device), ..Default::default() }).expect("a validated Vulkan device")
}

#[test]
fn synchronization_validation_catches_a_missing_barrier() {
    let gpu = validated_gpu();
    let messages = gpu.messages();
    {
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(&gpu, ImageDesc::new("hazard", vk::Format::R8G8B8A8_UNORM, 8, 8, usage)).expect("image");
        let pool = CommandPool::new(&gpu).expect("pool");
        pool.run_once(|cmd| {
            Barriers::new().discard(&image, State::TransferDst).record(&gpu.device, cmd);
            let value = vk::ClearColorValue { float32: [0.0; 4] };
            // SAFETY: a deliberate write-after-write with no barrier between the clears;
            // the image is live and in TRANSFER_DST_OPTIMAL.
            unsafe {
                for _ in 0..2 {
                    gpu.device.cmd_clear_color_image(
                        cmd.raw(),
                        image.raw,
                        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                        &value,
                        &[image.range(&image.whole())],
                    );
                }
            }
            Ok(())
        })
        .expect("submit");
    }
    drop(gpu);
    assert!(messages.count() > 0, "the write-after-write hazard went unreported");
}

#[test]
fn a_leaked_object_is_reported_at_device_destruction() {
    let gpu = validated_gpu();
    let messages = gpu.messages();
    let info = vk::SamplerCreateInfo::default();
    // SAFETY: a valid sampler, deliberately never destroyed.
    let _leaked = unsafe { gpu.device.create_sampler(&info, None) }.expect("sampler");
    drop(gpu);
    assert!(messages.count() > 0, "the leaked sampler went unreported");
}
