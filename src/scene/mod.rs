//! Scenes: glTF loading (every node of the default scene, transforms baked into world
//! space), the camera, and the generator of the project's own default scene.

mod accessor;
pub mod animation;
pub mod camera;
pub mod files;
pub mod generate;
pub mod light;
pub mod load;
pub mod material;

pub use camera::Camera;
pub use animation::Animation;
pub use light::Light;
pub use load::{load, load_with, DrawRange, LoadOptions, Loaded, Scene};
pub use material::{Material, Texture};

/// The project's default scene, relative to the crate root.
pub const DEFAULT_SCENE: &str = "scenes/colonnade.gltf";

/// The default scene's path: beside the executable's crate when run from a checkout.
pub fn default_scene_path() -> std::path::PathBuf {
    let here = std::path::Path::new(DEFAULT_SCENE);
    if here.exists() {
        return here.to_path_buf();
    }
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENE)
}
