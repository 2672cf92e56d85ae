//! Contacts: the rigid-body solver (rapier3d) that moves every body once the blast has set it
//! moving, so that shards and bricks land, pile up and come to rest (`[simulation] contacts`).
//!
//! The blast loading is the paper's, unchanged: blast-core's [`World`] keeps the charges'
//! fronts, the event queue of panels and the exact per-step pulse integration.
//! - When nothing moving touches the ground or another moving body at the start (a pane in
//!   its frame), the loading runs in the world's own integrator, exactly as with
//!   `contacts = "none"`, and rapier takes every body over (pose and velocities) when the last
//!   pulse has ended: a shard leaves the blast with its ballistic velocity, bit for bit.
//! - Otherwise (a stacked wall, bricks on the ground) rapier integrates during the loading too,
//!   in steps of [`crate::pipeline::LOADING_CONTACT_DT`] (0.5 ms): within each, the world
//!   advances the blast at its own `dt` at the poses of rapier's last step
//!   ([`World::step_loading`]; the front, the strikes and the pulse integrals exact as ever),
//!   and each body's impulse and angular impulse summed over them go into its rapier body
//!   before rapier's step. A body then takes the blast's impulse up to 0.5 ms early and is
//!   loaded at a pose up to 0.5 ms old: a brick at 19 m/s is 1 cm off. Rapier at every
//!   loading step (20 µs) cost the brick wall 40 % more and a facade 4 times more.
//!
//! What collides, and as what:
//! - the ground (`[ground]`): a half-space, so nothing tunnels through it;
//! - fixed objects: static colliders (boxes as cuboids, meshes as triangle meshes);
//! - bricks, boxes and whole panes: cuboids; glTF meshes: their convex hull (a mesh that is
//!   far from convex collides as its hull, which is larger);
//! - shards: their shape, a compound of convex prisms: the fragment's outline simplified to
//!   within 1 mm ([`fracture::convex::simplify_outline`]; a crack-grown outline has many
//!   nearly collinear vertices, and every corner costs contact tests), cut into convex pieces
//!   of at most four corners each (Hertel–Mehlhorn on its triangulation,
//!   [`fracture::convex`]); slivers under [`SLIVER_AREA`] as their box. The mass properties
//!   are the exact fragment's, whatever the collider. On `window` this is 1,201
//!   pieces for 269 shards (4,477 unsimplified) and a bake 4 times faster.
//!
//! Shards of one pane start edge to edge. A pair of them whose boxes come within the contact
//! distance of each other at the start does not collide until the boxes have separated once
//! (a contact hook), so the first contact adds no energy; the other pairs collide from the
//! start. A shard whose pairs are all released loses its hook, so rapier recycles its
//! contacts again. `contacts = "ground"` keeps only the ground.
//!
//! The ground is a half-space, and a half-space's box is infinite: a hook skips a body's pair
//! with it while the body's box is higher above it than the body can come down in a step.
//!
//! Bodies are asleep until the blast first loads them (the built-in world's
//! `hold_until_struck`): a wall of loose bricks stands until the front arrives, a pane stays in
//! its frame. Rapier wakes a sleeping body that something awake touches.
//!
//! Rapier's settings, each measured on `window`:
//! - length unit 0.1 m (its tolerances fit shards millimetres thick);
//! - contacts predicted 2 cm ahead, at steps of `contact_dt` (1/480 s): no shard dips more
//!   than 2.4 mm into the floor (12 mm with 1 cm; 2 cm at steps of 1/240 s), for about a
//!   quarter more time;
//! - no swept CCD: rapier 0.36's sweeps recompute each piece's mass properties and took 40 %
//!   of the run, and the half-space ground cannot be tunnelled through; rapier's soft CCD
//!   instead (contacts predicted up to [`SOFT_CCD`] ahead along a body's motion);
//! - rolling resistance, which rapier lacks: angular damping [`ROLLING_DAMPING`] while a body
//!   touches anything;
//! - a body touching something whose centre stays under [`SETTLE_SPEED`] for [`SETTLE_TIME`]
//!   is frozen (made fixed): nothing moves it again. Without this a few small shards keep
//!   turning on the spot for ever and the animation never ends;
//! - no speed cap (rapier's default, 400 length units a second, is 40 m/s at our unit);
//! - the paper's air resistance as without contacts (quadratic drag on the projected area,
//!   spin damping) on every body that has left the blast and touched nothing at the last
//!   sample; rolling resistance instead while it touches something.
//!
//! The animation ends when every moving body is frozen, asleep or slower than [`REST_SPEED`]
//! for a quarter of a second, at most at `duration`.

use std::collections::HashSet;

use blast_core::body::Pose;
use blast_core::sim::World;
use glam::{DQuat, DVec3};
use rapier3d_f64::prelude::*;

use crate::error::BakeError;
use crate::scene::{Contacts, GroundSpec};

/// Friction of every moving body and fixed object (rapier averages the two of a pair).
pub const BODY_FRICTION: f64 = 0.5;
/// Restitution of every moving body and fixed object.
pub const BODY_RESTITUTION: f64 = 0.1;
/// Angular damping of a moving body while it touches something, 1/s: rolling resistance.
pub const ROLLING_DAMPING: f64 = 5.0;
/// A body touching something whose centre stays slower than this for [`SETTLE_TIME`] is
/// frozen, m/s. Twice [`REST_SPEED`]: rapier leaves a few small shards lying flat turning on
/// the spot at a few rad/s, their centres wandering at about 1 cm/s.
pub const SETTLE_SPEED: f64 = 0.02;
/// How long a body must stay slow while touching something before it is frozen, s.
pub const SETTLE_TIME: f64 = 0.25;
/// A body is at rest below this speed, m/s (or once rapier has put it to sleep).
pub const REST_SPEED: f64 = 0.01;

/// How far ahead rapier's soft CCD looks for a moving body's contacts, m: a shard falling
/// edge-first at 5 m/s onto the floor dips 6 mm at steps of 1/480 s with it, 12 mm without.
pub const SOFT_CCD: f64 = 0.05;
/// Rapier's length unit, m (see [`ContactWorld::new`]).
const LENGTH_UNIT: f64 = 0.1;
/// How far ahead contacts are predicted, m.
const PREDICTION: f64 = 0.02;
/// Every collider's contact skin, m: contacts start this far out, which keeps thin prisms from
/// sinking into the ground. Resting shards float this far above it.
pub const CONTACT_SKIN: f64 = 1e-3;
/// A shard whose box (in the pane's plane) is smaller than this collides as that box, m²:
/// rapier 0.36 cannot rest prisms this small on a half-space (they spin up and sink in),
/// while a cuboid rests. Its mass properties stay the exact ones.
pub const SLIVER_AREA: f64 = 1e-4;

/// The corners' bounding box, in the body frame.
fn bounds(pieces: &[Vec<DVec3>]) -> (DVec3, DVec3) {
    pieces.iter().flatten().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Whether a shard is a sliver (see [`SLIVER_AREA`]).
fn is_sliver(pieces: &[Vec<DVec3>]) -> bool {
    let (lo, hi) = bounds(pieces);
    (hi.x - lo.x) * (hi.y - lo.y) < SLIVER_AREA
}

/// A body's collider, in its own frame.
#[derive(Clone, Debug)]
pub(crate) enum Shape {
    /// A box: its centre and half extents.
    Cuboid {
        /// Centre, body frame.
        centre: DVec3,
        /// Half extents.
        half: DVec3,
    },
    /// Convex pieces, each given by its corners.
    Pieces(Vec<Vec<DVec3>>),
    /// The convex hull of these points.
    Hull(Vec<DVec3>),
    /// A triangle mesh (fixed objects only).
    TriMesh(Vec<DVec3>, Vec<[u32; 3]>),
}

/// What the contact world needs of one baked body.
#[derive(Clone, Debug)]
pub(crate) struct BodySetup {
    /// Its collider.
    pub shape: Shape,
    /// The pane it is a shard of (its index among the fractured panes).
    pub pane: Option<u32>,
    /// Fixed.
    pub fixed: bool,
    /// Index in the blast [`World`].
    pub world_index: usize,
    /// Name, for messages.
    pub name: String,
}

/// Collision groups: the ground, fixed objects, moving bodies.
const GROUND: Group = Group::GROUP_1;
const FIXED: Group = Group::GROUP_2;
const MOVING: Group = Group::GROUP_3;

/// The ground collider's `user_data` (shards carry their body index + 1, everything else 0).
const GROUND_TAG: u128 = u128::MAX;

/// Which pairs rapier computes contacts for: not the same-pane shard pairs still held apart
/// (see the module docs), and not a body with the ground while the body's box is clearly above
/// it. The half-space ground's box is infinite, so without the second test rapier would test
/// every convex piece of every shard against the ground at every step, wherever it is.
struct PairFilter<'a> {
    /// Held pairs, by baked body index.
    held: &'a HashSet<(u32, u32)>,
    /// The ground's height, m.
    ground: f64,
    /// The step, s.
    dt: f64,
}

impl PhysicsHooks for PairFilter<'_> {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let (c1, c2) = (
            &context.colliders[context.collider1],
            &context.colliders[context.collider2],
        );
        let (a, b) = (c1.user_data, c2.user_data);
        if a == GROUND_TAG || b == GROUND_TAG {
            let (other, body) = if a == GROUND_TAG {
                (c2, context.rigid_body2)
            } else {
                (c1, context.rigid_body1)
            };
            let aabb = other.compute_aabb();
            // How far its lowest point can come down in a step, with margin: the prediction
            // and both skins, its speed, and its spin times its box's half diagonal.
            let motion = body.and_then(|h| context.bodies.get(h)).map_or(0.0, |rb| {
                rb.linvel().length() + rb.angvel().length() * aabb.half_extents().length()
            });
            let reach = PREDICTION + 2.0 * CONTACT_SKIN + 2.0 * motion * self.dt + 0.01;
            return (aabb.mins.y - self.ground <= reach)
                .then_some(SolverFlags::COMPUTE_RIGID_IMPULSES);
        }
        if a != 0 && b != 0 {
            let (a, b) = ((a - 1) as u32, (b - 1) as u32);
            if self.held.contains(&(a.min(b), a.max(b))) {
                return None;
            }
        }
        Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }
}

fn to_rapier(v: DVec3) -> Vector {
    Vector::from_array(v.to_array())
}

fn from_rapier(v: Vector) -> DVec3 {
    DVec3::from_array(v.to_array())
}

/// The pose of a rapier body in blast-core's types.
fn pose_of(body: &RigidBody) -> Pose {
    Pose::new(
        from_rapier(body.translation()),
        DQuat::from_array(body.rotation().to_array()),
    )
}

/// The contact simulation of a bake.
pub(crate) struct ContactWorld {
    physics: PhysicsWorld,
    /// Rapier body of each baked body.
    handles: Vec<RigidBodyHandle>,
    setups: Vec<BodySetup>,
    held: HashSet<(u32, u32)>,
    steps: u64,
    /// How long each body has been settling (slow and touching something), s.
    settling: Vec<f64>,
    /// Bodies frozen in place once settled.
    frozen: Vec<bool>,
    /// Mass and body-frame centre of mass of each body (rapier gives a fixed body none).
    masses: Vec<(f64, DVec3)>,
    /// The ground's height (far below everything without one), m.
    ground: f64,
    /// Bodies whose blast loading has ended: they fly against still air.
    free: Vec<bool>,
    /// Spin damping in still air, 1/s (the world's `damping · angular_damping`).
    air_spin: f64,
    /// Bodies that touched nothing at the last sample: drag acts on these only.
    flying: Vec<bool>,
}

impl std::fmt::Debug for ContactWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactWorld")
            .field("bodies", &self.handles.len())
            .field("held_pairs", &self.held.len())
            .finish_non_exhaustive()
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
    ) -> Result<Self, BakeError> {
        let gravity = world.params().gravity;
        let mut physics = PhysicsWorld {
            gravity: to_rapier(gravity),
            ..PhysicsWorld::default()
        };
        // Shards are millimetres thick and centimetres across: rapier's tolerances (allowed
        // penetration, prediction distance, sleep speed) scaled to 10 cm, not 1 m.
        physics.integration_parameters.length_unit = LENGTH_UNIT;
        // Speculative contacts 1 cm ahead: a shard landing at 5 m/s covers 1 cm per step of
        // 1/480 s, so it meets the floor's contact before it is in the floor.
        physics
            .integration_parameters
            .normalized_prediction_distance = PREDICTION / LENGTH_UNIT;
        // No sweeps (rapier's CCD recomputes each convex piece's mass properties per sweep and
        // took 40 % of the run): the ground is a half-space nothing tunnels through, and the
        // speculative contacts above catch the frame, the wall and the other shards.
        physics.integration_parameters.max_ccd_substeps = 0;
        // Rapier caps every body's speed at 400 length units a second: 40 m/s at a unit of
        // 0.1 m, slower than the shards of a charge close by. No cap.
        physics
            .integration_parameters
            .normalized_max_linear_velocity = f64::MAX;
        let moving_filter = match contacts {
            Contacts::Full => GROUND | FIXED | MOVING,
            Contacts::Ground | Contacts::None => GROUND,
        };
        if let Some(g) = ground {
            physics.insert(
                RigidBodyBuilder::fixed().translation(Vector::new(0.0, g.height, 0.0)),
                ColliderBuilder::new(SharedShape::halfspace(Vector::Y))
                    .user_data(GROUND_TAG)
                    .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                    .friction(g.friction)
                    .restitution(g.restitution)
                    .collision_groups(InteractionGroups::new(
                        GROUND,
                        MOVING,
                        InteractionTestMode::And,
                    )),
            );
        }
        let mut handles = Vec::with_capacity(setups.len());
        let mut masses = Vec::with_capacity(setups.len());
        for (index, setup) in setups.iter().enumerate() {
            let body = world
                .body(setup.world_index)
                .map_err(|e| BakeError::blast(scene, "simulation", e))?;
            let pose = body.pose();
            let m = body.mass_properties();
            masses.push((m.mass, m.center_of_mass));
            let fail = |reason: &str| BakeError::Collider {
                scene: scene.into(),
                at: setup.name.clone(),
                reason: reason.into(),
            };
            let shape = match &setup.shape {
                Shape::Cuboid { centre, half } => {
                    let cuboid = SharedShape::cuboid(half.x, half.y, half.z);
                    if *centre == DVec3::ZERO {
                        cuboid
                    } else {
                        SharedShape::compound(vec![(
                            rapier3d_f64::math::Pose::from_translation(to_rapier(*centre)),
                            cuboid,
                        )])
                    }
                }
                Shape::Pieces(pieces) if is_sliver(pieces) => {
                    let (lo, hi) = bounds(pieces);
                    let half = 0.5 * (hi - lo);
                    SharedShape::compound(vec![(
                        rapier3d_f64::math::Pose::from_translation(to_rapier(0.5 * (lo + hi))),
                        SharedShape::cuboid(half.x, half.y, half.z),
                    )])
                }
                Shape::Pieces(pieces) => {
                    let mut parts = Vec::with_capacity(pieces.len());
                    for piece in pieces {
                        let points: Vec<Vector> = piece.iter().map(|&p| to_rapier(p)).collect();
                        let hull = SharedShape::convex_hull(&points)
                            .ok_or_else(|| fail("a convex piece has no hull"))?;
                        parts.push((rapier3d_f64::math::Pose::IDENTITY, hull));
                    }
                    if parts.is_empty() {
                        return Err(fail("no convex pieces"));
                    }
                    SharedShape::compound(parts)
                }
                Shape::Hull(points) => {
                    let points: Vec<Vector> = points.iter().map(|&p| to_rapier(p)).collect();
                    SharedShape::convex_hull(&points)
                        .ok_or_else(|| fail("its vertices have no convex hull"))?
                }
                Shape::TriMesh(vertices, triangles) => SharedShape::trimesh(
                    vertices.iter().map(|&p| to_rapier(p)).collect(),
                    triangles.clone(),
                )
                .map_err(|e| fail(&e.to_string()))?,
            };
            let builder = if setup.fixed {
                RigidBodyBuilder::fixed()
            } else {
                // Asleep until the blast first loads it (or something awake touches it).
                RigidBodyBuilder::dynamic()
                    .sleeping(true)
                    .soft_ccd_prediction(SOFT_CCD)
            };
            let builder = builder
                .translation(to_rapier(pose.position))
                .rotation(to_rapier(pose.rotation.to_scaled_axis()));
            let mut collider = ColliderBuilder::new(shape)
                .contact_skin(CONTACT_SKIN)
                .friction(BODY_FRICTION)
                .restitution(BODY_RESTITUTION);
            if setup.fixed {
                collider = collider.collision_groups(InteractionGroups::new(
                    FIXED,
                    MOVING,
                    InteractionTestMode::And,
                ));
            } else {
                let m = body.mass_properties();
                collider = collider
                    .mass_properties(MassProperties::with_inertia_matrix(
                        to_rapier(m.center_of_mass),
                        m.mass,
                        Matrix::from_cols_array(&m.inertia.to_cols_array()),
                    ))
                    .collision_groups(InteractionGroups::new(
                        MOVING,
                        moving_filter,
                        InteractionTestMode::And,
                    ));
                if setup.pane.is_some() {
                    collider = collider
                        .user_data(index as u128 + 1)
                        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS);
                }
            }
            handles.push(physics.insert(builder, collider).0);
        }
        let n = setups.len();
        let mut this = Self {
            physics,
            handles,
            setups,
            held: HashSet::new(),
            steps: 0,
            settling: vec![0.0; n],
            frozen: vec![false; n],
            masses,
            ground: ground.map_or(f64::NEG_INFINITY, |g| g.height),
            free: vec![false; n],
            flying: vec![true; n],
            air_spin: world.params().damping * world.params().angular_damping,
        };
        this.hold_touching_shards();
        Ok(this)
    }

    /// The world bounding box of body `i`'s colliders.
    fn aabb(&self, i: usize) -> Option<rapier3d_f64::parry::bounding_volume::Aabb> {
        let body = &self.physics.bodies[self.handles[i]];
        let c = body.colliders().first()?;
        Some(self.physics.colliders[*c].compute_aabb())
    }

    /// Records the same-pane shard pairs whose boxes come within the contact prediction
    /// distance and skin of each other (1 mm more) at the start: those rapier would give a
    /// contact.
    fn hold_touching_shards(&mut self) {
        let mut by_pane: Vec<(u32, usize)> = self
            .setups
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.pane.map(|p| (p, i)))
            .collect();
        by_pane.sort_unstable();
        let boxes: Vec<_> = by_pane
            .iter()
            .map(|&(_, i)| {
                self.aabb(i)
                    .map(|b| b.loosened(0.5 * (PREDICTION + CONTACT_SKIN) + 1e-3))
            })
            .collect();
        for a in 0..by_pane.len() {
            for b in a + 1..by_pane.len() {
                if by_pane[a].0 != by_pane[b].0 {
                    break;
                }
                if let (Some(x), Some(y)) = (&boxes[a], &boxes[b])
                    && x.intersects(y)
                {
                    let (i, j) = (by_pane[a].1 as u32, by_pane[b].1 as u32);
                    self.held.insert((i.min(j), i.max(j)));
                }
            }
        }
    }

    /// Releases the held pairs whose boxes no longer overlap.
    fn release_separated(&mut self) {
        if self.held.is_empty() {
            return;
        }
        let mut released = Vec::new();
        for &(i, j) in &self.held {
            if let (Some(a), Some(b)) = (self.aabb(i as usize), self.aabb(j as usize))
                && !a.intersects(&b)
            {
                released.push((i, j));
            }
        }
        for pair in released {
            self.held.remove(&pair);
        }
        // Rapier never recycles the contacts of a pair with a hook: a shard whose held pairs
        // are all released needs none.
        let mut still_held = vec![false; self.handles.len()];
        for &(i, j) in &self.held {
            still_held[i as usize] = true;
            still_held[j as usize] = true;
        }
        for (i, &h) in self.handles.iter().enumerate() {
            if still_held[i] || self.setups[i].pane.is_none() {
                continue;
            }
            for &c in self.physics.bodies[h].colliders() {
                let collider = &mut self.physics.colliders[c];
                if !collider.active_hooks().is_empty() {
                    collider.set_active_hooks(ActiveHooks::empty());
                }
            }
        }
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
        let mut dt = dt;
        if let Some(fine) = loading {
            for (setup, &h) in self.setups.iter().zip(&self.handles) {
                if setup.fixed {
                    continue;
                }
                let pose = pose_of(&self.physics.bodies[h]);
                let target = world
                    .body_mut(setup.world_index)
                    .map_err(|e| BakeError::blast(scene, "simulation", e))?;
                target.set_pose(pose);
            }
            let n = (dt / fine).ceil().max(1.0);
            let h = dt / n;
            let mut sums = vec![(DVec3::ZERO, DVec3::ZERO); self.setups.len()];
            let mut taken = 0.0;
            for _ in 0..n as usize {
                let loads = world
                    .step_loading(h)
                    .map_err(|e| BakeError::blast(scene, "simulation", e))?;
                for (sum, setup) in sums.iter_mut().zip(&self.setups) {
                    let load = loads[setup.world_index];
                    sum.0 += load.impulse;
                    sum.1 += load.angular_impulse;
                }
                taken += h;
                if world.all_loaded() {
                    break;
                }
            }
            dt = taken;
            for ((setup, &h), (impulse, angular)) in self.setups.iter().zip(&self.handles).zip(sums)
            {
                if setup.fixed || (impulse == DVec3::ZERO && angular == DVec3::ZERO) {
                    continue;
                }
                let body = &mut self.physics.bodies[h];
                body.apply_impulse(to_rapier(impulse), true);
                body.apply_torque_impulse(to_rapier(angular), true);
            }
        }
        self.air_drag(scene, world, dt)?;
        self.physics.integration_parameters.dt = dt;
        let filter = PairFilter {
            held: &self.held,
            ground: self.ground,
            dt,
        };
        self.physics.step_with_events(&filter, &());
        self.steps += 1;
        if self.steps.is_multiple_of(8) {
            self.release_separated();
        }
        Ok(dt)
    }

    /// Still-air drag on every awake body whose loading has ended and that touches nothing, as
    /// the world applies it without contacts (blast-core's `sim` docs):
    /// `−damping · ½ ρ C_D A(v̂) |v| v` on the area projected along the flight, solved
    /// implicitly over the step, as an impulse.
    fn air_drag(&mut self, scene: &str, world: &World, dt: f64) -> Result<(), BakeError> {
        let p = world.params();
        if p.damping <= 0.0 {
            return Ok(());
        }
        let k = p.damping * 0.5 * p.air_density * p.drag_coefficient;
        for (i, setup) in self.setups.iter().enumerate() {
            if setup.fixed || self.frozen[i] || !self.flying[i] {
                continue;
            }
            let body = &self.physics.bodies[self.handles[i]];
            if body.is_sleeping() {
                continue;
            }
            if !self.free[i] {
                let done = world
                    .loading_finished_at(setup.world_index)
                    .map_err(|e| BakeError::blast(scene, "simulation", e))?;
                if done.is_none() {
                    continue;
                }
                self.free[i] = true;
            }
            let v = from_rapier(body.linvel());
            let speed = v.length();
            if speed == 0.0 {
                continue;
            }
            let panels = world
                .panels(setup.world_index)
                .map_err(|e| BakeError::blast(scene, "simulation", e))?;
            let rotation = pose_of(body).rotation;
            let area = blast_core::body::projected_area(panels, rotation, v / speed);
            let mass = self.masses[i].0;
            let x = k * area * speed * dt / mass;
            let impulse = -mass * v * (x / (1.0 + x));
            self.physics.bodies[self.handles[i]].apply_impulse(to_rapier(impulse), false);
        }
        Ok(())
    }

    /// Whether any moving body touches the ground or another moving body (not a held pair) at
    /// the start. If none does, the blast loading can run in blast-core's own integrator and
    /// hand the bodies over when it ends ([`Self::take_over`]).
    pub(crate) fn touching_at_start(&mut self) -> bool {
        let filter = PairFilter {
            held: &self.held,
            ground: self.ground,
            dt: self.physics.integration_parameters.dt,
        };
        self.physics.detect_collisions(&filter, &());
        let moving: HashSet<ColliderHandle> = self
            .setups
            .iter()
            .zip(&self.handles)
            .filter(|(s, _)| !s.fixed)
            .flat_map(|(_, &h)| self.physics.bodies[h].colliders().to_vec())
            .collect();
        self.physics.narrow_phase.contact_pairs().any(|p| {
            let (a, b) = (p.collider1, p.collider2);
            let fixed_object = |c: ColliderHandle| {
                let groups = self.physics.colliders[c].collision_groups();
                groups.memberships == FIXED
            };
            (moving.contains(&a) || moving.contains(&b))
                && !fixed_object(a)
                && !fixed_object(b)
                && p.has_any_active_contact()
        })
    }

    /// Gives every moving rapier body the pose and velocities `world`'s body has, waking those
    /// that move.
    pub(crate) fn take_over(&mut self, scene: &str, world: &World) -> Result<(), BakeError> {
        for (setup, &h) in self.setups.iter().zip(&self.handles) {
            if setup.fixed {
                continue;
            }
            let source = world
                .body(setup.world_index)
                .map_err(|e| BakeError::blast(scene, "simulation", e))?;
            let pose = source.pose();
            let (v, w) = (source.linear_velocity(), source.angular_velocity());
            let body = &mut self.physics.bodies[h];
            let moving = v != DVec3::ZERO || w != DVec3::ZERO;
            let q = pose.rotation;
            body.set_translation(to_rapier(pose.position), moving);
            body.set_rotation(Rotation::from_xyzw(q.x, q.y, q.z, q.w), moving);
            body.set_linvel(to_rapier(v), moving);
            body.set_angvel(to_rapier(w), moving);
        }
        Ok(())
    }

    /// Once per sample, for each moving body that is not frozen: rolling resistance, which
    /// rapier lacks (angular damping [`ROLLING_DAMPING`] while it touches anything, none in
    /// flight), and settling. A body that touches something with its centre slower than
    /// [`SETTLE_SPEED`] for [`SETTLE_TIME`] in a row (checked every `dt` of sampling) is
    /// frozen: fixed from then on, others land on it, nothing moves it again. Spin is not asked
    /// about: small shards lying flat keep turning slowly on the spot in rapier.
    pub(crate) fn after_sample(&mut self, dt: f64) {
        for i in 0..self.setups.len() {
            if self.setups[i].fixed || self.frozen[i] {
                continue;
            }
            let h = self.handles[i];
            let touching = self.physics.bodies[h].colliders().iter().any(|&c| {
                self.physics
                    .narrow_phase
                    .contact_pairs_with(c)
                    .any(|p| p.has_any_active_contact())
            });
            let body = &mut self.physics.bodies[h];
            self.flying[i] = !touching;
            let damping = if touching {
                ROLLING_DAMPING
            } else {
                self.air_spin
            };
            if body.angular_damping() != damping {
                body.set_angular_damping(damping);
            }
            if body.is_sleeping() {
                self.settling[i] = 0.0;
                continue;
            }
            let slow = from_rapier(body.linvel()).length() < SETTLE_SPEED;
            if touching && slow {
                self.settling[i] += dt;
            } else {
                self.settling[i] = 0.0;
            }
            if self.settling[i] >= SETTLE_TIME - 1e-9 {
                body.set_linvel(Vector::ZERO, false);
                body.set_angvel(Vector::ZERO, false);
                body.set_body_type(RigidBodyType::Fixed, false);
                self.frozen[i] = true;
            }
        }
    }

    /// Bodies frozen once settled.
    pub(crate) fn frozen_count(&self) -> usize {
        self.frozen.iter().filter(|&&f| f).count()
    }

    /// Pose of baked body `i`.
    pub(crate) fn pose(&self, i: usize) -> Pose {
        pose_of(&self.physics.bodies[self.handles[i]])
    }

    /// Linear velocity of baked body `i` (its centre of mass), m/s.
    pub(crate) fn velocity(&self, i: usize) -> DVec3 {
        from_rapier(self.physics.bodies[self.handles[i]].linvel())
    }

    /// Kinetic plus gravitational potential energy of the moving bodies, J (potential from
    /// the ground's height, or y = 0 without one).
    pub(crate) fn energy(&self, ground: f64) -> f64 {
        let g = self.physics.gravity;
        let dt = self.physics.integration_parameters.dt;
        (0..self.setups.len())
            .filter(|&i| !self.setups[i].fixed)
            .map(|i| {
                let b = &self.physics.bodies[self.handles[i]];
                let (mass, com) = self.masses[i];
                if self.frozen[i] {
                    let y = pose_of(b).transform_point(com).y;
                    mass * (-g.y) * (y - ground)
                } else {
                    b.kinetic_energy() + b.gravitational_potential_energy(dt, g)
                        - mass * (-g.y) * ground
                }
            })
            .sum()
    }

    /// Whether every moving body is asleep or its centre of mass moves slower than
    /// [`REST_SPEED`].
    pub(crate) fn all_slow(&self) -> bool {
        self.setups.iter().enumerate().all(|(i, s)| {
            if s.fixed {
                return true;
            }
            let body = &self.physics.bodies[self.handles[i]];
            if self.frozen[i] || body.is_sleeping() {
                return true;
            }
            from_rapier(body.linvel()).length() < REST_SPEED
        })
    }
}
