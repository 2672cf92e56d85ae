//! The renderer inside egui: an [`egui_wgpu::CallbackTrait`] paint callback.
//!
//! During `prepare` the scene is drawn into the viewer's own multisampled target (egui's pass
//! has no depth buffer); during `paint` one triangle copies the resolved image into egui's pass
//! at the callback's rectangle. GPU resources live in egui's callback resources
//! ([`install`] puts them there once), never in the app's model or settings.
//!
//! With `VIEWER_LOG_VIEWPORT=1` in the environment, the viewer prints the 3D view's rectangle
//! in physical pixels whenever it changes (`viewer: 3D view at x=… y=… w=… h=… px`), so a
//! screenshot test can check the scene itself was drawn there and not only egui's panels.

use std::sync::{Arc, Mutex};

use eframe::egui_wgpu::{self, wgpu};

use super::{
    GpuScene, NodeGpu, OrbitCamera, RenderError, RenderTarget, SceneModel, SceneRenderer, checked,
};

/// The blit pipeline into egui's framebuffer.
#[derive(Debug)]
struct Blit {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
}

impl Blit {
    fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat, samples: u32) -> Self {
        let shader = device.create_shader_module(wgpu::include_wgsl!("shaders/blit.wgsl"));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("blit pipeline layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState {
                count: samples.max(1),
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                // The scene texture samples as linear colour: an sRGB framebuffer encodes it
                // on write, a linear one needs the shader to.
                entry_point: Some(if target_format.is_srgb() {
                    "fs_main"
                } else {
                    "fs_encode"
                }),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("blit sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            layout,
            pipeline,
            sampler,
        }
    }

    fn bind(&self, device: &wgpu::Device, target: &RenderTarget) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit bind group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(target.view()),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }
}

/// Why the 3D view stopped drawing its current model, for the window to show (the callback runs
/// inside egui's renderer, out of the UI's reach).
static FAILURE: Mutex<Option<String>> = Mutex::new(None);

/// Sets (or clears, with `None`) the reason the 3D view shows.
pub fn report_failure(reason: Option<String>) {
    *FAILURE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner) = reason;
}

/// Why the 3D view stopped drawing its current model, if it did: a wgpu call the adapter
/// refused. It is cleared when a new model draws.
pub fn failure() -> Option<String> {
    FAILURE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .clone()
}

/// What the callback keeps between frames, in egui's callback resources.
#[derive(Debug)]
pub struct ViewportResources {
    renderer: SceneRenderer,
    blit: Blit,
    target: Option<(RenderTarget, wgpu::BindGroup)>,
    scene: Option<(u64, GpuScene)>,
    /// The first error drawing a model (its id): the view stops drawing that model, says why
    /// once on stderr, and tries again when a new model comes.
    failed: Option<(u64, RenderError)>,
    /// What the target holds: the model, camera and poses last drawn into it. A frame that
    /// would draw the same again only blits it (an idle view, or one waiting for a
    /// simulation, costs egui's pass alone: the browser's software WebGL thanks it).
    drawn: Option<(u64, OrbitCamera, Arc<Vec<NodeGpu>>)>,
    /// Whether to print the view's rectangle when it changes (`VIEWER_LOG_VIEWPORT`), and the
    /// last one printed (`paint` has shared access only).
    log_viewport: Option<Mutex<Option<[u32; 4]>>>,
}

impl ViewportResources {
    /// Draw calls per frame of the uploaded scene (0 before the first frame).
    pub fn draw_calls(&self) -> usize {
        self.scene.as_ref().map_or(0, |(_, s)| s.draw_calls())
    }
}

/// Builds the renderer for `render_state` and stores it in egui's callback resources.
/// `samples` is egui's own multisampling (eframe's `NativeOptions::multisampling`, at least 1).
///
/// # Errors
/// [`RenderError::Unsupported`] when the adapter cannot build the pipelines or draw a first
/// frame (wgpu's reason, on one line): the app shows it in the window and keeps the 2D parts.
pub fn install(render_state: &egui_wgpu::RenderState, samples: u32) -> Result<(), RenderError> {
    let device = &render_state.device;
    let renderer = SceneRenderer::new(device, super::samples_for(&render_state.adapter))?;
    let blit = checked(device, "building the blit pipeline", || {
        Blit::new(device, render_state.target_format, samples)
    })?;
    probe(render_state, &renderer)?;
    let resources = ViewportResources {
        renderer,
        blit,
        target: None,
        scene: None,
        failed: None,
        drawn: None,
        log_viewport: std::env::var_os("VIEWER_LOG_VIEWPORT").map(|_| Mutex::new(None)),
    };
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(resources);
    Ok(())
}

/// Draws one small frame of an empty scene, so that an adapter that builds the pipelines but
/// cannot draw with them is found at start-up, not in the first frame.
fn probe(
    render_state: &egui_wgpu::RenderState,
    renderer: &SceneRenderer,
) -> Result<(), RenderError> {
    let (device, queue) = (&render_state.device, &render_state.queue);
    let scene = renderer.upload(device, queue, &SceneModel::default())?;
    checked(device, "drawing a first frame", || {
        let target = RenderTarget::new(device, [8, 8], renderer.samples());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewer probe frame"),
        });
        renderer.render(
            queue,
            &mut encoder,
            &target,
            &scene,
            &[NodeGpu::new(glam::Vec3::ZERO, glam::Quat::IDENTITY)],
            &OrbitCamera::default(),
        );
        queue.submit([encoder.finish()]);
    })
}

/// One frame of the 3D view: what to draw and from where.
#[derive(Debug, Clone)]
pub struct SceneCallback {
    /// The model; uploaded when `model_id` changes.
    pub model: Arc<SceneModel>,
    /// Identifies `model` (a counter the app bumps on every new model).
    pub model_id: u64,
    /// The pose of every model node this frame.
    pub nodes: Arc<Vec<NodeGpu>>,
    /// The camera.
    pub camera: OrbitCamera,
    /// The callback rectangle's size in physical pixels.
    pub size_px: [u32; 2],
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(r) = resources.get_mut::<ViewportResources>() else {
            return Vec::new();
        };
        if r.failed
            .as_ref()
            .is_some_and(|(id, _)| *id == self.model_id)
        {
            return Vec::new();
        }
        if r.failed.take().is_some() {
            report_failure(None);
        }
        match self.prepare_frame(device, queue, r) {
            Ok(commands) => commands,
            Err(e) => {
                eprintln!("viewer: the 3D view stopped: {e}");
                report_failure(Some(e.to_string()));
                r.failed = Some((self.model_id, e));
                r.target = None;
                r.scene = None;
                Vec::new()
            }
        }
    }

    fn paint(
        &self,
        info: eframe::egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(r) = resources.get::<ViewportResources>() else {
            return;
        };
        if let Some(last) = &r.log_viewport {
            let v = info.viewport_in_pixels();
            let rect = [v.left_px, v.top_px, v.width_px, v.height_px].map(|p| p.max(0) as u32);
            let mut last = last
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            if *last != Some(rect) {
                *last = Some(rect);
                eprintln!(
                    "viewer: 3D view at x={} y={} w={} h={} px",
                    rect[0], rect[1], rect[2], rect[3]
                );
            }
        }
        let Some((_, bind)) = &r.target else { return };
        pass.set_pipeline(&r.blit.pipeline);
        pass.set_bind_group(0, bind, &[]);
        pass.draw(0..3, 0..1);
    }
}

impl SceneCallback {
    /// Uploads the model if it is new, sizes the target, and records the scene pass in a
    /// command buffer of its own (egui submits it before its own pass), so that an error in
    /// it is caught here when the encoder finishes, not by wgpu's panicking default handler.
    fn prepare_frame(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        r: &mut ViewportResources,
    ) -> Result<Vec<wgpu::CommandBuffer>, RenderError> {
        if r.scene.as_ref().is_none_or(|(id, _)| *id != self.model_id) {
            r.scene = None;
            r.drawn = None;
            r.scene = Some((
                self.model_id,
                r.renderer.upload(device, queue, &self.model)?,
            ));
        }
        let size = [self.size_px[0].max(1), self.size_px[1].max(1)];
        if r.target.as_ref().is_none_or(|(t, _)| t.size() != size) {
            let (renderer, blit) = (&r.renderer, &r.blit);
            r.drawn = None;
            r.target = Some(checked(device, "sizing the 3D view", || {
                let target = RenderTarget::new(device, size, renderer.samples());
                let bind = blit.bind(device, &target);
                (target, bind)
            })?);
        }
        let (Some((_, scene)), Some((target, _))) = (&r.scene, &r.target) else {
            return Ok(Vec::new());
        };
        if r.drawn.as_ref().is_some_and(|(id, camera, nodes)| {
            *id == self.model_id && *camera == self.camera && **nodes == *self.nodes
        }) {
            return Ok(Vec::new());
        }
        r.drawn = Some((self.model_id, self.camera, self.nodes.clone()));
        checked(device, "drawing the 3D view", || {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer 3D view"),
            });
            r.renderer.render(
                queue,
                &mut encoder,
                target,
                scene,
                &self.nodes,
                &self.camera,
            );
            vec![encoder.finish()]
        })
    }
}
