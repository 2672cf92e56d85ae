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
//! # Sub-steps and collisions
//!
//! A round's growth of a_c is split into slices of at most [`SYNC_CELLS`] cells, interleaved
//! over all propagating edges, so fronts stay synchronous to within a few cells whatever a_c is.
//! Within a slice an edge walks the occupancy grid cell by cell (sub-steps of one cell), marking
//! each cell with its id. A cell already holding other edges yields candidates, and the exact
//! hit point is the segment intersection with the nearest candidate; the walk stops once no
//! later cell can hold a nearer hit. The colliding edge (only that one) ends exactly on the
//! hit edge: the hit point is snapped onto the hit segment and becomes one shared vertex of
//! both, a split point of the hit edge. The outline's sides are edges of the same grid, so an
//! edge reaching the outline ends exactly on it.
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

use alloc::collections::VecDeque;
use alloc::vec::Vec;

use glam::DVec2;

use crate::geom::{cross, rotate, unit_at};
use crate::grid::{Frame, Grid, GridMemory, Occupants, Tracer, Walk};
use crate::outline::Outline;
use crate::params::{ForkChoice, FractureError, FractureParams, MIN_BRANCH_ANGLE_DEG};
use crate::rng::PatternRng;

/// Fronts are synchronised every this many cells of growth (a round's a_c is cut into slices
/// no longer than this).
pub const SYNC_CELLS: f64 = 8.0;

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
    /// Growth stopped at a safety cap while it was still propagating.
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
    /// Whether a safety cap stopped growth early.
    pub capped: bool,
    /// The occupancy grid's memory.
    pub grid: GridMemory,
}

/// Internal edge record; outline sides come first, cracks after.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub(crate) a: DVec2,
    pub(crate) b: DVec2,
    dir: DVec2,
    pub(crate) len: f64,
    pub(crate) start_v: u32,
    pub(crate) end_v: u32,
    parent: u32,
    tree: u32,
    born: u32,
    ended_round: u32,
    ended: Option<CrackEnd>,
}

/// A split point on an edge: vertex `v` at distance `dist` (metres) from the edge's start.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Split {
    pub(crate) edge: u32,
    pub(crate) dist: f64,
    pub(crate) v: u32,
}

/// A propagating crack tip: the edge it is growing now, and that edge's growth state, kept
/// together (and apart from the finished edges) so a round walks compact memory.
#[derive(Debug, Clone, Copy)]
struct Branch {
    edge: u32,
    tree: u32,
    alive: bool,
    fresh: bool,
    grow: Growth,
}

/// The growth state of one edge.
#[derive(Debug, Clone, Copy)]
struct Growth {
    a: DVec2,
    dir: DVec2,
    /// Length so far, metres.
    len: f64,
    /// Length at the start of the current round.
    base: f64,
    parent: u32,
    sibling: u32,
    tracer: Tracer,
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
    cracks: Vec<Crack>,
    stats: GrowthStats,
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

/// The reusable growth engine: keeps the grid's tiles and its scratch buffers between patterns.
#[derive(Debug, Default)]
pub struct Fracturer {
    grid: Grid,
    pub(crate) faces: crate::arrangement::FaceScratch,
    /// Growth scratch kept between patterns (cleared, not freed).
    branches: Vec<Branch>,
    alive: Vec<u32>,
    queues: Vec<VecDeque<u32>>,
    tree_alive: Vec<u32>,
    /// Sizes of the last pattern's edge, vertex and split lists, to allocate the next
    /// pattern's at once instead of growing them.
    sizes: (usize, usize, usize),
}

struct Run<'a> {
    grid: &'a mut Grid,
    frame: Frame,
    edges: Vec<Edge>,
    vertices: Vec<DVec2>,
    vertex_rounds: Vec<u32>,
    splits: Vec<Split>,
    snap: f64,
    round: u32,
    collisions: usize,
}

/// Result of testing a slice against one candidate: slice parameter and hit-edge parameter.
#[derive(Debug, Clone, Copy)]
struct Hit {
    t: f64,
    s: f64,
    edge: u32,
}

impl Fracturer {
    /// A new engine with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Grows the crack pattern of `params` in `outline`.
    ///
    /// # Errors
    ///
    /// [`FractureError::Param`] when a parameter is out of range or an origin is not inside
    /// the outline.
    pub fn grow(
        &mut self,
        outline: &Outline,
        params: &FractureParams,
    ) -> Result<CrackPattern, FractureError> {
        let origins = params.validate(outline)?;
        let (lo, hi) = outline.bounds();
        let cell = self.grid.reset(lo, hi, params.grid_resolution);
        let frame = self.grid.frame();
        let (n_edges, n_vertices, n_splits) = self.sizes;
        let mut run = Run {
            grid: &mut self.grid,
            frame,
            edges: Vec::with_capacity(n_edges),
            vertices: Vec::with_capacity(n_vertices),
            vertex_rounds: Vec::with_capacity(n_vertices),
            splits: Vec::with_capacity(n_splits),
            snap: cell * 1e-7,
            round: 0,
            collisions: 0,
        };
        // The outline's sides: edges 0..n, vertices 0..n.
        let pts = outline.points();
        let n_out = pts.len();
        for (i, &p) in pts.iter().enumerate() {
            let q = pts[(i + 1) % n_out];
            run.vertices.push(p);
            run.vertex_rounds.push(0);
            let len = (q - p).length();
            run.edges.push(Edge {
                a: p,
                b: q,
                dir: (q - p) / len,
                len,
                start_v: i as u32,
                end_v: ((i + 1) % n_out) as u32,
                parent: NONE,
                tree: NONE,
                born: 0,
                ended_round: 0,
                ended: None,
            });
        }
        for i in 0..n_out {
            let e = run.edges[i];
            run.mark_side(e.a, e.dir, e.len, i as u32);
        }

        let mut rng = PatternRng::new(params.seed);
        let a_c = params.crack_length;
        let branches = &mut self.branches;
        let alive = &mut self.alive;
        let queues = &mut self.queues;
        let tree_alive = &mut self.tree_alive;
        branches.clear();
        alive.clear();
        tree_alive.clear();
        queues.clear();
        for (t, &o) in origins.iter().enumerate() {
            let angle = match params.direction_deg {
                Some(d) => d.to_radians(),
                None => rng.unit() * core::f64::consts::TAU,
            };
            let d = unit_at(angle);
            let v = run.vertex(o);
            let e1 = run.edges.len() as u32;
            let g = [
                run.push_edge(o, d, v, NONE, e1 + 1, t as u32),
                run.push_edge(o, -d, v, NONE, e1, t as u32),
            ];
            let b1 = branches.len() as u32;
            for (k, grow) in (0..2).zip(g) {
                branches.push(Branch {
                    edge: e1 + k,
                    tree: t as u32,
                    alive: true,
                    fresh: false,
                    grow,
                });
                alive.push(b1 + k);
            }
            let mut q = VecDeque::new();
            if rng.coin() {
                q.extend([b1 + 1, b1]);
            } else {
                q.extend([b1, b1 + 1]);
            }
            queues.push(q);
        }
        let slices_for = |amount: f64| (libm_free_ceil(amount / (SYNC_CELLS * cell))).max(1.0);
        // Round 0: the micro-cracks' halves grow to a_c / 2.
        run.grow_round(branches, alive, 0.5 * a_c, slices_for(0.5 * a_c));

        let half_wiggle = 0.5 * params.wiggle_angle_deg.to_radians();
        let half_var = 0.5 * params.angle_variation_deg.to_radians();
        let base_angle = params.branch_angle_deg.to_radians();
        let (lo_angle, hi_angle) = (
            MIN_BRANCH_ANGLE_DEG.to_radians(),
            (180.0 - MIN_BRANCH_ANGLE_DEG).to_radians(),
        );
        let slices = slices_for(a_c);
        let mut forks = 0usize;
        let mut capped = false;
        loop {
            alive.retain(|&b| branches[b as usize].alive);
            if alive.is_empty() {
                break;
            }
            if run.round >= params.max_rounds || run.edges.len() - n_out + 2 > params.max_edges {
                capped = true;
                break;
            }
            run.round += 1;
            // 1. Wiggles.
            if params.wiggle_probability > 0.0 {
                for &b in alive.iter() {
                    let br = &mut branches[b as usize];
                    if br.fresh {
                        continue;
                    }
                    if rng.unit() < params.wiggle_probability {
                        let turn = rng.symmetric(half_wiggle);
                        let old = br.edge;
                        if run.edges.len() - n_out >= params.max_edges {
                            continue;
                        }
                        let e = &run.edges[old as usize];
                        let (tip, dir, tree) = (e.b, rotate(e.dir, turn), e.tree);
                        let v = run.vertex(tip);
                        let e = &mut run.edges[old as usize];
                        e.end_v = v;
                        e.ended = Some(CrackEnd::Extended);
                        e.ended_round = run.round;
                        br.edge = run.edges.len() as u32;
                        br.grow = run.push_edge(tip, dir, v, old, NONE, tree);
                    }
                }
            }
            for &b in alive.iter() {
                branches[b as usize].fresh = false;
            }
            // 2. Growth by a_c.
            run.grow_round(branches, alive, a_c, slices);
            // 3. One fork per tree.
            for (t, queue) in queues.iter_mut().enumerate() {
                if run.edges.len() - n_out + 2 > params.max_edges {
                    break;
                }
                let chosen = match params.fork_choice {
                    ForkChoice::Fifo => loop {
                        match queue.pop_front() {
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
                let mut angle = base_angle;
                if half_var > 0.0 {
                    angle += rng.symmetric(half_var);
                }
                let angle = angle.clamp(lo_angle, hi_angle);
                let old = branches[b as usize].edge;
                branches[b as usize].alive = false;
                let e = &run.edges[old as usize];
                let (tip, dir, tree) = (e.b, e.dir, e.tree);
                let v = run.vertex(tip);
                let e = &mut run.edges[old as usize];
                e.end_v = v;
                e.ended = Some(CrackEnd::Forked);
                e.ended_round = run.round;
                let c1 = run.edges.len() as u32;
                let g = [
                    run.push_edge(tip, rotate(dir, 0.5 * angle), v, old, c1 + 1, tree),
                    run.push_edge(tip, rotate(dir, -0.5 * angle), v, old, c1, tree),
                ];
                let b1 = branches.len() as u32;
                for (k, grow) in (0..2).zip(g) {
                    branches.push(Branch {
                        edge: c1 + k,
                        tree: t as u32,
                        alive: true,
                        fresh: true,
                        grow,
                    });
                    alive.push(b1 + k);
                }
                if params.fork_choice == ForkChoice::Fifo {
                    if rng.coin() {
                        queue.extend([b1 + 1, b1]);
                    } else {
                        queue.extend([b1, b1 + 1]);
                    }
                }
                forks += 1;
            }
        }
        // Tips still propagating at a cap end where they are; they dangle.
        for &b in alive.iter() {
            let e = branches[b as usize].edge as usize;
            if run.edges[e].ended.is_none() {
                let v = run.vertex(run.edges[e].b);
                let e = &mut run.edges[e];
                e.end_v = v;
                e.ended = Some(CrackEnd::Capped);
                e.ended_round = run.round;
            }
        }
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
            capped,
            grid: run.grid.memory(),
        };
        self.sizes = (run.edges.len(), run.vertices.len(), run.splits.len());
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

    /// The grid memory of the last pattern grown.
    pub fn grid_memory(&self) -> GridMemory {
        self.grid.memory()
    }
}

/// `ceil` through the math module (kept as a named helper for the closure above).
#[inline]
fn libm_free_ceil(x: f64) -> f64 {
    crate::math::ceil(x)
}

impl Run<'_> {
    fn vertex(&mut self, p: DVec2) -> u32 {
        self.vertices.push(p);
        self.vertex_rounds.push(self.round);
        (self.vertices.len() - 1) as u32
    }

    /// Marks every cell that outline side `id` (from `a`, unit direction `dir`, length `len`)
    /// touches, with the same walk as the cracks (corners visit both side cells).
    fn mark_side(&mut self, a: DVec2, dir: DVec2, len: f64, id: u32) {
        let frame = self.frame;
        let grid = &mut *self.grid;
        let mut tr = Tracer::new(&frame, a, dir);
        if !frame.inside(tr.cx, tr.cy) {
            return;
        }
        (tr.table, tr.cell) = grid.locate(tr.cx, tr.cy);
        grid.mark_at(tr.cell, id);
        loop {
            match tr.walk_until(len, 0.0, f64::INFINITY, &frame, grid, id) {
                Walk::Reached | Walk::Outside => return,
                Walk::Occupied(i) => {
                    grid.mark_at(i, id);
                }
                Walk::Corner => {
                    let cells = tr.cross_corner(&frame, grid);
                    for i in cells.into_iter().flatten() {
                        grid.mark_at(i, id);
                    }
                    if cells[2].is_none() {
                        return;
                    }
                }
            }
        }
    }

    /// Starts a new edge at `a` in direction `dir`; returns its growth state.
    fn push_edge(
        &mut self,
        a: DVec2,
        dir: DVec2,
        start_v: u32,
        parent: u32,
        sibling: u32,
        tree: u32,
    ) -> Growth {
        let id = self.edges.len() as u32;
        let frame = self.grid.frame();
        let mut tracer = Tracer::new(&frame, a, dir);
        (tracer.table, tracer.cell) = self.grid.locate(tracer.cx, tracer.cy);
        self.grid.mark_at(tracer.cell, id);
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
        Growth {
            a,
            dir,
            len: 0.0,
            base: 0.0,
            parent,
            sibling,
            tracer,
        }
    }

    /// Grows every live branch in `alive` by `amount` metres in `slices` interleaved slices.
    fn grow_round(&mut self, branches: &mut [Branch], alive: &[u32], amount: f64, slices: f64) {
        for &b in alive {
            let g = &mut branches[b as usize].grow;
            g.base = g.len;
        }
        let n = slices as u32;
        for k in 1..=n {
            let frac = f64::from(k) / slices;
            for &b in alive {
                let br = &mut branches[b as usize];
                if !br.alive {
                    continue;
                }
                let target = br.grow.base + amount * frac;
                if let Some(hit) = self.advance(&mut br.grow, br.edge, target) {
                    br.alive = false;
                    self.terminate(br.edge, hit);
                }
            }
        }
    }

    /// Grows edge `id` (growth state `g`) to length `target`; returns the hit when it ran
    /// into another edge before that (the caller ends it there).
    ///
    /// The edge's [`Tracer`] continues its cell walk: first the occupants of the tip's cell are
    /// tested again (another edge may have arrived there since), then every cell entered up to
    /// `target` is marked and its occupants tested. The nearest hit wins; the walk stops once
    /// the next cell starts beyond it.
    #[inline(always)]
    fn advance(&mut self, g: &mut Growth, id: u32, target: f64) -> Option<Hit> {
        // The common case, kept lean: nobody else in the tip's cell, and every cell up to the
        // target empty. Anything else continues in the general walk below.
        let pending = if self.grid.is_plain(g.tracer.cell, id) {
            let frame = self.frame;
            match g
                .tracer
                .walk_until(target, g.len, f64::INFINITY, &frame, self.grid, id)
            {
                Walk::Reached => {
                    g.len = target;
                    let e = &mut self.edges[id as usize];
                    e.b = g.a + g.dir * target;
                    e.len = target;
                    return None;
                }
                w => Some(w),
            }
        } else {
            None
        };
        self.advance_general(g, id, target, pending)
    }

    /// [`advance`](Self::advance) when a cell is shared, a corner is crossed or the grid ends:
    /// `pending` is what the lean walk stopped at (`None`: the tip's cell holds others, test
    /// them first).
    #[cold]
    #[inline(never)]
    fn advance_general(
        &mut self,
        g: &mut Growth,
        id: u32,
        target: f64,
        mut pending: Option<Walk>,
    ) -> Option<Hit> {
        let me = Mover {
            id,
            a: g.a,
            parent: g.parent,
            sibling: g.sibling,
            p0: g.a + g.dir * g.len,
            p1: g.a + g.dir * target,
            snap: self.snap,
        };
        let len = g.len;
        let span = target - len;
        let tr = &mut g.tracer;
        let grid = &mut *self.grid;
        let edges = &self.edges[..];
        let mut best: Option<Hit> = None;
        let mut last = NONE;
        if pending.is_none() {
            let occ = grid.peek(tr.cell, id);
            if !matches!(occ, Occupants::None) {
                me.check(occ, grid, edges, &mut last, &mut best);
            }
        }
        let frame = self.frame;
        loop {
            let stop = match best {
                Some(h) => h.t * span,
                None => f64::INFINITY,
            };
            let walk = match pending.take() {
                Some(w) => w,
                None => tr.walk_until(target, len, stop, &frame, grid, id),
            };
            match walk {
                Walk::Reached | Walk::Outside => break,
                Walk::Occupied(i) => {
                    let occ = grid.mark_at(i, id);
                    me.check(occ, grid, edges, &mut last, &mut best);
                }
                Walk::Corner => {
                    let cells = tr.cross_corner(&frame, grid);
                    for i in cells.into_iter().flatten() {
                        let occ = grid.mark_at(i, id);
                        me.check(occ, grid, edges, &mut last, &mut best);
                    }
                    if cells[2].is_none() {
                        break;
                    }
                }
            }
        }
        if best.is_none() {
            g.len = target;
            let e = &mut self.edges[id as usize];
            e.b = me.p1;
            e.len = target;
        }
        best
    }

    /// Ends edge `id` on the edge of hit `h`, sharing one vertex with it.
    fn terminate(&mut self, id: u32, h: Hit) {
        let c = self.edges[h.edge as usize];
        let e = self.edges[id as usize];
        let on_c = c.a + (c.b - c.a) * h.s;
        let dist = h.s * (c.b - c.a).length();
        let snap = self.snap;
        let v = if (on_c - e.a).length() <= snap {
            e.start_v
        } else if dist <= snap {
            c.start_v
        } else if c.end_v != NONE && c.len - dist <= snap {
            c.end_v
        } else {
            self.vertex(on_c)
        };
        if v != c.start_v && v != c.end_v {
            self.splits.push(Split {
                edge: h.edge,
                dist,
                v,
            });
        }
        let p = self.vertices[v as usize];
        let e = &mut self.edges[id as usize];
        e.b = p;
        e.len = (p - e.a).length();
        e.end_v = v;
        e.ended = Some(CrackEnd::HitCrack(h.edge));
        e.ended_round = self.round;
        self.collisions += 1;
    }
}

/// The slice `[p0, p1]` that edge `id` (starting at `a`) grows by in one call of `advance`.
#[derive(Debug, Clone, Copy)]
struct Mover {
    id: u32,
    a: DVec2,
    parent: u32,
    sibling: u32,
    p0: DVec2,
    p1: DVec2,
    snap: f64,
}

impl Mover {
    /// Tests the occupants of a cell the slice entered (skipping a repeat of the last single
    /// occupant); keeps the nearest hit in `best`. Cells are rarely shared, so this is kept
    /// out of the walk's hot loop.
    #[cold]
    #[inline(never)]
    fn check(
        &self,
        occ: Occupants,
        grid: &Grid,
        edges: &[Edge],
        last: &mut u32,
        best: &mut Option<Hit>,
    ) {
        match occ {
            Occupants::None => {}
            Occupants::One(c) => {
                if c != *last {
                    *last = c;
                    self.test(edges, c, best);
                }
            }
            Occupants::Many(list) => grid.for_each_in(list, |c| self.test(edges, c, best)),
        }
    }

    /// Tests the slice against candidate edge `c`; keeps the nearest hit in `best`.
    #[inline]
    fn test(&self, edges: &[Edge], c: u32, best: &mut Option<Hit>) {
        if c == self.id || c == self.parent || c == self.sibling {
            return;
        }
        let ce = &edges[c as usize];
        let Some((t, s)) = intersect(self.p0, self.p1, ce.a, ce.b) else {
            return;
        };
        // A touch at this edge's own start vertex is where it was born, not a collision.
        let at = self.p0 + (self.p1 - self.p0) * t;
        if (at - self.a).length_squared() <= self.snap * self.snap {
            return;
        }
        if best.is_none_or(|b| t < b.t) {
            *best = Some(Hit { t, s, edge: c });
        }
    }
}

/// The first point of `[p0, p1]` on segment `[a, b]`: parameters `(t, s)` along each, clamped
/// to `[0, 1]`; collinear overlaps give their first point.
#[inline]
fn intersect(p0: DVec2, p1: DVec2, a: DVec2, b: DVec2) -> Option<(f64, f64)> {
    const EPS: f64 = 1e-9;
    let r = p1 - p0;
    let q = b - a;
    let w = a - p0;
    let den = cross(r, q);
    let rq = r.length_squared() * q.length_squared();
    if den * den > 1e-24 * rq {
        let t = cross(w, q) / den;
        let s = cross(w, r) / den;
        if (-EPS..=1.0 + EPS).contains(&t) && (-EPS..=1.0 + EPS).contains(&s) {
            return Some((t.clamp(0.0, 1.0), s.clamp(0.0, 1.0)));
        }
        return None;
    }
    // Parallel: only a collinear overlap counts.
    let rr = r.length_squared();
    let qq = q.length_squared();
    if rr == 0.0 || qq == 0.0 {
        return None;
    }
    let off = cross(w, r);
    if off * off > 1e-24 * rr * rr.max(qq) {
        return None;
    }
    let ta = w.dot(r) / rr;
    let tb = (b - p0).dot(r) / rr;
    let (lo, hi) = (ta.min(tb), ta.max(tb));
    if hi < 0.0 || lo > 1.0 {
        return None;
    }
    let t = lo.max(0.0);
    let s = ((p0 + r * t - a).dot(q) / qq).clamp(0.0, 1.0);
    Some((t, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intersections() {
        let z = DVec2::ZERO;
        let (t, s) = intersect(
            z,
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, -1.0),
            DVec2::new(1.0, 1.0),
        )
        .unwrap();
        assert!((t - 0.5).abs() < 1e-15 && (s - 0.5).abs() < 1e-15);
        assert!(intersect(z, DVec2::X, DVec2::new(0.0, 1.0), DVec2::new(1.0, 1.0)).is_none());
        let (t, _) = intersect(
            z,
            DVec2::new(4.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(3.0, 0.0),
        )
        .unwrap();
        assert_eq!(t, 0.5);
    }

    #[test]
    fn a_single_straight_crack_ends_on_the_outline() {
        let o = Outline::rectangle(1.0, 1.0).unwrap();
        let p = FractureParams {
            crack_length: 10.0,
            direction_deg: Some(30.0),
            ..FractureParams::DEFAULT
        };
        let pat = Fracturer::new().grow(&o, &p).unwrap();
        assert_eq!(pat.cracks().len(), 2);
        for c in pat.cracks() {
            assert!(matches!(c.ended, CrackEnd::HitOutline(_)), "{c:?}");
            let e = c.end;
            let on_side = e.x.abs() < 1e-12
                || (e.x - 1.0).abs() < 1e-12
                || e.y.abs() < 1e-12
                || (e.y - 1.0).abs() < 1e-12;
            assert!(on_side, "{e}");
        }
    }
}
