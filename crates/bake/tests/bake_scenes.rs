//! The scene bake end to end: the built-in scenes, the paper's results (Figs 14 and 15),
//! determinism, and bad input.

use std::path::Path;
use std::process::Command;

use bake::scene::{BUILT_IN, LoadedScene};
use bake::{Baked, Overrides, bake, simulate};

fn run(name: &str) -> Baked {
    let scene = LoadedScene::open(name).unwrap();
    simulate(&scene, &Overrides::default(), |_| {}).unwrap()
}

/// Spearman rank correlation of two equally long samples (ties broken by index; the samples
/// here are continuous).
fn spearman(a: &[f64], b: &[f64]) -> f64 {
    fn ranks(x: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..x.len()).collect();
        idx.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
        let mut r = vec![0.0; x.len()];
        for (rank, &i) in idx.iter().enumerate() {
            r[i] = rank as f64;
        }
        r
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let cov: f64 = ra
        .iter()
        .zip(&rb)
        .map(|(x, y)| (x - mean) * (y - mean))
        .sum();
    let var: f64 = ra.iter().map(|x| (x - mean) * (x - mean)).sum();
    cov / var
}

/// Per fragment: front area (m²), speed when its loading ended (m/s), and how far it has moved
/// away from the charge (−z, the pane's outward normal is +z towards the charge) at the end (m).
fn fragments(b: &Baked) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut area = Vec::new();
    let mut speed = Vec::new();
    let mut away = Vec::new();
    for x in b.bodies.iter().filter(|x| x.fragment) {
        area.push(x.front_area);
        speed.push(x.speed_after_loading);
        away.push(x.poses[0].position.z - x.poses.last().unwrap().position.z);
    }
    (area, speed, away)
}

/// Mean of `v` over the smallest and the largest quarter of fragments by area.
fn quartile_means(area: &[f64], v: &[f64]) -> (f64, f64) {
    let mut idx: Vec<usize> = (0..area.len()).collect();
    idx.sort_by(|&i, &j| area[i].total_cmp(&area[j]));
    let q = idx.len() / 4;
    let mean = |s: &[usize]| s.iter().map(|&i| v[i]).sum::<f64>() / s.len() as f64;
    (mean(&idx[..q]), mean(&idx[idx.len() - q..]))
}

/// The default window with each shard clearing the reflected pressure over its own size, as
/// the paper's eq. 3 has it (`clearing = "fragment"`; the default clears over the pane).
fn window_clearing_per_fragment() -> Baked {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/window.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace(
        "fracture = { mode = \"coupled\" }",
        "fracture = { mode = \"coupled\", clearing = \"fragment\" }",
    );
    assert!(text.contains("clearing"));
    let scene = LoadedScene::from_toml(&text, "window.toml", path.parent().unwrap()).unwrap();
    simulate(&scene, &Overrides::default(), |_| {}).unwrap()
}

#[test]
fn larger_fragments_leave_faster_fig_14() {
    // The paper's Fig 14: larger fragments see the high reflected pressure longer (the clearing
    // time 3S/U of eq. 3 grows with their size), so they leave faster.
    let b = window_clearing_per_fragment();
    let (area, speed, _) = fragments(&b);
    assert!(area.len() >= 100, "{} fragments", area.len());
    let rho = spearman(&area, &speed);
    let (small, large) = quartile_means(&area, &speed);
    println!(
        "window: {} fragments, Spearman(area, speed) = {rho:.3}, speed small quartile {small:.2} m/s, large {large:.2} m/s",
        area.len()
    );
    assert!(rho > 0.6, "rank correlation of size and speed {rho}");
    // Measured 6.6 against 4.5 m/s: the break-up keeps the largest pieces a few crack
    // lengths across, so the sizes, and the speeds, span less than the paper's.
    assert!(large > 1.3 * small, "large {large} vs small {small}");
}

#[test]
fn heavy_damping_does_not_let_small_fragments_overtake_fig_15() {
    // The paper says that with damping ×1000 the small fragments overtake the large ones. With
    // air resistance proportional to area and shards of one thickness, the deceleration
    // (drag / mass) is the same for every shard, so the speed ranking set by the loading is
    // kept: the large fragments stay ahead. This test pins down what the model does.
    let b = run("window-overdamped");
    let (area, speed, away) = fragments(&b);
    let (small, large) = quartile_means(&area, &away);
    let rho_speed = spearman(&area, &speed);
    let rho_away = spearman(&area, &away);
    // Pairs where the one that left faster is behind at the end.
    let n = area.len();
    let mut overtaken = 0usize;
    let mut pairs = 0usize;
    for i in 0..n {
        for j in 0..n {
            if speed[i] > 1.2 * speed[j] {
                pairs += 1;
                if away[i] < away[j] {
                    overtaken += 1;
                }
            }
        }
    }
    let frac = overtaken as f64 / pairs as f64;
    println!(
        "window-overdamped: Spearman(area, speed) = {rho_speed:.3}, Spearman(area, distance) = {rho_away:.3}, distance small quartile {small:.3} m, large {large:.3} m, overtaken pairs {:.1} %",
        100.0 * frac
    );
    assert!(rho_away > 0.5, "{rho_away}");
    assert!(large > small, "large {large} vs small {small}");
    assert!(frac < 0.1, "{frac}");
}

#[test]
fn every_built_in_scene_bakes_to_a_file_an_independent_reader_accepts() {
    for (name, _) in BUILT_IN {
        let scene = LoadedScene::open(name).unwrap();
        let dir = tempfile::tempdir().unwrap();
        // The facade's 5,000 bodies only until just after its windows are struck (a debug
        // build takes minutes a second); its whole bake is measured in release (README).
        let duration = if *name == "facade" { 0.05 } else { 0.3 };
        let report = bake(
            &scene,
            &Overrides {
                fps: Some(20.0),
                duration: Some(duration),
                ..Overrides::default()
            },
            dir.path(),
            |_| {},
        )
        .unwrap();
        if *name == "facade" {
            // The facade: at least 12 windows, 3,000 shards and 1,000 bricks.
            let b = &report.baked;
            let panes = b.panes.iter().filter(|p| p.fragments > 1).count();
            let shards = b.bodies.iter().filter(|x| x.fragment).count();
            let bricks = b
                .bodies
                .iter()
                .filter(|x| !x.fixed && x.name.starts_with("infill-"))
                .count();
            assert!(
                panes >= 12 && shards >= 3000 && bricks >= 1000,
                "{panes} {shards} {bricks}"
            );
        }
        let glb = std::fs::read(&report.files[0]).unwrap();
        let g = gltf::Gltf::from_slice(&glb).unwrap_or_else(|e| panic!("{name}: {e}"));
        // One node per body, one per broken pane (whole until it breaks), and the floor where
        // the scene has a ground to land on.
        let floor = usize::from(report.baked.floor().is_some());
        let broken = report.baked.broken_panes();
        assert_eq!(
            g.nodes().count(),
            report.baked.bodies.len() + broken.len() + floor,
            "{name}"
        );
        if floor == 1 {
            let ground = g.nodes().last().unwrap();
            assert_eq!(ground.name(), Some("ground"), "{name}");
        }
        let anim = g.animations().next().expect("one animation");
        let moving = report.baked.bodies.iter().filter(|b| !b.fixed).count();
        let scale = gltf::animation::Property::Scale;
        assert_eq!(
            anim.channels()
                .filter(|c| c.target().property() != scale)
                .count(),
            2 * moving,
            "{name}: translation and rotation per moving body"
        );
        // A scale channel (shown or hidden) per shard, and per pane that broke.
        let shown_or_hidden: usize = broken
            .iter()
            .map(|p| p.shards.len() + usize::from(p.break_time.is_some()))
            .sum();
        assert_eq!(
            anim.channels()
                .filter(|c| c.target().property() == scale)
                .count(),
            shown_or_hidden,
            "{name}: scale channels"
        );
        // Nothing moves before the front reaches it.
        let b = &report.baked;
        for body in b.bodies.iter().filter(|x| !x.fixed) {
            let id = body.world_index.unwrap();
            let first = (0..b.world.panels(id).unwrap().len())
                .filter_map(|p| b.world.panel_record(id, p).unwrap().strike)
                .map(|s| s.time)
                .fold(f64::INFINITY, f64::min);
            for (t, pose) in b.times.iter().zip(&body.poses) {
                if *t < first {
                    assert_eq!(
                        *pose, body.poses[0],
                        "{name}: {} moved at {t} s before the front arrived at {first} s",
                        body.name
                    );
                }
            }
        }
        if name.starts_with("window") {
            assert!(
                report
                    .files
                    .iter()
                    .any(|f| f.to_string_lossy().ends_with("-pattern.png")),
                "{name}: pattern PNG"
            );
        }
    }
}

use test_support::fnv1a;

#[test]
fn same_scene_and_seed_give_the_same_bytes() {
    let scene = LoadedScene::open("window").unwrap();
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let ra = bake(&scene, &Overrides::default(), a.path(), |_| {}).unwrap();
    let rb = bake(&scene, &Overrides::default(), b.path(), |_| {}).unwrap();
    for (fa, fb) in ra.files.iter().zip(&rb.files) {
        assert_eq!(
            std::fs::read(fa).unwrap(),
            std::fs::read(fb).unwrap(),
            "{}",
            fa.display()
        );
    }
    let other = tempfile::tempdir().unwrap();
    let rc = bake(
        &scene,
        &Overrides {
            seed: Some(2),
            ..Overrides::default()
        },
        other.path(),
        |_| {},
    )
    .unwrap();
    assert_ne!(
        std::fs::read(&ra.files[0]).unwrap(),
        std::fs::read(&rc.files[0]).unwrap(),
        "another seed, another pattern"
    );
    // Regression guard: the digest of the default bake, committed. The invariant tests above
    // and in the core crates say whether the bake is right; this says whether it changed.
    // (The core crates use pure-Rust libm maths here, so the digest is the same everywhere.)
    let digest = fnv1a(&std::fs::read(&ra.files[0]).unwrap());
    println!("window.glb FNV-1a digest: {digest:#018x}");
    assert_eq!(
        digest, GOLDEN_WINDOW_DIGEST,
        "window.glb changed: update GOLDEN_WINDOW_DIGEST if that was intended"
    );
}

const GOLDEN_WINDOW_DIGEST: u64 = 0x3781_c67f_b4de_c7f5;

fn bake_cli(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bake"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

const PANE: &str = "[[objects]]\nname = 'pane'\nshape = { kind = 'pane', width = 1.0, height = 1.0, thickness = 0.006 }\nposition = [0.0, 1.0, 0.0]\n";

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("unknown-field.toml"),
        format!("[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\nyield = 3\n{PANE}"),
    )
    .unwrap();
    std::fs::write(
        d.join("inside.toml"),
        format!("[[charges]]\nposition = [0.0, 1.0, 0.0]\nmass = 1.0\n{PANE}"),
    )
    .unwrap();
    std::fs::write(
        d.join("zero-mass.toml"),
        format!("[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 0.0\n{PANE}"),
    )
    .unwrap();
    std::fs::write(
        d.join("neg-density.toml"),
        format!("[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\n{PANE}density = -5.0\n"),
    )
    .unwrap();
    std::fs::write(d.join("bad.glb"), b"glTF but not really").unwrap();
    std::fs::write(d.join("corrupt-mesh.toml"), "[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\n[[objects]]\nname = 'thing'\nshape = { kind = 'gltf', path = 'bad.glb' }\n").unwrap();
    std::fs::write(d.join("missing-mesh.toml"), "[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\n[[objects]]\nname = 'thing'\nshape = { kind = 'gltf', path = 'nowhere.glb' }\n").unwrap();
    std::fs::write(d.join("not-toml.toml"), "this is = = not toml").unwrap();
    for (file, time) in [("late-neg.toml", "-0.001"), ("late-nan.toml", "nan")] {
        std::fs::write(
            d.join(file),
            format!("[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\n[[charges]]\nposition = [0.5, 1.0, 3.0]\nmass = 1.0\ndetonation_time = {time}\n{PANE}"),
        )
        .unwrap();
    }
    for (file, table) in [
        ("ground-friction.toml", "[ground]\nfriction = 2.5\n"),
        ("ground-restitution.toml", "[ground]\nrestitution = -0.1\n"),
        ("ground-above-charge.toml", "[ground]\nheight = 1.5\n"),
        (
            "contact-dt.toml",
            "[simulation]\ncontacts = 'full'\ncontact_dt = 0.5\n",
        ),
        ("contacts-kind.toml", "[simulation]\ncontacts = 'some'\n"),
    ] {
        std::fs::write(
            d.join(file),
            format!("[[charges]]\nposition = [0.0, 1.0, 3.0]\nmass = 1.0\n{PANE}{table}"),
        )
        .unwrap();
    }
    let cases: &[(&[&str], &str)] = &[
        (&["--scene", "ground-friction.toml"], "ground.friction"),
        (
            &["--scene", "ground-restitution.toml"],
            "ground.restitution",
        ),
        (
            &["--scene", "ground-above-charge.toml"],
            "charges[0] is below the ground",
        ),
        (&["--scene", "contact-dt.toml"], "simulation.contact_dt"),
        (&["--scene", "contacts-kind.toml"], "contacts"),
        (&["--scene", "no-such-scene"], "unknown scene"),
        (&["--scene", "missing.toml"], "missing.toml"),
        (&["--scene", "unknown-field.toml"], "yield"),
        (&["--scene", "inside.toml"], "inside object 'pane'"),
        (&["--scene", "zero-mass.toml"], "mass"),
        (&["--scene", "neg-density.toml"], "density"),
        (&["--scene", "corrupt-mesh.toml"], "bad.glb"),
        (&["--scene", "missing-mesh.toml"], "nowhere.glb"),
        (&["--scene", "not-toml.toml"], "not-toml.toml"),
        (&["--scene", "late-neg.toml"], "charges[1].detonation_time"),
        (&["--scene", "late-nan.toml"], "charges[1].detonation_time"),
        (&["--fps", "0"], "--fps"),
        (&["--duration", "-1"], "--duration"),
        (&["--contacts", "some"], "--contacts"),
        (&["--seed", "x"], "--seed"),
        (&["--threads", "0"], "--threads"),
        (&["--threads", "two"], "--threads"),
        (&["--threads", "-1"], "--threads"),
        (&["--frames", "0"], "--frames"),
        (&["--frames", "6", "--view", "top"], "--view"),
        (&["--times", "abc"], "--times"),
        (&["--times", "0.1,,0.2"], "--times"),
        (&["--times", "-0.5"], "--times"),
        (&["--times", "inf"], "--times"),
        (&["--frames", "3", "--times", "0.1,0.2"], "--times"),
        (&["--clip", "clip.png"], "--clip"),
        (&["--clip", "no-such-folder/clip.gif"], "--clip"),
        // The plain `bake` has no renderer: it names the command that has one, same arguments.
        (
            &["--frames", "6", "--view", "side"],
            "run: cargo run --release --bin bake-gpu -- --frames 6 --view side",
        ),
        (
            &["--clip", "clip.gif"],
            "run: cargo run --release --bin bake-gpu -- --clip clip.gif",
        ),
    ];
    for (args, needle) in cases {
        let (code, _, err) = bake_cli(d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {err:?}"
        );
        assert!(
            err.contains(needle),
            "{args:?}: {err:?} should mention {needle}"
        );
        assert!(!d.join("out").exists(), "{args:?} wrote output");
    }
}

/// Two charges: every panel is struck by each front, in the order the detonation times and
/// the arrival times of the blast curves give, and the pane breaks from both sides.
#[test]
fn two_charges_strike_each_panel_in_order() {
    let baked = run("two-charges");
    let world = &baked.world;
    let charges: Vec<_> = world.charges().map(|(c, at)| (*c, at)).collect();
    assert_eq!(charges.len(), 2);
    assert_eq!(charges[1].1, 0.004);
    let (mut checked, mut second_first) = (0, 0);
    for b in baked.bodies.iter().filter(|b| b.fragment) {
        let pulses = baked.pulses(b).unwrap();
        for p in pulses.panels.iter().filter(|p| p.charge == 0) {
            let Some(q) = pulses
                .panels
                .iter()
                .find(|q| q.charge == 1 && q.panel == p.panel)
            else {
                continue;
            };
            let arrival = |k: usize, d: f64| {
                charges[k].1 + charges[k].0.parameters_at(d).unwrap().arrival_time
            };
            let (t0, t1) = (arrival(0, p.strike.distance), arrival(1, q.strike.distance));
            // No front arrives before its charge goes off, and each within 0.1 ms of the curves'
            // arrival time at the panel's distance (the front is tracked per step).
            assert!(q.strike.time > charges[1].1);
            assert!((p.strike.time - t0).abs() < 1e-4 && (q.strike.time - t1).abs() < 1e-4);
            if (t0 - t1).abs() > 2e-4 {
                assert_eq!(p.strike.time < q.strike.time, t0 < t1, "{}", b.name);
            }
            second_first += usize::from(q.strike.time < p.strike.time);
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked} panels struck by both");
    println!("two charges: {second_first} of {checked} panels struck first by the later charge");
    // The first charge has broken the pane (its flaws fail within the first millisecond)
    // before the second front arrives 4 ms later: the pattern is the first charge's, to the
    // noise of the flaws' draws (the fracture crate's tests add charges set off together).
    let pane = &baked.panes[0];
    let mut one = LoadedScene::open("two-charges").unwrap();
    one.scene.charges.truncate(1);
    let single = simulate(
        &one,
        &Overrides {
            duration: Some(0.01),
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap();
    let (a, b) = (pane.fragments as f64, single.panes[0].fragments as f64);
    assert!((a / b - 1.0).abs() < 0.1, "{a} against {b}");
}

#[test]
fn every_fractured_pane_gets_its_pattern_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let second = PANE
        .replace("name = 'pane'", "name = 'side/pane'")
        .replace("[0.0, 1.0, 0.0]", "[1.5, 1.0, 0.0]");
    std::fs::write(
        d.join("two-panes.toml"),
        format!("name = 'two'\n[[charges]]\nposition = [0.7, 1.0, 1.5]\nmass = 2.0\n{PANE}{second}[simulation]\nduration = 0.02\n"),
    )
    .unwrap();
    let (code, _, err) = bake_cli(d, &["--quiet", "--scene", "two-panes.toml", "--out", "o"]);
    assert_eq!(code, 0, "{err}");
    let first = std::fs::read(d.join("o/two-pattern.png")).unwrap();
    // The second pane's name made file-safe.
    let other = std::fs::read(d.join("o/two-side_pane-pattern.png")).unwrap();
    assert!(first.starts_with(b"\x89PNG") && other.starts_with(b"\x89PNG"));
    assert_ne!(first, other, "two panes, two patterns");
}

#[test]
fn list_scenes_names_every_built_in_scene() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, _) = bake_cli(dir.path(), &["--list-scenes"]);
    assert_eq!(code, 0);
    for (name, _) in BUILT_IN {
        assert!(out.contains(name), "{out}");
    }
}

#[test]
fn a_gltf_mesh_becomes_a_rigid_body_with_its_own_mass() {
    use bake::glb;
    use blast_core::mesh::Mesh;
    // A 0.4 × 0.2 × 0.3 m box written as a .glb with our writer and read back by the bake.
    let cube = Mesh::cuboid(glam::DVec3::new(0.4, 0.2, 0.3)).unwrap();
    let vertices = cube
        .vertices()
        .iter()
        .map(|p| glb::Vertex {
            position: p.as_vec3().to_array(),
            normal: [0.0, 0.0, 1.0],
            uv: [0.0, 0.0],
        })
        .collect();
    let indices = cube.triangles().iter().flatten().copied().collect();
    let doc = glb::Document {
        meshes: vec![glb::Mesh {
            name: "box".into(),
            vertices,
            primitives: vec![glb::Primitive {
                indices,
                material: 0,
            }],
        }],
        materials: vec![glb::Material {
            name: "m".into(),
            base_color: [1.0; 4],
            metallic: 0.0,
            roughness: 1.0,
            alpha_mode: glb::AlphaMode::Opaque,
            transmission: None,
            ior: None,
            volume: None,
            double_sided: false,
        }],
        nodes: vec![glb::Node {
            name: "box".into(),
            mesh: Some(0),
            translation: [0.0; 3],
            rotation: [0.0, 0.0, 0.0, 1.0],
        }],
        animations: vec![],
        visibility: vec![],
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("box.glb"), doc.to_glb().unwrap()).unwrap();
    let text = "[[charges]]\nposition = [0.0, 0.5, 2.0]\nmass = 1.0\n[[objects]]\nname = 'crate'\nshape = { kind = 'gltf', path = 'box.glb' }\nposition = [0.0, 0.5, 0.0]\nmaterial = 'wood'\n[simulation]\nduration = 0.1\n";
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let scene = LoadedScene::open(dir.path().join("s.toml").to_str().unwrap()).unwrap();
    let b = simulate(&scene, &Overrides::default(), |_| {}).unwrap();
    assert_eq!(b.bodies.len(), 1);
    let expected = 600.0 * 0.4 * 0.2 * 0.3;
    // glTF stores f32 positions: 1e-6 relative.
    assert!(
        (b.bodies[0].mass - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        b.bodies[0].mass
    );
    // Pushed away from the charge (towards −z).
    let last = b.bodies[0].poses.last().unwrap().position;
    assert!(last.z < -1e-3, "{last:?}");
}

/// `--contacts` overrides the scene's: the default window flies ballistically with `none`
/// (through the floor, for the paper's 1 s at most), and lands with the default.
#[test]
fn the_contacts_option_overrides_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = bake_cli(dir.path(), &["--contacts", "none", "--fps", "30"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("contacts: none (ballistic flight)"), "{out}");
    assert!(out.contains("over 1.00 s"), "{out}");
    assert!(dir.path().join("out/window.glb").exists());
}
