//! The sparse occupancy grid (the paper's "bit bucket" with pointers).
//!
//! Every cell an edge passes through holds that edge's id, so two edges sharing a cell name
//! each other at once. The grid has the resolution asked for
//! ([`FractureParams::grid_resolution`](crate::FractureParams::grid_resolution) cells along the
//! outline's longer side, plus a one-cell margin all round); how it stores its cells is what
//! makes it cheap.
//!
//! # Storage
//!
//! Cells are grouped in 16 × 16-cell *blocks*. A block holds a short chain of *entries*, one
//! per edge that passed through it: the edge's id and a 256-bit mask of the block's cells it
//! passed through (four 64-bit words, one per 8 × 8 sub-block; bit `8·y + x` of a word for the
//! cell at `(x, y)` within the sub-block). A cell's occupants are the ids of the entries whose
//! mask has its bit. A flat directory of 128 × 128-cell *tiles* (4 bytes per tile, allocated
//! zeroed so the operating system maps its pages only where cracks go) points to each touched
//! tile's table of 64 block heads, and the tables and entries are appended to two pools in the
//! order the cracks reach them. Memory therefore grows with the length of crack drawn, not with
//! the grid's area: 40 bytes per block an edge crosses plus 256 bytes per tile touched; an
//! 8192² grid costs a 16 KiB directory and a few MiB, never the 256 MiB of a dense `u32`
//! array. The pools and the directory are kept between runs by
//! [`Fracturer`](crate::Fracturer); a reset clears exactly the directory entries in use.
//!
//! # Marking
//!
//! Marking a segment sets every cell it passes through or within a millionth of a
//! cell of (so that floating-point ties at cell sides and corners never lose a cell), and
//! reports the other edges it finds in those cells. Two segments that cross therefore always
//! share a marked cell, whichever is marked first.
//!
//! The cells are found *line by line* across the segment's minor axis (rows when it runs
//! nearer x, columns when nearer y): within a line they form one run along the major axis,
//! from floor(u − E) to floor(u + span + E) with u stepped in 32.32 fixed point. The lines of
//! one band of 16 (a row of blocks) write their runs into a small accumulator of mask words,
//! one per 8-cell sub-block along the segment and half band: a run of up to 16 cells is one
//! table look-up and two writes (a byte per sub-block for rows, a bit per byte for columns),
//! longer runs (within a few degrees of an axis) a write per sub-block. Then each block the
//! band crossed becomes one entry update: a block's first edge is appended at once, later ones
//! walk the block's chain, which is where the other edges in the same cells are found. Lines
//! that stay inside the segment's cell range along u skip the clamping to it; segments longer
//! than 240 cells along their major axis are marked in pieces that share their ends, so a
//! band's runs always fit the accumulator. So a segment costs about 30 instructions a line
//! and 70 a block it crosses (at 2048², about 74,000 lines and 19,600 blocks per bench
//! pattern).

use alloc::vec::Vec;

use glam::DVec2;

use crate::math;

mod raster;

use raster::{ACC_BYTES, PIECE_CELLS, acc_word};

/// log2 of the block side in cells (a block is 2 × 2 sub-blocks of 8 × 8 cells, one 64-bit
/// word of its mask each).
const BLOCK_SHIFT: i32 = 4;
/// A block's cells: word `2·sy + sx` for sub-block (sx, sy), bit `8·y + x` for the cell at
/// (x, y) within it.
type Mask = [u64; 4];
/// log2 of the tile side in blocks.
const TILE_SHIFT: i32 = 3;
/// Blocks in a tile.
const TILE_BLOCKS: usize = 1 << (2 * TILE_SHIFT);

/// The cell geometry of a grid: where it is and how fine.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    origin: DVec2,
    inv_cell: f64,
    nx: i32,
    ny: i32,
}

/// One edge's cells in one block: its id, the mask of the block's cells it passed through, and
/// the next entry of the block's chain (pool index + 1, 0 at the end).
#[derive(Debug, Clone, Copy)]
struct Entry {
    mask: Mask,
    id: u32,
    next: u32,
}

/// The blocks one band of lines crossed: `count` blocks along u from block `first`, in the
/// band (row of blocks across u) `band`.
#[derive(Debug, Clone, Copy)]
struct BandBlocks {
    band: i32,
    first: i32,
    count: i32,
}

/// The sparse grid of edge ids.
#[derive(Debug, Default)]
pub(crate) struct Grid {
    frame: Option<Frame>,
    /// Tiles along x.
    tiles_x: i32,
    /// One entry per tile: table index + 1, 0 where untouched.
    directory: Vec<u32>,
    /// The directory entry of each table, to reset exactly the entries in use.
    table_tiles: Vec<u32>,
    /// Block heads, 64 per tile in use: entry index + 1, 0 where no edge passed.
    tables: Vec<u32>,
    /// Block entries.
    entries: Vec<Entry>,
    /// The band accumulator of [`raster`](Self::raster) ([`ACC_BYTES`] bytes, zero between
    /// bands).
    acc: Vec<u8>,
}

/// What a grid costs in memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GridMemory {
    /// Cells along x and y, including the one-cell margin on every side.
    pub cells: (u32, u32),
    /// 128 × 128-cell tiles the cracks touched (each has a 256-byte table of block heads).
    pub tiles: usize,
    /// Bytes in use: the tile directory, the block tables and the block entries (40 bytes
    /// per edge per 16 × 16-cell block it crossed).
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
        let span = BLOCK_SHIFT + TILE_SHIFT;
        let tiles_x = (nx + (1 << span) - 1) >> span;
        let tiles_y = (ny + (1 << span) - 1) >> span;
        let n_entries = (tiles_x * tiles_y) as usize;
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
        self.entries.clear();
        self.tiles_x = tiles_x;
        // Zero already (every band clears what it wrote): sized once.
        self.acc.resize(ACC_BYTES, 0);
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
        let Some(f) = self.frame else {
            return GridMemory::default();
        };
        GridMemory {
            cells: (f.nx as u32, f.ny as u32),
            tiles: self.tables.len() / TILE_BLOCKS,
            bytes: self.directory.len() * 4
                + self.table_tiles.len() * 4
                + self.tables.len() * 4
                + self.entries.len() * core::mem::size_of::<Entry>(),
        }
    }

    /// Marks, with edge `id`, every cell that the segment from `p` to `q` (metres) passes
    /// through or within [`TIE_CELLS`](raster::TIE_CELLS) of, and appends to `found` the other edges already in
    /// those cells (an edge may be appended more than once). Cells outside the grid are
    /// skipped; returns whether any cell was inside it.
    pub(crate) fn mark_segment(
        &mut self,
        p: DVec2,
        q: DVec2,
        id: u32,
        found: &mut Vec<u32>,
    ) -> bool {
        let f = self.frame();
        let mut a = (p - f.origin) * f.inv_cell;
        let mut b = (q - f.origin) * f.inv_cell;
        let mut d = b - a;
        let mut major = d.x.abs().max(d.y.abs());
        // A segment far longer than the grid (a crack length of many panes) is first clipped
        // to the grid and a margin: its pieces must stay within `PIECE_CELLS` each.
        if major > 2.0 * f64::from(f.nx + f.ny) + 2.0 * PIECE_CELLS {
            let Some((c, e)) = clip(a, b, f64::from(f.nx), f64::from(f.ny), 2.0) else {
                return false;
            };
            (a, b) = (c, e);
            d = b - a;
            major = d.x.abs().max(d.y.abs());
        }
        // Long segments in pieces that share their ends (NaN makes one piece).
        let pieces = if major > PIECE_CELLS {
            math::ceil(major / PIECE_CELLS).min(f64::from(1u32 << 20)) as u32
        } else {
            1
        };
        let mut start = a;
        let mut inside = false;
        for i in 1..=pieces {
            let end = if i == pieces {
                b
            } else {
                a + d * (f64::from(i) / f64::from(pieces))
            };
            inside |= self.mark_cells(start, end, f, id, found);
            start = end;
        }
        inside
    }

    /// [`mark_segment`](Self::mark_segment) in cell coordinates, for at most [`PIECE_CELLS`]
    /// along the major axis.
    #[inline(always)]
    fn mark_cells(&mut self, a: DVec2, b: DVec2, f: Frame, id: u32, found: &mut Vec<u32>) -> bool {
        let d = b - a;
        if d.x.abs() >= d.y.abs() {
            self.raster::<false>([a.x, a.y, b.x, b.y], [f.nx, f.ny], id, found)
        } else {
            self.raster::<true>([a.y, a.x, b.y, b.x], [f.ny, f.nx], id, found)
        }
    }

    /// Hands the accumulator's blocks of `span` to their entries ([`add`](Self::add)), and
    /// clears them; `tiles` is the last tile looked up and its table.
    #[inline(always)]
    fn flush_band<const SWAP: bool>(
        &mut self,
        acc: &mut [u8; ACC_BYTES],
        span: BandBlocks,
        tiles: &mut (usize, usize),
        id: u32,
        found: &mut Vec<u32>,
    ) {
        let BandBlocks {
            band,
            first: b0,
            count: blocks,
        } = span;
        let (mut tile, mut table) = *tiles;
        for b in 0..blocks {
            let i = (32 * b as usize) & (ACC_BYTES - 32);
            // Accumulator words are (sub-block along u, half band); mask words are
            // (sub-block row, sub-block column).
            let a = [
                acc_word(acc, i),
                acc_word(acc, i + 8),
                acc_word(acc, i + 16),
                acc_word(acc, i + 24),
            ];
            acc[i..i + 32].fill(0);
            if a[0] | a[1] | a[2] | a[3] == 0 {
                continue;
            }
            let m = if SWAP { a } else { [a[0], a[2], a[1], a[3]] };
            let (bx, by) = if SWAP { (band, b0 + b) } else { (b0 + b, band) };
            let t = ((by >> TILE_SHIFT) * self.tiles_x + (bx >> TILE_SHIFT)) as usize;
            if t != tile {
                tile = t;
                table = match self.directory[t] {
                    0 => self.allocate_table(t),
                    d => d - 1,
                } as usize;
            }
            let slot = table * TILE_BLOCKS + (((by & 7) << TILE_SHIFT) | (bx & 7)) as usize;
            self.add(slot, m, id, found);
        }
        *tiles = (tile, table);
    }

    /// Adds the cells `bits` of the block at `slot` of the tables to edge `id`'s entry there
    /// (creating it) and appends the other edges sharing any of those cells to `found`.
    #[inline(always)]
    fn add(&mut self, slot: usize, bits: Mask, id: u32, found: &mut Vec<u32>) {
        let head = self.tables[slot];
        // An empty block (most blocks of a fine grid) has no chain to walk.
        if head == 0 {
            self.push_entry(slot, bits, id, 0);
        } else if !self.walk(head, &bits, id, found) {
            self.push_entry(slot, bits, id, head);
        }
    }

    /// Puts a new entry for edge `id` with cells `bits` at the head of the chain at `slot`
    /// (which starts at `head`).
    #[inline(always)]
    fn push_entry(&mut self, slot: usize, bits: Mask, id: u32, head: u32) {
        self.entries.push(Entry {
            mask: bits,
            id,
            next: head,
        });
        self.tables[slot] = self.entries.len() as u32;
    }

    /// Walks the chain from entry `head`: ORs `bits` into edge `id`'s entry and appends the
    /// other edges sharing any of those cells to `found`. Returns whether `id` had an entry.
    #[inline(always)]
    fn walk(&mut self, head: u32, bits: &Mask, id: u32, found: &mut Vec<u32>) -> bool {
        let mut i = head;
        let mut mine = false;
        while i != 0 {
            let e = &mut self.entries[i as usize - 1];
            if e.id == id {
                for (m, b) in e.mask.iter_mut().zip(bits) {
                    *m |= b;
                }
                mine = true;
            } else if (e.mask[0] & bits[0])
                | (e.mask[1] & bits[1])
                | (e.mask[2] & bits[2])
                | (e.mask[3] & bits[3])
                != 0
            {
                found.push(e.id);
            }
            i = e.next;
        }
        mine
    }

    #[cold]
    #[inline(never)]
    fn allocate_table(&mut self, t: usize) -> u32 {
        let table = (self.tables.len() / TILE_BLOCKS) as u32;
        self.tables.extend_from_slice(&[0; TILE_BLOCKS]);
        self.directory[t] = table + 1;
        self.table_tiles.push(t as u32);
        table
    }

    /// The edge ids in cell `(cx, cy)`, in no particular order.
    #[cfg(test)]
    pub(crate) fn occupants(&self, cx: i32, cy: i32) -> Vec<u32> {
        let (bx, by) = (cx >> BLOCK_SHIFT, cy >> BLOCK_SHIFT);
        let t = ((by >> TILE_SHIFT) * self.tiles_x + (bx >> TILE_SHIFT)) as usize;
        let mut out = Vec::new();
        let d = self.directory[t];
        if d == 0 {
            return out;
        }
        let slot = (d - 1) as usize * TILE_BLOCKS + (((by & 7) << TILE_SHIFT) | (bx & 7)) as usize;
        let word = (((cy >> 3) & 1) * 2 + ((cx >> 3) & 1)) as usize;
        let bit = 1u64 << (((cy & 7) << 3) | (cx & 7));
        let mut i = self.tables[slot];
        while i != 0 {
            let e = self.entries[i as usize - 1];
            if e.mask[word] & bit != 0 {
                out.push(e.id);
            }
            i = e.next;
        }
        out
    }
}

/// The part of the segment `a`–`b` inside `[-margin, nx + margin] × [-margin, ny + margin]`
/// (Liang–Barsky), or `None` where none is or a coordinate is not finite.
fn clip(a: DVec2, b: DVec2, nx: f64, ny: f64, margin: f64) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    if !(a.is_finite() && d.is_finite()) {
        return None;
    }
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x + margin),
        (d.x, nx + margin - a.x),
        (-d.y, a.y + margin),
        (d.y, ny + margin - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cells of a 1 m grid over [0, 20]² (origin at (−1, −1), the margin) that the segment
    /// [p, q] passes through, by dense sampling: every cell containing a sample, and both
    /// cells at a sample lying (to 1e-9) on a cell side.
    fn sampled(p: DVec2, q: DVec2) -> Vec<(i32, i32)> {
        let mut out = Vec::new();
        let n = 20_000;
        for k in 0..=n {
            let g = p + (q - p) * (f64::from(k) / f64::from(n)) + DVec2::ONE;
            for dx in [-1e-9, 0.0, 1e-9] {
                for dy in [-1e-9, 0.0, 1e-9] {
                    let c = ((g.x + dx).floor() as i32, (g.y + dy).floor() as i32);
                    if !out.contains(&c) {
                        out.push(c);
                    }
                }
            }
        }
        out
    }

    fn grid() -> Grid {
        let mut g = Grid::default();
        assert_eq!(g.reset(DVec2::ZERO, DVec2::splat(20.0), 20), 1.0);
        g
    }

    /// Whether the segment [p, q] meets the box [lo, hi] (Liang–Barsky clipping).
    fn meets(p: DVec2, q: DVec2, lo: DVec2, hi: DVec2) -> bool {
        let d = q - p;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (pk, dk, l, h) in [(p.x, d.x, lo.x, hi.x), (p.y, d.y, lo.y, hi.y)] {
            if dk == 0.0 {
                if pk < l || pk > h {
                    return false;
                }
                continue;
            }
            let (a, b) = ((l - pk) / dk, (h - pk) / dk);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        t0 <= t1
    }

    #[test]
    fn a_segment_marks_every_cell_it_touches_and_no_other() {
        let mut rng = crate::rng::PatternRng::new(7);
        for case in 0..400 {
            let mut g = grid();
            let mut pt = || DVec2::new(rng.unit() * 18.0 + 0.5, rng.unit() * 18.0 + 0.5);
            let (mut p, mut q) = (pt(), pt());
            // Axis-parallel, diagonal and corner-to-corner segments too (whole metres are
            // cell corners).
            match case % 5 {
                1 => q.y = p.y,
                2 => q.x = p.x,
                3 => q = p + DVec2::splat((q.x - p.x).abs().min(19.0 - p.x.max(p.y))),
                4 => (p, q) = (p.floor(), q.floor()),
                _ => {}
            }
            let mut found = Vec::new();
            g.mark_segment(p, q, 3, &mut found);
            assert!(found.is_empty());
            let want = sampled(p, q);
            for &(cx, cy) in &want {
                assert_eq!(g.occupants(cx, cy), [3], "{p} {q}: cell ({cx}, {cy})");
            }
            // Every marked cell is within 1e-5 cells of the segment.
            for cx in 0..22 {
                for cy in 0..22 {
                    let lo = DVec2::new(f64::from(cx), f64::from(cy)) - DVec2::ONE;
                    let near = meets(p, q, lo - 1e-5, lo + 1.0 + 1e-5);
                    let marked = !g.occupants(cx, cy).is_empty();
                    assert!(
                        near || !marked,
                        "{p} {q}: cell ({cx}, {cy}) marked, not touched"
                    );
                    // And every cell the segment really passes through (not only near a
                    // side) is marked.
                    let inside = meets(p, q, lo + 1e-7, lo + 1.0 - 1e-7);
                    assert!(marked || !inside, "{p} {q}: cell ({cx}, {cy}) missed");
                }
            }
        }
    }

    /// Cells marked by all edges together (with repeats).
    fn marked_cells(g: &Grid) -> u32 {
        g.entries
            .iter()
            .map(|e| e.mask.iter().map(|w| w.count_ones()).sum::<u32>())
            .sum()
    }

    #[test]
    fn long_and_near_axis_segments_mark_exactly_their_cells() {
        // 1 m cells over [0, 1000]²: segments of hundreds of cells (marked in pieces), within
        // a few degrees of an axis (long runs per line) and exactly along one.
        let mut rng = crate::rng::PatternRng::new(5);
        for case in 0..24 {
            let mut g = Grid::default();
            assert_eq!(g.reset(DVec2::ZERO, DVec2::splat(1000.0), 1000), 1.0);
            let p = DVec2::new(rng.unit() * 900.0 + 50.0, rng.unit() * 900.0 + 50.0);
            let len = 150.0 + rng.unit() * 600.0;
            let angle = match case % 3 {
                0 => rng.unit() * core::f64::consts::TAU,
                1 => f64::from(case % 4) * core::f64::consts::FRAC_PI_2 + rng.symmetric(0.05),
                _ => f64::from(case % 4) * core::f64::consts::FRAC_PI_2,
            };
            let q = (p + crate::geom::unit_at(angle) * len).clamp(DVec2::ZERO, DVec2::splat(999.5));
            let mut found = Vec::new();
            g.mark_segment(p, q, 9, &mut found);
            assert!(found.is_empty());
            // Cells near the segment: marked if it really passes through, not marked unless
            // within 1e-5 cells; and no marked cell anywhere else.
            let (lo, hi) = (
                p.min(q).floor().max(DVec2::ONE) - 1.0,
                p.max(q).floor() + 3.0,
            );
            let d = (q - p).normalize();
            let mut near_marked = 0;
            for cx in lo.x as i32..=hi.x as i32 {
                for cy in lo.y as i32..=hi.y as i32 {
                    let c = DVec2::new(f64::from(cx), f64::from(cy)) - DVec2::ONE;
                    if crate::geom::cross(d, c + 0.5 - p).abs() > 2.0 {
                        continue;
                    }
                    let marked = g.occupants(cx, cy) == [9];
                    let near = meets(p, q, c - 1e-5, c + 1.0 + 1e-5);
                    let inside = meets(p, q, c + 1e-7, c + 1.0 - 1e-7);
                    assert!(
                        near || !marked,
                        "{p} {q}: cell ({cx}, {cy}) marked, not touched"
                    );
                    assert!(marked || !inside, "{p} {q}: cell ({cx}, {cy}) missed");
                    near_marked += u32::from(marked);
                }
            }
            assert_eq!(
                marked_cells(&g),
                near_marked,
                "{p} {q}: cells marked far away"
            );
        }
    }

    #[test]
    fn crossing_segments_find_each_other() {
        let mut rng = crate::rng::PatternRng::new(11);
        let mut crossings = 0;
        for _ in 0..2000 {
            let mut pt = || DVec2::new(rng.unit() * 18.0, rng.unit() * 18.0);
            let (a, b, c, d) = (pt(), pt(), pt(), pt());
            let r = b - a;
            let s = d - c;
            let den = crate::geom::cross(r, s);
            let t = crate::geom::cross(c - a, s) / den;
            let u = crate::geom::cross(c - a, r) / den;
            if !((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)) {
                continue;
            }
            crossings += 1;
            let mut g = grid();
            let mut found = Vec::new();
            g.mark_segment(a, b, 1, &mut found);
            g.mark_segment(c, d, 2, &mut found);
            assert!(found.contains(&1), "{a} {b} × {c} {d}");
        }
        assert!(crossings > 300, "{crossings}");
        // Through a shared cell corner exactly.
        let mut g = grid();
        let mut found = Vec::new();
        g.mark_segment(DVec2::new(2.0, 2.0), DVec2::new(6.0, 6.0), 1, &mut found);
        g.mark_segment(DVec2::new(2.0, 6.0), DVec2::new(6.0, 2.0), 2, &mut found);
        assert_eq!(found.first(), Some(&1));
    }

    #[test]
    fn cells_remember_every_edge_and_reset_forgets() {
        let mut g = grid();
        let mut found = Vec::new();
        for id in 0..12 {
            assert!(g.mark_segment(DVec2::new(3.2, 3.5), DVec2::new(3.7, 3.5), id, &mut found));
        }
        let mut all = g.occupants(4, 4);
        all.sort_unstable();
        assert_eq!(all, (0..12).collect::<Vec<_>>());
        assert_eq!(found.len(), 66, "each new edge reports every earlier one");
        assert_eq!(g.memory().tiles, 1);
        // Outside the grid: nothing marked, nothing found.
        found.clear();
        let inside = g.mark_segment(
            DVec2::new(-5.0, -5.0),
            DVec2::new(-3.0, 30.0),
            20,
            &mut found,
        );
        assert!(!inside && found.is_empty());
        // Partly inside: it says so.
        assert!(g.mark_segment(DVec2::new(-5.0, 4.0), DVec2::new(0.5, 4.0), 21, &mut found));
        g.reset(DVec2::ZERO, DVec2::splat(20.0), 20);
        assert!(g.occupants(4, 4).is_empty());
        assert_eq!(g.memory().tiles, 0);
    }
}
