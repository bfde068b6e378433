//! Which physical device: what each one offers against what the application needs
//! (`Requirements`), and the choice `--device` (or the preference for a discrete GPU) makes
//! among them. Nothing here creates anything.

use std::ffi::CStr;

use ash::vk;

#[cfg(feature = "app")]
use crate::error::{Error, Result};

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
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DeviceChoice {
    pub index: usize,
    pub name: String,
    pub device_type: String,
    pub driver: String,
    pub api_version: String,
}

/// Device extensions an application's device must enable.
pub const REQUIRED_DEVICE_EXTENSIONS: [&CStr; 1] = [ash::khr::push_descriptor::NAME];

/// What an application's device was created with, as far as this crate needs to know:
/// Vulkan cannot be asked which extensions and features a device enabled, so the
/// application says ([`EnabledFeatures::of`] reads it from the create info it used). What
/// the crate calls is then checked against it, and against the function pointers the
/// device hands out, before anything is made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EnabledFeatures {
    /// `VK_KHR_push_descriptor` is among the enabled extensions.
    pub push_descriptor: bool,
    /// Vulkan 1.3's `synchronization2`.
    pub synchronization2: bool,
    /// Vulkan 1.3's `dynamicRendering`.
    pub dynamic_rendering: bool,
    /// Vulkan 1.3's `maintenance4`.
    pub maintenance4: bool,
    /// Vulkan 1.2's `separateDepthStencilLayouts`.
    pub separate_depth_stencil_layouts: bool,
    /// `shaderStorageImageExtendedFormats`: the compute backends write R16F and RG16F
    /// storage images (without it, the raster backends alone run).
    pub shader_storage_image_extended_formats: bool,
    /// Vulkan 1.2's `shaderOutputLayer` and `shaderOutputViewportIndex`: the raster-layered
    /// backend (without them, the others run).
    pub shader_output_layer: bool,
}

impl EnabledFeatures {
    /// Everything the crate can use: what [`REQUIRED_DEVICE_EXTENSIONS`] and
    /// [`required_features`] enable, with the two optional features.
    pub const ALL: EnabledFeatures = EnabledFeatures {
        push_descriptor: true,
        synchronization2: true,
        dynamic_rendering: true,
        maintenance4: true,
        separate_depth_stencil_layouts: true,
        shader_storage_image_extended_formats: true,
        shader_output_layer: true,
    };

    /// What a device created with `info` enabled: its extension names, `pEnabledFeatures`
    /// and the feature structures of its `pNext` chain (Vulkan 1.2 and 1.3 features,
    /// `VkPhysicalDeviceFeatures2`, and the single-feature structures these replaced).
    ///
    /// # Safety
    /// Every pointer in `info` must be valid, as `vkCreateDevice` requires of it: the
    /// extension names (`enabled_extension_count` NUL-terminated strings), the `pNext`
    /// chain (well-formed structures, each with its true `sType`) and `pEnabledFeatures`.
    pub unsafe fn of(info: &vk::DeviceCreateInfo) -> EnabledFeatures {
        let mut e = EnabledFeatures::default();
        let on = |b: vk::Bool32| b == vk::TRUE;
        if !info.pp_enabled_extension_names.is_null() {
            for i in 0..info.enabled_extension_count as usize {
                // SAFETY: the caller's contract: `enabled_extension_count` valid C strings.
                let name = unsafe { CStr::from_ptr(*info.pp_enabled_extension_names.add(i)) };
                e.push_descriptor |= name == ash::khr::push_descriptor::NAME;
            }
        }
        // SAFETY: the caller's contract: a valid features structure, or null.
        if let Some(f) = unsafe { info.p_enabled_features.as_ref() } {
            e.shader_storage_image_extended_formats |= on(f.shader_storage_image_extended_formats);
        }
        let mut next = info.p_next.cast::<vk::BaseInStructure>();
        // SAFETY: the caller's contract: a well-formed chain, each link null or a live
        // structure that begins with `s_type` and `p_next` (each cast below: the one its
        // `s_type` names).
        while let Some(base) = unsafe { next.as_ref() } {
            match base.s_type {
                vk::StructureType::PHYSICAL_DEVICE_VULKAN_1_2_FEATURES => {
                    // SAFETY: see above.
                    let f = unsafe { &*next.cast::<vk::PhysicalDeviceVulkan12Features>() };
                    e.separate_depth_stencil_layouts |= on(f.separate_depth_stencil_layouts);
                    e.shader_output_layer |= on(f.shader_output_layer) && on(f.shader_output_viewport_index);
                }
                vk::StructureType::PHYSICAL_DEVICE_VULKAN_1_3_FEATURES => {
                    // SAFETY: see above.
                    let f = unsafe { &*next.cast::<vk::PhysicalDeviceVulkan13Features>() };
                    e.synchronization2 |= on(f.synchronization2);
                    e.dynamic_rendering |= on(f.dynamic_rendering);
                    e.maintenance4 |= on(f.maintenance4);
                }
                vk::StructureType::PHYSICAL_DEVICE_FEATURES_2 => {
                    // SAFETY: see above.
                    let f = unsafe { &*next.cast::<vk::PhysicalDeviceFeatures2>() };
                    e.shader_storage_image_extended_formats |= on(f.features.shader_storage_image_extended_formats);
                }
                vk::StructureType::PHYSICAL_DEVICE_SYNCHRONIZATION_2_FEATURES => {
                    // SAFETY: see above.
                    e.synchronization2 |= on(unsafe { &*next.cast::<vk::PhysicalDeviceSynchronization2Features>() }.synchronization2);
                }
                vk::StructureType::PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES => {
                    // SAFETY: see above.
                    e.dynamic_rendering |= on(unsafe { &*next.cast::<vk::PhysicalDeviceDynamicRenderingFeatures>() }.dynamic_rendering);
                }
                vk::StructureType::PHYSICAL_DEVICE_MAINTENANCE_4_FEATURES => {
                    // SAFETY: see above.
                    e.maintenance4 |= on(unsafe { &*next.cast::<vk::PhysicalDeviceMaintenance4Features>() }.maintenance4);
                }
                vk::StructureType::PHYSICAL_DEVICE_SEPARATE_DEPTH_STENCIL_LAYOUTS_FEATURES => {
                    // SAFETY: see above.
                    let f = unsafe { &*next.cast::<vk::PhysicalDeviceSeparateDepthStencilLayoutsFeatures>() };
                    e.separate_depth_stencil_layouts |= on(f.separate_depth_stencil_layouts);
                }
                _ => {}
            }
            next = base.p_next;
        }
        e
    }

    /// The required ones that are off, by their Vulkan names.
    pub fn missing(&self) -> Vec<&'static str> {
        [
            (self.push_descriptor, "the VK_KHR_push_descriptor extension"),
            (self.synchronization2, "the synchronization2 feature"),
            (self.dynamic_rendering, "the dynamicRendering feature"),
            (self.maintenance4, "the maintenance4 feature"),
            (self.separate_depth_stencil_layouts, "the separateDepthStencilLayouts feature"),
        ]
        .into_iter()
        .filter(|(on, _)| !on)
        .map(|(_, name)| name)
        .collect()
    }
}

/// The Vulkan 1.2 and 1.3 features an application's device must enable (chain both into
/// its `VkDeviceCreateInfo`).
pub fn required_features() -> (vk::PhysicalDeviceVulkan12Features<'static>, vk::PhysicalDeviceVulkan13Features<'static>) {
    (
        vk::PhysicalDeviceVulkan12Features::default().separate_depth_stencil_layouts(true),
        vk::PhysicalDeviceVulkan13Features::default().synchronization2(true).dynamic_rendering(true).maintenance4(true),
    )
}

/// One physical device and how it measures up.
pub struct Candidate {
    pub index: usize,
    pub physical: vk::PhysicalDevice,
    pub properties: vk::PhysicalDeviceProperties,
    pub driver: String,
    pub name: String,
    /// Its graphics+compute queue family and that family's timestamp bits.
    pub queue_family: Option<(u32, u32)>,
    /// What it lacks of the requirements; empty if nothing.
    pub missing: Vec<String>,
    /// shaderOutputLayer and shaderOutputViewportIndex.
    pub output_layer: bool,
}

impl Candidate {
    /// What a report says of it.
    pub fn choice(&self) -> DeviceChoice {
        DeviceChoice {
            index: self.index,
            name: self.name.clone(),
            device_type: format!("{:?}", self.properties.device_type),
            driver: self.driver.clone(),
            api_version: version_string(self.properties.api_version),
        }
    }
}

pub fn version_string(v: u32) -> String {
    format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
}

#[cfg(feature = "app")]
fn type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// Whether `physical` offers the device extension `name` (enabled or not).
pub fn offers_extension(instance: &ash::Instance, physical: vk::PhysicalDevice, name: &CStr) -> bool {
    // SAFETY: plain enumeration on a live instance's physical device.
    let extensions = unsafe { instance.enumerate_device_extension_properties(physical) }.unwrap_or_default();
    extensions.iter().any(|e| e.extension_name_as_c_str().is_ok_and(|n| n == name))
}

/// The device `wanted` names (an index or part of a name), or else the best that has
/// everything `requirements` asks: a discrete GPU before an integrated one, before a CPU.
/// It comes with its graphics queue family and that family's timestamp bits.
#[cfg(feature = "app")]
pub fn choose(instance: &ash::Instance, wanted: Option<&str>, requirements: &Requirements) -> Result<(Candidate, (u32, u32))> {
    // SAFETY: plain enumeration on a live instance.
    let physicals = unsafe { instance.enumerate_physical_devices() }.map_err(|_| Error::NoDevice)?;
    if physicals.is_empty() {
        return Err(Error::NoDevice);
    }
    let mut candidates: Vec<Candidate> = physicals.iter().enumerate().map(|(i, &p)| inspect(instance, i, p, requirements)).collect();
    let chosen = match wanted {
        Some(wanted) => {
            let by_index = wanted.parse::<usize>().ok().and_then(|i| candidates.iter().find(|c| c.index == i));
            let lower = wanted.to_lowercase();
            let by_name = || candidates.iter().find(|c| c.name.to_lowercase().contains(&lower));
            by_index.or_else(by_name).ok_or_else(|| Error::DeviceNotFound {
                wanted: wanted.to_string(),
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
        return Err(Error::DeviceUnsupported { name: chosen.name.clone(), missing: chosen.missing.clone() });
    }
    // Candidates are listed in enumeration order, so a candidate's index is its position.
    let chosen = candidates.swap_remove(chosen.index);
    match chosen.queue_family {
        Some(queue) => Ok((chosen, queue)),
        None => Err(Error::unsupported(&chosen.name, ["a graphics+compute queue with timestamps"])),
    }
}

/// Why `formats` cannot be storage images here: each needs optimal-tiling storage support,
/// and their GLSL format qualifiers need shaderStorageImageExtendedFormats.
pub fn storage_support(instance: &ash::Instance, physical: vk::PhysicalDevice, formats: &[vk::Format]) -> Option<String> {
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

/// What `physical` offers, and what it lacks of `requirements`.
pub fn inspect(instance: &ash::Instance, index: usize, physical: vk::PhysicalDevice, requirements: &Requirements) -> Candidate {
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
    for (offered, feature) in [
        (f13.synchronization2, "synchronization2"),
        (f13.dynamic_rendering, "dynamicRendering"),
        (f13.maintenance4, "maintenance4"),
        (f12.separate_depth_stencil_layouts, "separateDepthStencilLayouts"),
    ] {
        if offered == vk::FALSE {
            missing.push(format!("the {feature} feature"));
        }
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
