//! Runnable examples of the core crates inside a physics engine that owns the bodies.
//!
//! `cargo run --release --example rapier_window`: a window pane shattered with
//! `fracture::shatter`, each shard a rapier3d rigid body with its exact shape (a compound of
//! convex prisms) and mass properties, the blast impulses from blast-core's `BlastLoader`
//! applied by body handle every step, run until everything rests. The example's own docs list
//! its choices. This package has no API of its own.
