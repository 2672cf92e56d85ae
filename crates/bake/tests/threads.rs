//! Every core, the same bytes: the contact simulation on 1, 2 and 3 threads gives the same
//! `.glb`, byte for byte, on the window (shards handed over from the blast's integrator, then
//! rapier alone) and on the building front's first half second (rapier during the loading
//! too, twelve panes and their bricks). The brick wall's check is in `contacts.rs`.

use bake::scene::LoadedScene;
use bake::{Overrides, simulate};
use test_support::fnv1a;

/// The digest of `scene`'s `.glb` baked on `threads` threads for `duration` s (the scene's
/// own when `None`).
fn digest(scene: &LoadedScene, threads: usize, duration: Option<f64>) -> u64 {
    let baked = simulate(
        scene,
        &Overrides {
            threads: Some(threads),
            duration,
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap();
    assert!(baked.contacts.is_some(), "a contact simulation");
    fnv1a(&baked.to_document().to_glb().unwrap())
}

fn same_bytes_on_1_2_and_3_threads(name: &str, duration: Option<f64>) {
    let scene = LoadedScene::open(name).unwrap();
    // The three bakes side by side (each on its own pool): a test machine's cores all busy.
    let digests: Vec<u64> = std::thread::scope(|s| {
        let bakes: Vec<_> = (1..=3)
            .map(|t| {
                let scene = &scene;
                s.spawn(move || digest(scene, t, duration))
            })
            .collect();
        bakes.into_iter().map(|b| b.join().unwrap()).collect()
    });
    println!("{name}: {digests:#018x?}");
    assert!(
        digests.iter().all(|&d| d == digests[0]),
        "{name}: {digests:#018x?}"
    );
}

#[test]
fn the_window_bakes_to_the_same_bytes_on_any_thread_count() {
    same_bytes_on_1_2_and_3_threads("window", None);
}

#[test]
fn the_facade_bakes_to_the_same_bytes_on_any_thread_count() {
    same_bytes_on_1_2_and_3_threads("facade", Some(0.5));
}

#[test]
fn zero_threads_are_refused_naming_the_setting() {
    let scene = LoadedScene::open("window").unwrap();
    let e = simulate(
        &scene,
        &Overrides {
            threads: Some(0),
            ..Overrides::default()
        },
        |_| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("threads") && e.contains("[1, 1024]"), "{e}");
}
