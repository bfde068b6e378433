//! The window surface and its swapchain, recreated on resize, out-of-date and suboptimal.
//! A 0x0 (minimised) window has no swapchain; the viewer then renders nothing.

use std::sync::Arc;

use ash::vk;

use super::live::Live;
use super::memory::{Image, ImageDesc};
use super::Gpu;
use crate::error::{Error, Result, VkContext};

/// The instance extensions a surface on `display` needs.
pub fn surface_extensions(display: winit::raw_window_handle::RawDisplayHandle) -> Result<Vec<&'static std::ffi::CStr>> {
    let names = ash_window::enumerate_required_extensions(display).vk("vkEnumerateInstanceExtensionProperties")?;
    // SAFETY: ash-window returns pointers to its own static, NUL-terminated names.
    Ok(names.iter().map(|&p| unsafe { std::ffi::CStr::from_ptr(p) }).collect())
}

pub struct Surface {
    _live: Live,
    /// Keeps the instance alive for as long as the surface.
    _gpu: Arc<Gpu>,
    pub loader: ash::khr::surface::Instance,
    pub raw: vk::SurfaceKHR,
}

impl Surface {
    pub fn new(
        gpu: &Arc<Gpu>,
        display: winit::raw_window_handle::RawDisplayHandle,
        window: winit::raw_window_handle::RawWindowHandle,
    ) -> Result<Surface> {
        // SAFETY: the handles come from a live winit window that outlives the surface
        // (the viewer drops the surface before the window).
        let raw = unsafe { ash_window::create_surface(&gpu.entry, &gpu.instance, display, window, None) }.vk("vkCreate*SurfaceKHR")?;
        let loader = ash::khr::surface::Instance::new(&gpu.entry, &gpu.instance);
        // SAFETY: the surface and queue family belong to this instance and device.
        let supported = unsafe { loader.get_physical_device_surface_support(gpu.physical, gpu.queue_family, raw) }.unwrap_or(false);
        let surface = Surface { _live: Live::new(), _gpu: gpu.clone(), loader, raw };
        if !supported {
            return Err(Error::unsupported(&gpu.choice.name, ["presentation to this window from the graphics queue"]));
        }
        Ok(surface)
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchain made from this surface is gone (the viewer drops it first).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}

pub struct Swapchain {
    _live: Live,
    gpu: Arc<Gpu>,
    loader: ash::khr::swapchain::Device,
    pub raw: vk::SwapchainKHR,
    pub images: Vec<Image>,
    /// Signalled when rendering to image i is done; waited on by its presentation.
    pub render_done: Vec<vk::Semaphore>,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
}

/// The formats the composite pass can write as-is (no sRGB encoding, like the PNGs).
pub const PREFERRED_FORMATS: [vk::Format; 2] = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM];

impl Swapchain {
    /// A swapchain for `surface` at `size`; None while the window has no area.
    pub fn new(
        gpu: &Arc<Gpu>,
        surface: &Surface,
        size: (u32, u32),
        present_mode: vk::PresentModeKHR,
        old: Option<&Swapchain>,
    ) -> Result<Option<Swapchain>> {
        // SAFETY: queries on a live surface of this instance.
        let (caps, formats, modes) = unsafe {
            (
                surface
                    .loader
                    .get_physical_device_surface_capabilities(gpu.physical, surface.raw)
                    .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                surface.loader.get_physical_device_surface_formats(gpu.physical, surface.raw).vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                surface
                    .loader
                    .get_physical_device_surface_present_modes(gpu.physical, surface.raw)
                    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: size.0.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: size.1.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(None);
        }
        let format = PREFERRED_FORMATS.iter().find_map(|f| formats.iter().find(|s| s.format == *f)).ok_or_else(|| {
            Error::unsupported(&gpu.choice.name, ["a B8G8R8A8_UNORM or R8G8B8A8_UNORM swapchain"])
        })?;
        if !modes.contains(&present_mode) {
            return Err(Error::Usage(format!("present mode {present_mode:?} is not supported here (available: {modes:?})")));
        }
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        if !caps.supported_usage_flags.contains(usage) {
            return Err(Error::unsupported(&gpu.choice.name, ["swapchain images usable as attachment and copy source"]));
        }
        let count = if caps.max_image_count == 0 { caps.min_image_count + 1 } else { (caps.min_image_count + 1).min(caps.max_image_count) };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.raw)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let loader = ash::khr::swapchain::Device::new(&gpu.instance, &gpu.device);
        // SAFETY: a valid create info; the old swapchain (if any) is retired by this call
        // and destroyed by its owner afterwards.
        let raw = unsafe { loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        let mut swapchain = Swapchain {
            _live: Live::new(),
            gpu: gpu.clone(),
            loader,
            raw,
            images: Vec::new(),
            render_done: Vec::new(),
            format: format.format,
            extent,
        };
        // SAFETY: raw was just created.
        let raw_images = unsafe { swapchain.loader.get_swapchain_images(raw) }.vk("vkGetSwapchainImagesKHR")?;
        for (i, image) in raw_images.into_iter().enumerate() {
            let desc = ImageDesc::new(&format!("swapchain {i}"), format.format, extent.width, extent.height, usage);
            swapchain.images.push(Image::borrowed(gpu, image, desc)?);
            // SAFETY: a valid create info on a live device.
            let semaphore = unsafe { gpu.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.vk("vkCreateSemaphore")?;
            swapchain.render_done.push(semaphore);
        }
        Ok(Some(swapchain))
    }

    /// The next image, or None when the swapchain must be recreated first.
    pub fn acquire(&self, signal: vk::Semaphore) -> Result<Option<(u32, bool)>> {
        // SAFETY: the swapchain is live; `signal` is unsignalled (its last wait completed).
        match unsafe { self.loader.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Some((index, suboptimal))),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(None),
            Err(e) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR", result: e }),
        }
    }

    /// Presents image `index`; false when the swapchain should be recreated.
    pub fn present(&self, index: u32) -> Result<bool> {
        let (swapchains, indices, waits) = ([self.raw], [index], [self.render_done[index as usize]]);
        let info = vk::PresentInfoKHR::default().swapchains(&swapchains).image_indices(&indices).wait_semaphores(&waits);
        // SAFETY: the image was acquired and rendered; its semaphore is signalled by the
        // frame's submission.
        match unsafe { self.loader.queue_present(self.gpu.queue, &info) } {
            Ok(false) => Ok(true),
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
            Err(e) => Err(Error::Vulkan { call: "vkQueuePresentKHR", result: e }),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // Presentation may still wait on the semaphores: the device must be idle first.
        if let Err(e) = self.gpu.wait_idle() {
            self.gpu.log_teardown("waiting before the swapchain goes", &e);
        }
        self.images.clear();
        // SAFETY: the device is idle, so nothing uses the semaphores or the swapchain.
        unsafe {
            for &s in &self.render_done {
                self.gpu.device.destroy_semaphore(s, None);
            }
            self.loader.destroy_swapchain(self.raw, None);
        }
    }
}
