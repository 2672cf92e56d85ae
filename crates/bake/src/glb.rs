//! A small, deterministic writer for binary glTF 2.0 (`.glb`) with node animation.
//!
//! The bake writes one node per fragment or object, meshes shared where identical, PBR materials
//! (glass through `KHR_materials_transmission`, `KHR_materials_volume` and `KHR_materials_ior`,
//! opaque and pale for viewers without them) and one animation with a translation and a rotation
//! channel per moving node, and a scale channel with `STEP` interpolation per node that is shown
//! or hidden at some time ([`Visibility`]: a pane whole until it breaks, its shards after). Everything is laid out in one binary buffer; JSON keys are sorted, so the same
//! document gives the same bytes on every run and platform.
//!
//! # What the file holds
//!
//! Only core glTF 2.0 is required (the material extensions are used, none required), so every
//! glTF reader opens the file.
//! What makes it smaller than one float per value and sample:
//!
//! - **Keys where the motion needs them.** A sample that linear interpolation between the keys
//!   kept either side reproduces to within [`TRANSLATION_TOLERANCE`] (0.1 mm) and
//!   [`ROTATION_TOLERANCE`] (0.05°) is left out; the first and the last sample of a track are
//!   always keys. A body at rest, or sliding straight at a constant speed, costs two keys
//!   instead of one per frame; a body in free fall keeps its translation keys (at 60 samples a
//!   second, gravity bends the path by more than 0.1 mm between every other sample). Each
//!   channel is written the way that takes fewer bytes: its keys with times of their own
//!   (shared by every channel with the same key times, the translation and rotation of a track
//!   kept at the same times where that is smaller), or every sample, at the first of the
//!   animation's sample times, which all such channels share. [`WriteOptions::keep_every_key`]
//!   writes every sample of every track.
//! - **Rotations as 16-bit integers** (normalized `SHORT`, which core glTF allows for rotation
//!   outputs), each quaternion on the same side as the one before it, so that every reader
//!   turns the short way between keys, and rounded to the nearest unit length (for readers
//!   that do not normalize). The rounding (under 0.01°) is part of the rotation tolerance:
//!   keys are chosen on the rounded values, measured against the exact ones.
//! - **Meshes**: vertices equal in position, normal and texture coordinate are written once;
//!   indices are 16-bit in a mesh of fewer than 65,536 vertices; a mesh whose vertices all have
//!   their triangle's own normal (flat shading, as the bake's meshes are) is written without
//!   normals, which glTF readers must then compute so (within 0.1° of the document's).
//! - JSON numbers as the shortest decimals that read back as the same `f32`; a node's rotation
//!   left out where it is none.
//!
//! Translations, positions, normals and texture coordinates stay 32-bit floats: core glTF
//! allows nothing else for them, and the extension that does (`KHR_mesh_quantization`) would
//! have to be required, which shuts out readers without it (the `gltf` crate 1.4 among them).
//!
//! What a viewer sees: at every sample time, every node within the tolerances of the pose it
//! had in the document, whether the viewer interpolates rotations by slerp (glTF's `LINEAR`, as
//! three.js and game engines do) or blends the quaternions' components and normalizes (as
//! Blender's animation curves do); in between, linear interpolation between the keys. When the
//! sample times are evenly spaced, their interval is written as the animation's
//! `extras.sampleInterval` (s), for a reader that steps through the frames of the bake.
//!
//! The output is checked with the Khronos glTF-Validator in CI (`.ci/gltf-validate`).

use std::collections::HashMap;

use glam::{DQuat, DVec3, DVec4};
use serde_json::{Map, Value, json};

/// How far, m, a node's position as read back (linear interpolation between the written keys)
/// may be from the document's, at every sample time: 0.1 mm. A sample within this of the
/// interpolation between the keys either side is not written.
pub const TRANSLATION_TOLERANCE: f32 = 1.0e-4;

/// How far, in radians, a node's rotation as read back may be from the document's, at every
/// sample time, as the angle of the rotation between the two: 0.05°. It holds for slerp and for
/// a normalized component blend between the written keys, and includes their rounding to 16 bits.
pub const ROTATION_TOLERANCE: f32 = 0.05 * std::f32::consts::PI / 180.0;

/// How [`Document::to_glb_with`] writes a document.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// Write every sample of every track as a key, also those that interpolation between their
    /// neighbours reproduces within the tolerances. Default false: those are left out. Either way
    /// the rotations are rounded to 16 bits.
    pub keep_every_key: bool,
}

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

/// `KHR_materials_volume`: the material is the surface of a solid of this thickness and colour
/// (glass), which light passing through it ([`Material::transmission`]) is tinted by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume {
    /// Thickness of the solid under the surface, m (`thicknessFactor`; the glTF unit is the
    /// mesh's, metres here). At least 0.
    pub thickness: f32,
    /// Distance, m, over which light inside the solid is tinted to [`Self::attenuation_color`]
    /// (`attenuationDistance`: white light comes out in that colour after that distance).
    /// Positive.
    pub attenuation_distance: f32,
    /// Linear RGB colour that white light has after [`Self::attenuation_distance`] inside, each
    /// 0 to 1 (`attenuationColor`).
    pub attenuation_color: [f32; 3],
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
    /// `KHR_materials_transmission` factor (glass), 0 to 1, if any.
    pub transmission: Option<f32>,
    /// `KHR_materials_ior`: index of refraction, 1 or more, if any (glTF's default is 1.5).
    pub ior: Option<f32>,
    /// `KHR_materials_volume`, if any: only with a [`Self::transmission`], and on a closed mesh
    /// of a material that is not [`Self::double_sided`].
    pub volume: Option<Volume>,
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

/// The sampled motion of one node. The writer keeps the samples that interpolation needs as
/// keys (see the [module docs](self)).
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

/// When a node is drawn: from each key time on (until the next), shown or hidden. Written as a
/// scale channel with `STEP` interpolation in the document's first animation (scale 1 shown,
/// 0 hidden; the node's own scale stays glTF's default 1), which every glTF animation player
/// plays. Before its first key, a node is as at its first key. A node without one is always
/// shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Visibility {
    /// Index into [`Document::nodes`].
    pub node: usize,
    /// Key times in seconds (0 or more, strictly increasing), and whether the node is shown
    /// from each on. At least one.
    pub keys: Vec<(f32, bool)>,
}

impl Visibility {
    /// Whether the node is shown at time `t` (s): as at the last key at or before `t`, or at
    /// the first key before it.
    pub fn shown_at(&self, t: f32) -> bool {
        let k = self.keys.partition_point(|&(s, _)| s <= t);
        self.keys
            .get(k.saturating_sub(1))
            .is_none_or(|&(_, shown)| shown)
    }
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
    /// The nodes that are shown only some of the time, at most one entry per node: written
    /// into the first animation, which a document with any must have.
    pub visibility: Vec<Visibility>,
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
const SHORT: u32 = 5122;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const FLOAT: u32 = 5126;

/// `tan(ROTATION_TOLERANCE / 4)` (its series to the fifth power: exact in `f64` at this size):
/// two unit quaternions `a` and `b` with `a · b ≥ 0` are at most [`ROTATION_TOLERANCE`] apart
/// when `|a − b| ≤ tan(tolerance / 4) · |a + b|`.
const TAN_QUARTER_ROTATION_TOLERANCE: f64 = {
    let x = ROTATION_TOLERANCE as f64 / 4.0;
    x + x * x * x / 3.0 + 2.0 * x * x * x * x * x / 15.0
};

/// The buffer views that many accessors share, written after the meshes' own vertex views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shared {
    Indices16,
    Indices32,
    Times,
    Translations,
    Rotations,
    Scales,
}

impl Shared {
    const ALL: [Self; 6] = [
        Self::Indices16,
        Self::Indices32,
        Self::Times,
        Self::Translations,
        Self::Rotations,
        Self::Scales,
    ];
}

/// Where an accessor's data lies: the interleaved vertices of a mesh, or a shared view.
#[derive(Clone, Copy, Debug)]
enum View {
    Vertices(usize),
    Shared(Shared),
}

struct Accessor {
    view: View,
    offset: usize,
    component: u32,
    normalized: bool,
    count: usize,
    kind: &'static str,
    min_max: Option<(Vec<f32>, Vec<f32>)>,
}

#[derive(Default)]
struct Writer {
    /// Each mesh's interleaved vertices, and their stride.
    vertices: Vec<(Vec<u8>, usize)>,
    /// The shared views' bytes, by [`Shared`].
    shared: [Vec<u8>; 6],
    accessors: Vec<Accessor>,
    /// Animation input accessors by their key times (`f32` bits), so that equal ones are shared.
    inputs: HashMap<Vec<u32>, usize>,
    /// Scale output accessors by their values (shown or not), so that equal ones are shared.
    scales: HashMap<Vec<bool>, usize>,
}

impl Writer {
    /// Appends `bytes` to the shared view `s` at an offset that is a multiple of 4; returns the
    /// offset.
    fn append(&mut self, s: Shared, bytes: &[u8]) -> usize {
        let b = &mut self.shared[s as usize];
        while !b.len().is_multiple_of(4) {
            b.push(0);
        }
        let at = b.len();
        b.extend_from_slice(bytes);
        at
    }

    fn accessor(&mut self, a: Accessor) -> usize {
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// A float accessor of `data` in the shared view `s`.
    fn floats<const N: usize>(
        &mut self,
        s: Shared,
        data: &[[f32; N]],
        kind: &'static str,
        with_min_max: bool,
    ) -> usize {
        let bytes: Vec<u8> = data
            .iter()
            .flatten()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let offset = self.append(s, &bytes);
        self.accessor(Accessor {
            view: View::Shared(s),
            offset,
            component: FLOAT,
            normalized: false,
            count: data.len(),
            kind,
            min_max: with_min_max.then(|| min_max(data)),
        })
    }

    /// The input accessor of the samples `keys` of `times` (the animation's): the first
    /// samples of the animation's times, written once (`every`: their offset), for every sample
    /// from the first; else times of their own, shared with the channels of the same times.
    fn input(&mut self, times: &[f32], keys: &[usize], every: &mut Option<usize>) -> usize {
        let key_times: Vec<[f32; 1]> = keys.iter().map(|&k| [times[k]]).collect();
        let first = keys.iter().enumerate().all(|(i, &k)| i == k);
        let bits: Vec<u32> = key_times.iter().map(|t| t[0].to_bits()).collect();
        if let Some(&a) = self.inputs.get(&bits) {
            return a;
        }
        let a = if first {
            let offset = *every.get_or_insert_with(|| {
                let all: Vec<u8> = times.iter().flat_map(|t| t.to_le_bytes()).collect();
                self.append(Shared::Times, &all)
            });
            self.accessor(Accessor {
                view: View::Shared(Shared::Times),
                offset,
                component: FLOAT,
                normalized: false,
                count: keys.len(),
                kind: "SCALAR",
                min_max: Some(min_max(&key_times)),
            })
        } else {
            self.floats(Shared::Times, &key_times, "SCALAR", true)
        };
        self.inputs.insert(bits, a);
        a
    }

    /// The input and output accessors of a [`Visibility`]: its key times (shared with every
    /// channel of the same times) and its scales, 1 shown and 0 hidden (shared with every node
    /// shown and hidden alike).
    fn visibility(&mut self, v: &Visibility) -> (usize, usize) {
        let key_times: Vec<[f32; 1]> = v.keys.iter().map(|&(t, _)| [t]).collect();
        let bits: Vec<u32> = key_times.iter().map(|t| t[0].to_bits()).collect();
        let input = match self.inputs.get(&bits) {
            Some(&a) => a,
            None => {
                let a = self.floats(Shared::Times, &key_times, "SCALAR", true);
                self.inputs.insert(bits, a);
                a
            }
        };
        let shown: Vec<bool> = v.keys.iter().map(|&(_, shown)| shown).collect();
        let output = match self.scales.get(&shown) {
            Some(&a) => a,
            None => {
                let scales: Vec<[f32; 3]> =
                    shown.iter().map(|&s| [f32::from(u8::from(s)); 3]).collect();
                let a = self.floats(Shared::Scales, &scales, "VEC3", false);
                self.scales.insert(shown, a);
                a
            }
        };
        (input, output)
    }

    /// The binary buffer, its views and the accessors as JSON: first each mesh's vertices (a
    /// view of its own, interleaved), then the shared views that hold anything.
    fn finish(self) -> (Vec<u8>, Vec<Value>, Vec<Value>) {
        let mut bin = Vec::new();
        let mut views = Vec::new();
        let mut view = |bytes: &[u8], target: Option<u32>, stride: Option<usize>| {
            while !bin.len().is_multiple_of(4) {
                bin.push(0);
            }
            let mut v = Map::new();
            v.insert("buffer".into(), json!(0));
            v.insert("byteOffset".into(), json!(bin.len()));
            v.insert("byteLength".into(), json!(bytes.len()));
            if let Some(t) = target {
                v.insert("target".into(), json!(t));
            }
            if let Some(s) = stride {
                v.insert("byteStride".into(), json!(s));
            }
            bin.extend_from_slice(bytes);
            views.push(Value::Object(v));
            views.len() - 1
        };
        let vertex_views: Vec<usize> = self
            .vertices
            .iter()
            .map(|(b, stride)| view(b, Some(ARRAY_BUFFER), Some(*stride)))
            .collect();
        let shared_views: Vec<Option<usize>> = Shared::ALL
            .iter()
            .map(|&s| {
                let bytes = &self.shared[s as usize];
                let target = matches!(s, Shared::Indices16 | Shared::Indices32)
                    .then_some(ELEMENT_ARRAY_BUFFER);
                (!bytes.is_empty()).then(|| view(bytes, target, None))
            })
            .collect();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let accessors = self
            .accessors
            .iter()
            .map(|a| {
                let v = match a.view {
                    View::Vertices(m) => vertex_views[m],
                    View::Shared(s) => shared_views[s as usize].expect("a used view holds bytes"),
                };
                let mut o = Map::new();
                o.insert("bufferView".into(), json!(v));
                if a.offset != 0 {
                    o.insert("byteOffset".into(), json!(a.offset));
                }
                o.insert("componentType".into(), json!(a.component));
                if a.normalized {
                    o.insert("normalized".into(), json!(true));
                }
                o.insert("count".into(), json!(a.count));
                o.insert("type".into(), json!(a.kind));
                if let Some((min, max)) = &a.min_max {
                    let nums = |v: &[f32]| Value::Array(v.iter().map(|&x| num(x)).collect());
                    o.insert("min".into(), nums(min));
                    o.insert("max".into(), nums(max));
                }
                Value::Object(o)
            })
            .collect();
        (bin, views, accessors)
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

/// `x` as the shortest decimal that reads back as the same `f32`.
fn num(x: f32) -> Value {
    let shortest: f64 = x.to_string().parse().expect("a float's decimal parses");
    json!(shortest)
}

/// The vertices of `m` with the repeated ones written once (in order of first use), and each
/// primitive's indices into them.
fn weld(m: &Mesh) -> (Vec<Vertex>, Vec<Vec<u32>>) {
    let mut index: HashMap<[u32; 8], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let primitives = m
        .primitives
        .iter()
        .map(|p| {
            p.indices
                .iter()
                .map(|&k| {
                    let v = m.vertices[k as usize];
                    let mut key = [0; 8];
                    for (b, x) in key
                        .iter_mut()
                        .zip(v.position.iter().chain(&v.normal).chain(&v.uv))
                    {
                        *b = x.to_bits();
                    }
                    *index.entry(key).or_insert_with(|| {
                        vertices.push(v);
                        vertices.len() as u32 - 1
                    })
                })
                .collect()
        })
        .collect();
    (vertices, primitives)
}

/// The largest angle, radians, between a vertex's normal and its triangle's own for a mesh to
/// be written without normals: 0.1°. glTF readers give a mesh without normals its triangles'
/// own ("flat") normals, which then differ from the document's by at most this.
const FLAT_NORMAL_TOLERANCE: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// Whether every vertex of every triangle (`primitives` index `vertices`) has the triangle's own
/// normal, to [`FLAT_NORMAL_TOLERANCE`]. Triangles without area have no normal of their own.
fn flat(vertices: &[Vertex], primitives: &[Vec<u32>]) -> bool {
    // cos(FLAT_NORMAL_TOLERANCE), its series to the fourth power: exact in f64 at this size.
    const COS: f64 = {
        let x = FLAT_NORMAL_TOLERANCE;
        1.0 - x * x / 2.0 + x * x * x * x / 24.0
    };
    let at = |k: u32| &vertices[k as usize];
    primitives.iter().flat_map(|p| p.chunks_exact(3)).all(|t| {
        let p = |k: u32| DVec3::from_array(at(k).position.map(f64::from));
        let face = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        face == DVec3::ZERO
            || t.iter().all(|&k| {
                let n = DVec3::from_array(at(k).normal.map(f64::from));
                n.dot(face) >= COS * n.length() * face.length()
            })
    })
}

/// The samples kept as keys, out of `n`: the first and the last, and each sample that some
/// sample before the next key does not fit without. `fits(a, b, k)`: sample `k`, strictly
/// between samples `a` and `b`, is reproduced by interpolating between them. Greedy: from each
/// key, the next is the last sample up to which every sample in between fits.
fn keys(n: usize, fits: impl Fn(usize, usize, usize) -> bool) -> Vec<usize> {
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keys = vec![0];
    let mut anchor = 0;
    for end in 2..n {
        if !(anchor + 1..end).all(|k| fits(anchor, end, k)) {
            anchor = end - 1;
            keys.push(anchor);
        }
    }
    keys.push(n - 1);
    keys
}

/// `c` of a normalized `SHORT` as glTF reads it.
fn dequantize(c: i16) -> f64 {
    (f64::from(c) / 32767.0).max(-1.0)
}

/// The unit quaternion `q` as normalized `SHORT`s: each component rounded down or up, whichever
/// way of the 16 leaves the quaternion nearest unit length (readers that do not normalize
/// rotations scale the node by the square of that length), the first such way in their order.
/// Each component is less than one step (1/32767) from `q`'s.
fn quantize(q: DVec4) -> [i16; 4] {
    let scaled = q * 32767.0;
    let low = scaled.floor();
    let mut best = ([0; 4], f64::INFINITY);
    for way in 0..16 {
        let c: [f64; 4] =
            std::array::from_fn(|i| low[i] + f64::from(u8::from(way & (1 << i) != 0)));
        let len = DVec4::from_array(c.map(|x| (x / 32767.0).max(-1.0))).length_squared();
        if (len - 1.0).abs() < best.1 && c.iter().all(|x| x.abs() <= 32767.0) {
            best = (c.map(|x| x as i16), (len - 1.0).abs());
        }
    }
    best.0
}

/// Whether rotation `q` (any length) is within [`ROTATION_TOLERANCE`] of the unit `exact`.
fn rotation_within(q: DVec4, exact: DVec4) -> bool {
    let q = q.normalize();
    let q = if q.dot(exact) < 0.0 { -q } else { q };
    (q - exact).length() <= TAN_QUARTER_ROTATION_TOLERANCE * (q + exact).length()
}

/// Whether the rotation keys `a` and `b` (as stored, near unit length) interpolated at `s`
/// come within [`ROTATION_TOLERANCE`] of `exact` both by slerp and by a component blend. Keys
/// on opposite sides (more than half a turn apart) never do: readers differ on the way round.
fn rotation_fits(a: DVec4, b: DVec4, s: f64, exact: DVec4) -> bool {
    if a.dot(b) < 0.0 {
        return false;
    }
    let slerp = DQuat::from_vec4(a.normalize()).slerp(DQuat::from_vec4(b.normalize()), s);
    rotation_within(slerp.into(), exact) && rotation_within(a.lerp(b, s), exact)
}

/// A track as written: the samples kept as keys of each channel, and every rotation as stored.
struct TrackKeys {
    translation: Vec<usize>,
    rotation: Vec<usize>,
    rotations: Vec<[i16; 4]>,
}

impl TrackKeys {
    fn of(t: &Track, times: &[f32], options: WriteOptions) -> Self {
        let n = t.translations.len();
        // Unit quaternions, each on the side of the one before it.
        let mut exact: Vec<DVec4> = Vec::with_capacity(n);
        for r in &t.rotations {
            let mut q = DVec4::from_array(r.map(f64::from)).normalize();
            if exact.last().is_some_and(|p| p.dot(q) < 0.0) {
                q = -q;
            }
            exact.push(q);
        }
        let rotations: Vec<[i16; 4]> = exact.iter().map(|&q| quantize(q)).collect();
        if options.keep_every_key {
            return Self {
                translation: (0..n).collect(),
                rotation: (0..n).collect(),
                rotations,
            };
        }
        let at = |a: usize, b: usize, k: usize| {
            let t = |i: usize| f64::from(times[i]);
            (t(k) - t(a)) / (t(b) - t(a))
        };
        let p: Vec<DVec3> = t
            .translations
            .iter()
            .map(|x| DVec3::from_array(x.map(f64::from)))
            .collect();
        let tolerance = f64::from(TRANSLATION_TOLERANCE);
        let translation_fits =
            |a: usize, b: usize, k: usize| p[a].lerp(p[b], at(a, b, k)).distance(p[k]) <= tolerance;
        let stored: Vec<DVec4> = rotations
            .iter()
            .map(|c| DVec4::from_array(c.map(dequantize)))
            .collect();
        let rotation_fits = |a: usize, b: usize, k: usize| {
            rotation_fits(stored[a], stored[b], at(a, b, k), exact[k])
        };
        let translation = keys(n, translation_fits);
        let rotation = keys(n, rotation_fits);
        let both = keys(n, |a, b, k| {
            translation_fits(a, b, k) && rotation_fits(a, b, k)
        });
        // The fewest bytes: each channel its own keys or every sample, or the keys of both.
        let (translation, t_bytes) = cheaper(translation, n, TRANSLATION_VALUE_BYTES);
        let (rotation, r_bytes) = cheaper(rotation, n, ROTATION_VALUE_BYTES);
        let shared = if translation == rotation && translation.len() < n {
            TIME_BYTES * translation.len() + ACCESSOR_JSON_BYTES
        } else {
            0
        };
        let (both, both_bytes) = cheaper(both, n, TRANSLATION_VALUE_BYTES + ROTATION_VALUE_BYTES);
        if both_bytes < t_bytes + r_bytes - shared {
            return Self {
                translation: both.clone(),
                rotation: both,
                rotations,
            };
        }
        Self {
            translation,
            rotation,
            rotations,
        }
    }
}

/// Bytes a time takes.
const TIME_BYTES: usize = 4;

/// Bytes a translation takes.
const TRANSLATION_VALUE_BYTES: usize = 12;

/// Bytes a rotation takes.
const ROTATION_VALUE_BYTES: usize = 8;

/// About what an accessor's JSON takes, to weigh one more against more keys.
const ACCESSOR_JSON_BYTES: usize = 120;

/// The cheaper way to write a channel of `n` samples of `value_bytes` each, and its bytes:
/// `keys` with times of their own, or every sample, whose times are the first of the
/// animation's, which every channel of every sample shares.
fn cheaper(keys: Vec<usize>, n: usize, value_bytes: usize) -> (Vec<usize>, usize) {
    let own = (TIME_BYTES + value_bytes) * keys.len() + ACCESSOR_JSON_BYTES;
    let every = value_bytes * n;
    if keys.len() < n && own < every {
        (keys, own)
    } else {
        ((0..n).collect(), every)
    }
}

/// The interval of evenly spaced sample times (every gap within 0.1 % of their mean), s.
fn sample_interval(times: &[f32]) -> Option<f32> {
    let n = times.len().checked_sub(1).filter(|&n| n > 0)?;
    let dt = (f64::from(times[n]) - f64::from(times[0])) / n as f64;
    times
        .windows(2)
        .all(|w| (f64::from(w[1]) - f64::from(w[0]) - dt).abs() <= 1e-3 * dt)
        .then_some(dt as f32)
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
        for m in &self.materials {
            material_problem(m).map_or(Ok(()), |p| err(format!("material {}: {p}", m.name)))?;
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
                let finite = t.translations.iter().flatten().all(|x| x.is_finite())
                    && t.rotations
                        .iter()
                        .all(|q| q.iter().all(|x| x.is_finite()) && q.iter().any(|&x| x != 0.0));
                if !finite {
                    return err(format!(
                        "animation {} track for node {} has a non-finite translation or a non-finite or zero rotation",
                        a.name, t.node
                    ));
                }
            }
        }
        let mut seen = vec![false; self.nodes.len()];
        for v in &self.visibility {
            if v.node >= self.nodes.len() {
                return err(format!("visibility of unknown node {}", v.node));
            }
            let name = &self.nodes[v.node].name;
            if std::mem::replace(&mut seen[v.node], true) {
                return err(format!(
                    "node {} ({name}) has more than one visibility",
                    v.node
                ));
            }
            if self.animations.is_empty() {
                return err(format!(
                    "the visibility of node {} ({name}) needs an animation to go into",
                    v.node
                ));
            }
            let times_ok = v.keys.first().is_some_and(|k| k.0 >= 0.0)
                && v.keys.iter().all(|k| k.0.is_finite())
                && v.keys.windows(2).all(|w| w[1].0 > w[0].0);
            if !times_ok {
                return err(format!(
                    "the visibility of node {} ({name}) needs key times of 0 s or more, strictly increasing",
                    v.node
                ));
            }
        }
        Ok(())
    }

    /// Serialises the document as a binary glTF file, with the default [`WriteOptions`]: keys
    /// only where the motion needs them.
    ///
    /// # Errors
    /// The [`GlbError`] of [`Document::validate`].
    pub fn to_glb(&self) -> Result<Vec<u8>, GlbError> {
        self.to_glb_with(WriteOptions::default())
    }

    /// Serialises the document as a binary glTF file, as `options` say.
    ///
    /// # Errors
    /// The [`GlbError`] of [`Document::validate`].
    pub fn to_glb_with(&self, options: WriteOptions) -> Result<Vec<u8>, GlbError> {
        self.validate()?;
        let mut w = Writer::default();

        let mut meshes = Vec::with_capacity(self.meshes.len());
        for (mi, m) in self.meshes.iter().enumerate() {
            let (vertices, indices) = weld(m);
            // Interleaved vertex buffer: position, normal (unless flat), uv.
            let flat = flat(&vertices, &indices);
            let stride = if flat { 20 } else { 32 };
            let mut bytes = Vec::with_capacity(vertices.len() * stride);
            for v in &vertices {
                let normal = if flat { &[][..] } else { &v.normal[..] };
                for x in v.position.iter().chain(normal).chain(&v.uv) {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
            w.vertices.push((bytes, stride));
            let positions: Vec<[f32; 3]> = vertices.iter().map(|v| v.position).collect();
            let mut attribute = |offset, kind, min_max| {
                w.accessor(Accessor {
                    view: View::Vertices(mi),
                    offset,
                    component: FLOAT,
                    normalized: false,
                    count: vertices.len(),
                    kind,
                    min_max,
                })
            };
            let mut attributes = Map::new();
            let pos = attribute(0, "VEC3", Some(min_max(&positions)));
            attributes.insert("POSITION".into(), json!(pos));
            if !flat {
                attributes.insert("NORMAL".into(), json!(attribute(12, "VEC3", None)));
            }
            let uv = attribute(stride - 8, "VEC2", None);
            attributes.insert("TEXCOORD_0".into(), json!(uv));
            // 16-bit indices below 65,536 vertices (65,535 itself is never an index: glTF keeps
            // the largest value of the type for primitive restart).
            let short = vertices.len() < 1 << 16;
            let mut prims = Vec::new();
            for (p, idx) in m.primitives.iter().zip(&indices) {
                let (s, component, bytes): (_, _, Vec<u8>) = if short {
                    let b = idx.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect();
                    (Shared::Indices16, UNSIGNED_SHORT, b)
                } else {
                    let b = idx.iter().flat_map(|i| i.to_le_bytes()).collect();
                    (Shared::Indices32, UNSIGNED_INT, b)
                };
                let offset = w.append(s, &bytes);
                let idx = w.accessor(Accessor {
                    view: View::Shared(s),
                    offset,
                    component,
                    normalized: false,
                    count: idx.len(),
                    kind: "SCALAR",
                    min_max: None,
                });
                prims.push(json!({
                    "attributes": attributes,
                    "indices": idx,
                    "material": p.material,
                    "mode": 4,
                }));
            }
            meshes.push(json!({"name": m.name, "primitives": prims}));
        }

        let mut animations = Vec::new();
        for (ai, a) in self.animations.iter().enumerate() {
            // Where the animation's times are, once a channel has every sample from the first.
            let mut every = None;
            let mut samplers = Vec::new();
            let mut channels = Vec::new();
            for t in &a.tracks {
                let keys = TrackKeys::of(t, &a.times, options);
                let input = w.input(&a.times, &keys.translation, &mut every);
                let values: Vec<[f32; 3]> = keys
                    .translation
                    .iter()
                    .map(|&k| t.translations[k])
                    .collect();
                let output = w.floats(Shared::Translations, &values, "VEC3", false);
                let translation = (input, output);
                let input = w.input(&a.times, &keys.rotation, &mut every);
                let bytes: Vec<u8> = keys
                    .rotation
                    .iter()
                    .flat_map(|&k| keys.rotations[k])
                    .flat_map(i16::to_le_bytes)
                    .collect();
                let offset = w.append(Shared::Rotations, &bytes);
                let output = w.accessor(Accessor {
                    view: View::Shared(Shared::Rotations),
                    offset,
                    component: SHORT,
                    normalized: true,
                    count: keys.rotation.len(),
                    kind: "VEC4",
                    min_max: None,
                });
                for (path, (input, output)) in
                    [("translation", translation), ("rotation", (input, output))]
                {
                    channels.push(json!({"sampler": samplers.len(), "target": {"node": t.node, "path": path}}));
                    samplers
                        .push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
                }
            }
            let visibility = if ai == 0 { &self.visibility[..] } else { &[] };
            for v in visibility {
                let (input, output) = w.visibility(v);
                channels.push(
                    json!({"sampler": samplers.len(), "target": {"node": v.node, "path": "scale"}}),
                );
                samplers.push(json!({"input": input, "output": output, "interpolation": "STEP"}));
            }
            let mut o = Map::new();
            o.insert("name".into(), json!(a.name));
            o.insert("samplers".into(), Value::Array(samplers));
            o.insert("channels".into(), Value::Array(channels));
            if let Some(dt) = sample_interval(&a.times) {
                o.insert("extras".into(), json!({"sampleInterval": num(dt)}));
            }
            animations.push(Value::Object(o));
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
                o.insert("translation".into(), json!(n.translation.map(num)));
                if n.rotation != [0.0, 0.0, 0.0, 1.0] {
                    o.insert("rotation".into(), json!(n.rotation.map(num)));
                }
                Value::Object(o)
            })
            .collect();

        let (bin, views, accessors) = w.finish();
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
        // The material extensions used, in name order; none is required (a viewer without one
        // draws the material without it).
        let used: Vec<&str> = [
            (
                "KHR_materials_ior",
                self.materials.iter().any(|m| m.ior.is_some()),
            ),
            (
                "KHR_materials_transmission",
                self.materials.iter().any(|m| m.transmission.is_some()),
            ),
            (
                "KHR_materials_volume",
                self.materials.iter().any(|m| m.volume.is_some()),
            ),
        ]
        .into_iter()
        .filter_map(|(name, used)| used.then_some(name))
        .collect();
        if !used.is_empty() {
            root.insert("extensionsUsed".into(), json!(used));
        }
        if !animations.is_empty() {
            root.insert("animations".into(), Value::Array(animations));
        }
        if !bin.is_empty() {
            root.insert("buffers".into(), json!([{"byteLength": bin.len()}]));
            root.insert("bufferViews".into(), Value::Array(views));
            root.insert("accessors".into(), Value::Array(accessors));
        }
        let mut text =
            serde_json::to_vec(&Value::Object(root)).map_err(|e| GlbError(e.to_string()))?;
        while text.len() % 4 != 0 {
            text.push(b' ');
        }
        let has_bin = !bin.is_empty();
        let total = 12 + 8 + text.len() + if has_bin { 8 + bin.len() } else { 0 };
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
            out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
            out.extend_from_slice(b"BIN\0");
            out.extend_from_slice(&bin);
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
            "baseColorFactor": m.base_color.map(num),
            "metallicFactor": num(m.metallic),
            "roughnessFactor": num(m.roughness),
        }),
    );
    if m.alpha_mode == AlphaMode::Blend {
        o.insert("alphaMode".into(), json!("BLEND"));
    }
    if m.double_sided {
        o.insert("doubleSided".into(), json!(true));
    }
    let mut extensions = Map::new();
    if let Some(ior) = m.ior {
        extensions.insert("KHR_materials_ior".into(), json!({"ior": num(ior)}));
    }
    if let Some(t) = m.transmission {
        extensions.insert(
            "KHR_materials_transmission".into(),
            json!({"transmissionFactor": num(t)}),
        );
    }
    if let Some(v) = m.volume {
        extensions.insert(
            "KHR_materials_volume".into(),
            json!({
                "thicknessFactor": num(v.thickness),
                "attenuationDistance": num(v.attenuation_distance),
                "attenuationColor": v.attenuation_color.map(num),
            }),
        );
    }
    if !extensions.is_empty() {
        o.insert("extensions".into(), Value::Object(extensions));
    }
    Value::Object(o)
}

/// What makes material `m` unwritable, if anything: a value out of its range (or not finite).
fn material_problem(m: &Material) -> Option<String> {
    let unit = |x: f32| (0.0..=1.0).contains(&x);
    if !(m.base_color.iter().all(|&c| unit(c)) && unit(m.metallic) && unit(m.roughness)) {
        return Some("base colour, metallic and roughness must each be in [0, 1]".into());
    }
    if m.transmission.is_some_and(|t| !unit(t)) {
        return Some("the transmission must be in [0, 1]".into());
    }
    if m.ior.is_some_and(|n| !(n.is_finite() && n >= 1.0)) {
        return Some(format!(
            "the index of refraction is {:?}, must be a number of 1 or more",
            m.ior
        ));
    }
    if let Some(v) = m.volume {
        if m.transmission.is_none() || m.double_sided {
            return Some(
                "a volume needs a transmission and a material that is not double-sided".into(),
            );
        }
        let ok = v.thickness.is_finite()
            && v.thickness >= 0.0
            && v.attenuation_distance.is_finite()
            && v.attenuation_distance > 0.0
            && v.attenuation_color.iter().all(|&c| unit(c));
        if !ok {
            return Some(format!(
                "volume {v:?}: the thickness must be 0 m or more, the attenuation distance a positive number of metres and the colour in [0, 1]"
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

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

    fn node(name: &str) -> Node {
        Node {
            name: name.into(),
            mesh: Some(0),
            translation: [0.0; 3],
            rotation: [0.0, 0.0, 0.0, 1.0],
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
                ior: None,
                volume: None,
                double_sided: true,
            }],
            nodes: vec![
                node("a"),
                Node {
                    translation: [2.0, 0.0, 0.0],
                    ..node("b")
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
            visibility: vec![],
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
        // Node and material numbers as the shortest decimals that read back as the same f32.
        let json = String::from_utf8_lossy(&bytes[20..]);
        assert!(json.contains("\"roughnessFactor\":0.05"), "{json}");
    }

    /// A track that stops early (a body at rest) reads back with its own, shorter input: the
    /// first sample times, with their own min and max.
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
        // The translation bends at 0.5 s: every sample a key. The rotation never changes, but
        // one more key of it takes fewer bytes than times of its own: the same times.
        assert_eq!(counts[0], (1, vec![0.0, 0.5, 1.0]));
        assert_eq!(counts[1], (1, vec![0.0, 0.5, 1.0]));
        let inputs: Vec<usize> = anim.samplers().map(|s| s.input().index()).collect();
        assert_eq!(inputs[0], inputs[1]);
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
        let motion = motion_document();
        assert_eq!(motion.to_glb().unwrap(), motion.to_glb().unwrap());
        // And the bytes every earlier version wrote: a digest committed from a run, so a change
        // in the writer's layout shows up here (update it when that is intended).
        let digest = test_support::fnv1a(&bytes);
        println!("test document: FNV-1a digest {digest:#018x}");
        assert_eq!(digest, DOC_DIGEST);
        let digest = test_support::fnv1a(&motion.to_glb().unwrap());
        println!("motion document: FNV-1a digest {digest:#018x}");
        assert_eq!(digest, MOTION_DIGEST);
    }

    const DOC_DIGEST: u64 = 0x52af_f6ea_ab87_88e6;
    const MOTION_DIGEST: u64 = 0x8381_f3b0_3d22_334a;

    /// Two nodes hidden and shown at 0.4 s the other way round, one hidden from the start: a
    /// `STEP` scale channel each, their key times and values shared where equal; a node's own
    /// scale is left the default.
    #[test]
    fn visibility_is_written_as_step_scale_channels() {
        use gltf::animation::util::ReadOutputs;
        let mut d = doc();
        d.nodes.push(node("c"));
        let v = |node, keys: &[(f32, bool)]| Visibility {
            node,
            keys: keys.to_vec(),
        };
        d.visibility = vec![
            v(0, &[(0.0, true), (0.4, false)]),
            v(1, &[(0.0, false), (0.4, true)]),
            v(2, &[(0.0, false)]),
        ];
        assert!(!d.visibility[0].shown_at(0.5) && d.visibility[0].shown_at(0.39));
        assert!(d.visibility[1].shown_at(0.4) && !d.visibility[1].shown_at(-1.0));
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let anim = g.animations().next().unwrap();
        let scales: Vec<_> = anim
            .channels()
            .filter(|c| c.target().property() == gltf::animation::Property::Scale)
            .map(|c| {
                assert_eq!(
                    c.sampler().interpolation(),
                    gltf::animation::Interpolation::Step
                );
                let r = c.reader(|_| Some(blob));
                let times: Vec<f32> = r.read_inputs().unwrap().collect();
                let Some(ReadOutputs::Scales(s)) = r.read_outputs() else {
                    panic!("scales");
                };
                let s: Vec<f32> = s.map(|x| x[0]).collect();
                (c.target().node().index(), times, s)
            })
            .collect();
        assert_eq!(
            scales,
            [
                (0, vec![0.0, 0.4], vec![1.0, 0.0]),
                (1, vec![0.0, 0.4], vec![0.0, 1.0]),
                (2, vec![0.0], vec![0.0]),
            ]
        );
        let samplers: Vec<_> = anim.samplers().collect();
        let n = samplers.len();
        assert_eq!(
            samplers[n - 3].input().index(),
            samplers[n - 2].input().index()
        );
        assert_ne!(
            samplers[n - 3].output().index(),
            samplers[n - 2].output().index()
        );
        // Shared: the two nodes' key times; each of the three its own values.
        assert_ne!(
            samplers[n - 1].output().index(),
            samplers[n - 2].output().index()
        );
        assert!(g.nodes().all(|n| n.transform().decomposed().2 == [1.0; 3]));
        // Refused: keys out of order or negative, two for a node, an unknown node, none at
        // all, or no animation to go into.
        for keys in [
            vec![(0.4, true), (0.0, false)],
            vec![(-0.1, true)],
            vec![(0.0, true), (f32::NAN, false)],
            vec![],
        ] {
            let mut bad = d.clone();
            bad.visibility[0].keys = keys.clone();
            assert!(bad.to_glb().is_err(), "{keys:?}");
        }
        let mut bad = d.clone();
        bad.visibility[1].node = 0;
        assert!(bad.to_glb().is_err());
        bad.visibility[1].node = 9;
        assert!(bad.to_glb().is_err());
        let mut bad = d.clone();
        bad.animations.clear();
        assert!(bad.to_glb().is_err());
    }

    #[test]
    fn material_extensions_are_written_and_bad_values_refused() {
        let mut d = doc();
        d.materials[0].ior = Some(1.52);
        d.materials[0].double_sided = false;
        d.materials[0].volume = Some(Volume {
            thickness: 0.006,
            attenuation_distance: 0.5,
            attenuation_color: [0.8, 0.93, 0.85],
        });
        let bytes = d.to_glb().unwrap();
        let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        let json: serde_json::Value = serde_json::from_slice(&bytes[20..20 + len]).unwrap();
        let ext = &json["materials"][0]["extensions"];
        assert_eq!(ext["KHR_materials_ior"]["ior"], 1.52);
        assert_eq!(ext["KHR_materials_volume"]["thicknessFactor"], 0.006);
        assert_eq!(ext["KHR_materials_volume"]["attenuationDistance"], 0.5);
        assert_eq!(
            ext["KHR_materials_volume"]["attenuationColor"],
            serde_json::json!([0.8, 0.93, 0.85])
        );
        assert_eq!(
            json["extensionsUsed"],
            serde_json::json!([
                "KHR_materials_ior",
                "KHR_materials_transmission",
                "KHR_materials_volume"
            ])
        );
        let bad = |f: &dyn Fn(&mut Material)| {
            let mut b = d.clone();
            f(&mut b.materials[0]);
            b.to_glb().is_err()
        };
        assert!(bad(&|m| m.ior = Some(f32::NAN)));
        assert!(bad(&|m| m.ior = Some(0.5)));
        assert!(bad(&|m| m.transmission = Some(1.5)));
        assert!(bad(&|m| m.base_color[0] = f32::INFINITY));
        assert!(bad(&|m| m.transmission = None));
        assert!(bad(&|m| m.double_sided = true));
        assert!(bad(
            &|m| m.volume.as_mut().unwrap().attenuation_distance = 0.0
        ));
        assert!(bad(&|m| m.volume.as_mut().unwrap().thickness = -1.0));
        assert!(!bad(&|m| m.roughness = 1.0));
    }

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
        let mut d = doc();
        d.animations[0].tracks[0].rotations[1] = [0.0; 4];
        assert!(d.to_glb().is_err());
        let mut d = doc();
        d.animations[0].tracks[0].translations[1][0] = f32::NAN;
        assert!(d.to_glb().is_err());
    }

    // The motion test: known tracks, written, read back by the `gltf` crate and interpolated
    // here (independently of the writer) at every sample time.

    const FPS: f32 = 60.0;
    const FRAMES: usize = 180;
    const G: f64 = 9.81;

    /// A unit quaternion `[x, y, z, w]` turning `angle` about `axis`.
    fn about(axis: [f64; 3], angle: f64) -> [f64; 4] {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let s = (angle / 2.0).sin() / n;
        [axis[0] * s, axis[1] * s, axis[2] * s, (angle / 2.0).cos()]
    }

    /// The Hamilton product `a b`.
    fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        let [ax, ay, az, aw] = a;
        let [bx, by, bz, bw] = b;
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    }

    fn f32s<const N: usize>(v: [f64; N]) -> [f32; N] {
        v.map(|x| x as f32)
    }

    /// Frames 0–30 at rest, 30–60 a straight line at 1.5 m/s, 60–120 a ballistic arc, 120–180 at
    /// rest; turning about a fixed axis at 6 rad/s from frame 30 to 120. The `k`-th sample.
    fn thrown(k: usize) -> ([f64; 3], [f64; 4]) {
        let t = |k: usize| k as f64 / f64::from(FPS);
        let start = [0.0, 1.0, 0.0];
        let v = [1.2, 0.0, 0.9];
        let line = |s: f64| [start[0] + v[0] * s, start[1], start[2] + v[2] * s];
        let arc_start = line(t(60) - t(30));
        let arc = |s: f64| {
            [
                arc_start[0] + v[0] * s,
                arc_start[1] + 3.0 * s - 0.5 * G * s * s,
                arc_start[2] + v[2] * s,
            ]
        };
        let p = match k {
            0..30 => start,
            30..60 => line(t(k) - t(30)),
            60..120 => arc(t(k) - t(60)),
            _ => arc(t(120) - t(60)),
        };
        let spin = t(k.clamp(30, 120)) - t(30);
        (p, about([1.0, 2.0, 3.0], 6.0 * spin))
    }

    /// Tumbling: a fast spin about a body axis that itself precesses, with every other sample
    /// written as the opposite quaternion (the same rotation).
    fn tumbling(k: usize) -> [f64; 4] {
        let t = k as f64 / f64::from(FPS);
        let q = mul(
            about([0.0, 1.0, 0.0], 2.0 * t),
            about([1.0, 0.0, 0.2], 15.0 * t),
        );
        if k % 2 == 1 { q.map(|x| -x) } else { q }
    }

    /// Five nodes: thrown, tumbling (at a fixed place), two that never move (the same input),
    /// and one whose track stops after 20 samples.
    fn motion_document() -> Document {
        let times: Vec<f32> = (0..=FRAMES).map(|k| k as f32 / FPS).collect();
        let n = times.len();
        let thrown: Vec<_> = (0..n).map(thrown).collect();
        let still = |node| Track {
            node,
            translations: vec![[0.5, 0.2, -1.0]; 2],
            rotations: vec![[0.0, 0.0, 0.0, 1.0]; 2],
        };
        Document {
            meshes: vec![cube()],
            materials: doc().materials,
            nodes: ["thrown", "tumbling", "still", "still too", "stopping"]
                .map(node)
                .to_vec(),
            animations: vec![Animation {
                name: "blast".into(),
                times,
                tracks: vec![
                    Track {
                        node: 0,
                        translations: thrown.iter().map(|s| f32s(s.0)).collect(),
                        rotations: thrown.iter().map(|s| f32s(s.1)).collect(),
                    },
                    Track {
                        node: 1,
                        translations: vec![[0.0, 1.0, 2.0]; n],
                        rotations: (0..n).map(|k| f32s(tumbling(k))).collect(),
                    },
                    still(2),
                    still(3),
                    Track {
                        node: 4,
                        translations: (0..20).map(|k| [0.0, 0.0, -0.01 * k as f32]).collect(),
                        rotations: (0..20)
                            .map(|k| f32s(about([0.0, 0.0, 1.0], 0.02 * k as f64)))
                            .collect(),
                    },
                ],
            }],
            visibility: vec![],
        }
    }

    /// A channel as read: key times and values.
    type Keys<const N: usize> = (Vec<f64>, Vec<[f64; N]>);

    /// Every node's translation and rotation keys in the file's first animation, as the `gltf`
    /// crate reads them (rotations from normalized integers to floats).
    fn read_keys(bytes: &[u8]) -> BTreeMap<usize, (Keys<3>, Keys<4>)> {
        use gltf::animation::util::ReadOutputs;
        let g = gltf::Gltf::from_slice(bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let mut out: BTreeMap<usize, (Keys<3>, Keys<4>)> = BTreeMap::new();
        for c in g.animations().next().unwrap().channels() {
            assert_eq!(
                c.sampler().interpolation(),
                gltf::animation::Interpolation::Linear
            );
            let r = c.reader(|_| Some(blob));
            let times: Vec<f64> = r.read_inputs().unwrap().map(f64::from).collect();
            let e = out.entry(c.target().node().index()).or_default();
            match r.read_outputs().unwrap() {
                ReadOutputs::Translations(v) => {
                    e.0 = (times, v.map(|x| x.map(f64::from)).collect())
                }
                ReadOutputs::Rotations(v) => {
                    e.1 = (times, v.into_f32().map(|x| x.map(f64::from)).collect());
                }
                _ => panic!("only translations and rotations"),
            }
        }
        out
    }

    /// The keys either side of `t` and how far between them `t` is (clamped to the ends).
    fn between(times: &[f64], t: f64) -> (usize, usize, f64) {
        let b = times.partition_point(|&s| s <= t).min(times.len() - 1);
        let a = b.saturating_sub(1);
        if b == a || t >= times[b] {
            return (b, b, 0.0);
        }
        (a, b, (t - times[a]) / (times[b] - times[a]))
    }

    fn lerp<const N: usize>(a: [f64; N], b: [f64; N], s: f64) -> [f64; N] {
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
    }

    fn dot(a: [f64; 4], b: [f64; 4]) -> f64 {
        (0..4).map(|i| a[i] * b[i]).sum()
    }

    fn unit(q: [f64; 4]) -> [f64; 4] {
        let n = dot(q, q).sqrt();
        q.map(|x| x / n)
    }

    /// glTF's slerp, the short way round, written out.
    fn slerp(a: [f64; 4], b: [f64; 4], s: f64) -> [f64; 4] {
        let (a, mut b) = (unit(a), unit(b));
        let mut d = dot(a, b);
        if d < 0.0 {
            b = b.map(|x| -x);
            d = -d;
        }
        if d > 1.0 - 1e-12 {
            return unit(lerp(a, b, s));
        }
        let th = d.acos();
        let (wa, wb) = (((1.0 - s) * th).sin() / th.sin(), (s * th).sin() / th.sin());
        std::array::from_fn(|i| wa * a[i] + wb * b[i])
    }

    /// The angle of the rotation between two quaternions, radians.
    fn angle(a: [f64; 4], b: [f64; 4]) -> f64 {
        2.0 * dot(unit(a), unit(b)).abs().min(1.0).acos()
    }

    /// The largest distances (m) and angles (rad) between the document's samples and the file's
    /// keys interpolated at the sample times (slerp and a normalized component blend): per node.
    fn errors(d: &Document, bytes: &[u8]) -> BTreeMap<usize, (f64, f64, f64)> {
        let keys = read_keys(bytes);
        let a = &d.animations[0];
        let mut out = BTreeMap::new();
        for t in &a.tracks {
            let ((tt, tv), (rt, rv)) = &keys[&t.node];
            let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
            for (k, &time) in a.times.iter().enumerate() {
                // After its last sample a track holds its last pose.
                let j = k.min(t.translations.len() - 1);
                let time = f64::from(time);
                let (i0, i1, s) = between(tt, time);
                let p = lerp(tv[i0], tv[i1], s);
                let want = t.translations[j].map(f64::from);
                let dist = (0..3).map(|i| (p[i] - want[i]).powi(2)).sum::<f64>().sqrt();
                let (i0, i1, s) = between(rt, time);
                let want = t.rotations[j].map(f64::from);
                let by_slerp = angle(slerp(rv[i0], rv[i1], s), want);
                let by_blend = angle(lerp(rv[i0], rv[i1], s), want);
                worst = (
                    worst.0.max(dist),
                    worst.1.max(by_slerp),
                    worst.2.max(by_blend),
                );
            }
            out.insert(t.node, worst);
        }
        out
    }

    fn within_tolerances(errors: &BTreeMap<usize, (f64, f64, f64)>) {
        // The writer measures in f64 as this test does; the slack is for the order of sums.
        let (dt, dr) = (
            f64::from(TRANSLATION_TOLERANCE),
            f64::from(ROTATION_TOLERANCE),
        );
        for (node, &(d, by_slerp, by_blend)) in errors {
            assert!(d <= dt * (1.0 + 1e-9), "node {node}: {d} m");
            assert!(
                by_slerp <= dr * (1.0 + 1e-6),
                "node {node}: {by_slerp} rad (slerp)"
            );
            assert!(
                by_blend <= dr * (1.0 + 1e-6),
                "node {node}: {by_blend} rad (blend)"
            );
        }
    }

    /// How many of a channel's key times lie in `from..=to` (frames).
    fn keys_in(times: &[f64], from: usize, to: usize) -> usize {
        let f = |k: usize| k as f64 / f64::from(FPS);
        times
            .iter()
            .filter(|&&t| t >= f(from) - 1e-6 && t <= f(to) + 1e-6)
            .count()
    }

    #[test]
    fn the_written_keys_reproduce_every_sample_within_the_tolerances() {
        let d = motion_document();
        let bytes = d.to_glb().unwrap();
        let errors = errors(&d, &bytes);
        println!("largest errors per node (m, rad slerp, rad blend): {errors:?}");
        within_tolerances(&errors);
        let keys = read_keys(&bytes);
        let count = |node: usize| (keys[&node].0.0.len(), keys[&node].1.0.len());
        println!(
            "keys per node (translation, rotation): {:?}",
            (0..5).map(count).collect::<Vec<_>>()
        );
        // The thrown body: the rest and the straight line cost the keys at their ends (frames
        // 0, 30, 60), the rest at the end one more (180) after the arc's last (120). The arc
        // keeps its samples: gravity bends it by 1.4 mm between every other one.
        let (tt, rt) = (&keys[&0].0.0, &keys[&0].1.0);
        assert_eq!(keys_in(tt, 0, 60), 3, "{tt:?}");
        assert_eq!(keys_in(tt, 120, 180), 2, "{tt:?}");
        let arc = keys_in(tt, 61, 119);
        assert_eq!(arc, 59, "keys on the arc");
        // Its rotation: rest (2 keys) and a steady spin, which slerp follows exactly; the
        // component blend needs a key about every 20°, here 6 rad/s: every fifth sample or so.
        assert_eq!(keys_in(rt, 0, 30), 2, "{rt:?}");
        assert_eq!(keys_in(rt, 120, 180), 2, "{rt:?}");
        let spin = keys_in(rt, 31, 119);
        assert!((3..=30).contains(&spin), "{spin} keys in the spin");
        // Tumbling keeps most rotation samples; its place never changes: two keys.
        assert_eq!(count(1).0, 2);
        assert!(count(1).1 > 90, "{:?}", count(1));
        // Still: the two samples are the same, and so are their key times.
        assert_eq!(count(2), (2, 2));
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let anim = g.animations().next().unwrap();
        let inputs: Vec<usize> = anim.samplers().map(|s| s.input().index()).collect();
        assert_eq!(
            inputs[4], inputs[6],
            "still and still too share their times"
        );
        assert_eq!(inputs[4], inputs[5], "translation and rotation too");
        // The straight line of the stopping one: its first and last sample.
        assert_eq!(count(4), (2, 2));
        assert_eq!(keys[&4].0.0, [0.0, f64::from(19.0_f32 / FPS)]);
    }

    #[test]
    fn every_key_when_asked() {
        let d = motion_document();
        let every = d
            .to_glb_with(WriteOptions {
                keep_every_key: true,
            })
            .unwrap();
        let reduced = d.to_glb().unwrap();
        assert!(
            reduced.len() < every.len(),
            "{} {}",
            reduced.len(),
            every.len()
        );
        let keys = read_keys(&every);
        for t in &d.animations[0].tracks {
            let ((tt, tv), (rt, rv)) = &keys[&t.node];
            assert_eq!(tt.len(), t.translations.len());
            assert_eq!(rt.len(), t.translations.len());
            for (k, p) in t.translations.iter().enumerate() {
                assert_eq!(tv[k], p.map(f64::from));
                // Rounded to 16 bits: under 0.01°, and as near unit length as they come.
                let a = angle(rv[k], t.rotations[k].map(f64::from));
                assert!(a < 0.01_f64.to_radians(), "{a}");
                assert!((dot(rv[k], rv[k]) - 1.0).abs() < 4e-5, "{:?}", rv[k]);
            }
        }
        within_tolerances(&errors(&d, &every));
    }

    #[test]
    fn rotations_are_normalized_shorts_on_one_side() {
        let d = motion_document();
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let anim = g.animations().next().unwrap();
        for c in anim.channels() {
            let out = c.sampler().output();
            if c.target().property() == gltf::animation::Property::Rotation {
                assert_eq!(out.data_type(), gltf::accessor::DataType::I16);
                assert!(out.normalized());
            } else {
                assert_eq!(out.data_type(), gltf::accessor::DataType::F32);
            }
        }
        // The tumbling node's samples alternate sign; its keys do not.
        let (_, rv) = &read_keys(&bytes)[&1].1;
        assert!(rv.windows(2).all(|w| dot(w[0], w[1]) > 0.0));
        // The sample interval for readers that step by frames.
        let json: serde_json::Value = serde_json::from_slice(
            &bytes[20..20 + u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize],
        )
        .unwrap();
        let dt = json["animations"][0]["extras"]["sampleInterval"]
            .as_f64()
            .unwrap();
        assert_eq!(dt as f32, 1.0 / FPS);
        // Not written for uneven times.
        let mut uneven = doc();
        uneven.animations[0].times = vec![0.0, 0.4, 1.0];
        let bytes = uneven.to_glb().unwrap();
        assert!(!String::from_utf8_lossy(&bytes).contains("sampleInterval"));
    }

    #[test]
    fn repeated_vertices_are_written_once_with_short_indices() {
        // Two triangles of a quad, each corner a vertex of its own (as a flat-shaded mesh).
        let mut d = doc();
        let quad = cube();
        d.meshes[0].vertices = quad.primitives[0]
            .indices
            .iter()
            .map(|&k| quad.vertices[k as usize])
            .collect();
        d.meshes[0].primitives[0].indices = (0..6).collect();
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let prim = g.meshes().next().unwrap().primitives().next().unwrap();
        assert_eq!(
            prim.indices().unwrap().data_type(),
            gltf::accessor::DataType::U16
        );
        let r = prim.reader(|_| Some(blob));
        let pos: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
        let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
        assert_eq!(pos.len(), 4);
        let corners: Vec<[f32; 3]> = idx.iter().map(|&k| pos[k as usize]).collect();
        let want: Vec<[f32; 3]> = d.meshes[0].vertices.iter().map(|v| v.position).collect();
        assert_eq!(corners, want);
        // Each vertex has its triangle's normal: none written (readers compute the same), the
        // texture coordinates still.
        assert!(r.read_normals().is_none());
        let uv: Vec<[f32; 2]> = r.read_tex_coords(0).unwrap().into_f32().collect();
        assert_eq!(uv[idx[2] as usize], [1.0, 1.0]);
        // A normal off the triangle's (a smooth-shaded corner, 1° off): the normals are written.
        let tilt = 1.0_f32.to_radians();
        for v in &mut d.meshes[0].vertices[..2] {
            v.normal = [0.0, tilt.sin(), tilt.cos()];
        }
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let prim = g.meshes().next().unwrap().primitives().next().unwrap();
        let r = prim.reader(|_| Some(blob));
        let normals: Vec<[f32; 3]> = r.read_normals().unwrap().collect();
        let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
        let written: Vec<[f32; 3]> = idx.iter().map(|&k| normals[k as usize]).collect();
        let want: Vec<[f32; 3]> = d.meshes[0].vertices.iter().map(|v| v.normal).collect();
        assert_eq!(written, want);
        // 65,536 vertices and more: 32-bit indices.
        let big = 1 << 16;
        d.meshes[0].vertices = (0..big)
            .map(|k| Vertex {
                position: [k as f32, 0.0, 0.0],
                normal: [0.0, 0.0, 1.0],
                uv: [0.0; 2],
            })
            .collect();
        d.meshes[0].primitives[0].indices = (0..big as u32).chain([0, 1]).collect();
        let bytes = d.to_glb().unwrap();
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let prim = g.meshes().next().unwrap().primitives().next().unwrap();
        assert_eq!(
            prim.indices().unwrap().data_type(),
            gltf::accessor::DataType::U32
        );
    }
}
