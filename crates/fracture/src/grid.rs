//! The sparse occupancy grid (the paper's "bit bucket" with pointers).
//!
//! Every cell an edge passes through holds that edge's id, so a collision names both edges at
//! once. A cell crossed by several edges (near forks and hit points) holds a tagged index into a
//! small chained overflow list, so no edge is ever forgotten by a cell.
//!
//! # Memory
//!
//! Cells are stored in 4 × 4-cell blocks of one 64-byte cache line each, so a crack walking in
//! any direction stays in one line for several cells. A flat directory of 16 × 16-cell tiles
//! (4 bytes per tile, in groups of 4 × 4 tiles per line, allocated zeroed so the operating
//! system maps its pages lazily) points to each touched tile's block table (64 bytes), which
//! points to each touched block's line. Tables and lines are appended to two pools in the order
//! the cracks reach them, so memory grows with the length of crack drawn, not with the grid's
//! area, and what a pattern touches is contiguous: an 8192² grid costs a 1 MiB directory
//! (mostly never mapped) plus about one line per four to five cells of crack, never the
//! 256 MiB of a dense `u32` array. The pools and the directory are kept between runs by
//! [`Fracturer`](crate::Fracturer); a reset clears exactly the directory entries in use and
//! empties the pools.
//!
//! # Walking
//!
//! Each growing edge keeps an Amanatides–Woo DDA state and visits, in order, every cell it
//! touches, one cell per sub-step. When
//! an edge passes within rounding distance of a cell corner, it visits both side cells too,
//! so two segments that cross always share a visited cell regardless of floating-point ties.

use alloc::vec::Vec;

use glam::DVec2;

use crate::math;

/// log2 of the tile side in cells.
pub(crate) const TILE_SHIFT: u32 = 4;
/// Tile side in cells.
pub(crate) const TILE: i32 = 1 << TILE_SHIFT;
const TILE_MASK: i32 = TILE - 1;
const TILE_CELLS: usize = (TILE * TILE) as usize;
/// Tag bit of a cell value that indexes the overflow list instead of naming one edge.
const OVERFLOW: u32 = 1 << 31;
/// Ties between the next vertical and horizontal crossing closer than this (in cells of
/// distance along the edge) visit both side cells: generous, since visiting an extra cell is
/// harmless while missing one is not.
const TRACER_TIE_CELLS: f64 = 1e-6;

/// The cell geometry of a grid: where it is and how fine. Copy, so walks need no borrow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    origin: DVec2,
    inv_cell: f64,
    nx: i32,
    ny: i32,
}

impl Frame {
    /// Whether cell `(cx, cy)` is in the grid.
    #[inline(always)]
    pub(crate) fn inside(&self, cx: i32, cy: i32) -> bool {
        (cx as u32) < self.nx as u32 && (cy as u32) < self.ny as u32
    }
}

#[inline(always)]
/// (step, distance between crossings, distance to the first crossing) along one axis. The
/// distance between crossings is finite (at most `f64::MAX`), so that the walk may multiply it
/// by 0 without making a NaN.
fn axis(g: f64, d: f64, c: i32) -> (i32, f64, f64) {
    if d > 0.0 {
        (1, (1.0 / d).min(f64::MAX), (f64::from(c) + 1.0 - g) / d)
    } else if d < 0.0 {
        (-1, (-1.0 / d).min(f64::MAX), (g - f64::from(c)) / -d)
    } else {
        (0, f64::MAX, f64::INFINITY)
    }
}

/// The persistent DDA state of one growing edge: the cell holding its tip, and the distances
/// along the edge (metres from its start) at which it next crosses a vertical and a horizontal
/// cell boundary. Growing an edge continues its walk instead of restarting it.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Tracer {
    pub(crate) cx: i32,
    pub(crate) cy: i32,
    sx: i32,
    sy: i32,
    tmx: f64,
    tmy: f64,
    tdx: f64,
    tdy: f64,
    tie: f64,
    /// Pool index of the tip's cell.
    pub(crate) cell: usize,
    /// Block table of the tip cell's tile.
    pub(crate) table: u32,
}

impl Tracer {
    /// A tracer for an edge starting at `a` in unit direction `dir`.
    pub(crate) fn new(frame: &Frame, a: DVec2, dir: DVec2) -> Self {
        let g = (a - frame.origin) * frame.inv_cell;
        let cell = 1.0 / frame.inv_cell;
        let cx = math::floor(g.x) as i32;
        let cy = math::floor(g.y) as i32;
        let (sx, tdx, tmx) = axis(g.x, dir.x * frame.inv_cell, cx);
        let (sy, tdy, tmy) = axis(g.y, dir.y * frame.inv_cell, cy);
        Self {
            cx,
            cy,
            sx,
            sy,
            tmx,
            tmy,
            tdx,
            tdy,
            tie: TRACER_TIE_CELLS * cell,
            cell: usize::MAX,
            table: 0,
        }
    }

    /// The hot loop of crack growth: enters cell after cell while the next one starts at a
    /// distance `<= target` and, measured from `len`, `<= stop`; marks every empty cell it
    /// enters with edge `id` and returns at the first cell that is not plain (already
    /// occupied, through a corner, or outside the grid) for the caller to handle. A step that
    /// would leave the grid is not taken, so the tip cell is always inside.
    #[inline(always)]
    pub(crate) fn walk_until(
        &mut self,
        target: f64,
        len: f64,
        stop: f64,
        frame: &Frame,
        grid: &mut Grid,
        id: u32,
    ) -> Walk {
        let me = id + 1;
        loop {
            let (tmx, tmy) = (self.tmx, self.tmy);
            let at = if tmx < tmy { tmx } else { tmy };
            if at > target || at - len > stop {
                return Walk::Reached;
            }
            if (tmx - tmy).abs() <= self.tie {
                return Walk::Corner;
            }
            // One step along x or y, without a branch on which: the choice is as good as
            // random for a slanted crack, and a mispredicted branch per cell would cost more
            // than the walk itself. Masks and a 0/1 factor select the axis; `d * 1 = d` and
            // `t + d * 0 = t` exactly (the distances between crossings are finite), so the
            // result is bit-identical to the branching form.
            let x = tmx < tmy;
            let mx = i32::from(x).wrapping_neg();
            let (cx, cy) = (self.cx + (self.sx & mx), self.cy + (self.sy & !mx));
            if !frame.inside(cx, cy) {
                return Walk::Outside;
            }
            let xf = f64::from(u8::from(x));
            self.tmx = tmx + self.tdx * xf;
            self.tmy = tmy + self.tdy * (1.0 - xf);
            let moved = (cx ^ self.cx) | (cy ^ self.cy);
            let delta = (self.sx & mx) | ((4 * self.sy) & !mx);
            self.cx = cx;
            self.cy = cy;
            if moved & !3 == 0 {
                self.cell = self.cell.wrapping_add_signed(delta as isize);
            } else if moved & !TILE_MASK == 0 {
                self.cell = grid.index_in(self.table, cx, cy);
            } else {
                (self.table, self.cell) = grid.locate(cx, cy);
            }
            let v = grid.cells[self.cell];
            if v == 0 {
                grid.cells[self.cell] = me;
            } else if v != me {
                return Walk::Occupied(self.cell);
            }
        }
    }

    /// The step [`walk_until`](Self::walk_until) hands back at a cell corner (rare, so kept
    /// out of the hot loop): through (or within rounding of) the corner, visiting both side
    /// cells, then the diagonal one, which becomes the tip cell. Returns their pool indices in
    /// that order (allocating on first touch), `None` for a cell outside the grid; a diagonal
    /// cell outside ends the walk (the tip cell stays the last one inside).
    #[cold]
    #[inline(never)]
    pub(crate) fn cross_corner(&mut self, frame: &Frame, grid: &mut Grid) -> [Option<usize>; 3] {
        let side = [(self.cx + self.sx, self.cy), (self.cx, self.cy + self.sy)];
        self.cx += self.sx;
        self.cy += self.sy;
        self.tmx += self.tdx;
        self.tmy += self.tdy;
        let [a, b] = side.map(|(x, y)| frame.inside(x, y).then(|| grid.cell_index(x, y)));
        let diagonal = frame.inside(self.cx, self.cy).then(|| {
            (self.table, self.cell) = grid.locate(self.cx, self.cy);
            self.cell
        });
        [a, b, diagonal]
    }
}

/// Why [`Tracer::walk_until`] returned.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Walk {
    /// The next cell starts beyond the target or the stop distance.
    Reached,
    /// The next step passes through a cell corner: take it with [`Tracer::cross_corner`].
    Corner,
    /// The next cell is outside the grid.
    Outside,
    /// The tip entered cell `.0` (pool index), which holds other edges; not marked yet.
    Occupied(usize),
}

/// The sparse tiled grid of edge ids.
///
/// Two levels of indirection, both allocated on first touch in a run: a flat directory of
/// 16 × 16-cell tiles points to a tile's *block table* (16 `u32`, one per 4 × 4-cell block),
/// which points to the block's *line* (16 cells, one 64-byte cache line). Lines and tables are
/// appended to their pools in the order the cracks reach them, so the memory a pattern touches
/// is contiguous and proportional to the crack length (a few MiB even on an 8192² grid), which
/// keeps it in the cache and the TLB.
#[derive(Debug, Default)]
pub(crate) struct Grid {
    frame: Option<Frame>,
    /// Groups of 4 × 4 tiles along x.
    groups_x: i32,
    /// One entry per tile: block-table index + 1, 0 where untouched. Stored as groups of
    /// 4 × 4 tiles, one 64-byte line each, so a crack crossing tiles stays in one line of the
    /// directory for several of them.
    directory: Vec<u32>,
    /// The directory entry of each block table, to reset exactly the entries in use.
    table_tiles: Vec<u32>,
    /// Block tables, 16 per tile in use: line index + 1 per block, 0 where none.
    tables: Vec<u32>,
    /// Cell lines, 16 cells (4 × 4) per block in use: edge id + 1, 0 = empty, or a tagged
    /// overflow-list index.
    cells: Vec<u32>,
    /// Overflow chunks: three edge ids + 1 (0 = free) and the next chunk + 1 (0 = end).
    chunks: Vec<[u32; 4]>,
}

/// Cells in a 4 × 4 block (one line).
const LINE: usize = 16;
/// Blocks in a tile.
const BLOCKS: usize = (TILE_CELLS) / LINE;

/// What a grid costs in memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GridMemory {
    /// Cells along x and y, including the one-cell margin on every side.
    pub cells: (u32, u32),
    /// 16 × 16-cell tiles the cracks touched (each has a 64-byte block table).
    pub tiles: usize,
    /// Bytes in use: the tile directory, the block tables, the cell lines (64 bytes per
    /// 4 × 4-cell block touched) and the overflow lists.
    pub bytes: usize,
}

impl Grid {
    /// Clears the grid and sizes it to cover `[lo, hi]` with `resolution` cells along the longer
    /// side (plus a one-cell margin all round). Returns the cell size in metres.
    pub(crate) fn reset(&mut self, lo: DVec2, hi: DVec2, resolution: u32) -> f64 {
        let size = hi - lo;
        let cell = size.x.max(size.y) / f64::from(resolution);
        let nx = (math::ceil(size.x / cell) as i32).max(1) + 2;
        let ny = (math::ceil(size.y / cell) as i32).max(1) + 2;
        let tiles_x = (nx + TILE - 1) >> TILE_SHIFT;
        let tiles_y = (ny + TILE - 1) >> TILE_SHIFT;
        let (groups_x, groups_y) = ((tiles_x + 3) >> 2, (tiles_y + 3) >> 2);
        let n_entries = (groups_x * groups_y * 16) as usize;
        if self.directory.len() == n_entries {
            for &t in &self.table_tiles {
                self.directory[t as usize] = 0;
            }
        } else {
            // Zeroed allocation: pages the cracks never reach are never touched.
            self.directory = alloc::vec![0; n_entries];
        }
        self.table_tiles.clear();
        self.tables.clear();
        self.cells.clear();
        self.chunks.clear();
        self.groups_x = groups_x;
        self.frame = Some(Frame {
            origin: lo - DVec2::splat(cell),
            inv_cell: 1.0 / cell,
            nx,
            ny,
        });
        cell
    }

    /// The cell geometry (after [`reset`](Self::reset)).
    #[inline]
    pub(crate) fn frame(&self) -> Frame {
        self.frame.expect("grid used before reset")
    }

    /// The memory in use.
    pub(crate) fn memory(&self) -> GridMemory {
        let f = self.frame();
        GridMemory {
            cells: (f.nx as u32, f.ny as u32),
            tiles: self.tables.len() / BLOCKS,
            bytes: self.directory.len() * 4
                + self.table_tiles.len() * 4
                + self.tables.len() * 4
                + self.cells.len() * 4
                + self.chunks.len() * 16,
        }
    }

    /// The pool index of cell `(cx, cy)`, allocating its tile's block table and its block's
    /// line on first touch. Stays valid until the next [`reset`](Self::reset).
    #[inline(always)]
    pub(crate) fn cell_index(&mut self, cx: i32, cy: i32) -> usize {
        self.locate(cx, cy).1
    }

    /// The block table of the tile of cell `(cx, cy)` and the cell's pool index (allocating
    /// both on first touch).
    #[inline(always)]
    pub(crate) fn locate(&mut self, cx: i32, cy: i32) -> (u32, usize) {
        let (tx, ty) = (cx >> TILE_SHIFT, cy >> TILE_SHIFT);
        let t =
            ((((ty >> 2) * self.groups_x + (tx >> 2)) << 4) | ((ty & 3) << 2) | (tx & 3)) as usize;
        let d = self.directory[t];
        let table = if d != 0 {
            d - 1
        } else {
            self.allocate_table(t)
        };
        (table, self.index_in(table, cx, cy))
    }

    /// The pool index of cell `(cx, cy)` of the tile whose block table is `table` (allocating
    /// the cell's line on first touch).
    #[inline(always)]
    pub(crate) fn index_in(&mut self, table: u32, cx: i32, cy: i32) -> usize {
        let (lx, ly) = (cx & TILE_MASK, cy & TILE_MASK);
        let block = (((ly >> 2) << (TILE_SHIFT - 2)) | (lx >> 2)) as usize;
        let entry = table as usize * BLOCKS + block;
        let mut line = self.tables[entry] as usize;
        if line == 0 {
            line = self.allocate_line();
            self.tables[entry] = line as u32;
        }
        (line - 1) * LINE + (((ly & 3) << 2) | (lx & 3)) as usize
    }

    #[cold]
    #[inline(never)]
    fn allocate_table(&mut self, t: usize) -> u32 {
        let table = (self.tables.len() / BLOCKS) as u32;
        self.tables.extend_from_slice(&[0; BLOCKS]);
        self.directory[t] = table + 1;
        self.table_tiles.push(t as u32);
        table
    }

    #[inline(always)]
    fn allocate_line(&mut self) -> usize {
        self.cells.extend_from_slice(&[0; LINE]);
        self.cells.len() / LINE
    }

    /// Marks cell `(cx, cy)` as crossed by edge `id` and returns what it held before:
    /// [`Occupants::None`] when empty or only `id`, otherwise the other occupants.
    #[cfg(test)]
    pub(crate) fn mark(&mut self, cx: i32, cy: i32, id: u32) -> Occupants {
        let i = self.cell_index(cx, cy);
        self.mark_at(i, id)
    }

    /// [`mark`](Self::mark) by pool index.
    #[inline(always)]
    pub(crate) fn mark_at(&mut self, i: usize, id: u32) -> Occupants {
        let v = self.cells[i];
        let me = id + 1;
        if v == 0 {
            self.cells[i] = me;
            Occupants::None
        } else if v == me {
            Occupants::None
        } else if v & OVERFLOW == 0 {
            let c = self.chunks.len() as u32;
            self.chunks.push([v, me, 0, 0]);
            self.cells[i] = OVERFLOW | c;
            Occupants::One(v - 1)
        } else {
            self.mark_overflow(v & !OVERFLOW, me);
            Occupants::Many(v & !OVERFLOW)
        }
    }

    fn mark_overflow(&mut self, mut c: u32, me: u32) {
        loop {
            let chunk = &mut self.chunks[c as usize];
            for slot in &mut chunk[..3] {
                if *slot == me {
                    return;
                }
                if *slot == 0 {
                    *slot = me;
                    return;
                }
            }
            if chunk[3] == 0 {
                let n = self.chunks.len() as u32;
                self.chunks[c as usize][3] = n + 1;
                self.chunks.push([me, 0, 0, 0]);
                return;
            }
            c = chunk[3] - 1;
        }
    }

    /// Whether cell `i` holds nothing but (maybe) edge `id`.
    #[inline(always)]
    pub(crate) fn is_plain(&self, i: usize, id: u32) -> bool {
        let v = self.cells[i];
        v == 0 || v == id + 1
    }

    /// What cell `i` holds besides edge `id`, without marking it.
    #[inline(always)]
    pub(crate) fn peek(&self, i: usize, id: u32) -> Occupants {
        let v = self.cells[i];
        if v == 0 || v == id + 1 {
            Occupants::None
        } else if v & OVERFLOW == 0 {
            Occupants::One(v - 1)
        } else {
            Occupants::Many(v & !OVERFLOW)
        }
    }

    /// Calls `f` with every edge id in overflow list `c`.
    #[inline]
    pub(crate) fn for_each_in(&self, mut c: u32, mut f: impl FnMut(u32)) {
        loop {
            let chunk = &self.chunks[c as usize];
            for &slot in &chunk[..3] {
                if slot != 0 {
                    f(slot - 1);
                }
            }
            if chunk[3] == 0 {
                return;
            }
            c = chunk[3] - 1;
        }
    }

    /// The edge ids in cell `(cx, cy)`, for tests.
    #[cfg(test)]
    pub(crate) fn occupants(&mut self, cx: i32, cy: i32) -> Vec<u32> {
        let i = self.cell_index(cx, cy);
        let v = self.cells[i];
        let mut out = Vec::new();
        if v == 0 {
        } else if v & OVERFLOW == 0 {
            out.push(v - 1);
        } else {
            self.for_each_in(v & !OVERFLOW, |id| out.push(id));
        }
        out
    }
}

/// What a cell held before [`Grid::mark`].
#[derive(Debug, Clone, Copy)]
pub(crate) enum Occupants {
    /// Nothing but (maybe) the marking edge.
    None,
    /// One other edge.
    One(u32),
    /// An overflow list (which may include the marking edge).
    Many(u32),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_through_a_corner_visits_both_side_cells() {
        let mut g = Grid::default();
        // Cells of 1 m over [0, 10]², origin at (-1, -1) (the one-cell margin).
        g.reset(DVec2::ZERO, DVec2::splat(10.0), 10);
        let frame = g.frame();
        let dir = DVec2::ONE.normalize();
        // From the middle of cell (1, 1) through the corners at (2, 2) and (3, 3).
        let mut tr = Tracer::new(&frame, DVec2::splat(0.5), dir);
        (tr.table, tr.cell) = g.locate(tr.cx, tr.cy);
        let mut cells = vec![(tr.cx, tr.cy)];
        let len = 2.0 * core::f64::consts::SQRT_2;
        loop {
            match tr.walk_until(len, 0.0, f64::INFINITY, &frame, &mut g, 0) {
                Walk::Corner => {
                    let side = [(tr.cx + tr.sx, tr.cy), (tr.cx, tr.cy + tr.sy)];
                    let entered = tr.cross_corner(&frame, &mut g);
                    assert!(entered.iter().all(Option::is_some), "{entered:?}");
                    cells.extend(side);
                    cells.push((tr.cx, tr.cy));
                }
                Walk::Reached => break,
                other => panic!("{other:?}"),
            }
        }
        assert_eq!(
            cells,
            [(1, 1), (2, 1), (1, 2), (2, 2), (3, 2), (2, 3), (3, 3)]
        );
        // A plain walk marks every cell it enters.
        let mut tr = Tracer::new(&frame, DVec2::new(0.5, 0.25), DVec2::X);
        (tr.table, tr.cell) = g.locate(tr.cx, tr.cy);
        assert!(matches!(
            tr.walk_until(3.0, 0.0, f64::INFINITY, &frame, &mut g, 5),
            Walk::Reached
        ));
        for cx in 2..=4 {
            assert_eq!(g.occupants(cx, 1), [5], "cell ({cx}, 1)");
        }
        assert!(g.occupants(5, 1).is_empty());
    }

    #[test]
    fn cells_remember_every_edge() {
        let mut g = Grid::default();
        g.reset(DVec2::ZERO, DVec2::ONE, 64);
        assert!(matches!(g.mark(3, 3, 7), Occupants::None));
        assert!(matches!(g.mark(3, 3, 7), Occupants::None));
        assert!(matches!(g.mark(3, 3, 9), Occupants::One(7)));
        for id in 10..20 {
            assert!(matches!(g.mark(3, 3, id), Occupants::Many(_)));
        }
        let mut all = g.occupants(3, 3);
        all.sort_unstable();
        assert_eq!(all, [7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]);
        assert_eq!(g.memory().tiles, 1);
        g.reset(DVec2::ZERO, DVec2::ONE, 64);
        assert!(g.occupants(3, 3).is_empty());
    }
}
