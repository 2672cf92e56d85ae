//! The built-in blast simulation of the paper's §2.3: rigid bodies, loaded panel by panel as the
//! front passes, then ballistic.
//!
//! A [`World`] holds one charge, a [`BlastLoader`] (the front, the event queue of panels, their
//! pulses; see [`crate::loading`] for the loading model, which is shared with engines that own
//! their bodies) and one [`RigidBody`] per object. [`World::step`] advances by `dt`:
//!
//! 1. the loader advances the front, strikes the panels it reaches (computing and freezing their
//!    pulses) and integrates every struck panel's pulse exactly over the step, summing the
//!    impulses and angular impulses per body (at the bodies' poses at the start of the step);
//! 2. each body takes its impulses, gravity, and, once *all* its panels have finished loading
//!    (the paper: "the object is now ballistic"), air resistance; see [`RigidBody::step`].
//!
//! # Air resistance
//!
//! The paper says only that damping is proportional to area and that the animator can scale it
//! (its Fig 15 uses 1000× normal). The law here is quadratic aerodynamic drag on the body's
//! projected area: `F = −damping · ½ ρ_air C_D A(v̂) |v| v`, with `A(v̂) = ½ Σ A_i |n_i · v̂|` the
//! area of the body's shadow along its direction of flight (from its panels) and `damping` the
//! user multiplier [`SimParams::damping`] (1 = physical). It is solved exactly per step (see
//! [`RigidBody::step`]), so it is stable at any multiplier. Spin decays at
//! `damping · angular_damping` per second. During loading there is no still-air drag: the blast
//! wind *is* the drag then, and it is in the pulses.
//!
//! Bodies are held in place (no gravity) until their first panel is struck when
//! [`SimParams::hold_until_struck`] is on (a window in its frame, a wall on its footing).
//!
//! # Example: a window pane
//!
//! ```
//! use blast_core::body::Pose;
//! use blast_core::curves::{Burst, Charge};
//! use blast_core::mesh::Mesh;
//! use blast_core::panel::PanelGranularity;
//! use blast_core::sim::{SimParams, World};
//! use glam::{DQuat, DVec3};
//!
//! // 1 kg of TNT 5 m in front of a 1 m × 0.8 m × 6 mm pane of glass (2500 kg/m³).
//! let charge = Charge::new(DVec3::new(0.0, 1.0, 0.0), 1.0, Burst::FreeAir)?;
//! let mut world = World::new(charge, SimParams::DEFAULT)?;
//! let pane = Mesh::pane(1.0, 0.8, 0.006)?;
//! let id = world.add_body(
//!     &pane,
//!     2500.0,
//!     PanelGranularity::MERGE_COPLANAR,
//!     Pose::new(DVec3::new(0.0, 1.0, 5.0), DQuat::IDENTITY),
//! )?;
//! while !world.all_loaded() {
//!     world.step(2e-5)?;
//! }
//! let v = world.body(id)?.linear_velocity();
//! assert!(v.z > 1.0 && v.x.abs() < 1e-9 * v.z);
//! let finished = world.loading_finished_at(id)?.expect("loaded");
//! assert!(finished > 0.0);
//! // Then ballistic, sampled at 30 fps for an animation.
//! for _ in 0..30 {
//!     for _ in 0..33 {
//!         world.step(1e-3)?;
//!     }
//!     let pose = world.body(id)?.pose();
//!     let _ = (pose.position, pose.rotation);
//! }
//! # Ok::<(), blast_core::BlastError>(())
//! ```

use alloc::vec::Vec;

use glam::DVec3;

use crate::BlastError;
use crate::body::{Pose, RigidBody, projected_area};
use crate::curves::Charge;
use crate::error::{finite, non_negative};
use crate::loading::{
    BlastLoader, BodyHandle, BodyLoad, BodyShape, LoadingParams, LoadingStatus, PanelRecord,
};
use crate::mesh::{MassProperties, Mesh};
use crate::panel::{Panel, PanelGranularity};

/// Parameters of a [`World`]. Plain data (`SimParams { damping: 0.0, ..SimParams::DEFAULT }`);
/// see [`SimParams::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// Gravity, m/s². Default `(0, −9.81, 0)` (Y up, as glTF).
    pub gravity: DVec3,
    /// Density of the still air, kg/m³. Default 1.225 (sea level, 15 °C).
    pub air_density: f64,
    /// Aerodynamic drag coefficient `C_D` of a flying body (dimensionless). Default 1.
    pub drag_coefficient: f64,
    /// Damping multiplier on the air resistance and spin damping (1 = physical; the paper's
    /// over-damped demo uses 1000). Default 1.
    pub damping: f64,
    /// Spin decay rate at `damping = 1`, 1/s. Default 0.
    pub angular_damping: f64,
    /// Keep each body still (no gravity) until its first panel is struck. Default `true`.
    pub hold_until_struck: bool,
    /// The loading model. Default [`LoadingParams::DEFAULT`].
    pub loading: LoadingParams,
}

impl SimParams {
    /// The defaults (see each field).
    pub const DEFAULT: Self = Self {
        gravity: DVec3::new(0.0, -9.81, 0.0),
        air_density: 1.225,
        drag_coefficient: 1.0,
        damping: 1.0,
        angular_damping: 0.0,
        hold_until_struck: true,
        loading: LoadingParams::DEFAULT,
    };

    /// Checks every field.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), BlastError> {
        for g in self.gravity.to_array() {
            finite("gravity_m_s2", g)?;
        }
        non_negative("air_density_kg_m3", self.air_density)?;
        non_negative("drag_coefficient", self.drag_coefficient)?;
        non_negative("damping", self.damping)?;
        non_negative("angular_damping_per_s", self.angular_damping)?;
        self.loading.validate()
    }
}

impl Default for SimParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Blast impulse a body has received so far, world axes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ReceivedImpulse {
    /// Sum of the panel impulses, N·s.
    pub linear: DVec3,
    /// Sum of the panel angular impulses about the centre of mass (at each step's pose), N·m·s.
    pub angular: DVec3,
}

/// The built-in rigid-body blast world. See the module docs.
#[derive(Clone, Debug)]
pub struct World {
    params: SimParams,
    /// One loader per charge, each with its own front; loader time is time since that
    /// charge's detonation.
    charges: Vec<Detonation>,
    /// Time since the world's start, s (the first detonation is at 0 in [`World::new`]).
    time: f64,
    bodies: Vec<RigidBody>,
    received: Vec<ReceivedImpulse>,
    /// The loaders' handle of each body, by body index (the same in every loader).
    handles: Vec<BodyHandle>,
    poses: Vec<Pose>,
    /// A loader's output of a step.
    loads: Vec<(BodyHandle, BodyLoad)>,
    /// The sum over the charges, one per body (zero for a body not loaded in the step).
    body_loads: Vec<BodyLoad>,
    /// Whether `body_loads[i]` holds a load of this step.
    loaded: Vec<bool>,
    fixed: Vec<bool>,
}

/// One charge of a [`World`]: its loader and when it goes off.
#[derive(Clone, Debug)]
struct Detonation {
    loader: BlastLoader,
    /// Detonation time, s since the world's start.
    at: f64,
}

impl Detonation {
    /// Whether the charge has gone off by world time `time` (one at 0 has from the start).
    fn gone_off(&self, time: f64) -> bool {
        time > self.at || self.at == 0.0
    }
}

impl World {
    /// An empty world with one charge; time 0 is the detonation.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for invalid parameters or charge.
    pub fn new(charge: Charge, params: SimParams) -> Result<Self, BlastError> {
        Self::with_charges(&[(charge, 0.0)], params)
    }

    /// An empty world with several charges, each `(charge, detonation time s)`; time 0 is the
    /// world's start.
    ///
    /// Each charge has its own front and loader: every panel is struck by each front at that
    /// front's own time, with that charge's pulse, and the panel's pressure is the sum of the
    /// pulses (linear superposition). What that leaves out: the fronts do not interact — a
    /// second shock running through air the first one has compressed and set moving travels
    /// faster and arrives stronger, where two fronts meet they reflect off each other (a Mach
    /// stem between them), and near the charges the peak of two coincident shocks is more than
    /// the sum of their overpressures. Each charge's blast shadows are cast from its own centre.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for invalid parameters or charges, `"charges"` for an
    /// empty list, `"detonation_time_s"` for a time that is not finite and ≥ 0.
    pub fn with_charges(charges: &[(Charge, f64)], params: SimParams) -> Result<Self, BlastError> {
        params.validate()?;
        if charges.is_empty() {
            return Err(BlastError::invalid("charges", 0.0, "at least one charge"));
        }
        let charges = charges
            .iter()
            .map(|&(charge, at)| {
                Ok(Detonation {
                    loader: BlastLoader::new(charge, params.loading)?,
                    at: non_negative("detonation_time_s", at)?,
                })
            })
            .collect::<Result<Vec<_>, BlastError>>()?;
        Ok(Self {
            params,
            charges,
            time: 0.0,
            bodies: Vec::new(),
            received: Vec::new(),
            handles: Vec::new(),
            poses: Vec::new(),
            loads: Vec::new(),
            body_loads: Vec::new(),
            loaded: Vec::new(),
            fixed: Vec::new(),
        })
    }

    /// Adds a body from a closed mesh (body-local coordinates) at uniform `density` (kg/m³), with
    /// panels at `granularity`, posed at `pose`, at rest. Returns its index.
    ///
    /// # Errors
    /// As [`MassProperties::from_mesh`], [`crate::panel::panels_from_mesh`], [`RigidBody::new`].
    pub fn add_body(
        &mut self,
        mesh: &Mesh,
        density: f64,
        granularity: PanelGranularity,
        pose: Pose,
    ) -> Result<usize, BlastError> {
        self.add_body_with_mass(
            mesh,
            MassProperties::from_mesh(mesh, density)?,
            granularity,
            pose,
        )
    }

    /// Adds a body from a closed mesh with mass properties given (a fracture shard's own).
    ///
    /// # Errors
    /// As [`Self::add_body`] and [`MassProperties::new`].
    pub fn add_body_with_mass(
        &mut self,
        mesh: &Mesh,
        mass: MassProperties,
        granularity: PanelGranularity,
        pose: Pose,
    ) -> Result<usize, BlastError> {
        let shape = BodyShape::from_mesh(mesh, mass.center_of_mass, granularity)?;
        self.add_body_from_parts(mass, shape, pose)
    }

    /// Adds a body from its mass properties and a loading shape (panels, outline, occluder);
    /// `shape.center_of_mass` is replaced by `mass.center_of_mass`.
    ///
    /// # Errors
    /// As [`RigidBody::new`] and [`BlastLoader::add_body`].
    pub fn add_body_from_parts(
        &mut self,
        mass: MassProperties,
        mut shape: BodyShape,
        pose: Pose,
    ) -> Result<usize, BlastError> {
        let body = RigidBody::new(mass, pose)?;
        shape.center_of_mass = body.local_center_of_mass();
        let id = self.bodies.len();
        let (last, rest) = self.charges.split_last_mut().ok_or(BlastError::invalid(
            "charges",
            0.0,
            "at least one charge",
        ))?;
        for d in rest {
            d.loader.add_body(shape.clone(), &body.pose())?;
        }
        let handle = last.loader.add_body(shape, &body.pose())?;
        // A world never removes bodies, so each loader fills its slots in order: a body's slot
        // is its index in every loader (which `step` relies on to look poses up).
        debug_assert_eq!(handle.index() as usize, id);
        self.handles.push(handle);
        self.bodies.push(body);
        self.received.push(ReceivedImpulse::default());
        self.fixed.push(false);
        Ok(id)
    }

    /// Adds a fixed object (a wall, a frame): it never moves and takes no load, but its closed
    /// `mesh` (body-local) shadows the other bodies' panels when occlusion is on. Returns its
    /// index; it counts as finished loading from the start.
    ///
    /// # Errors
    /// As [`MassProperties::from_mesh`] (the mesh must be closed) and [`BlastLoader::add_body`].
    pub fn add_fixed_body(&mut self, mesh: &Mesh, pose: Pose) -> Result<usize, BlastError> {
        let mass = MassProperties::from_mesh(mesh, 1.0)?;
        let shape = BodyShape {
            panels: Vec::new(),
            center_of_mass: mass.center_of_mass,
            outline: mesh.vertices().to_vec(),
            occluder: Some(mesh.clone()),
            front_half_size: None,
        };
        let id = self.add_body_from_parts(mass, shape, pose)?;
        self.fixed[id] = true;
        Ok(id)
    }

    /// Whether body `i` was added with [`Self::add_fixed_body`].
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] for a body that does not exist.
    pub fn is_fixed(&self, i: usize) -> Result<bool, BlastError> {
        self.fixed.get(i).copied().ok_or(BlastError::UnknownIndex {
            what: "body",
            index: i,
            len: self.fixed.len(),
        })
    }

    /// Advances the blast by `dt` seconds without moving any body: for an engine that integrates
    /// the bodies itself (with contacts, say). Every charge that has gone off strikes and
    /// integrates its panels at the bodies' current poses, exactly as in [`Self::step`]; the
    /// returned slice holds each body's impulse and angular impulse for the step (zero for a
    /// body not loaded in it), in body order, for the engine to apply. Before each call, give
    /// the world the engine's poses with [`RigidBody::set_pose`] (through [`Self::body_mut`]).
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a `dt` that is not finite and > 0.
    pub fn step_loading(&mut self, dt: f64) -> Result<&[BodyLoad], BlastError> {
        let dt = crate::error::positive("dt_s", dt)?;
        self.advance_loading(dt)?;
        Ok(&self.body_loads)
    }

    /// The loading half of a step: the loaders at the bodies' poses, the loads summed per body
    /// into `body_loads`, the received impulses, the clock.
    fn advance_loading(&mut self, dt: f64) -> Result<(), BlastError> {
        let t0 = self.time;
        let t1 = t0 + dt;
        self.poses.clear();
        self.poses.extend(self.bodies.iter().map(RigidBody::pose));
        let poses = &self.poses;
        self.body_loads.clear();
        self.body_loads
            .resize(self.bodies.len(), BodyLoad::default());
        self.loaded.clear();
        self.loaded.resize(self.bodies.len(), false);
        for d in &mut self.charges {
            if t1 <= d.at {
                continue;
            }
            // The step of the detonation starts at the detonation.
            let local_dt = if t0 >= d.at { dt } else { t1 - d.at };
            d.loader
                .step(local_dt, |h| poses[h.index() as usize], &mut self.loads)?;
            for &(h, load) in &self.loads {
                let i = h.index() as usize;
                if self.loaded[i] {
                    self.body_loads[i].impulse += load.impulse;
                    self.body_loads[i].angular_impulse += load.angular_impulse;
                } else {
                    self.body_loads[i] = load;
                    self.loaded[i] = true;
                }
            }
        }
        self.time = t1;
        for (received, load) in self.received.iter_mut().zip(&self.body_loads) {
            received.linear += load.impulse;
            received.angular += load.angular_impulse;
        }
        Ok(())
    }

    /// Advances the world by `dt` seconds.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a `dt` that is not finite and > 0.
    pub fn step(&mut self, dt: f64) -> Result<(), BlastError> {
        let dt = crate::error::positive("dt_s", dt)?;
        let t0 = self.time;
        self.advance_loading(dt)?;
        let p = &self.params;
        for (i, body) in self.bodies.iter_mut().enumerate() {
            let load = self.body_loads[i];
            let handle = self.handles[i];
            if self.fixed[i] {
                continue;
            }
            let (waiting, ballistic) = phase(&self.charges, handle, t0)?;
            if p.hold_until_struck && waiting {
                continue;
            }
            let drag = if ballistic && p.damping > 0.0 {
                let v = body.linear_velocity();
                let speed = v.length();
                if speed > 0.0 {
                    let area = projected_area(
                        self.charges[0].loader.panels(handle)?,
                        body.rotation(),
                        v / speed,
                    );
                    p.damping * 0.5 * p.air_density * p.drag_coefficient * area
                } else {
                    0.0
                }
            } else {
                0.0
            };
            let angular = if ballistic {
                p.damping * p.angular_damping
            } else {
                0.0
            };
            body.step(
                dt,
                load.impulse,
                load.angular_impulse,
                p.gravity,
                drag,
                angular,
            );
        }
        Ok(())
    }

    /// Time since the world's start, s (since the detonation, for a world of one charge).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The first charge's front: `(radius m, time s since its detonation)` (see
    /// [`BlastLoader::front`]; [`Self::loader_of`] has the others').
    pub fn front(&self) -> (f64, f64) {
        self.charges[0].loader.front()
    }

    /// The parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// The first charge.
    pub fn charge(&self) -> &Charge {
        self.charges[0].loader.charge()
    }

    /// How many charges there are.
    pub fn charge_count(&self) -> usize {
        self.charges.len()
    }

    /// Every charge with its detonation time, s.
    pub fn charges(&self) -> impl ExactSizeIterator<Item = (&Charge, f64)> + '_ {
        self.charges.iter().map(|d| (d.loader.charge(), d.at))
    }

    /// The first charge's loading engine (panel records, statuses); [`Self::body_handle`] gives
    /// a body's handle in it.
    pub fn loader(&self) -> &BlastLoader {
        &self.charges[0].loader
    }

    /// The loader of charge `k` (its times count from that charge's detonation) and its
    /// detonation time.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is no charge `k`.
    pub fn loader_of(&self, k: usize) -> Result<(&BlastLoader, f64), BlastError> {
        self.charges
            .get(k)
            .map(|d| (&d.loader, d.at))
            .ok_or(BlastError::UnknownIndex {
                what: "charge",
                index: k,
                len: self.charges.len(),
            })
    }

    /// The loader's handle of body `i`, for the queries of [`Self::loader`].
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn body_handle(&self, i: usize) -> Result<BodyHandle, BlastError> {
        self.handles
            .get(i)
            .copied()
            .ok_or(BlastError::UnknownIndex {
                what: "body",
                index: i,
                len: self.handles.len(),
            })
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// All bodies, in the order added.
    pub fn bodies(&self) -> &[RigidBody] {
        &self.bodies
    }

    /// Body `i`.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn body(&self, i: usize) -> Result<&RigidBody, BlastError> {
        let len = self.bodies.len();
        self.bodies.get(i).ok_or(BlastError::UnknownIndex {
            what: "body",
            index: i,
            len,
        })
    }

    /// Body `i`, mutable (to set an initial velocity, or teleport it).
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn body_mut(&mut self, i: usize) -> Result<&mut RigidBody, BlastError> {
        let len = self.bodies.len();
        self.bodies.get_mut(i).ok_or(BlastError::UnknownIndex {
            what: "body",
            index: i,
            len,
        })
    }

    /// The blast impulse body `i` has received so far.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn received_impulse(&self, i: usize) -> Result<ReceivedImpulse, BlastError> {
        self.body(i)?;
        Ok(self.received[i])
    }

    /// Loading status of body `i`.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn loading_status(&self, i: usize) -> Result<LoadingStatus, BlastError> {
        let h = self.body_handle(i)?;
        // Times in the world's clock; `Waiting` until some front struck it, `Finished` once
        // every charge has gone off and finished with it.
        let mut since: Option<f64> = None;
        let mut end: f64 = 0.0;
        let mut all_finished = true;
        for d in &self.charges {
            match d.loader.status(h)? {
                LoadingStatus::Waiting => all_finished = false,
                LoadingStatus::Loading { since: s } => {
                    all_finished = false;
                    since = Some(since.map_or(s + d.at, |x: f64| x.min(s + d.at)));
                }
                LoadingStatus::Finished { since: s, at } => {
                    if let Some(s) = s {
                        since = Some(since.map_or(s + d.at, |x: f64| x.min(s + d.at)));
                    }
                    end = end.max(at + d.at);
                    all_finished &= d.gone_off(self.time);
                }
            }
        }
        Ok(match (all_finished, since) {
            (true, since) => LoadingStatus::Finished { since, at: end },
            (false, Some(since)) => LoadingStatus::Loading { since },
            (false, None) => LoadingStatus::Waiting,
        })
    }

    /// When body `i` finished loading (the end of its last pulse, s), if it has.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn loading_finished_at(&self, i: usize) -> Result<Option<f64>, BlastError> {
        Ok(match self.loading_status(i)? {
            LoadingStatus::Finished { at, .. } => Some(at),
            _ => None,
        })
    }

    /// True when every body has finished loading.
    pub fn all_loaded(&self) -> bool {
        self.charges
            .iter()
            .all(|d| d.gone_off(self.time) && d.loader.all_finished())
    }

    /// The panels of body `i`, body-local.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn panels(&self, i: usize) -> Result<&[Panel], BlastError> {
        self.charges[0].loader.panels(self.body_handle(i)?)
    }

    /// Panel `panel` of body `body` under the first charge: its strike (pulse, time, angle) and
    /// received impulse, for plotting a pressure–time history
    /// (`strike.pulse.pressure(t − strike.time)`). See [`Self::panel_record_of`].
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn panel_record(&self, body: usize, panel: usize) -> Result<PanelRecord, BlastError> {
        self.panel_record_of(0, body, panel)
    }

    /// Panel `panel` of body `body` under charge `charge`, with the strike time in the world's
    /// clock (the charge's detonation time added).
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is no such charge, body or panel.
    pub fn panel_record_of(
        &self,
        charge: usize,
        body: usize,
        panel: usize,
    ) -> Result<PanelRecord, BlastError> {
        let (loader, at) = self.loader_of(charge)?;
        let mut record = loader.panel_record(self.body_handle(body)?, panel)?;
        if let Some(s) = &mut record.strike {
            s.time += at;
        }
        Ok(record)
    }
}

/// Whether body `h` is still waiting for its first strike (every charge), and whether it is
/// ballistic at `t0` (struck by some charge, and no pulse of any charge on it after `t0`).
fn phase(charges: &[Detonation], h: BodyHandle, t0: f64) -> Result<(bool, bool), BlastError> {
    let mut waiting = true;
    let mut loading = false;
    let mut finished = false;
    for d in charges {
        match d.loader.status(h)? {
            LoadingStatus::Waiting => {}
            LoadingStatus::Loading { .. } => {
                waiting = false;
                loading = true;
            }
            // Ballistic from the first step that starts after the last pulse ended.
            LoadingStatus::Finished { at, .. } => {
                waiting = false;
                if at + d.at <= t0 {
                    finished = true;
                } else {
                    loading = true;
                }
            }
        }
    }
    Ok((waiting, finished && !loading))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::Burst;
    use glam::DQuat;

    fn pane_world(params: SimParams) -> (World, usize) {
        let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
        let mut w = World::new(charge, params).unwrap();
        let mesh = Mesh::pane(0.5, 0.5, 0.01).unwrap();
        let id = w
            .add_body(
                &mesh,
                2500.0,
                PanelGranularity::MERGE_COPLANAR,
                Pose::new(DVec3::Z * 3.0, DQuat::IDENTITY),
            )
            .unwrap();
        (w, id)
    }

    #[test]
    fn held_until_struck_then_pushed_away() {
        let (mut w, id) = pane_world(SimParams::DEFAULT);
        w.step(1e-4).unwrap();
        assert_eq!(w.body(id).unwrap().position(), DVec3::Z * 3.0);
        while !w.all_loaded() {
            w.step(1e-5).unwrap();
        }
        let b = w.body(id).unwrap();
        assert!(b.linear_velocity().z > 0.0);
        let r = w.received_impulse(id).unwrap();
        assert!(r.linear.z > 0.0);
        assert!(w.loading_finished_at(id).unwrap().unwrap() <= w.time());
        assert!(w.body(5).is_err());
    }

    /// An engine that integrates the body itself (here: constant velocity between steps, the
    /// impulses applied at the start of each) gets, through `step_loading`, the impulses the
    /// built-in integrator gets; the slice it returns adds up to the received impulse.
    #[test]
    fn step_loading_drives_an_external_integrator() {
        let mut params = SimParams::DEFAULT;
        params.gravity = DVec3::ZERO;
        let (mut built_in, id) = pane_world(params);
        let (mut external, _) = pane_world(params);
        assert!(external.step_loading(0.0).is_err());
        let dt = 1e-5;
        let mut sum = DVec3::ZERO;
        while !built_in.all_loaded() {
            built_in.step(dt).unwrap();
            let load = external.step_loading(dt).unwrap()[id];
            sum += load.impulse;
            let body = external.body_mut(id).unwrap();
            body.apply_impulse(load.impulse, load.angular_impulse);
            let pose = body.pose();
            let v = body.linear_velocity();
            body.set_pose(Pose::new(pose.position + v * dt, pose.rotation));
        }
        assert!(external.all_loaded() && external.time() == built_in.time());
        let a = built_in.received_impulse(id).unwrap().linear;
        let b = external.received_impulse(id).unwrap().linear;
        assert_eq!(b, sum);
        assert!(
            a.z > 0.0 && (a - b).length() <= 1e-6 * a.length(),
            "{a} vs {b}"
        );
    }

    #[test]
    fn invalid_params() {
        let mut p = SimParams::DEFAULT;
        p.damping = -1.0;
        assert!(World::new(Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap(), p).is_err());
    }

    /// A heavy 1 m pane (it hardly moves, so the two charges load the same geometry) facing +z
    /// at z = 3 m, with `charges`.
    fn heavy_pane(charges: &[(Charge, f64)]) -> (World, usize) {
        let mut w = World::with_charges(charges, SimParams::DEFAULT).unwrap();
        let id = w
            .add_body(
                &Mesh::pane(1.0, 1.0, 0.02).unwrap(),
                1e9,
                PanelGranularity::Subdivide { max_area: 0.01 },
                Pose::new(DVec3::Z * 3.0, DQuat::IDENTITY),
            )
            .unwrap();
        (w, id)
    }

    fn run(w: &mut World, until: f64) {
        while w.time() < until {
            w.step(1e-5).unwrap();
        }
    }

    #[test]
    fn two_charges_superpose_each_with_its_own_front_and_time() {
        let a = Charge::new(DVec3::new(-1.0, 0.0, 6.0), 1.0, Burst::FreeAir).unwrap();
        let b = Charge::new(DVec3::new(1.5, 0.0, 5.0), 0.5, Burst::FreeAir).unwrap();
        let delay = 1e-3;
        let (mut both, id) = heavy_pane(&[(a, 0.0), (b, delay)]);
        let (mut only_a, ia) = heavy_pane(&[(a, 0.0)]);
        let (mut only_b, ib) = heavy_pane(&[(b, 0.0)]);
        run(&mut both, 0.03);
        run(&mut only_a, 0.03);
        run(&mut only_b, 0.03 - delay);
        assert!(both.all_loaded() && only_a.all_loaded() && only_b.all_loaded());
        // The impulses add (the pane moves by micrometres, so the geometry is the same).
        let sum = only_a.received_impulse(ia).unwrap().linear
            + only_b.received_impulse(ib).unwrap().linear;
        let got = both.received_impulse(id).unwrap().linear;
        assert!(
            (got - sum).length() <= 1e-6 * sum.length(),
            "{got} against {sum}"
        );
        // Each front strikes each panel at its own time: charge b's strikes are b's alone
        // shifted by the delay, and their order on every panel is the order the detonation
        // times and the arrival times from the curves give.
        let (mut b_first, mut n) = (0, 0);
        for k in 0..both.panels(id).unwrap().len() {
            // The back face and the edges are not struck.
            let (Some(sa), Some(sb)) = (
                both.panel_record_of(0, id, k).unwrap().strike,
                both.panel_record_of(1, id, k).unwrap().strike,
            ) else {
                continue;
            };
            n += 1;
            let alone = only_b.panel_record(ib, k).unwrap().strike.unwrap();
            // (The front's predictor–corrector runs on each loader's own step grid, which the
            // detonation shifts: strike times agree to well under a microsecond.)
            assert!((sb.time - (alone.time + delay)).abs() < 1e-7, "panel {k}");
            let arrival =
                |c: &Charge, at: f64, d: f64| at + c.parameters_at(d).unwrap().arrival_time;
            let (ta, tb) = (
                arrival(&a, 0.0, sa.distance),
                arrival(&b, delay, sb.distance),
            );
            if (ta - tb).abs() > 1e-4 {
                assert_eq!(sa.time < sb.time, ta < tb, "panel {k}: {sa:?} {sb:?}");
            }
            b_first += usize::from(sb.time < sa.time);
        }
        // The geometry makes the order differ across the pane (b is nearer the +x side).
        assert!(n >= 100, "{n} panels struck by both");
        assert!(
            b_first > 0 && b_first < n,
            "{b_first} of {n} panels struck first by b"
        );
        assert_eq!(both.charge_count(), 2);
        assert_eq!(both.charges().nth(1).unwrap().1, delay);
    }

    #[test]
    fn nothing_happens_before_a_late_detonation() {
        let c = Charge::new(DVec3::new(0.0, 0.0, 6.0), 1.0, Burst::FreeAir).unwrap();
        let (mut w, id) = heavy_pane(&[(c, 0.01)]);
        let arrival = 0.01 + c.parameters_at(3.0).unwrap().arrival_time;
        run(&mut w, arrival - 2e-4);
        assert_eq!(w.loading_status(id).unwrap(), LoadingStatus::Waiting);
        assert_eq!(w.received_impulse(id).unwrap().linear, DVec3::ZERO);
        assert!(!w.all_loaded());
        run(&mut w, 0.04);
        let since = match w.loading_status(id).unwrap() {
            LoadingStatus::Finished { since, .. } => since.unwrap(),
            other => panic!("{other:?}"),
        };
        assert!((since - arrival).abs() < 1e-4, "{since} against {arrival}");
        assert!(w.received_impulse(id).unwrap().linear.z < 0.0);
    }

    #[test]
    fn bad_charge_lists_are_refused() {
        let c = Charge::new(DVec3::Z, 1.0, Burst::FreeAir).unwrap();
        for at in [-1e-3, f64::NAN, f64::INFINITY] {
            let e = World::with_charges(&[(c, 0.0), (c, at)], SimParams::DEFAULT).unwrap_err();
            assert!(
                matches!(
                    e,
                    BlastError::InvalidParameter {
                        parameter: "detonation_time_s",
                        ..
                    }
                ),
                "{e:?}"
            );
        }
        let e = World::with_charges(&[], SimParams::DEFAULT).unwrap_err();
        assert!(matches!(
            e,
            BlastError::InvalidParameter {
                parameter: "charges",
                ..
            }
        ));
    }
}
