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
//! share a marked cell, whichever is marked first. The cells are found row by row across the
//! segment's minor axis: within a row the cells form one run along the major axis, which is a
//! contiguous range of mask bits per block, so a long segment costs a few operations per row
//! and per block rather than per cell.

use alloc::vec::Vec;

use glam::DVec2;

use crate::math;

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
/// A segment marks every cell it passes within this many cells of: generous, since marking
/// an extra cell is harmless while missing one is not.
const TIE_CELLS: f64 = 1e-6;
/// Fixed-point scale of [`Grid::raster`] (32.32).
const FIXED_ONE: f64 = 4_294_967_296.0;
/// Steeper than this (u per unit of v) a segment is treated as parallel to its major axis
/// (keeps the fixed-point values far from overflow).
const MAX_FIXED_SLOPE: f64 = 1_048_576.0;

/// `ROW_RUNS[8·lo + hi]`: bits `lo..=hi` (0 where lo > hi), a run along one row of a block.
const ROW_RUNS: [u64; 64] = runs(1);
/// `COLUMN_RUNS[8·lo + hi]`: bits `8·lo ..= 8·hi` in steps of 8, a run along one column.
const COLUMN_RUNS: [u64; 64] = runs(8);

/// The shift of a run's bits for line `line` (0 to 15) of a band: its row (u is x) or
/// column (u is y) within the sub-block.
#[inline(always)]
fn line_shift<const SWAP: bool>(line: i32) -> i32 {
    if SWAP { line & 7 } else { 8 * (line & 7) }
}

/// The mask word of sub-block column `sc` along u (global, in 8-cell steps) and sub-block row
/// `row` (0 or 1) across it.
#[inline(always)]
fn word<const SWAP: bool>(sc: i32, row: i32) -> usize {
    (if SWAP {
        2 * (sc & 1) + row
    } else {
        2 * row + (sc & 1)
    }) as usize
}

const fn runs(stride: u32) -> [u64; 64] {
    let mut t = [0u64; 64];
    let mut lo = 0;
    while lo < 8 {
        let mut hi = lo;
        while hi < 8 {
            let mut b = lo;
            while b <= hi {
                t[lo * 8 + hi] |= 1u64 << (b as u32 * stride);
                b += 1;
            }
            hi += 1;
        }
        lo += 1;
    }
    t
}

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

/// `floor(x)` clamped to `[0, n − 1]` (NaN gives 0).
#[inline(always)]
fn cell_of(x: f64, n: i32) -> i32 {
    // Truncation is floor for the non-negative values left after the clamp.
    x.max(0.0).min(f64::from(n - 1)) as i32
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
            tiles: self.tables.len() / TILE_BLOCKS,
            bytes: self.directory.len() * 4
                + self.table_tiles.len() * 4
                + self.tables.len() * 4
                + self.entries.len() * core::mem::size_of::<Entry>(),
        }
    }

    /// Marks, with edge `id`, every cell that the segment from `p` to `q` (metres) passes
    /// through or within [`TIE_CELLS`] of, and appends to `found` the other edges already in
    /// those cells (an edge may be appended more than once). Cells outside the grid are
    /// skipped.
    pub(crate) fn mark_segment(&mut self, p: DVec2, q: DVec2, id: u32, found: &mut Vec<u32>) {
        let f = self.frame();
        let a = (p - f.origin) * f.inv_cell;
        let b = (q - f.origin) * f.inv_cell;
        let d = b - a;
        if d.x.abs() >= d.y.abs() {
            self.raster::<false>([a.x, a.y, b.x, b.y], [f.nx, f.ny], id, found);
        } else {
            self.raster::<true>([a.y, a.x, b.y, b.x], [f.ny, f.nx], id, found);
        }
    }

    /// [`mark_segment`](Self::mark_segment) in (major, minor) cell coordinates: `[u0, v0, u1,
    /// v1]` with |u1 − u0| ≥ |v1 − v0|, `n` = cells along (u, v). `SWAP`: u is y.
    ///
    /// The segment's cells are taken *line by line* across its minor axis: line `r` (a row of
    /// cells when u is x, a column when u is y) is crossed, with the margin E, over
    /// u ∈ [ua, ua + span], and its cells from floor(ua − E) to floor(ua + span + E) form one
    /// run. Successive lines come in the order of increasing u, so their runs move along the
    /// segment by whole blocks: two block masks (the current block along u and the one before
    /// it) collect the runs of the current band of 16 lines, and are handed to
    /// [`flush`](Self::flush) when the band or the block changes. ua steps by a constant per
    /// line in 32.32 fixed point, restarted from the exact value in every band (so its error
    /// stays below 1e-8 cells, far inside E).
    #[inline(always)]
    fn raster<const SWAP: bool>(
        &mut self,
        s: [f64; 4],
        n: [i32; 2],
        id: u32,
        found: &mut Vec<u32>,
    ) {
        const E: f64 = TIE_CELLS;
        let [u0, v0, u1, v1] = if s[0] <= s[2] {
            s
        } else {
            [s[2], s[3], s[0], s[1]]
        };
        let rising = v1 >= v0;
        let (v_lo, v_hi) = if rising { (v0, v1) } else { (v1, v0) };
        let (nu, nv) = (f64::from(n[0]), f64::from(n[1]));
        // Nothing inside the grid (also catches NaN coordinates).
        if !(u1 + E >= 0.0 && u0 - E < nu && v_hi + E >= 0.0 && v_lo - E < nv) {
            return;
        }
        let (r0, r1) = (cell_of(v_lo - E, n[1]), cell_of(v_hi + E, n[1]));
        let (c_lo, c_hi) = (cell_of(u0 - E, n[0]), cell_of(u1 + E, n[0]));
        // u per unit of v (at least 1, since u is the major axis).
        let w = ((u1 - u0) / (v1 - v0)).abs();
        let count = r1 - r0;
        if w.is_nan() || w > MAX_FIXED_SLOPE {
            // Parallel to u, or nearly: every line's run is the whole u range.
            for r in r0..=r1 {
                self.mark_run::<SWAP>(r >> BLOCK_SHIFT, r & 15, c_lo, c_hi, id, found);
            }
            return;
        }
        // Line k (the k-th in the order of increasing u) is entered at ua = base + k·w.
        let base = if rising {
            u0 + (f64::from(r0) - E - v0) * w
        } else {
            u0 + (v0 - f64::from(r1) - 1.0 - E) * w
        };
        let fixed = |x: f64| (x * FIXED_ONE) as i64;
        let step = fixed(w);
        let span = fixed((1.0 + 2.0 * E) * w + 2.0 * E);
        let runs = if SWAP { &COLUMN_RUNS } else { &ROW_RUNS };
        let mut k = 0;
        // Band by band (16 lines), each started from the exact ua in fixed point.
        while k <= count {
            let r = if rising { r0 + k } else { r1 - k };
            let band = r >> BLOCK_SHIFT;
            let in_band = if rising { 15 - (r & 15) } else { r & 15 }.min(count - k) + 1;
            let mut u = fixed(base + f64::from(k) * w - E);
            k += in_band;
            let mut ly = r & 15;
            let dly = if rising { 1 } else { -1 };
            let mut b_cur = i32::MIN;
            let (mut cur, mut prev) = ([0u64; 4], [0u64; 4]);
            for _ in 0..in_band {
                let lo = ((u >> 32) as i32).max(c_lo);
                let hi = (((u + span) >> 32) as i32).min(c_hi);
                u += step;
                let line = ly;
                ly += dly;
                if lo > hi {
                    continue;
                }
                if hi - lo >= 8 {
                    self.mark_run::<SWAP>(band, line, lo, hi, id, found);
                    continue;
                }
                let (sl, sh) = (lo >> 3, hi >> 3);
                let bh = sh >> 1;
                if bh != b_cur {
                    // Along the segment, a new block: hand over the one before the current.
                    if bh == b_cur + 1 {
                        self.flush2::<SWAP>(band, b_cur, &[0; 4], &prev, id, found);
                        prev = cur;
                    } else {
                        self.flush2::<SWAP>(band, b_cur, &cur, &prev, id, found);
                        prev = [0; 4];
                    }
                    cur = [0; 4];
                    b_cur = bh;
                }
                let (shift, row) = (line_shift::<SWAP>(line), line >> 3);
                let (l, h) = ((lo & 7) as usize, (hi & 7) as usize);
                if sl == sh {
                    cur[word::<SWAP>(sl, row)] |= runs[l * 8 + h] << shift;
                } else {
                    let a = runs[l * 8 + 7] << shift;
                    if sl >> 1 == bh {
                        cur[word::<SWAP>(sl, row)] |= a;
                    } else {
                        prev[word::<SWAP>(sl, row)] |= a;
                    }
                    cur[word::<SWAP>(sh, row)] |= runs[h] << shift;
                }
            }
            self.flush2::<SWAP>(band, b_cur, &cur, &prev, id, found);
        }
    }

    /// Flushes the two block masks of [`raster`](Self::raster): `cur` of block `b_cur` along u
    /// and `prev` of the block before it, in the band of lines `band`.
    #[inline(always)]
    fn flush2<const SWAP: bool>(
        &mut self,
        band: i32,
        b_cur: i32,
        cur: &Mask,
        prev: &Mask,
        id: u32,
        found: &mut Vec<u32>,
    ) {
        let key = |b: i32| if SWAP { (band, b) } else { (b, band) };
        if *prev != [0; 4] {
            self.flush(key(b_cur - 1), prev, id, found);
        }
        if *cur != [0; 4] {
            self.flush(key(b_cur), cur, id, found);
        }
    }

    /// Marks the run of cells `lo..=hi` along u (any length) on line `line` (0 to 15) of band
    /// `band`, block by block.
    #[cold]
    #[inline(never)]
    fn mark_run<const SWAP: bool>(
        &mut self,
        band: i32,
        line: i32,
        lo: i32,
        hi: i32,
        id: u32,
        found: &mut Vec<u32>,
    ) {
        let runs = if SWAP { &COLUMN_RUNS } else { &ROW_RUNS };
        let (shift, row) = (line_shift::<SWAP>(line), line >> 3);
        let mut c = lo;
        while c <= hi {
            let b = c >> BLOCK_SHIFT;
            let block_end = hi.min((b << BLOCK_SHIFT) | 15);
            let mut m = [0u64; 4];
            while c <= block_end {
                let sc = c >> 3;
                let end = block_end.min((sc << 3) | 7);
                m[word::<SWAP>(sc, row)] |= runs[((c & 7) * 8 + (end & 7)) as usize] << shift;
                c = end + 1;
            }
            self.flush(if SWAP { (band, b) } else { (b, band) }, &m, id, found);
        }
    }

    /// Adds the cells `bits` of block `(bx, by)` to edge `id`'s entry there (creating it) and
    /// appends the other edges sharing any of those cells to `found`.
    #[inline(never)]
    fn flush(&mut self, (bx, by): (i32, i32), bits: &Mask, id: u32, found: &mut Vec<u32>) {
        let t = ((by >> TILE_SHIFT) * self.tiles_x + (bx >> TILE_SHIFT)) as usize;
        let d = self.directory[t];
        let table = if d != 0 {
            d - 1
        } else {
            self.allocate_table(t)
        };
        let slot = table as usize * TILE_BLOCKS + (((by & 7) << TILE_SHIFT) | (bx & 7)) as usize;
        let head = self.tables[slot];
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
        if !mine {
            self.entries.push(Entry {
                mask: *bits,
                id,
                next: head,
            });
            self.tables[slot] = self.entries.len() as u32;
        }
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
            g.mark_segment(DVec2::new(3.2, 3.5), DVec2::new(3.7, 3.5), id, &mut found);
        }
        let mut all = g.occupants(4, 4);
        all.sort_unstable();
        assert_eq!(all, (0..12).collect::<Vec<_>>());
        assert_eq!(found.len(), 66, "each new edge reports every earlier one");
        assert_eq!(g.memory().tiles, 1);
        // Outside the grid: nothing marked, nothing found.
        found.clear();
        g.mark_segment(
            DVec2::new(-5.0, -5.0),
            DVec2::new(-3.0, 30.0),
            20,
            &mut found,
        );
        assert!(found.is_empty());
        g.reset(DVec2::ZERO, DVec2::splat(20.0), 20);
        assert!(g.occupants(4, 4).is_empty());
        assert_eq!(g.memory().tiles, 0);
    }
}
