//! Running a simulation without freezing the UI, and stopping one: on a thread on the
//! desktop; in the browser, which has no threads, a few samples at a time between frames.
//!
//! Both run the bake's [`bake::Simulation`] step by step, so a simulation gives the same
//! bytes in the browser as on the desktop and as `bake` (the steps are those of
//! [`bake::simulate_with`], however they are spread out).

use std::sync::{Arc, Mutex};

use eframe::egui;

use super::{LoadedScene, Simulated, simulated};
use crate::platform::Instant;

/// Where a running simulation stands, for the progress bar.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Status {
    /// Samples done over samples at most, 0 to 1.
    pub fraction: f64,
    /// What it is doing: its phase, the simulated time and the bodies awake.
    pub text: String,
}

impl Status {
    fn of(p: &bake::Progress) -> Self {
        Self {
            fraction: p.fraction.clamp(0.0, 1.0),
            text: match p.phase {
                bake::Phase::Fracture => "fracture".into(),
                phase => format!("{} {:.2} s, {} awake", phase.name(), p.time, p.awake),
            },
        }
    }
}

/// The message of a simulation stopped by [`Runner::cancel`].
pub const CANCELLED: &str = "simulation cancelled";

/// A simulation in progress.
#[derive(Debug)]
pub struct Runner {
    status: Arc<Mutex<Status>>,
    #[cfg(not(target_arch = "wasm32"))]
    cancel: Arc<std::sync::atomic::AtomicBool>,
    #[cfg(not(target_arch = "wasm32"))]
    result: std::sync::mpsc::Receiver<Result<Simulated, String>>,
    #[cfg(target_arch = "wasm32")]
    slices: Slices,
}

/// The browser's simulation: the scene until the first frame has shown "fracture", then the
/// simulation stepped for [`SLICE`] each frame.
#[cfg(target_arch = "wasm32")]
#[derive(Debug)]
enum Slices {
    Waiting(Box<LoadedScene>),
    Running(Box<bake::Simulation>, Box<LoadedScene>, Instant, Stepped),
    Done,
}

/// How much of a browser simulation was stepping, for the console.
#[cfg(target_arch = "wasm32")]
#[derive(Clone, Copy, Debug, Default)]
struct Stepped {
    seconds: f64,
    slices: usize,
}

/// How long the browser steps the simulation each frame, s: the page draws between slices.
#[cfg(target_arch = "wasm32")]
const SLICE: f64 = 0.1;

impl Runner {
    /// Starts simulating `scene` (with the bake's default overrides: the scene's own seed,
    /// frame rate and duration); `ctx` is asked to repaint as it goes.
    pub fn start(scene: LoadedScene, ctx: &egui::Context) -> Self {
        let status = Arc::new(Mutex::new(Status {
            fraction: 0.0,
            text: "fracture".into(),
        }));
        #[cfg(not(target_arch = "wasm32"))]
        {
            let cancel = Arc::new(std::sync::atomic::AtomicBool::new(false));
            let (send, result) = std::sync::mpsc::channel();
            let (ctx, shared, stop) = (ctx.clone(), status.clone(), cancel.clone());
            crate::platform::spawn("blast simulation", move || {
                let started = Instant::now();
                let run = || -> Result<Simulated, String> {
                    let mut sim = bake::Simulation::new(&scene, &bake::Overrides::default())
                        .map_err(|e| e.to_string())?;
                    let mut last = Status::default();
                    while let Some(p) = sim.step().map_err(|e| e.to_string())? {
                        if stop.load(std::sync::atomic::Ordering::Relaxed) {
                            return Err(CANCELLED.into());
                        }
                        let now = Status::of(&p);
                        // A repaint per whole percent or new phase, not per sample.
                        if (now.fraction * 100.0) as u32 != (last.fraction * 100.0) as u32
                            || now.text.split(' ').next() != last.text.split(' ').next()
                        {
                            if let Ok(mut s) = shared.lock() {
                                *s = now.clone();
                            }
                            ctx.request_repaint();
                            last = now;
                        }
                    }
                    Ok(simulated(
                        sim.finish(),
                        &scene,
                        started.elapsed().as_secs_f64(),
                    ))
                };
                let _ = send.send(run());
                ctx.request_repaint();
            });
            Self {
                status,
                cancel,
                result,
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            ctx.request_repaint();
            Self {
                status,
                slices: Slices::Waiting(Box::new(scene)),
            }
        }
    }

    /// Where it stands.
    pub fn status(&self) -> Status {
        self.status.lock().map(|s| s.clone()).unwrap_or_default()
    }

    /// Stops it: the next [`Runner::poll`] returns [`CANCELLED`].
    pub fn cancel(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        self.cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
        #[cfg(target_arch = "wasm32")]
        {
            self.slices = Slices::Done;
            if let Ok(mut s) = self.status.lock() {
                s.text = CANCELLED.into();
            }
        }
    }

    /// The finished simulation once it is done (or its error), else `None`. In the browser
    /// this is where it runs: a slice of it per call (one frame).
    pub fn poll(&mut self, ctx: &egui::Context) -> Option<Result<Simulated, String>> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = ctx;
            match self.result.try_recv() {
                Ok(r) => Some(r),
                Err(std::sync::mpsc::TryRecvError::Empty) => None,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    Some(Err("the simulation thread stopped".into()))
                }
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            ctx.request_repaint();
            match std::mem::replace(&mut self.slices, Slices::Done) {
                Slices::Done => Some(Err(CANCELLED.into())),
                Slices::Waiting(scene) => {
                    // The crack patterns and bodies: one slice, however long it takes.
                    let started = Instant::now();
                    match bake::Simulation::new(&scene, &bake::Overrides::default()) {
                        Ok(sim) => {
                            let stepped = Stepped::default();
                            self.slices = Slices::Running(Box::new(sim), scene, started, stepped);
                            None
                        }
                        Err(e) => Some(Err(e.to_string())),
                    }
                }
                Slices::Running(mut sim, scene, started, mut stepped) => {
                    let slice = Instant::now();
                    stepped.slices += 1;
                    while slice.elapsed().as_secs_f64() < SLICE {
                        match sim.step() {
                            Ok(Some(p)) => {
                                if let Ok(mut s) = self.status.lock() {
                                    *s = Status::of(&p);
                                }
                            }
                            Ok(None) => {
                                let seconds = started.elapsed().as_secs_f64();
                                stepped.seconds += slice.elapsed().as_secs_f64();
                                crate::web::log(&format!(
                                    "viewer: simulated in {seconds:.1} s, {:.1} s of it \
                                     stepping in {} slices between frames",
                                    stepped.seconds, stepped.slices
                                ));
                                return Some(Ok(simulated(sim.finish(), &scene, seconds)));
                            }
                            Err(e) => return Some(Err(e.to_string())),
                        }
                    }
                    stepped.seconds += slice.elapsed().as_secs_f64();
                    self.slices = Slices::Running(sim, scene, started, stepped);
                    None
                }
            }
        }
    }
}
