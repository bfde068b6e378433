//! The library's error type. Every failure a user can cause (bad scene, impossible size,
//! unsuitable device) has its own variant and a message that names the problem.

#[cfg(feature = "app")]
use std::path::PathBuf;

use ash::vk;

/// The crate's result: its [`Error`] unless said otherwise.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong, each with a message that names the problem. The library's
/// own variants name what the caller gave (a field such as `AoParams::radius`, an image, a
/// device feature); the program's (scenes, files, windows, devices it chose itself) exist
/// only with the `app` feature. The crate's policy for its own invariants is in the crate
/// documentation ("Errors and invariants").
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A Vulkan call failed: the call's name and what it returned (also the error's
    /// `source`).
    #[error("{}", vulkan_message(call, *result))]
    Vulkan {
        /// The Vulkan command, `vkQueueSubmit2` say.
        call: &'static str,
        /// What it returned.
        #[source]
        result: vk::Result,
    },
    /// GPU memory for one of the library's own images or buffers could not be allocated
    /// (gpu-allocator's error is the source).
    #[error("GPU memory allocation failed: {source}")]
    Allocation {
        /// What the allocator said.
        #[source]
        source: gpu_allocator::AllocationError,
    },
    /// The device lacks something the library needs: each missing feature, extension,
    /// format or limit, one entry apiece.
    #[error("Vulkan device {name:?} cannot run this: {}", missing.join("; "))]
    DeviceUnsupported {
        /// The device's name.
        name: String,
        /// What it lacks, one thing an entry.
        missing: Vec<String>,
    },
    /// Frames the context recorded have not been seen finished on the GPU, and what was
    /// asked needs them done (a resize), or more of them are pending than the context
    /// watches at once. Wait for their submissions first (or, for frames that will never be
    /// submitted, `AoContext::discard_pending_frames`).
    #[error("{} frame(s) the AO context recorded have not finished on the GPU (recorded as frame(s) {}): wait for their submissions to finish first, or discard frames that will never be submitted", frames.len(), list(frames))]
    FramesPending {
        /// The pending frames, by their order of recording (from 1).
        frames: Vec<u64>,
    },
    /// An image size the device cannot make, or whose images would not fit its memory.
    #[error("impossible size {width}x{height}: {reason}")]
    InvalidSize {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The limit it passes, or the memory it needs.
        reason: String,
    },
    /// A value the caller set is out of its range or contradicts another: the field as the
    /// API names it (`AoParams::radius`, `AoDesc::samples`), the value, and what is wrong
    /// with it (`is out of range: allowed 0.01 to 100`).
    #[error("{field} = {value} {why}")]
    InvalidParameter {
        /// The field, as the API spells it.
        field: &'static str,
        /// The value given.
        value: String,
        /// What is wrong with it.
        why: String,
    },
    /// An image given to the AO stage does not match what it was made for: which image,
    /// which property of it, what the stage needs and what it was given.
    #[error("the {image} image's {field}: {given}; the AO context needs {expected}")]
    InvalidInput {
        /// `depth`, `normals`, `velocity` or `output`.
        image: &'static str,
        /// The property: `format`, `size`, `usage`, ...
        field: &'static str,
        /// What the context needs.
        expected: String,
        /// What it was given.
        given: String,
    },
    /// A name that names none of a choice's options (`"fulll".parse::<Mode>()`).
    #[error("{given:?} is not a {kind} ({names})")]
    UnknownName {
        /// What kind of name (`mode`).
        kind: &'static str,
        /// The name given.
        given: String,
        /// The names there are.
        names: String,
    },
    /// A bug: two parts of this crate disagree (a shader and the pass that binds it).
    #[error("internal error: {0}")]
    Internal(String),
    #[cfg(feature = "app")]
    #[error("cannot load the Vulkan library: {0}")]
    Loader(String),
    #[cfg(feature = "app")]
    #[error("no Vulkan device found (is a Vulkan driver such as mesa-vulkan-drivers installed?)")]
    NoDevice,
    #[cfg(feature = "app")]
    #[error("no Vulkan device matches --device {wanted:?}; available: {available}")]
    DeviceNotFound { wanted: String, available: String },
    #[cfg(feature = "app")]
    #[error("the Khronos validation layer was requested but is not installed (Debian: vulkan-validationlayers)")]
    NoValidationLayer,
    #[cfg(feature = "app")]
    #[error("{path}: {message}")]
    Scene { path: PathBuf, message: String },
    /// A command-line request that cannot be carried out, said in the command line's words.
    #[cfg(feature = "app")]
    #[error("{0}")]
    Usage(String),
    #[cfg(feature = "app")]
    #[error("window system: {0}")]
    Window(String),
    /// Shown as `context`; the I/O error is its source (anyhow's `{:#}` prints both).
    #[cfg(feature = "app")]
    #[error("{context}")]
    Io { context: String, source: std::io::Error },
    #[cfg(feature = "app")]
    #[error("cannot write {path}: {message}")]
    Image { path: PathBuf, message: String },
}

impl From<gpu_allocator::AllocationError> for Error {
    fn from(source: gpu_allocator::AllocationError) -> Error {
        Error::Allocation { source }
    }
}

fn list(frames: &[u64]) -> String {
    frames.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
}

impl Error {
    /// `DeviceUnsupported` for device `name`, lacking each of `missing`.
    pub(crate) fn unsupported<S: Into<String>>(name: &str, missing: impl IntoIterator<Item = S>) -> Error {
        Error::DeviceUnsupported { name: name.to_string(), missing: missing.into_iter().map(Into::into).collect() }
    }
}

#[cfg(feature = "app")]
impl Error {
    pub fn scene(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Scene { path: path.into(), message: message.into() }
    }
}

/// What a failed Vulkan call means to the person who ran the program.
fn vulkan_message(call: &str, result: vk::Result) -> String {
    match result {
        vk::Result::ERROR_DEVICE_LOST => format!(
            "the GPU was lost during {call} (VK_ERROR_DEVICE_LOST): its driver reset it after a fault or a hang, so this run cannot go on"
        ),
        vk::Result::ERROR_OUT_OF_DEVICE_MEMORY => {
            format!("the GPU ran out of memory in {call} (VK_ERROR_OUT_OF_DEVICE_MEMORY); a smaller image needs less")
        }
        vk::Result::ERROR_OUT_OF_HOST_MEMORY => format!("the driver ran out of memory in {call} (VK_ERROR_OUT_OF_HOST_MEMORY)"),
        vk::Result::TIMEOUT => format!("the GPU did not finish its work within {call}'s time limit: it seems to have hung"),
        other => format!("Vulkan call {call} failed: {other}"),
    }
}

/// Attaches the name of the Vulkan call to a raw `vk::Result`. Every checked Vulkan result
/// passes through here, which is also where the tests inject failures (`inject`, with the
/// `fault-injection` feature).
pub trait VkContext<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        // Only a call that made nothing (a submit, a wait, a bind) fails by injection: it
        // happens after the real call, and a creation that fails must leave no object.
        #[cfg(feature = "fault-injection")]
        let injected = if std::mem::size_of::<T>() == 0 { inject::failure() } else { None };
        #[cfg(not(feature = "fault-injection"))]
        let injected: Option<vk::Result> = None;
        let result = match injected {
            Some(injected) => Err(injected),
            None => self,
        };
        result.map_err(|result| Error::Vulkan { call, result })
    }
}

/// Failures a driver will not produce on demand, made on demand: with
/// `DSSAO_FAIL_VULKAN_CALL=N:device-lost` (or `N:out-of-memory`) the N-th checked Vulkan call
/// of the process that creates nothing (a submit, a wait, a bind, a begin or end) fails so,
/// once, whatever the driver said; `N:panic` panics there instead (a stand-in for a bug, to
/// test what the binary does with one). Only with the `fault-injection` feature, which the
/// test script turns on: a release build reads no environment.
#[cfg(feature = "fault-injection")]
mod inject {
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::OnceLock;

    use ash::vk;

    static CALLS: AtomicU64 = AtomicU64::new(0);

    fn plan() -> Option<(u64, vk::Result)> {
        static PLAN: OnceLock<Option<(u64, vk::Result)>> = OnceLock::new();
        *PLAN.get_or_init(|| {
            let value = std::env::var("DSSAO_FAIL_VULKAN_CALL").ok()?;
            let (n, kind) = value.split_once(':')?;
            let result = match kind {
                "device-lost" => vk::Result::ERROR_DEVICE_LOST,
                "out-of-memory" => vk::Result::ERROR_OUT_OF_DEVICE_MEMORY,
                "panic" => vk::Result::ERROR_UNKNOWN,
                _ => return None,
            };
            Some((n.parse().ok()?, result))
        })
    }

    pub fn failure() -> Option<vk::Result> {
        let (n, result) = plan()?;
        let now = CALLS.fetch_add(1, Ordering::Relaxed) + 1 == n;
        if now && result == vk::Result::ERROR_UNKNOWN {
            panic!("a panic injected by DSSAO_FAIL_VULKAN_CALL");
        }
        now.then_some(result)
    }
}
