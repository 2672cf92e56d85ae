//! The crack trees: their propagating branches, the FIFO bifurcation queues, and the steps of
//! a round that change the trees: the micro-cracks of round 0, the wiggles at the start of a
//! round and the forks at its end (see the [module docs](super) for the model and the order
//! of the random draws).

use alloc::collections::VecDeque;
use alloc::vec::Vec;

use glam::DVec2;

use super::{NewEdge, Run, SPEED_STEP, STEER_MIN_ANISOTROPY, STEER_MIN_TURN, Steer};
use crate::Outline;
use crate::geom::{rotate, unit_at};
use crate::params::{ForkChoice, FractureParams};
use crate::pattern::{CrackEnd, NONE};
use crate::rng::PatternRng;
use crate::stress::Principal;

/// A propagating crack tip: the edge it is growing now.
#[derive(Debug, Clone, Copy)]
pub(super) struct Branch {
    pub(super) edge: u32,
    pub(super) tree: u32,
    pub(super) alive: bool,
    fresh: bool,
    /// Its entry's place in its tree's FIFO queue (the entries queued before it), or
    /// `u64::MAX` with the random fork choice.
    pub(super) seq: u64,
    /// In steered growth, the turn from the direction across σ1 it runs at, as a unit
    /// rotation (cos, sin): ± half its fork's branch angle, none (+x) for a micro-crack's
    /// halves.
    offset: DVec2,
}

/// The turns of wiggles and forks, radians.
#[derive(Debug, Clone, Copy)]
pub(super) struct ForkAngles {
    /// Half the maximum wiggle.
    pub(super) half_wiggle: f64,
    /// Half the angle variation of a fork.
    pub(super) half_variation: f64,
    /// The base branch angle (between the two children).
    pub(super) base: f64,
    /// The smallest and largest branch angle a perturbed fork may take.
    pub(super) lo: f64,
    pub(super) hi: f64,
}

/// The branches of every tree, kept between patterns (cleared, not freed).
#[derive(Debug, Default)]
pub(super) struct Trees {
    /// Every branch ever made, by index.
    pub(super) branches: Vec<Branch>,
    /// The branches that may still propagate (dead ones are dropped now and then).
    alive: Vec<u32>,
    /// Each tree's FIFO bifurcation queue.
    queues: Vec<VecDeque<u32>>,
    /// Scratch of the random fork choice: one tree's propagating branches.
    tree_alive: Vec<u32>,
    /// The trees' origins, for the length of a running crack (crack arrest).
    origins: Vec<DVec2>,
}

/// Appends branches `order` to a tree's FIFO queue (from which `popped` entries were taken
/// so far), noting each one's place in it.
fn enqueue(
    queue: &mut VecDeque<u32>,
    popped: u64,
    order: [u32; 2],
    branches: &mut [Branch],
    fork_choice: ForkChoice,
) {
    for b in order {
        if fork_choice == ForkChoice::Fifo {
            branches[b as usize].seq = popped + queue.len() as u64;
        }
        queue.push_back(b);
    }
}

impl Trees {
    /// Round 0: clears the trees and places, for every origin, a micro-crack of two edges
    /// leaving it in opposite directions (drawing the direction, then the queue order).
    pub(super) fn plant(
        &mut self,
        run: &mut Run<'_>,
        rng: &mut PatternRng,
        origins: &[DVec2],
        params: &FractureParams,
        outline: &Outline,
        steer: Option<Steer<'_>>,
    ) {
        self.origins.clear();
        self.origins.extend_from_slice(origins);
        let Self {
            branches,
            alive,
            queues,
            tree_alive,
            ..
        } = self;
        branches.clear();
        alive.clear();
        tree_alive.clear();
        queues.clear();
        for (t, &o) in origins.iter().enumerate() {
            let d = match params.direction_deg {
                Some(deg) => unit_at(deg.to_radians()),
                None => {
                    // A drawn direction must enter the pane: at an origin in a corner (a
                    // charge off the pane's corner) half of all lines through it leave on both
                    // sides at once, and the pane would not break. Such a line is turned by a
                    // right angle, which enters (for a convex corner). Elsewhere nothing
                    // changes.
                    let d = unit_at(rng.unit() * core::f64::consts::TAU);
                    let s = 0.5 * params.crack_length;
                    let enters =
                        |d: DVec2| outline.contains(o + s * d) || outline.contains(o - s * d);
                    if enters(d) || !enters(d.perp()) {
                        d
                    } else {
                        d.perp()
                    }
                }
            };
            let v = run.vertex(o);
            let speed = steer.map_or(1.0, |s| s.speed(s.field.principal(o)));
            let e1 = run.edges.len() as u32;
            let b1 = branches.len() as u32;
            for (k, dir) in [d, -d].into_iter().enumerate() {
                let k = k as u32;
                let sibling = e1 + 1 - k;
                branches.push(Branch {
                    edge: e1 + k,
                    tree: t as u32,
                    alive: true,
                    fresh: false,
                    seq: u64::MAX,
                    offset: DVec2::X,
                });
                alive.push(b1 + k);
                run.push_edge(NewEdge {
                    a: o,
                    dir,
                    start_v: v,
                    parent: NONE,
                    sibling,
                    tree: t as u32,
                    birth: 0.0,
                    speed,
                    branch: b1 + k,
                });
            }
            let mut q = VecDeque::new();
            let order = if rng.coin() {
                [b1 + 1, b1]
            } else {
                [b1, b1 + 1]
            };
            enqueue(&mut q, 0, order, branches, params.fork_choice);
            queues.push(q);
        }
        run.popped.clear();
        run.popped.resize(origins.len(), 0);
    }

    /// Drops dead branches from the propagating list now and then (not every round), given
    /// the number of edges still propagating.
    #[inline(always)]
    pub(super) fn drop_dead(&mut self, live: usize) {
        if self.alive.len() > 2 * live + 16 {
            let branches = &self.branches;
            self.alive.retain(|&b| branches[b as usize].alive);
        }
    }

    /// Step 1 of a round, at its start (growth time `start`): every propagating edge that has
    /// grown for a round, in steered growth, stops if its σ1 is below the arrest stress;
    /// otherwise it wiggles with the wiggle probability and, in steered growth, turns towards
    /// the direction across the local σ1 (a wiggle turns from the steered direction). Either
    /// turn starts a new straight edge from the tip.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn wiggle(
        &mut self,
        run: &mut Run<'_>,
        rng: &mut PatternRng,
        params: &FractureParams,
        turns: &ForkAngles,
        start: f64,
        n_out: usize,
        steer: Option<Steer<'_>>,
    ) {
        let Self {
            branches,
            alive,
            origins,
            ..
        } = self;
        for &b in alive.iter() {
            let br = &mut branches[b as usize];
            if !br.alive || core::mem::take(&mut br.fresh) {
                continue;
            }
            let old = br.edge;
            let ray = run.rays[old as usize];
            let tip = ray.a + ray.dir * ((start - ray.birth) * ray.speed);
            // The field at the tip, once: for the arrest, the turn and the speed.
            let at_tip = steer.map(|s| (s, s.field.principal(tip)));
            // Y σ1 √(π ℓ) < K_a, squared; ℓ is the tip's distance from its tree's origin.
            if let Some((s, p)) = at_tip
                && s.arrest_toughness > 0.0
                && !(p.sigma1 > 0.0
                    && p.sigma1
                        * p.sigma1
                        * core::f64::consts::PI
                        * tip.distance(origins[branches[b as usize].tree as usize])
                        >= s.arrest_toughness * s.arrest_toughness)
            {
                run.end_at(old, start, CrackEnd::Arrested);
                branches[b as usize].alive = false;
                run.arrested += 1;
                continue;
            }
            let wiggles = params.wiggle_probability > 0.0 && rng.unit() < params.wiggle_probability;
            let turn = if wiggles {
                rng.symmetric(turns.half_wiggle)
            } else {
                0.0
            };
            let (dir, tree) = {
                let e = &run.edges[old as usize];
                (e.dir, e.tree)
            };
            let offset = branches[b as usize].offset;
            let steered = at_tip.and_then(|(s, p)| steered_direction(s.steering, p, dir, offset));
            let speed = at_tip.map_or(ray.speed, |(s, p)| s.speed(p));
            let faster = (speed - ray.speed).abs() > SPEED_STEP * ray.speed;
            if wiggles || steered.is_some() || faster {
                if run.edges.len() - n_out >= params.max_edges {
                    continue;
                }
                let dir = rotate(steered.unwrap_or(dir), turn);
                let v = run.end_at(old, start, CrackEnd::Extended);
                let tip = run.vertices[v as usize];
                branches[b as usize].edge = run.edges.len() as u32;
                run.push_edge(NewEdge {
                    a: tip,
                    dir,
                    start_v: v,
                    parent: old,
                    sibling: NONE,
                    tree,
                    birth: start,
                    speed: if faster { speed } else { ray.speed },
                    branch: b,
                });
            }
        }
    }

    /// Step 3 of a round, at its end (growth time `end`): one fork per tree. In steered
    /// growth the children take the speed at the fork and keep their ± half branch angle as
    /// their offset from the direction across σ1. Returns the number of forks made.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fork(
        &mut self,
        run: &mut Run<'_>,
        rng: &mut PatternRng,
        params: &FractureParams,
        turns: &ForkAngles,
        end: f64,
        n_out: usize,
        steer: Option<Steer<'_>>,
    ) -> usize {
        let Self {
            branches,
            alive,
            queues,
            tree_alive,
            ..
        } = self;
        let mut forks = 0;
        for (t, queue) in queues.iter_mut().enumerate() {
            if run.edges.len() - n_out + 2 > params.max_edges {
                break;
            }
            let chosen = match params.fork_choice {
                ForkChoice::Fifo => loop {
                    let front = queue.pop_front();
                    run.popped[t] += u64::from(front.is_some());
                    match front {
                        Some(b) if branches[b as usize].alive => break Some(b),
                        Some(_) => continue,
                        None => break None,
                    }
                },
                ForkChoice::Random => {
                    tree_alive.clear();
                    tree_alive.extend(alive.iter().copied().filter(|&b| {
                        let br = &branches[b as usize];
                        br.alive && br.tree == t as u32
                    }));
                    if tree_alive.is_empty() {
                        None
                    } else {
                        Some(tree_alive[rng.below(tree_alive.len())])
                    }
                }
            };
            let Some(b) = chosen else { continue };
            let mut angle = turns.base;
            if turns.half_variation > 0.0 {
                angle += rng.symmetric(turns.half_variation);
            }
            let angle = angle.clamp(turns.lo, turns.hi);
            let old = branches[b as usize].edge;
            branches[b as usize].alive = false;
            let (dir, tree) = {
                let e = &run.edges[old as usize];
                (e.dir, e.tree)
            };
            let v = run.end_at(old, end, CrackEnd::Forked);
            let tip = run.vertices[v as usize];
            let speed = steer.map_or(run.rays[old as usize].speed, |s| {
                s.speed(s.field.principal(tip))
            });
            let c1 = run.edges.len() as u32;
            let b1 = branches.len() as u32;
            for (k, turn) in [0.5 * angle, -0.5 * angle].into_iter().enumerate() {
                let k = k as u32;
                branches.push(Branch {
                    edge: c1 + k,
                    tree: t as u32,
                    alive: true,
                    fresh: true,
                    seq: u64::MAX,
                    offset: if steer.is_some() {
                        unit_at(turn)
                    } else {
                        DVec2::X
                    },
                });
                alive.push(b1 + k);
                let sibling = c1 + 1 - k;
                run.push_edge(NewEdge {
                    a: tip,
                    dir: rotate(dir, turn),
                    start_v: v,
                    parent: old,
                    sibling,
                    tree,
                    birth: end,
                    speed,
                    branch: b1 + k,
                });
            }
            if params.fork_choice == ForkChoice::Fifo {
                let order = if rng.coin() {
                    [b1 + 1, b1]
                } else {
                    [b1, b1 + 1]
                };
                enqueue(queue, run.popped[t], order, branches, params.fork_choice);
            }
            forks += 1;
        }
        forks
    }

    /// At a cap: ends every tip still propagating where it is at growth time `now`; they
    /// dangle.
    pub(super) fn cap(&self, run: &mut Run<'_>, now: f64) {
        for &b in self.alive.iter() {
            if !self.branches[b as usize].alive {
                continue;
            }
            let e = self.branches[b as usize].edge;
            if run.edges[e as usize].ended.is_none() {
                run.end_at(e, now, CrackEnd::Capped);
            }
        }
    }
}

/// The direction a tip growing along `dir` where the stress is `p` turns to in steered
/// growth: towards the direction across the local σ1 (mode I opening: the crack runs at right
/// angles to the largest tension; the one of its two senses within 90° of `dir`) turned by the
/// branch's `offset` (a fork's children keep their ± half branch angle to it, so they part
/// instead of running on side by side), by the fraction `steering` of the angle between them.
/// `None` where it does not turn: σ1 is not a tension there, the stress is nearly isotropic
/// ([`STEER_MIN_ANISOTROPY`]), or the turn is below [`STEER_MIN_TURN`].
fn steered_direction(steering: f64, p: Principal, dir: DVec2, offset: DVec2) -> Option<DVec2> {
    if steering == 0.0 {
        return None;
    }
    let scale = p.sigma1.abs() + p.sigma2.abs();
    if !(p.sigma1 > 0.0 && scale > 0.0 && (p.sigma1 - p.sigma2) >= STEER_MIN_ANISOTROPY * scale) {
        return None;
    }
    let mut across = p.direction().perp();
    if across.dot(dir) < 0.0 {
        across = -across;
    }
    let target = offset.rotate(across);
    if steering == 1.0 {
        // All the way: no angles needed (cos of the turn against cos of the least turn).
        return (dir.dot(target) < COS_MIN_TURN).then_some(target);
    }
    // The signed angle from `dir` to the target.
    let full = crate::math::atan2(dir.perp_dot(target), dir.dot(target));
    let turn = steering * full;
    (turn.abs() > STEER_MIN_TURN).then(|| rotate(dir, turn))
}

/// cos [`STEER_MIN_TURN`] (0.5°).
const COS_MIN_TURN: f64 = 0.999_961_923_064_171_4;
