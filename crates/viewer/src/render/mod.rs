//! The viewer's wgpu renderer: lit, instanced fragments and Fresnel glass.
//!
//! One [`SceneRenderer`] is built from the device (pipelines, layouts); a [`GpuScene`] holds one
//! uploaded [`SceneModel`]; a [`RenderTarget`] is a multisampled colour and depth target of one
//! size. [`SceneRenderer::render`] draws a posed scene into a target with three pipelines:
//! opaque first (depth written), then glass blended on top with premultiplied alpha (depth
//! tested, not written), then the glass outlines (each shard's rim as lines, so shards read
//! against sky and ground alike).
//!
//! The same code renders inside the egui window ([`egui_glue`]: the scene is drawn into its own
//! target during `prepare`, then copied into egui's pass) and off-screen ([`offscreen`]: contact
//! sheets for `bake-gpu --frames`, image tests).
//!
//! # Downlevel: one path for Vulkan, Metal, DX12, GL, GLES and WebGL2
//!
//! The renderer uses only what [`wgpu::Limits::downlevel_webgl2_defaults`] and no
//! [`wgpu::DownlevelFlags`] promise, so the same pipelines run on a GPU and on a GL-only laptop,
//! VM or remote desktop (Mesa llvmpipe through `WGPU_BACKEND=gl` is tested in CI):
//!
//! - node poses and materials live in two `Rgba32Float` textures read with `textureLoad` in the
//!   vertex stage (GL and WebGL2 have no storage buffers there): a node is three texels (a
//!   [`NodeGpu`]: translation and scale, rotation, tint), [`NODES_PER_ROW`] nodes a row; a
//!   material is two texels. One instanced draw per pipeline still covers thousands of shards,
//!   and a node hidden at the time (scale 0: a pane once broken, its shards before) draws
//!   nothing;
//! - textures have no extra view formats (GL has none): the blit into egui's framebuffer encodes
//!   sRGB in the shader when that framebuffer is not sRGB;
//! - every wgpu call that could fail on a small adapter runs inside an error scope
//!   ([`checked`]), so an adapter that cannot render gives a [`RenderError::Unsupported`] with
//!   wgpu's reason instead of wgpu's default handler's panic.
//!
//! Shaders are `.wgsl` files next to this module, loaded with `include_wgsl!`.

use std::fmt;

use eframe::wgpu;
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

pub mod camera;
pub mod egui_glue;
pub mod label;
pub mod model;
pub mod offscreen;

pub use camera::{OrbitCamera, View};
pub use model::{Extras, NodeGpu, SceneModel};

/// Colour format of the scene targets.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// Depth format of the scene targets.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Multisampling of the scene targets on a real GPU.
pub const SAMPLES: u32 = 4;
/// Nodes per row of the node texture (three `Rgba32Float` texels each; `scene.wgsl` knows it).
pub const NODES_PER_ROW: u32 = 512;
/// Materials per row of the material texture (two texels each; `scene.wgsl` knows it).
pub const MATERIALS_PER_ROW: u32 = 256;
const NODE_TEXELS: u32 = 3;
const MATERIAL_TEXELS: u32 = 2;

/// The multisampling to use on `adapter`: [`SAMPLES`] on a GPU, 1 on a software rasteriser
/// (lavapipe, llvmpipe, WARP), where 4× MSAA costs several times the frame time, and 1 where the
/// adapter cannot multisample the colour and depth formats. The environment variable
/// `VIEWER_MSAA` (1 or 4) overrides the choice when the adapter allows it.
pub fn samples_for(adapter: &wgpu::Adapter) -> u32 {
    let msaa_ok = [COLOR_FORMAT, DEPTH_FORMAT].iter().all(|&f| {
        adapter
            .get_texture_format_features(f)
            .flags
            .sample_count_supported(SAMPLES)
    });
    let wanted = match std::env::var("VIEWER_MSAA")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
    {
        Some(n @ (1 | 4)) => n,
        _ if adapter.get_info().device_type == wgpu::DeviceType::Cpu => 1,
        _ => SAMPLES,
    };
    if msaa_ok { wanted } else { 1 }
}

/// The device limits the renderer asks for: WebGL2's, with the adapter's texture sizes (so
/// 4K windows and large contact-sheet tiles still fit). Everything the renderer does must fit
/// these, which is what keeps one path working on GL and GLES adapters.
pub fn required_limits(adapter: &wgpu::Adapter) -> wgpu::Limits {
    wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
}

/// The background colour (linear).
pub const CLEAR: wgpu::Color = wgpu::Color {
    r: 0.09,
    g: 0.10,
    b: 0.12,
    a: 1.0,
};

/// Why rendering could not happen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RenderError {
    /// No GPU adapter (not even a software one such as Mesa lavapipe or llvmpipe) is available.
    NoAdapter(String),
    /// The adapter refused to create a device.
    Device(String),
    /// The adapter cannot do what the renderer needs (wgpu's reason, on one line).
    Unsupported(String),
    /// Reading the image back from the GPU failed.
    Readback(String),
    /// A request the renderer cannot satisfy (empty scene, zero frames, size out of range).
    Invalid(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAdapter(why) => write!(
                f,
                "no GPU adapter found ({why}); install a Vulkan or OpenGL driver, for example Mesa's software ones (`apt-get install mesa-vulkan-drivers` for lavapipe, or `libegl-mesa0 libgl1-mesa-dri` for llvmpipe with WGPU_BACKEND=gl), and retry"
            ),
            Self::Device(why) => write!(f, "the GPU adapter could not create a device: {why}"),
            Self::Unsupported(why) => write!(f, "the GPU adapter cannot render the scene: {why}"),
            Self::Readback(why) => write!(f, "reading the rendered image back failed: {why}"),
            Self::Invalid(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for RenderError {}

/// `text` on one line: wgpu's errors span several ("Validation Error", "Caused by:", ...).
pub(crate) fn one_line(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "Caused by:")
        .collect::<Vec<_>>()
        .join(": ")
}

/// Runs `f` with wgpu's validation and internal errors captured by error scopes instead of
/// reaching the device's uncaptured-error handler (whose default panics), and returns the first
/// one as [`RenderError::Unsupported`], prefixed with `what`.
///
/// # Errors
/// [`RenderError::Unsupported`] when `f` caused a wgpu error.
pub fn checked<T>(
    device: &wgpu::Device,
    what: &str,
    f: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let out = f();
    // Native error scopes resolve at once; the futures only wait on the web.
    let errors = [
        pollster::block_on(validation.pop()),
        pollster::block_on(memory.pop()),
        pollster::block_on(internal.pop()),
    ];
    match errors.into_iter().flatten().next() {
        Some(e) => Err(RenderError::Unsupported(format!(
            "{what}: {}",
            one_line(&e.to_string())
        ))),
        None => Ok(out),
    }
}

/// Per-frame uniforms (std140: 96 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Globals {
    /// World to clip.
    pub view_proj: [[f32; 4]; 4],
    /// Eye position, m.
    pub eye: [f32; 4],
    /// Unit direction towards the key light.
    pub light_dir: [f32; 4],
}

impl Globals {
    /// The uniforms for `camera` at `aspect` (width / height).
    pub fn new(camera: &OrbitCamera, aspect: f32) -> Self {
        let view_proj: Mat4 = camera.view_proj(aspect);
        let light = Vec3::new(0.45, 0.8, 0.55).normalize();
        Self {
            view_proj: view_proj.to_cols_array_2d(),
            eye: camera.eye().extend(1.0).to_array(),
            light_dir: light.extend(0.0).to_array(),
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct MaterialGpu {
    color: [f32; 4],
    params: [f32; 4],
}

/// The pipelines and layouts, built once per device.
#[derive(Debug)]
pub struct SceneRenderer {
    samples: u32,
    /// The device's largest texture side, which bounds targets and the node texture.
    max_texture_side: u32,
    layout: wgpu::BindGroupLayout,
    opaque: wgpu::RenderPipeline,
    glass: wgpu::RenderPipeline,
    outline: wgpu::RenderPipeline,
}

/// One scene uploaded to the GPU.
#[derive(Debug)]
pub struct GpuScene {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    instances: wgpu::Buffer,
    globals: wgpu::Buffer,
    nodes: wgpu::Texture,
    node_capacity: usize,
    materials: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    opaque: Vec<model::DrawBatch>,
    glass: Vec<model::DrawBatch>,
    outlines: Vec<model::DrawBatch>,
}

/// A multisampled colour + depth target and its resolved colour texture.
#[derive(Debug)]
pub struct RenderTarget {
    size: [u32; 2],
    /// The multisampled colour target (`None` without multisampling).
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
}

impl RenderTarget {
    /// A target of `size` pixels (each side clamped to 1 and the device's largest texture
    /// side) with `samples` (1 or 4) samples per pixel; it must match the renderer's
    /// ([`SceneRenderer::samples`]).
    pub fn new(device: &wgpu::Device, size: [u32; 2], samples: u32) -> Self {
        let max = device.limits().max_texture_dimension_2d.max(1);
        let size = [size[0].clamp(1, max), size[1].clamp(1, max)];
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        // No extra view formats: GL has none (`DownlevelFlags::VIEW_FORMATS`).
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let samples = samples.max(1);
        let msaa = (samples > 1).then(|| {
            texture(
                "scene msaa colour",
                COLOR_FORMAT,
                samples,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&Default::default())
        });
        let depth = texture(
            "scene depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let resolved = texture(
            "scene colour",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            size,
            msaa,
            depth: depth.create_view(&Default::default()),
            resolved,
            resolved_view,
        }
    }

    /// Size in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The resolved (single-sample) colour texture.
    pub fn texture(&self) -> &wgpu::Texture {
        &self.resolved
    }

    /// The resolved colour texture's view (sampling it gives linear colours).
    pub fn view(&self) -> &wgpu::TextureView {
        &self.resolved_view
    }

    /// Width / height.
    pub fn aspect(&self) -> f32 {
        self.size[0] as f32 / self.size[1] as f32
    }
}

/// A `Rgba32Float` data texture of `per_row` records of `texels` texels each, with room for
/// `records` records, read with `textureLoad` only.
fn data_texture(
    device: &wgpu::Device,
    label: &str,
    records: usize,
    per_row: u32,
    texels: u32,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: per_row * texels,
            height: (records.max(1) as u32).div_ceil(per_row),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

/// Writes `records` (each `texels` × 16 bytes) into `texture` from its first record on: whole
/// rows in one copy, the last partial row in another.
fn write_records(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    bytes: &[u8],
    records: usize,
    per_row: u32,
    texels: u32,
) {
    let record_bytes = (texels * 16) as usize;
    let row_bytes = record_bytes * per_row as usize;
    let full_rows = records / per_row as usize;
    let rest = records % per_row as usize;
    let write = |y: usize, width_records: usize, rows: usize, data: &[u8]| {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: 0,
                    y: y as u32,
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some((width_records * record_bytes) as u32),
                rows_per_image: Some(rows as u32),
            },
            wgpu::Extent3d {
                width: width_records as u32 * texels,
                height: rows as u32,
                depth_or_array_layers: 1,
            },
        );
    };
    if full_rows > 0 {
        write(
            0,
            per_row as usize,
            full_rows,
            &bytes[..full_rows * row_bytes],
        );
    }
    if rest > 0 {
        let start = full_rows * row_bytes;
        write(
            full_rows,
            rest,
            1,
            &bytes[start..start + rest * record_bytes],
        );
    }
}

impl SceneRenderer {
    /// Builds the pipelines for `device`, drawing with `samples` (1 or 4) samples per pixel
    /// (see [`samples_for`]).
    ///
    /// # Errors
    /// [`RenderError::Unsupported`] when the device cannot build them (wgpu's reason).
    pub fn new(device: &wgpu::Device, samples: u32) -> Result<Self, RenderError> {
        checked(device, "building the scene pipelines", || {
            Self::build(device, samples)
        })
    }

    fn build(device: &wgpu::Device, samples: u32) -> Self {
        let samples = samples.max(1);
        let shader = device.create_shader_module(wgpu::include_wgsl!("shaders/scene.wgsl"));
        // Read with textureLoad in the vertex stage: no sampler, no filtering.
        let data = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene bind group layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                data(1),
                data(2),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let vertex_attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Uint32, 3 => Uint32];
        let instance_attributes = wgpu::vertex_attr_array![4 => Uint32];
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<model::GpuVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vertex_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: 4,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attributes,
            }),
        ];
        let pipeline = |label, entry, blend, depth_write, topology| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                // No culling: shard and imported meshes may wind either way; the shader flips
                // back-facing normals.
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..Default::default()
                },
                // LessEqual: an outline lies exactly on its shard's edges.
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let triangles = wgpu::PrimitiveTopology::TriangleList;
        let opaque = pipeline("scene opaque", "fs_opaque", None, true, triangles);
        let blend = Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING);
        let glass = pipeline("scene glass", "fs_glass", blend, false, triangles);
        let outline = pipeline(
            "scene glass outline",
            "fs_outline",
            blend,
            false,
            wgpu::PrimitiveTopology::LineList,
        );
        Self {
            samples,
            max_texture_side: device.limits().max_texture_dimension_2d,
            layout,
            opaque,
            glass,
            outline,
        }
    }

    /// The most nodes a scene may have on this device (the node texture's rows are bounded by
    /// the largest texture side: 2048 rows, a million nodes, on WebGL2).
    pub fn max_nodes(&self) -> usize {
        self.max_texture_side as usize * NODES_PER_ROW as usize
    }

    /// Uploads `model`.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] when the model has more nodes or materials than the device's
    /// textures hold ([`SceneRenderer::max_nodes`]); [`RenderError::Unsupported`] when the
    /// device refuses a buffer or texture.
    pub fn upload(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &SceneModel,
    ) -> Result<GpuScene, RenderError> {
        if model.nodes.len() > self.max_nodes() {
            return Err(RenderError::Invalid(format!(
                "the scene has {} nodes; this GPU adapter draws at most {}",
                model.nodes.len(),
                self.max_nodes()
            )));
        }
        let max_materials = self.max_texture_side as usize * MATERIALS_PER_ROW as usize;
        if model.materials.len() > max_materials {
            return Err(RenderError::Invalid(format!(
                "the scene has {} materials; this GPU adapter draws at most {max_materials}",
                model.materials.len()
            )));
        }
        checked(device, "uploading the scene", || {
            self.upload_unchecked(device, queue, model)
        })
    }

    fn upload_unchecked(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        model: &SceneModel,
    ) -> GpuScene {
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        // Empty buffers are not bindable: pad every buffer to at least one element.
        let vertices = if model.vertices.is_empty() {
            vec![bytemuck::Zeroable::zeroed()]
        } else {
            model.vertices.clone()
        };
        let indices = if model.indices.is_empty() {
            vec![0u32]
        } else {
            model.indices.clone()
        };
        let instances = if model.instances.is_empty() {
            vec![0u32]
        } else {
            model.instances.clone()
        };
        let mut materials: Vec<MaterialGpu> = model
            .materials
            .iter()
            .map(|m| {
                let kind = match m.shading {
                    model::Shading::Opaque => 0.0,
                    model::Shading::Glass => 1.0,
                    model::Shading::Ground => 2.0,
                    model::Shading::Emissive => 3.0,
                };
                MaterialGpu {
                    color: m.color,
                    params: [m.roughness, kind, 0.0, 0.0],
                }
            })
            .collect();
        if materials.is_empty() {
            materials.push(MaterialGpu {
                color: [1.0; 4],
                params: [0.5, 0.0, 0.0, 0.0],
            });
        }
        let vertices = init(
            "scene vertices",
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        );
        let indices = init(
            "scene indices",
            bytemuck::cast_slice(&indices),
            wgpu::BufferUsages::INDEX,
        );
        let instances = init(
            "scene instances",
            bytemuck::cast_slice(&instances),
            wgpu::BufferUsages::VERTEX,
        );
        let material_texture = data_texture(
            device,
            "scene materials",
            materials.len(),
            MATERIALS_PER_ROW,
            MATERIAL_TEXELS,
        );
        write_records(
            queue,
            &material_texture,
            bytemuck::cast_slice(&materials),
            materials.len(),
            MATERIALS_PER_ROW,
            MATERIAL_TEXELS,
        );
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let node_capacity = model.nodes.len().max(1);
        let nodes = data_texture(
            device,
            "scene nodes",
            node_capacity,
            NODES_PER_ROW,
            NODE_TEXELS,
        );
        let view = |t: &wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        let (node_view, material_view) = (view(&nodes), view(&material_texture));
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&node_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&material_view),
                },
            ],
        });
        GpuScene {
            vertices,
            indices,
            instances,
            globals,
            nodes,
            node_capacity,
            materials: material_texture,
            bind_group,
            opaque: model.opaque.clone(),
            glass: model.glass.clone(),
            outlines: model.outlines.clone(),
        }
    }

    /// Draws `scene` posed as `nodes` (one per model node) from `camera` into `target`,
    /// clearing it first.
    pub fn render(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        scene: &GpuScene,
        nodes: &[NodeGpu],
        camera: &OrbitCamera,
    ) {
        queue.write_buffer(
            &scene.globals,
            0,
            bytemuck::bytes_of(&Globals::new(camera, target.aspect())),
        );
        let n = nodes.len().min(scene.node_capacity);
        if n > 0 {
            write_records(
                queue,
                &scene.nodes,
                bytemuck::cast_slice(&nodes[..n]),
                n,
                NODES_PER_ROW,
                NODE_TEXELS,
            );
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target.msaa.as_ref().unwrap_or(&target.resolved_view),
                depth_slice: None,
                resolve_target: target.msaa.is_some().then_some(&target.resolved_view),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(CLEAR),
                    store: if target.msaa.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &scene.bind_group, &[]);
        pass.set_vertex_buffer(0, scene.vertices.slice(..));
        pass.set_vertex_buffer(1, scene.instances.slice(..));
        pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        // Opaque first (depth written), then glass blended over it, then the glass outlines
        // over both (depth tested against the opaque scene only: glass writes no depth).
        for (pipeline, batches) in [
            (&self.opaque, &scene.opaque),
            (&self.glass, &scene.glass),
            (&self.outline, &scene.outlines),
        ] {
            pass.set_pipeline(pipeline);
            for b in batches {
                pass.draw_indexed(b.indices.clone(), 0, b.instances.clone());
            }
        }
    }
}

impl SceneRenderer {
    /// Samples per pixel of the pipelines (targets must match).
    pub fn samples(&self) -> u32 {
        self.samples
    }
}

impl GpuScene {
    /// Number of draw calls per frame.
    pub fn draw_calls(&self) -> usize {
        self.opaque.len() + self.glass.len() + self.outlines.len()
    }

    /// Bytes of vertex, index, node and material data on the GPU.
    pub fn bytes(&self) -> u64 {
        let texture = |t: &wgpu::Texture| u64::from(t.width() * t.height()) * 16;
        self.vertices.size()
            + self.indices.size()
            + self.instances.size()
            + texture(&self.materials)
            + texture(&self.nodes)
    }
}
