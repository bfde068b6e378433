//! What the driver compiled: each pipeline's statistics (registers, instruction counts, or
//! whatever the driver names) through VK_KHR_pipeline_executable_properties, captured at
//! pipeline creation when the `Gpu` was made with `GpuOptions::pipeline_stats` on a device
//! that offers it.

use std::ffi::CStr;
use std::sync::Mutex;

use ash::vk;

use crate::error::{Result, VkContext};

/// Whether `physical` offers the extension and its `pipelineExecutableInfo` feature.
pub fn offered(instance: &ash::Instance, physical: vk::PhysicalDevice) -> bool {
    if !super::device::offers_extension(instance, physical, ash::khr::pipeline_executable_properties::NAME) {
        return false;
    }
    let mut feature = vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut feature);
    // SAFETY: the chain is two live structs; the device offers the extension (above).
    unsafe { instance.get_physical_device_features2(physical, &mut features) };
    feature.pipeline_executable_info == vk::TRUE
}

/// One compiled shader stage of a pipeline and the driver's numbers for it.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Executable {
    pub name: String,
    pub description: String,
    pub subgroup_size: u32,
    /// (statistic, value) as the driver names and formats them.
    pub statistics: Vec<(String, String)>,
}

/// A pipeline's executables, under the name of the shader it was built from and the
/// specialisation constants it was built with.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PipelineStatistics {
    pub shader: String,
    /// (constant id, value), as the pipeline was specialised.
    #[cfg_attr(feature = "serde", serde(default))]
    pub constants: Vec<(u32, u32)>,
    pub executables: Vec<Executable>,
}

/// A live pipeline created to be captured: its shader, its specialisation constants.
type Captured = (String, Vec<(u32, u32)>, vk::Pipeline);

/// The loader and every live pipeline created to be captured.
pub struct Statistics {
    loader: ash::khr::pipeline_executable_properties::Device,
    live: Mutex<Vec<Captured>>,
}

fn text(chars: &[std::ffi::c_char]) -> String {
    // SAFETY: the driver writes NUL-terminated strings into these fixed arrays.
    let bytes: &[u8] = unsafe { std::slice::from_raw_parts(chars.as_ptr().cast(), chars.len()) };
    CStr::from_bytes_until_nul(bytes).map_or_else(|_| String::new(), |s| s.to_string_lossy().into_owned())
}

fn value(s: &vk::PipelineExecutableStatisticKHR) -> String {
    // SAFETY: `format` names the union member the driver wrote.
    unsafe {
        match s.format {
            vk::PipelineExecutableStatisticFormatKHR::BOOL32 => (s.value.b32 == vk::TRUE).to_string(),
            vk::PipelineExecutableStatisticFormatKHR::INT64 => s.value.i64.to_string(),
            vk::PipelineExecutableStatisticFormatKHR::UINT64 => s.value.u64.to_string(),
            vk::PipelineExecutableStatisticFormatKHR::FLOAT64 => format!("{:.3}", s.value.f64),
            other => format!("({other:?})"),
        }
    }
}

impl Statistics {
    pub fn new(instance: &ash::Instance, device: &ash::Device) -> Statistics {
        Statistics { loader: ash::khr::pipeline_executable_properties::Device::new(instance, device), live: Mutex::new(Vec::new()) }
    }

    fn live(&self) -> std::sync::MutexGuard<'_, Vec<Captured>> {
        self.live.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The creation flag that makes the driver keep a pipeline's statistics.
    pub const FLAGS: vk::PipelineCreateFlags = vk::PipelineCreateFlags::CAPTURE_STATISTICS_KHR;

    pub fn created(&self, shader: &str, constants: &[(u32, u32)], pipeline: vk::Pipeline) {
        self.live().push((shader.to_string(), constants.to_vec(), pipeline));
    }

    pub fn destroyed(&self, pipeline: vk::Pipeline) {
        self.live().retain(|(_, _, p)| *p != pipeline);
    }

    /// The statistics of every live pipeline, one entry per shader and specialisation (a
    /// program built again for another format reports once), sorted by them.
    pub fn collect(&self) -> Result<Vec<PipelineStatistics>> {
        let mut live = self.live().clone();
        live.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
        live.dedup_by(|a, b| (&a.0, &a.1) == (&b.0, &b.1));
        let mut out = Vec::new();
        for (shader, constants, pipeline) in live {
            let info = vk::PipelineInfoKHR::default().pipeline(pipeline);
            // SAFETY: the pipeline is live (registered until destroyed) and was created
            // with CAPTURE_STATISTICS on a device with the feature enabled.
            let executables =
                unsafe { self.loader.get_pipeline_executable_properties(&info) }.vk("vkGetPipelineExecutablePropertiesKHR")?;
            let mut list = Vec::new();
            for (index, e) in executables.iter().enumerate() {
                let info = vk::PipelineExecutableInfoKHR::default().pipeline(pipeline).executable_index(index as u32);
                // SAFETY: as above, for one of the executables just listed.
                let stats = unsafe { self.loader.get_pipeline_executable_statistics(&info) }.vk("vkGetPipelineExecutableStatisticsKHR")?;
                list.push(Executable {
                    name: text(&e.name),
                    description: text(&e.description),
                    subgroup_size: e.subgroup_size,
                    statistics: stats.iter().map(|s| (text(&s.name), value(s))).collect(),
                });
            }
            out.push(PipelineStatistics { shader, constants, executables: list });
        }
        Ok(out)
    }
}
