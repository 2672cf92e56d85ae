//! Cost of the blast curves and of the reflection coefficient.
//!
//! `cargo bench -p blastfx-core --bench curves` prints criterion's estimates and, at the end, one
//! summary line per benchmark with the median in nanoseconds (the figure the README quotes; the
//! target for the full set of curve values at one Z is 50 ns).

use std::hint::black_box;
use std::time::{Duration, Instant};

use blast_core::curves::{self, Burst, Charge};
use blast_core::reflection;
use criterion::{Criterion, criterion_group};
use glam::DVec3;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("curves");
    g.bench_function("scaled_all_quantities_free_air_z1", |b| {
        b.iter(|| curves::scaled(black_box(1.0), Burst::FreeAir))
    });
    g.bench_function("scaled_all_quantities_surface_z1", |b| {
        b.iter(|| curves::scaled(black_box(1.0), Burst::Surface))
    });
    g.bench_function("scaled_all_quantities_far_field_z100", |b| {
        b.iter(|| curves::scaled(black_box(100.0), Burst::FreeAir))
    });
    let charge = Charge::new(DVec3::ZERO, 10.0, Burst::FreeAir).unwrap();
    g.bench_function("shock_velocity_at", |b| {
        b.iter(|| charge.shock_velocity_at(black_box(3.0)))
    });
    g.finish();

    let mut g = c.benchmark_group("reflection");
    g.bench_function("reflection_coefficient_30deg_100kpa", |b| {
        b.iter(|| reflection::reflection_coefficient(black_box(0.52), black_box(100e3), 2.8))
    });
    g.bench_function("reflection_coefficient_60deg_100kpa", |b| {
        b.iter(|| reflection::reflection_coefficient(black_box(1.05), black_box(100e3), 2.8))
    });
    g.bench_function("reflection_coefficient_free_air_30deg_100kpa", |b| {
        b.iter(|| reflection::reflection_coefficient_free_air(black_box(0.52), black_box(100e3)))
    });
    g.finish();
}

/// Median time per call (ns) of `f` over 31 batches of `batch` calls.
fn median_ns(batch: u32, mut f: impl FnMut()) -> f64 {
    let mut samples: Vec<f64> = (0..31)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / f64::from(batch)
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// One line per figure, after criterion's report.
fn summary() {
    let z = median_ns(200_000, || {
        black_box(curves::scaled(black_box(1.0), Burst::FreeAir)).ok();
    });
    let zs = (0..64).map(|i| 0.06 * 1.1f64.powi(i)).collect::<Vec<_>>();
    let sweep = median_ns(5_000, || {
        for &z in &zs {
            black_box(curves::scaled(black_box(z), Burst::FreeAir)).ok();
        }
    }) / zs.len() as f64;
    let charge = Charge::new(DVec3::ZERO, 10.0, Burst::FreeAir).unwrap();
    let u = median_ns(200_000, || {
        black_box(charge.shock_velocity_at(black_box(3.0)));
    });
    let cr = median_ns(2_000, || {
        black_box(reflection::reflection_coefficient(
            black_box(0.52),
            black_box(100e3),
            2.8,
        ));
    });
    let cr_free = median_ns(2_000, || {
        black_box(reflection::reflection_coefficient_free_air(
            black_box(0.52),
            black_box(100e3),
        ))
        .ok();
    });
    println!(
        "summary: curves::scaled (all quantities, Z = 1)      median {z:8.1} ns  (target <= 50 ns)"
    );
    println!("summary: curves::scaled, sweep Z = 0.06..29 (64 Z)  median {sweep:8.1} ns per Z");
    println!("summary: Charge::shock_velocity_at                   median {u:8.1} ns");
    println!("summary: reflection_coefficient (30 deg, 100 kPa)    median {cr:8.1} ns");
    println!("summary: reflection_coefficient_free_air (30 deg)    median {cr_free:8.1} ns");
}

criterion_group! {
    name = group;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = benches
}

fn main() {
    group();
    Criterion::default().configure_from_args().final_summary();
    summary();
}
