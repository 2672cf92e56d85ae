//! Contacts: the rigid-body solver (rapier3d) that moves every body once the blast has set it
//! moving, so that shards and bricks land, pile up and come to rest (`[simulation] contacts`).
//!
//! The contact world is the `blastfx-rapier` crate's ([`fracture_rapier::ContactWorld`]: the
//! colliders, the held same-pane pairs, rapier's settings, rolling resistance, freezing at
//! rest and the loading hand-over; its crate docs give the model and the measurements). This
//! module is the scene's side of it:
//! - the scene's `[ground]` ([`GroundSpec`]) is the half-space ground;
//! - `contacts = "full"` collides everything, `contacts = "ground"` the ground only
//!   ([`fracture_rapier::Collisions`]); `contacts = "none"` never builds a contact world;
//! - bricks, boxes and whole panes collide as cuboids, glTF meshes as their convex hull (a
//!   fixed one as its triangle mesh), shards as their compound of convex prisms
//!   ([`crate::shards`] builds them with [`fracture_rapier::shard_pieces`]);
//! - the blast loading is the paper's, unchanged: blast-core's [`World`] keeps the charges'
//!   fronts, the event queue of panels and the exact per-step pulse integration. When nothing
//!   moving touches anything at the start (a pane in its frame), the world integrates the
//!   loading itself and rapier takes every body over when the last pulse has ended; otherwise
//!   (a stacked wall, bricks on the ground) rapier steps during the loading too, in steps of
//!   [`crate::pipeline::LOADING_CONTACT_DT`] (0.5 ms), the world advancing the blast within
//!   each at its own `dt`.
//!
//! The animation ends when every moving body is frozen, asleep or slower than [`REST_SPEED`]
//! for a quarter of a second, at most at `duration`.

use blast_core::body::Pose;
use blast_core::sim::World;
use fracture_rapier::{Collisions, ContactError, ContactParams, Ground, WorldBody};
use glam::DVec3;

use crate::error::BakeError;
use crate::scene::{Contacts, GroundSpec};

pub use fracture_rapier::{
    BODY_FRICTION, BODY_RESTITUTION, CONTACT_SKIN, REST_SPEED, ROLLING_DAMPING, SETTLE_SPEED,
    SETTLE_TIME, SLIVER_AREA, SOFT_CCD,
};

/// A body's collider, in its own frame.
pub(crate) use fracture_rapier::Shape;

/// What the contact world needs of one baked body.
#[derive(Clone, Debug)]
pub(crate) struct BodySetup {
    /// Its collider.
    pub shape: Shape,
    /// The pane it is a shard of (its index among the fractured panes).
    pub pane: Option<u32>,
    /// A small shard flying as debris (no contacts with other moving bodies).
    pub debris: bool,
    /// Fixed (as the world's body is).
    pub fixed: bool,
    /// Index in the blast [`World`].
    pub world_index: usize,
    /// Name, for messages.
    pub name: String,
}

/// The contact simulation of a bake: the crate's contact world and the bodies' names, for
/// messages.
pub(crate) struct ContactWorld {
    inner: fracture_rapier::ContactWorld,
    names: Vec<String>,
}

impl std::fmt::Debug for ContactWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.inner.fmt(f)
    }
}

impl ContactWorld {
    /// Builds the rapier world: one body per baked body at its pose in `world`, with the mass
    /// properties `world` has for it.
    pub(crate) fn new(
        scene: &str,
        world: &World,
        setups: Vec<BodySetup>,
        ground: Option<&GroundSpec>,
        contacts: Contacts,
        substeps: u32,
        threads: usize,
    ) -> Result<Self, BakeError> {
        let mut params = ContactParams::DEFAULT;
        params.substeps = substeps as usize;
        params.collisions = match contacts {
            Contacts::Full => Collisions::All,
            Contacts::Ground | Contacts::None => Collisions::GroundOnly,
        };
        let ground = ground.map(|g| {
            let mut ground = Ground::at(g.height);
            ground.friction = g.friction;
            ground.restitution = g.restitution;
            ground
        });
        let mut names = Vec::with_capacity(setups.len());
        let bodies: Vec<WorldBody> = setups
            .into_iter()
            .map(|s| {
                debug_assert!(world.is_fixed(s.world_index).is_ok_and(|f| f == s.fixed));
                names.push(s.name);
                WorldBody {
                    index: s.world_index,
                    shape: s.shape,
                    pane: s.pane,
                    debris: s.debris,
                }
            })
            .collect();
        #[cfg_attr(not(feature = "parallel"), allow(unused_mut))]
        let mut inner =
            fracture_rapier::ContactWorld::from_world(world, &params, ground.as_ref(), bodies)
                .map_err(|e| error(scene, &names, e))?;
        #[cfg(feature = "parallel")]
        inner
            .set_threads(threads)
            .map_err(|e| error(scene, &names, e))?;
        #[cfg(not(feature = "parallel"))]
        let _ = threads;
        Ok(Self { inner, names })
    }

    /// One rapier step of `dt`. While `world` is still loading (`loading` is then the blast's
    /// own step), the world first advances the blast over the same `dt` in steps of at most
    /// `loading`, at rapier's poses, and the impulses it gives each body over them go into its
    /// rapier body; the world's loading stops early once it has ended. Returns the time
    /// stepped.
    pub(crate) fn step(
        &mut self,
        scene: &str,
        world: &mut World,
        dt: f64,
        loading: Option<f64>,
    ) -> Result<f64, BakeError> {
        self.inner
            .step_with_world(world, dt, loading)
            .map_err(|e| error(scene, &self.names, e))
    }

    /// Whether any moving body touches the ground or another moving body (not a held pair) at
    /// the start. If none does, the blast loading can run in blast-core's own integrator and
    /// hand the bodies over when it ends ([`Self::take_over`]).
    pub(crate) fn touching_at_start(&mut self) -> bool {
        self.inner.touching_at_start()
    }

    /// Gives every moving rapier body the pose and velocities `world`'s body has, waking those
    /// that move.
    pub(crate) fn take_over(&mut self, scene: &str, world: &World) -> Result<(), BakeError> {
        self.inner
            .take_over(world)
            .map_err(|e| error(scene, &self.names, e))
    }

    /// Once per sample: rolling resistance and freezing ([`fracture_rapier::ContactWorld::settle`]).
    pub(crate) fn after_sample(&mut self, dt: f64) {
        self.inner.settle(dt);
    }

    /// Awake, flying and frozen bodies, as of the last sample.
    pub(crate) fn activity(&self) -> fracture_rapier::Activity {
        self.inner.activity()
    }

    /// Bodies frozen once settled.
    pub(crate) fn frozen_count(&self) -> usize {
        self.inner.frozen_count()
    }

    /// Pose of baked body `i`.
    pub(crate) fn pose(&self, i: usize) -> Pose {
        self.inner.pose(i)
    }

    /// Linear velocity of baked body `i` (its centre of mass), m/s.
    pub(crate) fn velocity(&self, i: usize) -> DVec3 {
        self.inner.velocity(i)
    }

    /// Kinetic plus gravitational potential energy of the moving bodies, J (potential from
    /// the ground's height, or y = 0 without one).
    pub(crate) fn energy(&self, ground: f64) -> f64 {
        self.inner.energy(ground)
    }

    /// Whether every moving body is asleep or its centre of mass moves slower than
    /// [`REST_SPEED`].
    pub(crate) fn all_slow(&self) -> bool {
        self.inner.all_slow()
    }
}

/// The contact world's error as the bake's: the scene, and the body's name where there is one.
fn error(scene: &str, names: &[String], e: ContactError) -> BakeError {
    match e {
        ContactError::Blast(e) => BakeError::blast(scene, "simulation", e),
        ContactError::Collider { body, reason } => BakeError::Collider {
            scene: scene.into(),
            at: names.get(body).cloned().unwrap_or_default(),
            reason: reason.to_string(),
        },
        other => BakeError::Collider {
            scene: scene.into(),
            at: "simulation".into(),
            reason: other.to_string(),
        },
    }
}
