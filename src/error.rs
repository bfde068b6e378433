//! The library's error type. Every failure a user can cause (bad scene, impossible size,
//! unsuitable device) has its own variant and a message that names the problem.

use std::path::PathBuf;

use ash::vk;

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot load the Vulkan library: {0}")]
    Loader(String),
    #[error("Vulkan call {call} failed: {result}")]
    Vulkan { call: &'static str, result: vk::Result },
    #[error("GPU memory allocation failed: {0}")]
    Allocation(#[from] gpu_allocator::AllocationError),
    #[error("no Vulkan device found (is a Vulkan driver such as mesa-vulkan-drivers installed?)")]
    NoDevice,
    #[error("no Vulkan device matches --device {wanted:?}; available: {available}")]
    DeviceNotFound { wanted: String, available: String },
    #[error("Vulkan device {name:?} cannot run this renderer: {missing}")]
    DeviceUnsupported { name: String, missing: String },
    #[error("the Khronos validation layer was requested but is not installed (Debian: vulkan-validationlayers)")]
    NoValidationLayer,
    #[error("{path}: {message}")]
    Scene { path: PathBuf, message: String },
    #[error("impossible size {width}x{height}: {reason}")]
    InvalidSize { width: u32, height: u32, reason: String },
    #[error("{0}")]
    InvalidParameter(String),
    #[error("window system: {0}")]
    Window(String),
    /// Shown as `context`; the I/O error is its source (anyhow's `{:#}` prints both).
    #[error("{context}")]
    Io { context: String, source: std::io::Error },
    #[error("cannot write {path}: {message}")]
    Image { path: PathBuf, message: String },
    /// A bug: two parts of this program disagree (a shader and the pass that binds it).
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    pub fn scene(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Scene { path: path.into(), message: message.into() }
    }
}

/// Attaches the name of the Vulkan call to a raw `vk::Result`.
pub trait VkContext<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call, result })
    }
}
