//! Loading-phase throughput: panel-steps per second on one core (target ≥ 50 million).
//!
//! `cargo bench -p blastfx-core --bench loading`
//!
//! 64 panes of 0.4 m × 0.4 m with 512 panels on each large face (32 768 front panels) on a sphere
//! of 5 m round a 1 kg charge, all struck, then stepped with `dt = 1 ns` so that every panel stays active through the measurement
//! (the pulses last about 2 ms). One step integrates every active panel's pulse exactly and sums
//! impulses and angular impulses per body; that is one panel-step per panel. The poses come from
//! a closure over a slice indexed by [`BodyHandle::index`], as an engine's dense body table
//! would give them.
//! Prints the median figure the README quotes, besides criterion's own report.

use std::hint::black_box;
use std::time::Instant;

use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::loading::{BlastLoader, BodyHandle, BodyLoad, BodyShape, LoadingParams};
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::PanelGranularity;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DQuat, DVec3};

const BODIES: usize = 64;

/// Number of panes: `BLAST_BENCH_BODIES` or [`BODIES`] (a smaller scene fits in a smaller cache).
fn bodies() -> usize {
    std::env::var("BLAST_BENCH_BODIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(BODIES)
}

/// This thread's CPU time (user + system), s, from `/proc/thread-self/stat` (Linux; 10 ms ticks),
/// so that the figure means something when other processes share the cores.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // After the command name: state is field 3, utime 14 and stime 15 (1-based, man 5 proc).
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// The pose of `body` in a table indexed by slot.
fn pose_of(poses: &[Pose]) -> impl FnMut(BodyHandle) -> Pose + '_ {
    |body| poses[body.index() as usize]
}

fn setup() -> (BlastLoader, Vec<Pose>, usize) {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).expect("charge");
    let mut params = LoadingParams::DEFAULT;
    params.occlusion = false;
    let mut loader = BlastLoader::new(charge, params).expect("loader");
    // 0.4 m × 0.4 m × 4 mm pane: two 0.08 m² triangles per face → 512 panels per big face.
    let mesh = Mesh::pane(0.4, 0.4, 0.004).expect("mesh");
    let com = MassProperties::from_mesh(&mesh, 2500.0)
        .expect("mass")
        .center_of_mass;
    let shape = BodyShape::from_mesh(&mesh, com, PanelGranularity::Subdivide { max_area: 4e-4 })
        .expect("shape");
    let mut poses = Vec::new();
    let n = bodies();
    for i in 0..n {
        // Spread on a sphere (golden-angle spiral), each pane's −z face towards the charge.
        let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let phi = i as f64 * 2.399_963_229_728_653;
        let r = (1.0 - y * y).sqrt();
        let dir = DVec3::new(r * phi.cos(), y, r * phi.sin());
        let rotation = DQuat::from_rotation_arc(DVec3::Z, dir);
        let pose = Pose::new(5.0 * dir, rotation);
        let body = loader.add_body(shape.clone(), &pose).expect("body");
        assert_eq!(body.index() as usize, poses.len());
        poses.push(pose);
    }
    let mut out = Vec::new();
    // Step until the first panels are struck, then 0.2 ms more (the panes' panels all lie within
    // 10 mm of 5 m, so all are struck by then; the pulses last about 2 ms).
    while loader.active_panels() == 0 {
        loader.step(1e-6, pose_of(&poses), &mut out).expect("step");
    }
    for _ in 0..200 {
        loader.step(1e-6, pose_of(&poses), &mut out).expect("step");
    }
    let active = loader.active_panels();
    assert!(active >= n * 512, "only {active} active panels");
    (loader, poses, active)
}

fn bench(c: &mut Criterion) {
    let (mut loader, poses, active) = setup();
    let mut out: Vec<(BodyHandle, BodyLoad)> = Vec::with_capacity(BODIES);

    // Own median over 21 runs of about 0.3 s each, by wall clock and by this thread's CPU time,
    // printed as the README figure.
    let steps = (10_000_000 / active).max(10);
    let mut wall_rates = Vec::new();
    let mut cpu_rates = Vec::new();
    for _ in 0..21 {
        let cpu0 = thread_cpu_seconds();
        let start = Instant::now();
        for _ in 0..steps {
            loader.step(1e-9, pose_of(&poses), &mut out).expect("step");
        }
        let secs = start.elapsed().as_secs_f64();
        let work = (steps * active) as f64;
        wall_rates.push(work / secs);
        if let (Some(a), Some(b)) = (cpu0, thread_cpu_seconds()) {
            if b > a {
                cpu_rates.push(work / (b - a));
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    println!(
        "loading: {active} active panels; median {:.1} million panel-steps/s by wall clock, {:.1} million per CPU-second (one core)",
        median(&mut wall_rates) * 1e-6,
        median(&mut cpu_rates) * 1e-6,
    );

    let mut group = c.benchmark_group("loading");
    group.throughput(Throughput::Elements(active as u64));
    group.bench_function("step_all_panels_active", |b| {
        b.iter(|| {
            loader
                .step(black_box(1e-9), pose_of(&poses), &mut out)
                .expect("step");
            black_box(&out);
        })
    });
    group.finish();
    assert_eq!(
        loader.active_panels(),
        active,
        "panels finished during the bench"
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
