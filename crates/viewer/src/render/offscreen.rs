//! Off-screen rendering with the viewer's renderer: contact sheets and image tests.
//!
//! [`Offscreen::new`] picks a GPU adapter without a window (it honours `WGPU_BACKEND`, so
//! `WGPU_BACKEND=vulkan` with Mesa's lavapipe, or `WGPU_BACKEND=gl` with llvmpipe, works on a
//! machine with no GPU) and fails with [`RenderError::NoAdapter`] when there is none. It asks
//! for WebGL2's limits ([`super::required_limits`]) on every adapter, so a test that passes on
//! Vulkan also proves the renderer fits a GL-only machine.

use std::sync::mpsc;
use std::time::Duration;

use eframe::wgpu;
use image::RgbaImage;

use super::{
    GpuScene, NodeGpu, OrbitCamera, RenderError, RenderTarget, SceneModel, SceneRenderer, View,
    checked, label,
};
use bake::glb;

/// A headless device with the scene renderer.
#[derive(Debug)]
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: SceneRenderer,
    /// The adapter's name and backend, for messages and reports.
    pub adapter: String,
}

impl Offscreen {
    /// Opens the first adapter wgpu offers (software ones included).
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] when no adapter exists, [`RenderError::Device`] when it
    /// refuses a device with WebGL2's limits, [`RenderError::Unsupported`] when it cannot
    /// build the renderer's pipelines.
    pub fn new() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle().with_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("viewer offscreen"),
            required_limits: super::required_limits(&adapter),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(super::one_line(&e.to_string())))?;
        let renderer = SceneRenderer::new(&device, super::samples_for(&adapter))?;
        Ok(Self {
            device,
            queue,
            renderer,
            adapter: format!("{} ({:?})", info.name, info.backend),
        })
    }

    /// Samples per pixel used (1 on software rasterisers, see [`super::samples_for`]).
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }

    /// Uploads `model` for [`Offscreen::render`].
    ///
    /// # Errors
    /// As [`SceneRenderer::upload`]: too many nodes for the device, or a refused buffer.
    pub fn upload(&self, model: &SceneModel) -> Result<GpuScene, RenderError> {
        self.renderer.upload(&self.device, &self.queue, model)
    }

    /// A render target of `size` pixels.
    pub fn target(&self, size: [u32; 2]) -> RenderTarget {
        RenderTarget::new(&self.device, size, self.renderer.samples())
    }

    /// Renders `scene` posed as `nodes` into `target` and waits for the GPU.
    ///
    /// # Errors
    /// [`RenderError::Unsupported`] when wgpu refuses the frame, [`RenderError::Readback`]
    /// when the GPU does not finish (device lost, timeout).
    pub fn render(
        &self,
        target: &RenderTarget,
        scene: &GpuScene,
        nodes: &[NodeGpu],
        camera: &OrbitCamera,
    ) -> Result<(), RenderError> {
        let index = checked(&self.device, "drawing a frame", || {
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("offscreen frame"),
                });
            self.renderer
                .render(&self.queue, &mut encoder, target, scene, nodes, camera);
            self.queue.submit([encoder.finish()])
        })?;
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: Some(Duration::from_secs(60)),
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        Ok(())
    }

    /// Renders like [`Offscreen::render`] and reads the image back.
    ///
    /// # Errors
    /// [`RenderError::Unsupported`] when wgpu refuses the frame or the copy,
    /// [`RenderError::Readback`] when the mapping fails.
    pub fn render_image(
        &self,
        target: &RenderTarget,
        scene: &GpuScene,
        nodes: &[NodeGpu],
        camera: &OrbitCamera,
    ) -> Result<RgbaImage, RenderError> {
        let [w, h] = target.size();
        let row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let (buffer, index) = checked(&self.device, "drawing and reading back a frame", || {
            let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(row * h),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("offscreen frame"),
                });
            self.renderer
                .render(&self.queue, &mut encoder, target, scene, nodes, camera);
            encoder.copy_texture_to_buffer(
                target.texture().as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(row),
                        rows_per_image: None,
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
            let index = self.queue.submit([encoder.finish()]);
            (buffer, index)
        })?;
        let slice = buffer.slice(..);
        let (send, recv) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| drop(send.send(r)));
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: Some(Duration::from_secs(60)),
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        recv.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((w * h * 4) as usize);
        for r in data.chunks_exact(row as usize) {
            pixels.extend_from_slice(&r[..(w * 4) as usize]);
        }
        RgbaImage::from_raw(w, h, pixels)
            .ok_or_else(|| RenderError::Readback("image size mismatch".into()))
    }
}

/// The time of frame `i` of `frames` equally spaced ones, first and last sample included.
fn frame_time(model: &SceneModel, i: usize, frames: usize) -> f32 {
    if frames == 1 {
        0.0
    } else {
        model.duration() * i as f32 / (frames - 1) as f32
    }
}

/// The camera of a contact sheet: the preset `view` fitted to where the moving bodies are at
/// `times` (their centres, the middle 90 %, grown by their median radius), with each
/// charge kept in front of the eye and small. A still scene is framed by its rest bounds.
///
/// Not the rest scene's bounds: those hold the static wall and the charge, metres wider than
/// the pane, and would shrink the shards to specks (the bodies are what moves between tiles).
/// Bodies under the ground plane are left out: the plane hides them (the bake's simulation has
/// no floor, so falling shards pass through it).
pub fn sheet_camera(
    model: &SceneModel,
    times: &[f32],
    charges: &[(glam::Vec3, f32)],
    view: View,
    aspect: f32,
) -> OrbitCamera {
    let moving: Vec<usize> = (0..model.document_nodes)
        .filter(|&i| model.nodes[i].track.is_some() && model.nodes[i].radius > 0.0)
        .collect();
    if moving.is_empty() {
        return OrbitCamera::framing(model.bounds, view);
    }
    let mut radii: Vec<f32> = moving.iter().map(|&i| model.nodes[i].radius).collect();
    radii.sort_by(f32::total_cmp);
    let pad = radii[radii.len() / 2];
    let floor = model.ground.map_or(f32::NEG_INFINITY, |y| y - pad);
    let points: Vec<glam::Vec3> = times
        .iter()
        .flat_map(|&t| moving.iter().map(move |&i| model.node_sphere(i, t).0))
        .filter(|p| p.y >= floor)
        .collect();
    OrbitCamera::fitting(&points, pad, 0.05, charges, view, aspect)
}

/// Renders `frames` equally spaced frames of `doc`'s first animation (its first and last
/// samples included) from the preset `view`, each `tile` = `[width, height]` pixels, and tiles
/// them left to right, top to bottom, at most three per row: the paper's Figs 13–15. The camera
/// follows the moving bodies ([`sheet_camera`]); each tile carries its time (`t = 120.0 ms`)
/// in its top-left corner. `charges` are drawn as markers (centre and radius, m); a ground
/// plane is drawn under the scene.
///
/// A still document (no animation) gives `frames` copies of its rest pose.
///
/// # Errors
/// [`RenderError::NoAdapter`] without a GPU adapter (`bake-gpu --frames` exits 2 with this
/// message), [`RenderError::Invalid`] for `frames` outside 1..=64, a tile side outside
/// 16..=4096 or a document with no nodes, [`RenderError::Unsupported`] when the adapter cannot
/// render, [`RenderError::Readback`] if the GPU fails.
pub fn render_contact_sheet(
    doc: &glb::Document,
    charges: &[([f32; 3], f32)],
    frames: usize,
    view: View,
    tile: [u32; 2],
) -> Result<RgbaImage, RenderError> {
    if !(1..=64).contains(&frames) {
        return Err(RenderError::Invalid(format!(
            "invalid frame count {frames}: expected 1 to 64"
        )));
    }
    if tile.iter().any(|s| !(16..=4096).contains(s)) {
        return Err(RenderError::Invalid(format!(
            "invalid tile size {}x{}: expected sides of 16 to 4096 pixels",
            tile[0], tile[1]
        )));
    }
    if doc.nodes.is_empty() {
        return Err(RenderError::Invalid(
            "the document has no nodes to render".into(),
        ));
    }
    let extras = super::Extras {
        charges: charges
            .iter()
            .map(|&(c, r)| (glam::Vec3::from_array(c), r))
            .collect(),
        // The document's own floor where it has one (a scene with contacts), else a plane.
        ground: !doc.nodes.iter().any(|n| n.name == "ground"),
    };
    let model = SceneModel::from_document(doc, &extras);
    let gpu = Offscreen::new()?;
    let scene = gpu.upload(&model)?;
    let target = gpu.target(tile);
    let times: Vec<f32> = (0..frames).map(|i| frame_time(&model, i, frames)).collect();
    let camera = sheet_camera(&model, &times, &extras.charges, view, target.aspect());
    let columns = frames.min(3) as u32;
    let rows = frames.div_ceil(3) as u32;
    let gap = 4;
    let mut sheet = RgbaImage::from_pixel(
        columns * tile[0] + (columns - 1) * gap,
        rows * tile[1] + (rows - 1) * gap,
        image::Rgba([255, 255, 255, 255]),
    );
    // Font pixels of 1 on small tiles, 2 on the bake's 480 × 360.
    let scale = (tile[0] / 240).clamp(1, 4);
    let mut nodes = Vec::new();
    for (i, &t) in times.iter().enumerate() {
        model.pose_at(t, None, &mut nodes);
        let mut frame = gpu.render_image(&target, &scene, &nodes, &camera)?;
        label::draw(&mut frame, 0, 0, &label::time_label(t), scale);
        let (c, r) = (i as u32 % 3, i as u32 / 3);
        image::imageops::overlay(
            &mut sheet,
            &frame,
            i64::from(c * (tile[0] + gap)),
            i64::from(r * (tile[1] + gap)),
        );
    }
    Ok(sheet)
}

/// The contact-sheet renderer of `bake-gpu --frames`: [`render_contact_sheet`] behind the
/// bake crate's [`SheetRenderer`](bake::sheet::SheetRenderer) hook.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactSheets;

impl bake::sheet::SheetRenderer for ContactSheets {
    fn render(&self, request: &bake::sheet::SheetRequest<'_>) -> Result<RgbaImage, String> {
        render_contact_sheet(
            request.document,
            request.charges,
            request.frames,
            request.view,
            request.tile,
        )
        .map_err(|e| e.to_string())
    }
}
