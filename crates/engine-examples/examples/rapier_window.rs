//! A window blown in by a charge, in a physics engine that owns the bodies (rapier3d).
//!
//! `cargo run --release --example rapier_window`
//!
//! - The pane (1.1 m × 0.9 m × 6 mm annealed glass, its sill 1 m above the ground, in a timber
//!   frame) is loaded by 3 kg of TNT 3 m in front of it. The fracture crate's coupling turns
//!   the charge and the pane's pose into the pattern's crack length and origin, and one call
//!   shatters the pane into shards with prism meshes and exact mass properties.
//! - Each shard becomes a rapier rigid body with the shard's own mass properties and its exact
//!   shape as a compound of convex prisms: the fragment's convex pieces of at most four corners
//!   (`fracture::convex`, Hertel–Mehlhorn on its triangulation), each extruded.
//!   The ground (a half-space) and the frame are fixed colliders.
//! - Shards collide with the ground and the frame, not with each other: they start edge to
//!   edge, and contacts between them during the blast would change the impulses the loader
//!   computes for free bodies.
//! - Slivers under 1 cm² (a few grams of glass in all) fly as dust: blast-loaded like the
//!   others, but without a collider, and removed from rapier and from the loader when they
//!   reach the ground, as engines cull debris. Rapier cannot rest bodies that small against a
//!   6 mm-thin contact reliably: they gain spin of thousands of rad/s and sink in.
//! - blast-core's `BlastLoader` knows each shard by a handle. Every step it takes the shards'
//!   poses from rapier, integrates the pulses of the panels the front has struck, and gives
//!   each loading shard its impulse and angular impulse for the step, which go into rapier.
//! - It runs until every shard sleeps or moves slower than 1 cm/s and prints the shard count,
//!   the fastest shard after loading, the lowest point any shard reached and the time to rest.
//!   It exits with an error if nothing comes to rest in 20 s or a shard rests more than 1 cm
//!   below the ground (the depth is measured on the exact shard, vertex by vertex).
//!
//! Why pieces of at most four corners, measured here: the hull of a non-convex shard, or any
//! prism with six or more sides, sinks through rapier 0.36's half-space and keeps rocking on a
//! box ground (with uncapped convex pieces the shards never come to rest); pieces of up to five
//! corners rest but dip 15 mm into the ground on impact; up to four corners, 5.5 mm, and the
//! run takes half the wall time of one triangular prism per triangle (12.1 s against 24.2 s,
//! same machine, back to back), which dipped 8.5 mm.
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
use fracture::convex::convex_pieces;
use fracture::coupling::{CouplingParams, Material, Pane};
use fracture::shatter::{PaneShard, ShatterParams, shatter};
use fracture::{FractureParams, Outline};
use rapier3d_f64::prelude::*;

/// Pane width, height and thickness, m.
const PANE: [f64; 3] = [1.1, 0.9, 0.006];
/// Height of the pane's centre above the ground, m.
const PANE_CENTRE_Y: f64 = 1.45;
/// Occupancy-grid cells along the pane's longer side.
const GRID: u32 = 2048;
/// The most corners of a convex piece of a shard (see the module docs).
const MAX_CORNERS: usize = 4;
/// Shards smaller than this fly as dust, m².
const DUST_AREA: f64 = 1e-4;
/// Time step while the blast loads the shards, s.
const LOADING_DT: f64 = 2e-5;
/// Time step once loading has finished, s.
const FLIGHT_DT: f64 = 1e-3;
/// A shard is at rest below this speed, m/s.
const REST_SPEED: f64 = 0.01;
/// Give up after this long, s.
const MAX_TIME: f64 = 20.0;
/// The deepest a resting shard may be in the ground, m.
const MAX_DEPTH: f64 = 0.01;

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

/// The shard's exact shape: one convex prism per convex piece of its fragment (at most
/// [`MAX_CORNERS`] corners each, `fracture::convex`), in the shard frame (centre of mass at the
/// origin).
fn prisms(shard: &PaneShard, thickness: f64) -> Option<SharedShape> {
    let h = 0.5 * thickness;
    let centre = shard.position.truncate();
    let pieces = convex_pieces(&shard.fragment.polygon, &shard.triangles, MAX_CORNERS).ok()?;
    let mut parts = Vec::with_capacity(pieces.len());
    for piece in &pieces {
        let points: Vec<Vector> = piece
            .iter()
            .flat_map(|&i| {
                let p = shard.fragment.polygon[i as usize] - centre;
                [Vector::new(p.x, p.y, h), Vector::new(p.x, p.y, -h)]
            })
            .collect();
        parts.push((
            rapier3d_f64::math::Pose::IDENTITY,
            SharedShape::convex_hull(&points)?,
        ));
    }
    Some(SharedShape::compound(parts))
}

/// The lowest point of the shard's prism at `body`'s pose, m.
fn lowest_point(body: &RigidBody, prism: &[DVec3]) -> f64 {
    let pose = pose_from_rapier(body);
    prism
        .iter()
        .map(|&p| pose.transform_point(p).y)
        .fold(f64::INFINITY, f64::min)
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
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, -9.81, 0.0),
        ..PhysicsWorld::default()
    };
    let statics = InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
    let moving = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
    world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::new(SharedShape::halfspace(Vector::Y))
            .friction(0.6)
            .collision_groups(statics),
    );
    // The frame: four timber bars round the opening, 5 cm wide and 8 cm deep, 3 mm clear of the
    // glass so that no shard touches them at the start.
    let (bar, gap) = (0.05, 0.003);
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

    // One rapier body and one loader body per shard; the loader's handle finds the rapier one.
    let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT)?;
    let mut bodies: HashMap<BodyHandle, RigidBodyHandle> = HashMap::new();
    let mut solid: HashMap<RigidBodyHandle, Vec<DVec3>> = HashMap::new();
    let mut dust: Vec<(BodyHandle, RigidBodyHandle)> = Vec::new();
    let mut dust_mass = 0.0;
    let corner = DVec3::new(0.5 * width, 0.5 * height, 0.0);
    for shard in &shattered.shards {
        let pose = Pose::new(
            pane_pose.transform_point(shard.position - corner),
            pane_pose.rotation,
        );
        let m = &shard.mass;
        let mass = MassProperties::with_inertia_matrix(
            to_rapier(m.center_of_mass),
            m.mass,
            Matrix::from_cols_array(&m.inertia.to_cols_array()),
        );
        let builder = RigidBodyBuilder::dynamic()
            .translation(to_rapier(pose.position))
            .rotation(to_rapier(pose.rotation.to_scaled_axis()));
        let is_dust = shard.fragment.area < DUST_AREA;
        let body = if is_dust {
            world
                .bodies
                .insert(builder.additional_mass_properties(mass))
        } else {
            let shape = prisms(shard, thickness).ok_or("a shard's prism has no convex hull")?;
            let collider = ColliderBuilder::new(shape)
                .mass_properties(mass)
                .friction(0.5)
                .restitution(0.1)
                .collision_groups(moving);
            world.insert(builder.ccd_enabled(true), collider).0
        };
        let shape =
            BodyShape::from_mesh(&shard.prism, DVec3::ZERO, PanelGranularity::MERGE_COPLANAR)?;
        let handle = loader.add_body(shape, &pose)?;
        bodies.insert(handle, body);
        if is_dust {
            dust.push((handle, body));
            dust_mass += m.mass;
        } else {
            solid.insert(body, shard.prism.vertices().to_vec());
        }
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
            for (h, load) in &loads {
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
        // Dust that reaches the ground settles: out of rapier and out of the loader.
        let mut k = 0;
        while k < dust.len() {
            let (h, b) = dust[k];
            if world.bodies[b].translation().y < 0.0 {
                world.remove_body(b);
                if loader.contains(h) {
                    loader.remove_body(h)?;
                }
                bodies.remove(&h);
                dust.swap_remove(k);
            } else {
                k += 1;
            }
        }
        let mut at_rest = !loading && dust.is_empty();
        for (&b, prism) in &solid {
            let body = &world.bodies[b];
            at_rest &= body.is_sleeping() || body.linvel().length() < REST_SPEED;
            lowest = lowest.min(lowest_point(body, prism));
        }
        if at_rest {
            break time;
        }
        if time > MAX_TIME {
            return Err(format!("the shards did not come to rest in {MAX_TIME} s").into());
        }
    };
    let resting_lowest = solid
        .iter()
        .map(|(&b, prism)| lowest_point(&world.bodies[b], prism))
        .fold(f64::INFINITY, f64::min);

    println!(
        "shards: {} ({} with contacts; {} slivers under 1 cm², {:.1} g, as dust)",
        shattered.shards.len(),
        solid.len(),
        shattered.shards.len() - solid.len(),
        dust_mass * 1e3
    );
    println!(
        "fastest shard after loading: {:.2} m/s",
        fastest_after_loading.unwrap_or(0.0)
    );
    println!(
        "lowest point reached: {lowest:.4} m, at rest {resting_lowest:.4} m (the ground is at 0)"
    );
    println!("at rest after {rest_time:.2} s");
    if resting_lowest < -MAX_DEPTH {
        return Err(format!("a shard rests {:.3} m in the ground", -resting_lowest).into());
    }
    Ok(())
}
