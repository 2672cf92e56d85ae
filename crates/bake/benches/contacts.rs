//! How the contact simulation's cost grows with the body count: walls of loose bricks (the
//! `brick-wall` scene's bricks, bond and charge) of about 500 and 2,000 bricks, each blown
//! down by the blast and simulated with `contacts = "full"` for the first 0.5 s (the blast,
//! the flight and the first impacts). Each size is one `bake::simulate`, setup included (no
//! panes here, so it is the blast loading and rapier).
//!
//! Criterion times the 500-brick wall; then the bench prints a summary: the median of three
//! interleaved runs per size, the cost per brick and simulated second, and the ratio between
//! the sizes (4× the bricks). With `CONTACTS_BENCH_8000=1` in the environment the summary
//! also times a wall of 8,000 bricks, once (it takes minutes).
//!
//! Run with `cargo bench -p bake --bench contacts`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use bake::scene::{Contacts, LoadedScene};
use bake::{Overrides, simulate};
use criterion::Criterion;

/// Simulated time per bake, s.
const SECONDS: f64 = 0.5;

/// The brick wall with `count` columns × rows of bricks and contacts on.
fn wall(count: [u32; 2]) -> LoadedScene {
    let mut scene = LoadedScene::open("brick-wall").unwrap();
    scene.scene.simulation.contacts = Contacts::Full;
    let bricks = &mut scene.scene.objects[0];
    let array = bricks.array.as_mut().expect("the bricks are an array");
    array.count = count;
    // Centred on the charge's line.
    bricks.position[0] = -0.5 * f64::from(count[0] - 1) * array.spacing[0];
    scene
}

fn run(scene: &LoadedScene) -> usize {
    let baked = simulate(
        scene,
        &Overrides {
            duration: Some(SECONDS),
            fps: Some(30.0),
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap();
    baked.bodies.len()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let sizes = [[25, 20], [50, 40]];
    let scenes: Vec<LoadedScene> = sizes.iter().map(|&c| wall(c)).collect();
    let mut criterion = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1))
        .configure_from_args();
    let mut group = criterion.benchmark_group("contacts");
    group.bench_function(format!("{} bricks", sizes[0][0] * sizes[0][1]), |b| {
        b.iter(|| black_box(run(&scenes[0])))
    });
    group.finish();

    // The summary: three timed runs per size, interleaved; the largest wall once, if asked.
    let mut scenes = scenes;
    let large = std::env::var_os("CONTACTS_BENCH_8000").is_some();
    if large {
        scenes.push(wall([100, 80]));
    }
    let mut times = vec![Vec::new(); scenes.len()];
    let mut bodies = vec![0; scenes.len()];
    for round in 0..3 {
        for (k, scene) in scenes.iter().enumerate() {
            if k == 2 && round > 0 {
                continue;
            }
            let t = Instant::now();
            bodies[k] = run(scene);
            times[k].push(t.elapsed().as_secs_f64());
        }
    }
    let medians: Vec<f64> = times.into_iter().map(median).collect();
    println!(
        "contacts summary ({SECONDS} s simulated, medians of 3, interleaved{}):",
        if large { "; 8,000 bricks once" } else { "" }
    );
    for (k, m) in medians.iter().enumerate() {
        println!(
            "  {:>5} bricks: {m:.2} s, {:.0} µs per brick and simulated second{}",
            bodies[k],
            m / (bodies[k] as f64 * SECONDS) * 1e6,
            if k > 0 {
                format!(", {:.2}× the previous size", m / medians[k - 1])
            } else {
                String::new()
            }
        );
    }
}
