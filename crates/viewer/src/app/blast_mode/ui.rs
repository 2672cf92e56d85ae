//! Blast mode: the controls, the timeline and the 3D viewport.

use super::*;

impl BlastMode {
    /// One frame of the mode's UI; returns errors to report.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        ctx: &egui::Context,
        settings: &mut BlastSettings,
        dt: f64,
        gpu: bool,
    ) -> Vec<String> {
        let mut errors = Vec::new();
        if self.loaded.is_none() && self.doc.is_none() {
            let name = settings.scene.clone();
            match self.open_scene(&name) {
                Ok(msg) => {
                    self.pending.push(Ok(msg));
                    // Three-quarters from the room: the fragments will come at the camera.
                    self.set_view(settings, View::Perspective);
                }
                Err(e) => {
                    errors.push(e);
                    settings.scene = "window".into();
                    if let Err(e) = self.open_scene("window") {
                        errors.push(e);
                    }
                }
            }
        }
        self.advance(dt, settings.speed);
        if self.playing || self.busy() {
            ctx.request_repaint();
        }
        egui::Panel::left("blast controls")
            .resizable(false)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .show(ui, |ui| self.controls(ui, ctx, settings, &mut errors));
            });
        if settings.plots {
            egui::Panel::right("blast plots")
                .resizable(true)
                .default_size(340.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.plots(ui));
                });
        }
        egui::Panel::bottom("timeline").show(ui, |ui| self.timeline(ui, settings));
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.viewport(ui, settings, gpu));
        errors
    }

    fn controls(
        &mut self,
        ui: &mut egui::Ui,
        ctx: &egui::Context,
        settings: &mut BlastSettings,
        errors: &mut Vec<String>,
    ) {
        ui.heading("Scene");
        let mut chosen = None;
        egui::ComboBox::from_label("Built-in scene")
            .selected_text(settings.scene.as_str())
            .show_ui(ui, |ui| {
                for (name, about) in bake::scene::BUILT_IN {
                    if ui
                        .selectable_label(settings.scene == *name, *name)
                        .on_hover_text(*about)
                        .clicked()
                    {
                        chosen = Some(name.to_string());
                    }
                }
            });
        if let Some(name) = chosen {
            match self.open_scene(&name) {
                Ok(_) => {
                    settings.scene = name;
                    self.set_view(settings, View::Perspective);
                }
                Err(e) => errors.push(e),
            }
        }
        ui.horizontal(|ui| {
            let field = ui.add(
                egui::TextEdit::singleline(&mut self.path_text)
                    .hint_text("scene .toml or .glb/.gltf path")
                    .desired_width(190.0),
            );
            let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui.button("Open").clicked() || enter {
                let path = std::path::PathBuf::from(self.path_text.trim());
                match self.open_path(ctx, settings, &path) {
                    Ok(m) => self.pending.push(Ok(m)),
                    Err(e) => errors.push(e),
                }
            }
        });
        ui.label(egui::RichText::new("or drop a file on the window").small());
        ui.separator();
        if let Some(k) = &mut self.knobs {
            ui.heading("Charge and air");
            let before = *k;
            ui.add(
                egui::Slider::new(&mut k.charge_mass, 0.01..=100.0)
                    .logarithmic(true)
                    .text("Charge mass (kg)"),
            );
            ui.add(
                egui::Slider::new(&mut k.standoff, 0.2..=30.0)
                    .logarithmic(true)
                    .text("Standoff (m)"),
            );
            ui.add(
                egui::Slider::new(&mut k.damping, 0.0..=2000.0)
                    .logarithmic(true)
                    .text("Damping (x air resistance)"),
            );
            ui.add(egui::Slider::new(&mut k.gravity, 0.0..=30.0).text("Gravity (m/s²)"));
            {
                use bake::scene::Contacts;
                egui::ComboBox::from_label("Contacts")
                    .selected_text(match k.contacts {
                        Contacts::Full => "full",
                        Contacts::Ground => "ground only",
                        Contacts::None => "none (ballistic)",
                    })
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut k.contacts, Contacts::Full, "full")
                            .on_hover_text(
                                "the ground, the fixed objects and each other (rapier3d)",
                            );
                        ui.selectable_value(&mut k.contacts, Contacts::Ground, "ground only");
                        ui.selectable_value(&mut k.contacts, Contacts::None, "none (ballistic)")
                            .on_hover_text("the paper's flight: through the floor");
                    });
            }
            if *k != before
                && !self.animated
                && let Some(doc) = self.doc.as_deref().cloned()
            {
                self.show(doc, false);
            }
            if self.busy() {
                let (pct, phase) = (self.progress(), self.phase());
                ui.add(
                    egui::ProgressBar::new(pct as f32 / 100.0)
                        .text(format!("Simulating… {pct}% ({phase})")),
                );
                if ui
                    .button("Cancel")
                    .on_hover_text("stop the simulation; the scene stays")
                    .clicked()
                {
                    self.cancel();
                }
            } else {
                let simulate = ui.button("Simulate");
                crate::app::log_widget(self.log_digests, ctx, "Simulate", simulate.rect);
                if simulate.clicked() {
                    match self.simulate(ctx) {
                        Ok(m) => self.pending.push(Ok(m)),
                        Err(e) => errors.push(e),
                    }
                }
            }
            if self.animated
                && ui
                    .button("Export glTF")
                    .on_hover_text(if crate::platform::WEB {
                        "downloads <scene>.glb"
                    } else {
                        "writes out/<scene>.glb"
                    })
                    .clicked()
            {
                let dir = if self.export_dir.as_os_str().is_empty() {
                    Path::new("out").to_path_buf()
                } else {
                    self.export_dir.clone()
                };
                match self.export_glb(&dir) {
                    Ok(m) => self.pending.push(Ok(m)),
                    Err(e) => errors.push(e),
                }
            }
            if self.animated && ui.button("Back to the still scene").clicked() {
                let name = settings.scene.clone();
                if let Err(e) = self.open_scene(&name) {
                    errors.push(e);
                }
            }
        }
        ui.separator();
        ui.heading("Camera");
        ui.horizontal(|ui| {
            for (label, view) in [
                ("Front", View::Front),
                ("Side", View::Side),
                ("Back", View::Back),
                ("3/4", View::Perspective),
            ] {
                if ui
                    .button(label)
                    .on_hover_text(format!("{label} view"))
                    .clicked()
                {
                    self.set_view(settings, view);
                }
            }
        });
        ui.label(
            egui::RichText::new(
                "drag: orbit · right/middle drag: pan · scroll: zoom · click: select",
            )
            .small(),
        );
        ui.checkbox(&mut settings.plots, "Show plots");
        if let Some(m) = &self.model {
            ui.separator();
            let glass = m.nodes[..m.document_nodes]
                .iter()
                .filter(|n| n.glass)
                .count();
            ui.label(format!(
                "{} nodes ({glass} glass), {} triangles",
                m.document_nodes,
                m.indices.len() / 3
            ));
            if let Some(i) = self.selected.filter(|&i| i < m.document_nodes) {
                ui.label(format!("Selected: {}", m.nodes[i].name));
            }
        }
    }

    fn timeline(&mut self, ui: &mut egui::Ui, settings: &mut BlastSettings) {
        ui.horizontal(|ui| {
            let label = if self.playing { "Pause" } else { "Play" };
            if ui.button(label).on_hover_text("Space").clicked() {
                self.toggle_play();
            }
            if ui
                .button("Step")
                .on_hover_text("Period key: one frame")
                .clicked()
            {
                self.step_frame();
            }
            if ui.button("Rewind").clicked() {
                self.time = 0.0;
            }
            let d = self.duration().max(1e-3);
            ui.spacing_mut().slider_width = 90.0;
            ui.add(
                egui::Slider::new(&mut settings.speed, 0.001..=2.0)
                    .logarithmic(true)
                    .text("Speed"),
            )
            .on_hover_text("1 = real time; 0.01 = a hundred times slower");
            // The time slider takes the rest of the row (its value box and label need ~140 px).
            ui.spacing_mut().slider_width = (ui.available_width() - 150.0).max(80.0);
            ui.add(
                egui::Slider::new(&mut self.time, 0.0..=d)
                    .text("Time (s)")
                    .fixed_decimals(4),
            );
        });
    }

    fn viewport(&mut self, ui: &mut egui::Ui, settings: &mut BlastSettings, gpu: bool) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "3D view"));
        let cam = &mut settings.camera;
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            cam.orbit(d.x * 0.008, d.y * 0.008);
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let d = response.drag_delta() / rect.height().max(1.0);
            cam.pan(d.x, d.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y + (i.zoom_delta() - 1.0) * 200.0);
            if scroll != 0.0 {
                cam.zoom((scroll * 0.002).exp());
            }
        }
        let aspect = rect.width().max(1.0) / rect.height().max(1.0);
        if response.clicked()
            && let (Some(pos), Some(m)) = (response.interact_pointer_pos(), &self.model)
        {
            let ndc = [
                (pos.x - rect.left()) / rect.width() * 2.0 - 1.0,
                1.0 - (pos.y - rect.top()) / rect.height() * 2.0,
            ];
            let (o, d) = cam.ray(ndc, aspect);
            self.selected = m.pick(o, d, self.time);
        }
        crate::app::log_widget(self.log_digests, ui.ctx(), "3D-view", rect);
        let Some(model) = self.model.clone() else {
            return;
        };
        let poses = Arc::make_mut(&mut self.poses);
        model.pose_at(self.time, self.selected, poses);
        if gpu {
            let ppp = ui.ctx().pixels_per_point();
            let size_px = [
                (rect.width() * ppp).round() as u32,
                (rect.height() * ppp).round() as u32,
            ];
            let cb = crate::render::egui_glue::SceneCallback {
                model,
                model_id: self.model_id,
                nodes: self.poses.clone(),
                camera: *cam,
                size_px,
            };
            ui.painter()
                .add(eframe::egui_wgpu::Callback::new_paint_callback(rect, cb));
            if let Some(reason) = crate::render::egui_glue::failure() {
                // The adapter refused something for this model: say so where the view is.
                ui.painter().rect_filled(rect, 0.0, Color32::from_gray(30));
                ui.put(
                    rect.shrink(20.0),
                    egui::Label::new(
                        egui::RichText::new(format!("the 3D view stopped: {reason}"))
                            .color(Color32::from_rgb(255, 190, 120)),
                    )
                    .wrap(),
                );
            }
        } else {
            ui.painter().rect_filled(rect, 0.0, Color32::from_gray(30));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "the 3D view needs a GPU (wgpu)",
                egui::FontId::proportional(16.0),
                Color32::from_gray(200),
            );
        }
        if self.busy() {
            ui.painter().text(
                rect.left_top() + Vec2::new(10.0, 10.0),
                egui::Align2::LEFT_TOP,
                "simulating…",
                egui::FontId::proportional(15.0),
                Color32::WHITE,
            );
        }
    }
}
