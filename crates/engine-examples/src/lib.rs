//! Runnable examples of the core crates inside a physics engine that owns the bodies.
//!
//! `cargo run --release --example rapier_window`: a window pane shattered with
//! [`fracture::shatter`](https://docs.rs/fracture), each shard a rapier3d rigid body with a
//! convex collider, the blast impulses from blast-core's `BlastLoader` applied every step, run
//! until everything rests. This package has no API of its own.
