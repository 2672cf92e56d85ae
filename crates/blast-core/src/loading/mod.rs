//! Blast loading of panels: the one place that turns a charge, a panel and its body into a pulse
//! and the pulse into impulses (paper §2.3). Used by the built-in [`crate::sim::World`] and,
//! directly, by game engines that own their bodies (rapier, Bevy, …).
//!
//! # The model
//!
//! Time `t` (s) runs from the detonation. A panel is **struck** when the front reaches its centre;
//! its [`Pulse`](crate::pulse::Pulse) is computed then, from the panel's pose at that moment, and frozen (the paper:
//! "when a panel is first struck, its pressure pulse is calculated, defining the impulse the panel
//! will receive"):
//!
//! * distance `R` from the charge centre to the panel centre, and the Kingery–Bulmash values there
//!   ([`Charge::parameters_at`]): `P_s`, `P_r`, `I_s`, `I_r`, `T`, `U_s`, `q`;
//! * angle of incidence `α` between the panel's outward normal and the direction back to the
//!   charge (`cos α = −n · (x − c)/R`); panels with `cos α ≤ 0` face away and take no load (the
//!   quasi-static assumption of the paper: only front faces are loaded);
//! * `C_r = reflection_coefficient(α, P_s, P_r/P_s)`;
//! * the clearing time `t_c = 3 S / U_s` (eq. 3), with `S` the body's front half-size: half the
//!   smaller of its width and height seen from the charge ([`crate::body::front_half_size`] of its
//!   outline points, computed when the body's first panel is struck, from the direction to its
//!   centre of mass), unless [`BodyShape::front_half_size`] overrides it;
//! * the drag pressure on the panel `C_d q cos²α` (Newtonian: the normal component of the blast
//!   wind's momentum flux; `C_d` is [`LoadingParams::drag_coefficient`], default 1, the
//!   front-wall value of UFC 3-340-02 §2-15.3; head-on this is the paper's `C_d q`);
//! * the pulse, per [`LoadingParams::model`] and [`LoadingParams::pulse_shape`]:
//!   - [`LoadingModel::Translatory`] with clearing (default): [`Pulse::translatory`](crate::pulse::Pulse::translatory) with
//!     reflected peak `C_r P_s`, clearing time `t_c`, drag peak `C_d q cos²α` and the waveform
//!     below;
//!   - [`LoadingModel::Translatory`] with [`LoadingParams::clearing`] off: the full reflected
//!     pulse `C_r P_s w_r(τ)` (an unbounded wall: no relief), `w_r` of duration `T`
//!     (period-preserving), `2 I_r / P_r` (impulse-preserving) or Friedlander fitted to `I_r`;
//!   - [`LoadingModel::QuasiStatic`]: the net drag `C_d q cos²α w(τ)` only (the static pressure
//!     cancels round an engulfed object);
//!   - waveform `w` of the side-on and drag parts: [`PulseShape::TriangularPeriod`] (duration `T`),
//!     [`PulseShape::TriangularImpulse`] (duration `2 I_s / P_s`, the default: the delivered
//!     momentum then follows the measured impulse), or [`PulseShape::Friedlander`] (duration
//!     `T`, decay fitted to `I_s`, optional negative phase).
//!
//! The force on a panel is `p(t − t_strike) A (−n)` at its centre; over a step `[t, t + dt]` its
//! impulse is `A (−n) ∫ p` with the integral taken exactly ([`Pulse::impulse`](crate::pulse::Pulse::impulse)), the strike time
//! inside the step included, so the total impulse does not depend on `dt`. The direction `−n` and
//! the lever arm use the body's pose at the start of the step.
//!
//! # When is a panel struck: the front
//!
//! [`BlastLoader`] is stateful: it tracks the front and keeps the struck panels' pulses, which the
//! paper's model needs (a pulse is frozen at strike). The front radius follows the paper's
//! predictor–corrector on `U`: with `U = U_s(r)`, `r' = r + U h`, `U' = U_s(r')`,
//! `r ← r + (U + U') h / 2`, on sub-steps `h` no longer than the step and no longer than
//! [`LoadingParams::max_front_step`] `· r / U` (so a long frame step does not degrade it). It
//! starts at `r_0 = 0.5 W^(1/3)` m at the Kingery–Bulmash arrival time there (inside every fit;
//! below Z ≈ 0.2 the fitted U is 4–5 % low); panels nearer than `r_0` are struck at the curves'
//! arrival time `t_a(R)`. A panel is struck within a sub-step at the time where the linear
//! interpolation of the front radius passes its distance. With [`FrontModel::ArrivalTime`] every
//! panel is instead struck at `t_a(R)` from the curves (stateless per panel; the two differ by the
//! 1–6 % by which the KB U and `dt_a/dR` disagree).
//!
//! Front-facing panels (at the pose the body is added with) go into a queue ordered by distance;
//! when the front passes a panel's queued distance, its current distance is re-measured and the
//! panel is re-queued if its body has moved away meanwhile. A panel that faces away when it is
//! struck is dropped.
//!
//! # Occlusion (a heuristic; the paper defers to Neff's thesis)
//!
//! With [`LoadingParams::occlusion`] on, when a panel is struck the segment from the charge centre
//! to the panel centre is tested against the triangles of every *other* body that has an
//! occluder mesh (bounding box first, then Möller–Trumbore ray–triangle). A blocked panel is
//! **shadowed**: diffraction around the obstacle still loads it, but without reflection or
//! stagnation build-up, so its pulse is the one computed with `C_r = 1` (side-on), scaled by
//! [`LoadingParams::shadow_factor`] (default 0.5). Self-shadowing of concave bodies is not
//! modelled (only front faces load, which covers convex bodies). When a step strikes many
//! panels among many bodies, a uniform grid of the bodies' world boxes picks the bodies a
//! segment passes (a 3D grid walk) and only those are tested: the same answer as testing
//! every body (tested), at a cost that no longer grows with panels × bodies (a facade of
//! 5,800 bodies: 3× faster over its loading).
//!
//! # The engine API: bodies by handle
//!
//! An engine that owns its bodies (rapier, Bevy) adds each one with [`BlastLoader::add_body`] and
//! gets a [`BodyHandle`] back; it can add and remove bodies at any time
//! ([`BlastLoader::remove_body`]). Each [`BlastLoader::step`] asks the engine for the poses it
//! needs through a closure `FnMut(BodyHandle) -> Pose`, and writes `(handle, load)` pairs for the
//! bodies that had a panel loading in the step; the engine applies each load as an impulse and an
//! angular impulse at the body's centre of mass.
//!
//! * A handle is a generational index: after its body is removed, the handle (and every copy of
//!   it) is *stale*, and every call that takes it returns [`BlastError::UnknownHandle`]; a later
//!   body that reuses the slot gets a new generation, so a stale handle never reaches it.
//! * Removing a body drops its queued and active panels; it no longer shadows others.
//! * Each body's impulses are summed over its own panels only, so they do not depend, to the bit,
//!   on which other bodies are in the loader (except through occlusion): removing or adding a body
//!   leaves every other body's loads as they are.
//! * A body added where the front has not arrived yet is struck when it arrives, as if it had
//!   been there from the start. A body added where the front has already passed is struck at the
//!   start of the next step, at its distance then, and gets its whole pulse.
//!
//! ```
//! use blast_core::body::Pose;
//! use blast_core::curves::{Burst, Charge};
//! use blast_core::loading::{BlastLoader, BodyHandle, BodyShape, LoadingParams};
//! use blast_core::mesh::{MassProperties, Mesh};
//! use blast_core::panel::PanelGranularity;
//! use glam::{DQuat, DVec3};
//!
//! let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir)?;
//! let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT)?;
//! let mesh = Mesh::cuboid(DVec3::new(0.2, 0.2, 0.2))?;
//! let com = MassProperties::from_mesh(&mesh, 2000.0)?.center_of_mass;
//! let pose = Pose::new(DVec3::new(0.0, 0.0, 3.0), DQuat::IDENTITY);
//! let shape = BodyShape::from_mesh(&mesh, com, PanelGranularity::MERGE_COPLANAR)?;
//! let brick = loader.add_body(shape, &pose)?;
//! let mut loads = Vec::new();
//! let mut total = DVec3::ZERO;
//! for _ in 0..1000 {
//!     // Your engine's pose of each body the loader asks for.
//!     loader.step(1e-5, |_body: BodyHandle| pose, &mut loads)?;
//!     for (body, load) in &loads {
//!         assert_eq!(*body, brick);
//!         total += load.impulse; // apply_impulse / apply_torque_impulse in your engine
//!     }
//! }
//! assert!(total.z > 0.0);
//! loader.remove_body(brick)?;
//! assert!(loader.status(brick).is_err(), "a stale handle is an error");
//! # Ok::<(), blast_core::BlastError>(())
//! ```

mod active;
mod front;
mod occlusion;
mod params;
mod strike;

use alloc::collections::BinaryHeap;
use alloc::vec::Vec;
use core::cmp::Reverse;

use glam::DVec3;

use crate::BlastError;
use crate::body::Pose;
use crate::curves::Charge;
use crate::error::{non_negative, positive};
use crate::math;
use crate::mesh::Mesh;
use crate::panel::{Panel, PanelGranularity, panels_from_mesh};

pub use crate::handle::BodyHandle;
use active::Active;
pub(crate) use front::FRONT_START_Z;
use front::{Queued, Struck};
use occlusion::Occluder;
pub use params::{FrontModel, LoadingModel, LoadingParams, MIN_FRONT_STEP, PulseShape};
pub use strike::{PanelStrike, panel_pulse};

/// What the loader needs to know about a body: its panels (body-local), its centre of mass
/// (body-local), the points whose silhouette gives the front size, and optionally a mesh that
/// shadows other bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyShape {
    /// Panels, body-local (their `body` field is set to the handle's [`BodyHandle::index`] by
    /// [`BlastLoader::add_body`]).
    pub panels: Vec<Panel>,
    /// Centre of mass, body-local, m (torques are about it).
    pub center_of_mass: DVec3,
    /// Points (body-local) whose silhouette seen from the charge gives `S` (mesh vertices).
    pub outline: Vec<DVec3>,
    /// Triangles that block other bodies' line of sight, body-local (the mesh), if any.
    pub occluder: Option<Mesh>,
    /// Override of the front half-size `S`, m (else computed from `outline`).
    pub front_half_size: Option<f64>,
}

impl BodyShape {
    /// Everything from a closed mesh: panels at `granularity`, the mesh vertices as outline, the
    /// mesh as occluder.
    ///
    /// # Errors
    /// As [`panels_from_mesh`].
    pub fn from_mesh(
        mesh: &Mesh,
        center_of_mass: DVec3,
        granularity: PanelGranularity,
    ) -> Result<Self, BlastError> {
        Ok(Self {
            panels: panels_from_mesh(mesh, granularity, 0)?,
            center_of_mass,
            outline: mesh.vertices().to_vec(),
            occluder: Some(mesh.clone()),
            front_half_size: None,
        })
    }

    /// From panels alone: the panel centres serve as outline (an under-estimate of `S`; set
    /// [`Self::front_half_size`] when it matters), no occluder.
    pub fn from_panels(panels: Vec<Panel>, center_of_mass: DVec3) -> Self {
        let outline = panels.iter().map(|p| p.centre).collect();
        Self {
            panels,
            center_of_mass,
            outline,
            occluder: None,
            front_half_size: None,
        }
    }
}

/// The impulse a body receives over one step, world axes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyLoad {
    /// Impulse, N·s (apply at the centre of mass).
    pub impulse: DVec3,
    /// Angular impulse about the centre of mass, N·m·s.
    pub angular_impulse: DVec3,
}

impl BodyLoad {
    /// Mean force over a step of `dt` s, N.
    pub fn force(&self, dt: f64) -> DVec3 {
        self.impulse / dt
    }

    /// Mean torque about the centre of mass over a step of `dt` s, N·m.
    pub fn torque(&self, dt: f64) -> DVec3 {
        self.angular_impulse / dt
    }
}

/// Where a body is in its loading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadingStatus {
    /// No panel struck yet.
    Waiting,
    /// Some panel struck, some still loading or queued. `since`: first strike, s.
    Loading {
        /// Time of the first strike, s.
        since: f64,
    },
    /// All panels done; `at` is when the last pulse ended, s (the start of the ballistic phase).
    Finished {
        /// Time of the first strike, s (`None` if no panel was ever loaded).
        since: Option<f64>,
        /// End of the last pulse, s.
        at: f64,
    },
}

/// A panel's state in the loader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PanelRecord {
    /// Set when struck (front-facing at the time).
    pub strike: Option<PanelStrike>,
    /// Impulse per unit area received so far, Pa·s.
    pub received: f64,
    /// True once nothing more will be delivered (done, dropped or never queued).
    pub finished: bool,
}

/// A live body: its panels, their records and the struck ones (each body sums its own).
#[derive(Clone, Debug)]
struct BodyState {
    panels: Vec<Panel>,
    records: Vec<PanelRecord>,
    /// Panel index → position in `active` (`u32::MAX` when not active).
    active_slot: Vec<u32>,
    active: Vec<Active>,
    com: DVec3,
    outline: Vec<DVec3>,
    occluder: Option<Occluder>,
    front_half_size: Option<f64>,
    /// Panels still in the queue.
    queued: usize,
    first_strike: Option<f64>,
    last_end: f64,
    finished: bool,
    /// Whether a panel was loading in the current step.
    loaded: bool,
    /// Impulse and angular impulse of the current step, body-local.
    acc: (DVec3, DVec3),
}

/// One slot of the body table: the generation it issues handles with, and its body if any.
#[derive(Clone, Debug)]
struct Slot {
    generation: u32,
    body: Option<BodyState>,
}

/// The loading engine: tracks the front, strikes panels, integrates their pulses, for bodies
/// named by [`BodyHandle`]s. See the module docs.
#[derive(Clone, Debug)]
pub struct BlastLoader {
    charge: Charge,
    params: LoadingParams,
    time: f64,
    front_time: f64,
    front_radius: f64,
    start_radius: f64,
    slots: Vec<Slot>,
    /// Empty slots, reused last-freed first.
    free: Vec<u32>,
    live: usize,
    queue: BinaryHeap<Reverse<Queued>>,
    /// Queue entries of removed bodies, dropped as they are popped (or all at once when they
    /// are half the queue).
    stale_queued: usize,
    /// Every live body's pose of the current step, by slot.
    pose_scratch: Vec<Pose>,
    struck_scratch: Vec<Struck>,
}

impl BlastLoader {
    /// A loader for `charge`, time 0 at the detonation.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for invalid `params` or charge.
    pub fn new(charge: Charge, params: LoadingParams) -> Result<Self, BlastError> {
        params.validate()?;
        let w13 = math::cbrt(positive("tnt_mass_kg", charge.tnt_mass)?);
        let start_radius = FRONT_START_Z * w13;
        let start_time = charge.parameters_at(start_radius)?.arrival_time;
        Ok(Self {
            charge,
            params,
            time: 0.0,
            front_time: start_time,
            front_radius: start_radius,
            start_radius,
            slots: Vec::new(),
            free: Vec::new(),
            live: 0,
            queue: BinaryHeap::new(),
            stale_queued: 0,
            pose_scratch: Vec::new(),
            struck_scratch: Vec::new(),
        })
    }

    /// The charge.
    pub fn charge(&self) -> &Charge {
        &self.charge
    }

    /// The parameters.
    pub fn params(&self) -> &LoadingParams {
        &self.params
    }

    /// Time since detonation, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Current front radius, m, and the time it belongs to, s: the predictor–corrector front,
    /// which starts at `0.5 W^(1/3)` m at the curves' arrival time there (before that time it
    /// reports its start).
    pub fn front(&self) -> (f64, f64) {
        (self.front_radius, self.front_time)
    }

    /// Number of live bodies (added and not removed).
    pub fn body_count(&self) -> usize {
        self.live
    }

    /// Whether `body` names a live body of this loader.
    pub fn contains(&self, body: BodyHandle) -> bool {
        self.body(body).is_ok()
    }

    /// The handles of the live bodies, in slot order.
    pub fn bodies(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.body.as_ref().map(|_| BodyHandle {
                index: i as u32,
                generation: s.generation,
            })
        })
    }

    /// Adds a body posed at `pose`; its front-facing panels are queued. Callable at any time:
    /// see the module docs for a body added behind the front.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a non-finite pose, centre of mass or front size
    /// override, or more than `u32::MAX − 1` panels or bodies.
    pub fn add_body(&mut self, shape: BodyShape, pose: &Pose) -> Result<BodyHandle, BlastError> {
        if !pose.position.is_finite() || !pose.rotation.is_finite() {
            return Err(BlastError::invalid(
                "pose",
                first_non_finite(pose),
                "a finite position and rotation",
            ));
        }
        if !shape.center_of_mass.is_finite() {
            return Err(BlastError::invalid(
                "center_of_mass_m",
                f64::NAN,
                "finite coordinates",
            ));
        }
        if let Some(s) = shape.front_half_size {
            non_negative("front_half_size_m", s)?;
        }
        if shape.panels.len() >= u32::MAX as usize {
            return Err(BlastError::invalid(
                "panel_count",
                shape.panels.len() as f64,
                "fewer than 2^32 − 1 panels per body",
            ));
        }
        let index = match self.free.pop() {
            Some(i) => i,
            None if self.slots.len() < u32::MAX as usize => {
                self.slots.push(Slot {
                    generation: 0,
                    body: None,
                });
                (self.slots.len() - 1) as u32
            }
            None => {
                return Err(BlastError::invalid(
                    "body_count",
                    self.slots.len() as f64,
                    "fewer than 2^32 − 1 body slots",
                ));
            }
        };
        let generation = self.slots[index as usize].generation;
        let n = shape.panels.len();
        let mut panels = Vec::with_capacity(n);
        let mut records = Vec::with_capacity(n);
        let mut queued = 0;
        for (k, p) in shape.panels.iter().enumerate() {
            let panel = Panel {
                body: index as usize,
                ..*p
            };
            panels.push(panel);
            let c = pose.transform_point(panel.centre);
            let normal = pose.transform_vector(panel.normal);
            let offset = c - self.charge.position;
            let faces = normal.dot(offset) < 0.0;
            records.push(PanelRecord {
                strike: None,
                received: 0.0,
                finished: !faces,
            });
            if faces {
                self.queue.push(Reverse(Queued {
                    distance: offset.length(),
                    slot: index,
                    panel: k as u32,
                    generation,
                }));
                queued += 1;
            }
        }
        self.slots[index as usize].body = Some(BodyState {
            panels,
            records,
            active_slot: alloc::vec![u32::MAX; n],
            active: Vec::new(),
            com: shape.center_of_mass,
            outline: shape.outline,
            occluder: shape.occluder.as_ref().map(Occluder::from_mesh),
            front_half_size: shape.front_half_size,
            queued,
            first_strike: None,
            last_end: 0.0,
            finished: queued == 0,
            loaded: false,
            acc: (DVec3::ZERO, DVec3::ZERO),
        });
        self.live += 1;
        Ok(BodyHandle { index, generation })
    }

    /// Removes `body`: its queued and active panels are dropped, it no longer shadows others,
    /// and `body` (with every copy) becomes stale. The other bodies' loads are not changed.
    ///
    /// # Errors
    /// [`BlastError::UnknownHandle`] if `body` names no live body.
    pub fn remove_body(&mut self, body: BodyHandle) -> Result<(), BlastError> {
        self.body(body)?;
        let slot = &mut self.slots[body.index as usize];
        if let Some(state) = slot.body.take() {
            self.stale_queued += state.queued;
        }
        if slot.generation < u32::MAX - 1 {
            slot.generation += 1;
            self.free.push(body.index);
        } else {
            // Worn out: never reused, so no handle of it can come back to life.
            slot.generation = u32::MAX;
        }
        self.live -= 1;
        if self.stale_queued > 64 && 2 * self.stale_queued > self.queue.len() {
            let slots = &self.slots;
            self.queue.retain(|Reverse(q)| {
                let s = &slots[q.slot as usize];
                s.body.is_some() && s.generation == q.generation
            });
            self.stale_queued = 0;
        }
        Ok(())
    }

    /// The panels of `body` (body-local).
    ///
    /// # Errors
    /// [`BlastError::UnknownHandle`] if `body` names no live body.
    pub fn panels(&self, body: BodyHandle) -> Result<&[Panel], BlastError> {
        Ok(&self.body(body)?.panels)
    }

    /// The state of panel `panel` (its index in [`Self::panels`]) of `body`: its strike (with the
    /// pulse, for plotting) and the impulse per unit area it has received.
    ///
    /// # Errors
    /// [`BlastError::UnknownHandle`] if `body` names no live body, [`BlastError::UnknownIndex`]
    /// for a panel index out of range.
    pub fn panel_record(&self, body: BodyHandle, panel: usize) -> Result<PanelRecord, BlastError> {
        let b = self.body(body)?;
        let Some(&record) = b.records.get(panel) else {
            return Err(BlastError::UnknownIndex {
                what: "panel",
                index: panel,
                len: b.records.len(),
            });
        };
        let mut r = record;
        if let Some(a) = b.active.get(b.active_slot[panel] as usize) {
            r.received = a.prev;
        }
        Ok(r)
    }

    /// Where `body` is in its loading.
    ///
    /// # Errors
    /// [`BlastError::UnknownHandle`] if `body` names no live body.
    pub fn status(&self, body: BodyHandle) -> Result<LoadingStatus, BlastError> {
        let b = self.body(body)?;
        Ok(if b.finished {
            LoadingStatus::Finished {
                since: b.first_strike,
                at: b.last_end,
            }
        } else if let Some(since) = b.first_strike {
            LoadingStatus::Loading { since }
        } else {
            LoadingStatus::Waiting
        })
    }

    /// Number of panels being loaded now.
    pub fn active_panels(&self) -> usize {
        self.live_bodies().map(|b| b.active.len()).sum()
    }

    /// True when every live body has finished loading.
    pub fn all_finished(&self) -> bool {
        self.live_bodies().all(|b| b.finished)
    }

    fn live_bodies(&self) -> impl Iterator<Item = &BodyState> {
        self.slots.iter().filter_map(|s| s.body.as_ref())
    }

    fn body(&self, body: BodyHandle) -> Result<&BodyState, BlastError> {
        let slot = self.slots.get(body.index as usize);
        match slot {
            Some(s) if s.generation == body.generation => s.body.as_ref(),
            _ => None,
        }
        .ok_or(BlastError::UnknownHandle {
            parameter: "body",
            handle: body,
            removed: slot.is_some_and(|s| body.generation < s.generation),
            live: self.live,
        })
    }

    /// Advances from [`Self::time`] by `dt` s.
    ///
    /// `poses` gives the pose of a body at the start of the step. It is called once per step for
    /// each live body that is still loading (or, with occlusion on, that can shadow others), in
    /// slot order, and only with live handles.
    ///
    /// `out` is cleared (also when the step fails) and receives, in slot order, one
    /// `(handle, load)` for each body that had a panel loading during the step: the impulse and
    /// angular impulse of the step, world axes, about the body's centre of mass. A body not
    /// listed received nothing.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a `dt` that is not finite and > 0;
    /// [`BlastError::InvalidPose`] for a non-finite pose (naming the body);
    /// [`BlastError::InvalidParameter`] `"panel_distance_m"` for a panel struck at the charge
    /// centre. Nothing is advanced after an invalid `dt` or pose; a panel at the charge centre
    /// is retired without load and the step completes (the loader stays usable and every
    /// other panel is loaded as usual).
    pub fn step(
        &mut self,
        dt: f64,
        mut poses: impl FnMut(BodyHandle) -> Pose,
        out: &mut Vec<(BodyHandle, BodyLoad)>,
    ) -> Result<(), BlastError> {
        // Cleared first, so that no error leaves the previous step's loads in it.
        out.clear();
        let dt = positive("dt_s", dt)?;
        let mut scratch = core::mem::take(&mut self.pose_scratch);
        let result = self.gather_poses(&mut poses, &mut scratch).and_then(|()| {
            let t1 = self.time + dt;
            // A panel that cannot be struck is retired and the step still completes, so that
            // the loader stays usable after the error.
            let struck = self.strike(self.time, t1, &scratch);
            self.integrate(t1);
            self.time = t1;
            struck
        });
        for (i, slot) in self.slots.iter_mut().enumerate() {
            let Some(b) = slot.body.as_mut().filter(|b| b.loaded) else {
                continue;
            };
            let rotation = scratch[i].rotation;
            out.push((
                BodyHandle {
                    index: i as u32,
                    generation: slot.generation,
                },
                BodyLoad {
                    impulse: rotation * b.acc.0,
                    angular_impulse: rotation * b.acc.1,
                },
            ));
            b.loaded = false;
            b.acc = (DVec3::ZERO, DVec3::ZERO);
        }
        self.pose_scratch = scratch;
        result
    }

    /// Fills `scratch` with the pose of every body that needs one this step, by slot.
    fn gather_poses(
        &self,
        poses: &mut impl FnMut(BodyHandle) -> Pose,
        scratch: &mut Vec<Pose>,
    ) -> Result<(), BlastError> {
        scratch.clear();
        for (i, slot) in self.slots.iter().enumerate() {
            let needed = slot
                .body
                .as_ref()
                .is_some_and(|b| !b.finished || (self.params.occlusion && b.occluder.is_some()));
            let pose = if needed {
                let handle = BodyHandle {
                    index: i as u32,
                    generation: slot.generation,
                };
                let pose = poses(handle);
                if !pose.position.is_finite() || !pose.rotation.is_finite() {
                    return Err(BlastError::InvalidPose {
                        body: handle,
                        value: first_non_finite(&pose),
                    });
                }
                pose
            } else {
                Pose::IDENTITY
            };
            scratch.push(pose);
        }
        Ok(())
    }
}

/// The first non-finite coordinate of `pose` (position, then rotation), or NaN.
fn first_non_finite(pose: &Pose) -> f64 {
    pose.position
        .to_array()
        .into_iter()
        .chain(pose.rotation.to_array())
        .find(|x| !x.is_finite())
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests;
