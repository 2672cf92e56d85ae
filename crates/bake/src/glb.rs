//! A small, deterministic writer for binary glTF 2.0 (`.glb`) with node animation.
//!
//! The bake writes one node per fragment or object, meshes shared where identical, PBR materials
//! (glass through `KHR_materials_transmission` with alpha blending as the fallback for viewers
//! without the extension) and one animation whose translation and rotation channels are sampled
//! at a fixed frame rate. Everything is laid out in one binary buffer; JSON keys are sorted, so
//! the same document gives the same bytes on every run and platform.
//!
//! The output is checked with the Khronos glTF-Validator in CI (`.ci/gltf-validate`).

use serde_json::{Map, Value, json};

/// A vertex of a mesh: position, normal and texture coordinate, in the node's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Position, metres.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Texture coordinate.
    pub uv: [f32; 2],
}

/// A triangle list drawn with one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Primitive {
    /// Vertex indices, three per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
    /// Index into [`Document::materials`].
    pub material: usize,
}

/// A mesh: shared vertices and one or more primitives (one per material).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Name shown in DCC tools.
    pub name: String,
    /// The vertices all primitives index.
    pub vertices: Vec<Vertex>,
    /// Triangle lists, one per material.
    pub primitives: Vec<Primitive>,
}

/// How a material's alpha is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AlphaMode {
    /// Fully opaque.
    #[default]
    Opaque,
    /// Alpha-blended.
    Blend,
}

/// A metallic-roughness PBR material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name shown in DCC tools.
    pub name: String,
    /// Linear RGBA base colour.
    pub base_color: [f32; 4],
    /// Metalness, 0 to 1.
    pub metallic: f32,
    /// Roughness, 0 to 1.
    pub roughness: f32,
    /// Alpha mode.
    pub alpha_mode: AlphaMode,
    /// `KHR_materials_transmission` factor (glass), if any.
    pub transmission: Option<f32>,
    /// Whether back faces are drawn.
    pub double_sided: bool,
}

/// A node: a named transform, optionally with a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Name shown in DCC tools.
    pub name: String,
    /// Index into [`Document::meshes`].
    pub mesh: Option<usize>,
    /// Translation at rest (before any animation), metres.
    pub translation: [f32; 3],
    /// Rotation at rest as a unit quaternion `[x, y, z, w]`.
    pub rotation: [f32; 4],
}

/// The sampled motion of one node.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Index into [`Document::nodes`].
    pub node: usize,
    /// One translation per sample time, for the first samples of the animation: a track may
    /// stop early (a body come to rest holds its last pose), never later.
    pub translations: Vec<[f32; 3]>,
    /// One unit quaternion `[x, y, z, w]` per translation.
    pub rotations: Vec<[f32; 4]>,
}

/// One animation; all tracks share the sample times (a track may use only the first of them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Animation {
    /// Name shown in DCC tools.
    pub name: String,
    /// Sample times in seconds, strictly increasing.
    pub times: Vec<f32>,
    /// Node tracks.
    pub tracks: Vec<Track>,
}

/// A whole glTF document: one scene holding every node at the root.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document {
    /// Meshes, referenced by nodes.
    pub meshes: Vec<Mesh>,
    /// Materials, referenced by primitives.
    pub materials: Vec<Material>,
    /// Nodes, all children of the scene root.
    pub nodes: Vec<Node>,
    /// Animations.
    pub animations: Vec<Animation>,
}

/// A problem that makes a [`Document`] unwritable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GlbError(pub String);

impl std::fmt::Display for GlbError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GlbError {}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

struct Writer {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Writer {
    fn view(&mut self, bytes: &[u8], target: Option<u32>, stride: Option<usize>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = Map::new();
        v.insert("buffer".into(), json!(0));
        v.insert("byteOffset".into(), json!(self.bin.len()));
        v.insert("byteLength".into(), json!(bytes.len()));
        if let Some(t) = target {
            v.insert("target".into(), json!(t));
        }
        if let Some(s) = stride {
            v.insert("byteStride".into(), json!(s));
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(Value::Object(v));
        self.views.len() - 1
    }

    fn accessor(
        &mut self,
        view: usize,
        offset: usize,
        component: u32,
        count: usize,
        kind: &str,
        minmax: Option<(Vec<f32>, Vec<f32>)>,
    ) -> usize {
        let mut a = Map::new();
        a.insert("bufferView".into(), json!(view));
        if offset != 0 {
            a.insert("byteOffset".into(), json!(offset));
        }
        a.insert("componentType".into(), json!(component));
        a.insert("count".into(), json!(count));
        a.insert("type".into(), json!(kind));
        if let Some((min, max)) = minmax {
            a.insert(
                "min".into(),
                json!(min.iter().map(|&x| f64::from(x)).collect::<Vec<_>>()),
            );
            a.insert(
                "max".into(),
                json!(max.iter().map(|&x| f64::from(x)).collect::<Vec<_>>()),
            );
        }
        self.accessors.push(Value::Object(a));
        self.accessors.len() - 1
    }

    fn floats<const N: usize>(
        &mut self,
        data: &[[f32; N]],
        kind: &str,
        with_minmax: bool,
    ) -> usize {
        let mut bytes = Vec::with_capacity(data.len() * N * 4);
        for v in data {
            for x in v {
                bytes.extend_from_slice(&x.to_le_bytes());
            }
        }
        let view = self.view(&bytes, None, None);
        let mm = with_minmax.then(|| min_max(data));
        self.accessor(view, 0, FLOAT, data.len(), kind, mm)
    }
}

fn min_max<const N: usize>(data: &[[f32; N]]) -> (Vec<f32>, Vec<f32>) {
    let mut min = vec![f32::INFINITY; N];
    let mut max = vec![f32::NEG_INFINITY; N];
    for v in data {
        for i in 0..N {
            min[i] = min[i].min(v[i]);
            max[i] = max[i].max(v[i]);
        }
    }
    (min, max)
}

impl Document {
    /// Checks references and values, so that a written file is valid glTF.
    ///
    /// # Errors
    /// A [`GlbError`] naming the mesh, node or track at fault.
    pub fn validate(&self) -> Result<(), GlbError> {
        let err = |s: String| Err(GlbError(s));
        for (i, m) in self.meshes.iter().enumerate() {
            if m.vertices.is_empty() || m.primitives.is_empty() {
                return err(format!(
                    "mesh {i} ({}) has no vertices or no primitives",
                    m.name
                ));
            }
            if m.vertices.iter().any(|v| {
                v.position
                    .iter()
                    .chain(&v.normal)
                    .chain(&v.uv)
                    .any(|x| !x.is_finite())
            }) {
                return err(format!("mesh {i} ({}) has a non-finite vertex", m.name));
            }
            for p in &m.primitives {
                if p.indices.is_empty() || p.indices.len() % 3 != 0 {
                    return err(format!(
                        "mesh {i} ({}) has a primitive whose index count is not a positive multiple of 3",
                        m.name
                    ));
                }
                if p.indices.iter().any(|&k| k as usize >= m.vertices.len()) {
                    return err(format!(
                        "mesh {i} ({}) indexes a vertex out of range",
                        m.name
                    ));
                }
                if p.material >= self.materials.len() {
                    return err(format!(
                        "mesh {i} ({}) uses unknown material {}",
                        m.name, p.material
                    ));
                }
            }
        }
        for (i, n) in self.nodes.iter().enumerate() {
            if n.mesh.is_some_and(|m| m >= self.meshes.len()) {
                return err(format!("node {i} ({}) uses an unknown mesh", n.name));
            }
        }
        for a in &self.animations {
            if a.times.is_empty()
                || a.times
                    .windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return err(format!(
                    "animation {} needs strictly increasing sample times",
                    a.name
                ));
            }
            for t in &a.tracks {
                if t.node >= self.nodes.len() {
                    return err(format!(
                        "animation {} animates unknown node {}",
                        a.name, t.node
                    ));
                }
                if t.translations.is_empty()
                    || t.translations.len() > a.times.len()
                    || t.rotations.len() != t.translations.len()
                {
                    return err(format!(
                        "animation {} track for node {} has the wrong sample count",
                        a.name, t.node
                    ));
                }
            }
        }
        Ok(())
    }

    /// Serialises the document as a binary glTF file.
    ///
    /// # Errors
    /// The [`GlbError`] of [`Document::validate`].
    pub fn to_glb(&self) -> Result<Vec<u8>, GlbError> {
        self.validate()?;
        let mut w = Writer {
            bin: Vec::new(),
            views: Vec::new(),
            accessors: Vec::new(),
        };

        let mut meshes = Vec::with_capacity(self.meshes.len());
        for m in &self.meshes {
            // Interleaved vertex buffer: position, normal, uv (32 bytes a vertex).
            let mut bytes = Vec::with_capacity(m.vertices.len() * 32);
            for v in &m.vertices {
                for x in v.position.iter().chain(&v.normal).chain(&v.uv) {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
            let view = w.view(&bytes, Some(ARRAY_BUFFER), Some(32));
            let positions: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.position).collect();
            let pos = w.accessor(
                view,
                0,
                FLOAT,
                m.vertices.len(),
                "VEC3",
                Some(min_max(&positions)),
            );
            let nor = w.accessor(view, 12, FLOAT, m.vertices.len(), "VEC3", None);
            let uv = w.accessor(view, 24, FLOAT, m.vertices.len(), "VEC2", None);
            let mut prims = Vec::new();
            for p in &m.primitives {
                let bytes: Vec<u8> = p.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
                let view = w.view(&bytes, Some(ELEMENT_ARRAY_BUFFER), None);
                let idx = w.accessor(view, 0, UNSIGNED_INT, p.indices.len(), "SCALAR", None);
                prims.push(json!({
                    "attributes": {"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv},
                    "indices": idx,
                    "material": p.material,
                    "mode": 4,
                }));
            }
            meshes.push(json!({"name": m.name, "primitives": prims}));
        }

        let mut animations = Vec::new();
        for a in &self.animations {
            let times: Vec<[f32; 1]> = a.times.iter().map(|&t| [t]).collect();
            let input = w.floats(&times, "SCALAR", true);
            // A shorter track's input: the first samples of the same buffer view.
            let times_view = w.views.len() - 1;
            let mut inputs: Vec<(usize, usize)> = vec![(times.len(), input)];
            let mut samplers = Vec::new();
            let mut channels = Vec::new();
            for t in &a.tracks {
                let n = t.translations.len();
                let input = match inputs.iter().find(|(len, _)| *len == n) {
                    Some(&(_, accessor)) => accessor,
                    None => {
                        let mm = min_max(&times[..n]);
                        let accessor = w.accessor(times_view, 0, FLOAT, n, "SCALAR", Some(mm));
                        inputs.push((n, accessor));
                        accessor
                    }
                };
                let tr = w.floats(&t.translations, "VEC3", false);
                let ro = w.floats(&t.rotations, "VEC4", false);
                for (path, output) in [("translation", tr), ("rotation", ro)] {
                    channels.push(json!({"sampler": samplers.len(), "target": {"node": t.node, "path": path}}));
                    samplers
                        .push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
                }
            }
            animations.push(json!({"name": a.name, "samplers": samplers, "channels": channels}));
        }

        let materials: Vec<Value> = self.materials.iter().map(material_json).collect();
        let nodes: Vec<Value> = self
            .nodes
            .iter()
            .map(|n| {
                let mut o = Map::new();
                o.insert("name".into(), json!(n.name));
                if let Some(m) = n.mesh {
                    o.insert("mesh".into(), json!(m));
                }
                o.insert("translation".into(), json!(n.translation.map(f64::from)));
                o.insert("rotation".into(), json!(n.rotation.map(f64::from)));
                Value::Object(o)
            })
            .collect();

        while !w.bin.len().is_multiple_of(4) {
            w.bin.push(0);
        }
        let mut root = Map::new();
        root.insert("asset".into(), json!({"version": "2.0", "generator": concat!("blast-fracture bake ", env!("CARGO_PKG_VERSION"))}));
        root.insert("scene".into(), json!(0));
        root.insert(
            "scenes".into(),
            json!([{"name": "blast", "nodes": (0..self.nodes.len()).collect::<Vec<_>>()}]),
        );
        root.insert("nodes".into(), Value::Array(nodes));
        if !meshes.is_empty() {
            root.insert("meshes".into(), Value::Array(meshes));
        }
        if !materials.is_empty() {
            root.insert("materials".into(), Value::Array(materials));
        }
        if self.materials.iter().any(|m| m.transmission.is_some()) {
            root.insert(
                "extensionsUsed".into(),
                json!(["KHR_materials_transmission"]),
            );
        }
        if !animations.is_empty() {
            root.insert("animations".into(), Value::Array(animations));
        }
        if !w.bin.is_empty() {
            root.insert("buffers".into(), json!([{"byteLength": w.bin.len()}]));
            root.insert("bufferViews".into(), Value::Array(w.views));
            root.insert("accessors".into(), Value::Array(w.accessors));
        }
        let mut text =
            serde_json::to_vec(&Value::Object(root)).map_err(|e| GlbError(e.to_string()))?;
        while text.len() % 4 != 0 {
            text.push(b' ');
        }
        let has_bin = !w.bin.is_empty();
        let total = 12 + 8 + text.len() + if has_bin { 8 + w.bin.len() } else { 0 };
        let total_u32 = u32::try_from(total).map_err(|_| {
            GlbError(format!(
                "the file would be {total} bytes, over glTF's 4 GiB limit"
            ))
        })?;
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&total_u32.to_le_bytes());
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&text);
        if has_bin {
            out.extend_from_slice(&(w.bin.len() as u32).to_le_bytes());
            out.extend_from_slice(b"BIN\0");
            out.extend_from_slice(&w.bin);
        }
        Ok(out)
    }
}

fn material_json(m: &Material) -> Value {
    let mut o = Map::new();
    o.insert("name".into(), json!(m.name));
    o.insert(
        "pbrMetallicRoughness".into(),
        json!({
            "baseColorFactor": m.base_color.map(f64::from),
            "metallicFactor": f64::from(m.metallic),
            "roughnessFactor": f64::from(m.roughness),
        }),
    );
    if m.alpha_mode == AlphaMode::Blend {
        o.insert("alphaMode".into(), json!("BLEND"));
    }
    if m.double_sided {
        o.insert("doubleSided".into(), json!(true));
    }
    if let Some(t) = m.transmission {
        o.insert(
            "extensions".into(),
            json!({"KHR_materials_transmission": {"transmissionFactor": f64::from(t)}}),
        );
    }
    Value::Object(o)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Mesh {
        // A unit quad pair: enough for the reader round trip.
        let v = |p: [f32; 3]| Vertex {
            position: p,
            normal: [0.0, 0.0, 1.0],
            uv: [p[0], p[1]],
        };
        Mesh {
            name: "quad".into(),
            vertices: vec![
                v([0.0, 0.0, 0.0]),
                v([1.0, 0.0, 0.0]),
                v([1.0, 1.0, 0.0]),
                v([0.0, 1.0, 0.0]),
            ],
            primitives: vec![Primitive {
                indices: vec![0, 1, 2, 0, 2, 3],
                material: 0,
            }],
        }
    }

    fn doc() -> Document {
        Document {
            meshes: vec![cube()],
            materials: vec![Material {
                name: "glass".into(),
                base_color: [0.8, 0.9, 1.0, 0.3],
                metallic: 0.0,
                roughness: 0.05,
                alpha_mode: AlphaMode::Blend,
                transmission: Some(1.0),
                double_sided: true,
            }],
            nodes: vec![
                Node {
                    name: "a".into(),
                    mesh: Some(0),
                    translation: [0.0; 3],
                    rotation: [0.0, 0.0, 0.0, 1.0],
                },
                Node {
                    name: "b".into(),
                    mesh: Some(0),
                    translation: [2.0, 0.0, 0.0],
                    rotation: [0.0, 0.0, 0.0, 1.0],
                },
            ],
            animations: vec![Animation {
                name: "blast".into(),
                times: vec![0.0, 0.5, 1.0],
                tracks: vec![Track {
                    node: 1,
                    translations: vec![[2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [2.0, 3.0, 0.0]],
                    rotations: vec![[0.0, 0.0, 0.0, 1.0]; 3],
                }],
            }],
        }
    }

    #[test]
    fn an_independent_reader_sees_what_was_written() {
        let bytes = doc().to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).expect("gltf crate parses the file");
        assert_eq!(g.nodes().count(), 2);
        assert_eq!(g.meshes().count(), 1);
        let anim = g.animations().next().unwrap();
        assert_eq!(anim.channels().count(), 2);
        let blob = g.blob.as_deref().unwrap();
        let mesh = g.meshes().next().unwrap();
        let prim = mesh.primitives().next().unwrap();
        let reader = prim.reader(|_| Some(blob));
        let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(pos[2], [1.0, 1.0, 0.0]);
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(idx, vec![0, 1, 2, 0, 2, 3]);
        let ch = anim.channels().next().unwrap();
        let r = ch.reader(|_| Some(blob));
        let outputs = match r.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Translations(t) => t.collect::<Vec<_>>(),
            _ => panic!("first channel should be the translation"),
        };
        assert_eq!(outputs[2], [2.0, 3.0, 0.0]);
        assert_eq!(bytes.len() % 4, 0);
        assert_eq!(
            u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
            bytes.len()
        );
    }

    /// A track that stops early (a body at rest) reads back with its own, shorter input: the
    /// first sample times, with their own min and max, on the same buffer view.
    #[test]
    fn a_short_track_reads_back_with_the_first_sample_times() {
        let mut d = doc();
        let mut short = d.animations[0].tracks[0].clone();
        short.node = 0;
        short.translations.truncate(2);
        short.rotations.truncate(2);
        d.animations[0].tracks.push(short);
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let anim = g.animations().next().unwrap();
        let counts: Vec<(usize, Vec<f32>)> = anim
            .channels()
            .map(|c| {
                let r = c.reader(|_| Some(blob));
                let times: Vec<f32> = r.read_inputs().unwrap().collect();
                (c.target().node().index(), times)
            })
            .collect();
        assert_eq!(counts[0], (1, vec![0.0, 0.5, 1.0]));
        assert_eq!(counts[2], (0, vec![0.0, 0.5]));
        let input = anim.samplers().nth(2).unwrap().input();
        assert_eq!(input.max(), Some(serde_json::json!([0.5])));
        // Longer than the animation, or translations and rotations of different lengths: refused.
        let mut long = d.clone();
        long.animations[0].tracks[1].translations.push([0.0; 3]);
        assert!(long.to_glb().is_err());
        long.animations[0].tracks[1]
            .rotations
            .push([0.0, 0.0, 0.0, 1.0]);
        long.animations[0].tracks[1]
            .rotations
            .push([0.0, 0.0, 0.0, 1.0]);
        assert!(long.to_glb().is_err());
    }

    #[test]
    fn same_document_same_bytes() {
        let bytes = doc().to_glb().unwrap();
        assert_eq!(bytes, doc().to_glb().unwrap());
        // And the bytes every earlier version wrote: a digest committed from a run, so a change
        // in the writer's layout shows up here (update it when that is intended).
        let digest = test_support::fnv1a(&bytes);
        println!("test document: FNV-1a digest {digest:#018x}");
        assert_eq!(digest, DOC_DIGEST);
    }

    const DOC_DIGEST: u64 = 0x6758_d234_1d54_06c2;

    #[test]
    fn bad_documents_are_refused() {
        let mut d = doc();
        d.animations[0].times = vec![0.0, 0.0, 1.0];
        assert!(d.to_glb().is_err());
        let mut d = doc();
        d.meshes[0].primitives[0].indices.push(9);
        assert!(d.to_glb().is_err());
        let mut d = doc();
        d.nodes[0].mesh = Some(3);
        assert!(d.to_glb().is_err());
    }
}
