//! The Rust that `shaders.rs` is made of: per module its code and reflected layout, per
//! program the struct a pass fills with what it binds, and the program's trait impl.

use std::fmt::Write as _;

use super::reflect::{Binding, Reflected};

/// `pub const IDENT: Shader = ...`: the module's code and reflected layout.
pub fn write_shader(out: &mut String, ident: &str, r: &Reflected) {
    let _ = writeln!(out, "    pub const {ident}: crate::vk::shader::Shader = crate::vk::shader::Shader {{");
    let _ = writeln!(out, "        name: {:?},", r.name);
    let _ = writeln!(out, "        stage: crate::vk::shader::ShaderStage::{},", r.stage.name());
    let _ = writeln!(out, "        code: &[");
    for chunk in r.words.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|w| format!("{w:#010x}")).collect();
        let _ = writeln!(out, "            {},", line.join(", "));
    }
    let _ = writeln!(out, "        ],");
    let _ = writeln!(out, "        bindings: &[");
    for b in &r.bindings {
        let _ = writeln!(out, "            crate::vk::shader::BindingInfo {{ name: {:?}, kind: {} }},", b.name, b.kind);
    }
    let _ = writeln!(out, "        ],");
    let _ = writeln!(out, "        push_constant_bytes: {},", r.push_constant_bytes);
    let members: Vec<String> = r.push_constant_members.iter().map(|(name, offset)| format!("({name:?}, {offset})")).collect();
    let _ = writeln!(out, "        push_constant_members: &[{}],", members.join(", "));
    let _ = writeln!(out, "        color_outputs: {},", r.color_outputs);
    let _ = writeln!(out, "    }};");
}

/// The struct a pass fills to bind `bindings`, in binding order.
pub fn write_bindings(out: &mut String, ident: &str, bindings: &[Binding], doc: &str) {
    let _ = writeln!(out, "    /// What {doc} binds, by the names its GLSL gives them.");
    if bindings.is_empty() {
        let _ = writeln!(out, "    pub struct {ident}<'a>(pub std::marker::PhantomData<&'a ()>);");
    } else {
        let _ = writeln!(out, "    pub struct {ident}<'a> {{");
        for b in bindings {
            let _ = writeln!(out, "        pub {}: crate::vk::shader::{}<'a>,", b.name, b.field_type);
        }
        let _ = writeln!(out, "    }}");
    }
    let uses: Vec<String> = bindings.iter().map(|b| format!("self.{}.into()", b.name)).collect();
    let _ = writeln!(
        out,
        "    impl<'a> crate::vk::shader::ShaderBindings<'a> for {ident}<'a> {{\n        fn uses(self) -> Vec<crate::vk::shader::Use<'a>> {{\n            vec![{}]\n        }}\n    }}",
        uses.join(", ")
    );
}

/// A program's module: its shaders (one per variant value), the struct its passes fill,
/// its `Program` impl and, with variants, the lookup of a variant by its define's value.
pub fn program_module(out: &mut String, module: &str, doc: &str, shaders: &[(String, Reflected)], variant: Option<(&str, &[u32])>) {
    let _ = writeln!(out, "\npub mod {module} {{\n    //! {doc}");
    for (ident, reflected) in shaders {
        write_shader(out, ident, reflected);
    }
    if let Some((_, first)) = shaders.first() {
        write_bindings(out, "Bindings", &first.bindings, doc);
    }
    let list: Vec<&str> = shaders.iter().map(|(i, _)| i.as_str()).collect();
    let _ = writeln!(
        out,
        "    pub struct Program;\n    impl crate::vk::shader::Program for Program {{\n        type Bindings<'a> = Bindings<'a>;\n        const SHADERS: &'static [crate::vk::shader::Shader] = &[{}];\n    }}",
        list.join(", ")
    );
    if let Some((define, values)) = variant {
        let arms: Vec<String> = values.iter().map(|v| format!("{v} => Some(&{define}_{v})")).collect();
        let _ = writeln!(
            out,
            "    /// The variant compiled with `{define}` = `value`.\n    pub fn variant(value: u32) -> Option<&'static crate::vk::shader::Shader> {{\n        match value {{ {}, _ => None }}\n    }}",
            arms.join(", ")
        );
    }
    let _ = writeln!(out, "}}");
}

/// A pass function's module: its full-screen fragment form and its compute twin, and the
/// struct of its inputs (the twin binds those plus `out_image`).
pub fn twin_module(out: &mut String, name: &str, doc: &str, fragment: &Reflected, compute: &Reflected) {
    let _ = writeln!(out, "\npub mod {name} {{\n    //! {doc}: a full-screen pass and its compute twin.");
    write_shader(out, "FRAGMENT", fragment);
    write_shader(out, "COMPUTE", compute);
    write_bindings(out, "Inputs", &fragment.bindings, doc);
    let _ = writeln!(
        out,
        "    pub struct Program;\n    impl crate::vk::shader::TwinProgram for Program {{\n        type Inputs<'a> = Inputs<'a>;\n        const FRAGMENT: &'static crate::vk::shader::Shader = &FRAGMENT;\n        const COMPUTE: &'static crate::vk::shader::Shader = &COMPUTE;\n    }}\n}}"
    );
}

/// The list of every module's shaders.
pub fn all_list(out: &mut String, all: &[String]) {
    let refs: Vec<String> = all.iter().map(|s| format!("&{s}")).collect();
    let _ = writeln!(out, "\n/// Every module above.\npub const ALL: &[&crate::vk::shader::Shader] = &[{}];", refs.join(", "));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discover::Stage;

    fn reflected(bindings: Vec<Binding>) -> Reflected {
        Reflected {
            name: "blur.frag".into(),
            stage: Stage::Fragment,
            words: vec![0x0723_0203, 1, 2, 3, 4, 5, 6, 7, 8],
            bindings,
            push_constant_bytes: 8,
            push_constant_members: vec![("radius".into(), 0), ("steps".into(), 4)],
            color_outputs: 1,
        }
    }

    #[test]
    fn a_shader_constant_holds_its_code_and_layout() {
        let mut out = String::new();
        write_shader(&mut out, "SHADER", &reflected(Vec::new()));
        assert!(out.contains("pub const SHADER: crate::vk::shader::Shader = crate::vk::shader::Shader {"));
        assert!(out.contains("stage: crate::vk::shader::ShaderStage::Fragment,"));
        assert!(out.contains(
            "0x07230203, 0x00000001, 0x00000002, 0x00000003, 0x00000004, 0x00000005, 0x00000006, 0x00000007,\n            0x00000008,"
        ));
        assert!(out.contains("push_constant_members: &[(\"radius\", 0), (\"steps\", 4)],"));
        assert!(out.contains("color_outputs: 1,"));
    }

    #[test]
    fn a_pass_binds_by_the_glsl_names() {
        let bindings = vec![
            Binding {
                name: "view_z".into(),
                kind: "crate::vk::shader::BindingKind::Sampled { arrayed: false, multisampled: false }".into(),
                field_type: "Read",
            },
            Binding { name: "ao".into(), kind: "k".into(), field_type: "Output" },
        ];
        let mut out = String::new();
        write_bindings(&mut out, "Bindings", &bindings, "glsl/blur.frag");
        assert!(out.contains("pub struct Bindings<'a> {\n        pub view_z: crate::vk::shader::Read<'a>,\n        pub ao: crate::vk::shader::Output<'a>,\n    }"), "{out}");
        assert!(out.contains("vec![self.view_z.into(), self.ao.into()]"), "{out}");
        let mut none = String::new();
        write_bindings(&mut none, "Inputs", &[], "x");
        assert!(none.contains("pub struct Inputs<'a>(pub std::marker::PhantomData<&'a ()>);"), "{none}");
    }

    #[test]
    fn a_variant_program_looks_its_shaders_up_by_value() {
        let shaders = vec![("ATTACHMENTS_4".to_string(), reflected(Vec::new())), ("ATTACHMENTS_8".to_string(), reflected(Vec::new()))];
        let mut out = String::new();
        program_module(&mut out, "deinterleave_frag", "glsl/deinterleave.frag", &shaders, Some(("ATTACHMENTS", &[4, 8])));
        assert!(out.contains("const SHADERS: &'static [crate::vk::shader::Shader] = &[ATTACHMENTS_4, ATTACHMENTS_8];"), "{out}");
        assert!(out.contains("match value { 4 => Some(&ATTACHMENTS_4), 8 => Some(&ATTACHMENTS_8), _ => None }"), "{out}");
    }

    #[test]
    fn a_twin_pass_names_both_forms_and_every_module_is_listed() {
        let mut out = String::new();
        twin_module(&mut out, "blur", "glsl/include/pass/blur.glsl", &reflected(Vec::new()), &reflected(Vec::new()));
        assert!(out.contains("pub const FRAGMENT: crate::vk::shader::Shader"), "{out}");
        assert!(out.contains("pub const COMPUTE: crate::vk::shader::Shader"), "{out}");
        assert!(out.contains("impl crate::vk::shader::TwinProgram for Program"), "{out}");
        let mut list = String::new();
        all_list(&mut list, &["blur::FRAGMENT".to_string(), "blur::COMPUTE".to_string()]);
        assert!(list.contains("pub const ALL: &[&crate::vk::shader::Shader] = &[&blur::FRAGMENT, &blur::COMPUTE];"), "{list}");
    }
}
