//! The scene bake: a scene → fractured panes → the blast simulation → sampled poses → glTF.
//!
//! [`simulate`] runs a [`LoadedScene`] into a [`Baked`] animation (body meshes and sampled
//! poses); [`Baked::to_document`] turns it into a glTF [`Document`]; [`bake`] does both and
//! writes the files the `bake` command writes. The viewer uses the same functions.
//!
//! # What happens, in order
//!
//! 1. Every object (arrays expanded) becomes a closed mesh in its own frame: a box, a pane, or
//!    the triangles of a glTF file. A charge inside an object is refused.
//! 2. Each pane with a fracture mode is cracked (see [`crate::shards`]): the
//!    coupled mode asks the fracture crate for the crack length that the peak pressure on the
//!    pane gives, starting the cracks at the point of the pane nearest the charge; the manual
//!    mode uses the scene's parameters. Every fragment becomes an extruded shard, a rigid body
//!    of its own with the fracture crate's exact mass properties.
//! 3. The bodies go into a [`World`] with every charge (each with its own front and detonation
//!    time; the pulses on a panel add, see [`World::with_charges`] for what that superposition
//!    leaves out); fixed objects (walls, frames) take no load and do not move, but they cast
//!    blast shadows. The world is stepped at the loading time step until every
//!    body has finished loading, then at the ballistic time step, and every body's pose is
//!    sampled at the output frame rate.
//! 4. With `[simulation] contacts = "full"` or `"ground"`, rapier3d moves the bodies instead
//!    (see [`crate::contacts`]): the world computes the blast loads at rapier's poses each
//!    loading step, rapier integrates them with gravity and contacts, and the animation ends
//!    once everything is at rest.

use std::path::{Path, PathBuf};
use std::time::Instant;

use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::loading::BodyShape;
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::PanelGranularity;
use blast_core::sim::{SimParams, World};
use glam::{DQuat, DVec3, EulerRot};

use crate::contacts::{BodySetup, ContactWorld, Shape};
use crate::error::{BakeError, SceneError};
use crate::glb::{self, AlphaMode, Document, Material};
use crate::mesh_io;
use crate::scene::{BurstSpec, Contacts, LoadedScene, ObjectSpec, ShapeSpec};
use crate::shards::{PaneJob, PaneReport, fracture_pane};

/// Settings of [`simulate`] that override the scene's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Crack-pattern seed.
    pub seed: Option<u64>,
    /// Animation samples per second.
    pub fps: Option<f64>,
    /// Animation length, s.
    pub duration: Option<f64>,
}

/// The materials the bake knows: name, density (kg/m³), linear RGBA colour, roughness.
const MATERIALS: &[(&str, f64, [f32; 4], f32)] = &[
    ("glass", 2500.0, [0.85, 0.93, 0.95, 0.25], 0.05),
    ("brick", 1900.0, [0.55, 0.22, 0.14, 1.0], 0.9),
    ("concrete", 2400.0, [0.6, 0.6, 0.58, 1.0], 0.95),
    ("frame", 600.0, [0.45, 0.3, 0.18, 1.0], 0.7),
    ("wood", 600.0, [0.5, 0.35, 0.2, 1.0], 0.7),
    ("steel", 7850.0, [0.6, 0.62, 0.65, 1.0], 0.35),
];

/// Index of the shard-side ("interior") material in [`Baked::materials`].
const INTERIOR: usize = MATERIALS.len();

fn material_index(name: &str) -> Option<usize> {
    MATERIALS.iter().position(|m| m.0 == name)
}

/// The bake's material called `name` (`glass`, `brick`, `concrete`, `frame`, `wood`, `steel`,
/// `glass-interior` for the shards' broken edges, or `ground` for the floor), as it writes it into the glTF.
pub fn material(name: &str) -> Option<Material> {
    materials()
        .into_iter()
        .chain([ground_material()])
        .find(|m| m.name == name)
}

/// Every material the bake writes, in the order of [`Baked::materials`].
fn materials() -> Vec<Material> {
    let mut out: Vec<Material> = MATERIALS
        .iter()
        .map(|&(name, _, color, roughness)| {
            let glass = name == "glass";
            Material {
                name: name.into(),
                base_color: color,
                metallic: if name == "steel" { 1.0 } else { 0.0 },
                roughness,
                alpha_mode: if glass {
                    AlphaMode::Blend
                } else {
                    AlphaMode::Opaque
                },
                transmission: glass.then_some(1.0),
                double_sided: glass,
            }
        })
        .collect();
    out.push(Material {
        name: "glass-interior".into(),
        base_color: [0.55, 0.75, 0.7, 0.85],
        metallic: 0.0,
        roughness: 0.3,
        alpha_mode: AlphaMode::Blend,
        transmission: None,
        double_sided: false,
    });
    out
}

/// The floor's material, after [`materials`] in a document with a floor.
fn ground_material() -> Material {
    Material {
        name: "ground".into(),
        base_color: [0.32, 0.32, 0.3, 1.0],
        metallic: 0.0,
        roughness: 0.95,
        alpha_mode: AlphaMode::Opaque,
        transmission: None,
        double_sided: false,
    }
}

/// Index of the floor's material in a document with a floor.
const GROUND_MATERIAL: usize = MATERIALS.len() + 1;

/// One body of a baked animation.
#[derive(Clone, Debug)]
pub struct BakedBody {
    /// Node name.
    pub name: String,
    /// Index into [`Baked::meshes`].
    pub mesh: usize,
    /// True for fixed objects (they never move).
    pub fixed: bool,
    /// True for a fracture shard.
    pub fragment: bool,
    /// Pose at each sample time.
    pub poses: Vec<Pose>,
    /// Mass, kg.
    pub mass: f64,
    /// Area of the largest face (a shard's front), m².
    pub front_area: f64,
    /// Time the body finished loading, s (`None` if never loaded).
    pub loading_finished: Option<f64>,
    /// Speed when loading finished (or at the end), m/s.
    pub speed_after_loading: f64,
    /// Index of the body in [`Baked::world`] (`None` for fixed objects).
    pub world_index: Option<usize>,
}

/// Seconds spent in each phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Reading the scene and building meshes.
    pub setup: f64,
    /// Crack growth, fragments, triangulation, shards.
    pub fracture: f64,
    /// The blast simulation and sampling.
    pub simulate: f64,
    /// Building and writing the output files.
    pub write: f64,
}

/// A baked animation, ready to write or to play back.
#[derive(Debug)]
pub struct Baked {
    /// The scene it came from.
    pub scene: LoadedScene,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Bodies, in node order.
    pub bodies: Vec<BakedBody>,
    /// Render meshes (shared between identical bodies).
    pub meshes: Vec<glb::Mesh>,
    /// Materials referenced by the meshes.
    pub materials: Vec<Material>,
    /// Panes that were considered for fracture.
    pub panes: Vec<PaneReport>,
    /// The simulation at its end (for per-panel pulses and curves).
    pub world: World,
    /// Phase times.
    pub timings: Timings,
    /// What the contact simulation measured (`None` without contacts).
    pub contacts: Option<ContactSummary>,
}

/// An object after expansion of arrays, in world coordinates.
struct Instance<'a> {
    name: String,
    spec: &'a ObjectSpec,
    pose: Pose,
    /// For copies of an array: half the smaller side of the whole array, m, used as the
    /// clearing size S of every copy (a wall clears round its own edges, not round each brick).
    front_half_size: Option<f64>,
}

/// The index in [`materials`] of the instance's material (default: glass for panes, concrete
/// otherwise).
fn material_of(scene: &LoadedScene, inst: &Instance<'_>) -> Result<usize, BakeError> {
    let spec = inst.spec;
    let name = spec.material.as_deref().unwrap_or(match spec.shape {
        ShapeSpec::Pane { .. } => "glass",
        _ => "concrete",
    });
    material_index(name).ok_or_else(|| BakeError::UnknownMaterial {
        scene: scene.source.clone(),
        object: inst.name.clone(),
        material: name.into(),
        known: MATERIALS.iter().map(|m| m.0).collect::<Vec<_>>().join(", "),
    })
}

/// The scene at rest, before any simulation, as a document: one node per object (per copy of
/// an array), panes whole, with the materials and render meshes the bake writes. The viewer
/// shows this as its preview, so that what it shows before Simulate is what the bake starts
/// from.
///
/// # Errors
/// A [`BakeError`] for a scene that fails its checks, an unknown material or an unreadable
/// glTF mesh.
pub fn rest_document(scene: &LoadedScene) -> Result<Document, BakeError> {
    scene.check()?;
    let mut doc = Document {
        materials: materials(),
        ..Document::default()
    };
    let mut mesh_keys: Vec<String> = Vec::new();
    for inst in &expand(scene) {
        let spec = inst.spec;
        let material = material_of(scene, inst)?;
        let key = format!("{:?}|{material}", spec.shape);
        let mesh = match mesh_keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                let closed = object_mesh(scene, spec)?;
                doc.meshes
                    .push(flat_render_mesh(&spec.name, &closed, material));
                mesh_keys.push(key);
                doc.meshes.len() - 1
            }
        };
        doc.nodes.push(glb::Node {
            name: inst.name.clone(),
            mesh: Some(mesh),
            translation: inst.pose.position.as_vec3().to_array(),
            rotation: inst.pose.rotation.as_quat().normalize().to_array(),
        });
    }
    Ok(doc)
}

fn expand(scene: &LoadedScene) -> Vec<Instance<'_>> {
    let mut out = Vec::new();
    for o in &scene.scene.objects {
        let [rx, ry, rz] = o.rotation_deg.map(f64::to_radians);
        let rotation = DQuat::from_euler(EulerRot::ZYX, rz, ry, rx);
        let origin = DVec3::from_array(o.position);
        match &o.array {
            None => out.push(Instance {
                name: o.name.clone(),
                spec: o,
                pose: Pose::new(origin, rotation),
                front_half_size: None,
            }),
            Some(a) => {
                let extent = (f64::from(a.count[0]) * a.spacing[0])
                    .min(f64::from(a.count[1]) * a.spacing[1]);
                for row in 0..a.count[1] {
                    let shifted = a.running_bond && row % 2 == 1;
                    let columns = if shifted {
                        a.count[0].saturating_sub(1).max(1)
                    } else {
                        a.count[0]
                    };
                    for col in 0..columns {
                        let dx = a.spacing[0] * (f64::from(col) + if shifted { 0.5 } else { 0.0 });
                        let offset = rotation * DVec3::new(dx, a.spacing[1] * f64::from(row), 0.0);
                        out.push(Instance {
                            name: format!("{}-{row}-{col}", o.name),
                            spec: o,
                            pose: Pose::new(origin + offset, rotation),
                            front_half_size: Some(0.5 * extent),
                        });
                    }
                }
            }
        }
    }
    out
}

/// Every charge of the scene as blast-core sees it (TNT equivalent) with its detonation time.
fn charges_of(scene: &LoadedScene) -> Result<Vec<(Charge, f64)>, BakeError> {
    if scene.scene.charges.is_empty() {
        return Err(SceneError::Invalid {
            scene: scene.source.clone(),
            problem: "the scene needs at least one [[charges]] entry".into(),
        }
        .into());
    }
    if scene.scene.charges.len() > MAX_CHARGES {
        return Err(BakeError::TooManyCharges {
            scene: scene.source.clone(),
            count: scene.scene.charges.len(),
        });
    }
    (0..scene.scene.charges.len())
        .map(|index| charge(scene, index))
        .collect()
}

/// Charge `index` of the scene as blast-core sees it (TNT equivalent, by the pressure factor)
/// with its detonation time, s: what the bake simulates (the viewer's plots use it too).
///
/// # Errors
/// A [`BakeError`] for an unknown explosive or an invalid charge, or `charges` for an index
/// out of range.
pub fn charge(scene: &LoadedScene, index: usize) -> Result<(Charge, f64), BakeError> {
    let at = format!("charges[{index}]");
    let Some(c) = scene.scene.charges.get(index) else {
        return Err(BakeError::blast(
            &scene.source,
            &at,
            blast_core::BlastError::UnknownIndex {
                what: "charge",
                index,
                len: scene.scene.charges.len(),
            },
        ));
    };
    let explosive = c.explosive().map_err(|error| BakeError::UnknownExplosive {
        scene: scene.source.clone(),
        index,
        error,
    })?;
    let burst = match c.burst {
        BurstSpec::FreeAir => Burst::FreeAir,
        BurstSpec::Surface => Burst::Surface,
    };
    let w = explosive
        .validate()
        .map_err(|e| BakeError::blast(&scene.source, &at, e))?
        .tnt_equivalent_mass(c.mass);
    let charge = Charge::new(DVec3::from_array(c.position), w, burst)
        .map_err(|e| BakeError::blast(&scene.source, &at, e))?;
    Ok((charge, c.detonation_time))
}

/// The most charges a scene may have (each has its own loader over every body).
pub const MAX_CHARGES: usize = 16;

/// The object's closed mesh in its own frame.
fn object_mesh(scene: &LoadedScene, spec: &ObjectSpec) -> Result<Mesh, BakeError> {
    let named = |e| BakeError::blast(&scene.source, format!("object '{}'", spec.name), e);
    match &spec.shape {
        ShapeSpec::Box { size } => Mesh::cuboid(DVec3::from_array(*size)).map_err(named),
        ShapeSpec::Pane {
            width,
            height,
            thickness,
        } => Mesh::pane(*width, *height, *thickness).map_err(named),
        ShapeSpec::Gltf { path, scale } => {
            let full: PathBuf = if path.is_absolute() {
                path.clone()
            } else {
                scene.base_dir.join(path)
            };
            let tri = mesh_io::load_gltf(&full, *scale)?;
            Mesh::new(tri.positions, tri.triangles).map_err(|e| BakeError::MeshFile {
                path: full.clone(),
                problem: format!("{e} (the bake needs a closed, outward-facing triangle mesh)"),
            })
        }
    }
}

/// Whether world point `p` is inside the closed mesh (ray parity along a skewed direction, so
/// that the ray misses edges and vertices of axis-aligned meshes).
fn contains(mesh: &Mesh, pose: &Pose, p: DVec3) -> bool {
    let local = pose.inverse_transform_point(p);
    let (lo, hi) = mesh.aabb();
    if local.cmplt(lo).any() || local.cmpgt(hi).any() {
        return false;
    }
    let dir = DVec3::new(1.0, 0.000_123_7, 0.000_271_3).normalize();
    let mut crossings = 0;
    for i in 0..mesh.triangles().len() {
        let [a, b, c] = mesh.corners(i);
        // Möller–Trumbore.
        let e1 = b - a;
        let e2 = c - a;
        let h = dir.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-15 {
            continue;
        }
        let s = local - a;
        let u = s.dot(h) / det;
        if !(0.0..=1.0).contains(&u) {
            continue;
        }
        let q = s.cross(e1);
        let v = dir.dot(q) / det;
        if v < 0.0 || u + v > 1.0 {
            continue;
        }
        if e2.dot(q) / det > 0.0 {
            crossings += 1;
        }
    }
    crossings % 2 == 1
}

/// A flat-shaded render mesh of a closed mesh, as the bake writes whole objects: one vertex per
/// triangle corner, face normals, UVs projected on the face's dominant plane, one primitive of
/// `material`.
pub fn flat_render_mesh(name: &str, mesh: &Mesh, material: usize) -> glb::Mesh {
    let mut vertices = Vec::with_capacity(mesh.triangles().len() * 3);
    let mut indices = Vec::with_capacity(mesh.triangles().len() * 3);
    for i in 0..mesh.triangles().len() {
        let c = mesh.corners(i);
        let n = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero();
        let axis = n.abs().max_position();
        for p in c {
            let uv = match axis {
                0 => [p.z, p.y],
                1 => [p.x, p.z],
                _ => [p.x, p.y],
            };
            indices.push(vertices.len() as u32);
            vertices.push(glb::Vertex {
                position: p.as_vec3().to_array(),
                normal: n.as_vec3().to_array(),
                uv: [uv[0] as f32, uv[1] as f32],
            });
        }
    }
    glb::Mesh {
        name: name.into(),
        vertices,
        primitives: vec![glb::Primitive { indices, material }],
    }
}

/// Runs `scene` into a baked animation.
///
/// # Errors
/// A [`BakeError`] naming the scene file or mesh file and the problem; nothing is written.
pub fn simulate(
    scene: &LoadedScene,
    overrides: &Overrides,
    mut progress: impl FnMut(f64),
) -> Result<Baked, BakeError> {
    // A scene built or changed in code gets the same checks as one read from a file.
    scene.check()?;
    let t0 = Instant::now();
    let mut timings = Timings::default();
    let sim_spec = &scene.scene.simulation;
    let fps = overrides.fps.unwrap_or(scene.scene.output.fps);
    let duration = overrides.duration.unwrap_or(sim_spec.max_duration());
    let seed = overrides.seed.unwrap_or(sim_spec.seed);
    if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
        return Err(BakeError::argument("fps", fps, "a number in [1, 1000]"));
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= 60.0) {
        return Err(BakeError::argument(
            "duration",
            duration,
            "a number of seconds in (0, 60]",
        ));
    }
    let charges = charges_of(scene)?;
    let mut params = SimParams::DEFAULT;
    params.gravity = DVec3::from_array(sim_spec.gravity);
    params.air_density = sim_spec.air_density;
    params.damping = sim_spec.damping;
    params.loading.occlusion = sim_spec.occlusion;
    let mut world = World::with_charges(&charges, params)
        .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
    let blast_charges: Vec<Charge> = charges.iter().map(|c| c.0).collect();

    let materials = materials();
    let mut meshes: Vec<glb::Mesh> = Vec::new();
    let mut mesh_keys: Vec<String> = Vec::new();
    let mut bodies: Vec<BakedBody> = Vec::new();
    let mut panes = Vec::new();

    let mut setups: Vec<BodySetup> = Vec::new();
    let mut pane_count = 0u32;
    let instances = expand(scene);
    for inst in &instances {
        let spec = inst.spec;
        let mesh = object_mesh(scene, spec)?;
        if let Some(charge) = blast_charges
            .iter()
            .find(|c| contains(&mesh, &inst.pose, c.position))
        {
            return Err(BakeError::ChargeInside {
                scene: scene.source.clone(),
                position: charge.position.to_array(),
                object: inst.name.clone(),
            });
        }
        let is_pane = matches!(spec.shape, ShapeSpec::Pane { .. });
        let material = material_of(scene, inst)?;
        let density = spec.density.unwrap_or(MATERIALS[material].1);

        if is_pane && !spec.fixed {
            let tf = Instant::now();
            let (report, shards) = fracture_pane(&PaneJob {
                scene,
                name: inst.name.as_str(),
                spec,
                pose: &inst.pose,
                charges: &blast_charges,
                seed,
                density,
                material,
                interior: INTERIOR,
            })?;
            timings.fracture += tf.elapsed().as_secs_f64();
            panes.push(report);
            if let Some(shards) = shards {
                let pane = pane_count;
                pane_count += 1;
                for (k, shard) in shards.into_iter().enumerate() {
                    let id = world
                        .add_body_with_mass(
                            &shard.mesh,
                            shard.mass,
                            PanelGranularity::MERGE_COPLANAR,
                            shard.pose,
                        )
                        .map_err(|e| {
                            BakeError::blast(
                                &scene.source,
                                format!("object '{}' shard {k}", inst.name),
                                e,
                            )
                        })?;
                    setups.push(BodySetup {
                        shape: Shape::Pieces(shard.pieces),
                        pane: Some(pane),
                        fixed: false,
                        world_index: id,
                        name: format!("object '{}' shard {k}", inst.name),
                    });
                    meshes.push(shard.render);
                    mesh_keys.push(String::new());
                    bodies.push(BakedBody {
                        name: format!("{}-shard-{k}", inst.name),
                        mesh: meshes.len() - 1,
                        fixed: false,
                        fragment: true,
                        poses: Vec::new(),
                        mass: shard.mass.mass,
                        front_area: shard.front_area,
                        loading_finished: None,
                        speed_after_loading: 0.0,
                        world_index: Some(id),
                    });
                }
                continue;
            }
        }

        // Whole objects share a render mesh when their shape and material are the same.
        let key = format!("{:?}|{material}", spec.shape);
        let mesh_index = match mesh_keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                meshes.push(flat_render_mesh(&spec.name, &mesh, material));
                mesh_keys.push(key);
                meshes.len() - 1
            }
        };
        let mass = MassProperties::from_mesh(&mesh, density)
            .map_err(|e| BakeError::blast(&scene.source, format!("object '{}'", inst.name), e))?;
        let granularity = if is_pane {
            PanelGranularity::MERGE_COPLANAR
        } else {
            PanelGranularity::Subdivide {
                max_area: subdivision_area(&mesh),
            }
        };
        let id = if spec.fixed {
            world.add_fixed_body(&mesh, inst.pose)
        } else {
            BodyShape::from_mesh(&mesh, mass.center_of_mass, granularity).and_then(|mut shape| {
                shape.front_half_size = inst.front_half_size;
                world.add_body_from_parts(mass, shape, inst.pose)
            })
        };
        let id =
            id.map_err(|e| BakeError::blast(&scene.source, format!("object '{}'", inst.name), e))?;
        let shape = match spec.shape {
            ShapeSpec::Box { .. } | ShapeSpec::Pane { .. } => {
                let (lo, hi) = mesh.aabb();
                Shape::Cuboid {
                    centre: 0.5 * (lo + hi),
                    half: 0.5 * (hi - lo),
                }
            }
            ShapeSpec::Gltf { .. } if spec.fixed => {
                Shape::TriMesh(mesh.vertices().to_vec(), mesh.triangles().to_vec())
            }
            ShapeSpec::Gltf { .. } => Shape::Hull(mesh.vertices().to_vec()),
        };
        setups.push(BodySetup {
            shape,
            pane: None,
            fixed: spec.fixed,
            world_index: id,
            name: format!("object '{}'", inst.name),
        });
        bodies.push(BakedBody {
            name: inst.name.clone(),
            mesh: mesh_index,
            fixed: spec.fixed,
            fragment: false,
            poses: Vec::new(),
            mass: mass.mass,
            front_area: 0.0,
            loading_finished: None,
            speed_after_loading: 0.0,
            world_index: Some(id),
        });
    }

    // Simulate and sample.
    // Reading the scene, building meshes and bodies; the fracture step is timed on its own.
    timings.setup = t0.elapsed().as_secs_f64() - timings.fracture;
    let ts = Instant::now();
    let frames = (duration * fps).round().max(1.0) as usize;
    let times: Vec<f64> = (0..=frames).map(|k| k as f64 / fps).collect();
    let (times, contacts) = if sim_spec.contacts == Contacts::None {
        run_ballistic(scene, &mut world, &mut bodies, &times, &mut progress)?;
        (times, None)
    } else {
        let mut contact = ContactWorld::new(
            &scene.source,
            &world,
            setups,
            scene.scene.ground.as_ref(),
            sim_spec.contacts,
        )?;
        let (times, summary) = run_contacts(
            scene,
            &mut world,
            &mut contact,
            &mut bodies,
            &times,
            &mut progress,
        )?;
        (times, Some(summary))
    };
    timings.simulate = ts.elapsed().as_secs_f64();
    Ok(Baked {
        scene: scene.clone(),
        times,
        bodies,
        meshes,
        materials,
        panes,
        world,
        timings,
        contacts,
    })
}

/// The paper's ballistic flight: `world` steps at the loading time step until every body has
/// finished loading, then at the ballistic one; every body's pose is sampled at `times`.
fn run_ballistic(
    scene: &LoadedScene,
    world: &mut World,
    bodies: &mut [BakedBody],
    times: &[f64],
    progress: &mut impl FnMut(f64),
) -> Result<(), BakeError> {
    let sim_spec = &scene.scene.simulation;
    let mut loaded_seen = vec![false; bodies.len()];
    for (k, &t) in times.iter().enumerate() {
        while world.time() < t - 1e-12 {
            let dt = if world.all_loaded() {
                sim_spec.ballistic_dt
            } else {
                sim_spec.dt
            };
            let dt = dt.min(t - world.time()).max(1e-9);
            world
                .step(dt)
                .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
            note_finished(world, bodies, &mut loaded_seen, |_, id| {
                world.body(id).map_or(0.0, |r| r.linear_velocity().length())
            });
        }
        for b in bodies.iter_mut() {
            let pose = b
                .world_index
                .and_then(|id| world.body(id).ok())
                .map(|r| r.pose())
                .unwrap_or_default();
            b.poses.push(pose);
        }
        progress((k + 1) as f64 / times.len() as f64);
    }
    Ok(())
}

/// Records when each body that has just finished loading did, and its speed then
/// (`speed(body index, world index)`); `seen` marks the bodies already recorded.
fn note_finished(
    world: &World,
    bodies: &mut [BakedBody],
    seen: &mut [bool],
    speed: impl Fn(usize, usize) -> f64,
) {
    for (i, (b, seen)) in bodies.iter_mut().zip(seen.iter_mut()).enumerate() {
        if *seen {
            continue;
        }
        if let Some(id) = b.world_index
            && let Ok(Some(at)) = world.loading_finished_at(id)
        {
            *seen = true;
            b.loading_finished = Some(at);
            b.speed_after_loading = speed(i, id);
        }
    }
}

/// Kinetic plus potential energy of the moving bodies in `world`, J.
fn world_energy(world: &World, bodies: &[BakedBody], ground: f64) -> f64 {
    let g = world.params().gravity;
    bodies
        .iter()
        .filter(|b| !b.fixed)
        .filter_map(|b| world.body(b.world_index?).ok())
        .map(|r| r.kinetic_energy() - r.mass() * g.dot(r.center_of_mass() - DVec3::Y * ground))
        .sum()
}

/// How long every moving body must stay slow to count as at rest, s.
const REST_HOLD: f64 = 0.25;
/// With contacts during the loading (bodies touching at the start), rapier's step while the
/// blast still loads, s: the world integrates the pulses at `dt` within it, at the poses of
/// rapier's last step, and rapier gets each body's summed impulse (see `crate::contacts`).
pub const LOADING_CONTACT_DT: f64 = 5e-4;

/// What the contact simulation of a bake measured ([`Baked::contacts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSummary {
    /// When every moving body had come to rest, s (`None` if they had not by the end). The
    /// animation ends there.
    pub rest_time: Option<f64>,
    /// Kinetic plus potential energy of the moving bodies at each sample, J.
    pub energy: Vec<f64>,
    /// The first sample at which every body had finished loading.
    pub loaded_at_sample: Option<usize>,
    /// Bodies frozen in place once they had settled (see [`crate::contacts`]).
    pub frozen: usize,
}

/// The contact simulation: blast loading into rapier at `dt`, then rapier alone at
/// `contact_dt`, sampled at `times` until every moving body has been at rest for
/// [`REST_HOLD`] (the animation ends at the first sample of that stretch) or the last time.
fn run_contacts(
    scene: &LoadedScene,
    world: &mut World,
    contact: &mut ContactWorld,
    bodies: &mut [BakedBody],
    times: &[f64],
    progress: &mut impl FnMut(f64),
) -> Result<(Vec<f64>, ContactSummary), BakeError> {
    let sim_spec = &scene.scene.simulation;
    let mut time = 0.0;
    let mut sampled = Vec::new();
    let mut loaded_seen = vec![false; bodies.len()];
    let mut slow_since: Option<(usize, f64)> = None;
    let mut energy = Vec::new();
    let mut loaded_at_sample = None;
    let mut rest_time = None;
    let ground = scene.scene.ground.map_or(0.0, |g| g.height);
    // Nothing in contact at the start (a pane in its frame, not a stacked wall): the blast
    // loading runs in blast-core's own integrator, exactly as without contacts, and rapier
    // takes the bodies over when it ends.
    let mut in_world = !contact.touching_at_start();
    let sample_dt = times.get(1).copied().unwrap_or(1.0);
    for (k, &t) in times.iter().enumerate() {
        while time < t - 1e-12 {
            if in_world {
                let dt = sim_spec.dt.min(t - time).max(1e-9);
                world
                    .step(dt)
                    .map_err(|e| BakeError::blast(&scene.source, "simulation", e))?;
                time += dt;
                note_finished(world, bodies, &mut loaded_seen, |_, id| {
                    world.body(id).map_or(0.0, |r| r.linear_velocity().length())
                });
                if world.all_loaded() {
                    contact.take_over(&scene.source, world)?;
                    in_world = false;
                }
                continue;
            }
            let loading = !world.all_loaded();
            let dt = if loading {
                sim_spec.contact_dt.min(LOADING_CONTACT_DT).max(sim_spec.dt)
            } else {
                sim_spec.contact_dt
            };
            let dt = dt.min(t - time).max(1e-9);
            time += contact.step(&scene.source, world, dt, loading.then_some(sim_spec.dt))?;
            if loading {
                note_finished(world, bodies, &mut loaded_seen, |i, _| {
                    contact.velocity(i).length()
                });
            }
        }
        for (i, b) in bodies.iter_mut().enumerate() {
            let pose = match b.world_index {
                Some(id) if in_world => world.body(id).map(|r| r.pose()).unwrap_or_default(),
                _ => contact.pose(i),
            };
            b.poses.push(pose);
        }
        sampled.push(t);
        energy.push(if in_world {
            world_energy(world, bodies, ground)
        } else {
            contact.after_sample(sample_dt);
            contact.energy(ground)
        });
        if loaded_at_sample.is_none() && world.all_loaded() {
            loaded_at_sample = Some(k);
        }
        progress((k + 1) as f64 / times.len() as f64);
        if world.all_loaded() && contact.all_slow() {
            let (first, since) = *slow_since.get_or_insert((k, t));
            if t - since >= REST_HOLD - 1e-9 {
                // End at the first sample of the rest.
                sampled.truncate(first + 1);
                energy.truncate(first + 1);
                for b in bodies.iter_mut() {
                    b.poses.truncate(first + 1);
                }
                progress(1.0);
                rest_time = Some(since);
                break;
            }
        } else {
            slow_since = None;
        }
    }
    let summary = ContactSummary {
        rest_time,
        energy,
        loaded_at_sample,
        frozen: contact.frozen_count(),
    };
    Ok((sampled, summary))
}

/// Panel size for a whole (unfractured) object: a few panels across its smallest face, so that
/// off-centre loading gives it spin.
fn subdivision_area(mesh: &Mesh) -> f64 {
    let (lo, hi) = mesh.aabb();
    let s = hi - lo;
    let mut sorted = s.to_array();
    sorted.sort_by(f64::total_cmp);
    (sorted[0] * sorted[1] / 4.0).max(1e-8)
}

impl Baked {
    /// The glTF document: one node per body, one animation, and a floor where the scene has
    /// a ground that the bodies land on (see [`Self::floor`]). A body's track ends at its last move: a body at rest (asleep in the contact
    /// simulation) emits no further keyframes, so idle time does not grow the file.
    pub fn to_document(&self) -> Document {
        let mut nodes: Vec<glb::Node> = self
            .bodies
            .iter()
            .map(|b| {
                let p = b.poses.first().copied().unwrap_or_default();
                glb::Node {
                    name: b.name.clone(),
                    mesh: Some(b.mesh),
                    translation: p.position.as_vec3().to_array(),
                    rotation: p.rotation.as_quat().normalize().to_array(),
                }
            })
            .collect();
        let tracks = self
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.fixed)
            .map(|(i, b)| {
                let translations: Vec<[f32; 3]> = b
                    .poses
                    .iter()
                    .map(|p| p.position.as_vec3().to_array())
                    .collect();
                let rotations: Vec<[f32; 4]> = b
                    .poses
                    .iter()
                    .map(|p| p.rotation.as_quat().normalize().to_array())
                    .collect();
                // The samples up to the last one that differs from the final pose.
                let last = translations.len().saturating_sub(1);
                let moved = (0..last)
                    .rev()
                    .find(|&k| {
                        translations[k] != translations[last] || rotations[k] != rotations[last]
                    })
                    .map_or(1, |k| k + 2);
                glb::Track {
                    node: i,
                    translations: translations[..moved].to_vec(),
                    rotations: rotations[..moved].to_vec(),
                }
            })
            .collect();
        let mut meshes = self.meshes.clone();
        let mut materials = self.materials.clone();
        if let Some(ground) = self.floor() {
            debug_assert_eq!(materials.len(), GROUND_MATERIAL);
            materials.push(ground_material());
            meshes.push(self.floor_mesh(ground.height));
            nodes.push(glb::Node {
                name: "ground".into(),
                mesh: Some(meshes.len() - 1),
                translation: [0.0; 3],
                rotation: [0.0, 0.0, 0.0, 1.0],
            });
        }
        let animations = vec![glb::Animation {
            name: "blast".into(),
            times: self.times.iter().map(|&t| t as f32).collect(),
            tracks,
        }];
        Document {
            meshes,
            materials,
            nodes,
            animations,
        }
    }

    /// The ground the document draws as a floor: the scene's, when contacts are on. Without
    /// contacts the bodies fly through the ground, and a floor they fall through would only
    /// hide them.
    pub fn floor(&self) -> Option<&crate::scene::GroundSpec> {
        let s = &self.scene.scene;
        s.ground
            .as_ref()
            .filter(|_| s.simulation.contacts != Contacts::None)
    }

    /// The floor: a square at the ground's height, facing up, covering every body's sampled
    /// positions with 1 m to spare (at least 4 m across), centred on them.
    fn floor_mesh(&self, height: f64) -> glb::Mesh {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in self.bodies.iter().flat_map(|b| &b.poses) {
            lo = lo.min(p.position);
            hi = hi.max(p.position);
        }
        if !lo.is_finite() {
            (lo, hi) = (DVec3::ZERO, DVec3::ZERO);
        }
        let centre = 0.5 * (lo + hi);
        let half = (0.5 * (hi.x - lo.x).max(hi.z - lo.z) + 1.0).max(2.0);
        let y = height as f32;
        let corner = |dx: f64, dz: f64| glb::Vertex {
            position: [(centre.x + dx) as f32, y, (centre.z + dz) as f32],
            normal: [0.0, 1.0, 0.0],
            uv: [
                (0.5 + 0.5 * dx / half) as f32,
                (0.5 + 0.5 * dz / half) as f32,
            ],
        };
        glb::Mesh {
            name: "ground".into(),
            vertices: vec![
                corner(-half, -half),
                corner(-half, half),
                corner(half, half),
                corner(half, -half),
            ],
            primitives: vec![glb::Primitive {
                indices: vec![0, 1, 2, 0, 2, 3],
                material: GROUND_MATERIAL,
            }],
        }
    }

    /// The pulses the loader integrated on `body`'s panels (`None` for a fixed body).
    pub fn pulses(&self, body: &BakedBody) -> Option<crate::pulses::BodyPulses> {
        crate::pulses::BodyPulses::from_world(&self.world, body.world_index?)
    }

    /// The fastest fragment (or moving body) after loading: (name, speed m/s).
    pub fn fastest(&self) -> Option<(&str, f64)> {
        self.bodies
            .iter()
            .filter(|b| !b.fixed)
            .map(|b| (b.name.as_str(), b.speed_after_loading))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// What [`bake`] wrote and measured.
#[derive(Debug)]
pub struct BakeReport {
    /// Files written.
    pub files: Vec<PathBuf>,
    /// The bake.
    pub baked: Baked,
}

/// An object name as part of a file name: letters, digits, `-`, `_` and `.` kept, anything else
/// `_`.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Simulates `scene` and writes `<name>.glb` (and `<name>-pattern.png` when a pane fractured)
/// into `out_dir`, creating it if needed. Every file is written atomically.
///
/// # Errors
/// A [`BakeError`]; on error nothing is written.
pub fn bake(
    scene: &LoadedScene,
    overrides: &Overrides,
    out_dir: &Path,
    progress: impl FnMut(f64),
) -> Result<BakeReport, BakeError> {
    let baked = simulate(scene, overrides, progress)?;
    write(baked, out_dir, Vec::new())
}

/// Writes a simulated bake into `out_dir` (created if needed): `<name>.glb`, `<name>-pattern.png`
/// for the first pane that fractured and `<name>-<pane>-pattern.png` for every other, and the
/// `extra` files (name, bytes), all or none: every file is
/// first written in full next to its destination, then renamed into place.
///
/// # Errors
/// A [`BakeError`] naming the file that could not be written.
pub fn write(
    mut baked: Baked,
    out_dir: &Path,
    extra: Vec<(String, Vec<u8>)>,
) -> Result<BakeReport, BakeError> {
    let tw = Instant::now();
    let scene = &baked.scene;
    let glb_bytes = baked
        .to_document()
        .to_glb()
        .map_err(|error| BakeError::Gltf {
            scene: scene.source.clone(),
            error,
        })?;
    std::fs::create_dir_all(out_dir).map_err(|error| BakeError::Write {
        path: out_dir.to_path_buf(),
        action: "cannot create the output directory",
        error,
    })?;
    let name = &scene.scene.name;
    let mut outputs: Vec<(PathBuf, &[u8])> =
        vec![(out_dir.join(format!("{name}.glb")), &glb_bytes)];
    if scene.scene.output.pattern_png {
        // The first fractured pane's pattern is `<name>-pattern.png`; every other one's is
        // `<name>-<pane>-pattern.png`.
        let drawn = baked
            .panes
            .iter()
            .filter_map(|p| Some((p.name.as_str(), p.pattern_png.as_deref()?)));
        for (k, (pane, png)) in drawn.enumerate() {
            let file = if k == 0 {
                format!("{name}-pattern.png")
            } else {
                format!("{name}-{}-pattern.png", file_safe(pane))
            };
            outputs.push((out_dir.join(file), png));
        }
    }
    for (file, bytes) in &extra {
        outputs.push((out_dir.join(file), bytes));
    }
    let staged: Vec<(&Path, &[u8])> = outputs.iter().map(|(p, b)| (p.as_path(), *b)).collect();
    mesh_io::write_all_atomic(&staged)?;
    let files = outputs.iter().map(|(p, _)| p.clone()).collect();
    baked.timings.write = tw.elapsed().as_secs_f64();
    Ok(BakeReport { files, baked })
}
