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

/// The camera of a contact-sheet tile or a clip frame at time `t`: the preset `view`, turned
/// to the direction the fragments fly in (`flight`, [`bake::sheet::Motion::flight`]), fitted
/// to where the moving bodies are at `t` (their centres, the middle 90 %, grown by their
/// median radius), with each charge kept in front of the eye and small. Each tile gets its
/// own: the pane and its shards fill the first tiles, the cloud the middle ones, the pile the
/// last. A still scene is framed by its rest bounds.
///
/// Not the rest scene's bounds: those hold the static wall and the charge, metres wider than
/// the pane, and would shrink the shards to specks (the bodies are what moves between tiles).
/// Bodies under the ground plane are left out: the plane hides them.
pub fn sheet_camera(
    model: &SceneModel,
    t: f32,
    charges: &[(glam::Vec3, f32)],
    view: View,
    flight: [f32; 2],
    aspect: f32,
) -> OrbitCamera {
    let moving: Vec<usize> = (0..model.document_nodes)
        .filter(|&i| model.nodes[i].track.is_some() && model.nodes[i].radius > 0.0)
        .collect();
    if moving.is_empty() {
        return OrbitCamera::framing_along(model.bounds, view, flight);
    }
    let mut radii: Vec<f32> = moving.iter().map(|&i| model.nodes[i].radius).collect();
    radii.sort_by(f32::total_cmp);
    let pad = radii[radii.len() / 2];
    let floor = model.ground.map_or(f32::NEG_INFINITY, |y| y - pad);
    let points: Vec<glam::Vec3> = moving
        .iter()
        .map(|&i| model.node_sphere(i, t).0)
        .filter(|p| p.y >= floor)
        .collect();
    OrbitCamera::fitting_along(&points, pad, 0.05, charges, view, flight, aspect)
}

/// Checks a sheet's or a clip's request and builds its model.
fn prepare(
    doc: &glb::Document,
    charges: &[([f32; 3], f32)],
    times: &[f32],
    size: [u32; 2],
    most: usize,
) -> Result<(SceneModel, super::Extras), RenderError> {
    if !(1..=most).contains(&times.len()) {
        return Err(RenderError::Invalid(format!(
            "invalid frame count {}: expected 1 to {most}",
            times.len()
        )));
    }
    if let Some(t) = times.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        return Err(RenderError::Invalid(format!(
            "invalid frame time {t}: expected a time of 0 s or more"
        )));
    }
    if size.iter().any(|s| !(16..=4096).contains(s)) {
        return Err(RenderError::Invalid(format!(
            "invalid tile size {}x{}: expected sides of 16 to 4096 pixels",
            size[0], size[1]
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
    Ok((SceneModel::from_document(doc, &extras), extras))
}

/// Renders `doc`'s first animation at each of `times` (s; between samples the poses are
/// interpolated as a glTF player does) from the preset `view`, one `tile` = `[width,
/// height]` image each, with no labels. Each tile has its own camera ([`sheet_camera`]).
///
/// # Errors
/// As [`render_contact_sheet`].
pub fn render_tiles(
    doc: &glb::Document,
    charges: &[([f32; 3], f32)],
    times: &[f32],
    view: View,
    tile: [u32; 2],
) -> Result<Vec<RgbaImage>, RenderError> {
    let (model, extras) = prepare(doc, charges, times, tile, 64)?;
    let flight = bake::sheet::Motion::of(doc).flight;
    let gpu = Offscreen::new()?;
    let scene = gpu.upload(&model)?;
    let target = gpu.target(tile);
    let mut nodes = Vec::new();
    times
        .iter()
        .map(|&t| {
            let camera = sheet_camera(&model, t, &extras.charges, view, flight, target.aspect());
            model.pose_at(t, None, &mut nodes);
            gpu.render_image(&target, &scene, &nodes, &camera)
        })
        .collect()
}

/// Renders `doc` at `times` (1 to 64 of them, s; [`bake::sheet::sheet_times`] chooses them by
/// the motion) from the preset `view`, each `tile` = `[width, height]` pixels, and tiles them
/// left to right, top to bottom, at most three per row: the paper's Figs 13–15. Each tile has
/// its own camera, fitted to the moving bodies at its time ([`sheet_camera`]), and carries its
/// time (`t = 120.0 ms`) in its top-left corner. `charges` are drawn as markers (centre and
/// radius, m); a ground plane is drawn under the scene.
///
/// A still document (no animation) gives copies of its rest pose.
///
/// # Errors
/// [`RenderError::NoAdapter`] without a GPU adapter (`bake-gpu --frames` exits 2 with this
/// message), [`RenderError::Invalid`] for a number of times outside 1..=64, a negative or
/// non-finite time, a tile side outside 16..=4096 or a document with no nodes,
/// [`RenderError::Unsupported`] when the adapter cannot render, [`RenderError::Readback`] if
/// the GPU fails.
pub fn render_contact_sheet(
    doc: &glb::Document,
    charges: &[([f32; 3], f32)],
    times: &[f32],
    view: View,
    tile: [u32; 2],
) -> Result<RgbaImage, RenderError> {
    let tiles = render_tiles(doc, charges, times, view, tile)?;
    let frames = tiles.len();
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
    for (i, (mut frame, &t)) in tiles.into_iter().zip(times).enumerate() {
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

/// Frames either side of a clip frame whose cameras are averaged into its own: the fitted
/// camera follows the cloud, and the average keeps it from jittering.
const CLIP_SMOOTHING: usize = 6;

/// Renders `doc` at `times` (1 to 1000 of them, s; [`bake::sheet::clip_times`] time-warps
/// them) from `view` as an animated GIF of `size` pixels at [`bake::sheet::CLIP_FPS`] frames a
/// second, looping, each frame labelled with its time and, where it is slowed down, its speed
/// (`x1/40`). The camera is fitted to the moving bodies frame by frame ([`sheet_camera`]) and
/// smoothed over a quarter of a second of frames. Each frame is quantised to its own 256
/// colours (NeuQuant); the pixels that did not change since the frame before are left
/// transparent, so still stretches cost little. The same document, times and adapter give the
/// same bytes.
///
/// # Errors
/// As [`render_contact_sheet`] (1 to 1000 times), and [`RenderError::Readback`] if the GIF
/// cannot be encoded.
pub fn render_clip(
    doc: &glb::Document,
    charges: &[([f32; 3], f32)],
    times: &[f32],
    view: View,
    size: [u32; 2],
) -> Result<Vec<u8>, RenderError> {
    let (model, extras) = prepare(doc, charges, times, size, 1000)?;
    let flight = bake::sheet::Motion::of(doc).flight;
    let gpu = Offscreen::new()?;
    let scene = gpu.upload(&model)?;
    let target = gpu.target(size);
    let fitted: Vec<OrbitCamera> = times
        .iter()
        .map(|&t| sheet_camera(&model, t, &extras.charges, view, flight, target.aspect()))
        .collect();
    let encode = |e: gif::EncodingError| RenderError::Readback(format!("GIF: {e}"));
    let [w, h] = size;
    let (gw, gh) = (
        u16::try_from(w).map_err(|_| RenderError::Invalid(format!("clip width {w} over 65535")))?,
        u16::try_from(h)
            .map_err(|_| RenderError::Invalid(format!("clip height {h} over 65535")))?,
    );
    let mut bytes = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut bytes, gw, gh, &[]).map_err(encode)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(encode)?;
        let scale = (w / 320).clamp(1, 4);
        let mut nodes = Vec::new();
        let mut previous: Option<RgbaImage> = None;
        let delay = (100.0 / bake::sheet::CLIP_FPS).round() as u16;
        for (i, &t) in times.iter().enumerate() {
            let near = &fitted
                [i.saturating_sub(CLIP_SMOOTHING)..(i + CLIP_SMOOTHING + 1).min(fitted.len())];
            let mut camera = fitted[i];
            let n = near.len() as f32;
            camera.target = (near
                .iter()
                .map(|c| glam::Vec3::from_array(c.target))
                .sum::<glam::Vec3>()
                / n)
                .to_array();
            camera.distance = (near.iter().map(|c| c.distance.ln()).sum::<f32>() / n).exp();
            model.pose_at(t, None, &mut nodes);
            let mut frame = gpu.render_image(&target, &scene, &nodes, &camera)?;
            let step = times.get(i + 1).map_or(0.0, |&u| u - t) * bake::sheet::CLIP_FPS;
            let mut text = label::time_label(t);
            if step > 0.0 && step < 0.95 {
                text += &format!("  x1/{}", (1.0 / step).round());
            }
            label::draw(&mut frame, 0, 0, &text, scale);
            let mut pixels = frame.clone().into_raw();
            if let Some(prev) = &previous {
                for (p, q) in pixels
                    .chunks_exact_mut(4)
                    .zip(prev.as_raw().chunks_exact(4))
                {
                    if p == q {
                        p[3] = 0;
                    }
                }
            }
            let mut gif_frame = gif::Frame::from_rgba_speed(gw, gh, &mut pixels, 10);
            gif_frame.delay = delay;
            gif_frame.dispose = gif::DisposalMethod::Keep;
            encoder.write_frame(&gif_frame).map_err(encode)?;
            previous = Some(frame);
        }
    }
    Ok(bytes)
}

/// The contact-sheet and clip renderer of `bake-gpu --frames` and `--clip`:
/// [`render_contact_sheet`] and [`render_clip`] behind the
/// bake crate's [`SheetRenderer`](bake::sheet::SheetRenderer) hook.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactSheets;

impl bake::sheet::SheetRenderer for ContactSheets {
    fn render(&self, request: &bake::sheet::SheetRequest<'_>) -> Result<RgbaImage, String> {
        render_contact_sheet(
            request.document,
            request.charges,
            request.times,
            request.view,
            request.tile,
        )
        .map_err(|e| e.to_string())
    }

    fn clip(&self, request: &bake::sheet::ClipRequest<'_>) -> Result<Vec<u8>, String> {
        render_clip(
            request.document,
            request.charges,
            request.times,
            request.view,
            request.size,
        )
        .map_err(|e| e.to_string())
    }
}
