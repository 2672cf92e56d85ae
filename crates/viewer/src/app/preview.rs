//! The still scene shown before a simulation: every object of a scene as a node of a
//! [`glb::Document`] at rest (panes whole, arrays expanded, glTF meshes loaded), and animated
//! glTF files read back into a document for playback.

use std::path::Path;

use glam::{DQuat, DVec3, EulerRot};

use bake::glb::{self, AlphaMode, Document, Material, Mesh, Node, Primitive, Vertex};
use bake::mesh_io;
use bake::scene::{LoadedScene, ShapeSpec};

/// The colour and look of a named scene material.
pub fn material(name: &str) -> Material {
    let (rgb, roughness, glass) = match name {
        "glass" => ([0.80, 0.92, 0.95], 0.05, true),
        "brick" => ([0.55, 0.22, 0.15], 0.85, false),
        "frame" | "wood" => ([0.45, 0.30, 0.18], 0.7, false),
        "steel" => ([0.6, 0.62, 0.65], 0.35, false),
        _ => ([0.62, 0.62, 0.60], 0.9, false),
    };
    Material {
        name: name.into(),
        base_color: [rgb[0], rgb[1], rgb[2], if glass { 0.25 } else { 1.0 }],
        metallic: if name == "steel" { 0.8 } else { 0.0 },
        roughness,
        alpha_mode: if glass {
            AlphaMode::Blend
        } else {
            AlphaMode::Opaque
        },
        transmission: glass.then_some(0.9),
        double_sided: glass,
    }
}

/// A box of `size` (m) centred on the origin, flat-shaded, with material 0.
pub fn box_mesh(name: &str, size: [f64; 3]) -> Mesh {
    let h = [
        size[0] as f32 * 0.5,
        size[1] as f32 * 0.5,
        size[2] as f32 * 0.5,
    ];
    let mut m = Mesh {
        name: name.into(),
        ..Default::default()
    };
    let mut indices = Vec::new();
    // Each face: normal axis, sign; corners in counter-clockwise order seen from outside.
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = m.vertices.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut p = [0.0f32; 3];
                p[axis] = sign * h[axis];
                p[u] = a * h[u];
                p[v] = b * sign * h[v];
                let mut n = [0.0f32; 3];
                n[axis] = sign;
                m.vertices.push(Vertex {
                    position: p,
                    normal: n,
                    uv: [(a + 1.0) * 0.5, (b + 1.0) * 0.5],
                });
            }
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    m.primitives.push(Primitive {
        indices,
        material: 0,
    });
    m
}

fn gltf_mesh(name: &str, path: &Path, scale: f64) -> Result<Mesh, String> {
    let tri = mesh_io::load_gltf(path, scale).map_err(|e| e.to_string())?;
    let mut m = Mesh {
        name: name.into(),
        ..Default::default()
    };
    let mut indices = Vec::new();
    for t in &tri.triangles {
        let p = t.map(|k| tri.positions[k as usize]);
        let n = (p[1] - p[0])
            .cross(p[2] - p[0])
            .normalize_or_zero()
            .as_vec3()
            .to_array();
        let base = m.vertices.len() as u32;
        for q in p {
            m.vertices.push(Vertex {
                position: q.as_vec3().to_array(),
                normal: n,
                uv: [0.0, 0.0],
            });
        }
        indices.extend_from_slice(&[base, base + 1, base + 2]);
    }
    if indices.is_empty() {
        return Err(format!(
            "{}: the glTF file has no triangles",
            path.display()
        ));
    }
    m.primitives.push(Primitive {
        indices,
        material: 0,
    });
    Ok(m)
}

/// The scene at rest as a document: one node per object (per copy of an array).
///
/// # Errors
/// A message naming the glTF file that could not be read.
pub fn scene_document(scene: &LoadedScene) -> Result<Document, String> {
    let mut doc = Document::default();
    let mut material_index = std::collections::BTreeMap::new();
    for o in &scene.scene.objects {
        let mat_name = o.material.clone().unwrap_or_else(|| {
            if matches!(o.shape, ShapeSpec::Pane { .. }) {
                "glass".into()
            } else {
                "concrete".into()
            }
        });
        let mat = *material_index.entry(mat_name.clone()).or_insert_with(|| {
            doc.materials.push(material(&mat_name));
            doc.materials.len() - 1
        });
        let mut mesh = match &o.shape {
            ShapeSpec::Box { size } => box_mesh(&o.name, *size),
            ShapeSpec::Pane {
                width,
                height,
                thickness,
            } => box_mesh(&o.name, [*width, *height, *thickness]),
            ShapeSpec::Gltf { path, scale } => {
                let path = if path.is_absolute() {
                    path.clone()
                } else {
                    scene.base_dir.join(path)
                };
                gltf_mesh(&o.name, &path, *scale)
                    .map_err(|e| format!("{}: object '{}': {e}", scene.source, o.name))?
            }
        };
        for p in &mut mesh.primitives {
            p.material = mat;
        }
        doc.meshes.push(mesh);
        let mesh_id = doc.meshes.len() - 1;
        let r = o.rotation_deg.map(f64::to_radians);
        let rot = DQuat::from_euler(EulerRot::ZYX, r[2], r[1], r[0]);
        let base = DVec3::from_array(o.position);
        let copies: Vec<(String, DVec3)> = match &o.array {
            None => vec![(o.name.clone(), DVec3::ZERO)],
            Some(a) => {
                let mut v = Vec::new();
                for row in 0..a.count[1] {
                    let shift = a.running_bond && row % 2 == 1;
                    let cols = if shift {
                        a.count[0].saturating_sub(1)
                    } else {
                        a.count[0]
                    };
                    for col in 0..cols {
                        let x = f64::from(col) * a.spacing[0]
                            + if shift { a.spacing[0] * 0.5 } else { 0.0 };
                        v.push((
                            format!("{}-{row}-{col}", o.name),
                            DVec3::new(x, f64::from(row) * a.spacing[1], 0.0),
                        ));
                    }
                }
                v
            }
        };
        for (name, offset) in copies {
            let p = base + rot * offset;
            doc.nodes.push(Node {
                name,
                mesh: Some(mesh_id),
                translation: p.as_vec3().to_array(),
                rotation: rot.as_quat().to_array(),
            });
        }
    }
    Ok(doc)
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
    doc.materials.push(material("concrete"));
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
    fn box_faces_point_outwards() {
        let m = box_mesh("b", [1.0, 2.0, 3.0]);
        for t in m.primitives[0].indices.chunks(3) {
            let p: Vec<glam::Vec3> = t
                .iter()
                .map(|&k| glam::Vec3::from_array(m.vertices[k as usize].position))
                .collect();
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let c = (p[0] + p[1] + p[2]) / 3.0;
            assert!(n.dot(c) > 0.0, "inward face");
        }
    }

    #[test]
    fn baked_files_read_back_with_their_animation() {
        let mut doc = Document {
            meshes: vec![box_mesh("b", [1.0; 3])],
            materials: vec![material("brick")],
            ..Default::default()
        };
        doc.nodes.push(Node {
            name: "n".into(),
            mesh: Some(0),
            translation: [0.0; 3],
            rotation: [0.0, 0.0, 0.0, 1.0],
        });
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
