//! The simulation: the scene's bodies in a blast [`World`], stepped and sampled at the frame
//! rate, ballistic (the paper's flight) or with rapier3d's contacts.

use web_time::Instant;

use blast_core::loading::LoadingStatus;
use blast_core::sim::{SimParams, World};
use glam::DVec3;

use super::bodies::{Bodies, add_bodies};
use super::expand::charges_of;
use super::materials::materials;
use super::{Baked, BakedBody, ContactSummary, Overrides, Timings};
use crate::contacts::ContactWorld;
use crate::error::BakeError;
use crate::scene::{Contacts, LoadedScene, SimulationSpec};

/// How long every moving body must stay slow to count as at rest, s.
const REST_HOLD: f64 = 0.25;
/// With contacts during the loading (bodies touching at the start), rapier's step while the
/// blast still loads, s: the world integrates the pulses at `dt` within it, at the poses of
/// rapier's last step, and rapier gets each body's summed impulse (see `crate::contacts`).
pub const LOADING_CONTACT_DT: f64 = 5e-4;

/// What a bake is doing ([`Progress::phase`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Growing the crack patterns and building the bodies.
    Fracture,
    /// The blast still loads some body.
    Loading,
    /// The loading is over and most awake bodies touch nothing: they are in the air.
    Flight,
    /// Most awake bodies touch something: they slide, tumble, bounce and come to rest.
    Settling,
}

impl Phase {
    /// Its name, as the progress bar shows it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fracture => "fracture",
            Self::Loading => "loading",
            Self::Flight => "flight",
            Self::Settling => "settling",
        }
    }
}

/// Where a bake stands, after each animation sample ([`simulate_with`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Samples done over samples at most, 0 to 1 (1 once it has ended, at rest or not).
    pub fraction: f64,
    /// Simulated time, s.
    pub time: f64,
    /// What it is doing.
    pub phase: Phase,
    /// Moving bodies awake: neither asleep (still waiting for the blast) nor frozen (at rest).
    /// Without contacts, every moving body the blast has struck.
    pub awake: usize,
    /// Moving bodies frozen once at rest (contacts only).
    pub frozen: usize,
}

/// Runs `scene` into a baked animation; `progress` gets the fraction of the samples done.
///
/// # Errors
/// A [`BakeError`] naming the scene file or mesh file and the problem; nothing is written.
pub fn simulate(
    scene: &LoadedScene,
    overrides: &Overrides,
    mut progress: impl FnMut(f64),
) -> Result<Baked, BakeError> {
    simulate_with(scene, overrides, |p| progress(p.fraction))
}

/// [`simulate`], with what the bake is doing after each sample (its [`Phase`] and how many
/// bodies are awake), for a progress bar that tells a user what a long bake is busy with.
/// A [`Simulation`] run to its end.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with(
    scene: &LoadedScene,
    overrides: &Overrides,
    mut progress: impl FnMut(Progress),
) -> Result<Baked, BakeError> {
    // A scene built or changed in code gets the same checks as one read from a file.
    scene.check()?;
    progress(Progress {
        fraction: 0.0,
        time: 0.0,
        phase: Phase::Fracture,
        awake: 0,
        frozen: 0,
    });
    let mut sim = Simulation::new(scene, overrides)?;
    while let Some(p) = sim.step()? {
        progress(p);
    }
    Ok(sim.finish())
}

/// A bake's simulation that runs a sample at a time: [`Simulation::new`] grows the crack
/// patterns and builds the bodies, each [`Simulation::step`] simulates up to the next
/// animation sample and records it, and [`Simulation::finish`] hands over the [`Baked`]
/// animation. For a caller that cannot block for a whole bake (a web page runs it a few
/// samples a frame) or wants to stop one: the steps are those of [`simulate_with`], so the
/// bytes are the same however the steps are spread out (tested).
pub struct Simulation {
    scene: LoadedScene,
    world: World,
    bodies: Vec<BakedBody>,
    meshes: Vec<crate::glb::Mesh>,
    panes: Vec<crate::shards::PaneReport>,
    timings: Timings,
    /// The sample times at most.
    times: Vec<f64>,
    /// The next sample.
    next: usize,
    run: Run,
    done: bool,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("scene", &self.scene.source)
            .field("bodies", &self.bodies.len())
            .field("next", &self.next)
            .field("samples", &self.times.len())
            .field("done", &self.done)
            .finish_non_exhaustive()
    }
}

/// How the bodies move between samples.
enum Run {
    /// The paper's ballistic flight (`contacts = "none"`).
    Ballistic {
        /// The bodies whose end of loading is recorded.
        loaded_seen: Vec<bool>,
    },
    /// rapier's contacts.
    Contacts(Box<ContactRun>),
}

/// The state of the contact simulation between samples.
struct ContactRun {
    contact: ContactWorld,
    time: f64,
    sampled: Vec<f64>,
    loaded_seen: Vec<bool>,
    /// The first sample and time of the current stretch with every body slow.
    slow_since: Option<(usize, f64)>,
    energy: Vec<f64>,
    loaded_at_sample: Option<usize>,
    rest_time: Option<f64>,
    ground: f64,
    /// Whether the blast loading still runs in blast-core's own integrator.
    in_world: bool,
    sample_dt: f64,
}

impl Simulation {
    /// Grows the scene's crack patterns and builds its bodies: everything before the first
    /// sample.
    ///
    /// # Errors
    /// As [`simulate`].
    pub fn new(scene: &LoadedScene, overrides: &Overrides) -> Result<Self, BakeError> {
        scene.check()?;
        // The platform-independent C maths functions, linked in (see `crate::fpmath`).
        #[cfg(target_os = "linux")]
        std::hint::black_box(crate::fpmath::linked());
        let t0 = Instant::now();
        let sim_spec = &scene.scene.simulation;
        let (fps, duration, seed) = settings(scene, overrides)?;
        let threads = threads(overrides)?;
        let charges = charges_of(scene)?;
        let world = World::with_charges(&charges, sim_params(sim_spec))
            .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
        let Bodies {
            world,
            bodies,
            meshes,
            setups,
            panes,
            fracture_s,
        } = add_bodies(scene, &charges, world, seed, threads)?;
        let mut timings = Timings {
            fracture: fracture_s,
            ..Timings::default()
        };
        let times = sample_times(duration, fps);
        let run = if sim_spec.contacts == Contacts::None {
            Run::Ballistic {
                loaded_seen: vec![false; bodies.len()],
            }
        } else {
            let mut contact = ContactWorld::new(
                &scene.source,
                &world,
                setups,
                scene.scene.ground.as_ref(),
                sim_spec.contacts,
                sim_spec.substeps,
                threads,
            )?;
            // Nothing in contact at the start (a pane in its frame, not a stacked wall): the
            // blast loading runs in blast-core's own integrator, exactly as without contacts,
            // and rapier takes the bodies over when it ends.
            let in_world = !contact.touching_at_start();
            Run::Contacts(Box::new(ContactRun {
                contact,
                time: 0.0,
                sampled: Vec::new(),
                loaded_seen: vec![false; bodies.len()],
                slow_since: None,
                energy: Vec::new(),
                loaded_at_sample: None,
                rest_time: None,
                ground: scene.scene.ground.map_or(0.0, |g| g.height),
                in_world,
                sample_dt: times.get(1).copied().unwrap_or(1.0),
            }))
        };
        // Reading the scene, building meshes and bodies; the fracture step is timed on its own.
        timings.setup = t0.elapsed().as_secs_f64() - timings.fracture;
        Ok(Self {
            scene: scene.clone(),
            world,
            bodies,
            meshes,
            panes,
            timings,
            times,
            next: 0,
            run,
            done: false,
        })
    }

    /// Simulates up to the next sample and records every body's pose there; returns where the
    /// bake stands then, or `None` once it has ended (the last sample, or every body at rest).
    ///
    /// # Errors
    /// As [`simulate`]; the simulation cannot go on after an error.
    pub fn step(&mut self) -> Result<Option<Progress>, BakeError> {
        if self.done || self.next >= self.times.len() {
            self.done = true;
            return Ok(None);
        }
        let ts = Instant::now();
        let k = self.next;
        self.next += 1;
        let result = match &mut self.run {
            Run::Ballistic { loaded_seen } => ballistic_sample(
                &self.scene,
                &mut self.world,
                &mut self.bodies,
                &self.times,
                k,
                loaded_seen,
            ),
            Run::Contacts(run) => contact_sample(
                &self.scene,
                &mut self.world,
                run,
                &mut self.bodies,
                &self.times,
                k,
            ),
        };
        self.timings.simulate += ts.elapsed().as_secs_f64();
        match result {
            Ok((progress, ended)) => {
                if ended || self.next >= self.times.len() {
                    self.done = true;
                }
                Ok(Some(progress))
            }
            Err(e) => {
                self.done = true;
                Err(e)
            }
        }
    }

    /// Whether the simulation has ended ([`Simulation::step`] returns `None` from now on).
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The baked animation: the samples recorded so far (all of them once
    /// [`Simulation::step`] has returned `None`).
    pub fn finish(self) -> Baked {
        let (times, contacts) = match self.run {
            Run::Ballistic { .. } => (self.times[..self.next.min(self.times.len())].to_vec(), None),
            Run::Contacts(run) => {
                let run = *run;
                (
                    run.sampled,
                    Some(ContactSummary {
                        rest_time: run.rest_time,
                        energy: run.energy,
                        loaded_at_sample: run.loaded_at_sample,
                        frozen: run.contact.frozen_count(),
                    }),
                )
            }
        };
        Baked {
            scene: self.scene,
            times,
            bodies: self.bodies,
            meshes: self.meshes,
            materials: materials(),
            panes: self.panes,
            world: self.world,
            timings: self.timings,
            contacts,
        }
    }
}

/// The frame rate (samples/s), the longest animation (s) and the pattern seed: the overrides,
/// else the scene's, checked.
fn settings(scene: &LoadedScene, overrides: &Overrides) -> Result<(f64, f64, u64), BakeError> {
    let sim_spec = &scene.scene.simulation;
    let fps = overrides.fps.unwrap_or(scene.scene.output.fps);
    let duration = overrides.duration.unwrap_or(sim_spec.max_duration());
    let seed = overrides.seed.unwrap_or(sim_spec.seed);
    if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
        return Err(BakeError::argument("fps", fps, "a number in [1, 1000]"));
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= 60.0) {
        return Err(BakeError::argument(
            "duration",
            duration,
            "a number of seconds in (0, 60]",
        ));
    }
    Ok((fps, duration, seed))
}

/// The contact simulation's thread count: the override, else every core the system offers.
fn threads(overrides: &Overrides) -> Result<usize, BakeError> {
    match overrides.threads {
        Some(n) if !(1..=1024).contains(&n) => {
            Err(BakeError::argument("threads", n, "an integer in [1, 1024]"))
        }
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// The world's parameters from the scene's `[simulation]` table.
fn sim_params(sim_spec: &SimulationSpec) -> SimParams {
    let mut params = SimParams::DEFAULT;
    params.gravity = DVec3::from_array(sim_spec.gravity);
    params.air_density = sim_spec.air_density;
    params.damping = sim_spec.damping;
    params.loading.occlusion = sim_spec.occlusion;
    params
}

/// The sample times, s: 0, 1/fps, … up to `duration` rounded to whole frames (at least one).
fn sample_times(duration: f64, fps: f64) -> Vec<f64> {
    let frames = (duration * fps).round().max(1.0) as usize;
    (0..=frames).map(|k| k as f64 / fps).collect()
}

/// The paper's ballistic flight up to sample `k` of `times`: `world` steps at the loading
/// time step until every body has finished loading, then at the ballistic one; every body's
/// pose is recorded. Returns the progress and whether the bake has ended (never, before the
/// last sample).
fn ballistic_sample(
    scene: &LoadedScene,
    world: &mut World,
    bodies: &mut [BakedBody],
    times: &[f64],
    k: usize,
    loaded_seen: &mut [bool],
) -> Result<(Progress, bool), BakeError> {
    let sim_spec = &scene.scene.simulation;
    let t = times[k];
    while world.time() < t - 1e-12 {
        let dt = if world.all_loaded() {
            sim_spec.ballistic_dt
        } else {
            sim_spec.dt
        };
        let dt = dt.min(t - world.time()).max(1e-9);
        world
            .step(dt)
            .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
        note_finished(world, bodies, loaded_seen, |_, id| {
            world.body(id).map_or(0.0, |r| r.linear_velocity().length())
        });
    }
    note_started(world, bodies);
    for b in bodies.iter_mut() {
        let pose = b
            .world_index
            .and_then(|id| world.body(id).ok())
            .map(|r| r.pose())
            .unwrap_or_default();
        b.poses.push(pose);
    }
    let awake = bodies
        .iter()
        .filter_map(|b| b.world_index)
        .filter(|&id| {
            !matches!(
                world.loading_status(id),
                Ok(blast_core::loading::LoadingStatus::Waiting) | Err(_)
            )
        })
        .count();
    Ok((
        Progress {
            fraction: (k + 1) as f64 / times.len() as f64,
            time: t,
            phase: if world.all_loaded() {
                Phase::Flight
            } else {
                Phase::Loading
            },
            awake,
            frozen: 0,
        },
        false,
    ))
}

/// Records when the blast first struck each body that it has struck by now and that has no
/// [`BakedBody::loading_started`] yet: the first strike on any of its panels, by any charge, as
/// the world's loading status gives it (between steps, at the front's arrival).
fn note_started(world: &World, bodies: &mut [BakedBody]) {
    for b in bodies.iter_mut().filter(|b| b.loading_started.is_none()) {
        b.loading_started = b
            .world_index
            .and_then(|id| world.loading_status(id).ok())
            .and_then(|status| match status {
                LoadingStatus::Waiting => None,
                LoadingStatus::Loading { since } => Some(since),
                LoadingStatus::Finished { since, .. } => since,
            });
    }
}

/// Records when each body that has just finished loading did, and its speed then
/// (`speed(body index, world index)`); `seen` marks the bodies already recorded.
fn note_finished(
    world: &World,
    bodies: &mut [BakedBody],
    seen: &mut [bool],
    speed: impl Fn(usize, usize) -> f64,
) {
    for (i, (b, seen)) in bodies.iter_mut().zip(seen.iter_mut()).enumerate() {
        if *seen {
            continue;
        }
        if let Some(id) = b.world_index
            && let Ok(Some(at)) = world.loading_finished_at(id)
        {
            *seen = true;
            b.loading_finished = Some(at);
            b.speed_after_loading = speed(i, id);
        }
    }
}

/// Kinetic plus potential energy of the moving bodies in `world`, J.
fn world_energy(world: &World, bodies: &[BakedBody], ground: f64) -> f64 {
    let g = world.params().gravity;
    bodies
        .iter()
        .filter(|b| !b.fixed)
        .filter_map(|b| world.body(b.world_index?).ok())
        .map(|r| r.kinetic_energy() - r.mass() * g.dot(r.center_of_mass() - DVec3::Y * ground))
        .sum()
}

/// The contact simulation up to sample `k` of `times`: blast loading into rapier at `dt`,
/// then rapier alone at `contact_dt`; every body's pose is recorded. The bake ends once every
/// moving body has been at rest for [`REST_HOLD`]: the animation then ends at the first
/// sample of that stretch (the samples after it are dropped).
fn contact_sample(
    scene: &LoadedScene,
    world: &mut World,
    run: &mut ContactRun,
    bodies: &mut [BakedBody],
    times: &[f64],
    k: usize,
) -> Result<(Progress, bool), BakeError> {
    let sim_spec = &scene.scene.simulation;
    let contact = &mut run.contact;
    let t = times[k];
    while run.time < t - 1e-12 {
        if run.in_world {
            let dt = sim_spec.dt.min(t - run.time).max(1e-9);
            world
                .step(dt)
                .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
            run.time += dt;
            note_finished(world, bodies, &mut run.loaded_seen, |_, id| {
                world.body(id).map_or(0.0, |r| r.linear_velocity().length())
            });
            if world.all_loaded() {
                contact.take_over(&scene.source, world)?;
                run.in_world = false;
            }
            continue;
        }
        let loading = !world.all_loaded();
        let dt = if loading {
            sim_spec.contact_dt.min(LOADING_CONTACT_DT).max(sim_spec.dt)
        } else {
            sim_spec.contact_dt
        };
        let dt = dt.min(t - run.time).max(1e-9);
        run.time += contact.step(&scene.source, world, dt, loading.then_some(sim_spec.dt))?;
        if loading {
            note_finished(world, bodies, &mut run.loaded_seen, |i, _| {
                contact.velocity(i).length()
            });
        }
    }
    note_started(world, bodies);
    for (i, b) in bodies.iter_mut().enumerate() {
        let pose = match b.world_index {
            Some(id) if run.in_world => world.body(id).map(|r| r.pose()).unwrap_or_default(),
            _ => contact.pose(i),
        };
        b.poses.push(pose);
    }
    run.sampled.push(t);
    run.energy.push(if run.in_world {
        world_energy(world, bodies, run.ground)
    } else {
        contact.after_sample(run.sample_dt);
        contact.energy(run.ground)
    });
    if run.loaded_at_sample.is_none() && world.all_loaded() {
        run.loaded_at_sample = Some(k);
    }
    let activity = contact.activity();
    let mut report = Progress {
        fraction: (k + 1) as f64 / times.len() as f64,
        time: t,
        phase: if !world.all_loaded() {
            Phase::Loading
        } else if 2 * activity.flying > activity.awake {
            Phase::Flight
        } else {
            Phase::Settling
        },
        awake: activity.awake,
        frozen: activity.frozen,
    };
    if world.all_loaded() && contact.all_slow() {
        let (first, since) = *run.slow_since.get_or_insert((k, t));
        if t - since >= REST_HOLD - 1e-9 {
            // End at the first sample of the rest.
            run.sampled.truncate(first + 1);
            run.energy.truncate(first + 1);
            for b in bodies.iter_mut() {
                b.poses.truncate(first + 1);
            }
            report.fraction = 1.0;
            run.rest_time = Some(since);
            return Ok((report, true));
        }
    } else {
        run.slow_since = None;
    }
    Ok((report, false))
}

#[cfg(test)]
mod tests {
    use blast_core::body::Pose;
    use blast_core::curves::{Burst, Charge};
    use blast_core::mesh::Mesh;
    use blast_core::panel::PanelGranularity;
    use glam::DQuat;

    use super::super::testing::scene;
    use super::*;

    const G: f64 = 9.81;

    /// A 0.2 m concrete cube at (0, `y`, 0), still air, and `charge` (a `[[charges]]` table's
    /// fields); `extra` is appended to `[simulation]`.
    fn cube_scene(y: f64, charge: &str, contacts: &str, extra: &str) -> LoadedScene {
        scene(&format!(
            "[[charges]]\n{charge}\n\
             [[objects]]\nname = 'cube'\nshape = {{ kind = 'box', size = [0.2, 0.2, 0.2] }}\n\
             position = [0.0, {y:?}, 0.0]\n\
             [ground]\n\
             [simulation]\ncontacts = '{contacts}'\nair_density = 0.0\n{extra}"
        ))
    }

    /// A cube the blast does not reach in time (a test of the stepping and sampling alone):
    /// with nothing holding it, it falls as ½ g t² from rest, sampled at every frame.
    #[test]
    fn an_unheld_box_falls_half_g_t_squared() {
        let s = cube_scene(
            2.0,
            "position = [300.0, 2.0, 0.0]\nmass = 1000.0",
            "none",
            "dt = 1e-3\n",
        );
        // 1000 kg at 300 m: the front (Z = 30 m/kg^⅓) arrives after 0.8 s.
        let charge = Charge::new(DVec3::new(300.0, 2.0, 0.0), 1000.0, Burst::FreeAir).unwrap();
        let mut params = sim_params(&s.scene.simulation);
        params.hold_until_struck = false;
        let mut world = World::new(charge, params).unwrap();
        let mesh = Mesh::cuboid(DVec3::splat(0.2)).unwrap();
        let start = Pose::new(DVec3::new(0.0, 2.0, 0.0), DQuat::IDENTITY);
        let id = world
            .add_body(&mesh, 2400.0, PanelGranularity::MERGE_COPLANAR, start)
            .unwrap();
        let mut bodies = vec![BakedBody {
            name: "cube".into(),
            mesh: 0,
            fixed: false,
            fragment: false,
            poses: Vec::new(),
            mass: 19.2,
            front_area: 0.0,
            loading_started: None,
            loading_finished: None,
            speed_after_loading: 0.0,
            world_index: Some(id),
            pane: None,
        }];
        let times = sample_times(0.5, 30.0);
        let mut calls = Vec::new();
        let mut seen = vec![false; bodies.len()];
        for k in 0..times.len() {
            let (p, ended) =
                ballistic_sample(&s, &mut world, &mut bodies, &times, k, &mut seen).unwrap();
            assert!(!ended, "the flight ends with its last sample only");
            calls.push(p);
        }
        assert_eq!(bodies[0].poses.len(), times.len());
        for (pose, &t) in bodies[0].poses.iter().zip(&times) {
            let want = 2.0 - 0.5 * G * t * t;
            assert!(
                (pose.position.y - want).abs() < 1e-12,
                "t = {t}: {} against {want}",
                pose.position.y
            );
            assert!(pose.position.x.abs() < 1e-12 && pose.position.z.abs() < 1e-12);
        }
        assert_eq!(bodies[0].loading_finished, None);
        // Progress after every sample, ending at 1; no body struck, so none awake.
        assert_eq!(calls.len(), times.len());
        let fractions: Vec<f64> = calls.iter().map(|p| p.fraction).collect();
        assert_eq!(fractions.last(), Some(&1.0));
        assert!(fractions.windows(2).all(|w| w[0] < w[1]));
        assert!(
            calls
                .iter()
                .all(|p| p.awake == 0 && p.phase == Phase::Loading)
        );
    }

    #[test]
    fn a_box_the_front_has_not_reached_stays_where_it_is() {
        // The front of 1000 kg at 300 m needs 0.8 s; the bake lasts 0.5 s, and a body waits
        // for its first strike before gravity acts (a wall stands on its footing).
        let s = cube_scene(
            2.0,
            "position = [300.0, 2.0, 0.0]\nmass = 1000.0",
            "none",
            "duration = 0.5\n",
        );
        let b = simulate(&s, &Overrides::default(), |_| {}).unwrap();
        assert_eq!(b.times.len(), 31);
        assert!(b.contacts.is_none());
        let cube = &b.bodies[0];
        assert!(
            cube.poses
                .iter()
                .all(|p| p.position.distance(DVec3::new(0.0, 2.0, 0.0)) < 1e-12)
        );
        assert_eq!(cube.loading_finished, None);
    }

    /// A cube blown sideways by a small charge level with it: once the blast has passed it
    /// flies at a constant horizontal speed and falls with g (no air, no contacts).
    #[test]
    fn a_blown_box_flies_straight_and_falls_with_g() {
        let s = cube_scene(
            2.0,
            "position = [1.0, 2.0, 0.0]\nmass = 0.05",
            "none",
            "duration = 0.5\n",
        );
        let fps = 60.0;
        let b = simulate(
            &s,
            &Overrides {
                fps: Some(fps),
                ..Overrides::default()
            },
            |_| {},
        )
        .unwrap();
        let cube = &b.bodies[0];
        let finished = cube.loading_finished.expect("the blast loads the cube");
        assert!(finished > 0.0 && finished < 0.05, "{finished}");
        let after: Vec<(f64, DVec3)> = b
            .times
            .iter()
            .zip(&cube.poses)
            .filter(|&(&t, _)| t > finished)
            .map(|(&t, p)| (t, p.position))
            .collect();
        assert!(after.len() > 20);
        let dt = 1.0 / fps;
        for w in after.windows(3) {
            let [(_, a), (_, b), (_, c)] = [w[0], w[1], w[2]];
            // Constant acceleration: second differences of −g·Δt² in y, none in x and z.
            let second = a - 2.0 * b + c;
            assert!((second.y + G * dt * dt).abs() < 1e-9, "{second}");
            assert!(second.x.abs() < 1e-9 && second.z.abs() < 1e-9, "{second}");
        }
        // Pushed away from the charge, along −x; the speed when the loading ended is the
        // horizontal speed and the fall's vertical speed by then.
        let (t0, p0) = after[0];
        let (t1, p1) = after[after.len() - 1];
        let vx = (p1.x - p0.x) / (t1 - t0);
        assert!(vx < -0.1, "{vx}");
        let v = cube.speed_after_loading;
        assert!(
            v >= vx.abs() * (1.0 - 1e-9)
                && v <= (vx * vx + (G * finished).powi(2)).sqrt() * (1.0 + 1e-9),
            "{v} {vx}"
        );
        // It fell no further than from rest at t = 0, and at least as far as from rest at
        // the end of the loading.
        let drop = 2.0 - p1.y;
        assert!(drop <= 0.5 * G * t1 * t1 + 1e-6, "{drop}");
        assert!(drop >= 0.5 * G * (t1 - finished).powi(2) - 1e-6, "{drop}");
    }

    #[test]
    fn with_contacts_a_blown_box_lands_and_the_animation_ends_at_rest() {
        let s = cube_scene(
            0.5,
            "position = [1.0, 0.5, 0.0]\nmass = 0.05",
            "ground",
            "duration = 5.0\n",
        );
        let mut reports = Vec::new();
        let b = simulate_with(&s, &Overrides::default(), |p| reports.push(p)).unwrap();
        let summary = b.contacts.as_ref().unwrap();
        let rest = summary.rest_time.expect("the cube comes to rest");
        // The progress tells the phases in order: the fracture (set-up), the loading, the
        // flight, the settling; at the end nothing is awake, the cube frozen or asleep.
        let first = |phase| reports.iter().position(|p| p.phase == phase);
        let order = [
            Phase::Fracture,
            Phase::Loading,
            Phase::Flight,
            Phase::Settling,
        ]
        .map(first);
        assert!(order.iter().all(Option::is_some), "{order:?}");
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
        let flight = &reports[order[2].unwrap()];
        assert_eq!(flight.awake, 1);
        let last = reports.last().unwrap();
        assert_eq!((last.fraction, last.awake), (1.0, 0), "{last:?}");
        assert!((last.time - rest).abs() < 0.3, "{last:?}");
        // The animation ends at the first sample of the rest.
        assert_eq!(b.times.last(), Some(&rest));
        assert_eq!(summary.energy.len(), b.times.len());
        assert!(b.bodies[0].poses.len() == b.times.len());
        // On the ground (y = 0), on a face: its centre half its size up, within the contact
        // skin, and upright or turned by quarter turns.
        let end = b.bodies[0].poses.last().unwrap();
        assert!((end.position.y - 0.1).abs() < 5e-3, "{}", end.position);
        let up = end.rotation * DVec3::Y;
        assert!(up.abs().max_element() > 0.999, "{up}");
        // It lost the energy it had when the loading ended.
        let first = summary.loaded_at_sample.unwrap();
        assert!(summary.energy[first] > *summary.energy.last().unwrap());
    }

    #[test]
    fn frame_rate_and_duration_out_of_range_are_refused() {
        let s = cube_scene(2.0, "position = [1.0, 2.0, 0.0]\nmass = 0.05", "none", "");
        for (o, needle) in [
            (
                Overrides {
                    fps: Some(0.5),
                    ..Overrides::default()
                },
                "[1, 1000]",
            ),
            (
                Overrides {
                    fps: Some(f64::NAN),
                    ..Overrides::default()
                },
                "[1, 1000]",
            ),
            (
                Overrides {
                    fps: Some(1001.0),
                    ..Overrides::default()
                },
                "[1, 1000]",
            ),
            (
                Overrides {
                    duration: Some(0.0),
                    ..Overrides::default()
                },
                "(0, 60]",
            ),
            (
                Overrides {
                    duration: Some(60.5),
                    ..Overrides::default()
                },
                "(0, 60]",
            ),
        ] {
            let e = simulate(&s, &o, |_| {}).unwrap_err().to_string();
            let arg = if o.fps.is_some() { "fps" } else { "duration" };
            assert!(e.contains(arg) && e.contains(needle), "{o:?}: {e}");
        }
        let seeded = Overrides {
            seed: Some(9),
            fps: Some(24.0),
            duration: Some(2.0),
            ..Overrides::default()
        };
        assert_eq!(settings(&s, &seeded).unwrap(), (24.0, 2.0, 9));
        // The scene's own: 60 fps, 1 s without contacts, seed 1.
        assert_eq!(settings(&s, &Overrides::default()).unwrap(), (60.0, 1.0, 1));
    }

    #[test]
    fn sample_times_are_whole_frames_from_zero() {
        let t = sample_times(1.0, 60.0);
        assert_eq!(t.len(), 61);
        assert_eq!((t[0], t[60]), (0.0, 1.0));
        assert!(
            t.windows(2)
                .all(|w| (w[1] - w[0] - 1.0 / 60.0).abs() < 1e-15)
        );
        // Rounded to the nearest frame, and at least one.
        assert_eq!(sample_times(0.26, 10.0).len(), 4);
        assert_eq!(sample_times(1e-6, 30.0), [0.0, 1.0 / 30.0]);
    }

    #[test]
    fn the_worlds_parameters_come_from_the_scene() {
        let s = cube_scene(
            2.0,
            "position = [1.0, 2.0, 0.0]\nmass = 0.05",
            "none",
            "gravity = [0.0, -1.62, 0.0]\ndamping = 1000.0\nocclusion = false\n",
        );
        let p = sim_params(&s.scene.simulation);
        assert_eq!(p.gravity, DVec3::new(0.0, -1.62, 0.0));
        assert_eq!(p.air_density, 0.0);
        assert_eq!(p.damping, 1000.0);
        assert!(!p.loading.occlusion);
        // The rest as blast-core's defaults: bodies wait for the blast.
        assert!(p.hold_until_struck);
        assert_eq!(p.drag_coefficient, SimParams::DEFAULT.drag_coefficient);
    }
}
