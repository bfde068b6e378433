//! Instance, validation, device choice and the queue: the `Gpu` that every other object
//! holds an `Arc` of. Its `Drop` tears down in the one safe order: wait idle, check the
//! allocator for leaks, drop the allocator, the device, the debug messenger, the instance.

use std::ffi::{c_void, CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use gpu_allocator::AllocatorDebugSettings;

use crate::error::{Error, Result, VkContext};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The Vulkan loader, loaded once per process and never unloaded: some drivers do not
/// survive being unloaded and reloaded many times in one process (a test suite's pattern).
fn loader() -> Result<ash::Entry> {
    static ENTRY: std::sync::OnceLock<std::result::Result<ash::Entry, String>> = std::sync::OnceLock::new();
    // SAFETY: loading the system's Vulkan loader runs its initialisation code; the loader
    // is the one this process is meant to use.
    let entry = ENTRY.get_or_init(|| unsafe { ash::Entry::load() }.map_err(|e| e.to_string()));
    entry.clone().map_err(Error::Loader)
}

/// How to create the `Gpu`.
#[derive(Clone, Debug, Default)]
pub struct GpuOptions {
    /// Khronos validation with synchronization validation; every message is counted.
    pub validate: bool,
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

/// What an application needs of a device, beyond Vulkan 1.3 with synchronization2, dynamic
/// rendering, maintenance4, push descriptors and timestamps on a graphics+compute queue.
#[derive(Clone, Debug, Default)]
pub struct Requirements {
    /// Formats with the optimal-tiling features each must have.
    pub formats: Vec<(vk::Format, vk::FormatFeatureFlags)>,
    /// Colour attachments one draw must be able to write.
    pub color_attachments: u32,
    /// Formats the application would like to write as storage images: where the device
    /// cannot, `Gpu::storage_unsupported` says why and the device is still chosen.
    pub storage_formats: Vec<vk::Format>,
    /// Enable shaderOutputLayer (and shaderOutputViewportIndex, which the GLSL extension
    /// for `gl_Layer` in a vertex shader also needs) where the device has them.
    pub output_layer: bool,
}

/// What `--device` resolved to, for reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DeviceChoice {
    pub index: usize,
    pub name: String,
    pub device_type: String,
    pub driver: String,
    pub api_version: String,
}

/// Counts validation messages; shared with the debug callback through a raw pointer.
#[derive(Debug, Default)]
pub struct MessageCounter {
    count: AtomicUsize,
}

impl MessageCounter {
    pub fn count(&self) -> usize {
        self.count.load(Ordering::SeqCst)
    }
    fn bump(&self) {
        self.count.fetch_add(1, Ordering::SeqCst);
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
    /// Ours, or an application's shared with its own resources (`owns_allocator` false).
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    owns_allocator: bool,
    debug_device: Option<ash::ext::debug_utils::Device>,
    debug: DebugMessenger,
    messages: Arc<MessageCounter>,
    /// Whether this `Gpu` made the device and instance (and destroys them), or was given
    /// an application's (`from_external`), which outlive it.
    owns_device: bool,
    pub instance: ash::Instance,
    pub entry: ash::Entry,
}

/// An application's device, handed to `Gpu::from_external`: the application keeps
/// ownership of every handle, and must keep them alive until the `Gpu` and everything made
/// from it are gone. The device must have been created from `instance` and
/// `physical_device` with a queue of `queue_family_index` (graphics and compute), Vulkan
/// 1.3 with `REQUIRED_DEVICE_EXTENSIONS` and the features of `required_features`.
pub struct ExternalDevice<'a> {
    pub entry: &'a ash::Entry,
    pub instance: &'a ash::Instance,
    pub physical_device: vk::PhysicalDevice,
    pub device: &'a ash::Device,
    pub queue_family_index: u32,
    /// A queue of that family; creation submits one upload to it and waits for it.
    pub queue: vk::Queue,
    /// The application's gpu-allocator instance, or None to make one of our own.
    pub allocator: Option<Arc<Mutex<Allocator>>>,
    /// Whether `shaderStorageImageExtendedFormats` was enabled (the compute backends write
    /// R16F and RG16F storage images).
    pub shader_storage_image_extended_formats: bool,
    /// Whether `shaderOutputLayer` and `shaderOutputViewportIndex` were enabled (the
    /// raster-layered backend).
    pub shader_output_layer: bool,
}

/// Device extensions an application's device must enable.
pub const REQUIRED_DEVICE_EXTENSIONS: [&CStr; 1] = [ash::khr::push_descriptor::NAME];

/// The Vulkan 1.2 and 1.3 features an application's device must enable (chain both into
/// its `VkDeviceCreateInfo`).
pub fn required_features() -> (vk::PhysicalDeviceVulkan12Features<'static>, vk::PhysicalDeviceVulkan13Features<'static>) {
    (
        vk::PhysicalDeviceVulkan12Features::default().separate_depth_stencil_layouts(true),
        vk::PhysicalDeviceVulkan13Features::default().synchronization2(true).dynamic_rendering(true).maintenance4(true),
    )
}

struct Candidate {
    index: usize,
    physical: vk::PhysicalDevice,
    properties: vk::PhysicalDeviceProperties,
    driver: String,
    name: String,
    queue_family: Option<(u32, u32)>,
    missing: Vec<String>,
    /// shaderOutputLayer and shaderOutputViewportIndex.
    output_layer: bool,
}

impl Gpu {
    pub fn new(options: &GpuOptions) -> Result<Arc<Gpu>> {
        let entry = loader()?;
        let messages = Arc::new(MessageCounter::default());

        let mut layers: Vec<*const i8> = Vec::new();
        let mut extensions: Vec<*const i8> = options.surface_extensions.iter().map(|e| e.as_ptr()).collect();
        if options.validate {
            // SAFETY: plain enumeration with no pointers kept.
            let available = unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties")?;
            let found = available.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n == VALIDATION_LAYER));
            if !found {
                return Err(Error::NoValidationLayer);
            }
            layers.push(VALIDATION_LAYER.as_ptr());
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }

        let app_info = vk::ApplicationInfo::default()
            .application_name(c"deinterleaved-ssao")
            .engine_name(c"deinterleaved-ssao")
            .api_version(vk::API_VERSION_1_3);
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut validation_features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let user_data = Arc::as_ptr(&messages) as *mut c_void;
        let mut messenger_info = messenger_create_info(user_data);
        let mut instance_info =
            vk::InstanceCreateInfo::default().application_info(&app_info).enabled_layer_names(&layers).enabled_extension_names(&extensions);
        if options.validate {
            // Chained here as well, so that instance creation and destruction are checked.
            instance_info = instance_info.push_next(&mut validation_features).push_next(&mut messenger_info);
        }
        // SAFETY: every pointer in instance_info refers to locals that outlive the call;
        // `messages` is kept alive by the returned Gpu, which outlives the instance.
        let instance = match unsafe { entry.create_instance(&instance_info, None) } {
            Ok(i) => i,
            // The loader's answer when it found no driver at all.
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => return Err(Error::NoDevice),
            Err(e) => return Err(Error::Vulkan { call: "vkCreateInstance", result: e }),
        };

        let debug = if options.validate {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = messenger_create_info(user_data);
            // SAFETY: the instance is live; the callback's user data outlives the messenger.
            match unsafe { loader.create_debug_utils_messenger(&info, None) } {
                Ok(m) => Some((loader, m)),
                Err(e) => {
                    // SAFETY: nothing was created from the instance yet.
                    unsafe { instance.destroy_instance(None) };
                    return Err(Error::Vulkan { call: "vkCreateDebugUtilsMessengerEXT", result: e });
                }
            }
        } else {
            None
        };

        // From here on a failure must still destroy the instance: build a partial owner.
        let partial = PartialInstance { entry, instance, debug };
        let (candidate, (queue_family, timestamp_valid_bits)) = choose_device(&partial.instance, options)?;
        let physical = candidate.physical;

        let priorities = [1.0f32];
        let queue_infos = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let mut device_extensions = vec![ash::khr::push_descriptor::NAME.as_ptr()];
        if !options.surface_extensions.is_empty() {
            device_extensions.push(ash::khr::swapchain::NAME.as_ptr());
        }
        let storage_unsupported = storage_support(&partial.instance, physical, &options.requirements.storage_formats);
        let output_layer = options.requirements.output_layer && candidate.output_layer;
        let (features12, features13) = required_features();
        let (mut features12, mut features13) =
            (features12.shader_output_layer(output_layer).shader_output_viewport_index(output_layer), features13);
        let features = vk::PhysicalDeviceFeatures::default().shader_storage_image_extended_formats(storage_unsupported.is_none());
        let capture = options.pipeline_stats && super::stats::offered(&partial.instance, physical);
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
        // extension and feature requested (checked by choose_device).
        let device = unsafe { partial.instance.create_device(physical, &device_info, None) }.vk("vkCreateDevice")?;
        // SAFETY: queue family and index 0 were requested at device creation.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let push_descriptor = ash::khr::push_descriptor::Device::new(&partial.instance, &device);
        let statistics = capture.then(|| super::stats::Statistics::new(&partial.instance, &device));

        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: partial.instance.clone(),
            device: device.clone(),
            physical_device: physical,
            debug_settings: {
                let mut d = AllocatorDebugSettings::default();
                d.log_leaks_on_shutdown = true;
                d
            },
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        });
        let allocator = match allocator {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: nothing was created from the device yet.
                unsafe { device.destroy_device(None) };
                return Err(e.into());
            }
        };

        let (entry, instance, debug) = partial.into_parts();
        let debug_device = options.validate.then(|| ash::ext::debug_utils::Device::new(&instance, &device));
        let choice = DeviceChoice {
            index: candidate.index,
            name: candidate.name.clone(),
            device_type: format!("{:?}", candidate.properties.device_type),
            driver: candidate.driver.clone(),
            api_version: version_string(candidate.properties.api_version),
        };
        log::info!("device {}: {} ({}), Vulkan {}", choice.index, choice.name, choice.driver, choice.api_version);
        Ok(Arc::new(Gpu {
            device,
            push_descriptor,
            physical,
            queue,
            queue_family,
            properties: candidate.properties,
            timestamp_valid_bits,
            choice,
            storage_unsupported,
            output_layer,
            statistics,
            allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
            owns_allocator: true,
            debug_device,
            debug,
            messages,
            owns_device: true,
            instance,
            entry,
        }))
    }

    /// Wraps an application's device. Nothing is created but an allocator where the
    /// application gives none; a device that lacks what the renderer needs is refused
    /// (what it offers is checked; what was enabled cannot be, and is the caller's word).
    ///
    /// # Safety
    /// Every handle in `external` must be valid and stay valid (and the device not be
    /// destroyed) until the returned `Gpu` and everything made from it are dropped; the
    /// device must have been created as `ExternalDevice` documents; the queue must not be
    /// used by another thread while this library submits to it (only at creation and in
    /// readbacks, never in `record`).
    pub unsafe fn from_external(external: &ExternalDevice) -> Result<Arc<Gpu>> {
        let (instance, physical) = (external.instance, external.physical_device);
        let requirements = Requirements { output_layer: external.shader_output_layer, ..crate::ssao::device::requirements() };
        let candidate = inspect(instance, 0, physical, &requirements);
        let family = candidate.queue_family.filter(|&(f, _)| f == external.queue_family_index);
        let mut missing = candidate.missing.clone();
        if family.is_none() && candidate.queue_family.is_some() {
            missing.push(format!("queue family {} with graphics, compute and timestamps", external.queue_family_index));
        }
        if !missing.is_empty() {
            return Err(Error::DeviceUnsupported { name: candidate.name, missing: missing.join("; ") });
        }
        let timestamp_valid_bits = family.map_or(0, |(_, bits)| bits);
        let storage_unsupported = if external.shader_storage_image_extended_formats {
            storage_support(instance, physical, &requirements.storage_formats)
        } else {
            Some("the shaderStorageImageExtendedFormats feature (not enabled on this device)".into())
        };
        let device = external.device.clone();
        let allocator = match &external.allocator {
            Some(shared) => shared.clone(),
            None => Arc::new(Mutex::new(Allocator::new(&AllocatorCreateDesc {
                instance: instance.clone(),
                device: device.clone(),
                physical_device: physical,
                debug_settings: AllocatorDebugSettings::default(),
                buffer_device_address: false,
                allocation_sizes: Default::default(),
            })?)),
        };
        let choice = DeviceChoice {
            index: 0,
            name: candidate.name.clone(),
            device_type: format!("{:?}", candidate.properties.device_type),
            driver: candidate.driver.clone(),
            api_version: version_string(candidate.properties.api_version),
        };
        Ok(Arc::new(Gpu {
            push_descriptor: ash::khr::push_descriptor::Device::new(instance, &device),
            device,
            physical,
            queue: external.queue,
            queue_family: external.queue_family_index,
            properties: candidate.properties,
            timestamp_valid_bits,
            choice,
            storage_unsupported,
            output_layer: external.shader_output_layer && candidate.output_layer,
            statistics: None,
            allocator: ManuallyDrop::new(allocator),
            owns_allocator: external.allocator.is_none(),
            debug_device: None,
            debug: None,
            messages: Arc::new(MessageCounter::default()),
            owns_device: false,
            instance: instance.clone(),
            entry: external.entry.clone(),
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

    pub fn validating(&self) -> bool {
        self.debug.is_some()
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

    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the device is live; no other thread records or submits.
        unsafe { self.device.device_wait_idle() }.vk("vkDeviceWaitIdle")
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

    /// Whether the device offers the extension `name` (enabled or not).
    pub fn has_device_extension(&self, name: &CStr) -> bool {
        offers_extension(&self.instance, self.physical, name)
    }

    pub fn max_image_size(&self) -> u32 {
        let l = &self.properties.limits;
        l.max_image_dimension2_d.min(l.max_framebuffer_width).min(l.max_framebuffer_height)
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // SAFETY: this is the last owner: every object created from the device holds an
        // Arc<Gpu> and is gone, so nothing uses the device, allocator or instance after.
        // An application's device and instance are its own to destroy, later.
        unsafe {
            if self.owns_device {
                let _ = self.device.device_wait_idle();
            }
            // A shared allocator also holds the application's allocations.
            if self.owns_allocator {
                let report = self.allocator().generate_report();
                if !report.allocations.is_empty() {
                    for a in &report.allocations {
                        log::error!("leaked GPU allocation {:?} ({} bytes)", a.name, a.size);
                    }
                    self.messages.bump();
                }
            }
            ManuallyDrop::drop(&mut self.allocator);
            if !self.owns_device {
                return;
            }
            self.device.destroy_device(None);
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

/// The instance before the device exists: destroys what it holds if set-up fails.
struct PartialInstance {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: DebugMessenger,
}

type DebugMessenger = Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>;

impl PartialInstance {
    /// Hands the handles to the finished `Gpu`, which destroys them from then on.
    fn into_parts(self) -> (ash::Entry, ash::Instance, DebugMessenger) {
        let this = ManuallyDrop::new(self);
        // SAFETY: `this` is never dropped, so each field is moved out exactly once.
        unsafe { (std::ptr::read(&this.entry), std::ptr::read(&this.instance), std::ptr::read(&this.debug)) }
    }
}

impl Drop for PartialInstance {
    fn drop(&mut self) {
        // SAFETY: only reached on a failed set-up, when no device exists any more.
        unsafe {
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

fn messenger_create_info<'a>(user_data: *mut c_void) -> vk::DebugUtilsMessengerCreateInfoEXT<'a> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::INFO,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
        .user_data(user_data)
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes a valid callback struct for the duration of the call.
    let message = unsafe { data.as_ref() }
        .and_then(|d| (!d.p_message.is_null()).then(|| unsafe { CStr::from_ptr(d.p_message) }))
        .map(|m| m.to_string_lossy().into_owned())
        .unwrap_or_default();
    let counted = severity.intersects(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING);
    if counted {
        log::error!("[validation {kind:?} {severity:?}] {message}");
        // SAFETY: user_data is the Arc<MessageCounter> owned by the Gpu (or by the
        // instance set-up), which outlives the messenger.
        if let Some(counter) = unsafe { (user_data as *const MessageCounter).as_ref() } {
            counter.bump();
        }
    } else {
        log::debug!("[vulkan {kind:?}] {message}");
    }
    vk::FALSE
}

fn version_string(v: u32) -> String {
    format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
}

fn type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// The chosen device and its graphics queue family with that family's timestamp bits.
/// Whether `physical` offers the device extension `name` (enabled or not).
pub fn offers_extension(instance: &ash::Instance, physical: vk::PhysicalDevice, name: &CStr) -> bool {
    // SAFETY: plain enumeration on a live instance's physical device.
    let extensions = unsafe { instance.enumerate_device_extension_properties(physical) }.unwrap_or_default();
    extensions.iter().any(|e| e.extension_name_as_c_str().is_ok_and(|n| n == name))
}

fn choose_device(instance: &ash::Instance, options: &GpuOptions) -> Result<(Candidate, (u32, u32))> {
    // SAFETY: plain enumeration on a live instance.
    let physicals = unsafe { instance.enumerate_physical_devices() }.map_err(|_| Error::NoDevice)?;
    if physicals.is_empty() {
        return Err(Error::NoDevice);
    }
    let mut candidates: Vec<Candidate> =
        physicals.iter().enumerate().map(|(i, &p)| inspect(instance, i, p, &options.requirements)).collect();
    let chosen = match &options.device {
        Some(wanted) => {
            let by_index = wanted.parse::<usize>().ok().and_then(|i| candidates.iter().find(|c| c.index == i));
            let lower = wanted.to_lowercase();
            let by_name = || candidates.iter().find(|c| c.name.to_lowercase().contains(&lower));
            by_index.or_else(by_name).ok_or_else(|| Error::DeviceNotFound {
                wanted: wanted.clone(),
                available: candidates.iter().map(|c| format!("{}: {}", c.index, c.name)).collect::<Vec<_>>().join(", "),
            })?
        }
        None => candidates
            .iter()
            .filter(|c| c.missing.is_empty())
            .min_by_key(|c| (type_rank(c.properties.device_type), c.index))
            .unwrap_or(&candidates[0]),
    };
    if !chosen.missing.is_empty() {
        return Err(Error::DeviceUnsupported { name: chosen.name.clone(), missing: chosen.missing.join("; ") });
    }
    // Candidates are listed in enumeration order, so a candidate's index is its position.
    let chosen = candidates.swap_remove(chosen.index);
    match chosen.queue_family {
        Some(queue) => Ok((chosen, queue)),
        None => Err(Error::DeviceUnsupported { name: chosen.name.clone(), missing: "a graphics+compute queue with timestamps".into() }),
    }
}

/// Why `formats` cannot be storage images here: each needs optimal-tiling storage support,
/// and their GLSL format qualifiers need shaderStorageImageExtendedFormats.
fn storage_support(instance: &ash::Instance, physical: vk::PhysicalDevice, formats: &[vk::Format]) -> Option<String> {
    if formats.is_empty() {
        return None;
    }
    // SAFETY: queries on a physical device of this instance.
    let features = unsafe { instance.get_physical_device_features(physical) };
    if features.shader_storage_image_extended_formats == vk::FALSE {
        return Some("the shaderStorageImageExtendedFormats feature".into());
    }
    let missing: Vec<String> = formats
        .iter()
        .filter(|&&f| {
            // SAFETY: as above.
            let props = unsafe { instance.get_physical_device_format_properties(physical, f) };
            !props.optimal_tiling_features.contains(vk::FormatFeatureFlags::STORAGE_IMAGE)
        })
        .map(|f| format!("{f:?} storage images"))
        .collect();
    (!missing.is_empty()).then(|| missing.join(", "))
}

fn inspect(instance: &ash::Instance, index: usize, physical: vk::PhysicalDevice, requirements: &Requirements) -> Candidate {
    let mut driver_props = vk::PhysicalDeviceDriverProperties::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver_props);
    // SAFETY: physical comes from this instance; props2's chain points at live locals.
    unsafe { instance.get_physical_device_properties2(physical, &mut props2) };
    let properties = props2.properties;
    let name = properties.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let driver = format!(
        "{} {}",
        driver_props.driver_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        driver_props.driver_info_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
    )
    .trim()
    .to_string();

    let mut missing = Vec::new();
    if properties.api_version < vk::API_VERSION_1_3 {
        missing.push(format!("Vulkan 1.3 (it has {})", version_string(properties.api_version)));
    }
    // SAFETY: as above.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
    let graphics = families.iter().enumerate().find(|(_, f)| f.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE));
    let queue_family = match graphics {
        None => {
            missing.push("a graphics+compute queue".into());
            None
        }
        Some((i, f)) if f.timestamp_valid_bits == 0 => {
            missing.push(format!("timestamp queries on the graphics queue (family {i} has timestampValidBits = 0)"));
            None
        }
        Some((i, f)) => Some((i as u32, f.timestamp_valid_bits)),
    };
    if properties.limits.max_color_attachments < requirements.color_attachments {
        missing.push(format!("{} colour attachments (it has {})", requirements.color_attachments, properties.limits.max_color_attachments));
    }
    if properties.limits.timestamp_period <= 0.0 {
        missing.push("a timestamp period".into());
    }
    let mut f12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut f13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut features2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut f12).push_next(&mut f13);
    // SAFETY: as above.
    unsafe { instance.get_physical_device_features2(physical, &mut features2) };
    if f13.synchronization2 == vk::FALSE {
        missing.push("the synchronization2 feature".into());
    }
    if f13.dynamic_rendering == vk::FALSE {
        missing.push("the dynamicRendering feature".into());
    }
    if f13.maintenance4 == vk::FALSE {
        missing.push("the maintenance4 feature".into());
    }
    if f12.separate_depth_stencil_layouts == vk::FALSE {
        missing.push("the separateDepthStencilLayouts feature".into());
    }
    if !offers_extension(instance, physical, ash::khr::push_descriptor::NAME) {
        missing.push("the VK_KHR_push_descriptor extension".into());
    }
    for &(format, needed) in &requirements.formats {
        // SAFETY: as above.
        let props = unsafe { instance.get_physical_device_format_properties(physical, format) };
        if !props.optimal_tiling_features.contains(needed) {
            missing.push(format!("{format:?} with {needed:?}"));
        }
    }
    let output_layer = f12.shader_output_layer == vk::TRUE && f12.shader_output_viewport_index == vk::TRUE;
    Candidate { index, physical, properties, driver, name, queue_family, missing, output_layer }
}
