//! # fracture_rapier
//!
//! Fracture shards and blast-loaded bodies as [rapier3d](https://rapier.rs) (f64) rigid
//! bodies, set up the way blast-fracture's baked scenes land them: shards of a blown-in
//! window that fly, land on the floor, slide, pile up and come to rest. The blast loading
//! (blast-core's [`World`](blast_core::sim::World) or
//! [`BlastLoader`](blast_core::loading::BlastLoader), after Neff & Fiume 1999) stays the
//! paper's; rapier does the contacts.
//!
//! What it has:
//! - **colliders** ([`shard_pieces`], [`Shape`]): a shard's exact shape as a compound of
//!   convex prisms, its outline simplified to within [`COLLIDER_TOLERANCE`] and cut into
//!   pieces of at most [`MAX_PIECE_CORNERS`] corners; slivers under [`SLIVER_AREA`] as their
//!   box; the body's mass properties are always the fragment's exact ones;
//! - **a contact world** ([`ContactWorld`]): the ground as a half-space, fixed objects, moving
//!   bodies, rapier's settings, the held pairs, rolling resistance, freezing at rest and the
//!   rest test;
//! - **the loading hand-over** ([`ContactWorld::step_with_world`],
//!   [`ContactWorld::take_over`], [`ContactWorld::step_with_loader`]);
//! - **conversions** ([`convert`]) between glam 0.34 / blast-core types and rapier's.
//!
//! Units are SI: metres, kilograms, seconds. The world's y axis is up (the ground is the
//! plane y = [`Ground::height`]); a shard's frame is its fragment's: the pane's axes, origin
//! at its centre of mass, its faces at z = ±thickness/2.
//!
//! ## Example: a pane that falls flat and comes to rest
//!
//! ```
//! use blast_core::body::Pose;
//! use fracture::glam::{DQuat, DVec2, DVec3};
//! use fracture::{FractureParams, Outline, ShatterParams, shatter};
//! use fracture_rapier::{BlastLink, BodySetup, ContactParams, ContactWorld, Ground, is_speck};
//!
//! // A 30 cm × 20 cm pane of 6 mm glass, cracked from its centre.
//! let (width, height, thickness) = (0.3, 0.2, 0.006);
//! let params = FractureParams {
//!     crack_length: 0.06,
//!     origins: vec![DVec2::new(0.15, 0.1)],
//!     grid_resolution: 256,
//!     ..FractureParams::DEFAULT
//! };
//! let shattered = shatter(&Outline::rectangle(width, height)?, &params, &ShatterParams::DEFAULT)?;
//!
//! // Level, 2 cm above the ground: its front face up.
//! let gravity = DVec3::new(0.0, -9.81, 0.0);
//! let mut world = ContactWorld::new(&ContactParams::DEFAULT, gravity, Some(&Ground::DEFAULT))?;
//! let pane = Pose::new(DVec3::new(0.0, 0.02, 0.0), DQuat::from_rotation_x(-0.5 * std::f64::consts::PI));
//! let corner = DVec3::new(0.5 * width, 0.5 * height, 0.0);
//! for shard in shattered.shards.iter().filter(|s| !is_speck(s)) {
//!     let pose = Pose::new(pane.transform_point(shard.position - corner), pane.rotation);
//!     world.add_body(BodySetup::shard(shard, thickness, pose, 0, BlastLink::None)?)?;
//! }
//! world.wake_all(); // bodies start asleep, waiting for the blast
//!
//! // 1/480 s steps, rolling resistance and freezing once per 1/60 s frame.
//! for _frame in 0..120 {
//!     for _ in 0..8 {
//!         world.step(1.0 / 480.0)?;
//!     }
//!     world.settle(1.0 / 60.0);
//! }
//! assert!(world.all_slow());
//! for i in 0..world.len() {
//!     assert!(world.pose(i).position.y > 0.0 && world.pose(i).position.y < 0.01);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `examples/blown_in.rs` blows a pane in with blast-core's `World` and lands it as
//! blast-fracture's scenes do; `engine-examples`' `rapier_window` does it with a
//! [`BlastLoader`](blast_core::loading::BlastLoader) in the engine's own loop.
//!
//! ## The model
//!
//! What collides, and as what:
//! - the ground ([`Ground`]): a half-space, so nothing tunnels through it;
//! - fixed objects ([`BodySetup::fixed`]): static colliders (a box, a hull, a triangle mesh);
//! - moving bodies: their [`Shape`]; a shard ([`BodySetup::shard`]) as its compound of convex
//!   prisms. On a 1.1 m × 0.9 m window blown in by 3 kg of TNT at 3 m this is 1,201 pieces
//!   for 269 shards (4,477 unsimplified) and a simulation 4 times faster.
//!
//! **Held pairs.** The shards of a pane start edge to edge. A pair of them whose boxes come
//! within the contact distance of each other at the start does not collide until the boxes
//! have separated once (a contact hook), so the first contact adds no energy; the other pairs
//! collide from the start. A shard whose pairs are all released loses its hook, so rapier
//! recycles its contacts again. [`Collisions::GroundOnly`] keeps only the ground.
//!
//! The ground is a half-space, and a half-space's box is infinite: the hook also skips a
//! body's pair with it while the body's box is higher above it than the body can come down in
//! a step.
//!
//! **Asleep until struck.** Moving bodies start asleep: a wall of loose bricks stands until
//! the blast's first impulse wakes it, a pane stays in its frame. Rapier wakes a sleeping body
//! that something awake touches.
//!
//! **Rapier's settings** ([`ContactParams`]), each measured on the window above:
//! - length unit [`LENGTH_UNIT`] (0.1 m: its tolerances fit shards millimetres thick);
//! - steps: blast-fracture's scenes step at 1/320 s with [`SUBSTEPS`] (2) solver substeps
//!   (rapier's narrow phase once a step, its solver twice on those contacts): no shard of the
//!   default window dips more than 9 mm into the floor on landing over four seeds, against
//!   3–6 mm at 1/480 s with 4 substeps (1.6× the cost), 8–12 mm at 1/240 s and up to 5 cm at
//!   1/120 s. A thin shard landing on a corner is kicked into a spin, and its far corner
//!   comes down faster than any contact predicted at the step's start;
//! - inertia rescaled into rapier's working range ([`InertiaConversion::Rescaled`]): taken as
//!   it is, rapier 0.36 gets the principal axes of shards of a few grams wrong, and at steps
//!   of 1/120 s their first contact with the floor spun them up to 130 rad/s and into it;
//! - contacts predicted [`PREDICTION`] (2 cm) ahead;
//! - no swept CCD: rapier 0.36's sweeps recompute each piece's mass properties and took 40 %
//!   of the run, and the half-space ground cannot be tunnelled through; rapier's soft CCD
//!   instead (contacts predicted as far ahead as a body moves in a step, up to [`SOFT_CCD`],
//!   [`DEBRIS_SOFT_CCD`] for debris);
//! - colliders without a compound where one shape will do (a shard of one convex piece, an
//!   off-centre box): rapier walks a compound's parts and their boxes at every step;
//! - with the `parallel` feature, rapier on a thread pool ([`ContactWorld::set_threads`]): the
//!   same bytes for any number of threads;
//! - every collider's contact skin [`CONTACT_SKIN`], friction [`BODY_FRICTION`], restitution
//!   [`BODY_RESTITUTION`];
//! - no speed cap (rapier's default, 400 length units a second, is 40 m/s at our unit).
//!
//! **Rolling resistance and freezing** ([`ContactWorld::settle`], once per frame): rapier
//! lacks rolling resistance, so a body that touches anything has angular damping
//! [`ROLLING_DAMPING`]. A body touching something whose centre stays under
//! [`SETTLE_SPEED`] for [`SETTLE_TIME`] is frozen (made fixed): nothing moves it again.
//! Without this a few small shards keep turning on the spot for ever. Everything is at rest
//! ([`ContactWorld::all_slow`]) when every moving body is frozen, asleep or slower than
//! [`REST_SPEED`].
//!
//! **Dust.** Fragments under [`SPECK_AREA`] (1 mm²) are best left out ([`is_speck`]): the
//! blast on their broken sides would fling them at hundreds of metres per second.
//!
//! ## The blast-loading hand-over
//!
//! With a blast-core [`World`](blast_core::sim::World) ([`ContactWorld::from_world`]):
//! - when nothing moving touches the ground or another moving body at the start
//!   ([`ContactWorld::touching_at_start`] is false: a pane in its frame), run the loading in
//!   the world's own integrator ([`World::step`](blast_core::sim::World::step)) and hand every
//!   body to rapier (pose and velocities) when the last pulse has ended
//!   ([`ContactWorld::take_over`]): a shard leaves the blast with its ballistic velocity, bit
//!   for bit; then [`ContactWorld::step_with_world`] with no loading step (still-air drag on
//!   every free body as the world has it, flying or sliding);
//! - otherwise (a stacked wall, bricks on the ground) rapier integrates during the loading
//!   too: [`ContactWorld::step_with_world`] with the blast's own step. Within each rapier step
//!   the world advances the blast at its own step at the poses of rapier's last step
//!   ([`World::step_loading`](blast_core::sim::World::step_loading)), and each body's
//!   impulses summed over them go into its rapier body before rapier's step. A body then
//!   takes the blast's impulse up to one rapier step early and is loaded at a pose up to one
//!   step old: at 0.5 ms, a brick at 19 m/s is 1 cm off. Rapier at every loading step
//!   (20 µs) cost a brick wall 40 % more and a building front 4 times more.
//!
//! With a [`BlastLoader`](blast_core::loading::BlastLoader) (an engine that owns its bodies:
//! [`BlastLink::Loader`]), [`ContactWorld::step_with_loader`] does the second: the loader
//! takes rapier's poses and its impulses go into rapier.
//!
//! Determinism: rapier's `enhanced-determinism` and the core crates' `libm` maths give the
//! same bytes on every platform for the same inputs.

pub mod convert;
mod error;
mod params;
mod shape;
mod world;

pub use error::{ColliderError, ContactError, PiecesError};
pub use params::{
    BODY_FRICTION, BODY_RESTITUTION, CONTACT_SKIN, Collisions, ContactParams, Ground,
    InertiaConversion, LENGTH_UNIT, PREDICTION, REST_SPEED, ROLLING_DAMPING, SETTLE_SPEED,
    SETTLE_TIME, SLIVER_AREA, SOFT_CCD, SUBSTEPS,
};
pub use rapier3d_f64;
pub use shape::{
    COLLIDER_TOLERANCE, MAX_PIECE_CORNERS, SPECK_AREA, Shape, is_speck, pane_shard_pieces,
    shard_pieces, shard_pieces_with,
};
pub use world::{
    Activity, BlastLink, BodySetup, ContactWorld, DEBRIS_MASS, DEBRIS_SOFT_CCD, SWEPT_SPEED,
    WorldBody, debris_box,
};
