//! The viewer driven through its AccessKit labels with `egui_kittest`, no window, no GPU.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui;
use egui::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use viewer::app::{Mode, Settings, ViewerApp};

fn harness(settings: Settings) -> Harness<'static, ViewerApp> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .with_step_dt(1.0 / 30.0)
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui),
            ViewerApp::new(settings),
        )
}

/// Steps the UI until `done` holds (background threads deliver meanwhile), or panics after 30 s.
fn wait_for(h: &mut Harness<'_, ViewerApp>, what: &str, done: impl Fn(&ViewerApp) -> bool) {
    let deadline = Instant::now() + Duration::from_secs(30);
    while !done(h.state()) {
        assert!(
            Instant::now() < deadline,
            "timed out waiting for {what}; status: {}",
            h.state().status
        );
        std::thread::sleep(Duration::from_millis(5));
        h.step();
    }
}

/// A small pattern so debug-build growth takes milliseconds.
fn small_pattern() -> Settings {
    let mut s = Settings::default();
    s.pattern.crack_length = 0.08;
    s.pattern.grid_resolution = 256;
    s
}

#[test]
fn a_slider_change_regrows_the_pattern() {
    let mut h = harness(small_pattern());
    wait_for(&mut h, "the first pattern", |a| {
        a.fracture.pattern.is_some()
    });
    let first = h.state().fracture.pattern.clone().unwrap();
    let first_id = h.state().fracture.pattern_id;
    h.get_by_role_and_label(Role::Slider, "Branch angle between children (°)")
        .set_value_accesskit(60.0);
    h.step();
    assert_eq!(h.state().settings.pattern.branch_angle_deg, 60.0);
    wait_for(&mut h, "the regrown pattern", |a| {
        a.fracture.pattern_id > first_id && !a.fracture.busy()
    });
    let second = h.state().fracture.pattern.clone().unwrap();
    assert_eq!(second.settings.branch_angle_deg, 60.0);
    assert_ne!(
        first.cracks, second.cracks,
        "a different branch angle grows a different pattern"
    );
    // The stats panel shows the new pattern.
    let n = second.fragments.len();
    h.get_by_label(&format!("{n} ({n} closed)"));
}

#[test]
fn play_advances_growth_time_and_step_moves_one_round() {
    let mut s = small_pattern();
    s.growth_speed = 2.0;
    let mut h = harness(s);
    wait_for(&mut h, "the first pattern", |a| {
        a.fracture.pattern.is_some()
    });
    h.run_ok();
    h.get_by_label("Grow").click();
    h.step();
    h.step();
    let t0 = h.state().fracture.playback.t;
    assert!(h.state().fracture.playback.playing);
    for _ in 0..5 {
        h.step();
    }
    let t1 = h.state().fracture.playback.t;
    assert!(t1 > t0, "time advanced while playing: {t0} -> {t1}");
    h.get_by_label("Pause").click();
    h.step();
    let paused = h.state().fracture.playback.t;
    h.step();
    h.step();
    assert_eq!(
        h.state().fracture.playback.t,
        paused,
        "paused time stands still"
    );
    // The period key steps one round.
    h.key_press(egui::Key::Period);
    h.step();
    assert_eq!(h.state().fracture.playback.t, paused.floor() + 1.0);
    // Space plays again.
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().fracture.playback.playing);
}

#[test]
fn a_click_in_the_pane_adds_an_origin() {
    let mut h = harness(small_pattern());
    wait_for(&mut h, "the first pattern", |a| {
        a.fracture.pattern.is_some()
    });
    assert!(h.state().settings.pattern.origins.is_empty());
    let id = h.state().fracture.pattern_id;
    h.get_by_label("Crack pane").click();
    h.step();
    let origins = h.state().settings.pattern.origins.clone();
    assert_eq!(origins.len(), 1, "one origin placed");
    // The click was in the middle of the pane: about (0.5, 0.5) m of a 1 m pane.
    assert!(
        (origins[0][0] - 0.5).abs() < 0.1 && (origins[0][1] - 0.5).abs() < 0.1,
        "{origins:?}"
    );
    wait_for(&mut h, "the pattern with the new origin", |a| {
        a.fracture.pattern_id > id && !a.fracture.busy()
    });
    assert_eq!(
        h.state()
            .fracture
            .pattern
            .as_ref()
            .unwrap()
            .settings
            .origins
            .len(),
        1
    );
}

#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn drop_file(h: &mut Harness<'_, ViewerApp>, path: &Path) {
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(path.to_path_buf())));
    h.step();
    h.step();
}

#[test]
fn a_bad_file_dropped_on_the_window_shows_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(small_pattern());
    for (name, content) in [
        ("broken.glb", &b"not a glTF file"[..]),
        (
            "scene.toml",
            b"[[charges]]\nposition = [0, 0, 0]\nmass = -1\n",
        ),
        ("notes.txt", b"hello"),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        drop_file(&mut h, &path);
        let last = h.state().errors.last().cloned().unwrap_or_default();
        assert!(
            last.contains(name),
            "the error names the file {name}: {last:?}"
        );
        assert!(
            h.query_all_by_label_contains(name).count() >= 1,
            "the error is shown in the window"
        );
    }
    // The app is alive and the errors can be dismissed.
    h.get_by_label("Dismiss errors").click();
    h.step();
    assert!(h.state().errors.is_empty());
}

#[test]
fn a_dropped_animation_plays_back_and_scrubs() {
    use bake::glb::{Animation, Document, Node, Track};
    // One brick of the built-in brick wall, with the bake's mesh and material.
    let wall = bake::scene::LoadedScene::open("brick-wall").unwrap();
    let mut doc: Document = bake::pipeline::rest_document(&wall).unwrap();
    let brick = doc
        .nodes
        .iter()
        .position(|n| n.name.starts_with("brick"))
        .unwrap();
    doc.nodes = vec![Node {
        name: "brick".into(),
        translation: [0.0; 3],
        rotation: [0.0, 0.0, 0.0, 1.0],
        ..doc.nodes[brick].clone()
    }];
    let times: Vec<f32> = (0..=60).map(|i| i as f32 / 60.0).collect();
    let translations = times.iter().map(|&t| [0.0, 0.0, -t]).collect();
    doc.animations.push(Animation {
        name: "blast".into(),
        times: times.clone(),
        tracks: vec![Track {
            node: 0,
            translations,
            rotations: vec![[0.0, 0.0, 0.0, 1.0]; times.len()],
        }],
    });
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("baked.glb");
    std::fs::write(&path, doc.to_glb().unwrap()).unwrap();

    let mut h = harness(small_pattern());
    drop_file(&mut h, &path);
    assert_eq!(h.state().settings.mode, Mode::Blast);
    assert!(h.state().blast.animated, "status: {}", h.state().status);
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    // Loaded files start playing; time advances at the speed slider's rate.
    let t0 = h.state().blast.time;
    for _ in 0..5 {
        h.step();
    }
    assert!(h.state().blast.time > t0, "playing advances time");
    h.get_by_label("Pause").click();
    h.step();
    // Scrub.
    h.get_by_role_and_label(Role::Slider, "Time (s)")
        .set_value_accesskit(0.5);
    h.step();
    assert!(
        (h.state().blast.time - 0.5).abs() < 1e-3,
        "{}",
        h.state().blast.time
    );
    let z = h
        .state()
        .blast
        .model
        .as_ref()
        .unwrap()
        .node_pose(0, h.state().blast.time)
        .0
        .z;
    assert!(
        (z + 0.5).abs() < 1e-3,
        "the brick sits where the animation puts it: {z}"
    );
    h.get_by_label("Step").click();
    h.step();
    assert!((h.state().blast.time - (0.5 + 1.0 / 60.0)).abs() < 1e-3);
    h.get_by_label("Play").click();
    h.step();
    assert!(h.state().blast.playing);
}

#[test]
fn built_in_scenes_load_in_blast_mode_and_settings_round_trip() {
    let mut s = small_pattern();
    s.mode = Mode::Blast;
    let mut h = harness(s);
    h.run_ok();
    assert!(
        h.state().blast.loaded.is_some(),
        "the default scene loads: {:?}",
        h.state().errors
    );
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    h.get_by_label("Side").click();
    h.step();
    let cam = h.state().settings.blast.camera;
    assert!(
        cam.eye().x > cam.target[0] + 0.5,
        "the side view looks from +X"
    );
    // Settings survive serialisation, and unknown or missing fields fall back to defaults.
    let text = serde_json::to_string(&h.state().settings).unwrap();
    let back: Settings = serde_json::from_str(&text).unwrap();
    assert_eq!(back, h.state().settings);
    let partial: Settings = serde_json::from_str(r#"{"growth_speed": 12.0}"#).unwrap();
    assert_eq!(partial.growth_speed, 12.0);
    assert_eq!(partial.pattern, Settings::default().pattern);
}

#[test]
fn simulate_runs_off_the_ui_thread_into_a_timeline() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crate.toml");
    std::fs::write(
        &path,
        "name = \"crate\"\n[[charges]]\nposition = [0.0, 0.5, 2.0]\nmass = 0.5\n\n[[objects]]\nname = \"box\"\nshape = { kind = \"box\", size = [0.3, 0.3, 0.3] }\nposition = [0.0, 0.5, 0.0]\nmaterial = \"wood\"\n\n[simulation]\nduration = 0.2\n",
    )
    .unwrap();
    let mut h = harness(small_pattern());
    drop_file(&mut h, &path);
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    assert!(!h.state().blast.animated, "a scene opens still");
    h.get_by_role_and_label(Role::Slider, "Charge mass (kg)")
        .set_value_accesskit(2.0);
    h.step();
    let frames_before = h.state().blast.model_id;
    h.get_by_label("Simulate").click();
    h.step();
    h.step();
    // The UI keeps running (stepping) while the simulation works on its thread.
    wait_for(&mut h, "the simulation", |a| {
        a.blast.animated || !a.errors.is_empty()
    });
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    assert!(h.state().blast.model_id > frames_before);
    assert!(
        h.state().blast.duration() > 0.15,
        "{}",
        h.state().blast.duration()
    );
    assert!(
        h.state().status.contains("simulated"),
        "{}",
        h.state().status
    );
    // The box moves away from the charge (−Z) over the animation.
    let m = h.state().blast.model.clone().unwrap();
    let (z0, z1) = (m.node_pose(0, 0.0).0.z, m.node_pose(0, m.duration()).0.z);
    assert!(
        z1 < z0,
        "the box is pushed away from the charge: {z0} -> {z1}"
    );
    // Export through the bake's document writer.
    let out = dir.path().join("out");
    let msg = h.state().blast.export_glb(&out).unwrap();
    assert!(out.join("crate.glb").exists(), "{msg}");
}

#[test]
fn export_writes_the_pattern_with_the_bake_writers() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(small_pattern());
    h.state_mut().export_dir = dir.path().to_path_buf();
    wait_for(&mut h, "the first pattern", |a| {
        a.fracture.pattern.is_some()
    });
    h.get_by_label("Export JSON").click();
    h.step();
    let json = dir.path().join("pattern.json");
    wait_for(&mut h, "the export", |a| {
        json.exists() || !a.errors.is_empty()
    });
    if let Some(e) = h.state().errors.last() {
        panic!("export failed: {e}");
    }
    let text = std::fs::read_to_string(&json).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The same pattern as the viewer grew: the same number of fragments.
    let n = h.state().fracture.pattern.as_ref().unwrap().fragments.len();
    assert_eq!(v["fragments"].as_array().map(Vec::len), Some(n));
}

/// When the adapter refuses something while drawing, the window says why in the 3D
/// view (and the view comes back when a new model draws).
#[test]
fn a_render_failure_is_shown_in_the_3d_view() {
    let mut h = harness(Settings {
        mode: Mode::Blast,
        ..Default::default()
    });
    // As if the callback had the device refuse a texture (no GPU here: the callback never runs,
    // so nothing clears the reason behind the test's back).
    h.state_mut().gpu = true;
    viewer::render::egui_glue::report_failure(Some("Texture too large (test)".into()));
    h.run_ok();
    h.get_by_label("the 3D view stopped: Texture too large (test)");
    viewer::render::egui_glue::report_failure(None);
    h.run_ok();
    assert!(
        h.query_by_label_contains("the 3D view stopped").is_none(),
        "cleared"
    );
}

#[test]
fn the_blast_load_shows_the_stress_field() {
    // 1 g of TNT 30 m away: the pane holds (no growth to wait for).
    let mut s = small_pattern();
    s.pattern.load.tnt_kg = 0.001;
    s.pattern.load.standoff = 30.0;
    let mut h = harness(s);
    wait_for(&mut h, "the first pattern", |a| {
        a.fracture.pattern.is_some()
    });
    assert!(h.query_by_label_contains("the pane holds").is_none());
    h.get_by_label("Load the pane with a blast")
        .click_accesskit();
    h.step();
    assert!(h.state().settings.pattern.load.enabled);
    wait_for(&mut h, "the loaded pane", |a| {
        a.fracture
            .pattern
            .as_ref()
            .is_some_and(|p| p.load.is_some())
            && !a.fracture.busy()
    });
    h.step();
    let p = h.state().fracture.pattern.clone().unwrap();
    let load = p.load.as_ref().unwrap();
    assert!(load.holds);
    assert_eq!(p.fragments.len(), 1);
    assert!(!load.overlay.ticks.is_empty());
    // The label over the pane, the legend, and the overlay's checkbox (on by default).
    let label = load.holds_label().unwrap();
    assert!(
        label.starts_with("the pane holds (probability of breakage ") && label.ends_with(" MPa"),
        "{label}"
    );
    // Over the pane, and in the status line.
    assert_eq!(h.query_all_by_label(&label).count(), 2);
    assert_eq!(h.state().status, label);
    h.get_by_label_contains("dynamic load factor");
    assert!(h.state().settings.stress_directions);
    h.get_by_label("σ1 directions").click_accesskit();
    h.step();
    assert!(!h.state().settings.stress_directions);
    // A larger charge closer in breaks the pane: cracks, and the arrested tips in the stats.
    let id = h.state().fracture.pattern_id;
    h.get_by_role_and_label(Role::Slider, "TNT mass (kg)")
        .set_value_accesskit(1.0);
    h.step();
    h.get_by_role_and_label(Role::Slider, "Standoff (m)")
        .set_value_accesskit(2.0);
    h.step();
    wait_for(&mut h, "the broken pane", |a| {
        a.fracture.pattern_id > id
            && !a.fracture.busy()
            && a.fracture
                .pattern
                .as_ref()
                .is_some_and(|p| p.settings.load.standoff == 2.0)
    });
    h.step();
    let p = h.state().fracture.pattern.clone().unwrap();
    assert!(!p.load.as_ref().unwrap().holds);
    assert!(p.fragments.len() > 10, "{}", p.fragments.len());
    assert!(h.query_by_label_contains("the pane holds").is_none());
    h.get_by_label("Arrested tips");
    assert!(h.query_all_by_label(&p.arrested.to_string()).count() >= 1);
    // The probability of breakage, the origins where the flaws failed (drawn as the
    // pattern's), and a reseed that draws the pane's flaws again.
    h.get_by_label("Probability of breakage");
    let load = p.load.as_ref().unwrap();
    assert!(!load.origins.is_empty());
    assert_eq!(p.origins.len(), load.origins.len());
    let seed = h.state().settings.pattern.load.flaw_seed;
    h.get_by_label("Reseed").click_accesskit();
    h.step();
    assert_eq!(h.state().settings.pattern.load.flaw_seed, seed + 1);
}

/// A running simulation shows a progress bar with its phase and a Cancel button; Cancel stops
/// it, the still scene stays and Simulate comes back.
#[test]
fn a_running_simulation_can_be_cancelled() {
    let mut s = small_pattern();
    s.mode = Mode::Blast;
    s.blast.scene = "facade".into();
    let mut h = harness(s);
    h.step();
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    h.get_by_label("Simulate").click();
    h.step();
    h.step();
    assert!(h.state().blast.busy(), "simulating");
    h.get_by_label("Cancel").click();
    wait_for(&mut h, "the cancel", |a| !a.blast.busy());
    h.step();
    assert!(!h.state().blast.animated, "the still scene stays");
    assert!(
        h.state().status.contains("cancelled"),
        "{}",
        h.state().status
    );
    h.step();
    let _ = h.get_by_label("Simulate");
}

/// Simulate in the viewer writes the bytes `bake` writes for the same scene: the default
/// window untouched (its sliders at the scene's own values) gives the .glb of
/// `bake --scene window`, to the byte.
#[test]
fn simulate_gives_the_bytes_of_the_bake() {
    let mut s = small_pattern();
    s.mode = Mode::Blast;
    let mut h = harness(s);
    h.step();
    h.get_by_label("Simulate").click();
    wait_for(&mut h, "the simulation", |a| {
        a.blast.animated || !a.errors.is_empty()
    });
    assert!(h.state().errors.is_empty(), "{:?}", h.state().errors);
    let shown = h.state().blast.doc.as_ref().unwrap().to_glb().unwrap();
    let scene = bake::scene::LoadedScene::open("window").unwrap();
    let baked = bake::simulate(&scene, &bake::Overrides::default(), |_| {}).unwrap();
    let written = baked.to_document().to_glb().unwrap();
    assert_eq!(shown.len(), written.len());
    assert!(shown == written, "the same bytes");
}
