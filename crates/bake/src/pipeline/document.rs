//! The glTF document of a bake: one node per body, one animation, the floor; and the scene at
//! rest, before any simulation.

use blast_core::body::Pose;
use blast_core::mesh::Mesh;
use glam::DVec3;

use super::expand::{Instance, expand, material_of, object_mesh};
use super::materials::{GROUND_MATERIAL, ground_material, materials};
use super::{Baked, BakedBody};
use crate::error::BakeError;
use crate::glb::{self, Document};
use crate::scene::{Contacts, GroundSpec, LoadedScene};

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
        let material = material_of(scene, inst)?;
        let key = format!("{:?}|{material}", inst.spec.shape);
        let mesh = match mesh_keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                doc.meshes.push(whole_mesh(scene, inst)?);
                mesh_keys.push(key);
                doc.meshes.len() - 1
            }
        };
        doc.nodes.push(node(&inst.name, mesh, inst.pose));
    }
    Ok(doc)
}

/// The render mesh of object `inst` whole, in its material: as [`rest_document`] draws every
/// object, and a bake's document a pane until it breaks.
fn whole_mesh(scene: &LoadedScene, inst: &Instance<'_>) -> Result<glb::Mesh, BakeError> {
    let material = material_of(scene, inst)?;
    let closed = object_mesh(scene, inst.spec)?;
    Ok(flat_render_mesh(&inst.spec.name, &closed, material))
}

/// A pane that broke into shards in a bake ([`Baked::broken_panes`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BrokenPane {
    /// The pane's index among the scene's objects with arrays expanded: the index of its node
    /// in [`rest_document`].
    pub index: usize,
    /// Its node name.
    pub name: String,
    /// Its shards: indices into [`Baked::bodies`], in order.
    pub shards: Vec<usize>,
    /// When the pane breaks, s: when the blast first strikes any of its shards, the earliest
    /// [`BakedBody::loading_started`](super::BakedBody::loading_started) among them (the
    /// world's first strike on any of their panels, by any charge). The shards are held in
    /// place until then, so this is also the last moment the pane is whole. `None` when the
    /// blast had not struck it by the end of the bake.
    pub break_time: Option<f64>,
}

/// A node of `mesh` at `pose`.
fn node(name: &str, mesh: usize, pose: Pose) -> glb::Node {
    glb::Node {
        name: name.into(),
        mesh: Some(mesh),
        translation: pose.position.as_vec3().to_array(),
        rotation: pose.rotation.as_quat().normalize().to_array(),
    }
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

/// The animation track of body `node`: its poses up to its last move. The samples after the
/// last one that differs from the final pose are left out (a body at rest emits no further
/// keyframes); a body that never moves keeps its first sample.
fn track(node: usize, body: &BakedBody) -> glb::Track {
    let translations: Vec<[f32; 3]> = body
        .poses
        .iter()
        .map(|p| p.position.as_vec3().to_array())
        .collect();
    let rotations: Vec<[f32; 4]> = body
        .poses
        .iter()
        .map(|p| p.rotation.as_quat().normalize().to_array())
        .collect();
    // The samples up to the last one that differs from the final pose.
    let last = translations.len().saturating_sub(1);
    let moved = (0..last)
        .rev()
        .find(|&k| translations[k] != translations[last] || rotations[k] != rotations[last])
        .map_or(1, |k| k + 2);
    glb::Track {
        node,
        translations: translations[..moved].to_vec(),
        rotations: rotations[..moved].to_vec(),
    }
}

/// A node's visibility keys ([`glb::Visibility::keys`]); `None` for a node shown throughout.
type Keys = Option<Vec<(f32, bool)>>;

/// The visibility keys, from `start` (s) on, of a pane that breaks at `break_time` (s; `None`
/// never) and of its shards: the pane shown until then, the shards from then on.
fn pane_and_shard_keys(start: f32, break_time: Option<f64>) -> (Keys, Keys) {
    match break_time.map(|t| t as f32) {
        None => (None, Some(vec![(start, false)])),
        Some(t) if t <= start => (Some(vec![(start, false)]), None),
        Some(t) => (
            Some(vec![(start, true), (t, false)]),
            Some(vec![(start, false), (t, true)]),
        ),
    }
}

impl Baked {
    /// The panes that broke into shards, in scene order, with their shards and when each broke.
    pub fn broken_panes(&self) -> Vec<BrokenPane> {
        let instances = expand(&self.scene);
        let mut out: Vec<BrokenPane> = Vec::new();
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(index) = b.pane else {
                continue;
            };
            let at = match out.iter().position(|p| p.index == index) {
                Some(at) => at,
                None => {
                    out.push(BrokenPane {
                        index,
                        name: instances
                            .get(index)
                            .map_or_else(String::new, |inst| inst.name.clone()),
                        shards: Vec::new(),
                        break_time: None,
                    });
                    out.len() - 1
                }
            };
            let pane = &mut out[at];
            pane.shards.push(i);
            if let Some(t) = b.loading_started {
                pane.break_time = Some(pane.break_time.map_or(t, |s: f64| s.min(t)));
            }
        }
        out.sort_by_key(|p| p.index);
        out
    }

    /// The glTF document: one node per body, one animation, and a floor where the scene has
    /// a ground that the bodies land on (see [`Self::floor`]). A body's track ends at its last
    /// move: a body at rest (asleep in the contact simulation) emits no further keyframes, so
    /// idle time does not grow the file.
    ///
    /// Each pane that broke is also one node of the whole pane (after the bodies' nodes, named
    /// as the pane and drawn as [`rest_document`] draws it), shown until its
    /// [`BrokenPane::break_time`]; its shards are hidden until then and shown from then on
    /// ([`glb::Visibility`]). A pane the blast never struck during the bake stays whole, its
    /// shards hidden throughout.
    pub fn to_document(&self) -> Document {
        let mut nodes: Vec<glb::Node> = self
            .bodies
            .iter()
            .map(|b| {
                node(
                    &b.name,
                    b.mesh,
                    b.poses.first().copied().unwrap_or_default(),
                )
            })
            .collect();
        let tracks = self
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.fixed)
            .map(|(i, b)| track(i, b))
            .collect();
        let mut meshes = self.meshes.clone();
        let mut materials = self.materials.clone();
        let mut visibility = Vec::new();
        let start = self.times.first().map_or(0.0, |&t| t as f32);
        let instances = expand(&self.scene);
        for pane in self.broken_panes() {
            // The pane's whole mesh: as the bake made its shards from it, it cannot fail; if it
            // did, the shards would show from the start.
            let Some(inst) = instances.get(pane.index) else {
                continue;
            };
            let Ok(mesh) = whole_mesh(&self.scene, inst) else {
                continue;
            };
            meshes.push(mesh);
            nodes.push(node(&inst.name, meshes.len() - 1, inst.pose));
            let (whole, shards) = pane_and_shard_keys(start, pane.break_time);
            if let Some(keys) = whole {
                visibility.push(glb::Visibility {
                    node: nodes.len() - 1,
                    keys,
                });
            }
            if let Some(keys) = shards {
                visibility.extend(pane.shards.iter().map(|&node| glb::Visibility {
                    node,
                    keys: keys.clone(),
                }));
            }
        }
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
            visibility,
        }
    }

    /// The ground the document draws as a floor: the scene's, when contacts are on. Without
    /// contacts the bodies fly through the ground, and a floor they fall through would only
    /// hide them.
    pub fn floor(&self) -> Option<&GroundSpec> {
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
}

#[cfg(test)]
pub(super) mod tests {
    use blast_core::curves::{Burst, Charge};
    use blast_core::sim::{SimParams, World};
    use glam::DQuat;

    use super::super::Timings;
    use super::super::materials::{INTERIOR, material_index};
    use super::super::testing::scene;
    use super::*;

    /// A box on a 2 m × 2 m floor, at rest; `ground` adds a `[ground]` at y = 0.1 m and
    /// `contacts` sets `[simulation] contacts`.
    fn box_scene(ground: bool, contacts: &str) -> LoadedScene {
        let ground = if ground {
            "[ground]\nheight = 0.1\n"
        } else {
            ""
        };
        scene(&format!(
            "[[charges]]\nposition = [0.0, 1.0, 5.0]\nmass = 1.0\n\
             [[objects]]\nname = 'b'\nshape = {{ kind = 'box', size = [0.2, 0.2, 0.2] }}\n\
             position = [0.0, 1.0, 0.0]\n{ground}\
             [simulation]\ncontacts = '{contacts}'\n"
        ))
    }

    fn body(name: &str, fixed: bool, poses: Vec<Pose>) -> BakedBody {
        BakedBody {
            name: name.into(),
            mesh: 0,
            fixed,
            fragment: false,
            poses,
            mass: 1.0,
            front_area: 0.0,
            loading_started: None,
            loading_finished: None,
            speed_after_loading: 0.0,
            world_index: None,
            pane: None,
        }
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::new(DVec3::new(x, y, z), DQuat::IDENTITY)
    }

    /// `frames` + 1 samples at 10 per second: a body moving along x at every sample, a fixed
    /// one, one that stops at sample 3 and one that never moves.
    pub(in crate::pipeline) fn baked(scene: LoadedScene, frames: usize) -> Baked {
        let times: Vec<f64> = (0..=frames).map(|k| k as f64 / 10.0).collect();
        let moving = times.iter().map(|&t| at(t, 1.0, 0.0)).collect();
        let stopping = (0..=frames)
            .map(|k| at(0.0, 1.0 - 0.1 * k.min(3) as f64, -2.0))
            .collect();
        let still = vec![at(-3.0, 0.5, 1.0); frames + 1];
        let wall = vec![at(0.0, 1.0, -4.0); frames + 1];
        let charge = Charge::new(DVec3::new(0.0, 1.0, 5.0), 1.0, Burst::FreeAir).unwrap();
        let cube = Mesh::cuboid(DVec3::splat(0.2)).unwrap();
        Baked {
            scene,
            times,
            bodies: vec![
                body("moving", false, moving),
                body("wall", true, wall),
                body("stopping", false, stopping),
                body("still", false, still),
            ],
            meshes: vec![flat_render_mesh(
                "cube",
                &cube,
                material_index("brick").unwrap(),
            )],
            materials: materials(),
            panes: Vec::new(),
            world: World::new(charge, SimParams::DEFAULT).unwrap(),
            timings: Timings::default(),
            contacts: None,
        }
    }

    #[test]
    fn a_pane_shows_until_it_breaks_and_its_shards_from_then() {
        let shown = |t: f32| Some(vec![(0.0, true), (t, false)]);
        let hidden = |t: f32| Some(vec![(0.0, false), (t, true)]);
        assert_eq!(
            pane_and_shard_keys(0.0, Some(0.25)),
            (shown(0.25), hidden(0.25))
        );
        // Never struck: whole throughout, the shards hidden.
        assert_eq!(
            pane_and_shard_keys(0.0, None),
            (None, Some(vec![(0.0, false)]))
        );
        // Struck at the very start: the shards throughout.
        assert_eq!(
            pane_and_shard_keys(0.0, Some(0.0)),
            (Some(vec![(0.0, false)]), None)
        );
    }

    #[test]
    fn one_node_per_body_and_tracks_of_the_frame_count() {
        let frames = 12;
        let b = baked(box_scene(false, "none"), frames);
        let doc = b.to_document();
        let names: Vec<&str> = doc.nodes.iter().map(|n| n.name.as_str()).collect();
        assert_eq!(names, ["moving", "wall", "stopping", "still"]);
        // Each node starts at its body's first pose.
        assert_eq!(doc.nodes[2].translation, [0.0, 1.0, -2.0]);
        assert_eq!(doc.nodes[3].rotation, [0.0, 0.0, 0.0, 1.0]);
        let anim = &doc.animations[..];
        assert_eq!(anim.len(), 1);
        assert_eq!(anim[0].times.len(), frames + 1);
        assert_eq!(anim[0].times[frames], 1.2);
        // No track for the fixed wall; the moving body has every sample, the one that stops
        // has its samples up to the first one at rest, the still one its first.
        let tracks: Vec<(usize, usize)> = anim[0]
            .tracks
            .iter()
            .map(|t| (t.node, t.translations.len()))
            .collect();
        assert_eq!(tracks, [(0, frames + 1), (2, 4), (3, 1)]);
        assert!(
            anim[0]
                .tracks
                .iter()
                .all(|t| t.rotations.len() == t.translations.len())
        );
        assert_eq!(anim[0].tracks[1].translations[3], [0.0, 0.7, -2.0]);
    }

    #[test]
    fn the_glb_reads_back_with_a_channel_pair_per_moving_body() {
        let frames = 9;
        let bytes = baked(box_scene(false, "none"), frames)
            .to_document()
            .to_glb()
            .unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        assert_eq!(g.nodes().count(), 4);
        let anim = g.animations().next().unwrap();
        // Translation and rotation for each of the three moving bodies, with the keys that linear
        // interpolation needs: the moving one goes in a straight line at a constant speed (its
        // first and last samples); the stopping one too, but its four samples take fewer bytes
        // than two keys with times of their own; the still one has its one sample.
        let channels: Vec<(usize, Vec<f32>)> = anim
            .channels()
            .map(|c| {
                let inputs = c.reader(|_| Some(blob)).read_inputs().unwrap().collect();
                (c.target().node().index(), inputs)
            })
            .collect();
        let (moving, stopping) = (vec![0.0, 0.9], vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(
            channels,
            [
                (0, moving.clone()),
                (0, moving),
                (2, stopping.clone()),
                (2, stopping),
                (3, vec![0.0]),
                (3, vec![0.0])
            ]
        );
    }

    #[test]
    fn a_floor_only_with_a_ground_and_contacts() {
        for (ground, contacts, floor) in [
            (true, "full", true),
            (true, "ground", true),
            (true, "none", false),
            (false, "full", false),
        ] {
            let b = baked(box_scene(ground, contacts), 5);
            let doc = b.to_document();
            assert_eq!(b.floor().is_some(), floor, "{ground} {contacts}");
            assert_eq!(doc.nodes.len(), 4 + usize::from(floor));
            assert_eq!(doc.meshes.len(), 1 + usize::from(floor));
            assert_eq!(doc.materials.len(), INTERIOR + 1 + usize::from(floor));
        }
    }

    #[test]
    fn the_floor_covers_every_position_with_a_metre_to_spare() {
        let doc = baked(box_scene(true, "full"), 5).to_document();
        let floor = doc.meshes.last().unwrap();
        assert_eq!(doc.nodes.last().unwrap().name, "ground");
        assert_eq!(floor.primitives[0].material, GROUND_MATERIAL);
        assert_eq!(doc.materials[GROUND_MATERIAL].name, "ground");
        // Positions: x from −3 to 0.5, z from −4 to 1. The larger extent is 5 m (z), so the
        // square is 5 + 2 m across, centred on (−1.25, −1.5), at the ground's height.
        let xs: Vec<f32> = floor.vertices.iter().map(|v| v.position[0]).collect();
        let zs: Vec<f32> = floor.vertices.iter().map(|v| v.position[2]).collect();
        let span = |v: &[f32]| {
            let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            (lo, hi)
        };
        assert_eq!(span(&xs), (-1.25 - 3.5, -1.25 + 3.5));
        assert_eq!(span(&zs), (-1.5 - 3.5, -1.5 + 3.5));
        assert!(
            floor
                .vertices
                .iter()
                .all(|v| v.position[1] == 0.1 && v.normal == [0.0, 1.0, 0.0])
        );
    }

    #[test]
    fn a_flat_render_mesh_has_a_vertex_per_corner_and_face_normals() {
        let mesh = Mesh::cuboid(DVec3::new(1.0, 2.0, 4.0)).unwrap();
        let m = flat_render_mesh("box", &mesh, 3);
        assert_eq!(m.vertices.len(), 36);
        assert_eq!(m.primitives.len(), 1);
        assert_eq!(m.primitives[0].material, 3);
        assert_eq!(m.primitives[0].indices, (0..36).collect::<Vec<u32>>());
        for v in &m.vertices {
            // Every normal is an axis; a vertex lies on the face it points out of.
            let n = DVec3::from_array(v.normal.map(f64::from));
            let p = DVec3::from_array(v.position.map(f64::from));
            let half = DVec3::new(0.5, 1.0, 2.0);
            assert_eq!(n.abs().max_element(), 1.0, "{n}");
            assert!((p.dot(n) - half.dot(n.abs())).abs() < 1e-6, "{p} {n}");
        }
    }

    #[test]
    fn the_rest_document_has_a_node_per_copy_at_its_place() {
        let s = scene(
            "[[charges]]\nposition = [0.0, 1.0, 5.0]\nmass = 1.0\n\
             [[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.1, 0.1] }\n\
             material = 'brick'\narray = { count = [2, 2], spacing = [0.25, 0.125] }\n\
             [[objects]]\nname = 'p'\nshape = { kind = 'pane', width = 1.0, height = 1.0, thickness = 0.006 }\n\
             position = [0.0, 2.0, 0.0]\n",
        );
        let doc = rest_document(&s).unwrap();
        let nodes: Vec<(&str, [f32; 3], Option<usize>)> = doc
            .nodes
            .iter()
            .map(|n| (n.name.as_str(), n.translation, n.mesh))
            .collect();
        assert_eq!(
            nodes,
            [
                ("b-0-0", [0.0, 0.0, 0.0], Some(0)),
                ("b-0-1", [0.25, 0.0, 0.0], Some(0)),
                ("b-1-0", [0.0, 0.125, 0.0], Some(0)),
                ("b-1-1", [0.25, 0.125, 0.0], Some(0)),
                ("p", [0.0, 2.0, 0.0], Some(1)),
            ]
        );
        // The pane whole, in glass.
        assert_eq!(doc.meshes.len(), 2);
        assert_eq!(
            doc.meshes[1].primitives[0].material,
            material_index("glass").unwrap()
        );
        assert!(doc.animations.is_empty());
    }
}
