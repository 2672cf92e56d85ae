//! What the renderer draws: meshes, materials and animated nodes, independent of the GPU.
//!
//! A [`SceneModel`] is built once from a [`glb::Document`] (the same document the bake writes,
//! so the viewer shows exactly what the `.glb` holds) plus markers for the charges. Posing it
//! at a time `t` ([`SceneModel::pose_at`]) gives one [`NodeGpu`] per node; the renderer uploads
//! those into a storage buffer and draws every mesh in one instanced draw per pipeline.
//!
//! Geometry layout: all meshes are merged into one vertex and one index buffer. A mesh used by
//! exactly one node (a glass shard) is merged with the other single-use meshes and carries its
//! node's slot in each vertex (`local_node`); a mesh shared by several nodes (a brick) is stored
//! once and drawn with one instance per node. Either way the vertex shader reads the node's
//! pose from `nodes[instance.node_base + vertex.local_node]`, so ten thousand unique shards are
//! still a single draw call.

use glam::{Quat, Vec3};

use bake::glb;

/// How a material is shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// Lit, opaque.
    Opaque,
    /// Glass: Fresnel-weighted transparency, blended after the opaque pass.
    Glass,
    /// A checkered ground plane.
    Ground,
    /// Self-lit (the charge marker).
    Emissive,
}

/// A material as the renderer sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderMaterial {
    /// Linear RGBA base colour.
    pub color: [f32; 4],
    /// Roughness, 0 to 1 (sets the specular highlight's width).
    pub roughness: f32,
    /// How it is shaded.
    pub shading: Shading,
}

/// How much of a glass surface's own colour covers what lies behind it in the renderer (the
/// rest shows through), for a transmission factor of 1: a quarter. The renderer has no
/// transmission pass: it blends glass over the scene behind with this coverage.
pub const GLASS_COVERAGE: f32 = 0.25;

impl RenderMaterial {
    /// The renderer's material for `m`. Glass is a material with a transmission (the bake's,
    /// `KHR_materials_transmission`) or one blended with an alpha under 0.9 (other files'
    /// glass). Its coverage, the colour's alpha here: the base colour's alpha where it is under 1
    /// (blended glass, or an author's choice); else `1 − (1 − GLASS_COVERAGE) × transmission`:
    /// a quarter for the bake's glass (transmission 1), 0.85 for its broken edges (0.2).
    fn from_glb(m: &glb::Material) -> Self {
        let transmission = m.transmission.unwrap_or(0.0).clamp(0.0, 1.0);
        let alpha = m.base_color[3];
        let glass = transmission > 0.0 || (m.alpha_mode == glb::AlphaMode::Blend && alpha < 0.9);
        let mut color = m.base_color;
        if glass && alpha >= 1.0 {
            color[3] = 1.0 - (1.0 - GLASS_COVERAGE) * transmission;
        }
        Self {
            color,
            roughness: m.roughness.clamp(0.02, 1.0),
            shading: if glass {
                Shading::Glass
            } else {
                Shading::Opaque
            },
        }
    }
}

/// A vertex in the merged vertex buffer.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuVertex {
    /// Position in the node's frame, m.
    pub position: [f32; 3],
    /// Unit normal in the node's frame.
    pub normal: [f32; 3],
    /// Slot offset added to the instance's `node_base`.
    pub local_node: u32,
    /// Index into the material table.
    pub material: u32,
}

/// A node's pose and tint, as the shader reads it (48 bytes, std430).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct NodeGpu {
    /// Translation, m; w: the node's scale, 1 drawn, 0 hidden (not drawn at all, its
    /// outlines neither).
    pub translation: [f32; 4],
    /// Rotation quaternion `[x, y, z, w]`.
    pub rotation: [f32; 4],
    /// Colour multiplier; `w` > 1 highlights the node (selection).
    pub tint: [f32; 4],
}

impl NodeGpu {
    /// A node at `translation` with `rotation` and no tint.
    pub fn new(translation: Vec3, rotation: Quat) -> Self {
        Self {
            translation: translation.extend(1.0).to_array(),
            rotation: rotation.to_array(),
            tint: [1.0; 4],
        }
    }
}

/// One instanced draw: an index range and the instances (each a `node_base`) it is drawn for.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawBatch {
    /// Range in the merged index buffer.
    pub indices: std::ops::Range<u32>,
    /// Range in the instance buffer.
    pub instances: std::ops::Range<u32>,
}

/// A node of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelNode {
    /// Name from the document.
    pub name: String,
    /// Rest translation, m.
    pub translation: Vec3,
    /// Rest rotation.
    pub rotation: Quat,
    /// Index into the first animation's tracks, if the node moves.
    pub track: Option<usize>,
    /// Bounding-sphere centre in the node's frame, m.
    pub local_center: Vec3,
    /// Bounding-sphere radius, m.
    pub radius: f32,
    /// Whether it is a glass node (for picking and statistics).
    pub glass: bool,
    /// When it is shown: from each key time (s) on, shown or not, as the document's
    /// [`glb::Visibility`] of the node; empty: always.
    pub visibility: Vec<(f32, bool)>,
}

/// Everything the renderer draws, in CPU memory.
#[derive(Clone, Debug, Default)]
pub struct SceneModel {
    /// Merged vertices.
    pub vertices: Vec<GpuVertex>,
    /// Merged indices (u32).
    pub indices: Vec<u32>,
    /// One `node_base` per instance.
    pub instances: Vec<u32>,
    /// Draws of the opaque pass (opaque, ground and emissive materials).
    pub opaque: Vec<DrawBatch>,
    /// Draws of the blended glass pass.
    pub glass: Vec<DrawBatch>,
    /// Line draws of the glass outlines (index pairs in `indices`): each glass primitive's
    /// boundary edges, a shard's rim, so a shard seen head on or against the ground still shows.
    pub outlines: Vec<DrawBatch>,
    /// The material table.
    pub materials: Vec<RenderMaterial>,
    /// The nodes, in GPU slot order (slot i is `nodes[i]`); document nodes first, in order.
    pub nodes: Vec<ModelNode>,
    /// How many leading nodes come from the document (the rest are markers and the ground).
    pub document_nodes: usize,
    /// Animation sample times, s (empty for a still scene).
    pub times: Vec<f32>,
    /// Animation tracks: per track, translation and rotation samples.
    pub tracks: Vec<(Vec<Vec3>, Vec<Quat>)>,
    /// Axis-aligned bounds of the rest pose, m.
    pub bounds: (Vec3, Vec3),
    /// Height of the ground plane, m, if one is drawn ([`Extras::ground`]).
    pub ground: Option<f32>,
}

/// Extra things drawn with a document: charges and the ground.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Extras {
    /// Charge markers: centre and radius, m.
    pub charges: Vec<(Vec3, f32)>,
    /// A ground plane at y = 0 under the scene.
    pub ground: bool,
}

impl SceneModel {
    /// Builds the model of `doc` (its first animation, if any) with `extras`.
    pub fn from_document(doc: &glb::Document, extras: &Extras) -> Self {
        let mut b = Builder {
            materials: doc.materials.iter().map(RenderMaterial::from_glb).collect(),
            ..Default::default()
        };
        if b.materials.is_empty() {
            b.materials.push(RenderMaterial {
                color: [0.7, 0.7, 0.7, 1.0],
                roughness: 0.6,
                shading: Shading::Opaque,
            });
        }
        let mut users = vec![0usize; doc.meshes.len()];
        for n in &doc.nodes {
            if let Some(m) = n.mesh.filter(|&m| m < doc.meshes.len()) {
                users[m] += 1;
            }
        }
        let animation = doc.animations.first();
        let mut track_of = vec![None; doc.nodes.len()];
        let mut tracks = Vec::new();
        if let Some(a) = animation {
            for t in &a.tracks {
                // A track may stop before the animation does (a body at rest): it holds its
                // last pose from then on.
                if t.node < doc.nodes.len()
                    && !t.translations.is_empty()
                    && t.translations.len() <= a.times.len()
                    && t.rotations.len() == t.translations.len()
                {
                    track_of[t.node] = Some(tracks.len());
                    let tr = t
                        .translations
                        .iter()
                        .map(|&v| Vec3::from_array(v))
                        .collect();
                    let rot = t
                        .rotations
                        .iter()
                        .map(|&q| Quat::from_array(q).normalize())
                        .collect();
                    tracks.push((tr, rot));
                }
            }
        }
        // A node's visibility, where the document has one that the writer would take (a first
        // animation to go into, times in order); the first of several for a node.
        let mut visibility_of: Vec<Vec<(f32, bool)>> = vec![Vec::new(); doc.nodes.len()];
        if animation.is_some() {
            for v in &doc.visibility {
                let ordered = v.keys.windows(2).all(|w| w[1].0 > w[0].0);
                if let Some(slot) = visibility_of.get_mut(v.node)
                    && slot.is_empty()
                    && ordered
                {
                    slot.clone_from(&v.keys);
                }
            }
        }
        for (i, n) in doc.nodes.iter().enumerate() {
            let mesh = n.mesh.and_then(|m| doc.meshes.get(m));
            let (center, radius) = mesh.map_or((Vec3::ZERO, 0.0), bounding_sphere);
            let glass = mesh.is_some_and(|m| {
                m.primitives.iter().any(|p| {
                    b.materials
                        .get(p.material)
                        .is_some_and(|mat| mat.shading == Shading::Glass)
                })
            });
            b.nodes.push(ModelNode {
                name: n.name.clone(),
                translation: Vec3::from_array(n.translation),
                rotation: Quat::from_array(n.rotation).normalize(),
                track: track_of[i],
                local_center: center,
                radius,
                glass,
                visibility: std::mem::take(&mut visibility_of[i]),
            });
        }
        // Single-use meshes: merged, one draw per pass. Shared meshes: one instanced draw each.
        let mut merged = MergedPass::default();
        let mut shared_nodes: Vec<Vec<u32>> = vec![Vec::new(); doc.meshes.len()];
        for (i, n) in doc.nodes.iter().enumerate() {
            let Some(m) = n.mesh.filter(|&m| m < doc.meshes.len()) else {
                continue;
            };
            if users[m] == 1 {
                merged.members.push((i as u32, m));
            } else {
                shared_nodes[m].push(i as u32);
            }
        }
        b.add_merged(&doc.meshes, &merged.members);
        for (m, nodes) in shared_nodes.iter().enumerate() {
            if !nodes.is_empty() {
                b.add_shared(&doc.meshes[m], nodes);
            }
        }
        b.document_nodes = doc.nodes.len();
        for &(center, radius) in &extras.charges {
            b.add_marker(center, radius);
        }
        let bounds = b.rest_bounds();
        let ground = extras.ground.then(|| b.add_ground(bounds));
        let times = animation.map(|a| a.times.clone()).unwrap_or_default();
        let document_nodes = b.document_nodes;
        let (opaque, glass, outlines) = (
            std::mem::take(&mut b.opaque),
            std::mem::take(&mut b.glass),
            std::mem::take(&mut b.outlines),
        );
        Self {
            vertices: b.vertices,
            indices: b.indices,
            instances: b.instances,
            opaque,
            glass,
            outlines,
            materials: b.materials,
            nodes: b.nodes,
            document_nodes,
            times,
            tracks,
            bounds,
            ground,
        }
    }

    /// Triangles drawn per frame (the opaque and glass draws; outlines are lines), instances
    /// counted.
    pub fn triangles(&self) -> usize {
        self.opaque
            .iter()
            .chain(&self.glass)
            .map(|b| (b.indices.len() / 3) * b.instances.len())
            .sum()
    }

    /// Length of the animation, s (0 for a still scene).
    pub fn duration(&self) -> f32 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// Pose of node `i` at time `t` (s), interpolated between samples; clamped to the ends.
    pub fn node_pose(&self, i: usize, t: f32) -> (Vec3, Quat) {
        let n = &self.nodes[i];
        let Some(track) = n.track.and_then(|k| self.tracks.get(k)) else {
            return (n.translation, n.rotation);
        };
        let (k, f) = sample_at(&self.times, t);
        let (tr, rot) = track;
        if k + 1 >= tr.len() {
            let last = k.min(tr.len() - 1);
            return (tr[last], rot[last]);
        }
        (tr[k].lerp(tr[k + 1], f), rot[k].slerp(rot[k + 1], f))
    }

    /// Whether node `i` is shown at time `t` (s): as at its last visibility key at or before
    /// `t` (at its first before that); always, without any.
    pub fn node_shown(&self, i: usize, t: f32) -> bool {
        let keys = &self.nodes[i].visibility;
        let k = keys.partition_point(|&(s, _)| s <= t);
        keys.get(k.saturating_sub(1))
            .is_none_or(|&(_, shown)| shown)
    }

    /// Poses every node at time `t` (s) into `out` (cleared first); `selected` is tinted. A
    /// node hidden at `t` ([`Self::node_shown`]) gets scale 0: it is not drawn.
    pub fn pose_at(&self, t: f32, selected: Option<usize>, out: &mut Vec<NodeGpu>) {
        out.clear();
        out.reserve(self.nodes.len());
        for i in 0..self.nodes.len() {
            let (p, q) = self.node_pose(i, t);
            let mut g = NodeGpu::new(p, q);
            if !self.node_shown(i, t) {
                g.translation[3] = 0.0;
            }
            if selected == Some(i) {
                g.tint = [1.6, 1.2, 0.5, 2.0];
            }
            out.push(g);
        }
    }

    /// A box around what the animation shows at `times`: the rest scene, and the middle 90 % of
    /// the moving nodes per axis (so a few far-flung fragments do not shrink the picture).
    pub fn motion_bounds(&self, times: &[f32]) -> (Vec3, Vec3) {
        let (mut lo, mut hi) = self.bounds;
        let moving: Vec<usize> = (0..self.document_nodes)
            .filter(|&i| self.nodes[i].track.is_some())
            .collect();
        if moving.is_empty() {
            return (lo, hi);
        }
        let mut axes: [Vec<f32>; 3] = Default::default();
        for &t in times {
            for &i in moving.iter().filter(|&&i| self.node_shown(i, t)) {
                let c = self.node_sphere(i, t).0;
                for (k, axis) in axes.iter_mut().enumerate() {
                    axis.push(c[k]);
                }
            }
        }
        for (k, axis) in axes.iter_mut().enumerate() {
            axis.sort_by(f32::total_cmp);
            let n = axis.len();
            if n == 0 {
                continue;
            }
            lo[k] = lo[k].min(axis[n * 5 / 100]);
            hi[k] = hi[k].max(axis[(n * 95 / 100).min(n - 1)]);
        }
        (lo, hi)
    }

    /// World-space bounding sphere of node `i` at time `t`.
    pub fn node_sphere(&self, i: usize, t: f32) -> (Vec3, f32) {
        let (p, q) = self.node_pose(i, t);
        (p + q * self.nodes[i].local_center, self.nodes[i].radius)
    }

    /// The document node shown at `t` whose bounding sphere a ray from `origin` along unit
    /// `dir` hits first.
    pub fn pick(&self, origin: Vec3, dir: Vec3, t: f32) -> Option<usize> {
        let mut best: Option<(f32, usize)> = None;
        for i in 0..self.document_nodes {
            let (c, r) = self.node_sphere(i, t);
            if r <= 0.0 || !self.node_shown(i, t) {
                continue;
            }
            let oc = c - origin;
            let along = oc.dot(dir);
            let d2 = oc.length_squared() - along * along;
            if along > 0.0 && d2 <= r * r {
                // Prefer the smallest sphere among overlapping hits (a shard in front of a wall).
                let key = along + r;
                if best.is_none_or(|(k, _)| key < k) {
                    best = Some((key, i));
                }
            }
        }
        best.map(|(_, i)| i)
    }
}

/// The sample index at or before `t` and the fraction towards the next one.
fn sample_at(times: &[f32], t: f32) -> (usize, f32) {
    if times.is_empty() || t <= times[0] {
        return (0, 0.0);
    }
    let k = times.partition_point(|&s| s <= t).saturating_sub(1);
    if k + 1 >= times.len() {
        return (times.len() - 1, 0.0);
    }
    let span = times[k + 1] - times[k];
    (
        k,
        if span > 0.0 {
            ((t - times[k]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        },
    )
}

fn bounding_sphere(m: &glb::Mesh) -> (Vec3, f32) {
    if m.vertices.is_empty() {
        return (Vec3::ZERO, 0.0);
    }
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for v in &m.vertices {
        let p = Vec3::from_array(v.position);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let c = (lo + hi) * 0.5;
    let r = m
        .vertices
        .iter()
        .map(|v| Vec3::from_array(v.position).distance(c))
        .fold(0.0, f32::max);
    (c, r)
}

/// Which list of draws a batch joins.
#[derive(Clone, Copy)]
enum Pass {
    Opaque,
    Glass,
    Outline,
}

/// Index lists of one batch being built: triangles of each pass, lines of the outline.
#[derive(Default)]
struct PassLists {
    opaque: Vec<u32>,
    glass: Vec<u32>,
    outline: Vec<u32>,
}

#[derive(Default)]
struct MergedPass {
    members: Vec<(u32, usize)>,
}

#[derive(Default)]
struct Builder {
    vertices: Vec<GpuVertex>,
    indices: Vec<u32>,
    instances: Vec<u32>,
    opaque: Vec<DrawBatch>,
    glass: Vec<DrawBatch>,
    outlines: Vec<DrawBatch>,
    materials: Vec<RenderMaterial>,
    nodes: Vec<ModelNode>,
    document_nodes: usize,
}

impl Builder {
    fn is_glass(&self, material: usize) -> bool {
        self.materials
            .get(material)
            .is_some_and(|m| m.shading == Shading::Glass)
    }

    /// Appends the primitives of `mesh` with vertices tagged `local_node` to the (opaque,
    /// glass) triangle lists and the glass outline's line list, all indexing the merged vertex
    /// buffer.
    fn append_mesh(&mut self, mesh: &glb::Mesh, local_node: u32, lists: &mut PassLists) {
        // A glass primitive's boundary edges (used by one of its triangles), found by position
        // so that split vertices still join; an edge two primitives share (a shard's rim is
        // the caps' and the sides' boundary) is drawn once. Ordered maps: deterministic output.
        type Key = [u32; 3];
        let mut rims: std::collections::BTreeSet<(Key, Key)> = Default::default();
        for p in &mesh.primitives {
            // Vertices are duplicated per primitive so each carries its material.
            let material = p.material.min(self.materials.len() - 1);
            let glass = self.is_glass(material);
            let base = self.vertices.len() as u32;
            let mut remap = std::collections::HashMap::new();
            let mut local = Vec::with_capacity(p.indices.len());
            for &k in &p.indices {
                let Some(v) = mesh.vertices.get(k as usize) else {
                    continue;
                };
                let next = base + remap.len() as u32;
                let id = *remap.entry(k).or_insert_with(|| {
                    self.vertices.push(GpuVertex {
                        position: v.position,
                        normal: v.normal,
                        local_node,
                        material: material as u32,
                    });
                    next
                });
                local.push(id);
            }
            let target = if glass {
                &mut lists.glass
            } else {
                &mut lists.opaque
            };
            target.extend_from_slice(&local);
            if !glass {
                continue;
            }
            let key = |id: u32| self.vertices[id as usize].position.map(f32::to_bits);
            let mut edges: std::collections::BTreeMap<(Key, Key), (u32, [u32; 2])> =
                Default::default();
            for t in local.chunks_exact(3) {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    let (ka, kb) = (key(a), key(b));
                    let k = if ka <= kb { (ka, kb) } else { (kb, ka) };
                    edges.entry(k).or_insert((0, [a, b])).0 += 1;
                }
            }
            for (k, (uses, [a, b])) in edges {
                if uses == 1 && rims.insert(k) {
                    lists.outline.extend_from_slice(&[a, b]);
                }
            }
        }
    }

    fn push_batch(&mut self, pass: Pass, indices: &[u32], instances: &[u32]) {
        if indices.is_empty() || instances.is_empty() {
            return;
        }
        let start = self.indices.len() as u32;
        self.indices.extend_from_slice(indices);
        let first = self.instances.len() as u32;
        self.instances.extend_from_slice(instances);
        let batch = DrawBatch {
            indices: start..self.indices.len() as u32,
            instances: first..self.instances.len() as u32,
        };
        match pass {
            Pass::Opaque => self.opaque.push(batch),
            Pass::Glass => self.glass.push(batch),
            Pass::Outline => self.outlines.push(batch),
        }
    }

    fn push_lists(&mut self, lists: &PassLists, instances: &[u32]) {
        self.push_batch(Pass::Opaque, &lists.opaque, instances);
        self.push_batch(Pass::Glass, &lists.glass, instances);
        self.push_batch(Pass::Outline, &lists.outline, instances);
    }

    /// Single-use meshes: node slots must be contiguous for `node_base + local_node`, so the
    /// merged batch uses base 0 and each vertex carries its node's slot directly.
    fn add_merged(&mut self, meshes: &[glb::Mesh], members: &[(u32, usize)]) {
        let mut lists = PassLists::default();
        for &(node, m) in members {
            self.append_mesh(&meshes[m], node, &mut lists);
        }
        self.push_lists(&lists, &[0]);
    }

    fn add_shared(&mut self, mesh: &glb::Mesh, nodes: &[u32]) {
        let mut lists = PassLists::default();
        self.append_mesh(mesh, 0, &mut lists);
        self.push_lists(&lists, nodes);
    }

    fn add_material(&mut self, m: RenderMaterial) -> u32 {
        self.materials.push(m);
        (self.materials.len() - 1) as u32
    }

    fn add_extra_node(&mut self, name: &str, at: Vec3, radius: f32) -> u32 {
        self.nodes.push(ModelNode {
            name: name.into(),
            translation: at,
            rotation: Quat::IDENTITY,
            track: None,
            local_center: Vec3::ZERO,
            radius,
            glass: false,
            visibility: Vec::new(),
        });
        (self.nodes.len() - 1) as u32
    }

    fn add_marker(&mut self, center: Vec3, radius: f32) {
        let material = self.add_material(RenderMaterial {
            color: [1.0, 0.45, 0.1, 1.0],
            roughness: 0.5,
            shading: Shading::Emissive,
        });
        let node = self.add_extra_node("charge", center, radius);
        let (rings, segments) = (12u32, 24u32);
        let base = self.vertices.len() as u32;
        for i in 0..=rings {
            let theta = std::f32::consts::PI * i as f32 / rings as f32;
            for j in 0..=segments {
                let phi = std::f32::consts::TAU * j as f32 / segments as f32;
                let n = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                self.vertices.push(GpuVertex {
                    position: (n * radius).to_array(),
                    normal: n.to_array(),
                    local_node: 0,
                    material,
                });
            }
        }
        let mut idx = Vec::new();
        for i in 0..rings {
            for j in 0..segments {
                let a = base + i * (segments + 1) + j;
                let c = a + segments + 1;
                idx.extend_from_slice(&[a, a + 1, c, a + 1, c + 1, c]);
            }
        }
        self.push_batch(Pass::Opaque, &idx, &[node]);
    }

    fn rest_bounds(&self) -> (Vec3, Vec3) {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for n in &self.nodes {
            if n.radius > 0.0 {
                let c = n.translation + n.rotation * n.local_center;
                lo = lo.min(c - Vec3::splat(n.radius));
                hi = hi.max(c + Vec3::splat(n.radius));
            }
        }
        if lo.x > hi.x {
            (Vec3::splat(-1.0), Vec3::splat(1.0))
        } else {
            (lo, hi)
        }
    }

    /// Adds the ground plane under `lo..hi`; returns its height, m.
    fn add_ground(&mut self, (lo, hi): (Vec3, Vec3)) -> f32 {
        let material = self.add_material(RenderMaterial {
            color: [0.20, 0.21, 0.22, 1.0],
            roughness: 0.9,
            shading: Shading::Ground,
        });
        let center = (lo + hi) * 0.5;
        let half = ((hi - lo).max_element() * 4.0).max(10.0);
        let y = lo.y.min(0.0) - 1e-3;
        let node = self.add_extra_node("ground", Vec3::new(center.x, y, center.z), 0.0);
        let base = self.vertices.len() as u32;
        for (x, z) in [(-half, -half), (half, -half), (half, half), (-half, half)] {
            self.vertices.push(GpuVertex {
                position: [x, 0.0, z],
                normal: [0.0, 1.0, 0.0],
                local_node: 0,
                material,
            });
        }
        self.push_batch(
            Pass::Opaque,
            &[base, base + 2, base + 1, base, base + 3, base + 2],
            &[node],
        );
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(material: usize) -> glb::Mesh {
        let mut m = glb::Mesh {
            name: "cube".into(),
            ..Default::default()
        };
        for i in 0..8 {
            let p = [
                (i & 1) as f32 - 0.5,
                ((i >> 1) & 1) as f32 - 0.5,
                ((i >> 2) & 1) as f32 - 0.5,
            ];
            m.vertices.push(glb::Vertex {
                position: p,
                normal: p,
                uv: [0.0, 0.0],
            });
        }
        m.primitives.push(glb::Primitive {
            indices: vec![0, 1, 2, 1, 3, 2],
            material,
        });
        m
    }

    fn material(transmission: Option<f32>) -> glb::Material {
        glb::Material {
            name: "m".into(),
            base_color: [0.5, 0.5, 0.5, 1.0],
            metallic: 0.0,
            roughness: 0.5,
            alpha_mode: glb::AlphaMode::Opaque,
            transmission,
            ior: None,
            volume: None,
            double_sided: false,
        }
    }

    fn node(mesh: usize, x: f32) -> glb::Node {
        glb::Node {
            name: format!("n{x}"),
            mesh: Some(mesh),
            translation: [x, 0.0, 0.0],
            rotation: [0.0, 0.0, 0.0, 1.0],
        }
    }

    #[test]
    fn unique_meshes_merge_into_one_draw_and_shared_meshes_instance() {
        let doc = glb::Document {
            meshes: vec![cube(0), cube(1), cube(0)],
            materials: vec![material(None), material(Some(1.0))],
            nodes: vec![node(0, 0.0), node(1, 1.0), node(2, 2.0), node(2, 3.0)],
            animations: vec![],
            visibility: vec![],
        };
        let m = SceneModel::from_document(&doc, &Extras::default());
        assert_eq!(
            m.glass.len(),
            1,
            "the glass shard is drawn in the glass pass"
        );
        assert_eq!(
            m.opaque.len(),
            2,
            "one merged opaque draw, one instanced draw of the shared mesh"
        );
        let shared = &m.opaque[1];
        assert_eq!(
            &m.instances[shared.instances.start as usize..shared.instances.end as usize],
            &[2, 3]
        );
        // Merged vertices carry their node's slot: the glass shard is node 1.
        let glass_locals: std::collections::BTreeSet<u32> = m
            .vertices
            .iter()
            .filter(|v| v.material == 1)
            .map(|v| v.local_node)
            .collect();
        assert_eq!(glass_locals, [1].into());
        assert!(m.nodes[1].glass && !m.nodes[0].glass);
        // The glass quad's outline: its four boundary edges, not the shared diagonal.
        assert_eq!(m.outlines.len(), 1);
        assert_eq!(m.outlines[0].indices.len(), 8);
        assert_eq!(m.triangles(), 2 + 2 + 2 * 2);
    }

    #[test]
    fn poses_interpolate_between_samples_and_clamp() {
        let doc = glb::Document {
            meshes: vec![cube(0)],
            materials: vec![material(None)],
            nodes: vec![node(0, 0.0)],
            animations: vec![glb::Animation {
                name: "a".into(),
                times: vec![0.0, 1.0],
                tracks: vec![glb::Track {
                    node: 0,
                    translations: vec![[0.0; 3], [2.0, 0.0, 0.0]],
                    rotations: vec![[0.0, 0.0, 0.0, 1.0]; 2],
                }],
            }],
            visibility: vec![],
        };
        let m = SceneModel::from_document(
            &doc,
            &Extras {
                charges: vec![(Vec3::new(0.0, 0.0, 3.0), 0.1)],
                ground: true,
            },
        );
        assert_eq!(m.node_pose(0, 0.5).0, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(m.node_pose(0, 7.0).0, Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(m.node_pose(0, -1.0).0, Vec3::ZERO);
        assert_eq!(
            m.nodes.len(),
            3,
            "the node, the charge marker and the ground"
        );
        assert_eq!(m.duration(), 1.0);
        assert_eq!(m.pick(Vec3::new(1.0, 0.0, 5.0), Vec3::NEG_Z, 0.5), Some(0));
        assert_eq!(m.pick(Vec3::new(5.0, 0.0, 5.0), Vec3::NEG_Z, 0.5), None);
    }

    /// A track that stops before the animation (a body at rest, as the bake writes it) moves
    /// the node up to its last sample and holds that pose after it.
    #[test]
    fn a_short_track_holds_its_last_pose() {
        let doc = glb::Document {
            meshes: vec![cube(0)],
            materials: vec![material(None)],
            nodes: vec![node(0, 0.0), node(0, 5.0)],
            animations: vec![glb::Animation {
                name: "a".into(),
                times: vec![0.0, 1.0, 2.0, 3.0],
                tracks: vec![
                    glb::Track {
                        node: 0,
                        translations: vec![[0.0; 3], [2.0, 0.0, 0.0]],
                        rotations: vec![[0.0, 0.0, 0.0, 1.0]; 2],
                    },
                    glb::Track {
                        node: 1,
                        translations: vec![[5.0, 0.0, 0.0]; 4],
                        rotations: vec![[0.0, 0.0, 0.0, 1.0]; 4],
                    },
                ],
            }],
            visibility: vec![],
        };
        let m = SceneModel::from_document(&doc, &Extras::default());
        assert_eq!(m.node_pose(0, 0.5).0, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(m.node_pose(0, 2.5).0, Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(m.node_pose(0, 9.0).0, Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(m.duration(), 3.0);
    }

    /// A pane whole until it breaks at 0.25 s, its shard after: each drawn (scale 1) only while
    /// it is shown, and picked only then; a node without a visibility always.
    #[test]
    fn hidden_nodes_get_scale_zero() {
        let doc = glb::Document {
            meshes: vec![cube(0)],
            materials: vec![material(None)],
            nodes: vec![node(0, 0.0), node(0, 0.0), node(0, 3.0)],
            animations: vec![glb::Animation {
                name: "a".into(),
                times: vec![0.0, 0.5, 1.0],
                tracks: vec![],
            }],
            visibility: vec![
                glb::Visibility {
                    node: 0,
                    keys: vec![(0.0, true), (0.25, false)],
                },
                glb::Visibility {
                    node: 1,
                    keys: vec![(0.0, false), (0.25, true)],
                },
            ],
        };
        let m = SceneModel::from_document(&doc, &Extras::default());
        let mut nodes = Vec::new();
        let scales = |t: f32, nodes: &mut Vec<NodeGpu>| {
            m.pose_at(t, None, nodes);
            nodes.iter().map(|n| n.translation[3]).collect::<Vec<f32>>()
        };
        assert_eq!(scales(0.0, &mut nodes), [1.0, 0.0, 1.0]);
        assert_eq!(scales(0.2, &mut nodes), [1.0, 0.0, 1.0]);
        // From the key time on (glTF's STEP): the shard, not the pane.
        assert_eq!(scales(0.25, &mut nodes), [0.0, 1.0, 1.0]);
        assert_eq!(scales(0.9, &mut nodes), [0.0, 1.0, 1.0]);
        // Before the first key, as at it.
        assert_eq!(scales(-1.0, &mut nodes), [1.0, 0.0, 1.0]);
        // The pose is the node's either way.
        assert_eq!(nodes[1].translation[..3], [0.0; 3]);
        // Picking finds the node shown at the time, in the same place.
        let ray = (Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z);
        assert_eq!(m.pick(ray.0, ray.1, 0.1), Some(0));
        assert_eq!(m.pick(ray.0, ray.1, 0.5), Some(1));
        // Without an animation to go into, a visibility is ignored (the writer refuses it).
        let mut still = doc.clone();
        still.animations.clear();
        let m = SceneModel::from_document(&still, &Extras::default());
        m.pose_at(0.0, None, &mut nodes);
        assert!(nodes.iter().all(|n| n.translation[3] == 1.0));
    }

    /// The bake's glass (opaque, transmission 1) and broken edges (transmission 0.2) are drawn
    /// as glass with a quarter and 0.85 coverage; blended glass of other files with its alpha.
    #[test]
    fn glass_coverage_comes_from_the_transmission() {
        let coverage = |name: &str| {
            let m = bake::pipeline::material(name).unwrap();
            let r = RenderMaterial::from_glb(&m);
            assert_eq!(r.shading, Shading::Glass, "{name}");
            r.color[3]
        };
        assert_eq!(coverage("glass"), GLASS_COVERAGE);
        assert!((coverage("glass-interior") - 0.85).abs() < 1e-6);
        let blended = glb::Material {
            alpha_mode: glb::AlphaMode::Blend,
            base_color: [0.8, 0.9, 1.0, 0.3],
            ..material(None)
        };
        let r = RenderMaterial::from_glb(&blended);
        assert_eq!((r.shading, r.color[3]), (Shading::Glass, 0.3));
        let brick = RenderMaterial::from_glb(&bake::pipeline::material("brick").unwrap());
        assert_eq!((brick.shading, brick.color[3]), (Shading::Opaque, 1.0));
    }
}
