//! Blast mode: a scene in 3D, the charge, Simulate, then a timeline to scrub the animation.

use std::path::Path;
use std::sync::Arc;

use blast_core::curves::Charge;
use eframe::egui::{self, Color32, Sense, Vec2};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use glam::{DVec3, Vec3};

mod files;
mod plots;
pub mod run;
mod ui;

use super::preview;
use crate::render::{Extras, NodeGpu, OrbitCamera, SceneModel, View};
use bake::glb::Document;
use bake::pulses::BodyPulses;
use bake::scene::{BurstSpec, LoadedScene, ShapeSpec};

/// TNT density, kg/m³, for the size of the charge marker.
const TNT_DENSITY: f64 = 1600.0;

/// The Blast mode's persisted choices.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct BlastSettings {
    /// The scene: a built-in name or a file path.
    pub scene: String,
    /// The camera.
    pub camera: OrbitCamera,
    /// Playback speed (1 = real time; 0.01 = a hundred times slower).
    pub speed: f64,
    /// Show the plots panel.
    pub plots: bool,
}

impl Default for BlastSettings {
    fn default() -> Self {
        Self {
            scene: "window".into(),
            camera: OrbitCamera::default(),
            speed: 0.05,
            plots: true,
        }
    }
}

/// The sliders that change the loaded scene before a simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knobs {
    /// Mass of the first charge, kg.
    pub charge_mass: f64,
    /// Distance from the first charge to the target object, m.
    pub standoff: f64,
    /// Air-resistance multiplier.
    pub damping: f64,
    /// Gravity, m/s² (downwards).
    pub gravity: f64,
    /// What the moving bodies collide with (`[simulation] contacts`).
    pub contacts: bake::scene::Contacts,
}

/// A finished simulation: the baked animation as a document.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// Meshes, materials, nodes and the sampled animation.
    pub doc: Document,
    /// A one-line summary.
    pub summary: String,
    /// The pulses the loader integrated on each body, parallel to `doc.nodes` (`None` for
    /// fixed bodies).
    pub pulses: Vec<Option<BodyPulses>>,
}

/// Runs the blast simulation of `scene` into an animation through the bake code
/// ([`bake::simulate`], then [`bake::Baked::to_document`]: the same document
/// `bake` writes). `progress` receives where it stands after each sample: the fraction done,
/// 0 to 1, the phase and the bodies awake.
///
/// # Errors
/// The bake's one-line message (bad scene, charge inside an object, unreadable mesh).
pub fn simulate(
    scene: &LoadedScene,
    progress: impl FnMut(bake::Progress),
) -> Result<Simulated, String> {
    let start = crate::platform::Instant::now();
    let baked = bake::simulate_with(scene, &bake::Overrides::default(), progress)
        .map_err(|e| e.to_string())?;
    Ok(simulated(baked, scene, start.elapsed().as_secs_f64()))
}

/// The viewer's result of a bake of `scene` that took `seconds`: its document, pulses and
/// summary line.
pub(crate) fn simulated(baked: bake::Baked, scene: &LoadedScene, seconds: f64) -> Simulated {
    let doc = baked.to_document();
    let pulses = baked.bodies.iter().map(|b| baked.pulses(b)).collect();
    let fragments = baked.bodies.iter().filter(|b| b.fragment).count();
    let mut summary = format!(
        "simulated {}: {} bodies, {fragments} fragments",
        scene.source,
        baked.bodies.len()
    );
    if let Some(p) = baked
        .panes
        .iter()
        .max_by(|a, b| a.peak_pressure.total_cmp(&b.peak_pressure))
    {
        summary += &format!(", peak {:.0} kPa on {}", p.peak_pressure / 1e3, p.name);
        if let Some(a) = p.crack_length {
            summary += &format!(", a_c {:.1} mm", a * 1e3);
        }
    }
    if let Some((name, v)) = baked.fastest() {
        summary += &format!(", fastest {name} {v:.1} m/s");
    }
    summary += &format!(" ({seconds:.2} s)");
    Simulated {
        doc,
        summary,
        pulses,
    }
}

/// The Blast mode's model.
#[derive(Debug, Default)]
pub struct BlastMode {
    /// The scene as loaded (before the knobs).
    pub loaded: Option<LoadedScene>,
    /// Slider values applied to the scene.
    pub knobs: Option<Knobs>,
    /// What is shown: the still preview or a simulated animation.
    pub doc: Option<Arc<Document>>,
    /// Whether [`Self::doc`] is a simulation (or an animated file) rather than the still preview.
    pub animated: bool,
    /// The render model of [`Self::doc`].
    pub model: Option<Arc<SceneModel>>,
    /// Bumped on every new model (the GPU side re-uploads).
    pub model_id: u64,
    /// Playback time, s.
    pub time: f32,
    /// Whether playback runs.
    pub playing: bool,
    /// Selected node (picked in the view).
    pub selected: Option<usize>,
    /// Path typed into the open field.
    pub path_text: String,
    /// Where Export glTF writes (the app sets it; empty means `out`).
    pub export_dir: std::path::PathBuf,
    /// The running simulation.
    runner: Option<run::Runner>,
    poses: Arc<Vec<NodeGpu>>,
    charges: Vec<(Vec3, f32)>,
    /// The simulated pulses, parallel to the document's nodes (empty for a preview or a file).
    pulses: Arc<Vec<Option<BodyPulses>>>,
    /// The plotted pulses of the selected body, cached: (model id, node, panel choice).
    pulse_plot: Option<(plots::PulsePlotKey, plots::PulsePlot)>,
    /// The panel chosen for the single-panel plot (an index into the body's struck panels).
    pub chosen_panel: Option<usize>,
    pending: Vec<Result<String, String>>,
    /// Print each finished simulation's `.glb` size and digest (the browser test compares it
    /// with the native bake's).
    pub log_digests: bool,
}

/// The 64-bit FNV-1a hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The object the charge is aimed at: the first fracturing pane, else the first object.
fn target_point(scene: &LoadedScene) -> DVec3 {
    let objects = &scene.scene.objects;
    let target = objects
        .iter()
        .find(|o| matches!(o.shape, ShapeSpec::Pane { .. }))
        .or_else(|| objects.first());
    target.map_or(DVec3::ZERO, |o| DVec3::from_array(o.position))
}

impl BlastMode {
    /// The loaded scene with the knobs applied.
    pub fn tuned_scene(&self) -> Option<LoadedScene> {
        let mut s = self.loaded.clone()?;
        if let Some(k) = self.knobs {
            let target = target_point(&s);
            let sim = &mut s.scene.simulation;
            sim.damping = k.damping;
            sim.gravity = [0.0, -k.gravity, 0.0];
            sim.contacts = k.contacts;
            let c = &mut s.scene.charges[0];
            c.mass = k.charge_mass;
            let offset = DVec3::from_array(c.position) - target;
            // Moved only when the slider moved: the scene's own position to the bit otherwise,
            // so an untouched scene simulates to the bytes `bake` writes for it.
            if k.standoff != offset.length() {
                let dir = offset.normalize_or(DVec3::Z);
                c.position = (target + dir * k.standoff).to_array();
            }
        }
        Some(s)
    }

    pub(super) fn update_charges(&mut self) {
        self.charges = self
            .tuned_scene()
            .map(|s| {
                s.scene
                    .charges
                    .iter()
                    .map(|c| {
                        (
                            DVec3::from_array(c.position).as_vec3(),
                            ((3.0 * c.mass / (4.0 * std::f64::consts::PI * TNT_DENSITY)).cbrt()
                                as f32)
                                .max(0.03),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
    }

    /// Shows `doc` (a preview, or an animation when `animated`).
    pub fn show(&mut self, doc: Document, animated: bool) {
        self.update_charges();
        let model = SceneModel::from_document(
            &doc,
            &Extras {
                charges: self.charges.clone(),
                // The scene's own floor where it has one (as in Blender or three.js), else a
                // checkered plane under the scene.
                ground: !doc.nodes.iter().any(|n| n.name == "ground"),
            },
        );
        self.doc = Some(Arc::new(doc));
        self.model = Some(Arc::new(model));
        self.model_id += 1;
        self.animated = animated;
        self.time = 0.0;
        self.playing = animated;
        self.selected = None;
        self.pulses = Arc::default();
        self.pulse_plot = None;
        self.chosen_panel = None;
    }

    /// Shows a finished simulation: its animation, playing, and its pulses in the plots.
    pub fn show_simulation(&mut self, sim: Simulated) {
        self.show(sim.doc, true);
        self.pulses = Arc::new(sim.pulses);
    }

    /// Starts the simulation of the tuned scene in the background (a running one is
    /// cancelled).
    pub fn simulate(&mut self, ctx: &egui::Context) -> Result<String, String> {
        let scene = self.tuned_scene().ok_or("no scene loaded")?;
        if let Some(mut old) = self.runner.take() {
            old.cancel();
        }
        self.runner = Some(run::Runner::start(scene, ctx));
        Ok("simulating…".into())
    }

    /// Stops the running simulation at once; the shown scene stays. (On the desktop its
    /// thread ends at its next sample, or once the crack patterns have grown, and its result
    /// is dropped.)
    pub fn cancel(&mut self) {
        if let Some(mut r) = self.runner.take() {
            r.cancel();
            self.pending.push(Ok(run::CANCELLED.into()));
        }
    }

    /// Whether a simulation is running.
    pub fn busy(&self) -> bool {
        self.runner.is_some()
    }

    /// Simulation progress, percent.
    pub fn progress(&self) -> u32 {
        self.runner
            .as_ref()
            .map_or(0, |r| (r.status().fraction * 100.0) as u32)
    }

    /// What the running simulation is doing (empty when none runs).
    pub fn phase(&self) -> String {
        self.runner
            .as_ref()
            .map(|r| r.status().text)
            .unwrap_or_default()
    }

    /// Messages from background work since the last call; runs the browser's simulation a
    /// slice further.
    pub fn poll(&mut self, ctx: &egui::Context) -> Vec<Result<String, String>> {
        let mut out = std::mem::take(&mut self.pending);
        if let Some(result) = self.runner.as_mut().and_then(|r| r.poll(ctx)) {
            self.runner = None;
            match result {
                Ok(sim) => {
                    out.push(Ok(sim.summary.clone()));
                    if self.log_digests
                        && let Ok(bytes) = sim.doc.to_glb()
                    {
                        crate::app::log_line(&format!(
                            "viewer: simulated glb {} bytes, fnv1a64 {:#018x}",
                            bytes.len(),
                            fnv1a64(&bytes)
                        ));
                    }
                    self.show_simulation(sim);
                }
                Err(e) if e == run::CANCELLED => out.push(Ok(e)),
                Err(e) => out.push(Err(e)),
            }
        }
        out
    }

    /// Animation length, s.
    pub fn duration(&self) -> f32 {
        self.model.as_ref().map_or(0.0, |m| m.duration())
    }

    /// The sample interval of the animation, s.
    pub(super) fn frame_dt(&self) -> f32 {
        self.model
            .as_ref()
            .and_then(|m| (m.times.len() > 1).then(|| m.times[1] - m.times[0]))
            .unwrap_or(1.0 / 60.0)
    }

    /// Play or pause (restarts at the end).
    pub fn toggle_play(&mut self) {
        if !self.playing && self.time >= self.duration() {
            self.time = 0.0;
        }
        self.playing = !self.playing && self.duration() > 0.0;
    }

    /// One animation frame forward, paused.
    pub fn step_frame(&mut self) {
        self.playing = false;
        self.time = (self.time + self.frame_dt()).min(self.duration());
    }

    /// Advances playback by `dt` wall seconds at `speed`.
    pub fn advance(&mut self, dt: f64, speed: f64) {
        if self.playing {
            self.time = (self.time + (dt * speed) as f32).min(self.duration());
            if self.time >= self.duration() {
                self.playing = false;
            }
        }
    }

    /// Moves the camera to a preset view of the scene.
    pub fn set_view(&mut self, settings: &mut BlastSettings, view: View) {
        let bounds = self.model.as_ref().map_or(
            (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 2.0, 1.0)),
            |m| m.bounds,
        );
        let bounds = match &self.model {
            Some(m) if self.animated => {
                let times: Vec<f32> = (0..=8).map(|i| m.duration() * i as f32 / 8.0).collect();
                m.motion_bounds(&times)
            }
            _ => bounds,
        };
        settings.camera = OrbitCamera::framing(bounds, view);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bake::scene::Contacts;

    /// The contacts switch starts at the scene's own setting and goes into the simulated
    /// scene; a scene with a ground shows its own floor, not the viewer's checkered plane.
    #[test]
    fn the_contacts_switch_reaches_the_simulation_and_the_floor_is_the_scenes() {
        let mut blast = BlastMode::default();
        blast.open_scene("window").unwrap();
        assert_eq!(blast.knobs.unwrap().contacts, Contacts::Full);
        blast.knobs.as_mut().unwrap().contacts = Contacts::Ground;
        let tuned = blast.tuned_scene().unwrap();
        assert_eq!(tuned.scene.simulation.contacts, Contacts::Ground);
        let doc = bake::pipeline::rest_document(&tuned).unwrap();
        assert!(
            doc.nodes.iter().all(|n| n.name != "ground"),
            "the preview has no floor"
        );
        blast.show(doc, false);
        assert!(
            blast.model.as_ref().unwrap().ground.is_some(),
            "checkered plane"
        );
        let baked = bake::simulate(
            &tuned,
            &bake::Overrides {
                duration: Some(0.01),
                ..Default::default()
            },
            |_| {},
        )
        .unwrap();
        blast.show(baked.to_document(), true);
        assert!(
            blast.model.as_ref().unwrap().ground.is_none(),
            "the scene's floor"
        );
        blast.open_scene("window-manual").unwrap();
        assert_eq!(blast.knobs.unwrap().contacts, Contacts::None);
    }
}
