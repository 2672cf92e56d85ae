//! A window blown in by a charge, in a physics engine that owns the bodies (rapier3d).
//!
//! `cargo run --release --example rapier_window`
//!
//! - The pane (1.1 m × 0.9 m × 6 mm glass, its sill 1 m above the ground, in a timber frame)
//!   is loaded by 3 kg of TNT 3 m in front of it. The fracture crate's coupling turns the peak
//!   pressure on the pane into the pattern's crack length and origin, and one call shatters the
//!   pane into shards with prism meshes and exact mass properties.
//! - Each shard becomes a rapier rigid body with a convex collider (the hull of its prism) and
//!   the shard's own mass properties; the ground and the frame are fixed colliders. Shards
//!   collide with the ground and the frame, not with each other: the hull of a non-convex
//!   shard overlaps its neighbours where they start edge to edge (the bake's contacts use the
//!   exact shape instead).
//! - blast-core's `BlastLoader` knows each shard by a handle. Every step it takes the shards'
//!   poses from rapier, integrates the pulses of the panels the front has struck, and gives
//!   each shard its impulse and angular impulse for the step, which go into rapier.
//! - It runs until every shard sleeps or moves slower than 1 cm/s, and prints the shard count,
//!   the fastest shard after loading, the lowest point reached and the time to rest. It exits
//!   with an error if a shard ends below the ground or nothing comes to rest in 20 s.
//!
//! Conversions: rapier 0.36's maths are glam 0.33 types (through `glamx`); the core crates use
//! glam 0.34. Values cross the boundary by value as arrays (`to_rapier`, `from_rapier`): a copy
//! of three or four `f64`s per body and step, which keeps the core crates' public types free of
//! any physics engine's release cycle.

use std::collections::HashMap;
use std::error::Error;

use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::glam::{DQuat, DVec3};
use blast_core::loading::{BlastLoader, BodyHandle, BodyShape, LoadingParams};
use blast_core::panel::PanelGranularity;
use fracture::coupling::{CouplingParams, Material, Pane};
use fracture::shatter::{ShatterParams, shatter};
use fracture::{FractureParams, Outline};
use rapier3d_f64::prelude::*;

/// Pane width, height and thickness, m.
const PANE: [f64; 3] = [1.1, 0.9, 0.006];
/// Height of the pane's centre above the ground, m.
const PANE_CENTRE_Y: f64 = 1.45;
/// Occupancy-grid cells along the pane's longer side.
const GRID: u32 = 2048;
/// Time step while the blast loads the shards, s.
const LOADING_DT: f64 = 2e-5;
/// Time step once loading has finished, s.
const FLIGHT_DT: f64 = 1.0 / 240.0;
/// A shard is at rest below this speed, m/s.
const REST_SPEED: f64 = 0.01;
/// Give up after this long, s.
const MAX_TIME: f64 = 20.0;

fn to_rapier(v: DVec3) -> Vector {
    Vector::from_array(v.to_array())
}

fn from_rapier(v: Vector) -> DVec3 {
    DVec3::from_array(v.to_array())
}

fn pose_from_rapier(body: &RigidBody) -> Pose {
    Pose::new(
        from_rapier(body.translation()),
        DQuat::from_array(body.rotation().to_array()),
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    let [width, height, thickness] = PANE;
    let pane_pose = Pose::new(DVec3::new(0.0, PANE_CENTRE_Y, 0.0), DQuat::IDENTITY);
    let charge = Charge::new(DVec3::new(0.0, PANE_CENTRE_Y, 3.0), 3.0, Burst::FreeAir)?;

    // The coupling: the charge and the pane's pose give the pattern's crack length and origin.
    let pane = Pane {
        width,
        height,
        thickness,
        material: Material::GLASS,
    };
    let coupling = CouplingParams {
        grid_resolution: GRID,
        ..CouplingParams::DEFAULT
    };
    let response = pane.respond_to_charge(&charge, &pane_pose, &coupling)?;
    let Some(seed) = response.seed else {
        println!(
            "the pane holds: {:.1} kPa is below its breaking pressure",
            response.load.peak_pressure / 1e3
        );
        return Ok(());
    };
    let outline = Outline::rectangle(width, height)?;
    let style = FractureParams {
        branch_angle_deg: 35.0,
        angle_variation_deg: 10.0,
        wiggle_probability: 0.2,
        wiggle_angle_deg: 15.0,
        seed: 1,
        ..FractureParams::DEFAULT
    };
    let shattered = shatter(
        &outline,
        &seed.params(&style),
        &ShatterParams {
            thickness,
            density: Material::GLASS.density,
            ..ShatterParams::DEFAULT
        },
    )?;
    println!(
        "peak pressure {:.1} kPa, pattern crack length {:.1} mm",
        response.load.peak_pressure / 1e3,
        seed.crack_length * 1e3
    );

    // The engine's world: ground, frame, one body per shard.
    let mut world = PhysicsWorld::default();
    world.gravity = Vector::new(0.0, -9.81, 0.0);
    let statics = InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
    let moving = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
    // The ground: the half-space y < 0 (solid all the way down, so nothing can pass through it).
    world.insert(
        RigidBodyBuilder::fixed(),
        if std::env::var("CUBOID").is_ok() { ColliderBuilder::cuboid(20.0, 0.5, 20.0).translation(Vector::new(0.0, -0.5, 0.0)) } else { ColliderBuilder::new(SharedShape::halfspace(Vector::Y)) }
            .friction(0.6)
            .collision_groups(statics),
    );
    // The frame: four timber bars round the opening, 5 cm wide and 8 cm deep, 1 mm clear of the
    // glass so that no shard touches them at the start.
    let (bar, gap) = (0.05, 0.001);
    let (hw, hh) = (0.5 * width + gap, 0.5 * height + gap);
    for (centre, half) in [
        (
            DVec3::new(0.0, hh + 0.5 * bar, 0.0),
            DVec3::new(hw + bar, 0.5 * bar, 0.04),
        ),
        (
            DVec3::new(0.0, -hh - 0.5 * bar, 0.0),
            DVec3::new(hw + bar, 0.5 * bar, 0.04),
        ),
        (
            DVec3::new(hw + 0.5 * bar, 0.0, 0.0),
            DVec3::new(0.5 * bar, hh, 0.04),
        ),
        (
            DVec3::new(-hw - 0.5 * bar, 0.0, 0.0),
            DVec3::new(0.5 * bar, hh, 0.04),
        ),
    ] {
        world.insert(
            RigidBodyBuilder::fixed().translation(to_rapier(pane_pose.transform_point(centre))),
            ColliderBuilder::cuboid(half.x, half.y, half.z)
                .friction(0.5)
                .collision_groups(statics),
        );
    }

    let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT)?;
    let mut bodies: HashMap<BodyHandle, RigidBodyHandle> = HashMap::new();
    let corner = DVec3::new(0.5 * width, 0.5 * height, 0.0);
    for (k, shard) in shattered.shards.iter().enumerate() {
        if let Ok(o) = std::env::var("ONLY") { if o.parse::<usize>().unwrap() != k { continue; } }
        let pose = Pose::new(
            pane_pose.transform_point(shard.position - corner),
            pane_pose.rotation,
        );
        let points: Vec<Vector> = shard
            .prism
            .vertices()
            .iter()
            .map(|&p| to_rapier(p))
            .collect();
        let m = &shard.mass;
        let mass = MassProperties::with_inertia_matrix(
            to_rapier(m.center_of_mass),
            m.mass,
            Matrix::from_cols_array(&m.inertia.to_cols_array()),
        );
        let collider = (if let Ok(r) = std::env::var("ROUND") { ColliderBuilder::round_convex_hull(&points, r.parse().unwrap()) } else { ColliderBuilder::convex_hull(&points) })
            .ok_or("a shard's prism has no convex hull")?
            .mass_properties(if std::env::var("DENS").is_ok() { ColliderBuilder::convex_hull(&points).unwrap().density(2500.0).build().mass_properties() } else { mass })
            .friction(0.5)
            .restitution(0.1)
            .collision_groups(moving);
        if std::env::var("DEBUG_MP").is_ok() && bodies.len() < 3 {
            let hull = ColliderBuilder::convex_hull(&points).unwrap().density(2500.0).build();
            let mp = hull.mass_properties();
            eprintln!("ours: m={} I={:?}\nhull: {:?}", m.mass, m.inertia, mp);
        }
        let (body, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(to_rapier(pose.position))
                .rotation(to_rapier(pose.rotation.to_scaled_axis()))
                .ccd_enabled(std::env::var("NO_CCD").is_err()),
            collider,
        );
        let shape =
            BodyShape::from_mesh(&shard.prism, DVec3::ZERO, PanelGranularity::MERGE_COPLANAR)?;
        bodies.insert(loader.add_body(shape, &pose)?, body);
    }

    // Step: the loader's impulses into rapier, then rapier's step.
    let mut loads = Vec::new();
    let mut time = 0.0;
    let mut fastest_after_loading: Option<f64> = None;
    let mut lowest = f64::INFINITY;
    let rest_time = loop {
        let loading = !loader.all_finished();
        let dt = if loading { LOADING_DT } else { FLIGHT_DT };
        world.integration_parameters.dt = dt;
        if loading {
            loader.step(
                dt,
                |h: BodyHandle| pose_from_rapier(&world.bodies[bodies[&h]]),
                &mut loads,
            )?;
            for (h, load) in loads.iter().filter(|_| std::env::var("NO_LOAD").is_err()) {
                let body = &mut world.bodies[bodies[h]];
                body.apply_impulse(to_rapier(load.impulse), true);
                body.apply_torque_impulse(to_rapier(load.angular_impulse), true);
            }
        } else if fastest_after_loading.is_none() {
            let top = bodies
                .values()
                .map(|&b| world.bodies[b].linvel().length())
                .fold(0.0, f64::max);
            fastest_after_loading = Some(top);
        }
        world.step();
        time += dt;
        let mut at_rest = !loading;
        for &b in bodies.values() {
            let body = &world.bodies[b];
            at_rest &= body.is_sleeping() || body.linvel().length() < REST_SPEED;
            for &c in body.colliders() {
                lowest = lowest.min(world.colliders[c].compute_aabb().mins.y);
            }
        }
        if at_rest && time > 0.1 {
            break time;
        }
        if std::env::var("DEBUG_REST").is_ok() && (time * 4.0).fract() < dt * 4.0 {
            let moving: Vec<_> = bodies.values().map(|&b| &world.bodies[b]).filter(|b| !(b.is_sleeping() || b.linvel().length() < REST_SPEED)).filter(|b| std::env::var("BELOW").is_err() || b.translation().y < 0.0).collect();
            let top = moving.iter().map(|b| b.linvel().length()).fold(0.0, f64::max);
            for (h,&b) in &bodies { let r=&world.bodies[b]; if r.translation().y < -0.005 { eprintln!("below: {h} y={:.4}", r.translation().y); break; } }
            eprintln!("t={time:.2} moving={} top={top:.3} e.g. {:?}", moving.len(), moving.first().map(|b| (b.translation(), b.linvel(), b.angvel(), b.mass(), world.colliders[b.colliders()[0]].compute_aabb(), world.colliders[b.colliders()[0]].shape().as_convex_polyhedron().map(|p| p.points().len()))));
        }
        if time > MAX_TIME {
            return Err(format!("the shards did not come to rest in {MAX_TIME} s").into());
        }
    };

    println!("shards: {}", shattered.shards.len());
    println!(
        "fastest shard after loading: {:.2} m/s",
        fastest_after_loading.unwrap_or(0.0)
    );
    println!("lowest point reached: {lowest:.4} m (the ground is at 0)");
    println!("at rest after {rest_time:.2} s");
    if lowest < -0.01 {
        return Err(format!("a shard went {:.3} m into the ground", -lowest).into());
    }
    Ok(())
}
