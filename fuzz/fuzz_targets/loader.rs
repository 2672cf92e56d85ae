//! `BlastLoader`: any charge, loading parameters, body shapes (meshes, or panels written field by
//! field, bypassing `Panel::new`), poses (NaN, huge, unnormalised), time steps, removals and
//! stale handles. Bad input must come back as a `BlastError`, never a panic; the loader keeps
//! its documented promises (poses asked for live handles only, loads reported for live bodies).
//!
//! Work limits (not validity limits): at most 64 operations, and a `Subdivide` granularity
//! that would give more than 1024 panels per body is skipped.
#![no_main]

mod common;

use std::collections::BTreeMap;

use arbitrary::Arbitrary;
use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::glam::{DQuat, DVec3};
use blast_core::loading::{
    BlastLoader, BodyHandle, BodyShape, FrontModel, LoadingModel, LoadingParams, PulseShape,
};
use blast_core::mesh::Mesh;
use blast_core::panel::{Panel, PanelGranularity};
use common::Num;
use libfuzzer_sys::fuzz_target;

fn v3(v: [Num; 3]) -> DVec3 {
    DVec3::from_array(common::vec3(v))
}

#[derive(Arbitrary, Debug, Clone, Copy)]
struct PoseIn {
    position: [Num; 3],
    rotation: [Num; 4],
    /// Through `Pose::new` (normalised) or the fields (any quaternion).
    normalise: bool,
}

impl PoseIn {
    fn pose(self) -> Pose {
        let [x, y, z, w] = self.rotation.map(Num::get);
        let rotation = DQuat::from_xyzw(x, y, z, w);
        let position = v3(self.position);
        if self.normalise {
            Pose::new(position, rotation)
        } else {
            Pose { position, rotation }
        }
    }
}

#[derive(Arbitrary, Debug)]
enum Granularity {
    PerTriangle,
    Merge(Num, Num),
    Subdivide(Num),
}

#[derive(Arbitrary, Debug)]
struct PanelIn {
    centre: [Num; 3],
    normal: [Num; 3],
    area: Num,
    checked: bool,
}

#[derive(Arbitrary, Debug)]
enum ShapeIn {
    Cuboid([Num; 3]),
    Pane(Num, Num, Num),
    Panels(Vec<PanelIn>),
}

#[derive(Arbitrary, Debug)]
struct BodyIn {
    shape: ShapeIn,
    granularity: Granularity,
    center_of_mass: Option<[Num; 3]>,
    front_half_size: Option<Num>,
    occluder: bool,
}

#[derive(Arbitrary, Debug)]
enum Op {
    Add(BodyIn, PoseIn),
    Remove(u8),
    Step {
        dt: Num,
        /// New poses for the bodies, in the order they were added.
        moves: Vec<Option<PoseIn>>,
    },
    Query(u8, u16),
}

#[derive(Arbitrary, Debug)]
struct Input {
    position: [Num; 3],
    mass: Num,
    surface: bool,
    /// Through `Charge::new` or the public fields.
    checked_charge: bool,
    quasi_static: bool,
    pulse: u8,
    clearing: bool,
    drag_coefficient: Num,
    occlusion: bool,
    shadow_factor: Num,
    arrival_time: bool,
    max_front_step: Num,
    ops: Vec<Op>,
}

fn shape(b: &BodyIn) -> Option<Result<BodyShape, blast_core::BlastError>> {
    let granularity = match b.granularity {
        Granularity::PerTriangle => PanelGranularity::PerTriangle,
        Granularity::Merge(a, d) => PanelGranularity::MergeCoplanar {
            angle_tolerance: a.get(),
            distance_tolerance: d.get(),
        },
        Granularity::Subdivide(a) => PanelGranularity::Subdivide { max_area: a.get() },
    };
    let com = b.center_of_mass.map(v3);
    let from_mesh = |mesh: Result<Mesh, blast_core::BlastError>| {
        let mesh = mesh?;
        if let PanelGranularity::Subdivide { max_area } = granularity {
            // Work limit: at most ~1024 panels.
            if max_area.is_finite() && max_area > 0.0 && max_area < mesh.surface_area() / 1024.0 {
                return Ok(None);
            }
        }
        let mut s = BodyShape::from_mesh(&mesh, com.unwrap_or(DVec3::ZERO), granularity)?;
        if !b.occluder {
            s.occluder = None;
        }
        s.front_half_size = b.front_half_size.map(Num::get);
        Ok(Some(s))
    };
    let shape = match &b.shape {
        ShapeIn::Cuboid(size) => from_mesh(Mesh::cuboid(v3(*size))),
        ShapeIn::Pane(w, h, t) => from_mesh(Mesh::pane(w.get(), h.get(), t.get())),
        ShapeIn::Panels(panels) => {
            let mut list = Vec::new();
            for p in panels.iter().take(64) {
                let (centre, normal, area) = (v3(p.centre), v3(p.normal), p.area.get());
                if p.checked {
                    match Panel::new(centre, normal, area, 0) {
                        Ok(panel) => list.push(panel),
                        Err(e) => return Some(Err(e)),
                    }
                } else {
                    list.push(Panel {
                        centre,
                        normal,
                        area,
                        body: 0,
                    });
                }
            }
            let mut s = BodyShape::from_panels(list, com.unwrap_or(DVec3::ZERO));
            s.front_half_size = b.front_half_size.map(Num::get);
            Ok(Some(s))
        }
    };
    shape.transpose()
}

fuzz_target!(|input: Input| {
    let position = v3(input.position);
    let burst = if input.surface {
        Burst::Surface
    } else {
        Burst::FreeAir
    };
    let charge = if input.checked_charge {
        match Charge::new(position, input.mass.get(), burst) {
            Ok(c) => c,
            Err(_) => return,
        }
    } else {
        Charge {
            position,
            tnt_mass: input.mass.get(),
            burst,
        }
    };
    let mut params = LoadingParams::DEFAULT;
    params.model = if input.quasi_static {
        LoadingModel::QuasiStatic
    } else {
        LoadingModel::Translatory
    };
    params.pulse_shape = match input.pulse % 4 {
        0 => PulseShape::TriangularPeriod,
        1 => PulseShape::TriangularImpulse,
        k => PulseShape::Friedlander {
            negative_phase: k == 3,
        },
    };
    params.clearing = input.clearing;
    params.drag_coefficient = input.drag_coefficient.get();
    params.occlusion = input.occlusion;
    params.shadow_factor = input.shadow_factor.get();
    params.front = if input.arrival_time {
        FrontModel::ArrivalTime
    } else {
        FrontModel::PredictorCorrector
    };
    params.max_front_step = input.max_front_step.get();
    let Ok(mut loader) = BlastLoader::new(charge, params) else {
        return;
    };
    // Every handle issued, live or removed, and the engine's pose of each live one.
    let mut issued: Vec<BodyHandle> = Vec::new();
    let mut poses: BTreeMap<BodyHandle, Pose> = BTreeMap::new();
    let mut loads = Vec::new();
    for op in input.ops.iter().take(64) {
        match op {
            Op::Add(body, pose) => match shape(body) {
                None | Some(Err(_)) => {}
                Some(Ok(shape)) => {
                    let pose = pose.pose();
                    if let Ok(h) = loader.add_body(shape, &pose) {
                        assert!(!poses.contains_key(&h), "a fresh handle is new");
                        issued.push(h);
                        poses.insert(h, pose);
                    }
                }
            },
            Op::Remove(k) => {
                if let Some(&h) = issued.get(usize::from(*k) % issued.len().max(1)) {
                    let was_live = poses.remove(&h).is_some();
                    assert_eq!(loader.remove_body(h).is_ok(), was_live);
                }
            }
            Op::Step { dt, moves } => {
                let live: Vec<BodyHandle> = poses.keys().copied().collect();
                for (h, m) in live.iter().zip(moves) {
                    if let Some(m) = m {
                        poses.insert(*h, m.pose());
                    }
                }
                let result = loader.step(
                    dt.get(),
                    |h| {
                        *poses
                            .get(&h)
                            .expect("poses are asked for live handles only")
                    },
                    &mut loads,
                );
                if let Err(e) = result {
                    assert!(!e.to_string().contains('\n'));
                }
                for (h, _) in &loads {
                    assert!(poses.contains_key(h), "loads are for live bodies only");
                }
            }
            Op::Query(k, panel) => {
                if let Some(&h) = issued.get(usize::from(*k) % issued.len().max(1)) {
                    let live = poses.contains_key(&h);
                    assert_eq!(loader.contains(h), live);
                    assert_eq!(loader.status(h).is_ok(), live);
                    assert_eq!(loader.panels(h).is_ok(), live);
                    let _ = loader.panel_record(h, usize::from(*panel));
                }
            }
        }
    }
    assert_eq!(loader.body_count(), poses.len());
    let _ = loader.all_finished();
    let _ = loader.active_panels();
});
