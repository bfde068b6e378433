//! Pipelines built from reflected shaders (`vk::shader::Shader`): full-screen graphics
//! pipelines and the scene's depth pre-pass (both dynamic rendering), and compute
//! pipelines. The descriptor set layout is the shader's reflected bindings, so no binding
//! count or type is written by hand; every binding is pushed at record time (push
//! descriptors), so no descriptor pool or set outlives a frame and a resize needs no
//! descriptor rewrite. Sampled bindings use an immutable sampler given at creation.

use std::sync::Arc;

use ash::vk;

use super::commands::Recording;
use super::live::Live;
use super::memory::Sampler;
use super::shader::{BindingInfo, BindingKind, Shader, ShaderStage};
use super::Gpu;
use crate::error::{Error, Result, VkContext};

/// Bindings (by their GLSL name) that take a sampler of their own instead of the pipeline's.
pub type SamplerOverrides<'a> = &'a [(&'static str, &'a Arc<Sampler>)];

/// Specialisation constants: (constant id, value), every value 32 bits.
pub type Constants<'a> = &'a [(u32, u32)];

/// Specialisation constant ids of every compute shader's workgroup size (`local_size_x_id`,
/// `local_size_y_id`).
pub const WORKGROUP_CONSTANT_IDS: [u32; 2] = [0, 1];

pub struct Pipeline {
    _live: Live,
    gpu: Arc<Gpu>,
    pub raw: vk::Pipeline,
    pub layout: vk::PipelineLayout,
    set_layout: vk::DescriptorSetLayout,
    bind_point: vk::PipelineBindPoint,
    stages: vk::ShaderStageFlags,
    push_constant_bytes: u32,
    /// The shader whose bindings the layout holds (the fragment shader of a graphics pipeline).
    pub shader: &'static Shader,
    /// Kept alive as long as the layout that names them.
    _samplers: Vec<Arc<Sampler>>,
}

/// How a full-screen pass is built.
pub struct FullscreenDesc<'a> {
    /// The vertex shader of one full-screen triangle (or, `layered`, of one per layer).
    pub vertex: &'static Shader,
    pub fragment: &'static Shader,
    pub color_formats: &'a [vk::Format],
    pub samples: vk::SampleCountFlags,
    pub constants: Constants<'a>,
    /// The immutable sampler of every sampled binding (None: the shader samples nothing).
    pub sampler: Option<&'a Arc<Sampler>>,
    /// One triangle per layer of a layered attachment, instance i into layer i (its vertex
    /// shader writes `gl_Layer`; needs shaderOutputLayer), instead of one triangle.
    pub layered: bool,
}

/// How a scene pass is built.
pub struct SceneDesc<'a> {
    pub vertex: &'static Shader,
    pub fragment: Option<&'static Shader>,
    /// The `vec3`s of a vertex its shader reads, each at the location of its place in the
    /// vertex (a shader reads no attribute it is not given, and is given none it does not
    /// read).
    pub vertex_attributes: &'a [u32],
    /// `vec3`s from one vertex to the next (past every attribute read): a pass may read
    /// some attributes of a longer vertex.
    pub stride_vec3s: u32,
    pub depth_format: vk::Format,
    /// Which fragments pass: GREATER for reversed Z, LESS for standard.
    pub depth_compare: vk::CompareOp,
    /// Whether passing fragments write their depth (not when a pass draws over the depth
    /// another one made).
    pub depth_write: bool,
    /// A constant and a slope-scaled depth bias (Vulkan's units), added to every fragment's
    /// depth; None: no bias.
    pub depth_bias: Option<(f32, f32)>,
    /// The faces not drawn (glTF's counter-clockwise winding is the front): NONE for every
    /// pass that needs each visible surface whatever its winding, FRONT for the far side's.
    /// A scene pass may set it per draw (`Batch::culls`): it is dynamic state.
    pub cull: vk::CullModeFlags,
    /// The immutable sampler of every sampled binding of the fragment shader.
    pub sampler: Option<&'a Arc<Sampler>>,
    /// Bindings (by name) that take another sampler: a depth image read with texelFetch
    /// needs a nearest one, since its format cannot be filtered.
    pub sampler_overrides: SamplerOverrides<'a>,
    pub color_formats: &'a [vk::Format],
    pub samples: vk::SampleCountFlags,
}

/// How a compute pass is built.
pub struct ComputeDesc<'a> {
    pub shader: &'static Shader,
    pub workgroup: (u32, u32),
    pub constants: Constants<'a>,
    pub sampler: Option<&'a Arc<Sampler>>,
}

/// One binding's resource, pushed at record time.
#[derive(Clone, Copy, Debug)]
pub enum Descriptor {
    /// A combined image sampler (its sampler is the layout's immutable one).
    Image(vk::ImageView, vk::ImageLayout),
    /// A whole storage buffer.
    Buffer(vk::Buffer),
    /// A whole uniform buffer.
    Uniform(vk::Buffer),
    /// A storage image (layout GENERAL), written by a compute pass.
    StorageImage(vk::ImageView),
}

impl Pipeline {
    pub fn fullscreen(gpu: &Arc<Gpu>, desc: &FullscreenDesc) -> Result<Pipeline> {
        let shader = desc.fragment;
        if shader.stage != ShaderStage::Fragment {
            return Err(internal(shader, "is not a fragment shader"));
        }
        if shader.color_outputs as usize != desc.color_formats.len() {
            return Err(internal(shader, &format!("writes {} colour outputs, not {}", shader.color_outputs, desc.color_formats.len())));
        }
        let mut p = Pipeline::with_layout(gpu, shader, vk::ShaderStageFlags::FRAGMENT, vk::PipelineBindPoint::GRAPHICS, desc.sampler)?;
        let attachment = vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        let blend = vec![attachment; desc.color_formats.len()];
        p.raw = p.build_graphics(&GraphicsDesc {
            vertex: desc.vertex,
            fragment: Some(shader),
            vertex_attributes: &[],
            stride_vec3s: 0,
            depth_bias: None,
            cull: None,
            color_formats: desc.color_formats,
            blend: &blend,
            depth_format: None,
            samples: desc.samples,
            constants: desc.constants,
        })?;
        Ok(p)
    }

    pub fn compute(gpu: &Arc<Gpu>, desc: &ComputeDesc) -> Result<Pipeline> {
        let shader = desc.shader;
        if shader.stage != ShaderStage::Compute {
            return Err(internal(shader, "is not a compute shader"));
        }
        let mut p = Pipeline::with_layout(gpu, shader, vk::ShaderStageFlags::COMPUTE, vk::PipelineBindPoint::COMPUTE, desc.sampler)?;
        let module = ShaderModule::new(gpu, shader.code)?;
        let (wx, wy) = desc.workgroup;
        let constants: Vec<(u32, u32)> =
            [(WORKGROUP_CONSTANT_IDS[0], wx), (WORKGROUP_CONSTANT_IDS[1], wy)].into_iter().chain(desc.constants.iter().copied()).collect();
        let (entries, data) = specialization(&constants);
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main")
            .specialization_info(&specialization);
        let info = vk::ComputePipelineCreateInfo::default().flags(capture_flags(gpu)).stage(stage).layout(p.layout);
        // SAFETY: the stage and layout are live for the call.
        let pipelines = unsafe { gpu.device.create_compute_pipelines(vk::PipelineCache::null(), &[info], None) }
            .map_err(|(_, e)| e)
            .vk("vkCreateComputePipelines")?;
        p.raw = pipelines[0];
        gpu.name(p.raw, shader.name);
        if let Some(s) = &gpu.statistics {
            s.created(shader.name, &constants, p.raw);
        }
        Ok(p)
    }

    /// A scene's depth pre-pass: interleaved `vec3` attributes (positions first), a vertex
    /// shader of push constants alone, the depth test its description names; a fragment shader where
    /// it also writes colour targets (G-buffer normals).
    /// A fragment shader that binds resources or takes push constants gets the layout, for
    /// both stages (its push constants then the vertex shader's too).
    pub fn scene(gpu: &Arc<Gpu>, desc: &SceneDesc) -> Result<Pipeline> {
        let vertex = desc.vertex;
        let mut p = match desc.fragment.filter(|f| !f.bindings.is_empty() || f.push_constant_bytes > 0) {
            Some(fragment) => {
                if vertex.push_constant_bytes > fragment.push_constant_bytes || !vertex.bindings.is_empty() {
                    return Err(internal(vertex, "needs push constants or bindings its fragment shader does not declare"));
                }
                let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
                Pipeline::with_samplers(gpu, fragment, stages, vk::PipelineBindPoint::GRAPHICS, (desc.sampler, desc.sampler_overrides))?
            }
            None => Pipeline::with_layout(gpu, vertex, vk::ShaderStageFlags::VERTEX, vk::PipelineBindPoint::GRAPHICS, None)?,
        };
        if desc.vertex_attributes.iter().any(|&a| a >= desc.stride_vec3s) {
            return Err(internal(vertex, "has a vertex stride shorter than its attributes"));
        }
        let outputs = desc.fragment.map_or(0, |f| f.color_outputs as usize);
        if outputs != desc.color_formats.len() {
            return Err(internal(vertex, &format!("is paired with {outputs} colour outputs, not {}", desc.color_formats.len())));
        }
        let blend = vec![vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA); outputs];
        p.raw = p.build_graphics(&GraphicsDesc {
            vertex,
            fragment: desc.fragment,
            vertex_attributes: desc.vertex_attributes,
            stride_vec3s: desc.stride_vec3s,
            color_formats: desc.color_formats,
            blend: &blend,
            depth_format: Some((desc.depth_format, desc.depth_compare, desc.depth_write)),
            depth_bias: desc.depth_bias,
            cull: Some(desc.cull),
            samples: desc.samples,
            constants: &[],
        })?;
        Ok(p)
    }

    fn with_layout(
        gpu: &Arc<Gpu>,
        shader: &'static Shader,
        stages: vk::ShaderStageFlags,
        bind_point: vk::PipelineBindPoint,
        sampler: Option<&Arc<Sampler>>,
    ) -> Result<Pipeline> {
        Self::with_samplers(gpu, shader, stages, bind_point, (sampler, &[]))
    }

    fn with_samplers(
        gpu: &Arc<Gpu>,
        shader: &'static Shader,
        stages: vk::ShaderStageFlags,
        bind_point: vk::PipelineBindPoint,
        (sampler, overrides): (Option<&Arc<Sampler>>, SamplerOverrides),
    ) -> Result<Pipeline> {
        let samples_something = shader.bindings.iter().any(|b| matches!(b.kind, BindingKind::Sampled { .. }));
        if let Some((name, _)) = overrides.iter().find(|(name, _)| !shader.bindings.iter().any(|b| b.name == *name)) {
            return Err(internal(shader, &format!("has no binding {name} to give a sampler of its own")));
        }
        let immutable: Vec<[vk::Sampler; 1]> = shader
            .bindings
            .iter()
            .map(|b| {
                let own = overrides.iter().find(|(name, _)| *name == b.name).map(|(_, s)| *s);
                match (matches!(b.kind, BindingKind::Sampled { .. }), own.or(sampler)) {
                    (true, Some(s)) => Ok([s.raw]),
                    (true, None) => Err(internal(shader, "samples images but was given no sampler")),
                    (false, _) => Ok([vk::Sampler::null()]),
                }
            })
            .collect::<Result<_>>()?;
        let bindings: Vec<_> = shader
            .bindings
            .iter()
            .zip(&immutable)
            .enumerate()
            .map(|(i, (b, immutable))| {
                let binding = vk::DescriptorSetLayoutBinding::default()
                    .binding(i as u32)
                    .descriptor_type(b.kind.descriptor_type())
                    .descriptor_count(1)
                    .stage_flags(stages);
                if matches!(b.kind, BindingKind::Sampled { .. }) {
                    binding.immutable_samplers(immutable)
                } else {
                    binding
                }
            })
            .collect();
        let info =
            vk::DescriptorSetLayoutCreateInfo::default().flags(vk::DescriptorSetLayoutCreateFlags::PUSH_DESCRIPTOR_KHR).bindings(&bindings);
        // SAFETY: valid create infos on a live device; the partly built Pipeline's Drop
        // destroys whatever was created if a later step fails.
        let set_layout = unsafe { gpu.device.create_descriptor_set_layout(&info, None) }.vk("vkCreateDescriptorSetLayout")?;
        let mut p = Pipeline {
            _live: Live::new(),
            gpu: gpu.clone(),
            raw: vk::Pipeline::null(),
            layout: vk::PipelineLayout::null(),
            set_layout,
            bind_point,
            stages,
            push_constant_bytes: shader.push_constant_bytes,
            shader,
            _samplers: sampler.filter(|_| samples_something).into_iter().chain(overrides.iter().map(|(_, s)| *s)).cloned().collect(),
        };
        let ranges = [vk::PushConstantRange { stage_flags: stages, offset: 0, size: shader.push_constant_bytes }];
        let ranges = if shader.push_constant_bytes > 0 { &ranges[..] } else { &[] };
        let set_layouts = [set_layout];
        let layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts).push_constant_ranges(ranges);
        // SAFETY: as above.
        p.layout = unsafe { gpu.device.create_pipeline_layout(&layout_info, None) }.vk("vkCreatePipelineLayout")?;
        Ok(p)
    }

    fn build_graphics(&self, d: &GraphicsDesc) -> Result<vk::Pipeline> {
        let device = &self.gpu.device;
        let vs = ShaderModule::new(&self.gpu, d.vertex.code)?;
        let fs = d.fragment.map(|shader| ShaderModule::new(&self.gpu, shader.code)).transpose()?;
        let (entries, data) = specialization(d.constants);
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let mut stages =
            vec![vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(vs.raw).name(c"main")];
        if let Some(fs) = &fs {
            stages.push(
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(vk::ShaderStageFlags::FRAGMENT)
                    .module(fs.raw)
                    .name(c"main")
                    .specialization_info(&specialization),
            );
        }
        const VEC3: u32 = 12;
        let vertex_bindings: Vec<_> = (!d.vertex_attributes.is_empty())
            .then_some(vk::VertexInputBindingDescription {
                binding: 0,
                stride: VEC3 * d.stride_vec3s,
                input_rate: vk::VertexInputRate::VERTEX,
            })
            .into_iter()
            .collect();
        let vertex_attributes: Vec<_> = d
            .vertex_attributes
            .iter()
            .map(|&i| vk::VertexInputAttributeDescription {
                location: i,
                binding: 0,
                format: vk::Format::R32G32B32_SFLOAT,
                offset: VEC3 * i,
            })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&vertex_bindings)
            .vertex_attribute_descriptions(&vertex_attributes);
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let (bias_constant, bias_slope) = d.depth_bias.unwrap_or_default();
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(d.cull.unwrap_or(vk::CullModeFlags::NONE))
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .depth_bias_enable(d.depth_bias.is_some())
            .depth_bias_constant_factor(bias_constant)
            .depth_bias_slope_factor(bias_slope)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(d.samples);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(d.depth_format.is_some())
            .depth_write_enable(d.depth_format.is_some_and(|(_, _, write)| write))
            .depth_compare_op(d.depth_format.map_or(vk::CompareOp::ALWAYS, |(_, op, _)| op));
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(d.blend);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR, vk::DynamicState::CULL_MODE];
        let dynamic_count = if d.cull.is_some() { 3 } else { 2 };
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states[..dynamic_count]);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(d.color_formats)
            .depth_attachment_format(d.depth_format.map_or(vk::Format::UNDEFINED, |(f, _, _)| f));
        let info = vk::GraphicsPipelineCreateInfo::default()
            .flags(capture_flags(&self.gpu))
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
        let name = d.fragment.unwrap_or(d.vertex).name;
        self.gpu.name(pipelines[0], name);
        if let Some(s) = &self.gpu.statistics {
            s.created(name, d.constants, pipelines[0]);
        }
        Ok(pipelines[0])
    }

    pub fn dispatch(&self, cmd: Recording<'_>, groups: (u32, u32, u32)) {
        // SAFETY: cmd is recording with this compute pipeline bound and its descriptors pushed.
        unsafe { self.gpu.device.cmd_dispatch(cmd.raw(), groups.0, groups.1, groups.2) };
    }

    pub fn bind(&self, cmd: Recording<'_>) {
        // SAFETY: cmd is recording and the pipeline is live.
        unsafe { self.gpu.device.cmd_bind_pipeline(cmd.raw(), self.bind_point, self.raw) };
    }

    /// The reflected bindings that `push_descriptors` fills, in order.
    pub fn bindings(&self) -> &'static [BindingInfo] {
        self.shader.bindings
    }

    /// Binds `descriptors` at bindings 0..n through a push descriptor.
    pub fn push_descriptors(&self, cmd: Recording<'_>, descriptors: &[Descriptor]) {
        if descriptors.is_empty() {
            return;
        }
        let images: Vec<[vk::DescriptorImageInfo; 1]> = descriptors
            .iter()
            .map(|d| match *d {
                Descriptor::Image(view, layout) => {
                    [vk::DescriptorImageInfo { sampler: vk::Sampler::null(), image_view: view, image_layout: layout }]
                }
                Descriptor::StorageImage(view) => {
                    [vk::DescriptorImageInfo { sampler: vk::Sampler::null(), image_view: view, image_layout: vk::ImageLayout::GENERAL }]
                }
                Descriptor::Buffer(_) | Descriptor::Uniform(_) => [vk::DescriptorImageInfo::default()],
            })
            .collect();
        let buffers: Vec<[vk::DescriptorBufferInfo; 1]> = descriptors
            .iter()
            .map(|d| match *d {
                Descriptor::Buffer(buffer) | Descriptor::Uniform(buffer) => {
                    [vk::DescriptorBufferInfo { buffer, offset: 0, range: vk::WHOLE_SIZE }]
                }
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
                    Descriptor::Uniform(_) => write.descriptor_type(vk::DescriptorType::UNIFORM_BUFFER).buffer_info(&buffers[i]),
                }
            })
            .collect();
        // SAFETY: cmd is recording; the layout was created with the push-descriptor flag
        // and these bindings; the resources stay alive until the frame completes.
        unsafe { self.gpu.push_descriptor.cmd_push_descriptor_set(cmd.raw(), self.bind_point, self.layout, 0, &writes) };
    }

    /// Pushes `bytes` as the shader's push constants (nothing if it declares none).
    pub fn push_constants(&self, cmd: Recording<'_>, bytes: &[u8]) {
        if self.push_constant_bytes == 0 {
            return;
        }
        let size = bytes.len().min(self.push_constant_bytes as usize);
        // SAFETY: cmd is recording; the range was declared with this size and stages.
        unsafe { self.gpu.device.cmd_push_constants(cmd.raw(), self.layout, self.stages, 0, &bytes[..size]) };
    }
}

/// Pipelines keep their statistics where the `Gpu` captures them.
fn capture_flags(gpu: &Gpu) -> vk::PipelineCreateFlags {
    gpu.statistics.as_ref().map_or(vk::PipelineCreateFlags::empty(), |_| super::stats::Statistics::FLAGS)
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        if let Some(s) = &self.gpu.statistics {
            s.destroyed(self.raw);
        }
        // SAFETY: no pending work uses the pipeline (owners drop after waiting).
        unsafe {
            self.gpu.device.destroy_pipeline(self.raw, None);
            self.gpu.device.destroy_pipeline_layout(self.layout, None);
            self.gpu.device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

/// A shader and the pass that builds a pipeline from it disagree: a bug, not a user error.
fn internal(shader: &Shader, what: &str) -> Error {
    Error::Internal(format!("shader {} {what}", shader.name))
}

struct GraphicsDesc<'a> {
    vertex: &'static Shader,
    fragment: Option<&'static Shader>,
    /// The `vec3`s of a vertex read, each at its place's location (none: no vertex buffer).
    vertex_attributes: &'a [u32],
    /// The vertex stride in `vec3`s.
    stride_vec3s: u32,
    color_formats: &'a [vk::Format],
    blend: &'a [vk::PipelineColorBlendAttachmentState],
    /// The depth attachment's format, compare op and whether it is written.
    depth_format: Option<(vk::Format, vk::CompareOp, bool)>,
    depth_bias: Option<(f32, f32)>,
    /// Some: the scene's pipelines, whose cull mode is dynamic state (set per draw);
    /// None: a full-screen pass, which culls nothing.
    cull: Option<vk::CullModeFlags>,
    samples: vk::SampleCountFlags,
    constants: Constants<'a>,
}

/// The map entries and bytes of a specialisation info over 32-bit constants.
fn specialization(constants: Constants) -> (Vec<vk::SpecializationMapEntry>, Vec<u8>) {
    let entries = constants
        .iter()
        .enumerate()
        .map(|(i, &(id, _))| vk::SpecializationMapEntry { constant_id: id, offset: 4 * i as u32, size: 4 })
        .collect();
    (entries, constants.iter().flat_map(|&(_, v)| v.to_ne_bytes()).collect())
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
