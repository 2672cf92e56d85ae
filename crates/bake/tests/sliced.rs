//! A bake run a sample at a time ([`bake::Simulation`], as the browser viewer runs it across
//! frames) writes the same bytes as the bake in one call, even with another bake's steps in
//! between.

use bake::scene::LoadedScene;
use bake::{Overrides, Simulation};

fn overrides(duration: f64) -> Overrides {
    Overrides {
        duration: Some(duration),
        ..Overrides::default()
    }
}

/// The window (contacts; the loading in blast-core's integrator, then rapier) and the
/// brick wall (touching at the start: rapier from the first step), and the window without
/// contacts (the paper's flight), stepped in turn, one sample each: each .glb is the
/// one-call bake's to the byte.
#[test]
fn interleaved_sample_by_sample_bakes_give_the_same_bytes() {
    let window = LoadedScene::open("window").unwrap();
    let wall = LoadedScene::open("brick-wall").unwrap();
    let mut flight = window.clone();
    flight.scene.simulation.contacts = bake::scene::Contacts::None;
    let runs = [(&window, 0.4), (&wall, 0.3), (&flight, 0.4)];
    let mut sims: Vec<Simulation> = runs
        .iter()
        .map(|(s, d)| Simulation::new(s, &overrides(*d)).unwrap())
        .collect();
    let mut steps = vec![0usize; sims.len()];
    let mut last = vec![0.0f64; sims.len()];
    while sims.iter().any(|s| !s.is_done()) {
        for (i, sim) in sims.iter_mut().enumerate() {
            if let Some(p) = sim.step().unwrap() {
                steps[i] += 1;
                assert!(p.time > last[i] || steps[i] == 1, "time goes on");
                assert!((0.0..=1.0).contains(&p.fraction));
                last[i] = p.time;
            }
        }
    }
    for (((scene, d), sim), n) in runs.iter().zip(sims).zip(steps) {
        let sliced = sim.finish();
        assert_eq!(sliced.times.len(), n, "one sample a step");
        let whole = bake::simulate(scene, &overrides(*d), |_| {}).unwrap();
        let (a, b) = (
            sliced.to_document().to_glb().unwrap(),
            whole.to_document().to_glb().unwrap(),
        );
        assert!(
            a == b,
            "{}: {} against {} bytes",
            scene.source,
            a.len(),
            b.len()
        );
    }
}
