//! Scenario tests of the built-in blast world (`blast_core::sim::World`): momentum bookkeeping,
//! time-step independence, symmetric loading, ballistic flight, drag, occlusion, determinism.

use blast_core::body::{Pose, projected_area};
use blast_core::curves::{Burst, Charge};
use blast_core::mesh::Mesh;
use blast_core::panel::PanelGranularity;
use blast_core::sim::{SimParams, World};
use glam::{DQuat, DVec3};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn no_gravity() -> SimParams {
    let mut p = SimParams::DEFAULT;
    p.gravity = DVec3::ZERO;
    p
}

fn load(world: &mut World, dt: f64) {
    let mut steps = 0;
    while !world.all_loaded() {
        world.step(dt).unwrap();
        steps += 1;
        assert!(steps < 5_000_000);
    }
}

/// A box, tilted, off the charge's axis: it takes linear and angular momentum.
fn tilted_box_world(params: SimParams) -> (World, usize) {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let mut world = World::new(charge, params).unwrap();
    let mesh = Mesh::cuboid(DVec3::new(0.5, 0.3, 0.1)).unwrap();
    let pose = Pose::new(
        DVec3::new(0.4, 0.2, 3.0),
        DQuat::from_euler(glam::EulerRot::XYZ, 0.4, -0.3, 0.1),
    );
    let id = world
        .add_body(
            &mesh,
            800.0,
            PanelGranularity::Subdivide { max_area: 2e-3 },
            pose,
        )
        .unwrap();
    (world, id)
}

/// The momentum the bodies take equals the sum of the panel impulses; for a head-on pane (no
/// rotation) that is `Σ A (−n) ∫p` over its panels, to 1e-9.
#[test]
fn momentum_equals_sum_of_panel_impulses() {
    let (mut world, id) = tilted_box_world(no_gravity());
    load(&mut world, 1e-5);
    let b = world.body(id).unwrap();
    let r = world.received_impulse(id).unwrap();
    assert!((b.linear_momentum() - r.linear).length() < 1e-12 * r.linear.length());
    assert!((b.angular_momentum() - r.angular).length() < 1e-12 * r.angular.length());
    assert!(r.angular.length() > 0.0);

    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let mut world = World::new(charge, no_gravity()).unwrap();
    let pane = Mesh::pane(0.6, 0.4, 0.005).unwrap();
    let id = world
        .add_body(
            &pane,
            2500.0,
            PanelGranularity::Subdivide { max_area: 1e-3 },
            Pose::new(DVec3::Z * 3.0, DQuat::IDENTITY),
        )
        .unwrap();
    load(&mut world, 1e-5);
    let mut expected = DVec3::ZERO;
    for (k, p) in world.panels(id).unwrap().iter().enumerate() {
        if let Some(s) = world.panel_record(id, k).unwrap().strike {
            expected += s.pulse.total_impulse() * p.area * -p.normal;
        }
    }
    let p = world.body(id).unwrap().linear_momentum();
    assert!(
        (p - expected).length() < 1e-9 * expected.length(),
        "{p} vs {expected}"
    );
}

/// Halving dt changes the final velocity (and spin) by less than 0.5 %.
#[test]
fn halving_dt_changes_final_velocity_little() {
    let run = |dt: f64| {
        let (mut world, id) = tilted_box_world(SimParams::DEFAULT);
        load(&mut world, dt);
        while world.time() < 0.05 {
            world.step(dt).unwrap();
        }
        let b = world.body(id).unwrap();
        (b.linear_velocity(), b.angular_velocity())
    };
    let (v1, w1) = run(4e-5);
    let (v2, w2) = run(2e-5);
    let dv = (v1 - v2).length() / v2.length();
    let dw = (w1 - w2).length() / w2.length();
    println!(
        "halving dt: velocity changes {:.4} %, angular velocity {:.4} %",
        dv * 100.0,
        dw * 100.0
    );
    assert!(dv < 5e-3 && dw < 5e-3, "dv {dv} dw {dw}");
}

/// A symmetric plate on the charge's axis: no spin, no sideways motion.
#[test]
fn symmetric_plate_head_on_does_not_spin() {
    let charge = Charge::new(DVec3::new(0.0, 2.0, 0.0), 2.0, Burst::FreeAir).unwrap();
    let mut world = World::new(charge, no_gravity()).unwrap();
    let plate = Mesh::pane(1.0, 1.0, 0.02).unwrap();
    let id = world
        .add_body(
            &plate,
            2700.0,
            PanelGranularity::Subdivide { max_area: 5e-3 },
            Pose::new(DVec3::new(0.0, 2.0, 4.0), DQuat::IDENTITY),
        )
        .unwrap();
    load(&mut world, 1e-5);
    let b = world.body(id).unwrap();
    let v = b.linear_velocity();
    assert!(v.z > 0.0);
    assert!(v.x.abs() < 1e-12 * v.z && v.y.abs() < 1e-12 * v.z);
    assert!(
        world.received_impulse(id).unwrap().angular.length() < 1e-12 * b.linear_momentum().length()
    );
    assert!(b.rotation().dot(DQuat::IDENTITY).abs() > 1.0 - 1e-15);
}

/// After loading, with damping 0, the centre of mass follows the parabola exactly.
#[test]
fn ballistic_flight_is_a_parabola() {
    let mut params = SimParams::DEFAULT;
    params.damping = 0.0;
    let (mut world, id) = tilted_box_world(params);
    load(&mut world, 1e-5);
    let (t0, x0, v0) = {
        let b = world.body(id).unwrap();
        (world.time(), b.center_of_mass(), b.linear_velocity())
    };
    let g = params.gravity;
    for _ in 0..600 {
        world.step(1.0 / 600.0).unwrap();
    }
    let t = world.time() - t0;
    let expected = x0 + v0 * t + 0.5 * g * t * t;
    let x = world.body(id).unwrap().center_of_mass();
    assert!(
        (x - expected).length() < 1e-9 * expected.length(),
        "{x} vs {expected}"
    );
}

/// With gravity off, the damped speed decays as `m v' = −k v²`, `k = damping · ½ ρ C_D A`, `A`
/// the pane's area facing its direction of flight: `v(t) = v₀ / (1 + k v₀ t / m)`.
#[test]
fn damped_speed_follows_the_drag_law() {
    let mut params = no_gravity();
    params.damping = 1000.0;
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let mut world = World::new(charge, params).unwrap();
    let pane = Mesh::pane(0.3, 0.2, 0.004).unwrap();
    let id = world
        .add_body(
            &pane,
            2500.0,
            PanelGranularity::MERGE_COPLANAR,
            Pose::new(DVec3::Z * 2.5, DQuat::IDENTITY),
        )
        .unwrap();
    load(&mut world, 1e-5);
    let b = world.body(id).unwrap();
    let (v0, m, t0) = (b.linear_velocity().length(), b.mass(), world.time());
    let area = projected_area(world.panels(id).unwrap(), b.rotation(), DVec3::Z);
    assert!(rel(area, 0.06) < 1e-12);
    let k = 1000.0 * 0.5 * 1.225 * 1.0 * area;
    for _ in 0..200 {
        world.step(1e-3).unwrap();
    }
    let t = world.time() - t0;
    let expected = v0 / (1.0 + k * v0 * t / m);
    let v = world.body(id).unwrap().linear_velocity().length();
    assert!(rel(v, expected) < 1e-9, "{v} vs {expected}");
    assert!(v < 0.5 * v0);
}

/// A brick in the shadow of another receives less impulse than the same brick alone.
#[test]
fn brick_behind_brick_is_shadowed() {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let brick = Mesh::cuboid(DVec3::new(0.24, 0.12, 0.07)).unwrap();
    let run = |with_front: bool| {
        let mut world = World::new(charge, no_gravity()).unwrap();
        if with_front {
            world
                .add_body(
                    &brick,
                    1900.0,
                    PanelGranularity::MERGE_COPLANAR,
                    Pose::new(DVec3::Z * 2.0, DQuat::IDENTITY),
                )
                .unwrap();
        }
        let id = world
            .add_body(
                &brick,
                1900.0,
                PanelGranularity::MERGE_COPLANAR,
                Pose::new(DVec3::Z * 2.3, DQuat::IDENTITY),
            )
            .unwrap();
        load(&mut world, 1e-5);
        world.received_impulse(id).unwrap().linear.z
    };
    let alone = run(false);
    let shadowed = run(true);
    assert!(shadowed < 0.6 * alone, "{shadowed} vs {alone}");
}

/// Larger fragments leave faster (paper §4: the reflected pressure clears later on them).
#[test]
fn larger_panes_leave_faster() {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let mut world = World::new(charge, no_gravity()).unwrap();
    let small = world
        .add_body(
            &Mesh::pane(0.05, 0.05, 0.005).unwrap(),
            2500.0,
            PanelGranularity::MERGE_COPLANAR,
            Pose::new(DVec3::new(-0.5, 0.0, 4.0), DQuat::IDENTITY),
        )
        .unwrap();
    let large = world
        .add_body(
            &Mesh::pane(0.4, 0.4, 0.005).unwrap(),
            2500.0,
            PanelGranularity::MERGE_COPLANAR,
            Pose::new(DVec3::new(0.5, 0.0, 4.0), DQuat::IDENTITY),
        )
        .unwrap();
    load(&mut world, 1e-5);
    let vs = world.body(small).unwrap().linear_velocity().length();
    let vl = world.body(large).unwrap().linear_velocity().length();
    assert!(vl > 1.2 * vs, "large {vl} small {vs}");
}

/// Same inputs, same bits.
#[test]
fn deterministic() {
    let run = || {
        let (mut world, id) = tilted_box_world(SimParams::DEFAULT);
        for _ in 0..2000 {
            world.step(1e-5).unwrap();
        }
        let b = world.body(id).unwrap();
        let p = b.pose();
        [
            p.position.to_array(),
            b.linear_velocity().to_array(),
            b.angular_momentum().to_array(),
        ]
        .concat()
        .iter()
        .chain(p.rotation.to_array().iter())
        .map(|x| x.to_bits())
        .collect::<Vec<u64>>()
    };
    let bits = run();
    assert_eq!(bits, run());
    // And the same bits as every earlier run on any platform (the maths is libm's): a digest
    // committed from a run, so a change in the loader or the integrator shows up here.
    let bytes: Vec<u8> = bits.iter().flat_map(|b| b.to_le_bytes()).collect();
    let digest = test_support::fnv1a(&bytes);
    println!("deterministic: FNV-1a digest {digest:#018x}");
    assert_eq!(
        digest, DETERMINISTIC_DIGEST,
        "the tilted box moved differently: update DETERMINISTIC_DIGEST if that was intended"
    );
}

const DETERMINISTIC_DIGEST: u64 = 0x9bec_c9d4_f336_45ff;

#[test]
fn a_fixed_wall_stays_put_and_shadows_the_pane_behind_it() {
    let received = |with_wall: bool| {
        let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
        let mut world = World::new(charge, SimParams::DEFAULT).unwrap();
        let wall_pose = Pose::new(DVec3::Z * 2.0, DQuat::IDENTITY);
        let wall = with_wall.then(|| {
            world
                .add_fixed_body(&Mesh::cuboid(DVec3::new(2.0, 2.0, 0.2)).unwrap(), wall_pose)
                .unwrap()
        });
        let pane = world
            .add_body(
                &Mesh::pane(0.5, 0.5, 0.01).unwrap(),
                2500.0,
                PanelGranularity::MERGE_COPLANAR,
                Pose::new(DVec3::Z * 3.0, DQuat::IDENTITY),
            )
            .unwrap();
        load(&mut world, 2e-5);
        for _ in 0..100 {
            world.step(1e-3).unwrap();
        }
        if let Some(w) = wall {
            assert!(world.is_fixed(w).unwrap());
            let b = world.body(w).unwrap();
            assert_eq!(
                b.pose(),
                wall_pose,
                "a fixed body never moves, not even under gravity"
            );
            assert_eq!(b.linear_velocity(), DVec3::ZERO);
        }
        assert!(!world.is_fixed(pane).unwrap());
        world.received_impulse(pane).unwrap().linear.length()
    };
    let open = received(false);
    let shadowed = received(true);
    assert!(shadowed < 0.6 * open, "shadowed {shadowed} vs open {open}");
}
