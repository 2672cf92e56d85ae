//! The scene expanded: every object (every copy of an array) at its pose in the world, its
//! closed mesh and its material; every charge as blast-core sees it.

use std::path::PathBuf;

use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::mesh::Mesh;
use glam::{DQuat, DVec3, EulerRot};

use super::materials::{known_names, material_index};
use crate::error::{BakeError, SceneError};
use crate::mesh_io;
use crate::scene::{ArraySpec, BurstSpec, LoadedScene, ObjectSpec, ShapeSpec};

/// The most charges a scene may have (each has its own loader over every body).
pub const MAX_CHARGES: usize = 16;

/// An object after expansion of arrays, in world coordinates.
#[derive(Debug)]
pub(super) struct Instance<'a> {
    /// Node name: the object's, or `<name>-<row>-<column>` for a copy of an array.
    pub name: String,
    /// The object.
    pub spec: &'a ObjectSpec,
    /// Where it is.
    pub pose: Pose,
    /// For copies of an array: half the smaller side of the whole array, m, used as the
    /// clearing size S of every copy (a wall clears round its own edges, not round each brick).
    pub front_half_size: Option<f64>,
}

/// Every object of the scene, arrays expanded into their copies, in scene order (an array's
/// copies row by row, each row by column).
pub(super) fn expand(scene: &LoadedScene) -> Vec<Instance<'_>> {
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
            Some(a) => push_array(&mut out, o, a, Pose::new(origin, rotation)),
        }
    }
    out
}

/// The copies of `o` on the grid `a`, the first at `pose`, in the object's XY plane.
fn push_array<'a>(out: &mut Vec<Instance<'a>>, o: &'a ObjectSpec, a: &ArraySpec, pose: Pose) {
    let (origin, rotation) = (pose.position, pose.rotation);
    let extent = (f64::from(a.count[0]) * a.spacing[0]).min(f64::from(a.count[1]) * a.spacing[1]);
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

/// The index in [`super::materials::materials`] of the instance's material (default: glass for
/// panes, concrete otherwise).
pub(super) fn material_of(scene: &LoadedScene, inst: &Instance<'_>) -> Result<usize, BakeError> {
    let spec = inst.spec;
    let name = spec.material.as_deref().unwrap_or(match spec.shape {
        ShapeSpec::Pane { .. } => "glass",
        _ => "concrete",
    });
    material_index(name).ok_or_else(|| BakeError::UnknownMaterial {
        scene: scene.source.clone(),
        object: inst.name.clone(),
        material: name.into(),
        known: known_names(),
    })
}

/// Every charge of the scene as blast-core sees it (TNT equivalent) with its detonation time.
pub(super) fn charges_of(scene: &LoadedScene) -> Result<Vec<(Charge, f64)>, BakeError> {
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

/// The object's closed mesh in its own frame.
pub(super) fn object_mesh(scene: &LoadedScene, spec: &ObjectSpec) -> Result<Mesh, BakeError> {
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
pub(super) fn contains(mesh: &Mesh, pose: &Pose, p: DVec3) -> bool {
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

#[cfg(test)]
mod tests {
    use super::super::testing::{scene, scene_of};
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn an_array_of_n_objects_gives_n_copies_at_the_spacing() {
        let scene = scene_of(
            "[[objects]]\nname = 'brick'\nshape = { kind = 'box', size = [0.2, 0.1, 0.1] }\n\
             position = [1.0, 2.0, 3.0]\narray = { count = [4, 3], spacing = [0.25, 0.125] }\n",
        );
        let all = expand(&scene);
        assert_eq!(all.len(), 4 * 3);
        // Row by row, each row by column; positions by hand.
        let mut k = 0;
        for row in 0..3 {
            for col in 0..4 {
                let inst = &all[k];
                assert_eq!(inst.name, format!("brick-{row}-{col}"));
                let want = DVec3::new(1.0 + 0.25 * col as f64, 2.0 + 0.125 * row as f64, 3.0);
                assert!(inst.pose.position.distance(want) < TOL, "{}", inst.name);
                assert_eq!(inst.pose.rotation, DQuat::IDENTITY);
                // Half the smaller side of the whole array: min(4 · 0.25, 3 · 0.125) / 2.
                assert_eq!(inst.front_half_size, Some(0.5 * 0.375));
                k += 1;
            }
        }
    }

    #[test]
    fn running_bond_shifts_every_other_row_and_drops_its_last_column() {
        let scene = scene_of(
            "[[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.1, 0.1] }\n\
             array = { count = [3, 4], spacing = [0.5, 0.25], running_bond = true }\n",
        );
        let all = expand(&scene);
        // Rows 0 and 2 have 3 copies, rows 1 and 3 have 2.
        assert_eq!(all.len(), 3 + 2 + 3 + 2);
        let xs = |row: u32| -> Vec<f64> {
            all.iter()
                .filter(|i| i.name.starts_with(&format!("b-{row}-")))
                .map(|i| i.pose.position.x)
                .collect()
        };
        assert_eq!(xs(0), [0.0, 0.5, 1.0]);
        assert_eq!(xs(1), [0.25, 0.75]);
        assert_eq!(xs(3), [0.25, 0.75]);
        assert!(
            all.iter()
                .filter(|i| i.name.starts_with("b-3-"))
                .all(|i| i.pose.position.y == 0.75)
        );
    }

    #[test]
    fn an_array_is_laid_in_the_rotated_objects_plane() {
        // Turned 90° about y: the object's x axis is the world's −z.
        let scene = scene_of(
            "[[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.1, 0.1] }\n\
             position = [0.0, 0.0, -1.0]\nrotation_deg = [0.0, 90.0, 0.0]\n\
             array = { count = [2, 2], spacing = [0.3, 0.2] }\n",
        );
        let all = expand(&scene);
        let want = [
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.0, 0.0, -1.3),
            DVec3::new(0.0, 0.2, -1.0),
            DVec3::new(0.0, 0.2, -1.3),
        ];
        assert_eq!(all.len(), 4);
        for (inst, want) in all.iter().zip(want) {
            assert!(
                inst.pose.position.distance(want) < TOL,
                "{}: {}",
                inst.name,
                inst.pose.position
            );
            assert!(
                inst.pose
                    .rotation
                    .angle_between(DQuat::from_rotation_y(90f64.to_radians()))
                    < 1e-12
            );
        }
    }

    #[test]
    fn a_single_object_keeps_its_name_and_pose() {
        let scene = scene_of(
            "[[objects]]\nname = 'p'\nshape = { kind = 'pane', width = 1.0, height = 0.5, thickness = 0.01 }\n\
             position = [0.5, 1.0, 0.0]\nrotation_deg = [0.0, 0.0, 30.0]\n",
        );
        let all = expand(&scene);
        assert_eq!(all.len(), 1);
        assert_eq!(all[0].name, "p");
        assert_eq!(all[0].pose.position, DVec3::new(0.5, 1.0, 0.0));
        assert!(
            all[0]
                .pose
                .rotation
                .angle_between(DQuat::from_rotation_z(30f64.to_radians()))
                < 1e-12
        );
        assert_eq!(all[0].front_half_size, None);
        // A pane is glass unless told otherwise.
        assert_eq!(material_of(&scene, &all[0]).ok(), material_index("glass"));
    }

    #[test]
    fn materials_default_by_shape_and_unknown_ones_are_named() {
        let scene = scene_of(
            "[[objects]]\nname = 'wall'\nshape = { kind = 'box', size = [1.0, 1.0, 1.0] }\n\
             [[objects]]\nname = 'cheese'\nshape = { kind = 'box', size = [1.0, 1.0, 1.0] }\n\
             material = 'gouda'\n",
        );
        let all = expand(&scene);
        assert_eq!(
            material_of(&scene, &all[0]).ok(),
            material_index("concrete")
        );
        let e = material_of(&scene, &all[1]).unwrap_err().to_string();
        assert!(
            e.contains("cheese") && e.contains("gouda") && e.contains("steel"),
            "{e}"
        );
    }

    #[test]
    fn charges_are_tnt_equivalents_with_their_times() {
        let text = "[[charges]]\nposition = [1.0, 2.0, 3.0]\nmass = 2.0\nexplosive = 1.5\n\
                    detonation_time = 0.004\nburst = 'surface'\n\
                    [[objects]]\nname = 'a'\nshape = { kind = 'box', size = [1.0, 1.0, 1.0] }\n";
        let scene = scene(text);
        let (c, at) = charge(&scene, 0).unwrap();
        assert_eq!(c.position, DVec3::new(1.0, 2.0, 3.0));
        assert!((c.tnt_mass - 3.0).abs() < TOL, "{}", c.tnt_mass);
        assert_eq!(c.burst, Burst::Surface);
        assert_eq!(at, 0.004);
        let e = charge(&scene, 1).unwrap_err().to_string();
        assert!(e.contains("charges[1]"), "{e}");
        // More than MAX_CHARGES is refused, naming the count.
        let mut many = scene.clone();
        many.scene.charges = vec![scene.scene.charges[0].clone(); MAX_CHARGES + 1];
        let e = charges_of(&many).unwrap_err().to_string();
        assert!(e.contains(&(MAX_CHARGES + 1).to_string()), "{e}");
        many.scene.charges.truncate(MAX_CHARGES);
        assert_eq!(charges_of(&many).unwrap().len(), MAX_CHARGES);
    }

    #[test]
    fn contains_is_true_inside_a_turned_box_only() {
        let mesh = Mesh::cuboid(DVec3::new(2.0, 1.0, 0.5)).unwrap();
        let pose = Pose::new(
            DVec3::new(10.0, 0.0, 0.0),
            DQuat::from_rotation_z(90f64.to_radians()),
        );
        // The box's x (2 m) runs along the world's y after the turn.
        assert!(contains(&mesh, &pose, DVec3::new(10.0, 0.9, 0.0)));
        assert!(contains(&mesh, &pose, DVec3::new(10.4, -0.9, 0.2)));
        assert!(!contains(&mesh, &pose, DVec3::new(11.0, 0.0, 0.0)));
        assert!(!contains(&mesh, &pose, DVec3::new(10.0, 1.1, 0.0)));
        assert!(!contains(&mesh, &pose, DVec3::new(10.0, 0.0, 0.3)));
        assert!(!contains(&mesh, &pose, DVec3::ZERO));
    }
}
