//! [`ContactWorld`]: rapier's world of shards, objects and the ground, with the held pairs,
//! rolling resistance, freezing at rest and the blast-loading hand-over.

use std::collections::{BTreeMap, HashSet};

use blast_core::body::Pose;
use blast_core::loading::{BlastLoader, BodyHandle, BodyLoad};
use blast_core::mesh::MassProperties;
use blast_core::sim::World;
use fracture::PaneShard;
use glam::DVec3;
use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::prelude::*;

use crate::convert::{
    from_rapier, mass_properties_to_rapier, mass_properties_to_rapier_direct, pose_of,
    rotation_to_rapier, to_rapier,
};
use crate::error::{ContactError, PiecesError};
use crate::params::{Collisions, ContactParams, Ground, InertiaConversion};
use crate::shape::{Shape, pane_shard_pieces};

/// Collision groups: the ground, fixed objects, moving bodies, debris.
const GROUND: Group = Group::GROUP_1;
const FIXED: Group = Group::GROUP_2;
const MOVING: Group = Group::GROUP_3;
const DEBRIS: Group = Group::GROUP_4;

/// Shards lighter than this, kg (5 g: about 3 cm² of 6 mm glass), are best flown as debris
/// ([`BodySetup::debris`]): their blast loading, drag and fall are a shard's, but they collide
/// with the ground and the fixed bodies only, so thousands of them cost little more than their
/// own count (contacts between moving shards are most of a pile's cost).
pub const DEBRIS_MASS: f64 = 0.02;

/// Debris leaving the blast faster than this, m/s, is swept (rapier's CCD) from then on: at
/// 60 m/s a body covers 0.25 m in a step of 1/240 s, and a small shard at 140 m/s would
/// cross a 0.2 m wall in one (slower ones meet the wall's speculative contacts first,
/// [`DEBRIS_SOFT_CCD`]). The
/// sweeps cost: every debris body swept took the default window's bake from 4.1 s to 6.7 s.
pub const SWEPT_SPEED: f64 = 60.0;

/// How far ahead rapier's soft CCD looks for a debris body's contacts, m: its contacts are
/// predicted as far as it moves in a step, up to this (0.25 m: 60 m/s at steps of 1/240 s,
/// where [`SWEPT_SPEED`] takes over). Debris meets only the ground and the fixed bodies, so the
/// longer look costs few contacts; a 0.1 g sliver falling at 40 m/s dipped 26 mm into the
/// floor with the shards' [`crate::SOFT_CCD`].
pub const DEBRIS_SOFT_CCD: f64 = 0.25;

/// The ground collider's `user_data` (shards carry their body index + 1, everything else 0).
const GROUND_TAG: u128 = u128::MAX;

/// Where a body's blast loading comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BlastLink {
    /// None: the body is moved by contacts and gravity only.
    #[default]
    None,
    /// Body `index` of a blast-core [`World`] ([`ContactWorld::step_with_world`],
    /// [`ContactWorld::take_over`]).
    World(usize),
    /// A body of a [`BlastLoader`] ([`ContactWorld::step_with_loader`]).
    Loader(BodyHandle),
}

/// One body to add to a [`ContactWorld`].
#[derive(Clone, Debug)]
pub struct BodySetup {
    /// Its collider, in its frame.
    pub shape: Shape,
    /// Its frame's pose in the world.
    pub pose: Pose,
    /// Its mass properties in its frame; `None` for a fixed body (a wall, a frame).
    pub mass: Option<MassProperties>,
    /// The pane it is a shard of, if any (any number that tells one pane from another): the
    /// shards of a pane that start edge to edge are held apart (see the crate docs).
    pub pane: Option<u32>,
    /// Its blast loading.
    pub blast: BlastLink,
    /// Debris: a moving body that collides with the ground and the fixed bodies only, never
    /// with another moving body (small shards, see the crate docs). `false` for a fixed body.
    pub debris: bool,
}

impl BodySetup {
    /// A moving shard of pane number `pane`, `thickness` m thick, posed at `pose` (the
    /// shard frame's: for a rectangular pane centred on its pose,
    /// `pane_pose.transform_point(shard.position − (width/2, height/2, 0))` with the pane's
    /// rotation), with its exact mass properties and its compound collider
    /// ([`crate::pane_shard_pieces`]).
    ///
    /// # Errors
    /// As [`crate::shard_pieces`].
    pub fn shard(
        shard: &PaneShard,
        thickness: f64,
        pose: Pose,
        pane: u32,
        blast: BlastLink,
    ) -> Result<Self, PiecesError> {
        Ok(Self {
            shape: Shape::Pieces(pane_shard_pieces(shard, thickness)?),
            pose,
            mass: Some(shard.mass),
            pane: Some(pane),
            blast,
            debris: false,
        })
    }

    /// A shard flying as debris ([`BodySetup::debris`]): its exact mass properties, and its
    /// box (in the shard's frame, `thickness` m thick) as its collider: it meets the ground
    /// and the fixed bodies, never another moving body.
    pub fn debris(shard: &PaneShard, thickness: f64, pose: Pose, blast: BlastLink) -> Self {
        Self {
            shape: debris_box(shard, thickness),
            pose,
            mass: Some(shard.mass),
            pane: None,
            blast,
            debris: true,
        }
    }

    /// A fixed body.
    pub fn fixed(shape: Shape, pose: Pose) -> Self {
        Self {
            shape,
            pose,
            mass: None,
            pane: None,
            blast: BlastLink::None,
            debris: false,
        }
    }
}

/// The box of `shard`'s outline in its frame, `thickness` m thick: a debris collider.
pub fn debris_box(shard: &PaneShard, thickness: f64) -> Shape {
    let c = shard.position.truncate();
    let points: Vec<DVec3> = shard
        .fragment
        .polygon
        .iter()
        .flat_map(|&p| {
            [
                (p - c).extend(-0.5 * thickness),
                (p - c).extend(0.5 * thickness),
            ]
        })
        .collect();
    Shape::bounding_box(&points)
}

/// What the moving bodies of a [`ContactWorld`] are doing ([`ContactWorld::activity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Activity {
    /// Moving bodies awake (neither asleep nor frozen).
    pub awake: usize,
    /// Of those, the ones that touched nothing at the last [`ContactWorld::settle`].
    pub flying: usize,
    /// Bodies frozen once settled.
    pub frozen: usize,
}

/// One body of a [`World`] for [`ContactWorld::from_world`]: its pose, mass and whether it is
/// fixed come from the world.
#[derive(Clone, Debug)]
pub struct WorldBody {
    /// Its index in the world.
    pub index: usize,
    /// Its collider.
    pub shape: Shape,
    /// The pane it is a shard of (see [`BodySetup::pane`]).
    pub pane: Option<u32>,
    /// Debris (see [`BodySetup::debris`]).
    pub debris: bool,
}

/// What the contact world keeps of a body.
#[derive(Clone, Debug)]
struct Entry {
    handle: RigidBodyHandle,
    fixed: bool,
    pane: Option<u32>,
    blast: BlastLink,
    /// Mass, kg, and body-frame centre of mass (rapier gives a fixed body none).
    mass: f64,
    center_of_mass: DVec3,
    /// A debris body ([`BodySetup::debris`]).
    debris: bool,
    /// How long it has been settling (slow and touching something), s.
    settling: f64,
    /// Frozen in place once settled.
    frozen: bool,
    /// Its blast loading has ended: it flies against still air.
    free: bool,
    /// It touched nothing at the last [`ContactWorld::settle`] (spin damping of still air).
    flying: bool,
}

/// Which pairs rapier computes contacts for: not the same-pane shard pairs still held apart
/// (see the crate docs), and not a body with the ground while the body's box is clearly above
/// it. The half-space ground's box is infinite, so without the second test rapier would test
/// every convex piece of every shard against the ground at every step, wherever it is.
struct PairFilter<'a> {
    /// Held pairs, by body index.
    held: &'a HashSet<(u32, u32)>,
    /// The ground's height, m.
    ground: f64,
    /// The step, s.
    dt: f64,
    /// Contact prediction and skin, m.
    prediction: f64,
    skin: f64,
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
            let reach = self.prediction + 2.0 * self.skin + 2.0 * motion * self.dt + 0.01;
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

/// Rapier's world of shards, objects and the ground, set up and stepped as blast-fracture's
/// scenes do. See the crate docs for the model; bodies are numbered in the order they are
/// added, from 0.
pub struct ContactWorld {
    physics: PhysicsWorld,
    params: ContactParams,
    bodies: Vec<Entry>,
    /// Same-pane shard pairs held apart, by body index (smaller first).
    held: HashSet<(u32, u32)>,
    /// The first body whose same-pane pairs have not been looked at yet.
    unheld: usize,
    steps: u64,
    /// The ground's height (far below everything without one), m.
    ground: f64,
    /// Spin damping in still air, 1/s (a [`World`]'s `damping · angular_damping`).
    air_spin: f64,
    /// Loader handles to body indices.
    loader_bodies: BTreeMap<BodyHandle, usize>,
    /// Scratch: a loader's loads of a step.
    loads: Vec<(BodyHandle, BodyLoad)>,
}

impl core::fmt::Debug for ContactWorld {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ContactWorld")
            .field("bodies", &self.bodies.len())
            .field("held_pairs", &self.held.len())
            .field("frozen", &self.frozen_count())
            .finish_non_exhaustive()
    }
}

impl ContactWorld {
    /// An empty world with `gravity` (m/s², world axes) and, if given, the ground. Rapier's
    /// settings are the crate's (see the crate docs).
    ///
    /// # Errors
    /// [`ContactError::InvalidParameter`] for `params` or `ground` out of range.
    pub fn new(
        params: &ContactParams,
        gravity: DVec3,
        ground: Option<&Ground>,
    ) -> Result<Self, ContactError> {
        params.validate()?;
        if let Some(g) = ground {
            g.validate()?;
        }
        let mut physics = PhysicsWorld {
            gravity: to_rapier(gravity),
            ..PhysicsWorld::default()
        };
        // Shards are millimetres thick and centimetres across: rapier's tolerances (allowed
        // penetration, prediction distance, sleep speed) scaled to 10 cm, not 1 m.
        physics.integration_parameters.length_unit = params.length_unit;
        physics.integration_parameters.num_solver_iterations = params.substeps;
        // Speculative contacts ahead of every body, so that a landing shard meets the
        // floor's contact before it is in the floor.
        physics
            .integration_parameters
            .normalized_prediction_distance = params.prediction / params.length_unit;
        // Sweeps only for the debris that leave the blast faster than [`SWEPT_SPEED`]
        // ([`Self::take_over`]; rapier's CCD recomputes each convex piece's mass properties
        // per sweep, which took 40 % of the run on every shard, and on every debris box
        // doubled the window's bake; rapier's CCD pass costs even with no body swept, so it
        // is on only once one is): the ground is a half-space nothing tunnels through, and the
        // speculative contacts above catch the frame, the wall and the other shards.
        physics.integration_parameters.max_ccd_substeps = 0;
        // Rapier caps every body's speed at 400 length units a second: 40 m/s at a unit of
        // 0.1 m, slower than the shards of a charge close by. No cap.
        physics
            .integration_parameters
            .normalized_max_linear_velocity = f64::MAX;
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
                        MOVING | DEBRIS,
                        InteractionTestMode::And,
                    )),
            );
        }
        Ok(Self {
            physics,
            params: *params,
            bodies: Vec::new(),
            held: HashSet::new(),
            unheld: 0,
            steps: 0,
            ground: ground.map_or(f64::NEG_INFINITY, |g| g.height),
            air_spin: 0.0,
            loader_bodies: BTreeMap::new(),
            loads: Vec::new(),
        })
    }

    /// The contact world of the bodies of a blast-core `world`, in the order given: each at its
    /// pose in `world`, with the mass properties `world` has for it, fixed where `world`'s is,
    /// and loaded by `world` ([`BlastLink::World`]). Gravity and the still-air drag are
    /// `world`'s.
    ///
    /// # Errors
    /// [`ContactError::Blast`] for a body `world` does not have, [`ContactError::Collider`]
    /// for a shape that gives no collider, and as [`Self::new`].
    pub fn from_world(
        world: &World,
        params: &ContactParams,
        ground: Option<&Ground>,
        bodies: impl IntoIterator<Item = WorldBody>,
    ) -> Result<Self, ContactError> {
        let mut this = Self::new(params, world.params().gravity, ground)?;
        this.air_spin = world.params().damping * world.params().angular_damping;
        for b in bodies {
            let body = world.body(b.index)?;
            let m = body.mass_properties();
            let mass = (!world.is_fixed(b.index)?).then_some(m);
            this.add_body_with_mass_of(
                BodySetup {
                    shape: b.shape,
                    pose: body.pose(),
                    mass,
                    pane: b.pane,
                    blast: BlastLink::World(b.index),
                    debris: b.debris && mass.is_some(),
                },
                (m.mass, m.center_of_mass),
            )?;
        }
        this.hold_new_shards();
        Ok(this)
    }

    /// Adds a body; returns its index. A moving body starts asleep: the first impulse (the
    /// blast's) or an awake body touching it wakes it.
    ///
    /// # Errors
    /// [`ContactError::Collider`] when its shape gives no collider (nothing is added).
    pub fn add_body(&mut self, setup: BodySetup) -> Result<usize, ContactError> {
        let recorded = setup
            .mass
            .map_or((0.0, DVec3::ZERO), |m| (m.mass, m.center_of_mass));
        self.add_body_with_mass_of(setup, recorded)
    }

    /// [`Self::add_body`], with `recorded` the mass (kg) and body-frame centre of mass kept
    /// for the energy and the drag (a fixed body of a [`World`] has them too).
    fn add_body_with_mass_of(
        &mut self,
        setup: BodySetup,
        recorded: (f64, DVec3),
    ) -> Result<usize, ContactError> {
        let index = self.bodies.len();
        let (shape, shape_pose) = setup
            .shape
            .to_collider_shape(self.params.sliver_area)
            .map_err(|reason| ContactError::Collider {
                body: index,
                reason,
            })?;
        let fixed = setup.mass.is_none();
        let builder = if fixed {
            RigidBodyBuilder::fixed()
        } else {
            // Asleep until the blast first loads it (or something awake touches it).
            RigidBodyBuilder::dynamic()
                .sleeping(true)
                .soft_ccd_prediction(if setup.debris {
                    DEBRIS_SOFT_CCD.max(self.params.soft_ccd)
                } else {
                    self.params.soft_ccd
                })
        };
        let builder = builder
            .translation(to_rapier(setup.pose.position))
            .rotation(to_rapier(setup.pose.rotation.to_scaled_axis()));
        let mut collider = ColliderBuilder::new(shape)
            .position(shape_pose)
            .contact_skin(self.params.contact_skin)
            .friction(self.params.friction)
            .restitution(self.params.restitution);
        let (membership, moving_filter) = match (self.params.collisions, setup.debris) {
            (Collisions::All, false) => (MOVING, GROUND | FIXED | MOVING),
            (Collisions::All, true) => (DEBRIS, GROUND | FIXED),
            (Collisions::GroundOnly, debris) => (if debris { DEBRIS } else { MOVING }, GROUND),
        };
        match &setup.mass {
            None => {
                collider = collider.collision_groups(InteractionGroups::new(
                    FIXED,
                    MOVING | DEBRIS,
                    InteractionTestMode::And,
                ));
            }
            Some(m) => {
                let mut mass = match self.params.inertia {
                    InertiaConversion::Rescaled => mass_properties_to_rapier(m),
                    InertiaConversion::Direct => mass_properties_to_rapier_direct(m),
                };
                // A collider's mass properties are in its own frame: the body's centre of
                // mass seen from a collider posed off the body's origin (the rotation is
                // the identity, so the principal axes stay).
                mass.local_com -= shape_pose.translation;
                collider = collider
                    .mass_properties(mass)
                    .collision_groups(InteractionGroups::new(
                        membership,
                        moving_filter,
                        InteractionTestMode::And,
                    ));
                if setup.pane.is_some() {
                    collider = collider
                        .user_data(index as u128 + 1)
                        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS);
                }
            }
        }
        let handle = self.physics.insert(builder, collider).0;
        if let BlastLink::Loader(h) = setup.blast {
            self.loader_bodies.insert(h, index);
        }
        self.bodies.push(Entry {
            handle,
            fixed,
            pane: setup.pane,
            blast: setup.blast,
            mass: recorded.0,
            center_of_mass: recorded.1,
            debris: setup.debris,
            settling: 0.0,
            frozen: false,
            free: false,
            flying: true,
        });
        Ok(index)
    }

    /// The world bounding box of body `i`'s colliders.
    fn aabb(&self, i: usize) -> Option<Aabb> {
        let body = &self.physics.bodies[self.bodies[i].handle];
        let c = body.colliders().first()?;
        Some(self.physics.colliders[*c].compute_aabb())
    }

    /// Holds the same-pane shard pairs, one of them added since the last call, whose boxes
    /// come within the contact prediction distance and skin of each other (1 mm more): those
    /// rapier would give a contact. Called before every step.
    fn hold_new_shards(&mut self) {
        if self.unheld == self.bodies.len() {
            return;
        }
        let mut by_pane: Vec<(u32, usize)> = self
            .bodies
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.pane.map(|p| (p, i)))
            .collect();
        by_pane.sort_unstable();
        let margin = 0.5 * (self.params.prediction + self.params.contact_skin) + 1e-3;
        let boxes: Vec<_> = by_pane
            .iter()
            .map(|&(_, i)| self.aabb(i).map(|b| b.loosened(margin)))
            .collect();
        for a in 0..by_pane.len() {
            for b in a + 1..by_pane.len() {
                if by_pane[a].0 != by_pane[b].0 {
                    break;
                }
                let (i, j) = (by_pane[a].1, by_pane[b].1);
                if i.max(j) < self.unheld {
                    continue;
                }
                if let (Some(x), Some(y)) = (&boxes[a], &boxes[b])
                    && x.intersects(y)
                {
                    let (i, j) = (i as u32, j as u32);
                    self.held.insert((i.min(j), i.max(j)));
                }
            }
        }
        self.unheld = self.bodies.len();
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
        let mut still_held = vec![false; self.bodies.len()];
        for &(i, j) in &self.held {
            still_held[i as usize] = true;
            still_held[j as usize] = true;
        }
        for (i, entry) in self.bodies.iter().enumerate() {
            if still_held[i] || entry.pane.is_none() {
                continue;
            }
            for &c in self.physics.bodies[entry.handle].colliders() {
                let collider = &mut self.physics.colliders[c];
                if !collider.active_hooks().is_empty() {
                    collider.set_active_hooks(ActiveHooks::empty());
                }
            }
        }
    }

    /// One rapier step of `dt` s: no blast loading and no still-air drag (those need a
    /// [`World`]: [`Self::step_with_world`]).
    ///
    /// # Errors
    /// [`ContactError::InvalidParameter`] for a `dt` that is not finite and > 0.
    pub fn step(&mut self, dt: f64) -> Result<(), ContactError> {
        check_dt("dt", dt)?;
        self.rapier_step(dt);
        Ok(())
    }

    /// Rapier's step with the pair filter, then the held pairs' release every 8 steps.
    fn rapier_step(&mut self, dt: f64) {
        self.hold_new_shards();
        self.physics.integration_parameters.dt = dt;
        let filter = PairFilter {
            held: &self.held,
            ground: self.ground,
            dt,
            prediction: self.params.prediction,
            skin: self.params.contact_skin,
        };
        self.physics.step_with_events(&filter, &());
        self.steps += 1;
        if self.steps % 8 == 0 {
            self.release_separated();
        }
    }

    /// One rapier step of `dt` s with a blast-core [`World`] loading the bodies linked to it
    /// ([`BlastLink::World`]). While `world` is still loading (`loading` is then the blast's
    /// own step, s), the world first advances the blast over the same `dt` in steps of at most
    /// `loading`, at rapier's poses, and the impulses it gives each body over them go into its
    /// rapier body; the world's loading stops early once it has ended. Then the still-air drag
    /// of `world` on every free body, flying or sliding. Returns the time stepped.
    ///
    /// # Errors
    /// [`ContactError::Blast`] when `world` refuses a step or a linked body;
    /// [`ContactError::InvalidParameter`] for a `dt` or `loading` that is not finite and > 0.
    pub fn step_with_world(
        &mut self,
        world: &mut World,
        dt: f64,
        loading: Option<f64>,
    ) -> Result<f64, ContactError> {
        check_dt("dt", dt)?;
        let mut dt = dt;
        if let Some(fine) = loading {
            check_dt("loading", fine)?;
            for entry in &self.bodies {
                let BlastLink::World(index) = entry.blast else {
                    continue;
                };
                if entry.fixed {
                    continue;
                }
                let pose = pose_of(&self.physics.bodies[entry.handle]);
                world.body_mut(index)?.set_pose(pose);
            }
            let n = (dt / fine).ceil().max(1.0);
            let h = dt / n;
            let mut sums = vec![(DVec3::ZERO, DVec3::ZERO); self.bodies.len()];
            let mut taken = 0.0;
            for _ in 0..n as usize {
                let loads = world.step_loading(h)?;
                for (sum, entry) in sums.iter_mut().zip(&self.bodies) {
                    let BlastLink::World(index) = entry.blast else {
                        continue;
                    };
                    let load = loads.get(index).ok_or(ContactError::UnknownBody {
                        index,
                        len: loads.len(),
                    })?;
                    sum.0 += load.impulse;
                    sum.1 += load.angular_impulse;
                }
                taken += h;
                if world.all_loaded() {
                    break;
                }
            }
            dt = taken;
            self.apply_sums(&sums);
        }
        self.air_drag(world, dt)?;
        self.rapier_step(dt);
        Ok(dt)
    }

    /// The summed blast impulses into the moving rapier bodies, waking them.
    fn apply_sums(&mut self, sums: &[(DVec3, DVec3)]) {
        for (entry, &(impulse, angular)) in self.bodies.iter().zip(sums) {
            if entry.fixed || (impulse == DVec3::ZERO && angular == DVec3::ZERO) {
                continue;
            }
            let body = &mut self.physics.bodies[entry.handle];
            body.apply_impulse(to_rapier(impulse), true);
            body.apply_torque_impulse(to_rapier(angular), true);
        }
    }

    /// One rapier step of `dt` s with a [`BlastLoader`] loading the bodies linked to it
    /// ([`BlastLink::Loader`]): while it has not finished, the loader first advances over the
    /// same `dt` in steps of at most `loading` s at rapier's poses, stopping early once it has
    /// finished, and the impulses it gives each body go into its rapier body (a loader body
    /// that no body here is linked to is loaded at the identity pose, and its impulses go
    /// nowhere). Returns the time stepped.
    ///
    /// # Errors
    /// [`ContactError::Blast`] when the loader refuses a step;
    /// [`ContactError::InvalidParameter`] for a `dt` or `loading` that is not finite and > 0.
    pub fn step_with_loader(
        &mut self,
        loader: &mut BlastLoader,
        dt: f64,
        loading: f64,
    ) -> Result<f64, ContactError> {
        check_dt("dt", dt)?;
        check_dt("loading", loading)?;
        let mut dt = dt;
        if !loader.all_finished() {
            let n = (dt / loading).ceil().max(1.0);
            let h = dt / n;
            let mut sums = vec![(DVec3::ZERO, DVec3::ZERO); self.bodies.len()];
            let mut taken = 0.0;
            for _ in 0..n as usize {
                let (bodies, physics, map) = (&self.bodies, &self.physics, &self.loader_bodies);
                loader.step(
                    h,
                    |handle| {
                        map.get(&handle).map_or(Pose::IDENTITY, |&i| {
                            pose_of(&physics.bodies[bodies[i].handle])
                        })
                    },
                    &mut self.loads,
                )?;
                for (handle, load) in &self.loads {
                    if let Some(&i) = self.loader_bodies.get(handle) {
                        sums[i].0 += load.impulse;
                        sums[i].1 += load.angular_impulse;
                    }
                }
                taken += h;
                if loader.all_finished() {
                    break;
                }
            }
            dt = taken;
            self.apply_sums(&sums);
        }
        self.rapier_step(dt);
        Ok(dt)
    }

    /// Still-air drag on every awake body whose loading has ended, flying or sliding, as
    /// `world` applies it without contacts (blast-core's `sim` docs):
    /// `−damping · ½ ρ C_D A(v̂) |v| v` on the area projected along the motion, solved
    /// implicitly over the step, as an impulse. The air does not stop acting when a body
    /// touches the floor: a shard skidding at 40 m/s on its face meets its edge's drag, and a
    /// tumbling one its faces' (without it the default window's shards slid for 5.2 s and
    /// 40 m, with it 3.9 s and 29 m).
    fn air_drag(&mut self, world: &World, dt: f64) -> Result<(), ContactError> {
        let p = world.params();
        if p.damping <= 0.0 {
            return Ok(());
        }
        let k = p.damping * 0.5 * p.air_density * p.drag_coefficient;
        for entry in &mut self.bodies {
            let BlastLink::World(index) = entry.blast else {
                continue;
            };
            if entry.fixed || entry.frozen {
                continue;
            }
            let body = &self.physics.bodies[entry.handle];
            if body.is_sleeping() {
                continue;
            }
            if !entry.free {
                if world.loading_finished_at(index)?.is_none() {
                    continue;
                }
                entry.free = true;
            }
            let v = from_rapier(body.linvel());
            let speed = v.length();
            if speed == 0.0 {
                continue;
            }
            let panels = world.panels(index)?;
            let rotation = pose_of(body).rotation;
            let area = blast_core::body::projected_area(panels, rotation, v / speed);
            let mass = entry.mass;
            let x = k * area * speed * dt / mass;
            let impulse = -mass * v * (x / (1.0 + x));
            self.physics.bodies[entry.handle].apply_impulse(to_rapier(impulse), false);
        }
        Ok(())
    }

    /// Whether any moving body touches the ground or another moving body (not a held pair)
    /// now. If none does, a blast-core [`World`] can run the blast loading in its own
    /// integrator and hand the bodies over when it ends ([`Self::take_over`]): the shards leave
    /// the blast with their ballistic velocities, bit for bit.
    pub fn touching_at_start(&mut self) -> bool {
        self.hold_new_shards();
        let filter = PairFilter {
            held: &self.held,
            ground: self.ground,
            dt: self.physics.integration_parameters.dt,
            prediction: self.params.prediction,
            skin: self.params.contact_skin,
        };
        self.physics.detect_collisions(&filter, &());
        let moving: HashSet<ColliderHandle> = self
            .bodies
            .iter()
            .filter(|e| !e.fixed)
            .flat_map(|e| self.physics.bodies[e.handle].colliders().to_vec())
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

    /// Gives every moving body linked to `world` ([`BlastLink::World`]) the pose and
    /// velocities `world`'s body has, waking those that move.
    ///
    /// # Errors
    /// [`ContactError::Blast`] for a linked body `world` does not have.
    pub fn take_over(&mut self, world: &World) -> Result<(), ContactError> {
        let mut swept = false;
        for entry in &self.bodies {
            let BlastLink::World(index) = entry.blast else {
                continue;
            };
            if entry.fixed {
                continue;
            }
            let source = world.body(index)?;
            let pose = source.pose();
            let (v, w) = (source.linear_velocity(), source.angular_velocity());
            let body = &mut self.physics.bodies[entry.handle];
            let moving = v != DVec3::ZERO || w != DVec3::ZERO;
            if entry.debris && v.length() > SWEPT_SPEED {
                body.enable_ccd(true);
                swept = true;
            }
            body.set_translation(to_rapier(pose.position), moving);
            body.set_rotation(rotation_to_rapier(pose.rotation), moving);
            body.set_linvel(to_rapier(v), moving);
            body.set_angvel(to_rapier(w), moving);
        }
        if swept {
            self.physics.integration_parameters.max_ccd_substeps = 1;
        }
        Ok(())
    }

    /// Rolling resistance and freezing, once every `dt` s (once per animation frame, say) for
    /// each moving body that is not frozen: angular damping
    /// [`ContactParams::rolling_damping`] while it touches anything (the still air's spin
    /// damping otherwise), and a body that touches something with its centre slower than
    /// [`ContactParams::settle_speed`] for [`ContactParams::settle_time`] in a row is frozen:
    /// fixed from then on, others land on it, nothing moves it again. Spin is not asked about:
    /// small shards lying flat keep turning slowly on the spot in rapier.
    pub fn settle(&mut self, dt: f64) {
        let (settle_speed, settle_time) = (self.params.settle_speed, self.params.settle_time);
        for entry in &mut self.bodies {
            if entry.fixed || entry.frozen {
                continue;
            }
            let h = entry.handle;
            let touching = self.physics.bodies[h].colliders().iter().any(|&c| {
                self.physics
                    .narrow_phase
                    .contact_pairs_with(c)
                    .any(|p| p.has_any_active_contact())
            });
            let body = &mut self.physics.bodies[h];
            entry.flying = !touching;
            let damping = if touching {
                self.params.rolling_damping
            } else {
                self.air_spin
            };
            if body.angular_damping() != damping {
                body.set_angular_damping(damping);
            }
            if body.is_sleeping() {
                entry.settling = 0.0;
                continue;
            }
            let slow = from_rapier(body.linvel()).length() < settle_speed;
            if touching && slow {
                entry.settling += dt;
            } else {
                entry.settling = 0.0;
            }
            if entry.settling >= settle_time - 1e-9 {
                body.set_linvel(Vector::ZERO, false);
                body.set_angvel(Vector::ZERO, false);
                body.set_body_type(RigidBodyType::Fixed, false);
                entry.frozen = true;
            }
        }
    }

    /// Wakes every moving body that is not frozen (they start asleep, waiting for the blast's
    /// first impulse): for bodies that should fall from the start.
    pub fn wake_all(&mut self) {
        for entry in &self.bodies {
            if !entry.fixed && !entry.frozen {
                self.physics.bodies[entry.handle].wake_up(true);
            }
        }
    }

    /// How many bodies there are.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether there is no body.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// What the moving bodies are doing, as of the last [`Self::settle`]: how many are awake,
    /// how many of those touch nothing, how many are frozen.
    pub fn activity(&self) -> Activity {
        let mut a = Activity::default();
        for e in self.bodies.iter().filter(|e| !e.fixed) {
            if e.frozen {
                a.frozen += 1;
            } else if !self.physics.bodies[e.handle].is_sleeping() {
                a.awake += 1;
                if e.flying {
                    a.flying += 1;
                }
            }
        }
        a
    }

    /// How many bodies have been frozen once settled.
    pub fn frozen_count(&self) -> usize {
        self.bodies.iter().filter(|e| e.frozen).count()
    }

    /// Whether body `i` has been frozen once settled (false for a body that does not exist).
    pub fn is_frozen(&self, i: usize) -> bool {
        self.bodies.get(i).is_some_and(|e| e.frozen)
    }

    /// How many same-pane pairs are still held apart (counted once the first step, or
    /// [`Self::hold_touching_shards`], has looked at the shards added).
    pub fn held_pairs(&self) -> usize {
        self.held.len()
    }

    /// Holds the same-pane shard pairs that start within contact distance of each other (see
    /// the crate docs). Every step does this first for the shards added since; call it to
    /// count the held pairs before the first step.
    pub fn hold_touching_shards(&mut self) {
        self.hold_new_shards();
    }

    /// The rapier body of body `i`.
    ///
    /// # Panics
    /// If there is no body `i`.
    pub fn handle(&self, i: usize) -> RigidBodyHandle {
        self.bodies[i].handle
    }

    /// Pose of body `i`'s frame.
    ///
    /// # Panics
    /// If there is no body `i`.
    pub fn pose(&self, i: usize) -> Pose {
        pose_of(&self.physics.bodies[self.bodies[i].handle])
    }

    /// Linear velocity of body `i` (its centre of mass), m/s.
    ///
    /// # Panics
    /// If there is no body `i`.
    pub fn velocity(&self, i: usize) -> DVec3 {
        from_rapier(self.physics.bodies[self.bodies[i].handle].linvel())
    }

    /// Kinetic plus gravitational potential energy of the moving bodies, J (potential from
    /// `ground` m).
    pub fn energy(&self, ground: f64) -> f64 {
        let g = self.physics.gravity;
        let dt = self.physics.integration_parameters.dt;
        self.bodies
            .iter()
            .filter(|e| !e.fixed)
            .map(|e| {
                let b = &self.physics.bodies[e.handle];
                if e.frozen {
                    let y = pose_of(b).transform_point(e.center_of_mass).y;
                    e.mass * (-g.y) * (y - ground)
                } else {
                    b.kinetic_energy() + b.gravitational_potential_energy(dt, g)
                        - e.mass * (-g.y) * ground
                }
            })
            .sum()
    }

    /// Whether every moving body is frozen, asleep or its centre of mass moves slower than
    /// [`ContactParams::rest_speed`].
    pub fn all_slow(&self) -> bool {
        self.bodies.iter().all(|e| {
            if e.fixed {
                return true;
            }
            let body = &self.physics.bodies[e.handle];
            if e.frozen || body.is_sleeping() {
                return true;
            }
            from_rapier(body.linvel()).length() < self.params.rest_speed
        })
    }

    /// Runs rapier's contact generation and solver on a pool of `threads` threads (the
    /// `parallel` feature). Rapier's `enhanced-determinism` makes the result bit-identical for
    /// any count, 1 included.
    ///
    /// # Errors
    /// [`ContactError::InvalidParameter`] for 0 threads or more than 1,024, or when the
    /// operating system refuses the threads.
    #[cfg(feature = "parallel")]
    pub fn set_threads(&mut self, threads: usize) -> Result<(), ContactError> {
        if !(1..=1024).contains(&threads) {
            return Err(ContactError::InvalidParameter {
                name: "threads",
                value: threads as f64,
                expected: "an integer in [1, 1024]",
            });
        }
        self.physics
            .configure_thread_pool(threads)
            .map_err(|_| ContactError::InvalidParameter {
                name: "threads",
                value: threads as f64,
                expected: "a count the operating system can start",
            })
    }

    /// The settings.
    pub fn params(&self) -> &ContactParams {
        &self.params
    }

    /// Rapier's world, to read.
    pub fn physics(&self) -> &PhysicsWorld {
        &self.physics
    }

    /// Rapier's world, to add bodies, colliders or joints of one's own (a body added here is
    /// not one of this world's numbered bodies: it is neither frozen nor loaded).
    pub fn physics_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.physics
    }
}

/// `dt` finite and > 0.
fn check_dt(name: &'static str, dt: f64) -> Result<(), ContactError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(ContactError::InvalidParameter {
            name,
            value: dt,
            expected: "finite and > 0",
        })
    }
}
