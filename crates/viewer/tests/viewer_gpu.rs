//! Image tests of the viewer's renderer. They need a GPU adapter (Mesa's lavapipe will do:
//! `WGPU_BACKEND=vulkan`; so will llvmpipe through GL: `WGPU_BACKEND=gl`), so they sit behind
//! the `gpu-snapshots` feature:
//!
//! ```text
//! cargo test -p viewer --features gpu-snapshots --test viewer_gpu
//! UPDATE_SNAPSHOTS=1 cargo test -p viewer --features gpu-snapshots --test viewer_gpu   # accept new images
//! ```
//!
//! Snapshots live in `crates/viewer/tests/snapshots/`; a failing comparison writes the new image
//! and a diff next to the old one. The same reference images serve Vulkan and GL: the two
//! rasterise the same triangles with the same shaders and differ only in a few edge pixels
//! (measured: 3 to 21 pixels of a 1448 × 724 contact sheet differ by more than 1 %), which
//! [`options`] allows for.
#![cfg(feature = "gpu-snapshots")]

use std::time::Instant;

use bake::glb::{Animation, Document, Node, Track};
use bake::scene::LoadedScene;
use eframe::egui;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use glam::{Quat, Vec3};
use viewer::app::preview::scene_document;

use viewer::render::offscreen::{Offscreen, render_contact_sheet};
use viewer::render::{Extras, OrbitCamera, SceneModel, View};

/// A box of `size` m centred on the origin, as the bake renders one (material 0).
fn box_mesh(name: &str, size: [f64; 3]) -> bake::glb::Mesh {
    let closed = blast_core::mesh::Mesh::cuboid(glam::DVec3::from_array(size)).unwrap();
    bake::pipeline::flat_render_mesh(name, &closed, 0)
}

/// The bake's material `name`.
fn material(name: &str) -> bake::glb::Material {
    bake::pipeline::material(name).unwrap()
}

/// The app in Blast mode, 1100 × 700, with the scene renderer installed on the test device.
fn blast_app() -> Harness<'static, viewer::app::ViewerApp> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        eframe::egui_wgpu::RendererOptions::PREDICTABLE,
    );
    viewer::render::egui_glue::install(&render_state, 1).expect("the renderer installs");
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let settings = viewer::app::Settings {
        mode: viewer::app::Mode::Blast,
        ..Default::default()
    };
    let mut app = viewer::app::ViewerApp::new(settings);
    app.gpu = true;
    Harness::builder()
        .with_size([1100.0, 700.0])
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut viewer::app::ViewerApp| app.ui(ui), app)
}

/// Software rasterisers (and Vulkan against GL on the same one) differ in the last bit of a few
/// edge pixels: a pixel fails when its colour differs by more than `threshold` (egui_kittest's
/// perceptual distance), and at most 400 may fail (0.1 % of the app's 1100 × 700 snapshot).
fn options() -> SnapshotOptions {
    SnapshotOptions::new().threshold(2.0).max_failed_pixels(400)
}

fn window_scene() -> (Document, Vec<(Vec3, f32)>) {
    let s = LoadedScene::open("window").unwrap();
    let charges = s
        .scene
        .charges
        .iter()
        .map(|c| {
            (
                Vec3::new(
                    c.position[0] as f32,
                    c.position[1] as f32,
                    c.position[2] as f32,
                ),
                0.053,
            )
        })
        .collect();
    (scene_document(&s).unwrap(), charges)
}

#[test]
fn the_window_scene_renders_front_and_side() {
    let gpu = Offscreen::new().expect("a GPU adapter (lavapipe: WGPU_BACKEND=vulkan)");
    eprintln!("adapter: {}", gpu.adapter);
    let (doc, charges) = window_scene();
    let model = SceneModel::from_document(
        &doc,
        &Extras {
            charges,
            ground: true,
        },
    );
    let scene = gpu.upload(&model).unwrap();
    let target = gpu.target([480, 320]);
    let mut nodes = Vec::new();
    model.pose_at(0.0, None, &mut nodes);
    for (name, view) in [("window_front", View::Front), ("window_side", View::Side)] {
        let img = gpu
            .render_image(
                &target,
                &scene,
                &nodes,
                &OrbitCamera::framing(model.bounds, view),
            )
            .unwrap();
        egui_kittest::image_snapshot_options(&img, name, &options());
    }
}

/// Glass is see-through head on and reflective at grazing angles: a red brick behind a pane
/// stays red through it, and the pane's own pixels over the dark background are lighter where
/// the view grazes.
#[test]
fn glass_is_transparent_head_on() {
    let gpu = Offscreen::new().unwrap();
    let mut doc = Document {
        meshes: vec![
            box_mesh("brick", [0.6, 0.6, 0.2]),
            box_mesh("pane", [1.5, 1.5, 0.01]),
        ],
        materials: vec![material("brick"), material("glass")],
        ..Default::default()
    };
    doc.meshes[1].primitives[0].material = 1;
    doc.nodes.push(Node {
        name: "brick".into(),
        mesh: Some(0),
        translation: [0.0, 0.0, -0.5],
        rotation: [0.0, 0.0, 0.0, 1.0],
    });
    doc.nodes.push(Node {
        name: "pane".into(),
        mesh: Some(1),
        translation: [0.0, 0.0, 0.0],
        rotation: [0.0, 0.0, 0.0, 1.0],
    });
    let model = SceneModel::from_document(&doc, &Extras::default());
    let scene = gpu.upload(&model).unwrap();
    let target = gpu.target([200, 200]);
    let camera = OrbitCamera {
        target: [0.0; 3],
        yaw: 0.0,
        pitch: 0.0,
        distance: 3.0,
        fov_y: 40f32.to_radians(),
    };
    let mut nodes = Vec::new();
    model.pose_at(0.0, None, &mut nodes);
    let with_glass = gpu.render_image(&target, &scene, &nodes, &camera).unwrap();
    // The same view without the pane (moved far away).
    nodes[1].translation = [100.0, 0.0, 0.0, 1.0];
    let without = gpu.render_image(&target, &scene, &nodes, &camera).unwrap();
    let centre = |img: &image::RgbaImage| img.get_pixel(100, 100).0;
    let (a, b) = (centre(&with_glass), centre(&without));
    assert!(b[0] > b[2] + 40, "the brick is red: {b:?}");
    assert!(
        a[0] > a[2] + 20,
        "the brick stays red through the glass: {a:?}"
    );
    // The pane shows over the background (not invisible, not opaque).
    let bg_with = with_glass.get_pixel(45, 100).0;
    let bg_without = without.get_pixel(45, 100).0;
    assert_ne!(
        bg_with, bg_without,
        "the glass is visible over the background"
    );
    // The material's alpha is honoured: a more opaque glass hides more of the brick.
    let mut opaque_doc = doc.clone();
    opaque_doc.materials[1].base_color[3] = 0.85;
    let model = SceneModel::from_document(&opaque_doc, &Extras::default());
    let denser = gpu.upload(&model).unwrap();
    let mut nodes = Vec::new();
    model.pose_at(0.0, None, &mut nodes);
    let c = centre(&gpu.render_image(&target, &denser, &nodes, &camera).unwrap());
    let redness = |p: [u8; 4]| i32::from(p[0]) - i32::from(p[2]);
    assert!(
        redness(c) + 10 < redness(a),
        "alpha 0.85 glass hides more of the brick than alpha {}: {c:?} vs {a:?}",
        doc.materials[1].base_color[3]
    );
}

fn moving_shards(n: usize) -> Document {
    let side = (n as f32).sqrt().ceil() as usize;
    let mut doc = Document {
        materials: vec![material("glass"), material("brick")],
        ..Default::default()
    };
    let times: Vec<f32> = (0..=30).map(|i| i as f32 / 30.0 * 0.5).collect();
    let mut anim = Animation {
        name: "blast".into(),
        times: times.clone(),
        tracks: Vec::new(),
    };
    let cell = 1.0 / side as f32;
    for i in 0..n {
        let (r, c) = (i / side, i % side);
        // Each shard its own mesh, as a fractured pane's are.
        let mut m = box_mesh(
            &format!("shard-{i}"),
            [f64::from(cell * 0.9), f64::from(cell * 0.9), 0.006],
        );
        // Both materials on every shard: glass faces and interior sides.
        let idx = m.primitives[0].indices.clone();
        m.primitives[0].indices = idx[..24].to_vec();
        m.primitives[0].material = 0;
        m.primitives.push(bake::glb::Primitive {
            indices: idx[24..].to_vec(),
            material: 1,
        });
        doc.meshes.push(m);
        let p = Vec3::new(c as f32 * cell - 0.5, r as f32 * cell + 0.5, 0.0);
        doc.nodes.push(Node {
            name: format!("shard-{i}"),
            mesh: Some(i),
            translation: p.to_array(),
            rotation: [0.0, 0.0, 0.0, 1.0],
        });
        let v = Vec3::new((p.x) * 2.0, 1.0, -4.0 - (i % 7) as f32);
        let w = Vec3::new(1.0 + (i % 3) as f32, 2.0, 0.5) * 6.0;
        anim.tracks.push(Track {
            node: i,
            translations: times
                .iter()
                .map(|&t| (p + v * t + Vec3::new(0.0, -4.9 * t * t, 0.0)).to_array())
                .collect(),
            rotations: times
                .iter()
                .map(|&t| Quat::from_scaled_axis(w * t).to_array())
                .collect(),
        });
    }
    doc.animations.push(anim);
    doc
}

#[test]
fn the_contact_sheet_tiles_six_frames_of_the_animation() {
    let doc = moving_shards(64);
    let times = bake::sheet::sheet_times(&doc, 6);
    let sheet = render_contact_sheet(
        &doc,
        &[([0.0, 1.0, 3.0], 0.05)],
        &times,
        View::Side,
        [240, 160],
    )
    .unwrap();
    assert_eq!(
        (sheet.width(), sheet.height()),
        (3 * 240 + 2 * 4, 2 * 160 + 4)
    );
    let tile = |i: u32| {
        image::imageops::crop_imm(&sheet, (i % 3) * 244, (i / 3) * 164, 240, 160).to_image()
    };
    assert_ne!(
        tile(0),
        tile(5),
        "the shards moved between the first and the last frame"
    );
    // Framed close, the shards' outlines cover more of the sheet, and GL and Vulkan rasterise
    // lines a pixel apart here and there: 559 of its 236,000 pixels differed between them.
    egui_kittest::image_snapshot_options(
        &sheet,
        "contact_sheet_side",
        &options().max_failed_pixels(1200),
    );
    let e = render_contact_sheet(&doc, &[], &[], View::Front, [240, 160]).unwrap_err();
    assert!(e.to_string().contains("frame count"), "{e}");
    let e = render_contact_sheet(&doc, &[], &[f32::NAN], View::Front, [240, 160]).unwrap_err();
    assert!(e.to_string().contains("frame time"), "{e}");
}

/// The whole app in Blast mode, drawn by egui's wgpu renderer with the paint callback.
#[test]
fn the_app_draws_the_scene_through_the_paint_callback() {
    let mut h = blast_app();
    h.run_ok();
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    // Mask the frame-time readout, which changes from run to run.
    h.mask(egui::Rect::from_min_size(
        egui::pos2(900.0, 670.0),
        egui::vec2(200.0, 30.0),
    ));
    h.snapshot_options("app_blast_mode", &options());
}

/// After Simulate, the plots show the pulses the loader integrated on the selected
/// body (by default the first loaded shard): its net force and one panel's pressure, with the
/// impulse it received.
#[test]
fn the_pulse_plots_show_the_simulated_pulses() {
    let mut h = blast_app();
    h.run_ok();
    let scene = h
        .state()
        .blast
        .tuned_scene()
        .expect("the window scene is loaded");
    let sim = viewer::app::blast_mode::simulate(&scene, |_| {}).unwrap();
    h.state_mut().blast.show_simulation(sim);
    h.state_mut().blast.playing = false;
    h.run_ok();
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    h.get_by_label_contains("strikes on");
    h.get_by_label_contains("N·s");
    h.mask(egui::Rect::from_min_size(
        egui::pos2(900.0, 670.0),
        egui::vec2(200.0, 30.0),
    ));
    h.snapshot_options("app_blast_pulses", &options());
}

/// Where the adapter refuses something, the renderer returns its reason as one
/// line instead of letting wgpu's default error handler panic (what `create_texture` with view
/// formats did on GL).
#[test]
fn a_refused_wgpu_call_is_an_error_not_a_panic() {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        eframe::egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let device = &render_state.device;
    let too_big = device.limits().max_texture_dimension_2d + 1;
    let e = viewer::render::checked(device, "a test texture", || {
        device.create_texture(&eframe::wgpu::TextureDescriptor {
            label: None,
            size: eframe::wgpu::Extent3d {
                width: too_big,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: eframe::wgpu::TextureDimension::D2,
            format: eframe::wgpu::TextureFormat::Rgba8Unorm,
            usage: eframe::wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
    })
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("a test texture") && !text.contains('\n'),
        "one line naming the step: {text}"
    );
    // The renderer itself installs within the device's (on GL: WebGL2's) limits.
    viewer::render::egui_glue::install(&render_state, 1).unwrap();
}

/// Frame times with many fragments, printed for the README (not asserted: a floor on lavapipe).
#[test]
fn frame_times_with_many_fragments() {
    let gpu = Offscreen::new().unwrap();
    for n in [1, 1_000, 10_000] {
        let doc = moving_shards(n);
        let model = SceneModel::from_document(
            &doc,
            &Extras {
                charges: vec![(Vec3::new(0.0, 1.0, 3.0), 0.05)],
                ground: true,
            },
        );
        let scene = gpu.upload(&model).unwrap();
        let target = gpu.target([1280, 720]);
        let camera = OrbitCamera::framing(model.bounds, View::Perspective);
        let mut nodes = Vec::new();
        let frames = 20;
        let mut pose_s = 0.0;
        // Warm up: the first frames compile shaders (lavapipe JITs them) and touch the buffers.
        model.pose_at(0.0, None, &mut nodes);
        for _ in 0..3 {
            gpu.render(&target, &scene, &nodes, &camera).unwrap();
        }
        let start = Instant::now();
        for f in 0..frames {
            let t0 = Instant::now();
            model.pose_at(0.5 * f as f32 / frames as f32, None, &mut nodes);
            pose_s += t0.elapsed().as_secs_f64();
            gpu.render(&target, &scene, &nodes, &camera).unwrap();
        }
        let per = start.elapsed().as_secs_f64() / f64::from(frames);
        eprintln!(
            "FRAME TIME {n} fragments, 1280x720, {}x MSAA, {} draw calls, {} triangles, {} outline lines on {}: {:.1} ms/frame ({:.0} fps), of which CPU posing {:.2} ms",
            gpu.samples(),
            scene.draw_calls(),
            model.triangles(),
            model
                .outlines
                .iter()
                .map(|b| b.indices.len() / 2)
                .sum::<usize>(),
            gpu.adapter,
            per * 1e3,
            1.0 / per,
            pose_s / f64::from(frames) * 1e3
        );
    }
}

/// Fracture mode: fragments tinted, cracks dark on light, the origin marked.
#[test]
fn the_fracture_mode_draws_the_pattern() {
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::new();
    let app = viewer::app::ViewerApp::new(viewer::app::Settings::default());
    let mut h = Harness::builder()
        .with_size([1100.0, 700.0])
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut viewer::app::ViewerApp| app.ui(ui), app);
    let deadline = Instant::now() + std::time::Duration::from_secs(60);
    while h.state().fracture.pattern.is_none() || h.state().fracture.busy() {
        assert!(Instant::now() < deadline, "no pattern grew");
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.step();
    }
    h.run_ok();
    // Mask the timings (growth time, frame time), which change from run to run.
    h.mask(egui::Rect::from_min_size(
        egui::pos2(0.0, 500.0),
        egui::vec2(330.0, 200.0),
    ));
    h.mask(egui::Rect::from_min_size(
        egui::pos2(0.0, 670.0),
        egui::vec2(1100.0, 30.0),
    ));
    h.snapshot_options("app_fracture_mode", &options());
}

/// The fraction of pixels that differ by more than 8 of 255 in some channel between two
/// same-sized images, leaving out the top-left `mask` (the tiles' time labels, which differ
/// by design).
fn changed_fraction(a: &image::RgbaImage, b: &image::RgbaImage, mask: [u32; 2]) -> f64 {
    let mut changed = 0usize;
    let mut counted = 0usize;
    for (x, y, p) in a.enumerate_pixels() {
        if x < mask[0] && y < mask[1] {
            continue;
        }
        counted += 1;
        let q = b.get_pixel(x, y);
        if p.0.iter().zip(q.0).any(|(&u, v)| u.abs_diff(v) > 8) {
            changed += 1;
        }
    }
    changed as f64 / counted as f64
}

/// A baked document and its charge markers.
type Bake = (Document, Vec<([f32; 3], f32)>);

/// The built-in scene `name` baked with its own settings, and its charge markers: baked once
/// for all the tests that draw it.
fn baked(name: &str) -> &'static Bake {
    use std::collections::BTreeMap;
    use std::sync::{Mutex, OnceLock};
    static BAKED: OnceLock<Mutex<BTreeMap<String, &'static Bake>>> = OnceLock::new();
    let mut all = BAKED.get_or_init(Default::default).lock().unwrap();
    all.entry(name.to_string()).or_insert_with(|| {
        let scene = LoadedScene::open(name).unwrap();
        let baked = bake::simulate(&scene, &bake::Overrides::default(), |_| {}).unwrap();
        Box::leak(Box::new((
            baked.to_document(),
            bake::sheet::charge_markers(&scene),
        )))
    })
}

/// A contact sheet shows what happens: with its default times (chosen by the motion) and a
/// camera fitted to the moving bodies in each tile, at least 3 % of a tile's pixels change from
/// one tile to the next, for the default window and the brick wall, from the front (the room)
/// and the side, at the bake's tile size. (With equal steps over the animation and one camera
/// framing every body at every time, 0.24 % of a side tile of the window changed between the
/// first and the last tile, and the tiles after the first showed the pile only.) The sheets
/// are written to `target/viewer-ci/` for a look.
#[test]
fn every_tile_of_a_sheet_shows_something_new() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/viewer-ci");
    std::fs::create_dir_all(&dir).unwrap();
    let tile = [480u32, 360];
    let t0 = Instant::now();
    for name in ["window", "brick-wall"] {
        let (doc, charges) = baked(name);
        let times = bake::sheet::sheet_times(doc, 6);
        for view in [View::Front, View::Side] {
            let tiles =
                viewer::render::offscreen::render_tiles(doc, charges, &times, view, tile).unwrap();
            let changes: Vec<f64> = tiles
                .windows(2)
                .map(|w| changed_fraction(&w[0], &w[1], [0, 0]))
                .collect();
            eprintln!(
                "TILE CHANGE {name} {}: {} % between consecutive tiles at {:?} ms",
                view.name(),
                changes
                    .iter()
                    .map(|f| format!("{:.1}", f * 100.0))
                    .collect::<Vec<_>>()
                    .join(", "),
                times.iter().map(|t| (t * 1e3).round()).collect::<Vec<_>>()
            );
            for (i, f) in changes.iter().enumerate() {
                assert!(
                    *f >= 0.03,
                    "{name} {}: tiles {i} and {} differ in {:.2} % of their pixels, expected 3 %",
                    view.name(),
                    i + 1,
                    f * 100.0
                );
            }
            let sheet = render_contact_sheet(doc, charges, &times, view, tile).unwrap();
            sheet
                .save(dir.join(format!("sheet-{name}-{}.png", view.name())))
                .unwrap();
        }
    }
    eprintln!("eight sheets in {:.1} s", t0.elapsed().as_secs_f64());
}

/// `bake-gpu --clip`: the default window as a GIF 640 pixels wide, 25 frames a second, slowed
/// to 1/40 of real time at the strike and in real time a second later (each frame's time step
/// read back from the file's own delays and the times it was drawn at), under 8 MB, and the
/// same bytes when drawn twice.
#[test]
fn the_clip_slows_the_blast_down_and_is_the_same_twice() {
    let (doc, charges) = baked("window");
    let times = bake::sheet::clip_times(doc, 1000);
    let t0 = Instant::now();
    let gif = viewer::render::offscreen::render_clip(doc, charges, &times, View::Front, [640, 360])
        .unwrap();
    let took = t0.elapsed().as_secs_f64();
    let again =
        viewer::render::offscreen::render_clip(doc, charges, &times, View::Front, [640, 360])
            .unwrap();
    eprintln!(
        "CLIP window: {} frames, {:.2} MB, drawn in {took:.1} s",
        times.len(),
        gif.len() as f64 / 1e6
    );
    assert!(gif == again, "the same bytes twice");
    assert!(gif.len() <= 8_000_000, "{} bytes", gif.len());
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(gif.as_slice()).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (640, 360));
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 4, "25 frames a second");
        frames += 1;
    }
    assert_eq!(frames, times.len());
    let motion = bake::sheet::Motion::of(doc);
    let steps: Vec<f32> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let first = steps.iter().position(|&s| s > 0.0).unwrap();
    assert_eq!(
        times[first], motion.still,
        "slow motion starts at the strike"
    );
    assert!(
        (steps[first] * 25.0 - 1.0 / 40.0).abs() < 1e-4,
        "{}",
        steps[first]
    );
    let late = times.iter().position(|&t| t > motion.still + 1.0).unwrap();
    assert!((steps[late] * 25.0 - 1.0).abs() < 1e-3, "{}", steps[late]);
    assert_eq!(*times.last().unwrap(), motion.end);
}
