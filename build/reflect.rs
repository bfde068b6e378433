//! What a compiled SPIR-V module binds and declares, read with rspirv-reflect: its
//! descriptor bindings (names, kinds, image types), its push-constant block (size, member
//! names and offsets) and its colour outputs.

use std::collections::BTreeMap;

use rspirv_reflect::rspirv::dr::{Module, Operand};
use rspirv_reflect::spirv;

use super::discover::Stage;

#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub name: String,
    /// Rust source of the `crate::vk::shader::BindingKind`.
    pub kind: String,
    pub field_type: &'static str,
}

/// What a compiled module needs bound and declares, and its code.
pub struct Reflected {
    pub name: String,
    pub stage: Stage,
    pub words: Vec<u32>,
    pub bindings: Vec<Binding>,
    pub push_constant_bytes: u32,
    /// The push-constant block's members and their byte offsets, in member order.
    pub push_constant_members: Vec<(String, u32)>,
    pub color_outputs: u32,
}

/// The reflection of `words` (SPIR-V with its names: an unoptimised compile), a `stage`
/// module called `name`. Refused: bindings outside set 0, bindings not numbered 0, 1, 2, ...,
/// unnamed ones, storage images of a format with no Vulkan mapping here, and descriptor
/// types no pass uses.
pub fn reflect(name: &str, stage: Stage, words: &[u32]) -> Result<Reflected, String> {
    let bytes: Vec<u8> = without_execution_mode_ids(words).iter().flat_map(|w| w.to_le_bytes()).collect();
    let reflection = rspirv_reflect::Reflection::new_from_spirv(&bytes).map_err(|e| format!("{e:?}"))?;
    let sets = reflection.get_descriptor_sets().map_err(|e| e.to_string())?;
    if sets.keys().any(|&s| s != 0) {
        return Err("every binding must be in descriptor set 0".into());
    }
    let module = &reflection.0;
    let images = image_types_by_binding(module);
    let mut bindings = Vec::new();
    for (i, (&binding, info)) in sets.get(&0).into_iter().flatten().enumerate() {
        if binding as usize != i {
            return Err(format!("bindings must be numbered 0, 1, 2, ... (binding {binding} is the {i}th)"));
        }
        if info.name.is_empty() {
            return Err(format!("binding {binding} has no name (give a buffer block an instance name)"));
        }
        let image = images.get(&binding).copied().unwrap_or_default();
        let arrayed = image.arrayed;
        let (kind, field_type) = match info.ty {
            rspirv_reflect::DescriptorType::COMBINED_IMAGE_SAMPLER => {
                (format!("Sampled {{ arrayed: {arrayed}, multisampled: {} }}", image.multisampled), "Read")
            }
            rspirv_reflect::DescriptorType::STORAGE_IMAGE => {
                let format = vk_format(image.format).ok_or_else(|| {
                    format!("storage image {:?} has a format qualifier this build does not map to a Vulkan format", info.name)
                })?;
                (format!("Storage {{ arrayed: {arrayed}, format: ash::vk::Format::{format} }}"), "Output")
            }
            rspirv_reflect::DescriptorType::STORAGE_BUFFER => ("Buffer".to_string(), "BufferRead"),
            rspirv_reflect::DescriptorType::UNIFORM_BUFFER => ("Uniform".to_string(), "UniformRead"),
            other => return Err(format!("binding {binding} ({:?}) has a descriptor type no pass uses: {other:?}", info.name)),
        };
        bindings.push(Binding { name: info.name.clone(), kind: format!("crate::vk::shader::BindingKind::{kind}"), field_type });
    }
    let push_constant_bytes = reflection.get_push_constant_range().map_err(|e| e.to_string())?.map_or(0, |p| p.size);
    let color_outputs = if stage == Stage::Fragment { fragment_outputs(module) } else { 0 };
    let push_constant_members = push_constant_members(module);
    Ok(Reflected {
        name: name.to_string(),
        stage,
        words: words.to_vec(),
        bindings,
        push_constant_bytes,
        push_constant_members,
        color_outputs,
    })
}

/// `words` without its OpExecutionModeId instructions (the workgroup size of
/// `local_size_x_id`), which rspirv's module loader does not place; reflection needs none.
pub fn without_execution_mode_ids(words: &[u32]) -> Vec<u32> {
    const OP_EXECUTION_MODE_ID: u32 = 331;
    const HEADER_WORDS: usize = 5;
    let mut out = words[..HEADER_WORDS.min(words.len())].to_vec();
    let mut i = HEADER_WORDS;
    while i < words.len() {
        let count = ((words[i] >> 16) as usize).max(1);
        let end = (i + count).min(words.len());
        if words[i] & 0xFFFF != OP_EXECUTION_MODE_ID {
            out.extend_from_slice(&words[i..end]);
        }
        i = end;
    }
    out
}

/// What a pass must bind to an image binding.
#[derive(Clone, Copy)]
struct ImageType {
    arrayed: bool,
    multisampled: bool,
    /// The format qualifier (of a storage image).
    format: spirv::ImageFormat,
}

impl Default for ImageType {
    fn default() -> Self {
        ImageType { arrayed: false, multisampled: false, format: spirv::ImageFormat::Unknown }
    }
}

/// Every image binding's type.
fn image_types_by_binding(module: &Module) -> BTreeMap<u32, ImageType> {
    let defs: BTreeMap<u32, &rspirv_reflect::rspirv::dr::Instruction> =
        module.types_global_values.iter().filter_map(|i| i.result_id.map(|id| (id, i))).collect();
    let mut bindings = BTreeMap::new();
    for a in &module.annotations {
        let [Operand::IdRef(target), Operand::Decoration(spirv::Decoration::Binding), Operand::LiteralBit32(binding)] = a.operands[..]
        else {
            continue;
        };
        let Some(var) = defs.get(&target) else { continue };
        // variable -> pointer -> (sampled) image
        let mut ty = var.result_type.and_then(|t| defs.get(&t));
        while let Some(t) = ty {
            match t.class.opcode {
                spirv::Op::TypePointer | spirv::Op::TypeSampledImage => {
                    let inner = t.operands.iter().find_map(|o| if let Operand::IdRef(id) = o { Some(*id) } else { None });
                    ty = inner.and_then(|id| defs.get(&id));
                }
                spirv::Op::TypeImage => {
                    // OpTypeImage: sampled type, dim, depth, arrayed, multisampled, sampled, format.
                    let flag = |i: usize| matches!(t.operands.get(i), Some(Operand::LiteralBit32(1)));
                    let format = match t.operands.get(6) {
                        Some(Operand::ImageFormat(f)) => *f,
                        _ => spirv::ImageFormat::Unknown,
                    };
                    bindings.insert(binding, ImageType { arrayed: flag(3), multisampled: flag(4), format });
                    break;
                }
                _ => break,
            }
        }
    }
    bindings
}

/// The members of the push-constant block (its OpMemberName and Offset decorations), so the
/// crate can hold each one's offset to its Rust struct's.
fn push_constant_members(module: &Module) -> Vec<(String, u32)> {
    let defs: BTreeMap<u32, &rspirv_reflect::rspirv::dr::Instruction> =
        module.types_global_values.iter().filter_map(|i| i.result_id.map(|id| (id, i))).collect();
    // variable -> pointer -> block
    let block = module
        .types_global_values
        .iter()
        .find(|i| {
            i.class.opcode == spirv::Op::Variable
                && matches!(i.operands.first(), Some(Operand::StorageClass(spirv::StorageClass::PushConstant)))
        })
        .and_then(|var| var.result_type)
        .and_then(|pointer| defs.get(&pointer))
        .and_then(|pointer| match pointer.operands.get(1) {
            Some(Operand::IdRef(id)) => Some(*id),
            _ => None,
        });
    let Some(block) = block else { return Vec::new() };
    let mut names = BTreeMap::new();
    for i in module.debug_names.iter().filter(|i| i.class.opcode == spirv::Op::MemberName) {
        if let [Operand::IdRef(target), Operand::LiteralBit32(member), Operand::LiteralString(name)] = &i.operands[..] {
            if *target == block {
                names.insert(*member, name.clone());
            }
        }
    }
    let mut offsets = BTreeMap::new();
    for a in module.annotations.iter().filter(|a| a.class.opcode == spirv::Op::MemberDecorate) {
        if let [Operand::IdRef(target), Operand::LiteralBit32(member), Operand::Decoration(spirv::Decoration::Offset), Operand::LiteralBit32(offset)] =
            &a.operands[..]
        {
            if *target == block {
                offsets.insert(*member, *offset);
            }
        }
    }
    offsets.into_iter().map(|(member, offset)| (names.remove(&member).unwrap_or_default(), offset)).collect()
}

/// Colour attachments a fragment shader writes: its output locations (arrays count each
/// element).
fn fragment_outputs(module: &Module) -> u32 {
    let defs: BTreeMap<u32, &rspirv_reflect::rspirv::dr::Instruction> =
        module.types_global_values.iter().filter_map(|i| i.result_id.map(|id| (id, i))).collect();
    let constant = |id: u32| match defs.get(&id).map(|i| (i.class.opcode, &i.operands[..])) {
        Some((spirv::Op::Constant, [Operand::LiteralBit32(v)])) => *v,
        _ => 1,
    };
    module
        .types_global_values
        .iter()
        .filter(|i| {
            i.class.opcode == spirv::Op::Variable && matches!(i.operands.first(), Some(Operand::StorageClass(spirv::StorageClass::Output)))
        })
        .map(|var| {
            let pointee = var.result_type.and_then(|t| defs.get(&t)).and_then(|p| match p.operands.get(1) {
                Some(Operand::IdRef(id)) => defs.get(id),
                _ => None,
            });
            match pointee {
                Some(t) if t.class.opcode == spirv::Op::TypeArray => match t.operands.get(1) {
                    Some(Operand::IdRef(len)) => constant(*len),
                    _ => 1,
                },
                _ => 1,
            }
        })
        .sum()
}

fn vk_format(f: spirv::ImageFormat) -> Option<&'static str> {
    Some(match f {
        spirv::ImageFormat::R32f => "R32_SFLOAT",
        spirv::ImageFormat::R16f => "R16_SFLOAT",
        spirv::ImageFormat::Rg16f => "R16G16_SFLOAT",
        spirv::ImageFormat::R16ui => "R16_UINT",
        spirv::ImageFormat::Rgba8 => "R8G8B8A8_UNORM",
        spirv::ImageFormat::Rgba16f => "R16G16B16A16_SFLOAT",
        spirv::ImageFormat::Rgba32f => "R32G32B32A32_SFLOAT",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use rspirv_reflect::rspirv::binary::Assemble as _;
    use rspirv_reflect::rspirv::dr::{Builder, Operand};
    use rspirv_reflect::spirv::{AddressingModel, Capability, Decoration, Dim, ImageFormat, MemoryModel, StorageClass};

    use super::*;

    /// A module with a push-constant block {float radius; uint steps;} and a storage image
    /// `out_image` (R32F) at binding 0, as an unoptimised compile leaves them.
    fn module(format: ImageFormat, set: u32) -> Vec<u32> {
        let mut b = Builder::new();
        b.set_version(1, 6);
        b.capability(Capability::Shader);
        b.memory_model(AddressingModel::Logical, MemoryModel::GLSL450);
        let float = b.type_float(32);
        let uint = b.type_int(32, 0);
        let block = b.type_struct([float, uint]);
        b.name(block, "Push");
        b.member_name(block, 0, "radius");
        b.member_name(block, 1, "steps");
        b.decorate(block, Decoration::Block, []);
        b.member_decorate(block, 0, Decoration::Offset, [Operand::LiteralBit32(0)]);
        b.member_decorate(block, 1, Decoration::Offset, [Operand::LiteralBit32(4)]);
        let push_ptr = b.type_pointer(None, StorageClass::PushConstant, block);
        let push = b.variable(push_ptr, None, StorageClass::PushConstant, None);
        b.name(push, "pc");
        let image = b.type_image(float, Dim::Dim2D, 0, 1, 0, 2, format, None);
        let image_ptr = b.type_pointer(None, StorageClass::UniformConstant, image);
        let out = b.variable(image_ptr, None, StorageClass::UniformConstant, None);
        b.name(out, "out_image");
        b.decorate(out, Decoration::DescriptorSet, [Operand::LiteralBit32(set)]);
        b.decorate(out, Decoration::Binding, [Operand::LiteralBit32(0)]);
        b.module().assemble()
    }

    #[test]
    fn a_module_reflects_its_bindings_and_push_members() -> Result<(), String> {
        let r = reflect("test.comp", Stage::Compute, &module(ImageFormat::R32f, 0))?;
        let kinds: Vec<(&str, &str, &str)> = r.bindings.iter().map(|b| (b.name.as_str(), b.kind.as_str(), b.field_type)).collect();
        assert_eq!(
            kinds,
            [("out_image", "crate::vk::shader::BindingKind::Storage { arrayed: true, format: ash::vk::Format::R32_SFLOAT }", "Output")]
        );
        assert_eq!(r.push_constant_members, [("radius".to_string(), 0), ("steps".to_string(), 4)]);
        assert_eq!(r.push_constant_bytes, 8);
        assert_eq!(r.color_outputs, 0);
        Ok(())
    }

    #[test]
    fn what_no_pass_can_bind_is_refused() {
        let other_set = reflect("x", Stage::Compute, &module(ImageFormat::R32f, 1)).err();
        assert_eq!(other_set.as_deref(), Some("every binding must be in descriptor set 0"));
        let unmapped = reflect("x", Stage::Compute, &module(ImageFormat::R11fG11fB10f, 0)).err().unwrap_or_default();
        assert!(unmapped.contains("does not map to a Vulkan format"), "{unmapped}");
    }

    #[test]
    fn execution_mode_ids_are_dropped_and_nothing_else() {
        // Header, then an OpExecutionModeId (331) of 4 words and an OpNop (opcode 0, 1 word).
        let nop = 1 << 16;
        let words = [0x0723_0203, 0x0001_0600, 0, 10, 0, (4 << 16) | 331, 1, 2, 3, nop];
        assert_eq!(without_execution_mode_ids(&words), [0x0723_0203, 0x0001_0600, 0, 10, 0, nop]);
    }
}
