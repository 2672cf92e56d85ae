//! The contact simulation (`[simulation] contacts`), on the built-in `window` scene:
//! the shards land on the floor and stay above it, pass through neither the frame nor the
//! wall, lose energy once the blast is over and come to rest; and they leave the blast with
//! the velocities and the momentum of the ballistic reference (`contacts = "none"`).

use bake::glb::Vertex;
use bake::scene::{Contacts, LoadedScene};
use bake::{Baked, Overrides, simulate};
use blast_core::glam::DVec3;

fn landing(contacts: Contacts, seconds: Option<f64>) -> Baked {
    let mut scene = LoadedScene::open("window").unwrap();
    scene.scene.simulation.contacts = contacts;
    simulate(
        &scene,
        &Overrides {
            fps: Some(30.0),
            duration: seconds,
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap()
}

fn vertices(baked: &Baked, body: usize) -> Vec<DVec3> {
    baked.meshes[baked.bodies[body].mesh]
        .vertices
        .iter()
        .map(|v: &Vertex| DVec3::from_array(v.position.map(f64::from)))
        .collect()
}

/// One bake to rest, checked five ways:
/// - no shard is ever more than 1 cm below the ground (every vertex of its mesh, every
///   sample), and at the end every shard lies within 5 cm of the floor;
/// - no shard passes through the frame or the wall (no shard's centre is ever inside a fixed
///   box);
/// - once every body has finished loading, kinetic plus potential energy never grows by more
///   than 0.1 % of its value at the end of loading per sample (rapier's position corrections),
///   and the landing takes most of it away;
/// - everything comes to rest before the 6 s the scene allows, and the animation ends there;
/// - a body at rest emits no further keyframes: its glTF track ends at its last move, on the
///   body's final pose. The floor is in the file.
#[test]
fn shards_land_pass_through_nothing_lose_energy_and_rest() {
    let baked = landing(Contacts::Full, None);
    let ground = baked
        .scene
        .scene
        .ground
        .expect("the scene has a ground")
        .height;

    // Floor, frame and wall.
    let fixed: Vec<(String, DVec3, DVec3)> = baked
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.fixed)
        .map(|(i, b)| {
            let p = b.poses[0];
            let (lo, hi) = vertices(&baked, i).iter().fold(
                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
                |(lo, hi), &q| {
                    let w = p.transform_point(q);
                    (lo.min(w), hi.max(w))
                },
            );
            (b.name.clone(), lo, hi)
        })
        .collect();
    assert_eq!(fixed.len(), 8, "frame and wall");
    let mut lowest = f64::INFINITY;
    let (mut landed, mut shards) = (0, 0);
    for (i, body) in baked.bodies.iter().enumerate().filter(|(_, b)| b.fragment) {
        shards += 1;
        let v = vertices(&baked, i);
        for pose in &body.poses {
            let low = v
                .iter()
                .map(|&q| pose.transform_point(q).y)
                .fold(f64::INFINITY, f64::min);
            lowest = lowest.min(low);
            for (name, lo, hi) in &fixed {
                // Shrunk by 2 mm: a shard resting against a face is not inside.
                let c = pose.position;
                let inside = c.cmpgt(*lo + 0.002).all() && c.cmplt(*hi - 0.002).all();
                assert!(!inside, "{} inside {name} at {c}", body.name);
            }
        }
        let last = body.poses.last().unwrap();
        let high = v
            .iter()
            .map(|&q| last.transform_point(q).y)
            .fold(f64::NEG_INFINITY, f64::max);
        if high < ground + 0.05 {
            landed += 1;
        }
    }
    println!("lowest point {lowest:.4} m; {landed} of {shards} shards within 5 cm of the floor");
    assert!(lowest > ground - 0.01, "{lowest}");
    assert_eq!(landed, shards);

    // Energy.
    let summary = baked.contacts.as_ref().expect("a contact simulation");
    let start = summary.loaded_at_sample.expect("loading finished");
    let e = &summary.energy[start..];
    let worst = e.windows(2).map(|w| w[1] - w[0]).fold(f64::MIN, f64::max);
    println!(
        "energy at the end of loading {:.3} J, at rest {:.3} J, largest rise per sample {:.2e} J",
        e[0],
        e[e.len() - 1],
        worst
    );
    assert!(
        e[e.len() - 1] < 0.05 * e[0],
        "the landing takes energy away"
    );
    assert!(worst <= 1e-3 * e[0], "{worst} J against {} J", e[0]);

    // Rest.
    let rest = summary.rest_time.expect("everything comes to rest");
    println!(
        "at rest after {rest:.2} s; {} of {shards} frozen once settled",
        summary.frozen
    );
    assert!(rest < 6.0);
    assert!(
        (baked.times.last().unwrap() - rest).abs() < 1e-9,
        "the animation ends at rest"
    );

    // Tracks.
    let doc = baked.to_document();
    let anim = &doc.animations[0];
    let frames = anim.times.len();
    let shorter = anim
        .tracks
        .iter()
        .filter(|t| t.translations.len() < frames)
        .count();
    println!(
        "{shorter} of {} tracks end before the last of {frames} samples",
        anim.tracks.len()
    );
    assert!(shorter > anim.tracks.len() / 2);
    for t in &anim.tracks {
        let body = &baked.bodies[t.node];
        let last = body.poses.last().unwrap().position.as_vec3().to_array();
        assert_eq!(*t.translations.last().unwrap(), last, "{}", body.name);
    }
    assert!(doc.nodes.iter().any(|n| n.name == "ground"));
    doc.to_glb().expect("a valid file");
}

/// Nothing touches anything while the blast loads the pane's shards (the floor is 0.8 m below
/// the pane; shards of one pane are held apart), so the loading runs in blast-core's own
/// integrator and rapier takes over when it ends: each shard leaves loading with its
/// ballistic (`"none"`) speed to 1e-9, and the blast gives the same total momentum.
#[test]
fn free_shards_leave_the_blast_as_in_ballistic_flight() {
    let loading = Some(0.05);
    let contact = landing(Contacts::Full, loading);
    let ballistic = landing(Contacts::None, loading);
    assert_eq!(contact.bodies.len(), ballistic.bodies.len());
    let mut worst = 0.0f64;
    let (mut p_contact, mut p_ballistic) = (DVec3::ZERO, DVec3::ZERO);
    for (a, b) in contact.bodies.iter().zip(&ballistic.bodies) {
        if !a.fragment {
            continue;
        }
        assert_eq!(a.name, b.name);
        assert!(a.loading_finished.is_some() && b.loading_finished.is_some());
        let (va, vb) = (a.speed_after_loading, b.speed_after_loading);
        worst = worst.max((va - vb).abs() / vb);
        let id = a.world_index.unwrap();
        p_contact += contact.world.received_impulse(id).unwrap().linear;
        p_ballistic += ballistic.world.received_impulse(id).unwrap().linear;
    }
    let momentum = (p_contact - p_ballistic).length() / p_ballistic.length();
    println!(
        "largest speed difference {worst:.2e}, momentum difference {momentum:.2e} (of {:.3} N s)",
        p_ballistic.length()
    );
    assert!(worst <= 1e-9, "{worst}");
    assert!(momentum <= 1e-9, "{momentum}");
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The contact simulation is deterministic: the brick wall (rapier all the way, the bricks
/// stand on the ground from the start) bakes to the same bytes on 1, 2 and 3 threads, and to
/// the committed digest (rapier's `enhanced-determinism`: the same on every platform and for
/// any thread count). Update the digest when a change of the bake is intended.
#[test]
fn the_brick_wall_with_contacts_bakes_to_the_same_bytes() {
    let scene = LoadedScene::open("brick-wall").unwrap();
    assert_eq!(scene.scene.simulation.contacts, Contacts::Full);
    let bake = |threads| {
        let dir = tempfile::tempdir().unwrap();
        let overrides = Overrides {
            threads: Some(threads),
            ..Overrides::default()
        };
        let report = bake::bake(&scene, &overrides, dir.path(), |_| {}).unwrap();
        let summary = report
            .baked
            .contacts
            .as_ref()
            .expect("a contact simulation");
        assert!(summary.rest_time.is_some(), "the bricks come to rest");
        (std::fs::read(&report.files[0]).unwrap(), report.baked)
    };
    let (first, baked) = bake(1);
    assert!(first == bake(2).0, "2 threads, other bytes");
    assert!(first == bake(3).0, "3 threads, other bytes");
    bricks_rest_on_the_ground_apart(&baked);
    let digest = fnv1a(&first);
    println!("brick-wall.glb FNV-1a digest: {digest:#018x}");
    assert_eq!(digest, BRICK_WALL_DIGEST);
}

const BRICK_WALL_DIGEST: u64 = 0x89da_8bb0_abfb_2b33;

/// A box: centre, unit axes, half extents.
type Obb = (DVec3, [DVec3; 3], DVec3);

/// How deep two boxes overlap, m: the least overlap of their projections over the 15
/// separating axes (0 when some axis separates them).
fn overlap(a: &Obb, b: &Obb) -> f64 {
    let mut axes: Vec<DVec3> = a.1.iter().chain(&b.1).copied().collect();
    for u in a.1 {
        for v in b.1 {
            let c = u.cross(v);
            if c.length() > 1e-9 {
                axes.push(c.normalize());
            }
        }
    }
    let radius = |o: &Obb, n: DVec3| (0..3).map(|k| o.2[k] * o.1[k].dot(n).abs()).sum::<f64>();
    axes.iter()
        .map(|&n| radius(a, n) + radius(b, n) - (b.0 - a.0).dot(n).abs())
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// The bricks end on the ground behind where the wall stood (away from the charge), none more
/// than 1 cm in the ground at any frame and none inside another by 5 mm or more.
fn bricks_rest_on_the_ground_apart(baked: &Baked) {
    let half = DVec3::new(0.215, 0.065, 0.1025) * 0.5;
    let mut boxes: Vec<Obb> = Vec::new();
    let (mut lowest, mut behind) = (f64::INFINITY, 0);
    for (i, b) in baked.bodies.iter().enumerate() {
        let v = vertices(baked, i);
        for pose in &b.poses {
            let low = v
                .iter()
                .map(|&q| pose.transform_point(q).y)
                .fold(f64::INFINITY, f64::min);
            lowest = lowest.min(low);
        }
        let last = b.poses.last().unwrap();
        if last.position.z < 0.0 {
            behind += 1;
        }
        let axes = [DVec3::X, DVec3::Y, DVec3::Z].map(|a| last.transform_vector(a));
        boxes.push((last.position, axes, half));
    }
    // The measure itself: a brick overlaps itself by its thinnest extent.
    assert!((overlap(&boxes[0], &boxes[0]) - 2.0 * half.y).abs() < 1e-9);
    let mut deepest = 0.0f64;
    for a in 0..boxes.len() {
        for b in a + 1..boxes.len() {
            deepest = deepest.max(overlap(&boxes[a], &boxes[b]));
        }
    }
    let highest = boxes
        .iter()
        .map(|o| o.0.y)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "bricks: lowest point {lowest:.4} m, highest centre at rest {highest:.3} m, {behind} of {} behind the wall, deepest overlap {:.1} mm",
        boxes.len(),
        deepest * 1e3
    );
    assert!(lowest > -0.01, "{lowest}");
    assert!(deepest < 0.005, "{deepest}");
    assert_eq!(behind, boxes.len());
    assert!(highest < 0.5, "{highest}");
}
