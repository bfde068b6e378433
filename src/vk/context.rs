//! The `Gpu`: a device and its one queue, the allocator, and what the device can do, that
//! every other object holds an `Arc` of. It is made on its own instance and device
//! (`Gpu::new`), or wraps an application's (`Gpu::from_external`). Its `Drop` tears down in
//! the one safe order: wait idle, check the allocator for leaks, drop the allocator, then
//! the device and, after it, the instance (where they are its own).

use std::ffi::{CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use gpu_allocator::AllocatorDebugSettings;

use super::device::{self, Candidate, DeviceChoice, EnabledFeatures, Requirements};
#[cfg(feature = "app")]
use super::instance::Instance;
use super::messages::MessageCounter;
use crate::error::{Error, Result, VkContext};

/// How to create the `Gpu`.
#[cfg(feature = "app")]
#[derive(Clone, Debug, Default)]
pub struct GpuOptions {
    /// Khronos validation with synchronization validation; every message is counted.
    pub validate: bool,
    /// With `validate`, the layer's best-practices checks too, their messages kept by name
    /// (`MessageCounter::advice`) rather than counted.
    pub best_practices: bool,
    /// A device index or a case-insensitive part of its name.
    pub device: Option<String>,
    /// Instance extensions a window surface needs (empty when headless).
    pub surface_extensions: Vec<&'static CStr>,
    /// What the application needs of a device; one that lacks any of it is not chosen.
    pub requirements: Requirements,
    /// Capture every pipeline's compiled statistics (VK_KHR_pipeline_executable_properties)
    /// where the device offers them; `Gpu::statistics` is None where it does not.
    pub pipeline_stats: bool,
}

/// The first failure of one `Gpu` that could not be returned (one met while tearing down):
/// per device, never shared between two.
#[derive(Debug, Default)]
pub struct Failures(std::sync::OnceLock<String>);

impl Failures {
    fn keep(&self, what: String) {
        let _ = self.0.set(what);
    }

    /// The first such failure, if any.
    pub fn first(&self) -> Option<&str> {
        self.0.get().map(String::as_str)
    }
}

pub struct Gpu {
    pub device: ash::Device,
    pub push_descriptor: ash::khr::push_descriptor::Device,
    pub physical: vk::PhysicalDevice,
    pub queue: vk::Queue,
    pub queue_family: u32,
    pub properties: vk::PhysicalDeviceProperties,
    pub timestamp_valid_bits: u32,
    pub choice: DeviceChoice,
    /// Why the requirements' storage formats cannot be written as storage images here
    /// (None: they can).
    pub storage_unsupported: Option<String>,
    /// Whether vertex shaders may write `gl_Layer` (asked for, and offered).
    pub output_layer: bool,
    /// The compiled pipelines' statistics, where asked for and offered.
    pub statistics: Option<super::stats::Statistics>,
    /// Always the crate's own, whoever made the device.
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    debug_device: Option<ash::ext::debug_utils::Device>,
    messages: Arc<MessageCounter>,
    /// What went wrong where no caller could be told (a teardown's wait).
    failures: Arc<Failures>,
    /// Whether anything was ever submitted to the queue (else there is nothing to wait for,
    /// and a device that cannot run anything, such as a null driver, is never asked to).
    submitted: AtomicBool,
    pub instance: ash::Instance,
    pub entry: ash::Entry,
    /// The instance this `Gpu` made, with the device (which it then destroys); None for an
    /// application's (`from_external`), which outlive it. Dropped after the device.
    #[cfg(feature = "app")]
    owned: Option<Instance>,
}

/// An application's device, handed to `Gpu::from_external`: the application keeps
/// ownership of every handle, and must keep them alive until the `Gpu` and everything made
/// from it are gone. The device must have been created from `instance` and
/// `physical_device`, with a queue of `queue_family_index` (graphics and compute), on an
/// instance of Vulkan 1.3 or later (`api_version`), with what `enabled` says it enabled.
/// The crate allocates its own memory on it (its own gpu-allocator instance), whatever
/// the application allocates with.
pub struct ExternalDevice<'a> {
    /// The Vulkan library's entry points the instance was made with.
    pub entry: &'a ash::Entry,
    /// The instance.
    pub instance: &'a ash::Instance,
    /// The `apiVersion` the instance was created with (`VkApplicationInfo`).
    pub api_version: u32,
    /// The physical device the device was made on.
    pub physical_device: vk::PhysicalDevice,
    /// The device.
    pub device: &'a ash::Device,
    /// The family of `queue` (graphics, compute and timestamps): the context's command
    /// buffers must come from a pool of it.
    pub queue_family_index: u32,
    /// A queue of that family; creation submits one upload to it and waits for it.
    pub queue: vk::Queue,
    /// The extensions and features the device was created with.
    pub enabled: EnabledFeatures,
}

/// The device commands the crate calls beyond Vulkan 1.0's, with what provides each: each
/// must resolve on an application's device before anything is made.
const DEVICE_COMMANDS: [(&CStr, &str); 4] = [
    (c"vkCmdPushDescriptorSetKHR", "the VK_KHR_push_descriptor extension"),
    (c"vkCmdPipelineBarrier2", "Vulkan 1.3 (synchronization2)"),
    (c"vkCmdBeginRendering", "Vulkan 1.3 (dynamic rendering)"),
    (c"vkQueueSubmit2", "Vulkan 1.3 (synchronization2)"),
];

fn allocator_desc(instance: &ash::Instance, device: &ash::Device, physical: vk::PhysicalDevice, log_leaks: bool) -> AllocatorCreateDesc {
    let mut debug_settings = AllocatorDebugSettings::default();
    debug_settings.log_leaks_on_shutdown = log_leaks;
    AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings,
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    }
}

impl Gpu {
    #[cfg(feature = "app")]
    pub fn new(options: &GpuOptions) -> Result<Arc<Gpu>> {
        let messages = Arc::new(MessageCounter::default());
        let owned = Instance::new(options.validate, options.best_practices, &options.surface_extensions, messages.clone())?;
        let instance = &owned.instance;
        let (candidate, (queue_family, timestamp_valid_bits)) = device::choose(instance, options.device.as_deref(), &options.requirements)?;
        let physical = candidate.physical;

        let priorities = [1.0f32];
        let queue_infos = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let mut device_extensions: Vec<*const i8> = device::REQUIRED_DEVICE_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
        if !options.surface_extensions.is_empty() {
            device_extensions.push(ash::khr::swapchain::NAME.as_ptr());
        }
        let storage_unsupported = device::storage_support(instance, physical, &options.requirements.storage_formats);
        let output_layer = options.requirements.output_layer && candidate.output_layer;
        let (features12, features13) = device::required_features();
        // The renderer's cut-outs `discard`, which SPIR-V 1.6 spells as a demotion to a helper
        // invocation; Vulkan 1.3 requires every device to offer it.
        let (mut features12, mut features13) = (
            features12.shader_output_layer(output_layer).shader_output_viewport_index(output_layer),
            features13.shader_demote_to_helper_invocation(true),
        );
        let features = vk::PhysicalDeviceFeatures::default().shader_storage_image_extended_formats(storage_unsupported.is_none());
        let capture = options.pipeline_stats && super::stats::offered(instance, physical);
        if capture {
            device_extensions.push(ash::khr::pipeline_executable_properties::NAME.as_ptr());
        }
        let mut executable_info = vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default().pipeline_executable_info(true);
        let mut device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_infos)
            .enabled_extension_names(&device_extensions)
            .enabled_features(&features)
            .push_next(&mut features12)
            .push_next(&mut features13);
        if capture {
            device_info = device_info.push_next(&mut executable_info);
        }
        // SAFETY: the physical device came from this instance and supports every
        // extension and feature requested (checked by device::choose).
        let device = unsafe { instance.create_device(physical, &device_info, None) }.vk("vkCreateDevice")?;
        let allocator = match Allocator::new(&allocator_desc(instance, &device, physical, true)) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: nothing was created from the device yet.
                unsafe { device.destroy_device(None) };
                return Err(e.into());
            }
        };
        // SAFETY: queue family and index 0 were requested at device creation.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let choice = candidate.choice();
        log::info!("device {}: {} ({}), Vulkan {}", choice.index, choice.name, choice.driver, choice.api_version);
        Ok(Arc::new(Gpu {
            push_descriptor: ash::khr::push_descriptor::Device::new(instance, &device),
            statistics: capture.then(|| super::stats::Statistics::new(instance, &device)),
            debug_device: owned.validating().then(|| ash::ext::debug_utils::Device::new(instance, &device)),
            device,
            physical,
            queue,
            queue_family,
            properties: candidate.properties,
            timestamp_valid_bits,
            choice,
            storage_unsupported,
            output_layer,
            allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
            messages,
            failures: Arc::default(),
            submitted: AtomicBool::new(false),
            instance: instance.clone(),
            entry: owned.entry.clone(),
            owned: Some(owned),
        }))
    }

    /// Wraps an application's device. Nothing is created but the crate's own allocator;
    /// a device that lacks `requirements`, or was not created with what the crate calls,
    /// is refused. What it offers is asked of it; what was enabled cannot be, and is the
    /// caller's word (`external.enabled`), checked against the commands it resolves.
    ///
    /// # Safety
    /// Every handle in `external` must be valid and stay valid (and the device not be
    /// destroyed) until the returned `Gpu` and everything made from it are dropped; the
    /// device must have been created as `ExternalDevice` documents, and `external.enabled`
    /// must be true of it; the queue must not be used by another thread while this crate
    /// submits to it (only at creation, never in a frame's recording).
    pub unsafe fn from_external(external: &ExternalDevice, requirements: &Requirements) -> Result<Arc<Gpu>> {
        let (instance, physical) = (external.instance, external.physical_device);
        let enabled = external.enabled;
        let requirements = Requirements { output_layer: enabled.shader_output_layer, ..requirements.clone() };
        let candidate: Candidate = device::inspect(instance, 0, physical, &requirements);
        let family = candidate.queue_family.filter(|&(f, _)| f == external.queue_family_index);
        let mut missing = candidate.missing.clone();
        if family.is_none() && candidate.queue_family.is_some() {
            missing.push(format!("queue family {} with graphics, compute and timestamps", external.queue_family_index));
        }
        if external.api_version < vk::API_VERSION_1_3 {
            missing.push(format!(
                "an instance of Vulkan 1.3 (it was created for {}.{})",
                vk::api_version_major(external.api_version),
                vk::api_version_minor(external.api_version)
            ));
        }
        missing.extend(enabled.missing().into_iter().map(|m| format!("{m} (not enabled on this device)")));
        if missing.is_empty() {
            for (command, from) in DEVICE_COMMANDS {
                // SAFETY: the caller vouches for the device handle; a query only.
                let resolved = unsafe { (instance.fp_v1_0().get_device_proc_addr)(external.device.handle(), command.as_ptr()) };
                if resolved.is_none() {
                    missing.push(format!("{} ({from}): the device does not resolve it, so it was not enabled", command.to_string_lossy()));
                }
            }
        }
        if !missing.is_empty() {
            return Err(Error::DeviceUnsupported { name: candidate.name, missing });
        }
        let timestamp_valid_bits = family.map_or(0, |(_, bits)| bits);
        let storage_unsupported = if enabled.shader_storage_image_extended_formats {
            device::storage_support(instance, physical, &requirements.storage_formats)
        } else {
            Some("the shaderStorageImageExtendedFormats feature (not enabled on this device)".into())
        };
        let device = external.device.clone();
        let allocator = Allocator::new(&allocator_desc(instance, &device, physical, false))?;
        Ok(Arc::new(Gpu {
            push_descriptor: ash::khr::push_descriptor::Device::new(instance, &device),
            device,
            physical,
            queue: external.queue,
            queue_family: external.queue_family_index,
            properties: candidate.properties,
            timestamp_valid_bits,
            choice: candidate.choice(),
            storage_unsupported,
            output_layer: enabled.shader_output_layer && candidate.output_layer,
            statistics: None,
            allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
            debug_device: None,
            messages: Arc::new(MessageCounter::default()),
            failures: Arc::default(),
            submitted: AtomicBool::new(false),
            instance: instance.clone(),
            entry: external.entry.clone(),
            #[cfg(feature = "app")]
            owned: None,
        }))
    }

    /// The allocator, for a library that allocates through it too (the viewer's panel); its
    /// allocations must be freed before this `Gpu` goes.
    pub fn shared_allocator(&self) -> Arc<Mutex<Allocator>> {
        Arc::clone(&self.allocator)
    }

    pub fn allocator(&self) -> MutexGuard<'_, Allocator> {
        // A poisoned lock only means another thread panicked mid-allocation; the
        // allocator's own state is still consistent, so keep going.
        self.allocator.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The validation-message counter; it keeps counting until the Gpu is gone, so
    /// messages from device destruction (leaked objects) are counted too.
    pub fn messages(&self) -> Arc<MessageCounter> {
        self.messages.clone()
    }

    /// What went wrong with this device that no caller was told, kept past the `Gpu`.
    pub fn failures(&self) -> Arc<Failures> {
        self.failures.clone()
    }

    /// Keeps an error met while tearing down, where it cannot be returned, for the owner of
    /// this device to report (`Failures::first`).
    pub fn log_teardown(&self, what: &str, e: &crate::error::Error) {
        log::debug!("{what}: {e}");
        self.failures.keep(format!("{what}: {e}"));
    }

    /// Names a handle in validation messages (a no-op without validation).
    pub fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        if let (Some(debug), Ok(name)) = (&self.debug_device, CString::new(name)) {
            let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
            // SAFETY: the handle belongs to this device; the name outlives the call.
            // A failure to name is harmless, so its result is ignored on purpose.
            let _ = unsafe { debug.set_debug_utils_object_name(&info) };
        }
    }

    /// Whether the device (and its instance) are this `Gpu`'s own, to destroy.
    fn owns_device(&self) -> bool {
        #[cfg(feature = "app")]
        return self.owned.is_some();
        #[cfg(not(feature = "app"))]
        false
    }

    /// Waits until the GPU is idle: the whole device where it is this `Gpu`'s own, else the
    /// one queue the crate was given (an application's other queues are none of its
    /// business). Only the program and an `unsafe` entry point whose contract holds the
    /// queue call it.
    pub fn wait_idle(&self) -> Result<()> {
        if !self.submitted.load(Ordering::Acquire) {
            return Ok(());
        }
        if self.owns_device() {
            // SAFETY: the device is live and the program's own: no other thread submits.
            unsafe { self.device.device_wait_idle() }.vk("vkDeviceWaitIdle")
        } else {
            // SAFETY: the application's queue, which the caller's contract keeps from other
            // threads for the call (only `AoContext::new` submits to it).
            unsafe { self.device.queue_wait_idle(self.queue) }.vk("vkQueueWaitIdle")
        }
    }

    /// Notes a submission to the queue (every one goes through `commands::FrameSlot`).
    pub fn note_submitted(&self) {
        self.submitted.store(true, Ordering::Release);
    }

    /// Bytes of the device's largest device-local memory heap.
    pub fn device_local_bytes(&self) -> u64 {
        // SAFETY: a query on this instance's physical device.
        let memory = unsafe { self.instance.get_physical_device_memory_properties(self.physical) };
        memory.memory_heaps[..memory.memory_heap_count as usize]
            .iter()
            .filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
            .map(|h| h.size)
            .max()
            .unwrap_or(0)
    }

    /// What the device can do with `format`.
    pub fn format_properties(&self, format: vk::Format) -> vk::FormatProperties {
        // SAFETY: a query on this instance's physical device.
        unsafe { self.instance.get_physical_device_format_properties(self.physical, format) }
    }

    /// Whether the device offers the extension `name` (enabled or not).
    pub fn has_device_extension(&self, name: &CStr) -> bool {
        device::offers_extension(&self.instance, self.physical, name)
    }

    pub fn max_image_size(&self) -> u32 {
        let l = &self.properties.limits;
        l.max_image_dimension2_d.min(l.max_framebuffer_width).min(l.max_framebuffer_height)
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // SAFETY: this is the last owner: every object created from the device holds an
        // Arc<Gpu> and is gone, so nothing uses the device or the allocator after. An
        // application's device and instance are its own to destroy, later.
        unsafe {
            if self.owns_device() {
                let _ = self.wait_idle();
            }
            let report = self.allocator().generate_report();
            if !report.allocations.is_empty() {
                for a in &report.allocations {
                    log::error!("leaked GPU allocation {:?} ({} bytes)", a.name, a.size);
                }
                self.messages.bump();
            }
            ManuallyDrop::drop(&mut self.allocator);
            if self.owns_device() {
                self.device.destroy_device(None);
            }
        }
        // The instance (and its messenger) goes after the device, as the field drops.
    }
}
