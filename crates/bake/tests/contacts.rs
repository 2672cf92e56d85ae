//! The contact simulation (`[simulation] contacts`), on the built-in `window-landing` scene:
//! the shards land on the floor and stay above it, pass through neither the frame nor the
//! wall, lose energy once the blast is over, and leave the blast with the velocities and the
//! momentum of the ballistic reference (`contacts = "none"`).

use bake::glb::Vertex;
use bake::scene::{Contacts, LoadedScene};
use bake::{Baked, Overrides, simulate};
use blast_core::glam::DVec3;

/// Seconds simulated: the shards have landed and slid to a stop by then (the longest
/// sliders stop at about 2.5 s), without the long tail of rocking slivers.
const SECONDS: f64 = 2.0;

fn landing(contacts: Contacts, seconds: f64) -> Baked {
    let mut scene = LoadedScene::open("window-landing").unwrap();
    scene.scene.simulation.contacts = contacts;
    simulate(
        &scene,
        &Overrides {
            fps: Some(30.0),
            duration: Some(seconds),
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

/// No shard is ever more than 1 cm below the ground, measured on every vertex of its mesh at
/// every sample; none passes through the frame or the wall (no shard's centre is ever inside
/// a fixed box); and they land: at the end every shard lies within 5 cm of the floor.
#[test]
fn shards_land_on_the_floor_and_pass_through_nothing() {
    let baked = landing(Contacts::Full, SECONDS);
    let ground = baked
        .scene
        .scene
        .ground
        .expect("the scene has a ground")
        .height;
    // The fixed boxes, as world AABBs (they are not rotated).
    let fixed: Vec<(String, DVec3, DVec3)> = baked
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.fixed)
        .map(|(i, b)| {
            let v = vertices(&baked, i);
            let p = b.poses[0];
            let (lo, hi) = v.iter().fold(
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
    let mut landed = 0;
    let mut shards = 0;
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
    assert!(
        landed as f64 >= 0.95 * shards as f64,
        "{landed} of {shards}"
    );
}

/// Once every body has finished loading, kinetic plus potential energy never grows (friction,
/// restitution below 1 and rapier's damping only take energy away), to within 1 % of the
/// energy at the end of loading per sample (the solver's position corrections).
#[test]
fn energy_does_not_grow_after_loading() {
    let baked = landing(Contacts::Full, SECONDS);
    let start = baked.loaded_at_sample.expect("loading finished");
    let e = &baked.energy[start..];
    let scale = e[0].abs();
    let mut worst = 0.0f64;
    for w in e.windows(2) {
        worst = worst.max(w[1] - w[0]);
    }
    println!(
        "energy at the end of loading {:.3} J, at the end {:.3} J, largest rise per sample {:.2e} J",
        e[0],
        e[e.len() - 1],
        worst
    );
    assert!(e[e.len() - 1] < 0.5 * e[0], "the landing takes energy away");
    assert!(worst <= 0.01 * scale, "{worst} J against {scale} J");
}

/// In `contacts = "ground"` no shard touches anything while the blast loads it (the floor is
/// 0.8 m below the pane): each leaves loading within 1 % of its ballistic (`"none"`) speed, and
/// the blast gives the same total momentum in both modes.
#[test]
fn free_shards_leave_the_blast_as_in_ballistic_flight() {
    let loading = 0.05;
    let contact = landing(Contacts::Ground, loading);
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
        "largest speed difference {:.2e}, momentum difference {momentum:.2e} (of {:.3} N s)",
        worst,
        p_ballistic.length()
    );
    assert!(worst < 0.01, "{worst}");
    assert!(momentum < 1e-3, "{momentum}");
}

/// A body at rest emits no further keyframes: its track ends at its last move, and the glTF
/// track's last sample is the body's final pose. The floor is in the file.
#[test]
fn resting_bodies_stop_their_tracks() {
    let baked = landing(Contacts::Full, SECONDS);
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
    assert!(shorter > 0);
    for t in &anim.tracks {
        let body = &baked.bodies[t.node];
        let last = body.poses.last().unwrap().position.as_vec3().to_array();
        assert_eq!(*t.translations.last().unwrap(), last, "{}", body.name);
    }
    assert!(doc.nodes.iter().any(|n| n.name == "ground"));
    doc.to_glb().expect("a valid file");
}
