//! # blast-core
//!
//! The blast-wave model of Neff & Fiume, *A Visual Model for Blast Waves and Fracture*
//! (Graphics Interface 1999), section 2: how hard, for how long and from which direction a TNT
//! blast pushes on the objects around it, and how they fly off.
//!
//! ## The model
//!
//! - **Blast curves** ([`curves`]): the peak side-on overpressure P_s, the normally reflected
//!   overpressure P_r, the side-on and reflected impulses, arrival time, positive-phase duration
//!   and shock-front velocity U of the Kingery–Bulmash 1984 fits (as tabulated in
//!   UFC 3-340-02), for spherical free-air and hemispherical surface bursts, with the dynamic
//!   pressure q, particle velocity and density behind the front from Rankine–Hugoniot
//!   ([`rankine_hugoniot`]). Outside each fit's range a documented continuous extension, flagged
//!   in [`curves::Extrapolation`]. Other explosives through TNT equivalence ([`explosive`]).
//! - **Reflection** ([`reflection`]): C_r(α, P_s) = P_r(α)/P_s from head-on to grazing, regular
//!   reflection from oblique-shock theory, the Mach stem beyond the transition angle.
//! - **Pulses** ([`pulse`]): triangular (period- or impulse-preserving) and Friedlander pulses,
//!   and the paper's translatory pulse on a front face (Fig. 6): the reflected pressure relieved
//!   to the drag pressure over the clearing time t_c = 3S/U (eq. 3), on top of the drag pulse
//!   C_d·q. Every pulse integrates exactly over any interval.
//! - **Objects** ([`mesh`], [`panel`], [`body`]): closed triangle meshes with exact mass
//!   properties, panels (centre, normal, area, body) at a chosen granularity, rigid bodies.
//! - **Simulation** ([`loading`], [`sim`]): the front advances by the paper's predictor–corrector
//!   on U; front-facing panels wait in an event queue sorted by distance; a struck panel's pulse
//!   is fixed at the strike and integrated exactly over each step, so the impulse a body gets
//!   does not depend on the time step; then the body flies under gravity and air resistance.
//!   Panels whose line of sight to the charge is blocked get a shadowed pulse. [`sim::World`] is
//!   the built-in rigid-body world; [`loading::BlastLoader`] gives the impulses to engines that
//!   own their bodies (rapier, Bevy).
//!
//! ## Conventions
//!
//! - **Units**: SI everywhere — metres, kilograms, seconds, pascals, newtons, radians; the
//!   TNT-equivalent mass W in kg.
//! - **Scaled distance**: Z = R / W^(1/3) in m/kg^(1/3); scaled times and impulses are divided
//!   by W^(1/3) (s/kg^(1/3), Pa·s/kg^(1/3)).
//! - **Angle of incidence** α: between the direction the front travels and the surface normal;
//!   0 is head-on (normal) reflection, π/2 grazing (side-on).
//! - **Frames**: world axes are Y-up (as glTF); meshes and panels are body-local, posed by a
//!   [`body::Pose`] (position of the body origin, orientation quaternion).
//! - **Time** 0 is the detonation.
//!
//! ## Features
//!
//! - `std` (default): the platform's float maths.
//! - `libm`: the pure-Rust `libm` for float maths — needed without `std`, and it gives the same
//!   bits on every platform (it takes precedence over `std` when both are on).
//!
//! Without `std` the crate is `no_std` + `alloc` (it builds for `thumbv7em-none-eabihf`). One
//! of the two features is required.
//!
//! The crate re-exports [`glam`], whose `DVec3` and `DQuat` are in its API, so that an engine
//! can use the same version.
//!
//! ## Example: the built-in world
//!
//! ```
//! use blast_core::body::Pose;
//! use blast_core::curves::{self, Burst, Charge};
//! use blast_core::glam::{DQuat, DVec3};
//! use blast_core::mesh::Mesh;
//! use blast_core::panel::PanelGranularity;
//! use blast_core::reflection::reflection_coefficient;
//! use blast_core::sim::{SimParams, World};
//!
//! // The curves at Z = 2 m/kg^(1/3), free air.
//! let p = curves::scaled(2.0, Burst::FreeAir)?;
//! assert!(p.reflected_overpressure > 2.0 * p.side_on_overpressure);
//!
//! // 3 kg of TNT at 3 m: the wave 40 degrees off the normal of a wall.
//! let charge = Charge::new(DVec3::new(0.0, 1.0, 3.0), 3.0, Burst::FreeAir)?;
//! let b = charge.parameters_at(3.0)?;
//! let cr0 = b.reflected_overpressure / b.side_on_overpressure;
//! let cr = reflection_coefficient(40f64.to_radians(), b.side_on_overpressure, cr0);
//! assert!(cr > 1.0 && cr < cr0 + 1.0);
//!
//! // A 6 mm glass pane facing the charge, loaded panel by panel, then flying.
//! let mut world = World::new(charge, SimParams::DEFAULT)?;
//! let pane = world.add_body(
//!     &Mesh::pane(1.0, 0.8, 0.006)?,
//!     2500.0,
//!     PanelGranularity::MERGE_COPLANAR,
//!     Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY),
//! )?;
//! while !world.all_loaded() {
//!     world.step(2e-5)?;
//! }
//! let v = world.body(pane)?.linear_velocity();
//! assert!(v.z < -1.0, "pushed away from the charge: {v}");
//! # Ok::<(), blast_core::BlastError>(())
//! ```
//!
//! ## Example: an engine that owns its bodies
//!
//! [`loading::BlastLoader`] names bodies by [`loading::BodyHandle`], a generational index:
//! bodies can be added and removed at any time, and a removed body's handle is an error, never
//! another body. Each step asks the engine for poses by handle and returns impulses by handle.
//!
//! ```
//! use std::collections::HashMap;
//!
//! use blast_core::body::Pose;
//! use blast_core::curves::{Burst, Charge};
//! use blast_core::glam::{DQuat, DVec3};
//! use blast_core::loading::{BlastLoader, BodyHandle, BodyShape, LoadingParams};
//! use blast_core::mesh::{MassProperties, Mesh};
//! use blast_core::panel::PanelGranularity;
//!
//! let mut loader = BlastLoader::new(Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir)?, LoadingParams::DEFAULT)?;
//! let mesh = Mesh::cuboid(DVec3::splat(0.2))?;
//! let com = MassProperties::from_mesh(&mesh, 2000.0)?.center_of_mass;
//! // The engine's own body table (here a map from handle to pose and velocity).
//! let mut engine: HashMap<BodyHandle, (Pose, DVec3)> = HashMap::new();
//! for x in [-1.0, 0.0, 1.0] {
//!     let pose = Pose::new(DVec3::new(x, 0.0, 3.0), DQuat::IDENTITY);
//!     let shape = BodyShape::from_mesh(&mesh, com, PanelGranularity::MERGE_COPLANAR)?;
//!     engine.insert(loader.add_body(shape, &pose)?, (pose, DVec3::ZERO));
//! }
//! let mut loads = Vec::new();
//! while !loader.all_finished() {
//!     loader.step(1e-5, |body| engine[&body].0, &mut loads)?;
//!     for (body, load) in &loads {
//!         engine.get_mut(body).unwrap().1 += load.impulse / 16.0; // 16 kg: Δv = J / m
//!     }
//! }
//! let first = loader.bodies().next().unwrap();
//! loader.remove_body(first)?;
//! assert!(loader.status(first).is_err(), "stale handle");
//! assert!(engine.values().all(|(_, v)| v.z > 0.0));
//! # Ok::<(), blast_core::BlastError>(())
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(rustdoc::broken_intra_doc_links)]

extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "blastfx-core (and blastfx-fracture, which uses its maths) needs either the `std` or the \
     `libm` feature for float maths"
);

/// Float maths routed through `libm` or `std`: shared with blastfx-fracture, which routes the
/// same way; not part of the API.
#[doc(hidden)]
pub mod math;

pub mod body;
pub mod curves;
pub mod error;
pub mod explosive;
mod handle;
pub mod loading;
pub mod mesh;
pub mod panel;
pub mod pulse;
pub mod rankine_hugoniot;
pub mod reflection;
pub mod sim;

pub use error::BlastError;
pub use glam;
