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

/// Parameters of a [`World`]. Plain data; see [`SimParams::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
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
    loader: BlastLoader,
    bodies: Vec<RigidBody>,
    received: Vec<ReceivedImpulse>,
    /// The loader's handle of each body, by body index.
    handles: Vec<BodyHandle>,
    poses: Vec<Pose>,
    /// The loader's output of a step.
    loads: Vec<(BodyHandle, BodyLoad)>,
    /// The same, one per body (zero for a body not loaded in the step).
    body_loads: Vec<BodyLoad>,
    fixed: Vec<bool>,
}

impl World {
    /// An empty world with one charge; time 0 is the detonation.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for invalid parameters or charge.
    pub fn new(charge: Charge, params: SimParams) -> Result<Self, BlastError> {
        params.validate()?;
        Ok(Self {
            params,
            loader: BlastLoader::new(charge, params.loading)?,
            bodies: Vec::new(),
            received: Vec::new(),
            handles: Vec::new(),
            poses: Vec::new(),
            loads: Vec::new(),
            body_loads: Vec::new(),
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
        let handle = self.loader.add_body(shape, &body.pose())?;
        let id = self.bodies.len();
        // A world never removes bodies, so its loader fills its slots in order: a body's slot is
        // its index (which `step` relies on to look poses up).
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

    /// Advances the world by `dt` seconds.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a `dt` that is not finite and > 0.
    pub fn step(&mut self, dt: f64) -> Result<(), BlastError> {
        let t0 = self.loader.time();
        self.poses.clear();
        self.poses.extend(self.bodies.iter().map(RigidBody::pose));
        let poses = &self.poses;
        self.loader
            .step(dt, |h| poses[h.index() as usize], &mut self.loads)?;
        self.body_loads.clear();
        self.body_loads
            .resize(self.bodies.len(), BodyLoad::default());
        for &(h, load) in &self.loads {
            self.body_loads[h.index() as usize] = load;
        }
        let p = &self.params;
        for (i, body) in self.bodies.iter_mut().enumerate() {
            let load = self.body_loads[i];
            let handle = self.handles[i];
            self.received[i].linear += load.impulse;
            self.received[i].angular += load.angular_impulse;
            if self.fixed[i] {
                continue;
            }
            let status = self.loader.status(handle)?;
            if p.hold_until_struck && status == LoadingStatus::Waiting {
                continue;
            }
            // Ballistic from the first step that starts after the last pulse ended.
            let ballistic = matches!(status, LoadingStatus::Finished { at, .. } if at <= t0);
            let drag = if ballistic && p.damping > 0.0 {
                let v = body.linear_velocity();
                let speed = v.length();
                if speed > 0.0 {
                    let area =
                        projected_area(self.loader.panels(handle)?, body.rotation(), v / speed);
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

    /// Time since detonation, s.
    pub fn time(&self) -> f64 {
        self.loader.time()
    }

    /// The front: `(radius m, time s)` (see [`BlastLoader::front`]).
    pub fn front(&self) -> (f64, f64) {
        self.loader.front()
    }

    /// The parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// The charge.
    pub fn charge(&self) -> &Charge {
        self.loader.charge()
    }

    /// The loading engine (panel records, statuses); [`Self::body_handle`] gives a body's
    /// handle in it.
    pub fn loader(&self) -> &BlastLoader {
        &self.loader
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
        self.loader.status(self.body_handle(i)?)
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
        self.loader.all_finished()
    }

    /// The panels of body `i`, body-local.
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn panels(&self, i: usize) -> Result<&[Panel], BlastError> {
        self.loader.panels(self.body_handle(i)?)
    }

    /// Panel `panel` of body `body`: its strike (pulse, time, angle) and received impulse, for
    /// plotting a pressure–time history (`strike.pulse.pressure(t − strike.time)`).
    ///
    /// # Errors
    /// [`BlastError::UnknownIndex`] if there is none.
    pub fn panel_record(&self, body: usize, panel: usize) -> Result<PanelRecord, BlastError> {
        self.loader.panel_record(self.body_handle(body)?, panel)
    }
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

    #[test]
    fn invalid_params() {
        let mut p = SimParams::DEFAULT;
        p.damping = -1.0;
        assert!(World::new(Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap(), p).is_err());
    }
}
