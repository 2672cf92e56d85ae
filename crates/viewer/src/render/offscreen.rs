//! Off-screen rendering with the viewer's renderer: contact sheets and image tests.
//!
//! [`Offscreen::new`] picks a GPU adapter without a window (it honours `WGPU_BACKEND`, so
//! `WGPU_BACKEND=vulkan` with Mesa's lavapipe works on a machine with no GPU) and fails with
//! [`RenderError::NoAdapter`] when there is none.

use std::sync::mpsc;
use std::time::Duration;

use eframe::wgpu;
use image::RgbaImage;

use super::{
    GpuScene, NodeGpu, OrbitCamera, RenderError, RenderTarget, SceneModel, SceneRenderer, View,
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
    /// refuses a device.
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
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let renderer = SceneRenderer::new(&device, super::samples_for(&info));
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
    pub fn upload(&self, model: &SceneModel) -> GpuScene {
        self.renderer.upload(&self.device, model)
    }

    /// A render target of `size` pixels.
    pub fn target(&self, size: [u32; 2]) -> RenderTarget {
        RenderTarget::new(&self.device, size, self.renderer.samples())
    }

    /// Renders `scene` posed as `nodes` into `target` and waits for the GPU.
    ///
    /// # Errors
    /// [`RenderError::Readback`] when the GPU does not finish (device lost, timeout).
    pub fn render(
        &self,
        target: &RenderTarget,
        scene: &GpuScene,
        nodes: &[NodeGpu],
        camera: &OrbitCamera,
    ) -> Result<(), RenderError> {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("offscreen frame"),
            });
        self.renderer
            .render(&self.queue, &mut encoder, target, scene, nodes, camera);
        let index = self.queue.submit([encoder.finish()]);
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
    /// [`RenderError::Readback`] when the copy or the mapping fails.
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

/// Renders `frames` equally spaced frames of `doc`'s first animation (its first and last
/// samples included) from the preset `view`, each `tile` = `[width, height]` pixels, and tiles
/// them left to right, top to bottom, at most three per row: the paper's Figs 13–15. `charges`
/// are drawn as markers (centre and radius, m); a ground plane is drawn under the scene.
///
/// A still document (no animation) gives `frames` copies of its rest pose.
///
/// # Errors
/// [`RenderError::NoAdapter`] without a GPU adapter (the `bake --frames` CLI exits 2 with this
/// message), [`RenderError::Invalid`] for `frames` outside 1..=64, a tile side outside
/// 16..=4096 or a document with no nodes, [`RenderError::Readback`] if the GPU fails.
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
        ground: true,
    };
    let model = SceneModel::from_document(doc, &extras);
    let gpu = Offscreen::new()?;
    let scene = gpu.upload(&model);
    let target = gpu.target(tile);
    let times: Vec<f32> = (0..frames).map(|i| frame_time(&model, i, frames)).collect();
    let camera = OrbitCamera::framing(model.motion_bounds(&times), view);
    let columns = frames.min(3) as u32;
    let rows = frames.div_ceil(3) as u32;
    let gap = 4;
    let mut sheet = RgbaImage::from_pixel(
        columns * tile[0] + (columns - 1) * gap,
        rows * tile[1] + (rows - 1) * gap,
        image::Rgba([255, 255, 255, 255]),
    );
    let mut nodes = Vec::new();
    for (i, &t) in times.iter().enumerate() {
        model.pose_at(t, None, &mut nodes);
        let frame = gpu.render_image(&target, &scene, &nodes, &camera)?;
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
