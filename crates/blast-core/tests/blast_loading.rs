//! Scenario tests of the loading-only API (`blast_core::loading`): exact impulses, torque-free
//! symmetric loading, panel granularity, the front against the Kingery–Bulmash arrival time, and
//! occlusion.

use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::loading::{
    BlastLoader, BodyHandle, BodyLoad, BodyShape, FrontModel, LoadingParams,
};
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::{PanelGranularity, area_sums};
use glam::{DQuat, DVec3};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn shape(mesh: &Mesh, granularity: PanelGranularity) -> BodyShape {
    let com = MassProperties::from_mesh(mesh, 1000.0)
        .unwrap()
        .center_of_mass;
    BodyShape::from_mesh(mesh, com, granularity).unwrap()
}

/// Steps a loader with fixed poses until every body has finished; returns the summed loads, in
/// the order of `bodies`.
fn run(loader: &mut BlastLoader, bodies: &[(BodyHandle, Pose)], dt: f64) -> Vec<BodyLoad> {
    let mut total = vec![BodyLoad::default(); bodies.len()];
    let at = |h: BodyHandle| bodies.iter().position(|&(b, _)| b == h).unwrap();
    let mut out = Vec::new();
    let mut steps = 0;
    while !loader.all_finished() {
        loader.step(dt, |h| bodies[at(h)].1, &mut out).unwrap();
        for (h, l) in &out {
            let t = &mut total[at(*h)];
            t.impulse += l.impulse;
            t.angular_impulse += l.angular_impulse;
        }
        steps += 1;
        assert!(steps < 10_000_000, "loading never finished");
    }
    total
}

/// The impulse delivered to each panel equals `∫ p dt · A` of its pulse to 1e-9 relative, and the
/// body's total impulse equals the vector sum of the panel impulses, for time steps that do and do
/// not divide the pulse.
#[test]
fn delivered_impulse_is_exact_for_any_dt() {
    let charge = Charge::new(DVec3::ZERO, 2.0, Burst::FreeAir).unwrap();
    let mesh = Mesh::cuboid(DVec3::new(0.3, 0.2, 0.1)).unwrap();
    // An oblique pose so that several faces are struck at several angles and times.
    let pose = Pose::new(
        DVec3::new(0.7, 0.4, 3.0),
        DQuat::from_euler(glam::EulerRot::XYZ, 0.3, 0.5, 0.2),
    );
    let mut reference: Option<DVec3> = None;
    for dt in [1e-6, 3.7e-6, 1.13e-5, 1e-4, 7.7e-4, 3.1e-3] {
        for pulse_shape in [
            blast_core::loading::PulseShape::TriangularImpulse,
            blast_core::loading::PulseShape::Friedlander {
                negative_phase: true,
            },
        ] {
            let mut params = LoadingParams::DEFAULT;
            params.pulse_shape = pulse_shape;
            let mut loader = BlastLoader::new(charge, params).unwrap();
            let id = loader
                .add_body(
                    shape(&mesh, PanelGranularity::Subdivide { max_area: 2e-3 }),
                    &pose,
                )
                .unwrap();
            let total = run(&mut loader, &[(id, pose)], dt)[0];
            let panels = loader.panels(id).unwrap().to_vec();
            let mut expected = DVec3::ZERO;
            let mut struck = 0;
            for (k, p) in panels.iter().enumerate() {
                let rec = loader.panel_record(id, k).unwrap();
                assert!(rec.finished);
                if let Some(s) = rec.strike {
                    struck += 1;
                    let exact = s.pulse.total_impulse();
                    assert!(
                        rel(rec.received, exact) < 1e-9,
                        "dt {dt}: panel {k}: {} vs {exact}",
                        rec.received
                    );
                    expected += exact * p.area * -(pose.rotation * p.normal);
                }
            }
            assert!(struck > 10);
            assert!(
                (total.impulse - expected).length() < 1e-9 * expected.length(),
                "dt {dt}"
            );
            if pulse_shape == blast_core::loading::PulseShape::TriangularImpulse {
                // Different dt: the same impulse up to the strike-time sampling of the front.
                match reference {
                    None => reference = Some(total.impulse),
                    Some(r) => assert!((total.impulse - r).length() < 1e-6 * r.length(), "dt {dt}"),
                }
            }
        }
    }
}

/// A symmetric plate struck head-on (charge on its axis) gets no torque.
#[test]
fn symmetric_plate_head_on_has_no_torque() {
    let charge = Charge::new(DVec3::new(0.0, 1.0, 0.0), 1.0, Burst::FreeAir).unwrap();
    for g in [
        PanelGranularity::PerTriangle,
        PanelGranularity::MERGE_COPLANAR,
        PanelGranularity::Subdivide { max_area: 1e-3 },
    ] {
        let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT).unwrap();
        let mesh = Mesh::pane(0.8, 0.6, 0.01).unwrap();
        let pose = Pose::new(DVec3::new(0.0, 1.0, 4.0), DQuat::IDENTITY);
        let id = loader.add_body(shape(&mesh, g), &pose).unwrap();
        let total = run(&mut loader, &[(id, pose)], 1e-5)[0];
        let j = total.impulse.length();
        assert!(total.impulse.z > 0.0);
        assert!(total.impulse.x.abs() < 1e-12 * j && total.impulse.y.abs() < 1e-12 * j);
        // Lever arms are at most 0.5 m: a torque below 1e-12 of |J|·0.5 m is rounding.
        assert!(
            total.angular_impulse.length() < 1e-12 * j * 0.5,
            "{:?} for {g:?}",
            total.angular_impulse
        );
    }
}

/// Per-triangle, merged and subdivided panels: the same total area and vector area exactly, and
/// the same head-on impulse within 0.1 % for a distant charge (the panels sample the pressure at
/// different points of the plate, whose distances from the charge differ by 0.05 %).
#[test]
fn granularities_give_the_same_head_on_impulse() {
    let charge = Charge::new(DVec3::ZERO, 100.0, Burst::FreeAir).unwrap();
    let mesh = Mesh::pane(0.5, 0.5, 0.01).unwrap();
    let pose = Pose::new(DVec3::new(0.0, 0.0, 25.0), DQuat::IDENTITY);
    let mut results = Vec::new();
    for g in [
        PanelGranularity::PerTriangle,
        PanelGranularity::MERGE_COPLANAR,
        PanelGranularity::Subdivide { max_area: 5e-4 },
    ] {
        let s = shape(&mesh, g);
        let sums = area_sums(&s.panels);
        let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT).unwrap();
        let id = loader.add_body(s, &pose).unwrap();
        let j = run(&mut loader, &[(id, pose)], 2e-5)[0].impulse;
        results.push((sums, j));
    }
    let ((a0, v0), j0) = results[0];
    for &((a, v), j) in &results[1..] {
        assert!(rel(a, a0) < 1e-12);
        assert!((v - v0).length() < 1e-12);
        println!(
            "granularity: head-on impulse {} vs per-triangle {} ({:.3e} relative)",
            j.z,
            j0.z,
            rel(j.z, j0.z)
        );
        assert!(rel(j.z, j0.z) < 1e-3, "{} vs {}", j.z, j0.z);
    }
}

/// The predictor–corrector front against the Kingery–Bulmash arrival time: at `t = t_a(R)` the
/// front's radius is within 6 % of `R` (the Kingery–Bulmash U and `dt_a/dZ` fits agree to 1–6 %),
/// and the arrival-time front model strikes a panel exactly at `t_a(R)`.
#[test]
fn front_radius_matches_arrival_time() {
    let charge = Charge::new(DVec3::ZERO, 8.0, Burst::FreeAir).unwrap();
    let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT).unwrap();
    let mut out = Vec::new();
    let mut worst: f64 = 0.0;
    for radius in [1.5, 3.0, 6.0, 12.0, 25.0, 50.0] {
        let ta = charge.parameters_at(radius).unwrap().arrival_time;
        loader
            .step(ta - loader.time(), |_| Pose::IDENTITY, &mut out)
            .unwrap();
        let (r, t) = loader.front();
        assert!((t - ta).abs() < 1e-12);
        let err = rel(r, radius);
        worst = worst.max(err);
        assert!(err < 0.06, "R {radius}: front {r}");
    }
    println!("front radius vs KB arrival: worst {:.2} %", worst * 100.0);

    // The paper's scheme exactly: one predictor–corrector step per dt (no sub-steps).
    let mut params = LoadingParams::DEFAULT;
    params.max_front_step = f64::INFINITY;
    let mut loader = BlastLoader::new(charge, params).unwrap();
    let mut worst: f64 = 0.0;
    for radius in [3.0, 12.0, 50.0] {
        let ta = charge.parameters_at(radius).unwrap().arrival_time;
        while loader.time() + 2e-5 < ta {
            loader.step(2e-5, |_| Pose::IDENTITY, &mut out).unwrap();
        }
        loader
            .step(ta - loader.time(), |_| Pose::IDENTITY, &mut out)
            .unwrap();
        let err = rel(loader.front().0, radius);
        worst = worst.max(err);
        assert!(
            err < 0.06,
            "paper scheme, R {radius}: front {}",
            loader.front().0
        );
    }
    println!(
        "front radius vs KB arrival, one step per dt = 20 µs: worst {:.2} %",
        worst * 100.0
    );

    // Arrival-time model: struck exactly at t_a of the panel centre.
    let mut params = LoadingParams::DEFAULT;
    params.front = FrontModel::ArrivalTime;
    let mut loader = BlastLoader::new(charge, params).unwrap();
    let mesh = Mesh::cuboid(DVec3::splat(0.2)).unwrap();
    let pose = Pose::new(DVec3::new(0.0, 0.0, 4.0), DQuat::IDENTITY);
    let id = loader
        .add_body(shape(&mesh, PanelGranularity::MERGE_COPLANAR), &pose)
        .unwrap();
    run(&mut loader, &[(id, pose)], 3.3e-5);
    let panels = loader.panels(id).unwrap();
    let k = panels.iter().position(|p| p.normal.z < -0.5).unwrap();
    let strike = loader.panel_record(id, k).unwrap().strike.unwrap();
    let ta = charge.parameters_at(3.9).unwrap().arrival_time;
    assert!((strike.time - ta).abs() < 1e-15, "{} vs {ta}", strike.time);
}

/// A panel behind another body receives less impulse than the same panel unoccluded.
#[test]
fn occluded_panel_receives_less() {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let brick = Mesh::cuboid(DVec3::new(0.4, 0.4, 0.2)).unwrap();
    let front = Pose::new(DVec3::new(0.0, 0.0, 3.0), DQuat::IDENTITY);
    let behind = Pose::new(DVec3::new(0.0, 0.0, 3.5), DQuat::IDENTITY);
    let impulse_behind = |with_blocker: bool, occlusion: bool| {
        let mut params = LoadingParams::DEFAULT;
        params.occlusion = occlusion;
        let mut loader = BlastLoader::new(charge, params).unwrap();
        let mut poses = Vec::new();
        if with_blocker {
            let blocker = loader
                .add_body(shape(&brick, PanelGranularity::MERGE_COPLANAR), &front)
                .unwrap();
            poses.push((blocker, front));
        }
        let id = loader
            .add_body(shape(&brick, PanelGranularity::MERGE_COPLANAR), &behind)
            .unwrap();
        poses.push((id, behind));
        let total = run(&mut loader, &poses, 1e-5);
        let k = loader
            .panels(id)
            .unwrap()
            .iter()
            .position(|p| p.normal.z < -0.5)
            .unwrap();
        let rec = loader.panel_record(id, k).unwrap();
        (
            total[poses.len() - 1].impulse.z,
            rec.received,
            rec.strike.unwrap().shadowed,
        )
    };
    let (j_open, p_open, s_open) = impulse_behind(false, true);
    let (j_shadow, p_shadow, s_shadow) = impulse_behind(true, true);
    let (j_off, p_off, s_off) = impulse_behind(true, false);
    assert!(!s_open && s_shadow && !s_off);
    assert!(p_shadow < 0.5 * p_open, "{p_shadow} vs {p_open}");
    assert!(j_shadow < j_open);
    assert!((p_off - p_open).abs() < 1e-12 * p_open);
    assert!((j_off - j_open).abs() < 1e-12 * j_open);
}

/// Bodies moving away before the front arrives are struck later and farther: the queue re-measures
/// distances at the current poses.
#[test]
fn moving_body_is_struck_at_its_current_distance() {
    let charge = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
    let mesh = Mesh::cuboid(DVec3::splat(0.2)).unwrap();
    let mut loader = BlastLoader::new(charge, LoadingParams::DEFAULT).unwrap();
    let start = Pose::new(DVec3::new(0.0, 0.0, 3.0), DQuat::IDENTITY);
    let id = loader
        .add_body(shape(&mesh, PanelGranularity::MERGE_COPLANAR), &start)
        .unwrap();
    // The engine moves it to 4 m before the front gets to 3 m.
    let moved = Pose::new(DVec3::new(0.0, 0.0, 4.0), DQuat::IDENTITY);
    run(&mut loader, &[(id, moved)], 1e-5);
    let k = loader
        .panels(id)
        .unwrap()
        .iter()
        .position(|p| p.normal.z < -0.5)
        .unwrap();
    let s = loader.panel_record(id, k).unwrap().strike.unwrap();
    assert!((s.distance - 3.9).abs() < 1e-12);
    let ta = charge.parameters_at(3.9).unwrap().arrival_time;
    assert!(rel(s.time, ta) < 0.06);
}
