//! The desktop viewer: an eframe app with a Fracture mode and a Blast mode.
//!
//! The app is a library so tests reach it: `egui_kittest::Harness` drives [`ViewerApp::ui`]
//! through AccessKit labels without a window or a GPU. Three kinds of state are kept apart:
//!
//! - [`Settings`]: what the user chose (sliders, mode, camera), `#[serde(default)]`, persisted
//!   with eframe's storage between runs;
//! - the model: grown patterns, loaded scenes, simulations and playback, rebuilt on start;
//! - GPU resources: in egui's callback resources ([`crate::render::egui_glue`]), never here.
//!
//! Growth and simulation run on background threads ([`worker::Worker`]); the UI thread only
//! polls for results, so it never freezes.
//!
//! Keyboard: Space plays or pauses, `.` steps (a round, or a frame), `1` and `2` switch modes,
//! `F` and `S` pick the front and side camera.

use eframe::egui::{self, Color32, Key};

pub mod blast_mode;
pub mod fracture_mode;
pub mod pattern;
pub mod preview;
pub mod worker;

use blast_mode::{BlastMode, BlastSettings};
use fracture_mode::FractureMode;
use pattern::PatternSettings;

/// The key under which [`Settings`] are stored.
pub const SETTINGS_KEY: &str = "blast-fracture-viewer-settings";

/// The app's two modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// Grow and tune crack patterns in 2D.
    #[default]
    Fracture,
    /// Load a scene, simulate the blast, play it back in 3D.
    Blast,
}

/// Everything the user chose; persisted between runs. Missing fields take their defaults, so
/// settings from an older version still load.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The open mode.
    pub mode: Mode,
    /// The crack-pattern parameters.
    pub pattern: PatternSettings,
    /// Growth playback speed, rounds per second.
    pub growth_speed: f64,
    /// The Blast mode's choices.
    pub blast: BlastSettings,
    /// Fracture mode: draw the σ1-directions overlay of a loaded pane.
    pub stress_directions: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            mode: Mode::Fracture,
            pattern: PatternSettings::default(),
            growth_speed: 30.0,
            blast: BlastSettings::default(),
            stress_directions: true,
        }
    }
}

/// The viewer.
#[derive(Debug)]
pub struct ViewerApp {
    /// The persisted choices.
    pub settings: Settings,
    /// Fracture mode's model.
    pub fracture: FractureMode,
    /// Blast mode's model.
    pub blast: BlastMode,
    /// The status line.
    pub status: String,
    /// Errors shown in the window until dismissed (newest last).
    pub errors: Vec<String>,
    /// Whether a wgpu device is available for the 3D view.
    pub gpu: bool,
    /// Where exports go (default `out` under the working directory).
    pub export_dir: std::path::PathBuf,
    /// Print the screen rectangles of the widgets a browser test drives, and each simulated
    /// animation's digest ([`log_line`]).
    pub log_widgets: bool,
    ctx: Option<egui::Context>,
    exports: Vec<std::sync::mpsc::Receiver<Result<String, String>>>,
    /// Dropped files read in the browser (name, bytes), opened on the next frame.
    arrived: std::sync::Arc<std::sync::Mutex<Vec<DroppedBytes>>>,
}

/// A dropped file's name and its bytes, or why the browser could not read them.
type DroppedBytes = (String, Result<Vec<u8>, String>);

/// Prints a line for a test harness: to stderr on the desktop, to the console in the browser.
pub fn log_line(text: &str) {
    #[cfg(target_arch = "wasm32")]
    crate::web::log(text);
    #[cfg(not(target_arch = "wasm32"))]
    eprintln!("{text}");
}

/// Logs `rect` (a widget's) in physical pixels as `viewer: widget NAME at x= y= w= h= px`
/// when `on` and it has moved since it was last logged (the browser test finds the widgets it
/// drives by these lines).
pub fn log_widget(on: bool, ctx: &egui::Context, name: &str, rect: egui::Rect) {
    let id = egui::Id::unique(("logged widget", name));
    // Once per place, not every frame.
    let moved = on
        && ctx.data_mut(|d| {
            let before = d.get_temp::<egui::Rect>(id);
            d.insert_temp(id, rect);
            before != Some(rect)
        });
    if moved {
        let s = ctx.pixels_per_point();
        log_line(&format!(
            "viewer: widget {name} at x={:.0} y={:.0} w={:.0} h={:.0} px",
            rect.min.x * s,
            rect.min.y * s,
            rect.width() * s,
            rect.height() * s
        ));
    }
}

impl ViewerApp {
    /// An app with `settings` and no GPU (tests, or a machine without one).
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            fracture: FractureMode::default(),
            blast: BlastMode::default(),
            status: "ready".into(),
            errors: Vec::new(),
            gpu: false,
            export_dir: "out".into(),
            log_widgets: false,
            ctx: None,
            exports: Vec::new(),
            arrived: Default::default(),
        }
    }

    /// The app eframe starts: settings from storage, the renderer installed on eframe's device.
    pub fn from_creation_context(cc: &eframe::CreationContext<'_>) -> Self {
        let settings = cc
            .storage
            .and_then(|s| eframe::get_value::<Settings>(s, SETTINGS_KEY))
            .unwrap_or_default();
        let mut app = Self::new(settings);
        if let Some(rs) = &cc.wgpu_render_state {
            match crate::render::egui_glue::install(rs, 1) {
                Ok(()) => app.gpu = true,
                Err(e) => app.errors.push(format!("the 3D view is off: {e}")),
            }
        } else {
            app.errors
                .push("no wgpu device: the 3D view is off (Fracture mode still works)".into());
        }
        app
    }

    /// Reports `e` in the window (and on stderr).
    pub fn error(&mut self, e: impl Into<String>) {
        let e = e.into();
        log_line(&format!("viewer: {e}"));
        self.status = format!("error: {e}");
        self.errors.push(e);
        if self.errors.len() > 5 {
            self.errors.remove(0);
        }
    }

    /// One frame of the whole UI into `ui` (the root).
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if self.ctx.is_none() && self.log_widgets {
            log_line("viewer: first frame");
        }
        self.ctx.get_or_insert_with(|| ctx.clone());
        let mut finished = Vec::new();
        self.exports.retain(|r| match r.try_recv() {
            Ok(result) => {
                finished.push(result);
                false
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => true,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => false,
        });
        for result in finished {
            match result {
                Ok(m) => self.status = m,
                Err(e) => self.error(e),
            }
        }
        self.handle_dropped_files(&ctx);
        self.handle_keys(&ctx);
        // Background results.
        if let Some(msg) = self.fracture.poll() {
            if self.log_widgets {
                log_line(&format!("viewer: pattern {msg}"));
            }
            self.status = msg;
        }
        self.blast.log_digests = self.log_widgets;
        for msg in self.blast.poll(&ctx) {
            match msg {
                Ok(m) => self.status = m,
                Err(e) => self.error(e),
            }
        }
        let dt = f64::from(ctx.input(|i| i.stable_dt).min(0.1));

        egui::Panel::top("top bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.heading("blast-fracture");
                ui.separator();
                ui.selectable_value(&mut self.settings.mode, Mode::Fracture, "Fracture");
                ui.selectable_value(&mut self.settings.mode, Mode::Blast, "Blast");
            });
        });
        egui::Panel::bottom("status line").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new(&self.status).small())
                    .on_hover_text("status");
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    let ms = ctx.input(|i| i.stable_dt) * 1e3;
                    ui.label(egui::RichText::new(format!("{ms:.1} ms/frame")).small());
                });
            });
        });
        if !self.errors.is_empty() {
            let mut dismiss = false;
            egui::Panel::top("errors").show(ui, |ui| {
                for e in &self.errors {
                    ui.colored_label(Color32::from_rgb(230, 80, 70), format!("Error: {e}"));
                }
                dismiss = ui.button("Dismiss errors").clicked();
            });
            if dismiss {
                self.errors.clear();
            }
        }
        match self.settings.mode {
            Mode::Fracture => self.fracture_ui(ui, &ctx, dt),
            Mode::Blast => {
                let gpu = self.gpu;
                self.blast.export_dir.clone_from(&self.export_dir);
                let errors = self.blast.ui(ui, &ctx, &mut self.settings.blast, dt, gpu);
                for e in errors {
                    self.error(e);
                }
            }
        }
    }

    fn fracture_ui(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, dt: f64) {
        self.fracture.request(ctx, &self.settings.pattern);
        self.fracture.advance(dt, self.settings.growth_speed);
        if self.fracture.playback.playing || self.fracture.busy() {
            ctx.request_repaint();
        }
        egui::Panel::left("fracture controls")
            .resizable(false)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.fracture_controls(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let directions = self.settings.stress_directions;
            if let Some(origin) = self
                .fracture
                .pane_ui(ui, &self.settings.pattern, directions)
            {
                self.settings.pattern.origins.push(origin);
                self.status = format!(
                    "origin {} at ({:.3}, {:.3}) m",
                    self.settings.pattern.origins.len(),
                    origin[0],
                    origin[1]
                );
            }
        });
    }

    fn fracture_controls(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings.pattern;
        ui.heading("Crack pattern");
        let branch = ui.add(
            egui::Slider::new(&mut s.branch_angle_deg, 1.0..=179.0)
                .text("Branch angle between children (°)"),
        );
        log_widget(self.log_widgets, ui.ctx(), "branch-angle", branch.rect);
        ui.add(
            egui::Slider::new(&mut s.angle_variation_deg, 0.0..=180.0).text("Angle variation (°)"),
        );
        ui.add(egui::Slider::new(&mut s.wiggle_probability, 0.0..=1.0).text("Wiggle probability"));
        ui.add(
            egui::Slider::new(&mut s.wiggle_angle_deg, 0.0..=180.0).text("Max wiggle angle (°)"),
        );
        // With the load on, a_c may come from the blast.
        let blast_ac = s.load.enabled && s.load.crack_length_from_blast;
        ui.add_enabled(
            !blast_ac,
            egui::Slider::new(&mut s.crack_length, 0.002..=0.2)
                .logarithmic(true)
                .text("Crack length a_c (m)"),
        );
        ui.add(
            egui::Slider::new(&mut s.grid_resolution, 16..=8192)
                .logarithmic(true)
                .text("Grid resolution (cells)"),
        );
        ui.add(egui::Slider::new(&mut s.width, 0.1..=4.0).text("Pane width (m)"));
        ui.add(egui::Slider::new(&mut s.height, 0.1..=4.0).text("Pane height (m)"));
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut s.seed).range(0..=u64::MAX))
                .on_hover_text("Seed");
            ui.label("Seed");
        });
        ui.horizontal(|ui| {
            ui.label("Fork choice");
            ui.radio_value(&mut s.random_fork, false, "FIFO queue");
            ui.radio_value(&mut s.random_fork, true, "Random edge");
        });
        // Origins outside a shrunken pane would be refused; keep them inside.
        let (w, h) = (s.width, s.height);
        s.origins
            .retain(|&[x, y]| x > 0.0 && x < w && y > 0.0 && y < h);
        ui.horizontal(|ui| {
            ui.label(format!("{} origin(s)", s.origins.len().max(1)));
            if ui.button("Clear origins").clicked() {
                s.origins.clear();
            }
        });
        if ui.button("Reset parameters").clicked() {
            *s = PatternSettings::default();
        }
        ui.separator();
        ui.heading("Growth");
        ui.horizontal(|ui| {
            let label = if self.fracture.playback.playing {
                "Pause"
            } else {
                "Play"
            };
            if ui.button(label).on_hover_text("Space").clicked() {
                self.fracture.toggle_play();
            }
            if ui
                .button("Step")
                .on_hover_text("Period key: one round")
                .clicked()
            {
                self.fracture.step();
            }
            if ui
                .button("Grow")
                .on_hover_text("Replay the growth from round 0")
                .clicked()
            {
                self.fracture.replay();
            }
        });
        ui.add(
            egui::Slider::new(&mut self.settings.growth_speed, 1.0..=500.0)
                .logarithmic(true)
                .text("Speed (rounds/s)"),
        );
        if let Some(p) = &self.fracture.pattern {
            let t = self.fracture.playback.t.min(p.end_time());
            ui.label(format!(
                "Round {:.0} of {}",
                t.floor().min(f64::from(p.rounds)),
                p.rounds
            ));
            ui.separator();
            ui.heading("Stats");
            egui::Grid::new("pattern stats")
                .num_columns(2)
                .show(ui, |ui| {
                    ui.label("Fragments");
                    ui.label(format!(
                        "{} ({} closed)",
                        p.fragments.len(),
                        p.fragments_closed_at(t)
                    ));
                    ui.end_row();
                    ui.label("Edges");
                    ui.label(p.cracks.len().to_string());
                    ui.end_row();
                    ui.label("Rounds");
                    ui.label(p.rounds.to_string());
                    ui.end_row();
                    ui.label("Growth time");
                    ui.label(format!("{:.1} ms", p.growth_time.as_secs_f64() * 1e3));
                    ui.end_row();
                    if p.capped {
                        ui.label("Capped");
                        ui.label("edge cap reached");
                        ui.end_row();
                    }
                    if p.load.is_some() {
                        ui.label("Arrested tips");
                        ui.label(p.arrested.to_string());
                        ui.end_row();
                    }
                });
        }
        ui.separator();
        ui.heading("Export");
        ui.horizontal(|ui| {
            for kind in ["PNG", "SVG", "JSON"] {
                if ui.button(format!("Export {kind}")).clicked() {
                    match self.export_pattern(kind) {
                        Ok(msg) => self.status = msg,
                        Err(e) => self.error(e),
                    }
                }
            }
        });
        self.load_controls(ui);
    }

    /// The blast load's controls (after the others, so that an unloaded pane's panel looks as
    /// it did before there was a load).
    fn load_controls(&mut self, ui: &mut egui::Ui) {
        let l = &mut self.settings.pattern.load;
        ui.heading("Blast load");
        ui.checkbox(&mut l.enabled, "Load the pane with a blast")
            .on_hover_text(
                "A free-air TNT charge in front of an annealed glass pane, simply supported on \
                 its edges: the pane breaks where its peak bending stress σ1 reaches 45 MPa",
            );
        if !l.enabled {
            return;
        }
        ui.add(
            egui::Slider::new(&mut l.tnt_kg, 0.001..=100.0)
                .logarithmic(true)
                .text("TNT mass (kg)"),
        );
        ui.add(
            egui::Slider::new(&mut l.standoff, 0.1..=50.0)
                .logarithmic(true)
                .text("Standoff (m)"),
        );
        ui.add(
            egui::Slider::new(&mut l.thickness, 0.002..=0.03)
                .logarithmic(true)
                .text("Pane thickness (m)"),
        );
        ui.add(egui::Slider::new(&mut l.charge_offset[0], -5.0..=5.0).text("Charge offset x (m)"));
        ui.add(egui::Slider::new(&mut l.charge_offset[1], -5.0..=5.0).text("Charge offset y (m)"));
        ui.add(egui::Slider::new(&mut l.steering, 0.0..=1.0).text("Steering"))
            .on_hover_text("How far each crack turns to run across the local σ1 (0: not at all)");
        ui.checkbox(&mut l.local_spacing, "Local crack length")
            .on_hover_text(
                "Each tip grows a_c·(σ1_peak/σ1)² a round: forks closer and fragments smaller \
                 where the stress is higher (off: a_c everywhere)",
            );
        ui.checkbox(&mut l.arrest, "Crack arrest").on_hover_text(
            "Stop a tip where its running crack's stress intensity falls below the glass's \
             toughness",
        );
        ui.checkbox(
            &mut l.crack_length_from_blast,
            "a_c and origin from the blast",
        )
        .on_hover_text(
            "a_c: the Griffith length at the largest stress the pane breaks under, scaled; the \
                 origins: the flaws that fail first \
                 (off: the a_c slider and the clicked origins)",
        );
        ui.checkbox(&mut self.settings.stress_directions, "σ1 directions")
            .on_hover_text(
                "Ticks along σ1 (cracks run across them), longer and redder where σ1 is larger",
            );
        let Some(p) = &self.fracture.pattern else {
            return;
        };
        let Some(load) = &p.load else { return };
        egui::Grid::new("load stats").num_columns(2).show(ui, |ui| {
            ui.label("Pane");
            ui.label(if load.holds { "holds" } else { "breaks" });
            ui.end_row();
            ui.label("Probability of breakage");
            ui.label(pattern::probability_text(load.probability))
                .on_hover_text(
                    "Beason & Morgan's glass failure prediction model (weathered annealed \
                     glass, static fatigue n = 16) over the pane's whole stress history; \
                     the pane's flaws, drawn from the flaw seed, decide whether it breaks",
                );
            ui.end_row();
            ui.label("Flaw seed");
            ui.horizontal(|ui| {
                ui.label(self.settings.pattern.load.flaw_seed.to_string());
                if ui
                    .button("Reseed")
                    .on_hover_text("Draw the pane's flaws again: the scatter of real glass")
                    .clicked()
                {
                    self.settings.pattern.load.flaw_seed =
                        self.settings.pattern.load.flaw_seed.wrapping_add(1);
                }
            });
            ui.end_row();
            ui.label("Origins");
            ui.label(load.origins.len().to_string());
            ui.end_row();
            ui.label("Peak σ1");
            ui.label(format!("{:.1} MPa", load.peak_sigma1 * 1e-6));
            ui.end_row();
            ui.label("Dynamic load factor");
            ui.label(format!("{:.2}", load.dynamic_load_factor));
            ui.end_row();
            if !load.holds {
                ui.label("a_c");
                ui.label(format!("{:.4} m", p.crack_length));
                ui.end_row();
            }
            ui.label("Stress time");
            ui.label(format!("{:.1} ms", load.stress_time.as_secs_f64() * 1e3));
            ui.end_row();
        });
    }

    /// Writes the current pattern, every crack tree of it, as `kind` (PNG, SVG or JSON) into
    /// `out/` under the working directory with the bake crate's pattern writers (the ones
    /// `bake fracture` uses, so the files are what the command writes), on a background thread.
    fn export_pattern(&mut self, kind: &str) -> Result<String, String> {
        let s = self.settings.pattern.clone();
        if self.fracture.pattern.is_none() {
            return Err("no pattern to export yet".into());
        }
        let format = pattern::ExportFormat::from_name(kind)
            .ok_or_else(|| format!("unknown export format {kind}: expected PNG, SVG or JSON"))?;
        let name = format!("pattern.{}", format.extension());
        let dir = self.export_dir.clone();
        let (send, recv) = std::sync::mpsc::channel();
        let ctx = self.ctx.clone();
        crate::platform::spawn("pattern export", move || {
            let result = pattern::export_bytes(&s, format)
                .and_then(|bytes| crate::platform::save(&dir, &name, &bytes));
            let _ = send.send(result);
            if let Some(ctx) = ctx {
                ctx.request_repaint();
            }
        });
        self.exports.push(recv);
        Ok(format!("exporting {kind}…"))
    }

    fn handle_keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, period, one, two, front, side) = ctx.input(|i| {
            (
                i.key_pressed(Key::Space),
                i.key_pressed(Key::Period),
                i.key_pressed(Key::Num1),
                i.key_pressed(Key::Num2),
                i.key_pressed(Key::F),
                i.key_pressed(Key::S),
            )
        });
        if one {
            self.settings.mode = Mode::Fracture;
        }
        if two {
            self.settings.mode = Mode::Blast;
        }
        match self.settings.mode {
            Mode::Fracture => {
                if space {
                    self.fracture.toggle_play();
                }
                if period {
                    self.fracture.step();
                }
            }
            Mode::Blast => {
                if space {
                    self.blast.toggle_play();
                }
                if period {
                    self.blast.step_frame();
                }
                if front {
                    self.blast
                        .set_view(&mut self.settings.blast, crate::render::View::Front);
                }
                if side {
                    self.blast
                        .set_view(&mut self.settings.blast, crate::render::View::Side);
                }
            }
        }
    }

    fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            self.settings.mode = Mode::Blast;
            #[cfg(not(target_arch = "wasm32"))]
            {
                let path = file.path().to_path_buf();
                match self.blast.open_path(ctx, &mut self.settings.blast, &path) {
                    Ok(msg) => self.status = msg,
                    Err(e) => self.error(e),
                }
            }
            // The browser gives the file's name and reads its bytes later.
            #[cfg(target_arch = "wasm32")]
            {
                let (arrived, ctx) = (self.arrived.clone(), ctx.clone());
                wasm_bindgen_futures::spawn_local(async move {
                    let name = file.path().display().to_string();
                    let bytes = file.bytes_async().await;
                    if let Ok(mut a) = arrived.lock() {
                        a.push((name, bytes));
                    }
                    ctx.request_repaint();
                });
                self.status = "reading the dropped file…".into();
            }
        }
        let arrived = self
            .arrived
            .lock()
            .map(|mut a| std::mem::take(&mut *a))
            .unwrap_or_default();
        for (name, bytes) in arrived {
            let opened = bytes
                .map_err(|e| format!("{name}: {e}"))
                .and_then(|b| self.blast.open_bytes(&mut self.settings.blast, &name, &b));
            match opened {
                Ok(msg) => self.status = msg,
                Err(e) => self.error(e),
            }
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ViewerApp::ui(self, ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, SETTINGS_KEY, &self.settings);
    }
}

/// Starts the viewer window; returns when it closes. (In the browser the page starts it: see
/// `web`.)
///
/// Environment: `VIEWER_MODE=fracture|blast` opens that mode; `VIEWER_EXIT_AFTER_S=N` closes
/// the window after N seconds and prints frame-time statistics (CI's real-window check under
/// Xvfb); `VIEWER_LOG_VIEWPORT=1` prints the 3D view's rectangle in pixels
/// (`viewer: 3D view at x= y= w= h= px`), which CI crops from its screenshot.
///
/// # Errors
/// eframe's error when no window or GPU context can be created.
#[cfg(not(target_arch = "wasm32"))]
pub fn run() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("blast-fracture viewer")
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let exit_after = std::env::var("VIEWER_EXIT_AFTER_S")
        .ok()
        .and_then(|s| s.parse::<f64>().ok());
    eframe::run_native(
        "blast-fracture viewer",
        options,
        Box::new(move |cc| {
            let mut app = ViewerApp::from_creation_context(cc);
            match std::env::var("VIEWER_MODE").as_deref() {
                Ok("blast") => app.settings.mode = Mode::Blast,
                Ok("fracture") => app.settings.mode = Mode::Fracture,
                _ => {}
            }
            Ok(match exit_after {
                Some(s) => Box::new(TimedExit {
                    app,
                    started: std::time::Instant::now(),
                    after: s,
                    frames: Vec::new(),
                    last: None,
                }) as Box<dyn eframe::App>,
                None => Box::new(app),
            })
        }),
    )
}

/// Closes the window after a while and reports frame times (CI).
#[cfg(not(target_arch = "wasm32"))]
struct TimedExit {
    app: ViewerApp,
    started: std::time::Instant,
    after: f64,
    frames: Vec<f64>,
    last: Option<std::time::Instant>,
}

#[cfg(not(target_arch = "wasm32"))]
impl eframe::App for TimedExit {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let now = std::time::Instant::now();
        if let Some(last) = self.last.replace(now) {
            self.frames
                .push(now.duration_since(last).as_secs_f64() * 1e3);
        }
        self.app.ui(ui);
        if self.started.elapsed().as_secs_f64() >= self.after {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        // Keep painting, so the frame times measure continuous rendering.
        ui.ctx().request_repaint();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.app.save(storage);
    }

    fn on_exit(&mut self) {
        let mut f = self.frames.clone();
        if f.len() > 10 {
            // Skip start-up frames (shader compilation, first upload).
            f.drain(..5);
            f.sort_by(f64::total_cmp);
            let mean = f.iter().sum::<f64>() / f.len() as f64;
            let p95 = f[(f.len() * 95 / 100).min(f.len() - 1)];
            eprintln!(
                "viewer: frames {}, mean {mean:.1} ms, median {:.1} ms, p95 {p95:.1} ms",
                f.len(),
                f[f.len() / 2]
            );
        }
    }
}
