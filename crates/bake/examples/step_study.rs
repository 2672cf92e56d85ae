//! What the contact step costs and changes: bakes a built-in scene with a given contact step
//! and solver substep count and prints the wall time, the deepest dip of any moving body
//! into the ground (every vertex, every sample), when everything came to rest (or which
//! bodies still move at the end), and the moving bodies' final spread (how far their centres
//! ended from where they started, horizontally: median, 90th percentile, largest).
//!
//! `cargo run --release -p bake --example step_study -- SCENE STEPS_PER_SECOND SUBSTEPS [DURATION]`
//! (e.g. `window 120 4`); `SEED=N` in the environment sets the crack-pattern seed. The
//! README's table of steps was made with it.

use std::time::Instant;

use bake::scene::LoadedScene;
use bake::{Overrides, Phase, simulate_with};
use blast_core::glam::DVec3;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scene, rate, substeps, rest @ ..] = args.as_slice() else {
        eprintln!("usage: step_study SCENE STEPS_PER_SECOND SUBSTEPS [DURATION]");
        std::process::exit(2);
    };
    let rate: f64 = rate.parse().expect("STEPS_PER_SECOND: a number");
    let substeps: u32 = substeps.parse().expect("SUBSTEPS: an integer");
    let duration = rest
        .first()
        .map(|d| d.parse::<f64>().expect("DURATION: seconds"));
    let mut loaded = LoadedScene::open(scene).expect("a built-in scene");
    loaded.scene.simulation.contact_dt = 1.0 / rate;
    loaded.scene.simulation.substeps = substeps;
    let t0 = Instant::now();
    // Wall time spent in each phase (set-up and fracture, loading, flight, settling).
    let mut phases = [0.0; 4];
    let mut last = (Instant::now(), Phase::Fracture);
    let baked = simulate_with(
        &loaded,
        &Overrides {
            duration,
            seed: std::env::var("SEED")
                .ok()
                .map(|s| s.parse().expect("SEED: an integer")),
            ..Overrides::default()
        },
        |p| {
            let now = Instant::now();
            phases[last.1 as usize] += (now - last.0).as_secs_f64();
            last = (now, p.phase);
        },
    )
    .expect("the bake runs");
    let wall = t0.elapsed().as_secs_f64();
    let ground = baked.scene.scene.ground.map_or(0.0, |g| g.height);
    let mut dip: f64 = 0.0;
    let mut dipper = (String::new(), 0.0, 0.0);
    let mut spread = Vec::new();
    let mut moving_at_end = Vec::new();
    for b in baked.bodies.iter().filter(|b| !b.fixed) {
        let mesh = &baked.meshes[b.mesh];
        for (k, pose) in b.poses.iter().enumerate() {
            for v in &mesh.vertices {
                let y = pose
                    .transform_point(DVec3::from_array(v.position.map(f64::from)))
                    .y;
                if ground - y > dip {
                    dip = ground - y;
                    dipper = (b.name.clone(), baked.times[k], b.mass);
                }
            }
        }
        let (first, last) = (b.poses[0].position, *b.poses.last().unwrap());
        let d = last.position - first;
        spread.push(DVec3::new(d.x, 0.0, d.z).length());
        if let [.., a, z] = b.poses.as_slice() {
            let fps = baked.times.len() as f64 / baked.times.last().unwrap().max(1e-9);
            let speed = a.position.distance(z.position) * fps;
            if speed > 0.01 {
                moving_at_end.push((b.name.clone(), speed, z.position));
            }
        }
    }
    spread.sort_by(f64::total_cmp);
    let pick = |q: f64| spread[((spread.len() - 1) as f64 * q).round() as usize];
    let summary = baked.contacts.as_ref();
    println!(
        "{scene} at 1/{rate} s x {substeps} substeps: wall {wall:.2} s (simulate {:.2} s), \
         {} moving bodies, deepest dip {:.1} mm",
        baked.timings.simulate,
        spread.len(),
        dip * 1e3
    );
    println!(
        "  deepest: {} at {:.3} s ({:.1} g)",
        dipper.0,
        dipper.1,
        dipper.2 * 1e3
    );
    println!(
        "  wall by phase: fracture {:.2} s, loading {:.2} s, flight {:.2} s, settling {:.2} s",
        phases[0], phases[1], phases[2], phases[3]
    );
    if let Some(k) = summary.and_then(|s| s.loaded_at_sample) {
        println!("  loading over at {:.3} s", baked.times[k]);
    }
    match summary.and_then(|s| s.rest_time) {
        Some(t) => println!("  at rest after {t:.2} s"),
        None => {
            println!("  still moving at the end: {} bodies", moving_at_end.len());
            for (name, v, p) in moving_at_end.iter().take(8) {
                println!("    {name}: {v:.3} m/s at {p:.3}");
            }
            let mut speeds: Vec<(f64, bool, f64)> = moving_at_end
                .iter()
                .map(|(n, v, p)| (*v, n.contains("shard"), p.y))
                .collect();
            speeds.sort_by(|a, b| a.0.total_cmp(&b.0));
            let shards = speeds.iter().filter(|s| s.1).count();
            let airborne = speeds.iter().filter(|s| s.2 > 0.05).count();
            let fast = speeds.iter().filter(|s| s.0 > 1.0).count();
            let q = |f: f64| {
                speeds
                    .get((speeds.len().max(1) - 1) * (100.0 * f) as usize / 100)
                    .map_or(0.0, |s| s.0)
            };
            println!(
                "    {shards} shards, {airborne} above 5 cm, {fast} faster than 1 m/s; speed median {:.3}, 90 % {:.3}, max {:.3}",
                q(0.5),
                q(0.9),
                q(1.0)
            );
        }
    }
    println!(
        "  spread: median {:.2} m, 90 % {:.2} m, largest {:.2} m",
        pick(0.5),
        pick(0.9),
        pick(1.0)
    );
}
