// The viewer's scene shader: every node's pose comes from the node texture, indexed by the
// instance's node_base plus the vertex's local_node, so one draw covers many fragments.
//
// Poses and materials are Rgba32Float textures read with textureLoad in the vertex stage, not
// storage buffers: GL, GLES and WebGL2 have no storage buffers in the vertex stage (see
// render/mod.rs, "Downlevel").

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: eye position (m); w: unused.
    eye: vec4<f32>,
    // xyz: unit direction towards the key light; w: unused.
    light_dir: vec4<f32>,
};

// A node is three texels: translation (w: the node's scale, 1 drawn, 0 hidden), rotation
// quaternion, tint (rgb multiplies the
// material colour; w > 1 marks the selection, a rim glow). NODES_PER_ROW in render/mod.rs.
const NODES_PER_ROW: u32 = 512u;
// A material is two texels: colour (linear RGBA), params (x: roughness; y: shading, 0 opaque,
// 1 glass, 2 ground, 3 emissive). MATERIALS_PER_ROW in render/mod.rs.
const MATERIALS_PER_ROW: u32 = 256u;

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var nodes: texture_2d<f32>;
@group(0) @binding(2) var materials: texture_2d<f32>;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) local_node: u32,
    @location(3) material: u32,
    @location(4) node_base: u32,
};

// The material is the same at a triangle's three vertices, so plain (perspective) interpolation
// hands it on unchanged; no flat integers, whose provoking vertex differs between APIs.
struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) params: vec4<f32>,
    @location(4) tint: vec4<f32>,
};

fn node_texel(i: u32, k: u32) -> vec4<f32> {
    let at = vec2<i32>(i32((i % NODES_PER_ROW) * 3u + k), i32(i / NODES_PER_ROW));
    return textureLoad(nodes, at, 0);
}

fn material_texel(i: u32, k: u32) -> vec4<f32> {
    let at = vec2<i32>(i32((i % MATERIALS_PER_ROW) * 2u + k), i32(i / MATERIALS_PER_ROW));
    return textureLoad(materials, at, 0);
}

fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let node = in.node_base + in.local_node;
    let translation = node_texel(node, 0u);
    let rotation = node_texel(node, 1u);
    let scale = translation.w;
    let world = rotate(rotation, in.position * scale) + translation.xyz;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    if (scale <= 0.0) {
        // Hidden: every vertex outside the view volume, so that neither its triangles nor its
        // outline's lines (both shrunk to a point by the scale) draw a pixel.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
    }
    out.world = world;
    out.normal = rotate(rotation, in.normal);
    out.color = material_texel(in.material, 0u);
    out.params = material_texel(in.material, 1u);
    out.tint = node_texel(node, 2u);
    return out;
}

// A cheap sky for reflections: horizon haze to a blue zenith, dark below.
fn sky(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.y, -1.0, 1.0);
    let above = mix(vec3<f32>(0.80, 0.84, 0.88), vec3<f32>(0.35, 0.52, 0.80), pow(max(up, 0.0), 0.6));
    let below = mix(vec3<f32>(0.55, 0.55, 0.55), vec3<f32>(0.20, 0.20, 0.22), min(-up * 3.0, 1.0));
    return select(below, above, up >= 0.0);
}

struct Shaded {
    color: vec3<f32>,
    alpha: f32,
};

fn shade(in: VertexOut, front: bool) -> Shaded {
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let v = normalize(globals.eye.xyz - in.world);
    let l = globals.light_dir.xyz;
    let h = normalize(l + v);
    let kind = u32(in.params.y + 0.5);
    let roughness = max(in.params.x, 0.02);
    let shininess = 2.0 / (roughness * roughness * roughness * roughness) + 2.0;
    var base = in.color.rgb * in.tint.rgb;
    if (kind == 2u) {
        // The ground: a 1 m checker, fading with distance so it does not alias.
        let c = floor(in.world.x) + floor(in.world.z);
        let odd = c - 2.0 * floor(c * 0.5);
        let fade = clamp(length(in.world - globals.eye.xyz) / 40.0, 0.0, 1.0);
        base = base * mix(mix(0.85, 1.1, odd), 1.0, fade);
    }
    let ndl = max(dot(n, l), 0.0);
    let hemi = mix(vec3<f32>(0.28, 0.27, 0.25), vec3<f32>(0.42, 0.46, 0.52), n.y * 0.5 + 0.5);
    let spec = pow(max(dot(n, h), 0.0), shininess) * (shininess + 8.0) / 25.0;
    var out: Shaded;
    if (kind == 3u) {
        out.color = base * (0.75 + 0.25 * ndl) + vec3<f32>(0.3, 0.1, 0.0);
        out.alpha = 1.0;
    } else if (kind == 1u) {
        // Glass: Schlick Fresnel with F0 = 0.04 over the material's own alpha (the pane's faces
        // are mostly see-through head on, the broken edges nearly opaque), a mirror at grazing
        // angles.
        let cos_v = abs(dot(n, v));
        let fresnel = 0.04 + 0.96 * pow(1.0 - cos_v, 5.0);
        let reflected = sky(reflect(-v, n));
        let body = base * (hemi + vec3<f32>(0.6) * ndl);
        let body_alpha = clamp(in.color.a, 0.0, 1.0) * (1.0 - fresnel);
        // Premultiplied: the body's light where it covers, the sky's reflection on top.
        let c = body * body_alpha + reflected * fresnel + vec3<f32>(spec * 1.5);
        let a = min(body_alpha + fresnel + spec * 0.5, 1.0);
        out.color = c / max(a, 1e-4);
        out.alpha = a;
    } else {
        out.color = base * (hemi + vec3<f32>(1.0, 0.97, 0.9) * ndl * 0.85) + vec3<f32>(spec * 0.25 * (1.0 - roughness));
        out.alpha = 1.0;
    }
    if (in.tint.w > 1.0) {
        let rim = pow(1.0 - abs(dot(n, v)), 2.0);
        out.color = out.color + vec3<f32>(1.0, 0.7, 0.2) * (0.35 + rim);
        out.alpha = max(out.alpha, 0.6);
    }
    return out;
}

@fragment
fn fs_opaque(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let s = shade(in, front);
    return vec4<f32>(s.color, 1.0);
}

// Premultiplied alpha: the pipeline blends with (One, OneMinusSrcAlpha).
@fragment
fn fs_glass(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let s = shade(in, front);
    return vec4<f32>(s.color * s.alpha, s.alpha);
}

// A glass shard's rim: a dark line, a little of the glass colour in it, mostly opaque. Light
// glass over the dark sky shows by its body; over the light ground and over other glass, by this.
@fragment
fn fs_outline(in: VertexOut) -> @location(0) vec4<f32> {
    let a = 0.85;
    return vec4<f32>(in.color.rgb * in.tint.rgb * 0.06 * a, a);
}
