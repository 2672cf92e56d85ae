//! The scale targets, each printed against its target:
//! - the default window, a whole bake to rest on every core, and on one thread in the same
//!   run (the ratio is what the threads give on this machine): target ≤ 2 s;
//! - the `facade` (12 panes, 1,368 loose bricks), a whole bake: target ≤ 30 s;
//! - a pile of shards (their compounds of convex prisms) against a pile of rapier cuboids of
//!   the same masses, count and places, dropped onto the floor in the same run: the cost per
//!   awake body and step, target ≤ 1.5×;
//! - a tower front (the facade's bay, 8 storeys by 6 bays, about 22,000 moving bodies) to
//!   rest or 5 s, with the same front at 1×1, 2×2 and 4×4 bays: wall time against the body
//!   count, and the growth exponent of the fit `time ∝ bodies^k` between the sizes.
//!
//! Each is timed once (a whole bake is seconds to minutes; the machine is shared: compare
//! the ratios, which come from the same run). With `SCALE_BENCH_QUICK=1` the tower stops at
//! 4×4 bays; with `SCALE_BENCH_ONLY=window|facade|pile|tower` it runs that part alone. Each
//! bake's line also gives the `.glb`'s size.
//!
//! Run with `cargo bench -p bake --bench scale`.

use std::time::Instant;

use bake::scene::{LoadedScene, ObjectSpec, ShapeSpec};
use bake::{Baked, Overrides, simulate};
use blast_core::body::Pose;
use fracture::glam::{DQuat, DVec2, DVec3};
use fracture::{FractureParams, Outline, ShatterParams, shatter};
use fracture_rapier::{BlastLink, BodySetup, ContactParams, ContactWorld, Ground, Shape, is_speck};

/// A whole bake of `scene` on `threads` threads (all cores when `None`): wall time, s.
fn bake(scene: &LoadedScene, threads: Option<usize>) -> (f64, Baked) {
    let t = Instant::now();
    let baked = simulate(
        scene,
        &Overrides {
            threads,
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap();
    (t.elapsed().as_secs_f64(), baked)
}

/// What a bake ended as: moving bodies, simulated time, rest, file size.
fn describe(baked: &Baked) -> String {
    let moving = baked.bodies.iter().filter(|b| !b.fixed).count();
    let end = baked.times.last().copied().unwrap_or(0.0);
    let rest = match baked.contacts.as_ref().and_then(|c| c.rest_time) {
        Some(t) => format!("at rest after {t:.2} s"),
        None => format!("still moving at {end:.2} s"),
    };
    let glb = baked.to_document().to_glb().unwrap();
    format!(
        "{moving} moving bodies, {rest}, glb {:.1} MB",
        glb.len() as f64 / 1e6
    )
}

fn verdict(value: f64, target: f64) -> &'static str {
    if value <= target { "met" } else { "MISSED" }
}

/// The facade's bays repeated over `storeys` × `bays`: each bay's pane, frame, walls and
/// brick infill, and a slab over each storey, the charge 12 m in front of the middle.
fn tower(storeys: u32, bays: u32) -> LoadedScene {
    let mut scene = LoadedScene::open("facade").unwrap();
    let objects = std::mem::take(&mut scene.scene.objects);
    // The template: bay 0-0's objects (named `*-0-0*`) and a slab.
    let bay: Vec<ObjectSpec> = objects
        .iter()
        .filter(|o| o.name.contains("-0-0"))
        .cloned()
        .collect();
    let slab = objects
        .iter()
        .find(|o| o.name.starts_with("slab"))
        .cloned()
        .expect("the facade has slabs");
    let (pitch_x, pitch_y) = (2.4, 3.0);
    let x0 = -0.5 * pitch_x * f64::from(bays - 1);
    let template_x = -3.6;
    for s in 0..storeys {
        for b in 0..bays {
            for o in &bay {
                let mut o = o.clone();
                o.name = o.name.replace("-0-0", &format!("-{s}-{b}"));
                o.position[0] += x0 + pitch_x * f64::from(b) - template_x;
                o.position[1] += pitch_y * f64::from(s);
                scene.scene.objects.push(o);
            }
        }
        if s > 0 {
            let mut o = slab.clone();
            o.name = format!("slab-{s}");
            o.position[1] = pitch_y * f64::from(s) - 0.1;
            if let ShapeSpec::Box { size } = &mut o.shape {
                size[0] = pitch_x * f64::from(bays) + 0.4;
            }
            scene.scene.objects.push(o);
        }
    }
    scene.scene.name = format!("tower-{storeys}x{bays}");
    scene
}

/// A pile of `shards` dropped onto the floor: on a grid of 10 × 10 columns in layers,
/// overlapping once they fall, each turned by a fixed rotation, as the shard's compound (`cuboids`
/// false) or as a cuboid of its box with its mass properties (`cuboids` true). Steps at the
/// bake's step until 2 s; returns (wall s, awake body-steps).
fn pile(shards: &[fracture::PaneShard], thickness: f64, cuboids: bool) -> (f64, u64) {
    let params = ContactParams::DEFAULT;
    let mut world =
        ContactWorld::new(&params, DVec3::new(0.0, -9.81, 0.0), Some(&Ground::DEFAULT)).unwrap();
    for (i, shard) in shards.iter().enumerate() {
        let k = i as f64;
        // A fixed sequence of turns (the golden angle), not a random one: the same in both piles.
        let axis = DVec3::new((k * 2.399).cos(), 0.7, (k * 2.399).sin()).normalize();
        let rotation = DQuat::from_axis_angle(axis, k * 1.3);
        // A 10 × 10 grid 8 cm apart (closer than a shard is wide), layers 3 cm apart.
        let (col, layer) = (i % 100, i / 100);
        let x = 0.08 * (col % 10) as f64 - 0.36;
        let z = 0.08 * (col / 10) as f64 - 0.36;
        let pose = Pose::new(DVec3::new(x, 0.1 + 0.03 * layer as f64, z), rotation);
        let mut setup =
            BodySetup::shard(shard, thickness, pose, i as u32, BlastLink::None).unwrap();
        if cuboids {
            let Shape::Pieces(pieces) = &setup.shape else {
                unreachable!()
            };
            let points: Vec<DVec3> = pieces.iter().flatten().copied().collect();
            setup.shape = Shape::bounding_box(&points);
        }
        world.add_body(setup).unwrap();
    }
    world.wake_all();
    let dt = bake::scene::SimulationSpec::default().contact_dt;
    let steps = (2.0 / dt).round() as usize;
    let mut body_steps = 0;
    let t = Instant::now();
    for k in 0..steps {
        world.step(dt).unwrap();
        if k % 4 == 3 {
            world.settle(4.0 * dt);
        }
        body_steps += world.activity().awake as u64;
    }
    (t.elapsed().as_secs_f64(), body_steps)
}

fn main() {
    let quick = std::env::var_os("SCALE_BENCH_QUICK").is_some();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("scale bench ({cores} cores; each timed once)");
    let only = std::env::var("SCALE_BENCH_ONLY").ok();
    let part = |name: &str| only.as_deref().is_none_or(|o| o == name);

    if part("window") {
        let window = LoadedScene::open("window").unwrap();
        let (one, _) = bake(&window, Some(1));
        let (all, baked) = bake(&window, None);
        println!(
            "  window: {all:.2} s on {cores} threads ({:.2}× its {one:.2} s on one), target ≤ 2 s: {}; {}",
            all / one,
            verdict(all, 2.0),
            describe(&baked)
        );
    }

    if part("facade") {
        let facade = LoadedScene::open("facade").unwrap();
        let (t, baked) = bake(&facade, None);
        println!(
            "  facade: {t:.2} s, target ≤ 30 s: {}; {}",
            verdict(t, 30.0),
            describe(&baked)
        );
    }

    if part("pile") {
        // The pile: the shards of a 0.6 m × 0.5 m pane of 6 mm glass, cracked from nine points.
        // Nine crack trees with the paper's variations: a few hundred shards.
        let params = FractureParams {
            crack_length: 0.012,
            origins: (0..9)
                .map(|k| DVec2::new(0.1 + 0.2 * (k % 3) as f64, 0.1 + 0.15 * (k / 3) as f64))
                .collect(),
            angle_variation_deg: 10.0,
            wiggle_probability: 0.2,
            wiggle_angle_deg: 15.0,
            ..FractureParams::DEFAULT
        };
        let slab = ShatterParams {
            thickness: 0.006,
            ..ShatterParams::DEFAULT
        };
        let shattered = shatter(&Outline::rectangle(0.6, 0.5).unwrap(), &params, &slab).unwrap();
        let shards: Vec<_> = shattered
            .shards
            .into_iter()
            .filter(|s| !is_speck(s))
            .collect();
        let (tc, nc) = pile(&shards, 0.006, false);
        let (tb, nb) = pile(&shards, 0.006, true);
        let (per_c, per_b) = (tc / nc as f64, tb / nb as f64);
        println!(
            "  pile of {} shards, 2 s: compounds {:.2} µs per awake body-step ({nc} body-steps, {tc:.2} s), \
         cuboids {:.2} µs ({nb}, {tb:.2} s): {:.2}×, target ≤ 1.5×: {}",
            shards.len(),
            per_c * 1e6,
            per_b * 1e6,
            per_c / per_b,
            verdict(per_c / per_b, 1.5)
        );
    }

    if !part("tower") {
        return;
    }
    let sizes: &[(u32, u32)] = if quick {
        &[(1, 1), (2, 2), (4, 4)]
    } else {
        &[(1, 1), (2, 2), (4, 4), (8, 6)]
    };
    let mut points = Vec::new();
    for &(storeys, bays) in sizes {
        let scene = tower(storeys, bays);
        let (t, baked) = bake(&scene, None);
        let moving = baked.bodies.iter().filter(|b| !b.fixed).count();
        let end = baked.times.last().copied().unwrap_or(0.0);
        println!(
            "  tower {storeys}×{bays} bays: {t:.2} s wall for {end:.2} s simulated; {}",
            describe(&baked)
        );
        points.push((moving as f64, t / end.max(1e-9)));
    }
    for w in points.windows(2) {
        let k = (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln();
        println!(
            "  growth {:.0} → {:.0} bodies: wall per simulated second ∝ bodies^{k:.2}",
            w[0].0, w[1].0
        );
    }
    let (first, last) = (points[0], points[points.len() - 1]);
    println!(
        "  growth exponent over {:.0} → {:.0} bodies: {:.2}",
        first.0,
        last.0,
        (last.1 / first.1).ln() / (last.0 / first.0).ln()
    );
}
