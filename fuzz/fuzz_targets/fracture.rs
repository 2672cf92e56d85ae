//! Crack patterns: any outline and any `FractureParams` / `ShatterParams` through growth, the
//! arrangement (fragments) and triangulation, i.e. `fracture::shatter`. Bad input must come back
//! as a typed error, never a panic.
//!
//! Nothing a user could pass is clamped, except two work limits that keep one run in
//! milliseconds: a valid grid resolution is at most 256 cells (the pattern does not depend on
//! it, to the bit) and `max_edges` / `max_rounds` are below 4096 (both still reach their
//! invalid values 0..4 and 0).
#![no_main]

mod common;

use arbitrary::Arbitrary;
use common::Num;
use fracture::glam::DVec2;
use fracture::shard::UvRect;
use fracture::{ForkChoice, FractureParams, Outline, ShatterParams, shatter};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Shape {
    /// `Outline::rectangle`.
    Rectangle(Num, Num),
    /// `Outline::new` on any points (mostly not simple).
    Points(Vec<[Num; 2]>),
    /// A star: `n` points alternating between two radii around a centre (simple, non-convex).
    Star {
        n: u8,
        centre: [Num; 2],
        outer: Num,
        inner: Num,
    },
}

#[derive(Arbitrary, Debug)]
struct Input {
    shape: Shape,
    crack_length: Num,
    origins: Vec<[Num; 2]>,
    direction_deg: Option<Num>,
    branch_angle_deg: Num,
    angle_variation_deg: Num,
    wiggle_probability: Num,
    wiggle_angle_deg: Num,
    random_fork: bool,
    grid_resolution: u32,
    seed: u64,
    max_edges: u16,
    max_rounds: u16,
    thickness: Num,
    density: Num,
    uv: Option<([Num; 2], [Num; 2])>,
}

fn point(p: [Num; 2]) -> DVec2 {
    DVec2::new(p[0].get(), p[1].get())
}

fn outline(shape: &Shape) -> Option<Outline> {
    let result = match shape {
        Shape::Rectangle(w, h) => Outline::rectangle(w.get(), h.get()),
        Shape::Points(p) => Outline::new(p.iter().take(64).map(|&q| point(q)).collect()),
        Shape::Star {
            n,
            centre,
            outer,
            inner,
        } => {
            let n = usize::from(*n % 32);
            let c = point(*centre);
            let points = (0..2 * n)
                .map(|k| {
                    let r = if k % 2 == 0 { outer.get() } else { inner.get() };
                    let a = core::f64::consts::PI * k as f64 / n as f64;
                    c + r * DVec2::new(a.cos(), a.sin())
                })
                .collect();
            Outline::new(points)
        }
    };
    match result {
        Ok(o) => Some(o),
        Err(e) => {
            // An outline error names the problem in one line.
            assert!(!e.to_string().contains('\n'));
            None
        }
    }
}

fuzz_target!(|input: Input| {
    let Some(outline) = outline(&input.shape) else {
        return;
    };
    // Work limit: any resolution a user could pass except 257..=65536, which folds below 257.
    let grid_resolution = match input.grid_resolution {
        g @ 257..=65536 => g % 257,
        g => g,
    };
    let params = FractureParams {
        crack_length: input.crack_length.get(),
        origins: input.origins.iter().take(8).map(|&p| point(p)).collect(),
        direction_deg: input.direction_deg.map(Num::get),
        branch_angle_deg: input.branch_angle_deg.get(),
        angle_variation_deg: input.angle_variation_deg.get(),
        wiggle_probability: input.wiggle_probability.get(),
        wiggle_angle_deg: input.wiggle_angle_deg.get(),
        fork_choice: if input.random_fork {
            ForkChoice::Random
        } else {
            ForkChoice::Fifo
        },
        grid_resolution,
        seed: input.seed,
        max_edges: usize::from(input.max_edges % 4096),
        max_rounds: u32::from(input.max_rounds % 4096),
    };
    let slab = ShatterParams {
        thickness: input.thickness.get(),
        density: input.density.get(),
        uv: input.uv.map(|(o, s)| UvRect {
            origin: point(o),
            size: point(s),
        }),
    };
    match shatter(&outline, &params, &slab) {
        Ok(s) => {
            for shard in &s.shards {
                assert!(shard.mass.mass.is_finite() && shard.mass.mass > 0.0);
                assert!(shard.position.is_finite());
            }
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.contains('\n'), "{message:?}");
        }
    }
});
