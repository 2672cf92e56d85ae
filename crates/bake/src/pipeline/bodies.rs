//! The expanded scene as bodies of a blast [`World`]: each pane with a fracture mode cracked
//! into shards (see [`crate::shards`]), every other object whole, each with its render mesh and
//! its collider for the contact simulation.

use web_time::Instant;

use blast_core::curves::Charge;
use blast_core::loading::BodyShape;
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::PanelGranularity;
use blast_core::sim::World;

use super::BakedBody;
use super::document::flat_render_mesh;
use super::expand::{Instance, contains, expand, material_of, object_mesh};
use super::materials::{INTERIOR, density};
use crate::contacts::{BodySetup, Shape};
use crate::error::BakeError;
use crate::glb;
use crate::scene::{LoadedScene, ShapeSpec};
use crate::shards::{PaneJob, PaneReport, ShardBody, fracture_pane};

/// The scene's bodies in a world, ready to simulate.
#[derive(Debug)]
pub(super) struct Bodies {
    /// The world with every body in it.
    pub world: World,
    /// The bodies, in node order (no poses yet).
    pub bodies: Vec<BakedBody>,
    /// Render meshes (shared between identical whole objects).
    pub meshes: Vec<glb::Mesh>,
    /// What the contact world needs of each body, in the order of `bodies`.
    pub setups: Vec<BodySetup>,
    /// The panes considered for fracture.
    pub panes: Vec<PaneReport>,
    /// Seconds spent cracking panes.
    pub fracture_s: f64,
}

/// Puts every object of `scene` (arrays expanded) into `world`, which has the scene's
/// `charges`; `seed` is the crack-pattern seed.
///
/// # Errors
/// A [`BakeError`] for a charge inside an object, an unknown material, an unreadable mesh or
/// a body the world refuses.
pub(super) fn add_bodies(
    scene: &LoadedScene,
    charges: &[(Charge, f64)],
    world: World,
    seed: u64,
    threads: usize,
) -> Result<Bodies, BakeError> {
    let mut builder = Builder {
        scene,
        charges,
        mesh_keys: Vec::new(),
        pane_count: 0,
        out: Bodies {
            world,
            bodies: Vec::new(),
            meshes: Vec::new(),
            setups: Vec::new(),
            panes: Vec::new(),
            fracture_s: 0.0,
        },
    };
    let instances = expand(scene);
    let tf = Instant::now();
    let mut fractured = fracture_panes(scene, charges, seed, &instances, threads);
    builder.out.fracture_s = tf.elapsed().as_secs_f64();
    for (index, (inst, pane)) in instances.iter().zip(fractured.iter_mut()).enumerate() {
        builder.add(index, inst, pane.take())?;
    }
    Ok(builder.out)
}

/// What a pane's fracture gives: its report and its shards (`None` when it holds).
type Fractured = Result<(PaneReport, Option<Vec<ShardBody>>), BakeError>;

/// The fracture of every pane among `instances` that may break (`None` for the others, in
/// the same order), the panes shared out among `threads` threads: each pane's pattern, field
/// and shards depend on the pane, the charges and the seed alone, so the results are the same
/// for any thread count.
fn fracture_panes(
    scene: &LoadedScene,
    charges: &[(Charge, f64)],
    seed: u64,
    instances: &[Instance<'_>],
    threads: usize,
) -> Vec<Option<Fractured>> {
    let job = |inst: &Instance<'_>| -> Option<Fractured> {
        let spec = inst.spec;
        if !matches!(spec.shape, ShapeSpec::Pane { .. }) || spec.fixed {
            return None;
        }
        let material = match material_of(scene, inst) {
            Ok(m) => m,
            Err(e) => return Some(Err(e)),
        };
        let density = spec.density.unwrap_or(density(material));
        Some(fracture_pane(&PaneJob {
            scene,
            name: inst.name.as_str(),
            spec,
            pose: &inst.pose,
            charges,
            seed,
            density,
            material,
            interior: INTERIOR,
        }))
    };
    let panes: Vec<usize> = (0..instances.len())
        .filter(|&i| matches!(instances[i].spec.shape, ShapeSpec::Pane { .. }))
        .collect();
    let mut out: Vec<Option<Fractured>> = (0..instances.len()).map(|_| None).collect();
    let workers = threads.clamp(1, panes.len().max(1));
    if workers == 1 || cfg!(not(feature = "parallel")) {
        for &i in &panes {
            out[i] = job(&instances[i]);
        }
        return out;
    }
    // Worker w takes panes w, w + workers, …; the results go back to their places.
    let results: Vec<Vec<(usize, Option<Fractured>)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let (panes, job) = (&panes, &job);
                s.spawn(move || {
                    panes
                        .iter()
                        .skip(w)
                        .step_by(workers)
                        .map(|&i| (i, job(&instances[i])))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    for (i, r) in results.into_iter().flatten() {
        out[i] = r;
    }
    out
}

/// What [`add_bodies`] keeps between objects.
struct Builder<'a> {
    scene: &'a LoadedScene,
    charges: &'a [(Charge, f64)],
    /// Per render mesh: the shape and material of the whole objects that share it (empty for
    /// a shard's own mesh).
    mesh_keys: Vec<String>,
    /// Panes fractured so far.
    pane_count: u32,
    out: Bodies,
}

impl Builder<'_> {
    /// Adds one object, the `index`-th instance: its shards when it is a pane that breaks
    /// (`fractured`: its fracture, [`fracture_panes`]), else the whole object.
    fn add(
        &mut self,
        index: usize,
        inst: &Instance<'_>,
        fractured: Option<Fractured>,
    ) -> Result<(), BakeError> {
        let scene = self.scene;
        let spec = inst.spec;
        let mesh = object_mesh(scene, spec)?;
        if let Some((charge, _)) = self
            .charges
            .iter()
            .find(|(c, _)| contains(&mesh, &inst.pose, c.position))
        {
            return Err(BakeError::ChargeInside {
                scene: scene.source.clone(),
                position: charge.position.to_array(),
                object: inst.name.clone(),
            });
        }
        let is_pane = matches!(spec.shape, ShapeSpec::Pane { .. });
        let material = material_of(scene, inst)?;
        let density = spec.density.unwrap_or(density(material));
        if is_pane && !spec.fixed {
            let (report, shards) = fractured.ok_or_else(|| BakeError::Collider {
                scene: scene.source.clone(),
                at: inst.name.clone(),
                reason: "the pane was not fractured".into(),
            })??;
            self.out.panes.push(report);
            if let Some(shards) = shards {
                return self.add_shards(index, inst, shards);
            }
        }
        self.add_whole(inst, &mesh, material, density)
    }

    /// Adds the shards of a pane that broke (the `index`-th instance), each a body with its own
    /// render mesh.
    fn add_shards(
        &mut self,
        index: usize,
        inst: &Instance<'_>,
        shards: Vec<ShardBody>,
    ) -> Result<(), BakeError> {
        let pane = self.pane_count;
        self.pane_count += 1;
        let out = &mut self.out;
        for (k, shard) in shards.into_iter().enumerate() {
            let at = format!("object '{}' shard {k}", inst.name);
            let id = BodyShape::from_mesh(
                &shard.mesh,
                shard.mass.center_of_mass,
                PanelGranularity::MERGE_COPLANAR,
            )
            .and_then(|mut shape| {
                shape.front_half_size = shard.clearing_half_size;
                out.world.add_body_from_parts(shard.mass, shape, shard.pose)
            })
            .map_err(|e| BakeError::blast(&self.scene.source, at.clone(), e))?;
            let shape = if shard.debris {
                Shape::bounding_box(shard.mesh.vertices())
            } else {
                Shape::Pieces(shard.pieces)
            };
            out.setups.push(BodySetup {
                shape,
                pane: (!shard.debris).then_some(pane),
                debris: shard.debris,
                fixed: false,
                world_index: id,
                name: at,
            });
            out.meshes.push(shard.render);
            self.mesh_keys.push(String::new());
            out.bodies.push(BakedBody {
                name: format!("{}-shard-{k}", inst.name),
                mesh: out.meshes.len() - 1,
                fixed: false,
                fragment: true,
                poses: Vec::new(),
                mass: shard.mass.mass,
                front_area: shard.front_area,
                loading_started: None,
                loading_finished: None,
                speed_after_loading: 0.0,
                world_index: Some(id),
                pane: Some(index),
            });
        }
        Ok(())
    }

    /// Adds a whole object: fixed, or a rigid body of `density` (kg/m³) loaded panel by panel.
    fn add_whole(
        &mut self,
        inst: &Instance<'_>,
        mesh: &Mesh,
        material: usize,
        density: f64,
    ) -> Result<(), BakeError> {
        let spec = inst.spec;
        let named = |e| BakeError::blast(&self.scene.source, format!("object '{}'", inst.name), e);
        let key = format!("{:?}|{material}", spec.shape);
        let mesh_index = self.shared_mesh(&key, || flat_render_mesh(&spec.name, mesh, material));
        let mass = MassProperties::from_mesh(mesh, density).map_err(named)?;
        let granularity = if matches!(spec.shape, ShapeSpec::Pane { .. }) {
            PanelGranularity::MERGE_COPLANAR
        } else {
            PanelGranularity::Subdivide {
                max_area: subdivision_area(mesh),
            }
        };
        let world = &mut self.out.world;
        let id = if spec.fixed {
            world.add_fixed_body(mesh, inst.pose)
        } else {
            BodyShape::from_mesh(mesh, mass.center_of_mass, granularity).and_then(|mut shape| {
                shape.front_half_size = inst.front_half_size;
                world.add_body_from_parts(mass, shape, inst.pose)
            })
        }
        .map_err(named)?;
        self.out.setups.push(BodySetup {
            shape: collider(&spec.shape, spec.fixed, mesh),
            pane: None,
            debris: false,
            fixed: spec.fixed,
            world_index: id,
            name: format!("object '{}'", inst.name),
        });
        self.out.bodies.push(BakedBody {
            name: inst.name.clone(),
            mesh: mesh_index,
            fixed: spec.fixed,
            fragment: false,
            poses: Vec::new(),
            mass: mass.mass,
            front_area: 0.0,
            loading_started: None,
            loading_finished: None,
            speed_after_loading: 0.0,
            world_index: Some(id),
            pane: None,
        });
        Ok(())
    }

    /// The render mesh of whole objects with this `key` (shape and material): the one made
    /// for the first of them, or a new one from `make`.
    fn shared_mesh(&mut self, key: &str, make: impl FnOnce() -> glb::Mesh) -> usize {
        match self.mesh_keys.iter().position(|k| k == key) {
            Some(i) => i,
            None => {
                self.out.meshes.push(make());
                self.mesh_keys.push(key.into());
                self.out.meshes.len() - 1
            }
        }
    }
}

/// A whole object's collider in the contact simulation: boxes and panes as their box, glTF
/// meshes as their convex hull, or as themselves when fixed.
fn collider(shape: &ShapeSpec, fixed: bool, mesh: &Mesh) -> Shape {
    match shape {
        ShapeSpec::Box { .. } | ShapeSpec::Pane { .. } => {
            let (lo, hi) = mesh.aabb();
            Shape::Cuboid {
                centre: 0.5 * (lo + hi),
                half: 0.5 * (hi - lo),
            }
        }
        ShapeSpec::Gltf { .. } if fixed => {
            Shape::TriMesh(mesh.vertices().to_vec(), mesh.triangles().to_vec())
        }
        ShapeSpec::Gltf { .. } => Shape::Hull(mesh.vertices().to_vec()),
    }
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

#[cfg(test)]
mod tests {
    use blast_core::sim::SimParams;
    use glam::DVec3;

    use super::super::expand::charges_of;
    use super::super::testing::scene_of;
    use super::*;

    fn bodies_of(objects: &str) -> Result<Bodies, BakeError> {
        let scene = scene_of(objects);
        let charges = charges_of(&scene)?;
        let world = World::with_charges(&charges, SimParams::DEFAULT).unwrap();
        add_bodies(&scene, &charges, world, 1, 2)
    }

    #[test]
    fn whole_objects_weigh_their_volume_times_density_and_share_meshes() {
        let b = bodies_of(
            "[[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.1, 0.05] }\n\
             material = 'brick'\narray = { count = [3, 1], spacing = [0.25, 0.1] }\n\
             [[objects]]\nname = 'heavy'\nshape = { kind = 'box', size = [0.2, 0.1, 0.05] }\n\
             material = 'brick'\ndensity = 3000.0\nposition = [0.0, 1.0, 0.0]\n\
             [[objects]]\nname = 'wall'\nshape = { kind = 'box', size = [2.0, 1.0, 0.5] }\n\
             position = [0.0, 0.5, -2.0]\nstatic = true\n",
        )
        .unwrap();
        assert_eq!(b.bodies.len(), 5);
        assert_eq!(b.setups.len(), 5);
        assert_eq!(b.world.body_count(), 5);
        // 1900 kg/m³ (brick) · 0.2 · 0.1 · 0.05 m³, and the override.
        for body in &b.bodies[..3] {
            assert!(
                (body.mass - 1.9).abs() < 1e-12,
                "{}: {}",
                body.name,
                body.mass
            );
        }
        assert!(
            (b.bodies[3].mass - 3.0).abs() < 1e-12,
            "{}",
            b.bodies[3].mass
        );
        // Concrete, 2400 kg/m³.
        assert!(
            (b.bodies[4].mass - 2400.0).abs() < 1e-9,
            "{}",
            b.bodies[4].mass
        );
        // The array's copies and the heavy brick share one render mesh (same shape and
        // material); the wall has its own.
        assert_eq!(b.meshes.len(), 2);
        assert!(b.bodies[..4].iter().all(|x| x.mesh == 0));
        assert_eq!(b.bodies[4].mesh, 1);
        // One vertex per triangle corner: 12 triangles.
        assert_eq!(b.meshes[0].vertices.len(), 36);
        // Only the wall is fixed, in the world too.
        let fixed: Vec<bool> = b.bodies.iter().map(|x| x.fixed).collect();
        assert_eq!(fixed, [false, false, false, false, true]);
        for (body, setup) in b.bodies.iter().zip(&b.setups) {
            let id = body.world_index.unwrap();
            assert_eq!(setup.world_index, id);
            assert_eq!(b.world.is_fixed(id).unwrap(), body.fixed);
            assert!(!body.fragment && body.poses.is_empty());
        }
        assert!(b.panes.is_empty());
    }

    #[test]
    fn a_box_collides_as_its_box() {
        let b = bodies_of(
            "[[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.1, 0.05] }\n",
        )
        .unwrap();
        match &b.setups[0].shape {
            Shape::Cuboid { centre, half } => {
                assert!(centre.length() < 1e-15, "{centre}");
                assert!(
                    half.distance(DVec3::new(0.1, 0.05, 0.025)) < 1e-15,
                    "{half}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(b.setups[0].name, "object 'b'");
    }

    #[test]
    fn a_charge_inside_an_object_is_refused() {
        // The charge is at (0, 1, 5).
        let e = bodies_of(
            "[[objects]]\nname = 'bunker'\nshape = { kind = 'box', size = [1.0, 1.0, 1.0] }\n\
             position = [0.0, 1.2, 4.8]\n",
        )
        .unwrap_err();
        assert!(matches!(e, BakeError::ChargeInside { .. }), "{e}");
        assert!(e.to_string().contains("bunker"), "{e}");
    }

    #[test]
    fn a_pane_that_does_not_fracture_is_one_body() {
        let b = bodies_of(
            "[[objects]]\nname = 'p'\nshape = { kind = 'pane', width = 1.0, height = 0.5, thickness = 0.01 }\n\
             fracture = { mode = 'none' }\n",
        )
        .unwrap();
        assert_eq!(b.bodies.len(), 1);
        assert_eq!(b.panes.len(), 1);
        assert_eq!(b.panes[0].name, "p");
        assert!(!b.bodies[0].fragment);
        // Glass, 2500 kg/m³ · 1 · 0.5 · 0.01 m³.
        assert!(
            (b.bodies[0].mass - 12.5).abs() < 1e-12,
            "{}",
            b.bodies[0].mass
        );
    }

    #[test]
    fn whole_objects_are_cut_into_a_few_panels_across_their_smallest_face() {
        let mesh = Mesh::cuboid(DVec3::new(0.4, 0.1, 0.2)).unwrap();
        // The two smallest sides, 0.1 m and 0.2 m: a quarter of that face.
        assert!((subdivision_area(&mesh) - 0.005).abs() < 1e-15);
        let tiny = Mesh::cuboid(DVec3::splat(1e-5)).unwrap();
        assert_eq!(subdivision_area(&tiny), 1e-8);
    }
}
