//! The lit views: the sun's direct light on a floor is its irradiance over pi where the
//! shadow map says it is seen and nothing where it is not; the lit view is the direct light
//! plus the sky times each pixel's own AO (raised to its power), on every pixel, in every
//! mode and backend, at odd sizes, poisoned first; and what cannot be lit is refused.

mod common;

use common::*;
use deinterleaved_ssao::renderer::light::display;
use deinterleaved_ssao::renderer::{Light, LitView, Renderer, View};
use deinterleaved_ssao::scene::{self, LoadOptions};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Estimator, Mode};
use glam::Vec3;

const SIZE: (u32, u32) = (321, 183);

/// The project's scene, every surface glTF's default white (the tests' light arithmetic).
fn white_scene() -> scene::Scene {
    let mut scene = default_scene();
    scene.materials.iter_mut().for_each(|m| *m = scene::Material::default());
    scene
}

fn lit_renderer(gpu: &std::sync::Arc<deinterleaved_ssao::vk::Gpu>, desc: &AoDesc) -> (Renderer, scene::Scene) {
    let scene = white_scene();
    let mut r = Renderer::new(gpu, &scene, desc).expect("renderer");
    r.light(&scene).expect("the lit views");
    (r, scene)
}

#[test]
fn the_sun_overhead_lights_the_floor_by_its_irradiance_over_pi_and_shadows_under_things() {
    with_gpu(|gpu| {
        let (r, scene) = lit_renderer(gpu, &Renderer::default_desc(SIZE.0, SIZE.1));
        let mut frame = settings(Mode::Deinterleaved, scene.default_camera(), AoParams::default());
        frame.show(View::Lit(LitView::Direct));
        frame.light = Light { sun_direction: Vec3::Y, sun: Vec3::splat(3.0), sky: Vec3::ZERO, exposure: 1.0 };
        r.render(&frame).expect("render");
        let out = read_rgba8(&r, r.output());
        // Every surface glTF's default white: an upward face in the sun
        // returns 3 / pi; a vertical one, or one in shadow, nothing; the background is the
        // (black) sky.
        let lit = display(3.0 / std::f32::consts::PI);
        let (mut sunlit, mut dark, mut between) = (0, 0, 0);
        for p in &out.data {
            assert!(p[0] == p[1] && p[1] == p[2], "a white scene under a white sun is grey, not {p:?}");
            match p[0] {
                v if v.abs_diff(lit) <= 1 => sunlit += 1,
                v if v <= 1 => dark += 1,
                _ => between += 1,
            }
        }
        let n = out.data.len();
        println!("sunlit {sunlit}, dark {dark}, between (shadow edges) {between} of {n}; lit value {lit}");
        assert!(sunlit > n / 4, "too few pixels in the sun");
        assert!(dark > n / 10, "too few pixels in shadow or facing away");
        assert!(between < n / 50, "{between} pixels are neither lit nor dark: more than the shadows' edges");
    });
}

#[test]
fn the_lit_view_is_the_sky_times_each_pixels_ao_in_every_mode_and_backend() {
    with_gpu(|gpu| {
        let (r, scene) = lit_renderer(gpu, &Renderer::default_desc(SIZE.0, SIZE.1));
        let sky = 0.6;
        for estimator in [Estimator::Disk, Estimator::Gtao] {
            for mode in [Mode::Full, Mode::Deinterleaved] {
                for backend in [Backend::Raster, Backend::FusedCompute] {
                    let params = AoParams { power: 1.7, ..AoParams::preset(estimator) };
                    let mut frame = settings(mode, scene.default_camera(), params.clone());
                    frame.ao.backend = backend;
                    frame.show(View::Lit(LitView::Lit));
                    // No sun: what remains is the sky on the (white) albedo, darkened by the AO.
                    frame.light = Light { sun: Vec3::ZERO, sky: Vec3::splat(sky), ..Light::default() };
                    r.render(&frame).expect("render");
                    let out = read_rgba8(&r, r.output());
                    let ao = r.read_final_ao(0, params.power).expect("final AO");
                    let view_z = read_f32(&r, r.targets().full.view_z(), 0);
                    let mut worst = 0;
                    for ((p, a), z) in out.data.iter().zip(&ao).zip(&view_z.data) {
                        // Where nothing was drawn, the sky itself.
                        let want = if z.is_finite() && *z < 1e20 { display(sky * a) } else { display(sky) };
                        worst = worst.max(p[0].abs_diff(want));
                    }
                    println!("{} {} {}: worst difference {worst}/255", estimator.name(), mode.name(), backend.name());
                    assert!(worst <= 2, "{} {} {}: a pixel differs by {worst}/255", estimator.name(), mode.name(), backend.name());
                }
            }
        }
    });
}

#[test]
fn what_cannot_be_lit_is_refused_with_a_reason() {
    with_gpu(|gpu| {
        let scene = default_scene();
        let msaa = AoDesc { samples: 4, ..Renderer::default_desc(SIZE.0, SIZE.1) };
        let mut r = Renderer::new(gpu, &scene, &msaa).expect("renderer");
        let e = r.light(&scene).expect_err("MSAA lit views");
        assert!(e.to_string().contains("one sample"), "{e}");
        let r = Renderer::new(gpu, &scene, &Renderer::default_desc(SIZE.0, SIZE.1)).expect("renderer");
        let mut frame = settings(Mode::Deinterleaved, scene.default_camera(), AoParams::default());
        frame.show(View::Lit(LitView::Lit));
        let e = r.render(&frame).expect_err("a lit view without the lit views");
        assert!(e.to_string().contains("Renderer::light"), "{e}");
        let (r, _) = lit_renderer(gpu, &Renderer::default_desc(SIZE.0, SIZE.1));
        frame.light.exposure = f32::NAN;
        let e = r.render(&frame).expect_err("a NaN exposure");
        assert!(e.to_string().contains("exposure"), "{e}");
    });
}

#[test]
fn a_missing_texture_is_named_and_a_look_at_the_ao_does_not_read_it() {
    let dir = temp_dir("lit-missing-texture");
    let source = scene::default_scene_path();
    let mut gltf: serde_json::Value = serde_json::from_slice(&std::fs::read(&source).expect("scene")).expect("json");
    std::fs::copy(source.with_file_name("colonnade.bin"), dir.join("colonnade.bin")).expect("copy");
    gltf["images"] = serde_json::json!([{ "uri": "missing-stone.png" }]);
    gltf["textures"] = serde_json::json!([{ "source": 0 }]);
    gltf["materials"] = serde_json::json!([{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }]);
    for mesh in gltf["meshes"].as_array_mut().expect("meshes") {
        mesh["primitives"][0]["material"] = serde_json::json!(0);
    }
    let path = dir.join("colonnade.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).expect("json")).expect("write");
    let textured = LoadOptions { textures: true, ..Default::default() };
    let e = scene::load_with(&path, &textured).err().expect("a missing texture");
    assert!(e.to_string().contains("missing-stone.png"), "{e}");
    let plain = scene::load_with(&path, &LoadOptions::default()).expect("the AO needs no texture");
    assert_eq!(plain.scene.materials.len(), 2, "the glTF's material and the default");
    assert!(plain.scene.textures.is_empty());
}

/// A masked material's base colour texture is read whatever the options say (every depth
/// pass cuts the surface out by it), with glTF's default cutoff of 0.5 where the file gives
/// none; a cutoff that is not a number is refused by name.
#[test]
fn a_masked_material_is_read_with_its_texture_even_for_the_ao_alone() {
    let dir = temp_dir("lit-masked-material");
    let source = scene::default_scene_path();
    let mut gltf: serde_json::Value = serde_json::from_slice(&std::fs::read(&source).expect("scene")).expect("json");
    std::fs::copy(source.with_file_name("colonnade.bin"), dir.join("colonnade.bin")).expect("copy");
    image::RgbaImage::from_fn(4, 2, |x, _| image::Rgba([255, 255, 255, if x % 2 == 0 { 255 } else { 0 }]))
        .save(dir.join("leaves.png"))
        .expect("png");
    gltf["images"] = serde_json::json!([{ "uri": "leaves.png" }]);
    gltf["textures"] = serde_json::json!([{ "source": 0 }]);
    gltf["materials"] = serde_json::json!([
        { "alphaMode": "MASK", "doubleSided": true, "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } },
        { "alphaMode": "BLEND", "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } },
    ]);
    for (i, mesh) in gltf["meshes"].as_array_mut().expect("meshes").iter_mut().enumerate() {
        mesh["primitives"][0]["material"] = serde_json::json!(i % 2);
    }
    let path = dir.join("colonnade.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).expect("json")).expect("write");
    let plain = scene::load_with(&path, &LoadOptions::default()).expect("a masked scene");
    let s = &plain.scene;
    assert_eq!(s.textures.len(), 1, "the masked material's texture, once");
    assert_eq!((s.textures[0].width, s.textures[0].height), (4, 2));
    assert_eq!((s.materials[0].alpha_cutoff, s.materials[0].double_sided, s.materials[0].base_texture), (Some(0.5), true, Some(0)));
    assert!(s.materials[0].masked() && !s.materials[1].masked());
    assert_eq!(s.materials[1].base_texture, None, "a blended surface's texture is the lit views' alone");
    gltf["materials"][0]["alphaCutoff"] = serde_json::json!(-1.0);
    std::fs::write(&path, serde_json::to_vec(&gltf).expect("json")).expect("write");
    let e = scene::load_with(&path, &LoadOptions::default()).err().expect("a negative cutoff");
    assert!(e.to_string().contains("alphaCutoff"), "{e}");
}

#[test]
fn sibenik_loads_its_textures_with_their_mip_chains() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let loaded = scene::load_with(&path, &LoadOptions { textures: true, ..Default::default() }).expect("Sibenik");
    let s = &loaded.scene;
    assert_eq!(s.textures.len(), 3);
    for t in &s.textures {
        let levels = 32 - t.width.max(t.height).leading_zeros();
        assert_eq!(t.levels.len() as u32, levels, "{}", t.name);
        assert_eq!(t.levels[0].len() as u32, t.width * t.height * 4);
        assert_eq!(t.levels.last().map(Vec::len), Some(4));
    }
    assert_eq!(s.materials.len(), 19, "18 of its own and glTF's default");
    assert_eq!(s.materials.iter().filter(|m| m.blend).count(), 1, "the glass");
    assert_eq!(s.draw_materials.len(), s.draws.len());
}

/// The bounce the bitmask gathers, in the full-resolution twin and deinterleaved (the
/// radiance in its layers, a pass per layer), is the CPU mirror's from the same radiance,
/// depth and constants on every pixel, at an odd size, poisoned first; and its AO is the
/// AO pass's own.
#[test]
fn the_gathered_bounce_is_the_cpu_mirrors_in_either_layout() {
    with_gpu(|gpu| {
        let scene = default_scene();
        let desc = AoDesc { indirect: true, ..Renderer::default_desc(SIZE.0, SIZE.1) }.with_everything();
        let mut r = Renderer::new(gpu, &scene, &desc).expect("renderer");
        r.light(&scene).expect("the lit views");
        for mode in [Mode::Full, Mode::Deinterleaved] {
            let params = AoParams { blur: false, ..AoParams::preset(Estimator::Bitmask) };
            let mut frame = settings(mode, scene.default_camera(), params.clone());
            frame.show(View::Lit(LitView::Indirect));
            r.render(&frame).expect("render");
            let got = read_rgb16f(&r, r.indirect().expect("the bounce"));
            let radiance = read_rgb16f(&r, r.radiance().expect("the radiance"));
            let view_z = read_f32(&r, r.targets().full.view_z(), 0);
            let c = r.constants(&frame);
            let want = deinterleaved_ssao::ssao::reference::indirect(mode, (&view_z, None), &c, &radiance);
            let (mut worst, mut sum, mut over, mut lit) = (0.0f32, 0.0f32, 0, 0);
            for (g, w) in got.data.iter().zip(&want.data) {
                assert!(g.is_finite(), "{}: an unwritten (poisoned) texel", mode.name());
                // Relative to the pixel's light, at least to a twentieth.
                let e = (*g - *w).abs().max_element() / w.max_element().max(0.05);
                (worst, sum, over) = (worst.max(e), sum + e, over + usize::from(e > 1e-2));
                lit += usize::from(w.max_element() > 0.01);
            }
            let n = got.data.len();
            let mean = sum / n as f32;
            println!(
                "{}: relative difference mean {mean:.2e}, worst {worst:.2e}, {over} pixels over 1%; {lit} of {n} gather light",
                mode.name()
            );
            assert!(lit > n / 10, "{}: too few pixels gather any light ({lit})", mode.name());
            // As the AO's check allows: a sample's sector edge may round the other way on
            // the GPU (one sector of one sample: a few percent of a pixel's light).
            assert!(mean < 1e-4, "{}: the bounce differs from the mirror's by {mean} on average (relative)", mode.name());
            assert!(over * 1000 < n, "{}: {over} pixels differ from the mirror's by more than 1%", mode.name());
            assert!(worst < 0.1, "{}: a pixel's bounce differs from the mirror's by {worst} (relative)", mode.name());
            // The AO of the gathering pass is the AO pass's.
            let gathered_ao = r.read_final_ao(0, 1.0).expect("AO");
            frame.show(View::Lit(LitView::Direct));
            r.render(&frame).expect("render");
            assert_eq!(gathered_ao, r.read_final_ao(0, 1.0).expect("AO"), "{}: the gathering pass's AO", mode.name());
        }
        // GTAO's lit view goes without the bounce; its indirect view is refused, naming why.
        let mut frame = settings(Mode::Deinterleaved, scene.default_camera(), AoParams::preset(Estimator::Gtao));
        frame.show(View::Lit(LitView::Lit));
        r.render(&frame).expect("GTAO's lit view, no bounce");
        frame.show(View::Lit(LitView::Indirect));
        let e = r.render(&frame).expect_err("GTAO gathers nothing");
        assert!(e.to_string().contains("bitmask"), "{e}");
    });
}
