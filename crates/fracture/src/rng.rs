//! The named, portable random number generator behind every stochastic choice.
//!
//! Patterns must be reproducible from a `u64` seed on every platform and every release, so the
//! generator is fixed by name: **PCG32** (O'Neill's `pcg32`, a 64-bit LCG with the XSH-RR output
//! permutation, multiplier `6364136223846793005`) as implemented by [`rand_pcg::Pcg32`]. It is
//! seeded with `Pcg32::new(seed, 0x0a02_bdbf_7bb3_c0a7)`, the PCG reference stream constant, so
//! the state sequence follows the reference implementation exactly.
//!
//! Floats are drawn from 53 random bits (`u64 >> 11` times 2⁻⁵³), which is exact in IEEE-754
//! double precision and therefore identical everywhere. The order in which the growth draws
//! numbers is part of the pattern's definition and is documented in [`crate::growth`].

use rand_core::Rng as _;
use rand_pcg::Pcg32;

/// The PCG stream (increment selector) used for every pattern: the PCG reference constant.
pub(crate) const STREAM: u64 = 0x0a02_bdbf_7bb3_c0a7;

/// A thin wrapper around [`Pcg32`] with the few draws the growth needs.
#[derive(Debug, Clone)]
pub(crate) struct PatternRng(Pcg32);

impl PatternRng {
    /// The generator for `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Self(Pcg32::new(seed, STREAM))
    }

    /// A uniform float in `[0, 1)` with 53 random bits.
    #[inline]
    pub(crate) fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform float in `[-half, half)`.
    #[inline]
    pub(crate) fn symmetric(&mut self, half: f64) -> f64 {
        (2.0 * self.unit() - 1.0) * half
    }

    /// A fair coin.
    #[inline]
    pub(crate) fn coin(&mut self) -> bool {
        self.0.next_u32() & 1 == 1
    }

    /// A uniform integer in `0..n` (`n > 0`), by Lemire's multiply-shift (the tiny bias of at
    /// most `n / 2³²` is irrelevant here and keeps the draw count fixed at one).
    #[inline]
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((u64::from(self.0.next_u32()) * n as u64) >> 32) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of the PCG reference `pcg32` for `pcg32_srandom(42, 54)`, from
    /// O'Neill's `pcg32-demo` output: an independent check that the generator is the named one.
    #[test]
    fn matches_pcg32_reference_stream() {
        let mut rng = Pcg32::new(42, 54);
        let got: [u32; 6] = core::array::from_fn(|_| rng.next_u32());
        assert_eq!(
            got,
            [
                0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e
            ]
        );
    }

    #[test]
    fn unit_is_in_range_and_deterministic() {
        let mut a = PatternRng::new(7);
        let mut b = PatternRng::new(7);
        for _ in 0..1000 {
            let x = a.unit();
            assert!((0.0..1.0).contains(&x));
            assert_eq!(x.to_bits(), b.unit().to_bits());
        }
    }
}
