//! Marking a segment's cells, line by line (see the [module docs](super)): the fixed-point
//! line walk, the band accumulator and its look-up tables. The blocks a band crossed go to
//! the grid's storage ([`Grid::flush_band`](super::Grid)).

use alloc::vec::Vec;

use super::{BLOCK_SHIFT, BandBlocks, Grid};

/// A segment marks every cell it passes within this many cells of: generous, since marking
/// an extra cell is harmless while missing one is not.
pub(super) const TIE_CELLS: f64 = 1e-6;
/// Fixed-point scale of [`Grid::raster`] (32.32).
const FIXED_ONE: f64 = 4_294_967_296.0;
/// Steeper than this (u per unit of v) a segment is treated as parallel to its major axis
/// (keeps the fixed-point values far from overflow).
const MAX_FIXED_SLOPE: f64 = 1_048_576.0;
/// Longer segments (cells along the major axis) are marked in pieces of at most this length,
/// so that a band's runs fit the accumulator.
pub(super) const PIECE_CELLS: f64 = 240.0;
/// Bytes of the band accumulator of [`Grid::raster`]: a 64-bit mask word per 8-cell
/// sub-block along u and per half band (8 lines), for the `PIECE_CELLS + 2` cells of a piece
/// from the start of its first block and one more block, rounded up to a power of two.
pub(super) const ACC_BYTES: usize = 1024;
const _: () = assert!(16 * ((PIECE_CELLS as usize + 2 + 15) / 8 + 2) + 16 <= ACC_BYTES);

/// `RUN16[16·l + h]`: bits `l..=h` (0 where l > h) of a 16-bit window, the cells of a run
/// that starts `l` cells into an 8-cell sub-block and ends `h` cells after that sub-block's
/// start (within it or the next one).
const RUN16: [u16; 128] = {
    let mut t = [0u16; 128];
    let mut l = 0;
    while l < 8 {
        let mut h = l;
        while h < 16 {
            t[16 * l + h] = ((2u32 << h) - (1u32 << l)) as u16;
            h += 1;
        }
        l += 1;
    }
    t
};

/// `COLUMN16[i]`: the run `RUN16[i]` along a column instead, as the words of its two
/// sub-blocks (bit `8·k` for every bit `k` of each byte).
const COLUMN16: [[u64; 2]; 128] = {
    let mut t = [[0u64; 2]; 128];
    let mut i = 0;
    while i < 128 {
        t[i] = [
            SPREAD[(RUN16[i] & 0xff) as usize],
            SPREAD[(RUN16[i] >> 8) as usize],
        ];
        i += 1;
    }
    t
};

/// `SPREAD[b]`: bit `8·i` set for every bit `i` of `b` (a run along a row turned into the same
/// run along a column).
const SPREAD: [u64; 256] = {
    let mut t = [0u64; 256];
    let mut b = 0;
    while b < 256 {
        let mut i = 0;
        while i < 8 {
            if b & (1 << i) != 0 {
                t[b] |= 1u64 << (8 * i);
            }
            i += 1;
        }
        b += 1;
    }
    t
};

/// The accumulator word at byte offset `i` (a multiple of 8, below [`ACC_BYTES`]).
#[inline(always)]
pub(super) fn acc_word(acc: &[u8; ACC_BYTES], i: usize) -> u64 {
    let i = i & (ACC_BYTES - 8);
    let mut b = [0; 8];
    b.copy_from_slice(&acc[i..i + 8]);
    u64::from_le_bytes(b)
}

/// ORs `bits` into the accumulator word at byte offset `i` (a multiple of 8).
#[inline(always)]
fn acc_or(acc: &mut [u8; ACC_BYTES], i: usize, bits: u64) {
    let i = i & (ACC_BYTES - 8);
    let w = acc_word(acc, i) | bits;
    acc[i..i + 8].copy_from_slice(&w.to_le_bytes());
}

/// The line parameters of [`Grid::raster`], in 32.32 fixed point: u advances by `step` from
/// line to line and a line's run covers `span` after its start, clamped to cells
/// `c_lo..=c_hi`. Lines `free.0..=free.1` (counted from the first, in the order of increasing
/// u) lie within those cells and need no clamping.
struct Lines {
    step: i64,
    span: i64,
    c_lo: i32,
    c_hi: i32,
    free: (i32, i32),
}

/// Writes the runs of lines `from` to `to` (0 to 15, within one band; upwards if `RISING`)
/// into the accumulator, sub-blocks counted from cell `c0`; the first line starts at `u`.
/// Returns where the next line starts. Without `CLAMP` the lines must lie within
/// `c_lo..=c_hi`.
///
/// A run of up to 16 cells from the start of its first sub-block is one table look-up and
/// two writes: for rows (u is x) the line's byte in the words of its two sub-blocks, for
/// columns (u is y) its bit in every byte of them.
#[inline(always)]
fn band_runs<const SWAP: bool, const RISING: bool, const CLAMP: bool>(
    acc: &mut [u8; ACC_BYTES],
    lines: &Lines,
    mut u: i64,
    c0: i32,
    from: i32,
    to: i32,
) -> i64 {
    let Lines {
        step,
        span,
        c_lo,
        c_hi,
        ..
    } = *lines;
    let mut ly = from;
    loop {
        let (mut lo, mut hi) = ((u >> 32) as i32, ((u + span) >> 32) as i32);
        u += step;
        if CLAMP {
            (lo, hi) = (lo.max(c_lo), hi.min(c_hi));
        }
        if !CLAMP || lo <= hi {
            let start = lo & !7;
            let rel = hi - start;
            if rel > 15 {
                long_run::<SWAP>(acc, lo, hi, c0, ly);
            } else {
                let i = ((16 * (lo & 7) + rel) & 127) as usize;
                let off = 2 * (start - c0) as usize;
                if SWAP {
                    let off = off + 8 * (ly as usize >> 3);
                    let [a, b] = COLUMN16[i];
                    acc_or(acc, off, a << (ly & 7));
                    acc_or(acc, off + 16, b << (ly & 7));
                } else {
                    let m = RUN16[i];
                    let off = off + ly as usize;
                    acc[off & (ACC_BYTES - 1)] = m as u8;
                    acc[(off + 16) & (ACC_BYTES - 1)] = (m >> 8) as u8;
                }
            }
        }
        if ly == to {
            return u;
        }
        ly = if RISING { ly + 1 } else { ly - 1 };
    }
}

/// A run of more than 16 cells from the start of its first sub-block (near the major axis):
/// the line's bits in every sub-block from `lo`'s to `hi`'s, in the accumulator of
/// [`Grid::raster`] counted from cell `c0`.
#[cold]
#[inline(never)]
fn long_run<const SWAP: bool>(acc: &mut [u8; ACC_BYTES], lo: i32, hi: i32, c0: i32, line: i32) {
    let mut start = lo & !7;
    while start <= hi {
        let (l, h) = ((lo - start).max(0), (hi - start).min(7));
        let bits = RUN16[(16 * l + h) as usize] as u8;
        let off = 2 * (start - c0) as usize;
        if SWAP {
            acc_or(
                acc,
                off + 8 * (line as usize >> 3),
                SPREAD[usize::from(bits)] << (line & 7),
            );
        } else {
            acc[(off + line as usize) & (ACC_BYTES - 1)] = bits;
        }
        start += 8;
    }
}

/// `floor(x)` clamped to `[0, n − 1]` (NaN gives 0).
#[inline(always)]
fn cell_of(x: f64, n: i32) -> i32 {
    // Truncation is floor for the non-negative values left after the clamp.
    x.max(0.0).min(f64::from(n - 1)) as i32
}

impl Grid {
    /// [`mark_segment`](Self::mark_segment) in (major, minor) cell coordinates: `[u0, v0, u1,
    /// v1]` with |u1 − u0| ≥ |v1 − v0| and |u1 − u0| ≤ [`PIECE_CELLS`], `n` = cells along
    /// (u, v). `SWAP`: u is y.
    ///
    /// The segment's cells are taken *line by line* across its minor axis: line `r` (a row of
    /// cells when u is x, a column when u is y) is crossed, with the margin E, over
    /// u ∈ [ua, ua + span], and its cells from floor(ua − E) to floor(ua + span + E) form one
    /// run. The lines of one band of 16 (one row of blocks) write their runs into an
    /// accumulator of mask words ([`band_runs`]), then every block the band crossed is handed
    /// to [`flush_band`](Self::flush_band) once. ua steps by a constant per line in 32.32 fixed point:
    /// over the at most `PIECE_CELLS + 2` lines of a piece its error stays below 1e-7 cells,
    /// far inside E.
    #[inline(always)]
    pub(super) fn raster<const SWAP: bool>(
        &mut self,
        s: [f64; 4],
        n: [i32; 2],
        id: u32,
        found: &mut Vec<u32>,
    ) -> bool {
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
            return false;
        }
        let (r0, r1) = (cell_of(v_lo - E, n[1]), cell_of(v_hi + E, n[1]));
        let (c_lo, c_hi) = (cell_of(u0 - E, n[0]), cell_of(u1 + E, n[0]));
        // u per unit of v (at least 1, since u is the major axis).
        let w = ((u1 - u0) / (v1 - v0)).abs();
        let fixed = |x: f64| (x * FIXED_ONE) as i64;
        // The first line (in the order of increasing u) is entered at ua, and each next one w
        // further on; a line's run is [ua − E, ua + span] before clamping to [c_lo, c_hi].
        // Parallel to u, or nearly, every line's run is the whole u range.
        let (u, step, span) = if w.is_nan() || w > MAX_FIXED_SLOPE {
            (i64::from(c_lo) << 32, 0, i64::from(c_hi - c_lo) << 32)
        } else {
            let ua = if rising {
                u0 + (f64::from(r0) - E - v0) * w
            } else {
                u0 + (v0 - f64::from(r1) - 1.0 - E) * w
            };
            (
                fixed(ua - E),
                fixed(w),
                fixed((1.0 + 2.0 * E) * w + 2.0 * E),
            )
        };
        // Lines k with c_lo ≤ floor(u_k) and floor(u_k + span) ≤ c_hi, u_k = u + k·step.
        let count = r1 - r0;
        let free = if step == 0 {
            // Parallel: every line's run is exactly c_lo..=c_hi.
            (0, count)
        } else {
            let (lo_bound, hi_bound) = (i64::from(c_lo) << 32, (i64::from(c_hi) + 1) << 32);
            let first = (lo_bound - u + step - 1).div_euclid(step).max(0);
            let last = (hi_bound - span - u - 1)
                .div_euclid(step)
                .min(i64::from(count));
            (first.min(i64::from(count) + 1) as i32, last.max(-1) as i32)
        };
        let line = Lines {
            step,
            span,
            c_lo,
            c_hi,
            free,
        };
        let mut acc_vec = core::mem::take(&mut self.acc);
        let acc: &mut [u8; ACC_BYTES] = (&mut acc_vec[..])
            .try_into()
            .expect("accumulator sized at reset");
        if rising {
            self.bands::<SWAP, true>(acc, &line, u, (r0, r1), id, found);
        } else {
            self.bands::<SWAP, false>(acc, &line, u, (r1, r0), id, found);
        }
        self.acc = acc_vec;
        true
    }

    /// The bands of lines `rows.0` to `rows.1` (upwards if `RISING`) of
    /// [`raster`](Self::raster), the first line starting at `u`: each band's runs into the
    /// accumulator ([`band_runs`]), then its blocks to the grid
    /// ([`flush_band`](Self::flush_band)).
    #[inline(never)]
    fn bands<const SWAP: bool, const RISING: bool>(
        &mut self,
        acc: &mut [u8; ACC_BYTES],
        lines: &Lines,
        mut u: i64,
        rows: (i32, i32),
        id: u32,
        found: &mut Vec<u32>,
    ) {
        let (mut r, last) = rows;
        let mut k = 0;
        // The tile the last block was in, and its table (consecutive bands share tiles).
        let mut tile = (usize::MAX, 0);
        loop {
            let band = r >> BLOCK_SHIFT;
            let end = if RISING {
                (r | 15).min(last)
            } else {
                (r & !15).max(last)
            };
            // Runs only move on along u: the band's sub-blocks are counted from the block
            // of its first run.
            let c0 = ((u >> 32) as i32).max(lines.c_lo) & !15;
            // The band's lines k..=k_end, those outside `free` clamped.
            let (ly0, ly1) = (r & 15, end & 15);
            let k_end = k + (ly1 - ly0).abs();
            let (f0, f1) = (lines.free.0.max(k), lines.free.1.min(k_end));
            let ly_at = |j: i32| if RISING { ly0 + (j - k) } else { ly0 - (j - k) };
            if f0 > f1 {
                u = band_runs::<SWAP, RISING, true>(acc, lines, u, c0, ly0, ly1);
            } else {
                if f0 > k {
                    u = band_runs::<SWAP, RISING, true>(acc, lines, u, c0, ly0, ly_at(f0 - 1));
                }
                u = band_runs::<SWAP, RISING, false>(acc, lines, u, c0, ly_at(f0), ly_at(f1));
                if f1 < k_end {
                    u = band_runs::<SWAP, RISING, true>(acc, lines, u, c0, ly_at(f1 + 1), ly1);
                }
            }
            k = k_end + 1;
            // Every block of the band from the first run's to the last's (runs end in
            // order along u too).
            let last_hi = (((u - lines.step + lines.span) >> 32) as i32).min(lines.c_hi);
            let blocks = ((last_hi - c0) >> BLOCK_SHIFT) + 1;
            let span = BandBlocks {
                band,
                first: c0 >> BLOCK_SHIFT,
                count: blocks,
            };
            self.flush_band::<SWAP>(acc, span, &mut tile, id, found);
            if end == last {
                return;
            }
            r = if RISING { end + 1 } else { end - 1 };
        }
    }
}
