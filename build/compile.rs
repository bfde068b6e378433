//! shaderc with the project's options: GLSL to optimised SPIR-V (Vulkan 1.3, warnings as
//! errors), includes from `glsl/include/` or generated, and the reflection of an
//! unoptimised compile of the same source.

use std::cell::RefCell;
use std::path::PathBuf;

use super::discover::Stage;
use super::reflect::{reflect, Reflected};

/// shaderc with the project's options, collecting failures and the files it read.
pub struct Compiler {
    compiler: shaderc::Compiler,
    include_dir: PathBuf,
    generated: Vec<(&'static str, String)>,
    /// Every include read, for cargo to watch.
    pub read_files: RefCell<Vec<PathBuf>>,
    /// Each failure, with the program's name.
    pub failures: RefCell<Vec<String>>,
}

impl Compiler {
    pub fn new(include_dir: PathBuf, generated: Vec<(&'static str, String)>) -> Compiler {
        let compiler = shaderc::Compiler::new().expect("shaderc compiler");
        Compiler { compiler, include_dir, generated, read_files: RefCell::new(Vec::new()), failures: RefCell::new(Vec::new()) }
    }

    /// Optimised SPIR-V of `source` and its reflection, or None (the failure recorded). The
    /// reflection reads an unoptimised compile of the same source: the optimiser drops the
    /// names, and every binding is explicit, so both have the same layout.
    pub fn compile(&self, source: &str, stage: Stage, name: &str, file: &str) -> Option<Reflected> {
        let kind = match stage {
            Stage::Vertex => shaderc::ShaderKind::Vertex,
            Stage::Fragment => shaderc::ShaderKind::Fragment,
            Stage::Compute => shaderc::ShaderKind::Compute,
        };
        let optimised = self.spirv(source, kind, file, shaderc::OptimizationLevel::Performance);
        let plain = self.spirv(source, kind, file, shaderc::OptimizationLevel::Zero);
        let result =
            optimised.and_then(|code| plain.and_then(|plain| reflect(name, stage, &plain).map(|r| Reflected { words: code, ..r })));
        match result {
            Ok(r) => Some(r),
            Err(e) => {
                self.failures.borrow_mut().push(format!("{name}: {e}"));
                None
            }
        }
    }

    fn spirv(&self, source: &str, kind: shaderc::ShaderKind, file: &str, level: shaderc::OptimizationLevel) -> Result<Vec<u32>, String> {
        let mut options = shaderc::CompileOptions::new().map_err(|e| e.to_string())?;
        options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_3 as u32);
        options.set_optimization_level(level);
        options.set_warnings_as_errors();
        let inc = self.include_dir.clone();
        let read = &self.read_files;
        let generated = &self.generated;
        options.set_include_callback(move |name, _ty, _from, _depth| {
            if let Some((_, content)) = generated.iter().find(|(n, _)| *n == name) {
                return Ok(shaderc::ResolvedInclude { resolved_name: format!("(generated) {name}"), content: content.clone() });
            }
            let path = inc.join(name);
            let content = std::fs::read_to_string(&path).map_err(|e| format!("cannot include {}: {e}", path.display()))?;
            read.borrow_mut().push(path.clone());
            Ok(shaderc::ResolvedInclude { resolved_name: path.display().to_string(), content })
        });
        self.compiler
            .compile_into_spirv(source, kind, file, "main", Some(&options))
            .map(|a| a.as_binary().to_vec())
            .map_err(|e| e.to_string())
    }
}
