//! Golden digest of a whole fracture scenario: the same seed must give bit-identical cracks
//! and fragments on every platform and every release.
//!
//! This is a regression guard, not a correctness test: the digest was computed once from this
//! code and committed. Correctness is tested independently (closed-form cuts and the paper's
//! qualitative results in `fracture_scenarios.rs`, the fragment invariants as property tests in
//! `crates/fracture/tests/invariants.rs`). If a deliberate change to the growth (for example a
//! new draw order) changes the digest, update it in the same commit and say why.

use fracture::{ForkChoice, FractureParams, Fracturer, Outline};
use glam::DVec2;
use test_support::Fnv1a;

/// FNV-1a, 64-bit: a tiny, fully specified hash (no std `Hasher`, whose output may change).
struct Fnv(Fnv1a);

impl Fnv {
    fn new() -> Self {
        Self(Fnv1a::new())
    }
    fn bytes(&mut self, b: &[u8]) {
        self.0.write(b);
    }
    fn f64(&mut self, v: f64) {
        self.0.write_f64(v);
    }
    fn point(&mut self, p: DVec2) {
        self.f64(p.x);
        self.f64(p.y);
    }
}

fn digest(params: &FractureParams, outline: &Outline) -> (u64, usize, usize) {
    let mut engine = Fracturer::new();
    let pattern = engine.grow(outline, params).unwrap();
    let fragments = engine.fragments(&pattern);
    let mut h = Fnv::new();
    for c in pattern.cracks() {
        h.point(c.start);
        h.point(c.end);
        h.bytes(&c.born_round.to_le_bytes());
    }
    for f in &fragments {
        for &p in &f.polygon {
            h.point(p);
        }
        h.f64(f.area);
        h.bytes(&f.round.to_le_bytes());
    }
    (h.0.finish(), pattern.cracks().len(), fragments.len())
}

#[test]
fn golden_digest_of_a_stochastic_pattern() {
    let outline = Outline::rectangle(1.2, 0.8).unwrap();
    let params = FractureParams {
        crack_length: 0.012,
        origins: vec![DVec2::new(0.55, 0.45)],
        branch_angle_deg: 35.0,
        angle_variation_deg: 20.0,
        wiggle_probability: 0.3,
        wiggle_angle_deg: 20.0,
        grid_resolution: 1024,
        seed: 42,
        ..FractureParams::DEFAULT
    };
    let got = digest(&params, &outline);
    assert_eq!(
        got,
        (
            GOLDEN_STOCHASTIC,
            GOLDEN_STOCHASTIC_COUNTS.0,
            GOLDEN_STOCHASTIC_COUNTS.1
        ),
        "digest {:#018x}",
        got.0
    );
    // Same again in the same process with a reused engine's state: no leakage between runs.
    assert_eq!(digest(&params, &outline), got);
    // The grid only finds which edges may meet; where they meet comes from the rays alone, so
    // the bytes do not depend on its resolution either.
    for grid_resolution in [256, 4096] {
        let other = FractureParams {
            grid_resolution,
            ..params.clone()
        };
        assert_eq!(digest(&other, &outline), got, "grid {grid_resolution}");
    }
}

#[test]
fn golden_digest_of_random_fork_choice_with_two_trees() {
    let outline = Outline::rectangle(1.0, 1.0).unwrap();
    let params = FractureParams {
        crack_length: 0.02,
        origins: vec![DVec2::new(0.3, 0.3), DVec2::new(0.7, 0.6)],
        direction_deg: Some(10.0),
        fork_choice: ForkChoice::Random,
        grid_resolution: 512,
        seed: 7,
        ..FractureParams::DEFAULT
    };
    let got = digest(&params, &outline);
    assert_eq!(
        got,
        (
            GOLDEN_RANDOM,
            GOLDEN_RANDOM_COUNTS.0,
            GOLDEN_RANDOM_COUNTS.1
        ),
        "digest {:#018x}",
        got.0
    );
}

// Computed with the `libm` feature on (this package enables it): pure-Rust maths, the same bits
// on every platform. With the platform's maths (glibc here) a `sin`/`cos` in a pattern may
// differ in its last bit, which changes the digest: the reason the bake and these tests use
// `libm`. Last changed when growth moved to continuous time (every tip at the same speed, the
// later arrival at a crossing stops), which changes which of two edges stops in some crossings;
// last when, with the same counts and the same pattern to 1e-9 m, crossings came to be computed
// from the two rays instead of the two stretches marked in the grid: since then the bytes
// depend neither on the stretch marked ahead of a tip nor on the grid's resolution.
const GOLDEN_STOCHASTIC: u64 = 0x04c8_d889_ad58_99a2;
const GOLDEN_STOCHASTIC_COUNTS: (usize, usize) = (438, 67);
const GOLDEN_RANDOM: u64 = 0x6ed9_082a_bb55_384f;
const GOLDEN_RANDOM_COUNTS: (usize, usize) = (160, 81);
