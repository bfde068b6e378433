//! Graphics pipelines for dynamic rendering: full-screen passes and the depth pre-pass.
//! Every pass binds its images through push descriptors, so no descriptor pool or set
//! outlives a frame and a resize needs no descriptor rewrite.

use std::sync::Arc;

use ash::vk;

use super::Gpu;
use crate::error::{Result, VkContext};

/// The push-constant range shared by every full-screen pass (see glsl/include/common.glsl).
pub const PASS_CONSTANTS_SIZE: u32 = 96;

pub struct Pipeline {
    gpu: Arc<Gpu>,
    pub raw: vk::Pipeline,
    pub layout: vk::PipelineLayout,
    set_layout: vk::DescriptorSetLayout,
    bind_point: vk::PipelineBindPoint,
    stages: vk::ShaderStageFlags,
}

/// How a full-screen pass is built.
pub struct FullscreenDesc<'a> {
    pub name: &'a str,
    pub fragment: &'a [u32],
    /// The descriptor type of each binding, 0..n.
    pub bindings: &'a [vk::DescriptorType],
    pub color_formats: &'a [vk::Format],
    /// Alpha-blend over what the attachment holds (text overlays) instead of replacing it.
    pub blend: bool,
}

/// One binding's resource, pushed at record time.
#[derive(Clone, Copy, Debug)]
pub enum Descriptor {
    /// A combined image sampler.
    Image(vk::ImageView, vk::Sampler, vk::ImageLayout),
    /// A whole storage buffer.
    Buffer(vk::Buffer),
    /// A storage image (layout GENERAL), written by a compute pass.
    StorageImage(vk::ImageView),
}

impl Pipeline {
    pub fn fullscreen(gpu: &Arc<Gpu>, desc: &FullscreenDesc) -> Result<Pipeline> {
        let stages = vk::ShaderStageFlags::FRAGMENT;
        let mut p = Pipeline::with_layout(gpu, desc.bindings, stages, PASS_CONSTANTS_SIZE, vk::PipelineBindPoint::GRAPHICS)?;
        let attachment = vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        let attachment = if desc.blend {
            attachment
                .blend_enable(true)
                .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
                .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .color_blend_op(vk::BlendOp::ADD)
                .src_alpha_blend_factor(vk::BlendFactor::ZERO)
                .dst_alpha_blend_factor(vk::BlendFactor::ONE)
                .alpha_blend_op(vk::BlendOp::ADD)
        } else {
            attachment
        };
        let blend = vec![attachment; desc.color_formats.len()];
        p.raw = p.build_graphics(&GraphicsDesc {
            name: desc.name,
            vertex: super::shaders::FULLSCREEN_VERT,
            fragment: Some(desc.fragment),
            vertex_stride: None,
            color_formats: desc.color_formats,
            blend: &blend,
            depth_format: None,
        })?;
        Ok(p)
    }

    /// A compute pipeline over `bindings`, with the full-screen passes' push constants.
    pub fn compute(gpu: &Arc<Gpu>, name: &str, code: &[u32], bindings: &[vk::DescriptorType]) -> Result<Pipeline> {
        let mut p =
            Pipeline::with_layout(gpu, bindings, vk::ShaderStageFlags::COMPUTE, PASS_CONSTANTS_SIZE, vk::PipelineBindPoint::COMPUTE)?;
        let module = ShaderModule::new(gpu, code)?;
        // The workgroup shape, as specialisation constants 0 and 1 of every .comp.
        let (wx, wy) = gpu.workgroup;
        let entries = [
            vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 },
            vk::SpecializationMapEntry { constant_id: 1, offset: 4, size: 4 },
        ];
        let data: Vec<u8> = [wx, wy].iter().flat_map(|v| v.to_ne_bytes()).collect();
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main")
            .specialization_info(&specialization);
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(p.layout);
        // SAFETY: the stage and layout are live for the call.
        let pipelines = unsafe { gpu.device.create_compute_pipelines(vk::PipelineCache::null(), &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateComputePipelines")?;
        p.raw = pipelines[0];
        gpu.name(p.raw, name);
        Ok(p)
    }

    /// The depth pre-pass: positions only, reversed-Z (greater passes), no fragment shader.
    pub fn scene_depth(gpu: &Arc<Gpu>) -> Result<Pipeline> {
        let mut p = Pipeline::with_layout(gpu, &[], vk::ShaderStageFlags::VERTEX, 64, vk::PipelineBindPoint::GRAPHICS)?;
        p.raw = p.build_graphics(&GraphicsDesc {
            name: "depth pre-pass",
            vertex: super::shaders::SCENE_VERT,
            fragment: None,
            vertex_stride: Some(12),
            color_formats: &[],
            blend: &[],
            depth_format: Some(vk::Format::D32_SFLOAT),
        })?;
        Ok(p)
    }

    fn with_layout(
        gpu: &Arc<Gpu>,
        types: &[vk::DescriptorType],
        stages: vk::ShaderStageFlags,
        push_size: u32,
        bind_point: vk::PipelineBindPoint,
    ) -> Result<Pipeline> {
        let bindings: Vec<_> = types
            .iter()
            .enumerate()
            .map(|(i, &ty)| {
                vk::DescriptorSetLayoutBinding::default().binding(i as u32).descriptor_type(ty).descriptor_count(1).stage_flags(stages)
            })
            .collect();
        let info =
            vk::DescriptorSetLayoutCreateInfo::default().flags(vk::DescriptorSetLayoutCreateFlags::PUSH_DESCRIPTOR_KHR).bindings(&bindings);
        // SAFETY: valid create infos on a live device; the partly built Pipeline's Drop
        // destroys whatever was created if a later step fails.
        let set_layout = unsafe { gpu.device.create_descriptor_set_layout(&info, None) }.vk("vkCreateDescriptorSetLayout")?;
        let mut p =
            Pipeline { gpu: gpu.clone(), raw: vk::Pipeline::null(), layout: vk::PipelineLayout::null(), set_layout, bind_point, stages };
        let ranges = [vk::PushConstantRange { stage_flags: stages, offset: 0, size: push_size }];
        let set_layouts = [set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts).push_constant_ranges(&ranges);
        // SAFETY: as above.
        p.layout = unsafe { gpu.device.create_pipeline_layout(&layout_info, None) }.vk("vkCreatePipelineLayout")?;
        Ok(p)
    }

    fn build_graphics(&self, d: &GraphicsDesc) -> Result<vk::Pipeline> {
        let device = &self.gpu.device;
        let vs = ShaderModule::new(&self.gpu, d.vertex)?;
        let fs = d.fragment.map(|code| ShaderModule::new(&self.gpu, code)).transpose()?;
        let mut stages =
            vec![vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(vs.raw).name(c"main")];
        if let Some(fs) = &fs {
            stages.push(vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::FRAGMENT).module(fs.raw).name(c"main"));
        }
        let vertex_bindings: Vec<_> = d
            .vertex_stride
            .map(|stride| vk::VertexInputBindingDescription { binding: 0, stride, input_rate: vk::VertexInputRate::VERTEX })
            .into_iter()
            .collect();
        let vertex_attributes: Vec<_> = d
            .vertex_stride
            .map(|_| vk::VertexInputAttributeDescription { location: 0, binding: 0, format: vk::Format::R32G32B32_SFLOAT, offset: 0 })
            .into_iter()
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&vertex_bindings)
            .vertex_attribute_descriptions(&vertex_attributes);
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        // AO needs every visible surface whatever its winding, as the original sample did.
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(d.depth_format.is_some())
            .depth_write_enable(d.depth_format.is_some())
            .depth_compare_op(vk::CompareOp::GREATER);
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(d.blend);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(d.color_formats)
            .depth_attachment_format(d.depth_format.unwrap_or(vk::Format::UNDEFINED));
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(self.layout)
            .push_next(&mut rendering);
        // SAFETY: every state struct points at locals alive for the call.
        let pipelines = unsafe { device.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateGraphicsPipelines")?;
        self.gpu.name(pipelines[0], d.name);
        Ok(pipelines[0])
    }

    pub fn dispatch(&self, cmd: vk::CommandBuffer, groups: (u32, u32, u32)) {
        // SAFETY: cmd is recording with this compute pipeline bound and its descriptors pushed.
        unsafe { self.gpu.device.cmd_dispatch(cmd, groups.0, groups.1, groups.2) };
    }

    pub fn bind(&self, cmd: vk::CommandBuffer) {
        // SAFETY: cmd is recording and the pipeline is live.
        unsafe { self.gpu.device.cmd_bind_pipeline(cmd, self.bind_point, self.raw) };
    }

    /// Binds `descriptors` at bindings 0..n through a push descriptor.
    pub fn push_descriptors(&self, cmd: vk::CommandBuffer, descriptors: &[Descriptor]) {
        if descriptors.is_empty() {
            return;
        }
        let images: Vec<[vk::DescriptorImageInfo; 1]> = descriptors
            .iter()
            .map(|d| match *d {
                Descriptor::Image(view, sampler, layout) => [vk::DescriptorImageInfo { sampler, image_view: view, image_layout: layout }],
                Descriptor::StorageImage(view) => {
                    [vk::DescriptorImageInfo { sampler: vk::Sampler::null(), image_view: view, image_layout: vk::ImageLayout::GENERAL }]
                }
                Descriptor::Buffer(_) => [vk::DescriptorImageInfo::default()],
            })
            .collect();
        let buffers: Vec<[vk::DescriptorBufferInfo; 1]> = descriptors
            .iter()
            .map(|d| match *d {
                Descriptor::Buffer(buffer) => [vk::DescriptorBufferInfo { buffer, offset: 0, range: vk::WHOLE_SIZE }],
                Descriptor::Image(..) | Descriptor::StorageImage(_) => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let writes: Vec<_> = descriptors
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let write = vk::WriteDescriptorSet::default().dst_binding(i as u32);
                match d {
                    Descriptor::Image(..) => write.descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER).image_info(&images[i]),
                    Descriptor::StorageImage(_) => write.descriptor_type(vk::DescriptorType::STORAGE_IMAGE).image_info(&images[i]),
                    Descriptor::Buffer(_) => write.descriptor_type(vk::DescriptorType::STORAGE_BUFFER).buffer_info(&buffers[i]),
                }
            })
            .collect();
        // SAFETY: cmd is recording; the layout was created with the push-descriptor flag
        // and these bindings; the resources stay alive until the frame completes.
        unsafe { self.gpu.push_descriptor.cmd_push_descriptor_set(cmd, self.bind_point, self.layout, 0, &writes) };
    }

    pub fn push_constants(&self, cmd: vk::CommandBuffer, bytes: &[u8]) {
        // SAFETY: cmd is recording; the range was declared with this size and stages.
        unsafe { self.gpu.device.cmd_push_constants(cmd, self.layout, self.stages, 0, bytes) };
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: no pending work uses the pipeline (owners drop after waiting).
        unsafe {
            self.gpu.device.destroy_pipeline(self.raw, None);
            self.gpu.device.destroy_pipeline_layout(self.layout, None);
            self.gpu.device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

struct GraphicsDesc<'a> {
    name: &'a str,
    vertex: &'a [u32],
    fragment: Option<&'a [u32]>,
    vertex_stride: Option<u32>,
    color_formats: &'a [vk::Format],
    blend: &'a [vk::PipelineColorBlendAttachmentState],
    depth_format: Option<vk::Format>,
}

/// A shader module that lives only while its pipeline is being created.
struct ShaderModule {
    gpu: Arc<Gpu>,
    raw: vk::ShaderModule,
}

impl ShaderModule {
    fn new(gpu: &Arc<Gpu>, code: &[u32]) -> Result<ShaderModule> {
        let info = vk::ShaderModuleCreateInfo::default().code(code);
        // SAFETY: code is SPIR-V produced by shaderc at build time.
        let raw = unsafe { gpu.device.create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
        Ok(ShaderModule { gpu: gpu.clone(), raw })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        // SAFETY: pipelines keep no reference to their modules after creation.
        unsafe { self.gpu.device.destroy_shader_module(self.raw, None) };
    }
}
