//! Crack growth (paper §3.3 and §3.4): the crack tree, its forks, wiggles and collisions.
//!
//! # Rounds
//!
//! Round 0 places, for every origin, a micro-crack of length a_c centred on the origin: two
//! edges leaving the origin in opposite directions, each grown by a_c / 2. Every later round
//!
//! 1. lets each propagating edge that has already grown for a round *wiggle* with the wiggle
//!    probability: it stops, and a new edge continues from its tip, turned uniformly by up to
//!    half the maximum wiggle (§3.4);
//! 2. grows every propagating edge by a_c;
//! 3. forks one edge per tree: the front of the tree's FIFO bifurcation queue (skipping edges
//!    that stopped) or, with [`ForkChoice::Random`], a uniformly chosen propagating edge. The
//!    fork's branch angle is the base angle plus a uniform perturbation of up to half the
//!    angle variation; the children turn by ± half of it and join the queue in random order.
//!
//! Growth ends when no edge propagates, or at a safety cap.
//!
//! # Steered growth
//!
//! [`Fracturer::grow_steered`](crate::Fracturer::grow_steered) adds a stress field and
//! [`SteerParams`](crate::SteerParams). At the start of every round, before its wiggle, each
//! tip that has grown for a round looks up the field at its tip, once:
//!
//! - it **arrests** (stops, dangling, drawing nothing) when Y σ1 √(π ℓ) < K_a, ℓ its distance
//!   from its tree's origin;
//! - it **turns** towards the direction across σ1, turned by its own offset (± half the branch
//!   angle of the fork it came from, so two children part instead of running on side by
//!   side), by the steering fraction;
//! - with the **local fork spacing** its speed becomes the local crack length over a_c,
//!   (σ_ref / σ1)² within [1/16, 16]. A round is still a_c of growth time for every tip, so
//!   the paper's round structure (one fork per tree per round, the FIFO queue) is unchanged,
//!   and the distance a branch runs between forks is the local crack length times its wait:
//!   the pattern is locally scaled, fine where σ1 is high, coarse where it is low.
//!
//! A turn, or a speed more than 10 % off the edge's, starts a new straight edge at the tip (as
//! a wiggle does); each edge keeps one speed, and a fork's children take the speed at the fork.
//!
//! # Time and collisions
//!
//! Growth runs in continuous time: every propagating tip advances at a constant speed along its
//! edge, one metre of crack per metre of *growth time* τ (in steered growth with the local fork
//! spacing, its edge's own speed). Round 0 is τ ∈ [0, a_c/2] and round r ≥ 1 is
//! τ ∈ (a_c/2 + (r − 1)·a_c, a_c/2 + r·a_c], so the fronts are exactly synchronous whatever
//! a_c and the grid are, and no sub-step can skip a collision: the grid only has to find the
//! pairs of edges that may meet, and the exact segment geometry says where and when.
//!
//! Each propagating edge is marked in the occupancy grid ([`grid`](crate::grid)) ahead of its
//! tip: at the start of every round, an edge whose marked part ends before its tip's position
//! at the end of the round marks the next stretch of its ray (up to that position plus
//! max(44 cells, 26 · a_c), but with the FIFO fork choice no
//! further than where the edge must have forked: every round's fork takes at least one entry
//! from the queue, so a branch forks by the end of the round that takes the entries queued
//! before it; at 2048² this halves the crack marked beyond the forks' points). Marking a
//! stretch reports the other
//! edges already in its cells; for each, the exact meeting point of the two edges' rays gives
//! the times at which the two tips reach it, and the tip that gets there later is scheduled to
//! run into the other then (if the point lies within both marked parts; otherwise the later of
//! the two to mark it finds it). Scheduled collisions run in time order (ties: the lower victim
//! id first); one counts only if its victim still propagates and the other edge really reached
//! the crossing (it may have ended before: the cells it marked beyond its end are ignored).
//!
//! The grid only says which pairs of edges to test. Whatever the stretch length and the grid
//! resolution, every pair of edges that meet shares a marked cell before the later one
//! arrives, and the meeting point is computed from the two rays alone (their starts,
//! directions, births and final lengths as known then, the lower id first), never from the
//! stretches or cells that revealed it. So a pattern is the same to the bit on any grid and
//! with any stretch (tests check both); only the work differs.
//!
//! Only the colliding edge terminates, exactly on the hit edge: the hit point is snapped onto
//! the hit segment and becomes one shared vertex of both, a split point of the hit edge. Two
//! tips running head on along one line are the exception: they reach their meeting point at
//! the same time and both stop there, on one vertex; if one of them stops short of it first
//! (a fork, a wiggle, another collision), the other runs into its end instead. The
//! outline's sides are edges of the same grid, there from the start, so an edge reaching the
//! outline ends exactly on it. Forks happen at the ends of rounds and wiggles at their starts,
//! after every collision up to then. A child is never tested against its parent or its sibling
//! (straight rays from a common point do not meet again), and a touch at an edge's own start
//! vertex is where it was born, not a collision.
//!
//! # Random draws
//!
//! The order of draws is part of a pattern's definition (same seed, same pattern): per tree
//! at set-up, the direction (only when [`FractureParams::direction_deg`] is `None`) then one
//! coin for the queue order; per round, for each propagating edge in creation order one unit
//! draw for the wiggle decision and, if it wiggles, one for its angle (only when the wiggle
//! probability is > 0); then per tree one index draw (random fork choice only), one draw for
//! the angle variation (only when it is > 0) and one coin for the children's queue order.
//!
//! [`ForkChoice::Random`]: crate::ForkChoice::Random
//!
//! # Layout
//!
//! The growth's state and main loop are in this module's root, the grid marking and the
//! collisions in `growth/events.rs`, the micro-cracks, wiggles and forks in
//! `growth/forks.rs`. The result is a [`CrackPattern`].

use alloc::collections::BinaryHeap;
use alloc::vec::Vec;

use glam::DVec2;

use crate::grid::{Grid, GridMemory};
use crate::outline::Outline;
use crate::params::{FractureError, FractureParams, MIN_BRANCH_ANGLE_DEG};
use crate::pattern::{Crack, CrackEnd, CrackPattern, Edge, GrowthStats, NONE, Split};
use crate::rng::PatternRng;
use crate::stress::{Principal, StressField};

mod events;
mod forks;
#[cfg(test)]
mod tests;

use forks::{Branch, ForkAngles, Trees};

/// Steered growth: the stress field the tips turn in, and how strongly
/// ([`Fracturer::grow_steered`](crate::Fracturer::grow_steered)).
#[derive(Clone, Copy)]
pub(crate) struct Steer<'a> {
    /// The pane's stress field.
    pub(crate) field: &'a dyn StressField,
    /// How far each extension turns towards the direction across σ1, in `[0, 1]`.
    pub(crate) steering: f64,
    /// The σ1 at which the pattern's crack length is the fork spacing, Pa, or `None` for the
    /// uniform spacing.
    pub(crate) reference_stress: Option<f64>,
    /// K_a / Y, Pa·√m: a tip stops where σ1² π ℓ < (K_a / Y)² (0: never).
    pub(crate) arrest_toughness: f64,
}

impl Steer<'_> {
    /// The speed of a tip where the stress is `p`: the local crack length over the pattern's,
    /// (σ_ref / σ1)² within [1 / [`MAX_LOCAL_SPACING`], [`MAX_LOCAL_SPACING`]] (the largest
    /// where σ1 is not a tension); 1 with the uniform spacing.
    #[inline]
    pub(crate) fn speed(&self, p: Principal) -> f64 {
        let Some(reference) = self.reference_stress else {
            return 1.0;
        };
        if p.sigma1 > 0.0 {
            let r = reference / p.sigma1;
            (r * r).clamp(1.0 / MAX_LOCAL_SPACING, MAX_LOCAL_SPACING)
        } else {
            MAX_LOCAL_SPACING
        }
    }
}

/// The local crack length is at most this many times the pattern's (and at least its
/// inverse): where σ1 falls to a quarter of the reference stress.
pub(crate) const MAX_LOCAL_SPACING: f64 = 16.0;
/// A tip with the local fork spacing starts a new straight edge, at a round's start, when
/// its local crack length differs from its edge's by more than this fraction.
pub(crate) const SPEED_STEP: f64 = 0.1;

/// A tip turns only where the stress is this anisotropic, `(σ1 − σ2) / (|σ1| + |σ2|)`: where
/// σ1 ≈ σ2 its direction is undefined (the centre of a uniformly loaded square pane).
pub(crate) const STEER_MIN_ANISOTROPY: f64 = 0.02;
/// A steered tip starts a new straight edge only when its direction changes by more than this,
/// radians (0.5°): a field that barely turns makes no edges of its own.
pub(crate) const STEER_MIN_TURN: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// An edge marks the grid at least this many cells ahead of its tip at a time.
pub(crate) const AHEAD_CELLS: f64 = 44.0;
/// An edge marks the grid at least this many rounds of growth ahead of its tip at a time.
pub(crate) const AHEAD_ROUNDS: f64 = 26.0;

/// Points closer than this times the outline's longer side are one vertex (10⁻⁷ of a cell of
/// the default 2048-cell grid, whatever the grid): the same on every grid, so that the grid
/// changes no bit of a pattern.
const SNAP: f64 = 1e-7 / 2048.0;

/// What the other edges need to know of an edge during growth (indexed by edge id, outline
/// sides included): its ray, its schedule and how far it got.
#[derive(Debug, Clone, Copy)]
struct Ray {
    a: DVec2,
    dir: DVec2,
    /// The growth time at which the tip is at `a` (−∞ for outline sides): the tip reaches
    /// length s at time `birth + s / speed`.
    birth: f64,
    /// Metres of crack per metre of growth time: 1 but with the local fork spacing of
    /// steered growth, where it is the local crack length over a_c.
    speed: f64,
    /// Length marked in the grid.
    marked: f64,
    /// Final length; +∞ while the edge propagates.
    end_len: f64,
    /// Whether the tip still propagates: set when the edge starts, cleared once, by
    /// [`Run::close`], when it ends. The state is this flag, never `end_len` (a final length
    /// is finite for any valid outline, but the flag does not rest on that).
    propagating: bool,
    parent: u32,
    sibling: u32,
}

/// A scheduled collision: at growth time `t`, edge `victim` runs into edge `other`, at
/// distances `s_victim` and `s_other` along them.
#[derive(Debug, Clone, Copy)]
struct Event {
    t: f64,
    victim: u32,
    other: u32,
    s_other: f64,
    s_victim: f64,
}

impl PartialEq for Event {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == core::cmp::Ordering::Equal
    }
}
impl Eq for Event {}
impl PartialOrd for Event {
    fn partial_cmp(&self, o: &Self) -> Option<core::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Event {
    /// Reversed (the earliest first out of `BinaryHeap`, a max-heap): by time, then victim,
    /// then other edge, so equal times run in a fixed order.
    fn cmp(&self, o: &Self) -> core::cmp::Ordering {
        o.t.total_cmp(&self.t)
            .then(o.victim.cmp(&self.victim))
            .then(o.other.cmp(&self.other))
            .then(o.s_other.total_cmp(&self.s_other))
    }
}

struct Run<'a> {
    grid: &'a mut Grid,
    edges: Vec<Edge>,
    rays: Vec<Ray>,
    /// Branch index of each crack edge ([`NONE`] for outline sides).
    branch_of: Vec<u32>,
    events: BinaryHeap<Event>,
    /// Propagating edges by the round at whose start their marked part runs out: a ring of
    /// buckets, bucket `r % due.len()` for round r (an edge due further ahead than the ring
    /// reaches waits in the last bucket and is checked again then).
    due: Vec<Vec<u32>>,
    /// Scratch for the bucket being run.
    due_now: Vec<u32>,
    /// Propagating edges: raised by [`push_edge`](Self::push_edge), lowered only by
    /// [`close`](Self::close), once per edge; growth ends when it is 0.
    live: usize,
    /// Edges met while marking a stretch.
    found: Vec<u32>,
    vertices: Vec<DVec2>,
    vertex_rounds: Vec<u32>,
    splits: Vec<Split>,
    snap: f64,
    round: u32,
    collisions: usize,
    /// Length marked ahead of the tip's position at the end of the round, metres.
    ahead: f64,
    /// Arrival times closer than this (metres of growth time, 1e-9 · a_c) are a tie.
    tie: f64,
    a_c: f64,
    /// The outline's bounding box, widened by a millionth of its size: a propagating tip
    /// outside it has escaped the outline.
    inside: (DVec2, DVec2),
    /// Tips stopped for having escaped the outline (none unless a collision was missed).
    escaped: usize,
    /// Entries taken from each tree's FIFO queue so far.
    popped: Vec<u64>,
    /// (victim, other) of the scheduled collisions of two edges running head on along one
    /// line (computed while both propagated, their tips meet there at the same time).
    head_on: Vec<(u32, u32)>,
    /// Tips stopped below the arrest toughness.
    arrested: usize,
    /// Test only: leave the outline's sides out of the grid, so that tips escape.
    #[cfg(test)]
    unmarked_outline: bool,
}

/// The growth time at the end of round `r`.
#[inline]
fn round_end(r: u32, a_c: f64) -> f64 {
    a_c * (f64::from(r) + 0.5)
}

/// A crack edge to start: where, which way, and its place in the trees.
#[derive(Debug, Clone, Copy)]
struct NewEdge {
    /// Its start (the tip of its parent, or its tree's origin), metres.
    a: DVec2,
    /// Its unit direction.
    dir: DVec2,
    /// Its start vertex.
    start_v: u32,
    /// The edge it continues, or [`NONE`].
    parent: u32,
    /// The other child of the same fork, or [`NONE`].
    sibling: u32,
    /// Its crack tree.
    tree: u32,
    /// The growth time at which its tip is at `a`.
    birth: f64,
    /// Its tip's speed ([`Ray::speed`]).
    speed: f64,
    /// Its branch (propagating tip).
    branch: u32,
}

impl Run<'_> {
    fn vertex(&mut self, p: DVec2) -> u32 {
        self.vertices.push(p);
        self.vertex_rounds.push(self.round);
        (self.vertices.len() - 1) as u32
    }

    /// The outline side `i` (from `a` to `b`) as an edge that is always there, marked at once.
    fn push_side(&mut self, i: usize, a: DVec2, b: DVec2, n_out: usize) {
        let len = (b - a).length();
        let dir = (b - a) / len;
        self.vertices.push(a);
        self.vertex_rounds.push(0);
        self.edges.push(Edge {
            a,
            b,
            dir,
            len,
            start_v: i as u32,
            end_v: ((i + 1) % n_out) as u32,
            parent: NONE,
            tree: NONE,
            born: 0,
            ended_round: 0,
            ended: None,
        });
        self.rays.push(Ray {
            a,
            dir,
            birth: f64::NEG_INFINITY,
            speed: 1.0,
            marked: len,
            end_len: len,
            propagating: false,
            parent: NONE,
            sibling: NONE,
        });
        self.branch_of.push(NONE);
        #[cfg(test)]
        if self.unmarked_outline {
            return;
        }
        self.found.clear();
        self.grid.mark_segment(a, b, i as u32, &mut self.found);
    }

    /// Starts the crack edge `new`, its tip at its start at growth time `new.birth`; returns
    /// its id. It marks the grid at the next [`extend_due`](Self::extend_due).
    fn push_edge(&mut self, new: NewEdge) -> u32 {
        let NewEdge {
            a,
            dir,
            start_v,
            parent,
            sibling,
            tree,
            birth,
            speed,
            branch,
        } = new;
        let id = self.edges.len() as u32;
        self.edges.push(Edge {
            a,
            b: a,
            dir,
            len: 0.0,
            start_v,
            end_v: NONE,
            parent,
            tree,
            born: self.round,
            ended_round: 0,
            ended: None,
        });
        self.rays.push(Ray {
            a,
            dir,
            birth,
            speed,
            marked: 0.0,
            end_len: f64::INFINITY,
            propagating: true,
            parent,
            sibling,
        });
        self.branch_of.push(branch);
        self.live += 1;
        // Marked before the next collisions run: edges born at the end of round r (forks)
        // or at the start of round r + 1 (wiggles) by the start of round r + 1.
        let next = self
            .round
            .saturating_add(u32::from(birth >= round_end(self.round, self.a_c)));
        self.schedule(next, id);
        id
    }
}

/// The growth's buffers, kept between patterns by [`Fracturer`](crate::Fracturer) (cleared,
/// not freed): the grid's tiles, the trees and the collision machinery.
#[derive(Debug, Default)]
pub(crate) struct GrowthScratch {
    grid: Grid,
    trees: Trees,
    events: BinaryHeap<Event>,
    due: Vec<Vec<u32>>,
    due_now: Vec<u32>,
    found: Vec<u32>,
    /// Sizes of the last pattern's edge, vertex and split lists, to allocate the next
    /// pattern's at once instead of growing them.
    sizes: (usize, usize, usize),
    popped: Vec<u64>,
    /// Test only: leave the outline's sides out of the grid, so that tips escape.
    #[cfg(test)]
    pub(crate) unmarked_outline: bool,
}

impl GrowthScratch {
    /// The grid memory of the last pattern grown.
    pub(crate) fn grid_memory(&self) -> GridMemory {
        self.grid.memory()
    }

    /// Grows the crack pattern of `params` in `outline`, marking `scale` times the usual
    /// stretch ahead of each tip (1 but in the test that the pattern does not depend on it).
    pub(crate) fn grow(
        &mut self,
        outline: &Outline,
        params: &FractureParams,
        scale: f64,
        steer: Option<Steer<'_>>,
    ) -> Result<CrackPattern, FractureError> {
        let origins = params.validate(outline)?;
        let (lo, hi) = outline.bounds();
        let size = hi - lo;
        let cell = self.grid.reset(lo, hi, params.grid_resolution);
        let (n_edges, n_vertices, n_splits) = self.sizes;
        let a_c = params.crack_length;
        let mut run = Run {
            grid: &mut self.grid,
            edges: Vec::with_capacity(n_edges),
            rays: Vec::with_capacity(n_edges),
            branch_of: Vec::with_capacity(n_edges),
            events: core::mem::take(&mut self.events),
            due: core::mem::take(&mut self.due),
            due_now: core::mem::take(&mut self.due_now),
            live: 0,
            found: core::mem::take(&mut self.found),
            vertices: Vec::with_capacity(n_vertices),
            vertex_rounds: Vec::with_capacity(n_vertices),
            splits: Vec::with_capacity(n_splits),
            snap: SNAP * size.x.max(size.y),
            round: 0,
            collisions: 0,
            ahead: scale * (AHEAD_CELLS * cell).max(AHEAD_ROUNDS * a_c),
            tie: 1e-9 * a_c,
            a_c,
            inside: (lo - size * 1e-6, hi + size * 1e-6),
            escaped: 0,
            popped: core::mem::take(&mut self.popped),
            head_on: Vec::new(),
            arrested: 0,
            #[cfg(test)]
            unmarked_outline: self.unmarked_outline,
        };
        run.events.clear();
        // Enough buckets for the rounds one stretch lasts, and a few more.
        let ring = ((run.ahead / a_c) as usize).clamp(4, 1 << 12) + 4;
        run.due.truncate(ring);
        run.due.iter_mut().for_each(Vec::clear);
        run.due.resize_with(ring, Vec::new);
        // The outline's sides: edges 0..n, vertices 0..n.
        let pts = outline.points();
        let n_out = pts.len();
        for (i, &p) in pts.iter().enumerate() {
            run.push_side(i, p, pts[(i + 1) % n_out], n_out);
        }

        let mut rng = PatternRng::new(params.seed);
        let trees = &mut self.trees;
        // Round 0 (growth time 0 to a_c / 2): the micro-cracks' halves grow to a_c / 2.
        trees.plant(&mut run, &mut rng, &origins, params, outline, steer);
        let end0 = round_end(0, a_c);
        run.extend_due(0, end0, &mut trees.branches);
        run.run_until(end0, &mut trees.branches);

        let turns = ForkAngles {
            half_wiggle: 0.5 * params.wiggle_angle_deg.to_radians(),
            half_variation: 0.5 * params.angle_variation_deg.to_radians(),
            base: params.branch_angle_deg.to_radians(),
            lo: MIN_BRANCH_ANGLE_DEG.to_radians(),
            hi: (180.0 - MIN_BRANCH_ANGLE_DEG).to_radians(),
        };
        let mut forks = 0usize;
        let mut capped = false;
        loop {
            if run.live == 0 {
                break;
            }
            trees.drop_dead(run.live);
            if run.round >= params.max_rounds || run.edges.len() - n_out + 2 > params.max_edges {
                capped = true;
                break;
            }
            run.round += 1;
            let start = round_end(run.round - 1, a_c);
            let end = round_end(run.round, a_c);
            // 1. Wiggles and steering, at the start of the round.
            if params.wiggle_probability > 0.0 || steer.is_some() {
                trees.wiggle(&mut run, &mut rng, params, &turns, start, n_out, steer);
            }
            // 2. Growth by a_c: every edge marked up to where it gets this round, then every
            // collision up to the end of the round.
            run.extend_due(run.round, end, &mut trees.branches);
            run.run_until(end, &mut trees.branches);
            // 3. One fork per tree, at the end of the round.
            forks += trees.fork(&mut run, &mut rng, params, &turns, end, n_out, steer);
        }
        // Tips still propagating at a cap end where they are; they dangle.
        let now = round_end(run.round, a_c);
        trees.cap(&mut run, now);
        let cracks = run.edges[n_out..]
            .iter()
            .map(|e| Crack {
                start: e.a,
                end: e.b,
                tree: e.tree,
                parent: (e.parent != NONE).then(|| e.parent - n_out as u32),
                born_round: e.born,
                end_round: e.ended_round,
                ended: match e.ended {
                    Some(CrackEnd::HitCrack(c)) if (c as usize) < n_out => CrackEnd::HitOutline(c),
                    Some(CrackEnd::HitCrack(c)) => CrackEnd::HitCrack(c - n_out as u32),
                    Some(other) => other,
                    None => CrackEnd::Capped,
                },
            })
            .collect::<Vec<_>>();
        let stats = GrowthStats {
            rounds: run.round,
            edges: cracks.len(),
            forks,
            collisions: run.collisions,
            arrested: run.arrested,
            capped: capped || run.escaped > 0,
            grid: run.grid.memory(),
        };
        self.sizes = (run.edges.len(), run.vertices.len(), run.splits.len());
        self.events = core::mem::take(&mut run.events);
        self.due = core::mem::take(&mut run.due);
        self.due_now = core::mem::take(&mut run.due_now);
        self.found = core::mem::take(&mut run.found);
        self.popped = core::mem::take(&mut run.popped);
        Ok(CrackPattern {
            outline: outline.clone(),
            edges: run.edges,
            vertices: run.vertices,
            vertex_rounds: run.vertex_rounds,
            splits: run.splits,
            snap: run.snap,
            cracks,
            stats,
        })
    }
}
