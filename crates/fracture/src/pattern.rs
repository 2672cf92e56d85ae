//! A grown crack pattern: the crack edges, how each one ended, and the counters of the growth.
//!
//! [`growth`](crate::growth) produces a [`CrackPattern`]; [`arrangement`](crate::arrangement)
//! consumes it to find the fragments. Besides the public view ([`CrackPattern::cracks`],
//! [`CrackPattern::stats`]) the pattern keeps the arrangement's input: every edge (outline
//! sides first) with its end vertices, the vertices with the round each was made in, and the
//! split points where an edge ended on another.

use alloc::vec::Vec;

use glam::DVec2;

use crate::grid::GridMemory;
use crate::outline::Outline;

/// "No edge" or "no vertex" in the internal edge and vertex indices.
pub(crate) const NONE: u32 = u32::MAX;

/// How a crack edge ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrackEnd {
    /// It forked into two children at its end.
    Forked,
    /// It wiggled: a turned straight extension continues from its end.
    Extended,
    /// It ran into crack edge `.0` (an index into [`CrackPattern::cracks`]).
    HitCrack(u32),
    /// It reached side `.0` of the outline (from vertex `.0` to `.0 + 1`).
    HitOutline(u32),
    /// Steered growth stopped it where its stress intensity fell below the arrest toughness
    /// ([`SteerParams::arrest_toughness`](crate::SteerParams::arrest_toughness)); it dangles.
    Arrested,
    /// Growth stopped at a safety cap while it was still propagating (or the edge was found
    /// outside the outline's bounding box, a safety net against a missed collision).
    Capped,
}

/// One straight crack edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crack {
    /// Where it starts (its parent's end, or its tree's origin), in metres.
    pub start: DVec2,
    /// Where it ends, in metres.
    pub end: DVec2,
    /// Which crack tree (origin index) it belongs to.
    pub tree: u32,
    /// The edge it continues (fork or wiggle), as an index into [`CrackPattern::cracks`];
    /// `None` for the two halves of a micro-crack.
    pub parent: Option<u32>,
    /// The round it was created in (0 for micro-cracks).
    pub born_round: u32,
    /// The round it stopped in.
    pub end_round: u32,
    /// How it stopped.
    pub ended: CrackEnd,
}

/// Counters of a grown pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GrowthStats {
    /// Growth rounds run (round 0, the micro-cracks, not counted).
    pub rounds: u32,
    /// Crack edges.
    pub edges: usize,
    /// Forks made.
    pub forks: usize,
    /// Edges that ended on another edge (each closes a face).
    pub collisions: usize,
    /// Tips that steered growth stopped below the arrest toughness ([`CrackEnd::Arrested`]).
    pub arrested: usize,
    /// Whether a safety cap stopped growth early (or a tip was found outside the outline,
    /// which means a collision was missed, and stopped there: see [`CrackEnd::Capped`]).
    pub capped: bool,
    /// The occupancy grid's memory.
    pub grid: GridMemory,
}

/// Internal edge record; outline sides come first, cracks after.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub(crate) a: DVec2,
    pub(crate) b: DVec2,
    pub(crate) dir: DVec2,
    pub(crate) len: f64,
    pub(crate) start_v: u32,
    pub(crate) end_v: u32,
    pub(crate) parent: u32,
    pub(crate) tree: u32,
    pub(crate) born: u32,
    pub(crate) ended_round: u32,
    pub(crate) ended: Option<CrackEnd>,
}

/// A split point on an edge: vertex `v` at distance `dist` (metres) from the edge's start.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Split {
    pub(crate) edge: u32,
    pub(crate) dist: f64,
    pub(crate) v: u32,
}

/// A grown crack pattern: the crack edges in an outline, ready for [`CrackPattern::fragments`].
#[derive(Debug, Clone)]
pub struct CrackPattern {
    pub(crate) outline: Outline,
    pub(crate) edges: Vec<Edge>,
    pub(crate) vertices: Vec<DVec2>,
    pub(crate) vertex_rounds: Vec<u32>,
    pub(crate) splits: Vec<Split>,
    pub(crate) snap: f64,
    pub(crate) cracks: Vec<Crack>,
    pub(crate) stats: GrowthStats,
}

impl CrackPattern {
    /// The outline the pattern grew in.
    pub fn outline(&self) -> &Outline {
        &self.outline
    }

    /// The crack edges, in creation order.
    pub fn cracks(&self) -> &[Crack] {
        &self.cracks
    }

    /// Counters: rounds, edges, forks, collisions, caps, grid memory.
    pub fn stats(&self) -> GrowthStats {
        self.stats
    }
}
