//! The crack trees: their propagating branches, the FIFO bifurcation queues, and the steps of
//! a round that change the trees: the micro-cracks of round 0, the wiggles at the start of a
//! round and the forks at its end (see the [module docs](super) for the model and the order
//! of the random draws).

use alloc::collections::VecDeque;
use alloc::vec::Vec;

use glam::DVec2;

use super::{NewEdge, Run, STEER_MIN_ANISOTROPY, STEER_MIN_TURN, Steer};
use crate::Outline;
use crate::geom::{rotate, unit_at};
use crate::params::{ForkChoice, FractureParams};
use crate::pattern::{CrackEnd, NONE};
use crate::rng::PatternRng;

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
    ) {
        let Self {
            branches,
            alive,
            queues,
            tree_alive,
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
    /// grown for a round wiggles with the wiggle probability and, in steered growth, turns
    /// towards the direction across the local σ1 (a wiggle turns from the steered direction).
    /// Either starts a new straight edge from the tip.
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
            branches, alive, ..
        } = self;
        for &b in alive.iter() {
            let br = &mut branches[b as usize];
            if !br.alive || core::mem::take(&mut br.fresh) {
                continue;
            }
            let wiggles = params.wiggle_probability > 0.0 && rng.unit() < params.wiggle_probability;
            let turn = if wiggles {
                rng.symmetric(turns.half_wiggle)
            } else {
                0.0
            };
            let old = branches[b as usize].edge;
            let (dir, tree) = {
                let e = &run.edges[old as usize];
                (e.dir, e.tree)
            };
            let steered = steer.and_then(|s| {
                let ray = &run.rays[old as usize];
                steered_direction(s, ray.a + dir * (start - ray.birth), dir)
            });
            if wiggles || steered.is_some() {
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
                    branch: b,
                });
            }
        }
    }

    /// Step 3 of a round, at its end (growth time `end`): one fork per tree. Returns the
    /// number of forks made.
    #[inline(always)]
    pub(super) fn fork(
        &mut self,
        run: &mut Run<'_>,
        rng: &mut PatternRng,
        params: &FractureParams,
        turns: &ForkAngles,
        end: f64,
        n_out: usize,
    ) -> usize {
        let Self {
            branches,
            alive,
            queues,
            tree_alive,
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

/// The direction a tip at `tip` growing along `dir` turns to in steered growth: towards the
/// direction across the local σ1 (mode I opening: the crack runs at right angles to the
/// largest tension), the one of its two senses within 90° of `dir`, by the fraction
/// `steering` of the angle between them. `None` where it does not turn: σ1 is not a tension
/// there, the stress is nearly isotropic ([`STEER_MIN_ANISOTROPY`]), or the turn is below
/// [`STEER_MIN_TURN`].
fn steered_direction(steer: Steer<'_>, tip: DVec2, dir: DVec2) -> Option<DVec2> {
    let p = steer.field.principal(tip);
    let scale = p.sigma1.abs() + p.sigma2.abs();
    if !(p.sigma1 > 0.0 && scale > 0.0 && (p.sigma1 - p.sigma2) >= STEER_MIN_ANISOTROPY * scale) {
        return None;
    }
    let mut across = p.direction().perp();
    if across.dot(dir) < 0.0 {
        across = -across;
    }
    if steer.steering == 1.0 {
        // All the way: no angles needed (cos of the turn against cos of the least turn).
        return (dir.dot(across) < COS_MIN_TURN).then_some(across);
    }
    // The signed angle from `dir` to `across`, in [−π/2, π/2].
    let full = crate::math::atan2(dir.perp_dot(across), dir.dot(across));
    let turn = steer.steering * full;
    (turn.abs() > STEER_MIN_TURN).then(|| rotate(dir, turn))
}

/// cos [`STEER_MIN_TURN`] (0.5°).
const COS_MIN_TURN: f64 = 0.999_961_923_064_171_4;
