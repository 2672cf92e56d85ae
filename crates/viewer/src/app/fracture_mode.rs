//! Fracture mode: grow a crack pattern in a pane, watch it grow round by round, tune it.
//!
//! With the blast load on ([`super::pattern::BlastLoadSettings`]) the pane view also shows the
//! pane's stress field: the **σ1 directions** overlay, a short tick through each point of a
//! coarse regular grid (about 20 along the longer side) along the direction of the largest
//! principal stress σ1 there, its length in proportion to σ1 over the largest σ1 of the ticks
//! and its colour σ1 on a blue (low) – amber – red (high) ramp; cracks run across the ticks.
//! A legend in the pane's upper right corner gives the peak σ1 in MPa and the pane's dynamic
//! load factor, with the ramp from 0 to the largest σ1 of the ticks; a small cross marks the
//! point the charge faces. When the pane holds (its peak σ1 stays below the glass's breaking
//! stress) the view is the whole pane with the label "the pane holds: peak σ1 … MPa < 45 MPa".

use std::sync::Arc;

use eframe::egui::{self, Color32, Pos2, Rect, Sense, Stroke, Vec2};
use glam::DVec2;

use super::pattern::{LoadView, PatternSettings, PatternView, sigma_ramp};
use super::worker::Worker;

/// Playback of the growth: display time in rounds (continuous).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    /// Display time, rounds.
    pub t: f64,
    /// Whether time advances.
    pub playing: bool,
}

/// The Fracture mode's state (model, not settings: nothing here is persisted).
#[derive(Debug)]
pub struct FractureMode {
    worker: Option<Worker<PatternSettings, Result<PatternView, String>>>,
    /// The newest grown pattern.
    pub pattern: Option<Arc<PatternView>>,
    /// Id of the request that produced [`Self::pattern`].
    pub pattern_id: u64,
    /// The settings last sent for growth.
    requested: Option<PatternSettings>,
    /// Growth playback.
    pub playback: Playback,
    /// The last growth error, shown over the pane.
    pub error: Option<String>,
}

impl Default for FractureMode {
    fn default() -> Self {
        Self {
            worker: None,
            pattern: None,
            pattern_id: 0,
            requested: None,
            playback: Playback {
                t: f64::INFINITY,
                playing: false,
            },
            error: None,
        }
    }
}

/// A light, distinct tint for fragment `i` (golden-ratio hues), like the paper's figures.
pub fn fragment_color(i: usize, alpha: f32) -> Color32 {
    let h = (i as f32 * 0.618_034).fract();
    let c = egui::ecolor::Hsva::new(h, 0.35, 0.95, alpha);
    Color32::from(c)
}

impl FractureMode {
    /// Whether a growth is running in the background.
    pub fn busy(&self) -> bool {
        self.worker.as_ref().is_some_and(Worker::busy)
    }

    /// Sends `settings` for growth unless they are what was last sent.
    pub fn request(&mut self, ctx: &egui::Context, settings: &PatternSettings) {
        if self.requested.as_ref() == Some(settings) {
            return;
        }
        let worker = self.worker.get_or_insert_with(|| {
            let ctx = ctx.clone();
            Worker::spawn(
                "crack growth",
                |s: PatternSettings| PatternView::grow(&s),
                move || ctx.request_repaint(),
            )
        });
        worker.request(settings.clone());
        self.requested = Some(settings.clone());
    }

    /// Takes a finished growth, if any. Returns a status message.
    pub fn poll(&mut self) -> Option<String> {
        let (id, result) = self.worker.as_mut()?.poll()?;
        match result {
            Ok(p) => {
                let finished = self
                    .pattern
                    .as_ref()
                    .is_none_or(|old| self.playback.t >= old.end_time());
                if finished {
                    self.playback.t = p.end_time();
                }
                let msg = match p.load.as_ref().and_then(LoadView::holds_label) {
                    Some(holds) => holds,
                    None => format!(
                        "grew {} fragments, {} crack edges in {:.1} ms",
                        p.fragments.len(),
                        p.cracks.len(),
                        p.growth_time.as_secs_f64() * 1e3
                    ),
                };
                self.pattern = Some(Arc::new(p));
                self.pattern_id = id;
                self.error = None;
                Some(msg)
            }
            Err(e) => {
                self.pattern_id = id;
                self.error = Some(e.clone());
                Some(format!("growth failed: {e}"))
            }
        }
    }

    /// Advances playback by `dt` seconds at `speed` rounds per second.
    pub fn advance(&mut self, dt: f64, speed: f64) {
        let Some(p) = &self.pattern else { return };
        if self.playback.playing {
            self.playback.t = (self.playback.t + dt * speed).min(p.end_time());
            if self.playback.t >= p.end_time() {
                self.playback.playing = false;
            }
        }
    }

    /// Restarts the growth animation from round 0 and plays it.
    pub fn replay(&mut self) {
        self.playback = Playback {
            t: 0.0,
            playing: true,
        };
    }

    /// Toggles play and pause (restarting when at the end).
    pub fn toggle_play(&mut self) {
        let end = self.pattern.as_ref().map_or(0.0, |p| p.end_time());
        if self.playback.playing {
            self.playback.playing = false;
        } else {
            if self.playback.t >= end {
                self.playback.t = 0.0;
            }
            self.playback.playing = true;
        }
    }

    /// Steps one round forward and pauses.
    pub fn step(&mut self) {
        let end = self.pattern.as_ref().map_or(0.0, |p| p.end_time());
        let t = if self.playback.t >= end {
            0.0
        } else {
            self.playback.t
        };
        self.playback = Playback {
            t: (t.floor() + 1.0).min(end),
            playing: false,
        };
    }

    /// Draws the pane and handles clicks; returns an origin (pane metres) if one was clicked.
    /// `directions` shows the σ1-directions overlay of a loaded pane.
    pub fn pane_ui(
        &mut self,
        ui: &mut egui::Ui,
        settings: &PatternSettings,
        directions: bool,
    ) -> Option<[f64; 2]> {
        let avail = ui.available_size();
        let (response, painter) = ui.allocate_painter(avail, Sense::click());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Crack pane"));
        let response = response.on_hover_text("Click to add a crack origin");
        let (w, h) = (settings.width, settings.height);
        let margin = 16.0;
        let scale = ((avail.x - 2.0 * margin) as f64 / w)
            .min((avail.y - 2.0 * margin) as f64 / h)
            .max(1e-6);
        let size = Vec2::new((w * scale) as f32, (h * scale) as f32);
        let pane = Rect::from_center_size(response.rect.center(), size);
        let to_screen = |p: DVec2| {
            Pos2::new(
                pane.left() + (p.x * scale) as f32,
                pane.bottom() - (p.y * scale) as f32,
            )
        };
        painter.rect_filled(pane, 0.0, Color32::from_gray(250));
        let t = self.playback.t;
        if let Some(p) = &self.pattern {
            let mut mesh = egui::Mesh::default();
            for (i, f) in p.fragments.iter().enumerate() {
                let alpha = PatternView::fragment_alpha_at(f, t);
                if alpha <= 0.0 {
                    continue;
                }
                let color = fragment_color(i, alpha);
                let base = mesh.vertices.len() as u32;
                for &q in &f.polygon {
                    mesh.colored_vertex(to_screen(q), color);
                }
                for tri in &f.triangles {
                    mesh.add_triangle(base + tri[0], base + tri[1], base + tri[2]);
                }
            }
            painter.add(egui::Shape::mesh(mesh));
            let stroke = Stroke::new(1.2, Color32::from_rgb(30, 34, 40));
            let shapes: Vec<egui::Shape> = p
                .cracks
                .iter()
                .filter_map(|c| {
                    p.crack_end_at(c, t).map(|end| {
                        egui::Shape::line_segment([to_screen(c.a), to_screen(end)], stroke)
                    })
                })
                .collect();
            painter.extend(shapes);
            if let Some(load) = &p.load {
                if directions {
                    painter.extend(stress_ticks(load, to_screen));
                }
                let c = to_screen(load.charge_at);
                if pane.expand(4.0).contains(c) {
                    let stroke = Stroke::new(1.5, Color32::from_rgb(120, 20, 90));
                    for d in [Vec2::new(5.0, 5.0), Vec2::new(5.0, -5.0)] {
                        painter.line_segment([c - d, c + d], stroke);
                    }
                }
            }
        }
        painter.rect_stroke(
            pane,
            0.0,
            Stroke::new(2.0, Color32::from_gray(90)),
            egui::StrokeKind::Outside,
        );
        let blast_origins = settings.load.enabled && settings.load.crack_length_from_blast;
        let origins: Vec<DVec2> = if blast_origins {
            // The blast decides the origin: the pattern's own (none when the pane holds).
            self.pattern
                .as_ref()
                .map(|p| p.origins.clone())
                .unwrap_or_default()
        } else if settings.origins.is_empty() {
            vec![DVec2::new(w * 0.5, h * 0.5)]
        } else {
            settings
                .origins
                .iter()
                .map(|&[x, y]| DVec2::new(x, y))
                .collect()
        };
        for o in origins {
            painter.circle_stroke(
                to_screen(o),
                5.0,
                Stroke::new(2.0, Color32::from_rgb(220, 60, 40)),
            );
        }
        if let Some(load) = self.pattern.as_ref().and_then(|p| p.load.as_ref()) {
            load_labels(ui, pane, load, directions);
        }
        if let Some(e) = &self.error {
            painter.text(
                pane.center(),
                egui::Align2::CENTER_CENTER,
                e,
                egui::FontId::proportional(14.0),
                Color32::from_rgb(200, 30, 30),
            );
        }
        if self.busy() {
            painter.text(
                pane.left_top() + Vec2::new(6.0, 6.0),
                egui::Align2::LEFT_TOP,
                "growing…",
                egui::FontId::proportional(13.0),
                Color32::from_gray(60),
            );
        }
        let click = response
            .clicked()
            .then(|| response.interact_pointer_pos())
            .flatten()?;
        if !pane.contains(click) {
            return None;
        }
        let x = f64::from(click.x - pane.left()) / scale;
        let y = f64::from(pane.bottom() - click.y) / scale;
        // Strictly inside, as the fracture crate requires.
        let eps = 1e-6 * w.max(h);
        Some([x.clamp(eps, w - eps), y.clamp(eps, h - eps)])
    }
}

/// The σ1-directions ticks of `load`, in screen space through `to_screen`.
fn stress_ticks(load: &LoadView, to_screen: impl Fn(DVec2) -> Pos2) -> Vec<egui::Shape> {
    let overlay = &load.overlay;
    overlay
        .ticks
        .iter()
        .filter(|t| t.length > 0.0)
        .map(|t| {
            let [r, g, b] = sigma_ramp(t.sigma1 / overlay.max_sigma1);
            let [a, b_end] = t.ends();
            egui::Shape::line_segment(
                [to_screen(a), to_screen(b_end)],
                Stroke::new(1.8, Color32::from_rgba_unmultiplied(r, g, b, 230)),
            )
        })
        .collect()
}

/// The loaded pane's labels over `pane`: the legend (upper right) and, when it holds, the
/// label saying so (centre). Widgets, so that assistive technology (and tests) read them.
fn load_labels(ui: &mut egui::Ui, pane: Rect, load: &LoadView, directions: bool) {
    let ink = Color32::from_gray(30);
    let backdrop = Color32::from_rgba_unmultiplied(255, 255, 255, 225);
    let legend = Rect::from_min_max(
        pane.left_top() + Vec2::new(6.0, 6.0),
        pane.right_top() + Vec2::new(-6.0, 120.0),
    );
    ui.scope_builder(
        egui::UiBuilder::new()
            .max_rect(legend)
            .layout(egui::Layout::top_down(egui::Align::Max)),
        |ui| {
            egui::Frame::new()
                .fill(backdrop)
                .inner_margin(6.0)
                .corner_radius(4.0)
                .show(ui, |ui| {
                    ui.add(
                        egui::Label::new(egui::RichText::new(load.legend()).color(ink).small())
                            .selectable(false),
                    );
                    if directions {
                        // The ramp: "σ1: 0", the colours, the largest σ1 of the ticks.
                        let (row, _) =
                            ui.allocate_exact_size(Vec2::new(210.0, 12.0), Sense::hover());
                        let font = egui::FontId::proportional(10.0);
                        let painter = ui.painter();
                        painter.text(
                            row.left_center(),
                            egui::Align2::LEFT_CENTER,
                            "σ1: 0",
                            font.clone(),
                            ink,
                        );
                        painter.text(
                            row.right_center(),
                            egui::Align2::RIGHT_CENTER,
                            format!("{:.1} MPa", load.overlay.max_sigma1 * 1e-6),
                            font,
                            ink,
                        );
                        let bar = Rect::from_min_max(
                            Pos2::new(row.left() + 34.0, row.top() + 2.0),
                            Pos2::new(row.right() - 70.0, row.bottom() - 2.0),
                        );
                        let n = 24;
                        for k in 0..n {
                            let u0 = k as f32 / n as f32;
                            let u1 = (k + 1) as f32 / n as f32;
                            let [r, g, b] = sigma_ramp(f64::from(0.5 * (u0 + u1)));
                            let cell = Rect::from_min_max(
                                Pos2::new(bar.left() + u0 * bar.width(), bar.top()),
                                Pos2::new(bar.left() + u1 * bar.width(), bar.bottom()),
                            );
                            painter.rect_filled(cell, 0.0, Color32::from_rgb(r, g, b));
                        }
                    }
                });
        },
    );
    if let Some(text) = load.holds_label() {
        let centre = Rect::from_center_size(pane.center(), Vec2::new(pane.width(), 40.0));
        ui.scope_builder(
            egui::UiBuilder::new()
                .max_rect(centre)
                .layout(egui::Layout::top_down(egui::Align::Center)),
            |ui| {
                egui::Frame::new()
                    .fill(backdrop)
                    .inner_margin(8.0)
                    .corner_radius(4.0)
                    .show(ui, |ui| {
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(text)
                                    .color(Color32::from_rgb(20, 90, 40))
                                    .size(16.0),
                            )
                            .selectable(false),
                        );
                    });
            },
        );
    }
}
