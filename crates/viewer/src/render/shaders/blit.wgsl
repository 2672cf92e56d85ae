// Copies the scene's resolved colour target into egui's render pass (one full-viewport triangle).
//
// The scene target is sRGB, so sampling it gives linear colours. `fs_main` writes them to an
// sRGB framebuffer (the hardware encodes); `fs_encode` encodes sRGB itself for a linear
// (non-sRGB) framebuffer. No second view format of the scene texture is needed, which GL lacks.

@group(0) @binding(0) var scene_color: texture_2d<f32>;
@group(0) @binding(1) var scene_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VertexOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: VertexOut;
    out.clip = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return textureSample(scene_color, scene_sampler, in.uv);
}

// The sRGB transfer function (IEC 61966-2-1), linear to encoded.
fn encode_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_encode(in: VertexOut) -> @location(0) vec4<f32> {
    let c = textureSample(scene_color, scene_sampler, in.uv);
    return vec4<f32>(encode_srgb(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0))), c.a);
}
