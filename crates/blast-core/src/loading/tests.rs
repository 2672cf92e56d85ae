//! Tests of the loader by handle: removal, stale handles, late bodies, bad input.

use super::*;
use crate::curves::Burst;
use crate::mesh::MassProperties;
use alloc::string::ToString;
use alloc::vec;
use glam::{DQuat, EulerRot};

fn charge() -> Charge {
    Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap()
}

fn shape(mesh: &Mesh, granularity: PanelGranularity) -> BodyShape {
    let com = MassProperties::from_mesh(mesh, 1000.0)
        .unwrap()
        .center_of_mass;
    BodyShape::from_mesh(mesh, com, granularity).unwrap()
}

fn brick() -> BodyShape {
    shape(
        &Mesh::cuboid(DVec3::new(0.3, 0.2, 0.1)).unwrap(),
        PanelGranularity::Subdivide { max_area: 2e-3 },
    )
}

/// Three bricks side by side, tilted so that their panels are struck and finish at many
/// different times, none in another's line of sight.
fn poses() -> [Pose; 3] {
    let tilt = |a: f64| DQuat::from_euler(EulerRot::XYZ, 0.3 * a, 0.5, 0.2 * a);
    [
        Pose::new(DVec3::new(-1.0, 0.0, 3.0), tilt(1.0)),
        Pose::new(DVec3::new(0.0, 0.0, 3.1), tilt(-1.0)),
        Pose::new(DVec3::new(1.0, 0.0, 3.2), tilt(0.5)),
    ]
}

/// Each step's load of each body, as bits.
type Trace = Vec<Vec<[u64; 6]>>;

/// Steps `loader` `steps` times (poses looked up in `poses` by handle), recording the loads
/// of `bodies` (zero when a body is not listed); `before(loader)` runs before each step.
fn trace(
    loader: &mut BlastLoader,
    poses: &[(BodyHandle, Pose)],
    bodies: &[BodyHandle],
    steps: usize,
    mut before: impl FnMut(&mut BlastLoader),
) -> Trace {
    let mut out = Vec::new();
    let mut trace = vec![Vec::new(); bodies.len()];
    for _ in 0..steps {
        before(loader);
        let pose = |h: BodyHandle| {
            poses
                .iter()
                .find(|p| p.0 == h)
                .map_or(Pose::IDENTITY, |p| p.1)
        };
        loader.step(7.3e-6, pose, &mut out).unwrap();
        for (t, body) in trace.iter_mut().zip(bodies) {
            let load = out.iter().find(|(h, _)| h == body).map(|(_, l)| *l);
            let (j, l) = load.map_or((DVec3::ZERO, DVec3::ZERO), |l| {
                (l.impulse, l.angular_impulse)
            });
            t.push([j.x, j.y, j.z, l.x, l.y, l.z].map(f64::to_bits));
        }
    }
    trace
}

fn active_panels_of(loader: &BlastLoader, body: BodyHandle) -> usize {
    loader.body(body).map_or(0, |b| b.active.len())
}

#[test]
fn removing_a_body_mid_run_leaves_the_others_bit_for_bit() {
    let [pa, pb, pc] = poses();
    // With the middle brick, removed while many of its panels are loading.
    let mut with = BlastLoader::new(charge(), LoadingParams::DEFAULT).unwrap();
    let a = with.add_body(brick(), &pa).unwrap();
    let b = with.add_body(brick(), &pb).unwrap();
    let c = with.add_body(brick(), &pc).unwrap();
    let all = [(a, pa), (b, pb), (c, pc)];
    let mut removed_while_active = 0;
    let got = trace(&mut with, &all, &[a, c], 2000, |l| {
        let active = active_panels_of(l, b);
        if active > 20 {
            removed_while_active = active;
            l.remove_body(b).unwrap();
        }
    });
    assert!(removed_while_active > 20, "the middle brick never loaded");
    assert!(with.all_finished());
    // Without it from the start.
    let mut without = BlastLoader::new(charge(), LoadingParams::DEFAULT).unwrap();
    let a2 = without.add_body(brick(), &pa).unwrap();
    let c2 = without.add_body(brick(), &pc).unwrap();
    let want = trace(&mut without, &[(a2, pa), (c2, pc)], &[a2, c2], 2000, |_| {});
    assert!(
        want.iter()
            .all(|t| t.iter().filter(|l| l[2] != 0).count() > 10)
    );
    assert_eq!(got, want);
    for (h, h2) in [(a, a2), (c, c2)] {
        assert_eq!(with.status(h).unwrap(), without.status(h2).unwrap());
        for k in 0..with.panels(h).unwrap().len() {
            assert_eq!(
                with.panel_record(h, k).unwrap(),
                without.panel_record(h2, k).unwrap()
            );
        }
    }
}

#[test]
fn a_stale_handle_is_an_error_never_another_body() {
    let [pa, pb, _] = poses();
    let mut l = BlastLoader::new(charge(), LoadingParams::DEFAULT).unwrap();
    let a = l.add_body(brick(), &pa).unwrap();
    let b = l.add_body(brick(), &pb).unwrap();
    l.remove_body(b).unwrap();
    let stale = BlastError::UnknownHandle {
        parameter: "body",
        handle: b,
        removed: true,
        live: 1,
    };
    assert_eq!(l.status(b), Err(stale.clone()));
    assert_eq!(l.remove_body(b), Err(stale.clone()));
    let msg = alloc::format!("{stale}");
    assert!(msg.contains("1v0") && msg.contains("removed"), "{msg}");
    // A new body takes the slot with a new generation: the old handle stays stale.
    let d = l
        .add_body(BodyShape::from_panels(Vec::new(), DVec3::ZERO), &pa)
        .unwrap();
    assert_eq!((d.index(), d.generation()), (b.index(), b.generation() + 1));
    assert!(l.panels(d).unwrap().is_empty());
    for err in [
        l.panels(b).err(),
        l.panel_record(b, 0).err(),
        l.status(b).err(),
    ] {
        assert!(matches!(
            err,
            Some(BlastError::UnknownHandle { removed: true, .. })
        ));
    }
    assert!(!l.contains(b) && l.contains(d));
    assert_eq!(l.bodies().collect::<Vec<_>>(), [a, d]);
    assert_eq!(l.body_count(), 2);
    // A handle this loader never issued, and the bits round trip.
    assert!(matches!(
        l.status(BodyHandle::from_bits(7)),
        Err(BlastError::UnknownHandle { removed: false, .. })
    ));
    assert_eq!(BodyHandle::from_bits(d.to_bits()), d);
}

#[test]
fn a_body_added_ahead_of_the_front_is_struck_as_if_it_had_been_there() {
    // No clearing and the impulse-preserving triangle: a face struck head-on receives the
    // Kingery–Bulmash reflected impulse I_r(R) per unit area.
    let mut params = LoadingParams::DEFAULT;
    params.clearing = false;
    let pane = || {
        shape(
            &Mesh::pane(0.5, 0.4, 0.01).unwrap(),
            PanelGranularity::MERGE_COPLANAR,
        )
    };
    // Off the axis, so that it does not shadow the far pane.
    let near = Pose::new(DVec3::new(1.5, 0.0, 1.5), DQuat::IDENTITY);
    let far = Pose::new(DVec3::new(0.0, 0.0, 5.0), DQuat::IDENTITY);
    // Added once the front has passed the near pane...
    let mut late = BlastLoader::new(charge(), params).unwrap();
    let n = late.add_body(pane(), &near).unwrap();
    let mut out = Vec::new();
    let mut before = 0;
    while late.front().0 < 3.0 {
        late.step(7.3e-6, |_| near, &mut out).unwrap();
        before += 1;
    }
    assert_ne!(late.status(n).unwrap(), LoadingStatus::Waiting);
    let f = late.add_body(pane(), &far).unwrap();
    let poses = [(n, near), (f, far)];
    let got = trace(&mut late, &poses, &[f], 2000, |_| {});
    assert!(late.all_finished());
    // ... as if it had been there from the start.
    let mut early = BlastLoader::new(charge(), params).unwrap();
    let n2 = early.add_body(pane(), &near).unwrap();
    let f2 = early.add_body(pane(), &far).unwrap();
    let mut want = trace(
        &mut early,
        &[(n2, near), (f2, far)],
        &[f2],
        before + 2000,
        |_| {},
    );
    assert!(want[0].drain(..before).all(|l| l == [0; 6]));
    assert_eq!(got, want);
    // The closed form: I_r(R) A on the face towards the charge, nothing on the others.
    let k = late
        .panels(f)
        .unwrap()
        .iter()
        .position(|p| p.normal.z < -0.5)
        .unwrap();
    let rec = late.panel_record(f, k).unwrap();
    let strike = rec.strike.unwrap();
    assert!((strike.distance - 4.995).abs() < 1e-12);
    let ir = charge()
        .parameters_at(strike.distance)
        .unwrap()
        .reflected_impulse;
    assert!(
        (rec.received - ir).abs() < 1e-9 * ir,
        "{} vs {ir}",
        rec.received
    );
    let impulse: f64 = got[0].iter().map(|l| f64::from_bits(l[2])).sum();
    let area = 0.5 * 0.4;
    assert!((impulse - ir * area).abs() < 1e-9 * ir * area, "{impulse}");
    for j in 0..late.panels(f).unwrap().len() {
        assert_eq!(late.panel_record(f, j).unwrap().strike.is_some(), j == k);
    }
}

#[test]
fn loader_rejects_bad_input() {
    let mut l = BlastLoader::new(charge(), LoadingParams::DEFAULT).unwrap();
    let mesh = Mesh::cuboid(DVec3::ONE).unwrap();
    let pose = Pose::new(DVec3::Z * 4.0, DQuat::IDENTITY);
    let b = l
        .add_body(shape(&mesh, PanelGranularity::PerTriangle), &pose)
        .unwrap();
    let mut out = Vec::new();
    assert!(matches!(
        l.step(0.0, |_| pose, &mut out),
        Err(BlastError::InvalidParameter {
            parameter: "dt_s",
            ..
        })
    ));
    let bad = Pose::new(DVec3::new(0.0, f64::INFINITY, 4.0), DQuat::IDENTITY);
    assert_eq!(
        l.step(1e-4, |_| bad, &mut out),
        Err(BlastError::InvalidPose {
            body: b,
            value: f64::INFINITY
        })
    );
    assert_eq!(l.time(), 0.0, "nothing advanced");
    assert!(l.add_body(brick(), &bad).is_err());
    assert!(matches!(
        l.panel_record(b, 12),
        Err(BlastError::UnknownIndex {
            what: "panel",
            index: 12,
            len: 12
        })
    ));
    assert!(l.panel_record(b, 11).is_ok());
    let mut p = LoadingParams::DEFAULT;
    p.shadow_factor = 2.0;
    assert!(BlastLoader::new(charge(), p).is_err());
}

#[test]
fn only_loaded_bodies_are_listed() {
    let [pa, _, _] = poses();
    let mut l = BlastLoader::new(charge(), LoadingParams::DEFAULT).unwrap();
    let a = l.add_body(brick(), &pa).unwrap();
    let mut out = vec![(a, BodyLoad::default())];
    l.step(1e-6, |_| pa, &mut out).unwrap();
    assert!(out.is_empty(), "the front is far from the brick");
    while l.active_panels() == 0 {
        l.step(1e-5, |_| pa, &mut out).unwrap();
    }
    l.step(1e-5, |_| pa, &mut out).unwrap();
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].0, a);
}

#[test]
fn a_panel_on_the_charge_is_an_error_that_leaves_the_loader_usable() {
    // A 0.2 m cube whose bottom face's centre is on the charge when it is struck, and a brick
    // elsewhere.
    let cube = shape(
        &Mesh::cuboid(DVec3::splat(0.2)).unwrap(),
        PanelGranularity::MERGE_COPLANAR,
    );
    let cube_pose = Pose::new(DVec3::new(0.0, 0.0, 0.1), DQuat::IDENTITY);
    // The charge exactly at the bottom panel's centre, as the loader computes it.
    let bottom = cube
        .panels
        .iter()
        .find(|p| p.normal.z < -0.9)
        .expect("a bottom face");
    let at = cube_pose.transform_point(bottom.centre);
    let charge = Charge::new(at, 1.0, Burst::FreeAir).unwrap();
    let run = |with_cube: bool| {
        // No occlusion: the cube would shadow the brick, which is not what this is about.
        let params = LoadingParams {
            occlusion: false,
            ..LoadingParams::DEFAULT
        };
        let mut loader = BlastLoader::new(charge, params).unwrap();
        let brick_pose = poses()[1];
        let b = loader.add_body(brick(), &brick_pose).unwrap();
        // Added where its bottom faces the charge, then moved (by the engine) onto it.
        let added = Pose::new(cube_pose.position + DVec3::Z, DQuat::IDENTITY);
        let c = with_cube.then(|| loader.add_body(cube.clone(), &added).unwrap());
        let (mut errors, mut total, mut out) = (0, DVec3::ZERO, Vec::new());
        for _ in 0..20_000 {
            let result = loader.step(
                1e-5,
                |h| if h == b { brick_pose } else { cube_pose },
                &mut out,
            );
            if let Err(e) = result {
                assert!(e.to_string().contains("panel_distance_m"), "{e}");
                errors += 1;
            }
            total += out
                .iter()
                .filter(|(h, _)| *h == b)
                .map(|(_, l)| l.impulse)
                .sum::<DVec3>();
            if loader.all_finished() {
                break;
            }
        }
        assert!(loader.all_finished(), "the loader must finish");
        if let Some(c) = c {
            assert_eq!(errors, 1, "one panel on the charge, one error");
            // The cube's other faces were loaded: it finished with a record of its strike.
            assert!(loader.status(c).is_ok());
        }
        total
    };
    // The brick's impulse is the same to the bit with or without the broken cube.
    let (with, without) = (run(true), run(false));
    assert_eq!(
        with.to_array().map(f64::to_bits),
        without.to_array().map(f64::to_bits)
    );
    assert!(with.length() > 0.0);
}
