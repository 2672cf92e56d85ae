//! The still scene shown before a simulation: every object of a scene as a node of a
//! [`glb::Document`] at rest (panes whole, arrays expanded, glTF meshes loaded), and animated
//! glTF files read back into a document for playback.

use std::collections::BTreeMap;
use std::path::Path;

use gltf::animation::Interpolation;
use gltf::animation::util::ReadOutputs;

use bake::glb::{self, AlphaMode, Document, Material, Mesh, Node, Primitive, Vertex};
use bake::scene::LoadedScene;

/// The scene at rest as a document: one node per object (per copy of an array), with the
/// bake's own materials, meshes and array expansion ([`bake::pipeline::rest_document`]).
///
/// # Errors
/// The bake's one-line message (a bad scene, an unknown material, an unreadable glTF file).
pub fn scene_document(scene: &LoadedScene) -> Result<Document, String> {
    bake::pipeline::rest_document(scene).map_err(|e| e.to_string())
}

/// Reads a `.glb`/`.gltf` file with its first animation (translation and rotation channels, and
/// scale channels as whether the node is shown: hidden where its scale is 0, stepping from key
/// to key, as the bake writes a pane whole until it breaks) into a document, for playing back a
/// baked file. Node transforms are flattened to the root;
/// a mesh without normals gets its triangles' own. The channels, each with key times of its
/// own, are interpolated as glTF has it (linearly, rotations by slerp) at one set of times for
/// all: every key time, and the samples in between where the file gives their interval (see
/// [`bake::glb`]).
///
/// # Errors
/// A message naming the file when it cannot be read or holds no meshes.
pub fn read_animated_gltf(path: &Path) -> Result<Document, String> {
    document_of(&path.display().to_string(), gltf::import(path))
}

/// [`read_animated_gltf`] of a file's bytes (a file dropped on the browser's page): a `.glb`,
/// or a `.gltf` with its buffers embedded; `name` names it in messages.
///
/// # Errors
/// As [`read_animated_gltf`].
pub fn read_animated_gltf_bytes(name: &str, bytes: &[u8]) -> Result<Document, String> {
    document_of(name, gltf::import_slice(bytes))
}

/// The document of an imported glTF file called `name`.
fn document_of(
    name: &str,
    imported: gltf::Result<(
        gltf::Document,
        Vec<gltf::buffer::Data>,
        Vec<gltf::image::Data>,
    )>,
) -> Result<Document, String> {
    let (gdoc, buffers, _) = imported.map_err(|e| {
        format!(
            "{name}: cannot read glTF: {}",
            e.to_string().lines().next().unwrap_or("")
        )
    })?;
    let mut doc = Document::default();
    for m in gdoc.materials() {
        let pbr = m.pbr_metallic_roughness();
        doc.materials.push(Material {
            name: m.name().unwrap_or("material").into(),
            base_color: pbr.base_color_factor(),
            metallic: pbr.metallic_factor(),
            roughness: pbr.roughness_factor(),
            alpha_mode: if m.alpha_mode() == gltf::material::AlphaMode::Blend {
                AlphaMode::Blend
            } else {
                AlphaMode::Opaque
            },
            transmission: m.transmission().map(|t| t.transmission_factor()),
            ior: m.ior(),
            volume: m.volume().map(|v| glb::Volume {
                thickness: v.thickness_factor(),
                attenuation_distance: v.attenuation_distance(),
                attenuation_color: v.attenuation_color(),
            }),
            double_sided: m.double_sided(),
        });
    }
    let default_material = doc.materials.len();
    // The bake's default material (it always has one called concrete).
    doc.materials.extend(bake::pipeline::material("concrete"));
    for mesh in gdoc.meshes() {
        let mut out = Mesh {
            name: mesh.name().unwrap_or("mesh").into(),
            ..Default::default()
        };
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(positions) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<[f32; 3]> = positions.collect();
            let indices: Vec<u32> = reader
                .read_indices()
                .map(|i| i.into_u32().collect())
                .unwrap_or_else(|| (0..positions.len() as u32).collect());
            let base = out.vertices.len() as u32;
            let vertex = |position, normal| Vertex {
                position,
                normal,
                uv: [0.0, 0.0],
            };
            let indices = if let Some(normals) = reader.read_normals() {
                let normals: Vec<[f32; 3]> = normals.collect();
                for (i, p) in positions.iter().enumerate() {
                    let n = normals.get(i).copied().unwrap_or([0.0, 1.0, 0.0]);
                    out.vertices.push(vertex(*p, n));
                }
                indices.into_iter().map(|k| k + base).collect()
            } else {
                // No normals: each triangle its own ("flat"), as glTF has it (the bake writes
                // flat-shaded meshes so).
                for t in indices.chunks_exact(3) {
                    let Some(c) = t
                        .iter()
                        .map(|&k| positions.get(k as usize).map(|&p| glam::Vec3::from(p)))
                        .collect::<Option<Vec<_>>>()
                    else {
                        continue;
                    };
                    let n = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or(glam::Vec3::Y);
                    for p in c {
                        out.vertices.push(vertex(p.to_array(), n.to_array()));
                    }
                }
                (base..out.vertices.len() as u32).collect()
            };
            out.primitives.push(Primitive {
                indices,
                material: prim.material().index().unwrap_or(default_material),
            });
        }
        doc.meshes.push(out);
    }
    // Flatten the node hierarchy (the bake writes a flat one; others get their world pose).
    let mut node_of = vec![None; gdoc.nodes().len()];
    let scene = gdoc
        .default_scene()
        .or_else(|| gdoc.scenes().next())
        .ok_or_else(|| format!("{name}: the glTF file has no scene"))?;
    let mut stack: Vec<(gltf::Node, glam::Mat4)> =
        scene.nodes().map(|n| (n, glam::Mat4::IDENTITY)).collect();
    while let Some((n, parent)) = stack.pop() {
        let world = parent * glam::Mat4::from_cols_array_2d(&n.transform().matrix());
        let (_, rot, tr) = world.to_scale_rotation_translation();
        if let Some(m) = n.mesh() {
            node_of[n.index()] = Some(doc.nodes.len());
            doc.nodes.push(Node {
                name: n.name().unwrap_or("node").into(),
                mesh: Some(m.index()),
                translation: tr.to_array(),
                rotation: rot.to_array(),
            });
        }
        stack.extend(n.children().map(|c| (c, world)));
    }
    if doc.nodes.is_empty() {
        return Err(format!("{name}: the glTF file has no mesh nodes"));
    }
    if let Some(anim) = gdoc.animations().next() {
        let mut channels: BTreeMap<usize, NodeChannels> = BTreeMap::new();
        let mut shown: BTreeMap<usize, Vec<(f32, bool)>> = BTreeMap::new();
        for ch in anim.channels() {
            let Some(node) = node_of.get(ch.target().node().index()).copied().flatten() else {
                continue;
            };
            let reader = ch.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(times) = reader.read_inputs() else {
                continue;
            };
            let times: Vec<f32> = times.collect();
            let interpolation = ch.sampler().interpolation();
            match reader.read_outputs() {
                Some(ReadOutputs::Translations(t)) => {
                    channels.entry(node).or_default().0 =
                        Channel::new(times, t.collect(), interpolation);
                }
                Some(ReadOutputs::Rotations(r)) => {
                    channels.entry(node).or_default().1 =
                        Channel::new(times, r.into_f32().collect(), interpolation);
                }
                Some(ReadOutputs::Scales(v)) => {
                    let values: Vec<[f32; 3]> = v.collect();
                    if let Some(c) = Channel::new(times, values, interpolation) {
                        let keys = c.times.iter().zip(&c.values);
                        shown.insert(node, keys.map(|(&t, s)| (t, s != &[0.0; 3])).collect());
                    }
                }
                _ => {}
            }
        }
        // Keys in order (a file's own may not be); a node hidden and shown again at one time
        // keeps the last.
        doc.visibility = shown
            .into_iter()
            .map(|(node, mut keys)| {
                keys.retain(|k| k.0.is_finite());
                keys.sort_by(|a, b| a.0.total_cmp(&b.0));
                keys.reverse();
                keys.dedup_by(|a, b| a.0 == b.0);
                keys.reverse();
                glb::Visibility { node, keys }
            })
            .filter(|v| !v.keys.is_empty())
            .collect();
        let keys = channels.values().flat_map(|(t, r)| {
            [
                t.as_ref().map_or(&[][..], |c| &c.times[..]),
                r.as_ref().map_or(&[][..], |c| &c.times[..]),
            ]
        });
        let times = timeline(keys, sample_interval(&anim));
        if times.len() >= 2 {
            let mut animation = glb::Animation {
                name: anim.name().unwrap_or("animation").into(),
                times: times.clone(),
                tracks: Vec::new(),
            };
            for (node, (translation, rotation)) in channels {
                let rest = &doc.nodes[node];
                let translations = times
                    .iter()
                    .map(|&t| {
                        translation
                            .as_ref()
                            .map_or(rest.translation, |c| c.at(t, lerp))
                    })
                    .collect();
                let rotations = times
                    .iter()
                    .map(|&t| rotation.as_ref().map_or(rest.rotation, |c| c.at(t, slerp)))
                    .collect();
                animation.tracks.push(glb::Track {
                    node,
                    translations,
                    rotations,
                });
            }
            doc.animations.push(animation);
        }
    }
    Ok(doc)
}

/// A node's translation and rotation channels, where it has them.
type NodeChannels = (Option<Channel<3>>, Option<Channel<4>>);

/// An animation channel as read: key times and values, and whether it steps from key to key
/// (glTF's `STEP`) instead of interpolating.
struct Channel<const N: usize> {
    times: Vec<f32>,
    values: Vec<[f32; N]>,
    step: bool,
}

impl<const N: usize> Channel<N> {
    /// The channel of `times` and `values` (of a cubic spline, only the values at the keys:
    /// played linearly); `None` when they do not match.
    fn new(times: Vec<f32>, values: Vec<[f32; N]>, interpolation: Interpolation) -> Option<Self> {
        let values: Vec<[f32; N]> = if interpolation == Interpolation::CubicSpline {
            values.into_iter().skip(1).step_by(3).collect()
        } else {
            values
        };
        (!times.is_empty() && values.len() == times.len()).then_some(Self {
            times,
            values,
            step: interpolation == Interpolation::Step,
        })
    }

    /// The value at `t` (s): the first or last key outside the keys' times, `blend` of the keys
    /// either side between them (or the one before, stepping).
    fn at(&self, t: f32, blend: fn([f32; N], [f32; N], f32) -> [f32; N]) -> [f32; N] {
        let k = self.times.partition_point(|&s| s <= t);
        if k == 0 {
            return self.values[0];
        }
        if k == self.times.len() || self.step {
            return self.values[k - 1];
        }
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        blend(self.values[k - 1], self.values[k], (t - t0) / (t1 - t0))
    }
}

fn lerp(a: [f32; 3], b: [f32; 3], s: f32) -> [f32; 3] {
    glam::Vec3::from(a).lerp(b.into(), s).to_array()
}

/// glTF's interpolation of rotation keys: slerp, the short way round.
fn slerp(a: [f32; 4], b: [f32; 4], s: f32) -> [f32; 4] {
    let (a, b) = (glam::Quat::from_array(a), glam::Quat::from_array(b));
    a.normalize().slerp(b.normalize(), s).to_array()
}

/// The interval of the sample times the animation was made from, s, where the file gives it
/// (the bake writes it as the animation's `extras.sampleInterval`).
fn sample_interval(anim: &gltf::Animation<'_>) -> Option<f32> {
    let extras: serde_json::Value = serde_json::from_str(anim.extras().as_ref()?.get()).ok()?;
    let dt = extras.get("sampleInterval")?.as_f64()? as f32;
    (dt.is_finite() && dt > 0.0).then_some(dt)
}

/// Most samples the timeline gets from a sample interval; a finer one plays at the key times.
const MAX_SAMPLES: usize = 100_000;

/// The times to play the animation at: every key time of every channel (`keys`), and where the
/// file gives the interval it was sampled at, the samples in between too (at key times where
/// there are keys), so that the timeline steps by the file's frames. Between keys the channels
/// are linear, so resampling them at these times plays them exactly.
fn timeline<'a>(keys: impl Iterator<Item = &'a [f32]>, interval: Option<f32>) -> Vec<f32> {
    let mut times: Vec<f32> = keys.flatten().copied().filter(|t| t.is_finite()).collect();
    times.sort_by(f32::total_cmp);
    times.dedup();
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return times;
    };
    let Some(dt) = interval.filter(|&dt| (last - first) / dt < MAX_SAMPLES as f32) else {
        return times;
    };
    let n = ((last - first) / dt).round() as usize;
    let mut grid: Vec<f32> = (0..=n)
        .map(|k| {
            let t = first + k as f32 * dt;
            // The key time nearest the grid's, where one is this close.
            let i = times.partition_point(|&s| s < t);
            [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .filter_map(|i| times.get(i).copied())
                .find(|s| (s - t).abs() <= 0.01 * dt)
                .unwrap_or(t)
        })
        .collect();
    grid.extend(times);
    grid.sort_by(f32::total_cmp);
    grid.dedup();
    grid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_scene_has_a_preview() {
        for (name, _) in bake::scene::BUILT_IN {
            let s = LoadedScene::open(name).unwrap();
            let doc = scene_document(&s).unwrap();
            doc.validate().unwrap();
            assert!(doc.nodes.len() >= s.scene.objects.len(), "{name}");
        }
    }

    #[test]
    fn the_preview_is_the_first_frame_of_the_bake() {
        // Everything that does not break starts where the preview shows it, with the same
        // material (the brick wall: 100+ array copies in running bond).
        for name in ["brick-wall", "window"] {
            let s = LoadedScene::open(name).unwrap();
            let preview = scene_document(&s).unwrap();
            let baked = bake::simulate(
                &s,
                &bake::Overrides {
                    duration: Some(0.01),
                    ..Default::default()
                },
                |_| {},
            )
            .unwrap()
            .to_document();
            let mut compared = 0;
            for n in &preview.nodes {
                let Some(b) = baked.nodes.iter().find(|b| b.name == n.name) else {
                    continue;
                };
                assert_eq!(n.translation, b.translation, "{name}: {}", n.name);
                assert_eq!(n.rotation, b.rotation, "{name}: {}", n.name);
                let pm = &preview.materials[preview.meshes[n.mesh.unwrap()].primitives[0].material];
                let bm = &baked.materials[baked.meshes[b.mesh.unwrap()].primitives[0].material];
                assert_eq!(pm, bm, "{name}: {}", n.name);
                compared += 1;
            }
            let broken = preview.nodes.len() - compared;
            assert!(compared >= 3, "{name}: {compared} nodes compared");
            assert!(
                broken <= 1,
                "{name}: {broken} preview nodes not in the bake"
            );
        }
    }

    #[test]
    fn baked_files_read_back_with_their_animation() {
        let mut doc = scene_document(&LoadedScene::open("brick-wall").unwrap()).unwrap();
        doc.nodes.truncate(1);
        doc.animations.push(glb::Animation {
            name: "a".into(),
            times: vec![0.0, 0.5, 1.0],
            tracks: vec![glb::Track {
                node: 0,
                translations: vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
                rotations: vec![[0.0, 0.0, 0.0, 1.0]; 3],
            }],
        });
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.glb");
        std::fs::write(&path, doc.to_glb().unwrap()).unwrap();
        let back = read_animated_gltf(&path).unwrap();
        assert_eq!(back.nodes.len(), 1);
        assert_eq!(back.animations[0].times, vec![0.0, 0.5, 1.0]);
        assert_eq!(
            back.animations[0].tracks[0].translations[2],
            [2.0, 0.0, 0.0]
        );
    }

    /// A pane whole until 0.25 s and its shard after, as the bake writes them (scale channels
    /// with STEP interpolation), and the glass material's extensions: read back as written.
    #[test]
    fn shown_and_hidden_nodes_and_the_glass_read_back() {
        let mut doc = scene_document(&LoadedScene::open("window").unwrap()).unwrap();
        let pane = doc.nodes.iter().position(|n| n.name == "pane").unwrap();
        let mut shard = doc.nodes[pane].clone();
        shard.name = "pane-shard-0".into();
        doc.nodes = vec![doc.nodes[pane].clone(), shard];
        doc.animations.push(glb::Animation {
            name: "a".into(),
            times: vec![0.0, 0.5, 1.0],
            tracks: vec![glb::Track {
                node: 1,
                translations: vec![[0.0; 3], [0.0, 0.0, -1.0], [0.0, 0.0, -2.0]],
                rotations: vec![[0.0, 0.0, 0.0, 1.0]; 3],
            }],
        });
        doc.visibility = vec![
            glb::Visibility {
                node: 0,
                keys: vec![(0.0, true), (0.25, false)],
            },
            glb::Visibility {
                node: 1,
                keys: vec![(0.0, false), (0.25, true)],
            },
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.glb");
        std::fs::write(&path, doc.to_glb().unwrap()).unwrap();
        let back = read_animated_gltf(&path).unwrap();
        let keys = |name: &str| {
            let node = back.nodes.iter().position(|n| n.name == name).unwrap();
            back.visibility
                .iter()
                .find(|v| v.node == node)
                .map(|v| v.keys.clone())
        };
        assert_eq!(keys("pane"), Some(vec![(0.0, true), (0.25, false)]));
        assert_eq!(keys("pane-shard-0"), Some(vec![(0.0, false), (0.25, true)]));
        // The scale-only node gets no motion track.
        let pane = back.nodes.iter().position(|n| n.name == "pane").unwrap();
        assert!(back.animations[0].tracks.iter().all(|t| t.node != pane));
        let glass = back.materials.iter().find(|m| m.name == "glass").unwrap();
        assert_eq!(Some(glass), bake::pipeline::material("glass").as_ref());
    }

    /// The bake writes keys only where the motion needs them, rotations as 16-bit integers and
    /// flat meshes without normals: read back, every sample time is there again, with the pose
    /// linear interpolation gives it, and the triangles have their own normals.
    #[test]
    fn sparse_keys_read_back_at_every_sample_time() {
        let mut doc = scene_document(&LoadedScene::open("brick-wall").unwrap()).unwrap();
        doc.nodes.truncate(2);
        let times: Vec<f32> = (0..=60).map(|k| k as f32 / 60.0).collect();
        // Node 0 rests, then slides along x at 1 m/s and turns about y at 2 rad/s from 0.5 s;
        // node 1 falls (every sample a key).
        let slide = |t: f32| (t - 0.5).max(0.0);
        let pose = |t: f32| {
            let q = glam::Quat::from_rotation_y(2.0 * slide(t));
            ([slide(t), 0.0, 0.0], q.to_array())
        };
        let fall = |t: f32| [0.0, 2.0 - 4.9 * t * t, 1.0];
        doc.animations.push(glb::Animation {
            name: "blast".into(),
            times: times.clone(),
            tracks: vec![
                glb::Track {
                    node: 0,
                    translations: times.iter().map(|&t| pose(t).0).collect(),
                    rotations: times.iter().map(|&t| pose(t).1).collect(),
                },
                glb::Track {
                    node: 1,
                    translations: times.iter().map(|&t| fall(t)).collect(),
                    rotations: vec![[0.0, 0.0, 0.0, 1.0]; times.len()],
                },
            ],
        });
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.glb");
        std::fs::write(&path, doc.to_glb().unwrap()).unwrap();
        let (g, _, _) = gltf::import(&path).unwrap();
        let keys: Vec<usize> = g
            .animations()
            .next()
            .unwrap()
            .samplers()
            .map(|s| s.input().count())
            .collect();
        assert!(keys[0] < 10 && keys[1] < 20 && keys[2] == 61, "{keys:?}");
        let back = read_animated_gltf(&path).unwrap();
        let anim = &back.animations[0];
        assert_eq!(anim.times.len(), times.len());
        for (a, b) in anim.times.iter().zip(&times) {
            assert!((a - b).abs() < 1e-6, "{a} {b}");
        }
        // The document's nodes come back in the reverse order of the scene's.
        let track = |name: &str| {
            let node = back.nodes.iter().position(|n| n.name == name).unwrap();
            anim.tracks.iter().find(|t| t.node == node).unwrap()
        };
        let (slid, fell) = (track(&doc.nodes[0].name), track(&doc.nodes[1].name));
        for (k, &t) in times.iter().enumerate() {
            let p = glam::Vec3::from(slid.translations[k]);
            assert!(p.distance(pose(t).0.into()) < 1.1e-4, "{t}: {p}");
            let q = glam::Quat::from_array(slid.rotations[k]);
            let angle = q.angle_between(glam::Quat::from_array(pose(t).1));
            assert!(angle < 1.1 * glb::ROTATION_TOLERANCE, "{t}: {angle}");
            assert_eq!(fell.translations[k], fall(t));
        }
        // The bricks' flat faces: every corner of a triangle has the triangle's normal.
        let mesh = &back.meshes[back.nodes[0].mesh.unwrap()];
        for t in mesh.primitives[0].indices.chunks_exact(3) {
            let c: Vec<glam::Vec3> = t
                .iter()
                .map(|&k| glam::Vec3::from(mesh.vertices[k as usize].position))
                .collect();
            let n = (c[1] - c[0]).cross(c[2] - c[0]).normalize();
            for k in t {
                let m = glam::Vec3::from(mesh.vertices[*k as usize].normal);
                assert!(m.dot(n) > 0.9999, "{m} {n}");
            }
        }
    }
}
