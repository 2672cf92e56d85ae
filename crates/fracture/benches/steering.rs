//! What steering costs: crack growth on a 1 m × 1 m pane on a 2048² grid, unsteered
//! ([`Fracturer::grow`]) and steered by the pane's stress field under 1 kg of TNT 1 m in
//! front of its centre ([`Fracturer::grow_steered`], steering 1, the field sampled on the
//! 128² grid `bake fracture --load blast` steers in), each with the same a_c (about 1000
//! fragments unsteered). Growth only: the field is computed once, outside the timing.
//!
//! Besides criterion's own report, the bench prints the interleaved medians of both and
//! their ratio (the README's figure; the target is at most 2×), with the fragment counts.
//!
//! Run with `cargo bench -p fracture --bench steering`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use blast_core::curves::{Burst, Charge};
use criterion::Criterion;
use fracture::coupling::{Material, Pane};
use fracture::stress::{BlastStressParams, StressGrid, blast_stress};
use fracture::{FractureParams, Fracturer, Outline, SteerParams};
use glam::{DVec2, DVec3};

fn params() -> FractureParams {
    FractureParams {
        crack_length: 0.0021,
        origins: vec![DVec2::new(0.503, 0.497)],
        grid_resolution: 2048,
        seed: 1,
        ..FractureParams::DEFAULT
    }
}

fn field() -> StressGrid {
    let pane = Pane {
        width: 1.0,
        height: 1.0,
        thickness: 0.006,
        material: Material::GLASS,
    };
    let charge = Charge::new(DVec3::new(0.5, 0.5, 1.0), 1.0, Burst::FreeAir).unwrap();
    let stress = blast_stress(&pane, &charge, &BlastStressParams::DEFAULT).unwrap();
    stress.field.grid(128, 128).unwrap()
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    let outline = Outline::rectangle(1.0, 1.0).unwrap();
    let p = params();
    let grid = field();
    let mut engine = Fracturer::new();
    c.bench_function("growth 2048²", |b| {
        b.iter(|| black_box(engine.grow(&outline, &p).unwrap().cracks().len()))
    });
    c.bench_function("steered growth 2048²", |b| {
        b.iter(|| {
            black_box(
                engine
                    .grow_steered(&outline, &p, &grid, &SteerParams::steering(1.0))
                    .unwrap()
                    .cracks()
                    .len(),
            )
        })
    });

    // The summary: 11 interleaved runs of each.
    let (mut plain, mut steered) = (Vec::new(), Vec::new());
    let (mut n_plain, mut n_steered) = (0, 0);
    for _ in 0..11 {
        let t = Instant::now();
        let pattern = engine.grow(&outline, &p).unwrap();
        plain.push(t.elapsed());
        n_plain = engine.fragments(&pattern).len();
        let t = Instant::now();
        let pattern = engine
            .grow_steered(&outline, &p, &grid, &SteerParams::steering(1.0))
            .unwrap();
        steered.push(t.elapsed());
        n_steered = engine.fragments(&pattern).len();
    }
    let (a, b) = (median(plain), median(steered));
    for (name, pattern) in [
        ("unsteered", engine.grow(&outline, &p).unwrap()),
        (
            "steered",
            engine
                .grow_steered(&outline, &p, &grid, &SteerParams::steering(1.0))
                .unwrap(),
        ),
    ] {
        let stats = pattern.stats();
        let length: f64 = pattern
            .cracks()
            .iter()
            .map(|c| (c.end - c.start).length())
            .sum();
        println!(
            "  {name}: {} crack edges, {} rounds, {} forks, {length:.1} m of crack",
            stats.edges, stats.rounds, stats.forks
        );
    }
    println!(
        "steering summary (medians of 11, interleaved): unsteered {:.2} ms ({n_plain} fragments), \
         steered {:.2} ms ({n_steered} fragments): {:.2}× the unsteered",
        a.as_secs_f64() * 1e3,
        b.as_secs_f64() * 1e3,
        b.as_secs_f64() / a.as_secs_f64()
    );
}
