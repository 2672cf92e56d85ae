//! The still scene shown before a simulation: every object of a scene as a node of a
//! [`glb::Document`] at rest (panes whole, arrays expanded, glTF meshes loaded), and animated
//! glTF files read back into a document for playback.

use std::path::Path;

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

/// Reads a `.glb`/`.gltf` file with its first animation (translation and rotation channels)
/// into a document, for playing back a baked file. Node transforms are flattened to the root.
///
/// # Errors
/// A message naming the file when it cannot be read or holds no meshes.
pub fn read_animated_gltf(path: &Path) -> Result<Document, String> {
    let name = path.display();
    let (gdoc, buffers, _) = gltf::import(path).map_err(|e| {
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
            transmission: None,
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
            let normals: Vec<[f32; 3]> = reader
                .read_normals()
                .map(|n| n.collect())
                .unwrap_or_else(|| vec![[0.0, 1.0, 0.0]; positions.len()]);
            let indices: Vec<u32> = reader
                .read_indices()
                .map(|i| i.into_u32().collect())
                .unwrap_or_else(|| (0..positions.len() as u32).collect());
            let base = out.vertices.len() as u32;
            for (i, p) in positions.iter().enumerate() {
                out.vertices.push(Vertex {
                    position: *p,
                    normal: normals.get(i).copied().unwrap_or([0.0, 1.0, 0.0]),
                    uv: [0.0, 0.0],
                });
            }
            out.primitives.push(Primitive {
                indices: indices.into_iter().map(|k| k + base).collect(),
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
        let mut tracks: std::collections::BTreeMap<usize, Channels> = Default::default();
        for ch in anim.channels() {
            let Some(node) = node_of.get(ch.target().node().index()).copied().flatten() else {
                continue;
            };
            let reader = ch.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(times) = reader.read_inputs() else {
                continue;
            };
            let times: Vec<f32> = times.collect();
            let entry = tracks.entry(node).or_default();
            match reader.read_outputs() {
                Some(gltf::animation::util::ReadOutputs::Translations(t)) => {
                    entry.1 = t.collect();
                    entry.0 = times;
                }
                Some(gltf::animation::util::ReadOutputs::Rotations(r)) => {
                    entry.2 = r.into_f32().collect();
                    entry.3 = times;
                }
                _ => {}
            }
        }
        // The bake samples every channel at the same times; resample others onto the first.
        let times = tracks
            .values()
            .map(|t| {
                if t.0.is_empty() {
                    t.3.clone()
                } else {
                    t.0.clone()
                }
            })
            .max_by_key(Vec::len)
            .unwrap_or_default();
        if times.len() >= 2 {
            let mut animation = glb::Animation {
                name: anim.name().unwrap_or("animation").into(),
                times: times.clone(),
                tracks: Vec::new(),
            };
            for (node, (tt, tr, rt, rot)) in tracks {
                let rest = &doc.nodes[node];
                let translations = times
                    .iter()
                    .map(|&t| resample(&tt, &tr, t).unwrap_or(rest.translation))
                    .collect();
                let rotations = times
                    .iter()
                    .map(|&t| resample(&rot, &rt, t).unwrap_or(rest.rotation))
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

/// A node's sampled channels: translation times and values, rotation values and times.
type Channels = (Vec<f32>, Vec<[f32; 3]>, Vec<[f32; 4]>, Vec<f32>);

/// Value of a sampled channel at `t` (step to the previous sample; the bake samples densely).
fn resample<const N: usize>(times: &[f32], values: &[[f32; N]], t: f32) -> Option<[f32; N]> {
    if times.is_empty() || values.len() != times.len() {
        return None;
    }
    let k = times.partition_point(|&s| s <= t).saturating_sub(1);
    values.get(k).copied()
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
}
