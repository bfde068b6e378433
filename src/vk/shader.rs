//! Shaders as build.rs embeds them (`crate::shaders`): SPIR-V with its reflected layout, and
//! the binding structs a pass fills to say what it reads and writes.
//!
//! A pass names each resource once, in its program's binding struct (one field per GLSL
//! binding, generated from the SPIR-V); that one declaration yields both the barrier that
//! moves the resource into the state its use needs and the descriptor that binds it
//! (`Recorder::declare`).

use ash::vk;

use super::memory::{Buffer, Image};
use super::sync::Part;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderStage {
    Vertex,
    Fragment,
    Compute,
}

impl ShaderStage {
    pub fn flags(self) -> vk::ShaderStageFlags {
        match self {
            ShaderStage::Vertex => vk::ShaderStageFlags::VERTEX,
            ShaderStage::Fragment => vk::ShaderStageFlags::FRAGMENT,
            ShaderStage::Compute => vk::ShaderStageFlags::COMPUTE,
        }
    }
}

/// One descriptor binding, as reflected from the SPIR-V.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// A combined image sampler (`sampler2D`, `sampler2DArray` when arrayed, `sampler2DMS`
    /// when multisampled).
    Sampled { arrayed: bool, multisampled: bool },
    /// A storage image with the format its GLSL qualifier names.
    Storage { arrayed: bool, format: vk::Format },
    /// A storage buffer.
    Buffer,
    /// A uniform buffer: small per-frame constants every invocation reads alike.
    Uniform,
}

impl BindingKind {
    pub fn descriptor_type(self) -> vk::DescriptorType {
        match self {
            BindingKind::Sampled { .. } => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            BindingKind::Storage { .. } => vk::DescriptorType::STORAGE_IMAGE,
            BindingKind::Buffer => vk::DescriptorType::STORAGE_BUFFER,
            BindingKind::Uniform => vk::DescriptorType::UNIFORM_BUFFER,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BindingInfo {
    pub name: &'static str,
    pub kind: BindingKind,
}

/// A SPIR-V module and what reflection found in it. Bindings are numbered 0..n in set 0.
#[derive(Debug)]
pub struct Shader {
    pub name: &'static str,
    pub stage: ShaderStage,
    pub code: &'static [u32],
    pub bindings: &'static [BindingInfo],
    /// The push-constant block's size (0: none).
    pub push_constant_bytes: u32,
    /// The push-constant block's members and their byte offsets, in member order.
    pub push_constant_members: &'static [(&'static str, u32)],
    /// Colour attachments a fragment shader writes.
    pub color_outputs: u32,
}

/// Which part of an image a use names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subresource {
    /// The whole image (an array view if it has several layers).
    All,
    /// One layer with all its levels, through a single-layer view.
    Layer(u32),
    /// One mip level with all its layers, through a single-level view.
    Level(u32),
}

impl Subresource {
    pub fn part(self, image: &Image) -> Part {
        let (levels, layers) = (image.desc.levels, image.desc.layers);
        match self {
            Subresource::All => image.whole(),
            Subresource::Layer(l) => Part { levels: 0..levels, layers: l..l + 1 },
            Subresource::Level(k) => Part { levels: k..k + 1, layers: 0..layers },
        }
    }

    pub fn view(self, image: &Image) -> vk::ImageView {
        match self {
            Subresource::All => image.view,
            Subresource::Layer(l) => image.layer_view(l),
            Subresource::Level(k) => image.level_view(k),
        }
    }

    /// Whether the view is an array view.
    pub fn arrayed(self, image: &Image) -> bool {
        !matches!(self, Subresource::Layer(_)) && image.desc.arrayed()
    }

    /// The size of the part's (first) level.
    pub fn extent(self, image: &Image) -> vk::Extent2D {
        match self {
            Subresource::Level(k) => image.level_extent(k),
            _ => image.extent(),
        }
    }

    /// Layers a draw into this part renders (a layered draw writes `gl_Layer`).
    pub fn layer_count(self, image: &Image) -> u32 {
        match self {
            Subresource::Layer(_) => 1,
            _ => image.desc.layers,
        }
    }
}

/// An image a pass samples.
#[derive(Clone, Copy)]
pub struct Read<'a> {
    pub image: &'a Image,
    pub part: Subresource,
}

/// An image a pass writes in full: a colour attachment of a draw, or a storage image of a
/// dispatch.
#[derive(Clone, Copy)]
pub struct Output<'a> {
    pub image: &'a Image,
    pub part: Subresource,
}

impl<'a> Output<'a> {
    /// The same part, sampled by a later pass.
    pub fn read(self) -> Read<'a> {
        Read { image: self.image, part: self.part }
    }
}

/// A storage buffer a pass reads, written by the host before the submission.
#[derive(Clone, Copy)]
pub struct BufferRead<'a> {
    pub buffer: &'a Buffer,
}

/// A uniform buffer a pass reads, written before the pass on the queue or by the host
/// before the submission.
#[derive(Clone, Copy)]
pub struct UniformRead<'a> {
    pub buffer: &'a Buffer,
}

/// One binding's resource.
#[derive(Clone, Copy)]
pub enum Use<'a> {
    Read(Read<'a>),
    Write(Output<'a>),
    Buffer(BufferRead<'a>),
    Uniform(UniformRead<'a>),
}

impl<'a> From<Read<'a>> for Use<'a> {
    fn from(r: Read<'a>) -> Self {
        Use::Read(r)
    }
}

impl<'a> From<Output<'a>> for Use<'a> {
    fn from(o: Output<'a>) -> Self {
        Use::Write(o)
    }
}

impl<'a> From<BufferRead<'a>> for Use<'a> {
    fn from(b: BufferRead<'a>) -> Self {
        Use::Buffer(b)
    }
}

impl<'a> From<UniformRead<'a>> for Use<'a> {
    fn from(b: UniformRead<'a>) -> Self {
        Use::Uniform(b)
    }
}

impl Use<'_> {
    /// Whether this resource fits `binding`; the reason if not.
    pub fn check(&self, binding: &BindingInfo) -> Result<(), String> {
        let fits = match (self, binding.kind) {
            (Use::Read(r), BindingKind::Sampled { arrayed, multisampled }) => {
                r.part.arrayed(r.image) == arrayed && (r.image.desc.samples != vk::SampleCountFlags::TYPE_1) == multisampled
            }
            (Use::Write(o), BindingKind::Storage { arrayed, format }) => {
                o.part.arrayed(o.image) == arrayed && o.image.desc.format == format
            }
            (Use::Buffer(_), BindingKind::Buffer) | (Use::Uniform(_), BindingKind::Uniform) => true,
            _ => false,
        };
        if fits {
            return Ok(());
        }
        let what = match self {
            Use::Read(r) => format!("sampled {:?} ({:?}, {:?})", r.image.desc.name, r.image.desc.format, r.part),
            Use::Write(o) => format!("written {:?} ({:?}, {:?})", o.image.desc.name, o.image.desc.format, o.part),
            Use::Buffer(_) => "a storage buffer".into(),
            Use::Uniform(_) => "a uniform buffer".into(),
        };
        Err(format!("binding {:?} is {:?} in the shader, but the pass gave {what}", binding.name, binding.kind))
    }
}

impl Image {
    /// All of this image, sampled.
    pub fn sampled(&self) -> Read<'_> {
        Read { image: self, part: Subresource::All }
    }

    /// One layer of this array image, sampled through its single-layer view.
    pub fn sampled_layer(&self, layer: u32) -> Read<'_> {
        Read { image: self, part: Subresource::Layer(layer) }
    }

    /// One mip level of this image, sampled through its single-level view.
    pub fn sampled_level(&self, level: u32) -> Read<'_> {
        Read { image: self, part: Subresource::Level(level) }
    }

    /// All of this single-level image, written.
    pub fn output(&self) -> Output<'_> {
        Output { image: self, part: Subresource::All }
    }

    /// One layer of this array image, written.
    pub fn output_layer(&self, layer: u32) -> Output<'_> {
        Output { image: self, part: Subresource::Layer(layer) }
    }

    /// One mip level of this image, written.
    pub fn output_level(&self, level: u32) -> Output<'_> {
        Output { image: self, part: Subresource::Level(level) }
    }
}

impl Buffer {
    pub fn storage(&self) -> BufferRead<'_> {
        BufferRead { buffer: self }
    }

    pub fn uniform(&self) -> UniformRead<'_> {
        UniformRead { buffer: self }
    }
}

/// A generated binding struct: its resources in binding order.
pub trait ShaderBindings<'a> {
    fn uses(self) -> Vec<Use<'a>>;
}

/// A program built from one GLSL file (several modules where it is compiled per define).
pub trait Program {
    type Bindings<'a>: ShaderBindings<'a>;
    const SHADERS: &'static [Shader];
}

/// A pass function in its two forms: a full-screen fragment shader and a compute twin that
/// writes the same value to a storage image bound after the inputs.
pub trait TwinProgram {
    type Inputs<'a>: ShaderBindings<'a>;
    const FRAGMENT: &'static Shader;
    const COMPUTE: &'static Shader;
}
