//! The Vulkan loader, the instance and, with validation, the debug messenger that counts
//! every message the validation layer reports. An `Instance` destroys its messenger and
//! instance when dropped; a `Gpu` made on its own device owns one, and drops it after the
//! device.

use std::ffi::{c_void, CStr};
use std::sync::Arc;

use ash::vk;

use super::messages::MessageCounter;
use crate::error::{Error, Result, VkContext};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The Vulkan loader, loaded once per process and never unloaded: some drivers do not
/// survive being unloaded and reloaded many times in one process (a test suite's pattern).
fn loader() -> Result<ash::Entry> {
    static ENTRY: std::sync::OnceLock<std::result::Result<ash::Entry, String>> = std::sync::OnceLock::new();
    // SAFETY: loading the system's Vulkan loader runs its initialisation code; the loader
    // is the one this process is meant to use.
    let entry = ENTRY.get_or_init(|| unsafe { ash::Entry::load() }.map_err(|e| e.to_string()));
    entry.clone().map_err(Error::Loader)
}

type DebugMessenger = Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>;

/// An instance this program made, with its debug messenger where it validates.
pub struct Instance {
    pub entry: ash::Entry,
    pub instance: ash::Instance,
    debug: DebugMessenger,
    /// The callback's user data: kept alive as long as the messenger.
    messages: Arc<MessageCounter>,
}

impl Instance {
    /// A Vulkan 1.3 instance with `extensions` (a window surface's); with `validate`, the
    /// Khronos layer with synchronization validation, every warning and error counted in
    /// `messages`; with `best_practices` too, the layer's best-practices checks, each
    /// message kept by name in `messages` as advice (not counted).
    pub fn new(validate: bool, best_practices: bool, extensions: &[&'static CStr], messages: Arc<MessageCounter>) -> Result<Instance> {
        let entry = loader()?;
        let mut layers: Vec<*const i8> = Vec::new();
        let mut extensions: Vec<*const i8> = extensions.iter().map(|e| e.as_ptr()).collect();
        if validate {
            // SAFETY: plain enumeration with no pointers kept.
            let available = unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties")?;
            let found = available.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n == VALIDATION_LAYER));
            if !found {
                return Err(Error::NoValidationLayer);
            }
            layers.push(VALIDATION_LAYER.as_ptr());
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }

        let app_info = vk::ApplicationInfo::default()
            .application_name(c"deinterleaved-ssao")
            .engine_name(c"deinterleaved-ssao")
            .api_version(vk::API_VERSION_1_3);
        let mut enabled_features = vec![vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        if best_practices {
            enabled_features.push(vk::ValidationFeatureEnableEXT::BEST_PRACTICES);
        }
        let mut validation_features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let user_data = Arc::as_ptr(&messages) as *mut c_void;
        let mut messenger_info = messenger_create_info(user_data);
        let mut instance_info =
            vk::InstanceCreateInfo::default().application_info(&app_info).enabled_layer_names(&layers).enabled_extension_names(&extensions);
        if validate {
            // Chained here as well, so that instance creation and destruction are checked.
            instance_info = instance_info.push_next(&mut validation_features).push_next(&mut messenger_info);
        }
        // SAFETY: every pointer in instance_info refers to locals that outlive the call;
        // `messages` is kept alive by the returned Instance, which outlives the instance.
        let instance = match unsafe { entry.create_instance(&instance_info, None) } {
            Ok(i) => i,
            // The loader's answer when it found no driver at all.
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => return Err(Error::NoDevice),
            Err(e) => return Err(Error::Vulkan { call: "vkCreateInstance", result: e }),
        };
        // From here on a failure must still destroy the instance: the owner exists first.
        let mut owner = Instance { entry, instance, debug: None, messages };
        if validate {
            let loader = ash::ext::debug_utils::Instance::new(&owner.entry, &owner.instance);
            let info = messenger_create_info(user_data);
            // SAFETY: the instance is live; the callback's user data outlives the messenger.
            let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }.vk("vkCreateDebugUtilsMessengerEXT")?;
            owner.debug = Some((loader, messenger));
        }
        Ok(owner)
    }

    /// Whether validation messages reach `messages`.
    pub fn validating(&self) -> bool {
        self.debug.is_some()
    }

    pub fn messages(&self) -> &Arc<MessageCounter> {
        &self.messages
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the owner of the instance goes last: every device made from it is gone.
        unsafe {
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

fn messenger_create_info<'a>(user_data: *mut c_void) -> vk::DebugUtilsMessengerCreateInfoEXT<'a> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::INFO,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
        .user_data(user_data)
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes a valid callback struct for the duration of the call, its
    // strings null or NUL-terminated.
    let text = |p: *const std::ffi::c_char| unsafe { (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned()) };
    // SAFETY: as above.
    let data = unsafe { data.as_ref() };
    let message = data.and_then(|d| text(d.p_message)).unwrap_or_default();
    let name = data.and_then(|d| text(d.p_message_id_name)).unwrap_or_default();
    // SAFETY: user_data is the Arc<MessageCounter> held by the Instance (or by the
    // instance set-up), which outlives the messenger.
    let counter = unsafe { (user_data as *const MessageCounter).as_ref() };
    let counted = severity.intersects(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING);
    if name.contains("BestPractices-") {
        log::debug!("[best practices] {message}");
        if let Some(counter) = counter {
            counter.advise(&name);
        }
    } else if counted {
        log::error!("[validation {kind:?} {severity:?}] {message}");
        if let Some(counter) = counter {
            counter.bump();
        }
    } else {
        log::debug!("[vulkan {kind:?}] {message}");
    }
    vk::FALSE
}
