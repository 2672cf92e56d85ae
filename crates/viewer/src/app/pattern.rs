//! A grown crack pattern as the Fracture mode shows it: cracks with the rounds they grew in,
//! fragments with the round they closed in, triangulated for filling.
//!
//! This is the only place the app calls the fracture crate's growth; the UI draws a
//! [`PatternView`] and never touches the crate's types.
//!
//! # A blast load
//!
//! With [`BlastLoadSettings::enabled`] the pane is a sheet of annealed glass
//! ([`Material::GLASS`]), simply supported on its four edges, loaded by a free-air burst of TNT
//! in front of it, as `bake fracture --load blast` has it:
//!
//! - the one call of the coupled mode, [`Pane::respond_to_blast`] with
//!   [`FieldCoupling::DEFAULT`] (the sliders' steering, spacing and arrest): its
//!   bending-stress field on a grid of 32 cells along the longer side (the same number per
//!   metre along the shorter, at least 8);
//! - the pane **holds** when the peak σ1 of that grid stays below the glass's breaking stress
//!   (45 MPa): the view is the whole pane, one fragment and no cracks, and says so
//!   ([`LoadView::holds_label`]);
//! - otherwise it **breaks**: with [`BlastLoadSettings::crack_length_from_blast`] the crack
//!   length is the Griffith length at the largest stress the pane breaks under times the
//!   crack scale ([`Breakage::crack_length`]), and the cracks start where the pane's flaws
//!   fail first (without it, the a_c slider and the clicked origins); the tips grow steered in
//!   the field sampled on 128 cells along the longer side
//!   ([`bake::pattern::Grown::new_steered`]), with the local crack length a_c·(σ1_peak/σ1)²
//!   and crack arrest below the glass's toughness when those are on.
//!
//! The view carries the field's **σ1 directions** for the overlay ([`StressOverlay`]), sampled
//! on the growth thread: a tick on a regular grid of about 20 cells along the longer side,
//! through each cell's centre along the direction of σ1 there (cracks run across it), its
//! length in proportion to σ1 over the largest σ1 of the ticks (none where σ1 is a
//! compression), its colour σ1 on a blue–amber–red ramp ([`sigma_ramp`]).

use std::time::Duration;

use crate::platform::Instant;

use bake::pattern::{Grown, LoadReport, PatternDrawing};
use blast_core::curves::{Burst, Charge};
use fracture::coupling::{Breakage, ChargeFrame, FieldCoupling, Material, Pane};
use fracture::stress::StressGrid;
use fracture::{ForkChoice, FractureParams, Outline};
use glam::{DVec2, DVec3};

/// Ticks along the longer side of the σ1-directions overlay.
pub const TICK_CELLS: usize = 20;
/// A full-length tick (at the largest σ1) over the overlay's cell, along its shorter side.
const TICK_FILL: f64 = 0.8;

/// A blast load on the pane: a free-air TNT charge in front of it. Persisted with the settings;
/// off by default.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct BlastLoadSettings {
    /// Load the pane (otherwise the pattern grows as the sliders say, unloaded).
    pub enabled: bool,
    /// TNT mass, kg.
    pub tnt_kg: f64,
    /// Distance of the charge from the pane's face, m.
    pub standoff: f64,
    /// Pane thickness, m.
    pub thickness: f64,
    /// Where the charge faces the pane, m from the pane's centre (it may face a point outside
    /// the pane, a charge off to the side).
    pub charge_offset: [f64; 2],
    /// How far each crack extension turns towards the direction across the local σ1, 0 to 1.
    pub steering: f64,
    /// Grow each tip by the local crack length a_c·(σ1_peak/σ1)² a round (smaller fragments
    /// where the stress is higher), rather than by a_c everywhere.
    pub local_spacing: bool,
    /// Stop a tip where its running crack's stress intensity falls below the glass's
    /// toughness (K_IC / Y).
    pub arrest: bool,
    /// Take a_c (the Griffith length at the stress the pane breaks under, scaled) and the
    /// origins (the flaws that fail first) from
    /// the blast; off, the a_c slider and the clicked origins.
    pub crack_length_from_blast: bool,
    /// The seed of the pane's flaws: whether and where it breaks (Reseed draws another).
    pub flaw_seed: u64,
}

impl Default for BlastLoadSettings {
    fn default() -> Self {
        Self {
            enabled: false,
            tnt_kg: 1.0,
            standoff: 2.0,
            thickness: 0.006,
            charge_offset: [0.0, 0.0],
            steering: 1.0,
            local_spacing: true,
            arrest: true,
            crack_length_from_blast: true,
            flaw_seed: 1,
        }
    }
}

/// The Fracture mode's parameters, as sliders set them. Persisted with the settings.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct PatternSettings {
    /// Pane width, m.
    pub width: f64,
    /// Pane height, m.
    pub height: f64,
    /// Critical crack length a_c, m.
    pub crack_length: f64,
    /// Branch angle between the two children of a fork, degrees (the fracture crate's
    /// convention).
    pub branch_angle_deg: f64,
    /// Angle variation, degrees.
    pub angle_variation_deg: f64,
    /// Wiggle probability, 0 to 1.
    pub wiggle_probability: f64,
    /// Maximum wiggle angle, degrees.
    pub wiggle_angle_deg: f64,
    /// Occupancy-grid cells along the longer side.
    pub grid_resolution: u32,
    /// Random seed.
    pub seed: u64,
    /// Fork a random propagating edge instead of the FIFO queue's front.
    pub random_fork: bool,
    /// Crack origins in pane coordinates, m; empty = the pane's centre.
    pub origins: Vec<[f64; 2]>,
    /// The blast load (off by default).
    pub load: BlastLoadSettings,
}

impl Default for PatternSettings {
    fn default() -> Self {
        let d = FractureParams::DEFAULT;
        Self {
            width: 1.0,
            height: 1.0,
            crack_length: 0.01,
            branch_angle_deg: d.branch_angle_deg,
            angle_variation_deg: 10.0,
            wiggle_probability: 0.2,
            wiggle_angle_deg: 20.0,
            grid_resolution: d.grid_resolution,
            seed: d.seed,
            random_fork: false,
            origins: Vec::new(),
            load: BlastLoadSettings::default(),
        }
    }
}

impl PatternSettings {
    /// The fracture crate's parameters for these settings (the unloaded pattern's: with the
    /// load on, a_c and the origin may come from the blast instead).
    pub fn params(&self) -> FractureParams {
        FractureParams {
            crack_length: self.crack_length,
            origins: self
                .origins
                .iter()
                .map(|&[x, y]| DVec2::new(x, y))
                .collect(),
            branch_angle_deg: self.branch_angle_deg,
            angle_variation_deg: self.angle_variation_deg,
            wiggle_probability: self.wiggle_probability,
            wiggle_angle_deg: self.wiggle_angle_deg,
            fork_choice: if self.random_fork {
                ForkChoice::Random
            } else {
                ForkChoice::Fifo
            },
            grid_resolution: self.grid_resolution,
            seed: self.seed,
            // The viewer keeps patterns interactive: at most about 40k fragments.
            max_edges: 400_000,
            ..FractureParams::DEFAULT
        }
    }

    /// The point of the pane the charge faces, m from its lower-left corner.
    pub fn charge_at(&self) -> DVec2 {
        let [dx, dy] = self.load.charge_offset;
        DVec2::new(0.5 * self.width + dx, 0.5 * self.height + dy)
    }
}

/// One straight crack edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackSeg {
    /// Start, m.
    pub a: DVec2,
    /// End, m.
    pub b: DVec2,
    /// Round it started growing in.
    pub born: u32,
}

/// One fragment, ready to fill.
#[derive(Clone, Debug, PartialEq)]
pub struct FragmentView {
    /// Counter-clockwise boundary, m.
    pub polygon: Vec<DVec2>,
    /// Triangles indexing `polygon`.
    pub triangles: Vec<[u32; 3]>,
    /// Round it closed in.
    pub round: u32,
    /// Area, m².
    pub area: f64,
}

/// One tick of the σ1-directions overlay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressTick {
    /// Its centre (a cell centre of the overlay's grid), m.
    pub at: DVec2,
    /// The direction of σ1 there, degrees counter-clockwise from +x, in `(−90, 90]`.
    pub angle_deg: f64,
    /// σ1 there, Pa.
    pub sigma1: f64,
    /// The tick's length, m: [`StressOverlay::full_length`] times σ1 over
    /// [`StressOverlay::max_sigma1`] (0 where σ1 is not a tension).
    pub length: f64,
}

impl StressTick {
    /// The tick's ends, m.
    pub fn ends(&self) -> [DVec2; 2] {
        let a = self.angle_deg.to_radians();
        let half = 0.5 * self.length * DVec2::new(a.cos(), a.sin());
        [self.at - half, self.at + half]
    }
}

/// The σ1 directions of a loaded pane's stress field on a coarse regular grid.
#[derive(Clone, Debug, PartialEq)]
pub struct StressOverlay {
    /// The ticks, row by row from the bottom.
    pub ticks: Vec<StressTick>,
    /// The largest σ1 of the ticks, Pa (the full-length tick's).
    pub max_sigma1: f64,
    /// The length of a tick at [`Self::max_sigma1`], m.
    pub full_length: f64,
}

impl StressOverlay {
    /// The overlay of `grid`: one tick per cell.
    fn of(grid: &StressGrid) -> Self {
        let max_sigma1 = grid.sigma1.iter().copied().fold(0.0, f64::max);
        let full_length = TICK_FILL * grid.dx.min(grid.dy);
        let mut ticks = Vec::with_capacity(grid.nx * grid.ny);
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let Some(p) = grid.get(i, j) else { continue };
                let fraction = if max_sigma1 > 0.0 {
                    (p.sigma1 / max_sigma1).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                ticks.push(StressTick {
                    at: grid.centre(i, j),
                    angle_deg: p.angle_deg,
                    sigma1: p.sigma1,
                    length: full_length * fraction,
                });
            }
        }
        Self {
            ticks,
            max_sigma1,
            full_length,
        }
    }
}

/// The colour ramp of the overlay: `t` = σ1 / max σ1 in `[0, 1]` from blue through amber to
/// red, as 8-bit sRGB.
pub fn sigma_ramp(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 3] = [
        [40.0, 90.0, 210.0],
        [235.0, 160.0, 20.0],
        [200.0, 30.0, 30.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (a, b, u) = if t < 0.5 {
        (STOPS[0], STOPS[1], 2.0 * t)
    } else {
        (STOPS[1], STOPS[2], 2.0 * t - 1.0)
    };
    let c = |k: usize| (a[k] + (b[k] - a[k]) * u).round() as u8;
    [c(0), c(1), c(2)]
}

/// What a blast load did to the pane.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadView {
    /// Whether the pane held (then the view is the whole pane, with no cracks).
    pub holds: bool,
    /// The peak σ1 of the stress grid, Pa.
    pub peak_sigma1: f64,
    /// Where it is (the centre of its cell), m.
    pub peak_at: DVec2,
    /// The pane's probability of breakage under the blast.
    pub probability: f64,
    /// Where the cracks start (the flaws that failed first), m.
    pub origins: Vec<DVec2>,
    /// The pane's dynamic load factor (peak deflection over the static one).
    pub dynamic_load_factor: f64,
    /// The point of the pane the charge faces, m.
    pub charge_at: DVec2,
    /// The σ1 directions.
    pub overlay: StressOverlay,
    /// Wall time of the stress field and its samplings.
    pub stress_time: Duration,
}

impl LoadView {
    /// "the pane holds (probability of breakage P): peak σ1 X MPa", or `None` when it
    /// breaks.
    pub fn holds_label(&self) -> Option<String> {
        self.holds.then(|| {
            format!(
                "the pane holds (probability of breakage {}): peak σ1 {:.1} MPa",
                probability_text(self.probability),
                self.peak_sigma1 * 1e-6,
            )
        })
    }

    /// The legend: the probability of breakage, the peak σ1 and the dynamic load factor.
    pub fn legend(&self) -> String {
        format!(
            "probability of breakage {}, peak σ1 {:.1} MPa, dynamic load factor {:.2}",
            probability_text(self.probability),
            self.peak_sigma1 * 1e-6,
            self.dynamic_load_factor
        )
    }
}

/// A probability as text: a percentage, "< 0.01 %" below it, "> 99.99 %" above.
pub fn probability_text(p: f64) -> String {
    if p < 1e-4 {
        "< 0.01 %".into()
    } else if p > 0.9999 {
        "> 99.99 %".into()
    } else {
        format!("{:.2} %", 100.0 * p)
    }
}

/// A grown pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternView {
    /// The settings it was grown from.
    pub settings: PatternSettings,
    /// The outline, m.
    pub outline: Vec<DVec2>,
    /// The crack edges.
    pub cracks: Vec<CrackSeg>,
    /// The fragments.
    pub fragments: Vec<FragmentView>,
    /// Growth rounds.
    pub rounds: u32,
    /// Whether a safety cap stopped growth.
    pub capped: bool,
    /// Wall time of growth plus fragment extraction.
    pub growth_time: Duration,
    /// The crack length it grew with, m (the slider's, or the blast's).
    pub crack_length: f64,
    /// The origins it grew from, m (none when a loaded pane holds).
    pub origins: Vec<DVec2>,
    /// Tips stopped by crack arrest.
    pub arrested: usize,
    /// The blast load, when it is on.
    pub load: Option<LoadView>,
}

/// A loaded pane's stress, evaluated.
struct Loaded {
    /// The tension face at the largest deflection.
    field: StressGrid,
    /// The largest deflection over the static one.
    dynamic_load_factor: f64,
    /// The probability of breakage.
    probability: f64,
    /// How it breaks (`None` when it holds).
    breakage: Option<Breakage>,
    peak: f64,
    peak_at: DVec2,
    holds: bool,
    charge_at: DVec2,
    started: Instant,
}

/// What growing the settings gives.
struct Growth {
    outline: Outline,
    params: FractureParams,
    /// `None` when a loaded pane holds.
    grown: Option<Grown>,
    load: Option<Loaded>,
}

/// Cells along the width and the height with `long` along the longer side (at least one).
fn cells_along(width: f64, height: f64, long: usize) -> (usize, usize) {
    let l = width.max(height);
    let cells = |side: f64| ((long as f64 * side / l).ceil() as usize).max(1);
    (cells(width), cells(height))
}

/// The stress field of the settings' blast on their pane, and its peak σ1; `None` without the
/// load.
fn load_stress(s: &PatternSettings) -> Result<Option<Loaded>, String> {
    let l = &s.load;
    if !l.enabled {
        return Ok(None);
    }
    let started = Instant::now();
    let refused = |e: &dyn std::fmt::Display| format!("blast load: {e}");
    if !(l.thickness.is_finite() && l.thickness > 0.0) {
        return Err(refused(&format!(
            "pane thickness {} m: expected a finite thickness > 0",
            l.thickness
        )));
    }
    let pane = Pane {
        width: s.width,
        height: s.height,
        thickness: l.thickness,
        material: Material::GLASS,
    };
    let charge_at = s.charge_at();
    let charge = Charge::new(
        DVec3::new(charge_at.x, charge_at.y, l.standoff),
        l.tnt_kg,
        Burst::FreeAir,
    )
    .map_err(|e| refused(&e))?;
    let coupling = FieldCoupling {
        grid_resolution: s.grid_resolution,
        steering: l.steering,
        local_spacing: l.local_spacing,
        arrest: l.arrest,
        seed: l.flaw_seed,
        ..FieldCoupling::DEFAULT
    };
    let response = pane
        .respond_to_blast(&[(charge, 0.0)], ChargeFrame::Pane, &coupling)
        .map_err(|e| refused(&e))?;
    Ok(Some(Loaded {
        peak: response.peak_sigma1,
        peak_at: response.peak_at,
        holds: response.holds(),
        charge_at,
        field: response.field,
        dynamic_load_factor: response.dynamic_load_factor,
        probability: response.probability_of_breakage,
        breakage: response.breakage,
        started,
    }))
}

/// Grows the pattern of `s`, loaded or not: the one path of the view and the export.
fn grow_settings(s: &PatternSettings) -> Result<Growth, String> {
    let outline =
        Outline::rectangle(s.width, s.height).map_err(|e| format!("pane outline: {e}"))?;
    let mut params = s.params();
    let Some(load) = load_stress(s)? else {
        // The bake's one grow → fragments → triangles path: a fragment that cannot be
        // triangulated is an error naming it, never a wrong fill.
        let grown = Grown::new(&outline, &params).map_err(|e| e.to_string())?;
        return Ok(Growth {
            outline,
            params,
            grown: Some(grown),
            load: None,
        });
    };
    let Some(breakage) = &load.breakage else {
        return Ok(Growth {
            outline,
            params,
            grown: None,
            load: Some(load),
        });
    };
    if s.load.crack_length_from_blast {
        params.crack_length = breakage.crack_length;
        params.origins.clone_from(&breakage.origins);
        params.grid_resolution = breakage.grid_resolution.max(params.grid_resolution);
    }
    let (fine, steer) = (&breakage.steer_field, &breakage.steer);
    let grown = Grown::new_steered(&outline, &params, fine, steer).map_err(|e| e.to_string())?;
    Ok(Growth {
        outline,
        params,
        grown: Some(grown),
        load: Some(load),
    })
}

impl PatternView {
    /// Grows the pattern of `settings`; with the load on, evaluates the blast's stress field
    /// first, and samples the σ1-directions overlay.
    ///
    /// # Errors
    /// A readable message naming the bad parameter (the fracture crate's error text).
    pub fn grow(settings: &PatternSettings) -> Result<Self, String> {
        let Growth {
            outline,
            params,
            grown,
            load,
        } = grow_settings(settings)?;
        let load = match load {
            None => None,
            Some(l) => {
                let (nx, ny) = cells_along(settings.width, settings.height, TICK_CELLS);
                let ticks = StressGrid::sample(
                    &l.field,
                    nx,
                    ny,
                    DVec2::ZERO,
                    DVec2::new(settings.width, settings.height),
                )
                .map_err(|e| format!("blast load: {e}"))?;
                Some(LoadView {
                    holds: l.holds,
                    peak_sigma1: l.peak,
                    peak_at: l.peak_at,
                    probability: l.probability,
                    origins: l
                        .breakage
                        .as_ref()
                        .map_or_else(Vec::new, |b| b.origins.clone()),
                    dynamic_load_factor: l.dynamic_load_factor,
                    charge_at: l.charge_at,
                    overlay: StressOverlay::of(&ticks),
                    stress_time: l.started.elapsed(),
                })
            }
        };
        let outline_points = outline.points().to_vec();
        let Some(grown) = grown else {
            // A pane that holds: one whole fragment, no cracks.
            let triangles = fracture::triangulate::triangulate(&outline_points)
                .map_err(|e| format!("pane outline: {e}"))?;
            let whole = FragmentView {
                polygon: outline_points.clone(),
                triangles,
                round: 0,
                area: settings.width * settings.height,
            };
            return Ok(Self {
                settings: settings.clone(),
                outline: outline_points,
                cracks: Vec::new(),
                fragments: vec![whole],
                rounds: 0,
                capped: false,
                growth_time: Duration::ZERO,
                crack_length: params.crack_length,
                origins: Vec::new(),
                arrested: 0,
                load,
            });
        };
        let Grown {
            pattern,
            fragments,
            triangles,
            timings: [growth_time, ..],
        } = grown;
        let stats = pattern.stats();
        let cracks = pattern
            .cracks()
            .iter()
            .map(|c| CrackSeg {
                a: c.start,
                b: c.end,
                born: c.born_round,
            })
            .collect();
        let fragments = fragments
            .into_iter()
            .zip(triangles)
            .map(|(f, triangles)| FragmentView {
                triangles,
                polygon: f.polygon,
                round: f.round,
                area: f.area,
            })
            .collect();
        let origins = if params.origins.is_empty() {
            vec![DVec2::new(0.5 * settings.width, 0.5 * settings.height)]
        } else {
            params.origins.clone()
        };
        Ok(Self {
            settings: settings.clone(),
            outline: outline_points,
            cracks,
            fragments,
            rounds: stats.rounds,
            capped: stats.capped,
            growth_time,
            crack_length: params.crack_length,
            origins,
            arrested: stats.arrested,
            load,
        })
    }

    /// How much of a crack is visible at display time `t` (rounds, continuous): cracks grow
    /// a_c per round from the round they were born in.
    pub fn crack_end_at(&self, c: &CrackSeg, t: f64) -> Option<DVec2> {
        let grown = (t - f64::from(c.born)) * self.crack_length;
        if grown <= 0.0 {
            return None;
        }
        let len = c.a.distance(c.b);
        Some(if grown >= len {
            c.b
        } else {
            c.a + (c.b - c.a) * (grown / len)
        })
    }

    /// Opacity of a fragment at display time `t`: it fades in over the round after it closed.
    pub fn fragment_alpha_at(f: &FragmentView, t: f64) -> f32 {
        ((t - f64::from(f.round)) as f32).clamp(0.0, 1.0)
    }

    /// Number of fragments closed by display time `t`.
    pub fn fragments_closed_at(&self, t: f64) -> usize {
        self.fragments
            .iter()
            .filter(|f| f64::from(f.round) <= t)
            .count()
    }

    /// The display time at which everything has grown and closed.
    pub fn end_time(&self) -> f64 {
        f64::from(self.rounds) + 2.0
    }
}

/// The file formats of [`export`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// The drawing as PNG.
    Png,
    /// The drawing as SVG.
    Svg,
    /// The pattern as JSON (the schema of `bake fracture --json`).
    Json,
}

impl ExportFormat {
    /// `png`, `svg` or `json`, in any case.
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "png" => Some(Self::Png),
            "svg" => Some(Self::Svg),
            "json" => Some(Self::Json),
            _ => None,
        }
    }

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
            Self::Json => "json",
        }
    }
}

/// Grows the pattern of `settings` (every origin; with the load on, steered in the blast's
/// field, or the whole pane when it holds) and writes it as `format` to `path` atomically with
/// the bake crate's writers, creating the directory first. The bytes are those
/// `bake fracture` writes for the same parameters (with the load on, those of
/// `bake fracture --load blast`: the JSON with `holds`, `arrested` and the `stress` grid).
///
/// # Errors
/// A one-line message: a bad parameter, a triangulation failure, a file that cannot be
/// written.
pub fn export(
    settings: &PatternSettings,
    format: ExportFormat,
    path: &std::path::Path,
) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the directory: {e}", dir.display()))?;
    }
    let bytes = export_bytes(settings, format)?;
    bake::mesh_io::write_atomic(path, &bytes).map_err(|e| e.to_string())
}

/// The bytes [`export`] writes.
///
/// # Errors
/// A one-line message: a bad parameter, a triangulation failure.
pub fn export_bytes(settings: &PatternSettings, format: ExportFormat) -> Result<Vec<u8>, String> {
    let growth = grow_settings(settings)?;
    let drawing = match &growth.grown {
        Some(grown) => grown.drawing(),
        None => PatternDrawing::whole(&growth.outline),
    };
    let report = growth.load.as_ref().map(|l| LoadReport {
        holds: l.holds,
        probability_of_breakage: l.probability,
        origins: l.breakage.as_ref().map_or(0, |b| b.origins.len()),
        grid: growth.params.grid_resolution,
        grid_limited: l.breakage.as_ref().is_some_and(|b| b.resolution_limited),
        stress: &l.field,
        breaking_stress: l.breakage.as_ref().map(|b| &b.steer_field),
    });
    let bytes = match format {
        ExportFormat::Png => drawing.png().map_err(|e| e.to_string())?,
        ExportFormat::Svg => drawing.svg().into_bytes(),
        ExportFormat::Json => match &report {
            None => drawing.json(),
            Some(r) => drawing.json_with_load(r),
        }
        .into_bytes(),
    };
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fracture::stress::StressField;

    #[test]
    fn a_default_pattern_grows_into_fragments() {
        let p = PatternView::grow(&PatternSettings::default()).unwrap();
        assert!(p.fragments.len() > 10, "{}", p.fragments.len());
        let area: f64 = p.fragments.iter().map(|f| f.area).sum();
        assert!((area - 1.0).abs() < 1e-6, "{area}");
        // The fills cover each fragment exactly (the fracture crate's triangulation).
        for f in &p.fragments {
            let tri: f64 = f
                .triangles
                .iter()
                .map(|t| {
                    0.5 * (f.polygon[t[1] as usize] - f.polygon[t[0] as usize])
                        .perp_dot(f.polygon[t[2] as usize] - f.polygon[t[0] as usize])
                })
                .sum();
            assert!(
                (tri - f.area).abs() < 1e-9 * f.area.max(1e-9) + 1e-15,
                "{tri} vs {}",
                f.area
            );
        }
        assert_eq!(p.fragments_closed_at(p.end_time()), p.fragments.len());
    }

    #[test]
    fn export_writes_every_crack_tree() {
        // Two origins: two crack trees, both in the file (the command line takes one origin).
        let s = PatternSettings {
            crack_length: 0.05,
            grid_resolution: 256,
            origins: vec![[0.3, 0.4], [0.7, 0.6]],
            ..PatternSettings::default()
        };
        let view = PatternView::grow(&s).unwrap();
        let one = PatternView::grow(&PatternSettings {
            origins: vec![[0.3, 0.4]],
            ..s.clone()
        })
        .unwrap();
        assert_ne!(view.cracks.len(), one.cracks.len());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("nested").join("p.json");
        export(&s, ExportFormat::Json, &path).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(
            json["fragments"].as_array().unwrap().len(),
            view.fragments.len()
        );
        assert_eq!(json["cracks"].as_array().unwrap().len(), view.cracks.len());
        // A bad setting is a message and writes nothing.
        let bad = dir.path().join("bad.svg");
        let e = export(
            &PatternSettings {
                wiggle_probability: 2.0,
                ..s
            },
            ExportFormat::Svg,
            &bad,
        )
        .unwrap_err();
        assert!(e.contains("wiggle_probability"), "{e}");
        assert!(!bad.exists());
    }

    #[test]
    fn bad_settings_read_as_messages() {
        let s = PatternSettings {
            wiggle_probability: 2.0,
            ..PatternSettings::default()
        };
        let e = PatternView::grow(&s).unwrap_err();
        assert!(e.contains("wiggle_probability"), "{e}");
    }

    /// The settings of a blast on a 1 m × 1 m pane: `tnt` kg at `standoff` m.
    fn loaded(tnt_kg: f64, standoff: f64) -> PatternSettings {
        PatternSettings {
            load: BlastLoadSettings {
                enabled: true,
                tnt_kg,
                standoff,
                ..BlastLoadSettings::default()
            },
            ..PatternSettings::default()
        }
    }

    #[test]
    fn the_load_is_off_by_default_and_old_settings_load() {
        assert!(!PatternSettings::default().load.enabled);
        let old: PatternSettings = serde_json::from_str(r#"{"crack_length": 0.03}"#).unwrap();
        assert_eq!(old.crack_length, 0.03);
        assert_eq!(old.load, BlastLoadSettings::default());
        let partial: PatternSettings =
            serde_json::from_str(r#"{"load": {"enabled": true, "tnt_kg": 2.5}}"#).unwrap();
        assert!(partial.load.enabled);
        assert_eq!(partial.load.tnt_kg, 2.5);
        assert_eq!(partial.load.thickness, 0.006);
        assert!(partial.load.local_spacing && partial.load.arrest);
        // Unloaded, the view has no load and grows from the pane's centre.
        let p = PatternView::grow(&PatternSettings {
            crack_length: 0.05,
            grid_resolution: 256,
            ..PatternSettings::default()
        })
        .unwrap();
        assert!(p.load.is_none());
        assert_eq!(p.crack_length, 0.05);
        assert_eq!(p.origins, vec![DVec2::new(0.5, 0.5)]);
    }

    #[test]
    fn a_small_far_charge_leaves_the_pane_whole() {
        let p = PatternView::grow(&loaded(0.001, 30.0)).unwrap();
        let load = p.load.as_ref().unwrap();
        assert!(load.holds, "peak σ1 {} Pa", load.peak_sigma1);
        assert!(load.peak_sigma1 > 0.0 && load.peak_sigma1 < 45e6);
        assert_eq!(p.fragments.len(), 1, "one whole fragment");
        assert!(p.cracks.is_empty() && p.origins.is_empty());
        assert!((p.fragments[0].area - 1.0).abs() < 1e-12);
        let label = load.holds_label().unwrap();
        assert!(
            label.starts_with("the pane holds (probability of breakage ")
                && label.contains("): peak σ1 ")
                && label.ends_with(" MPa"),
            "{label}"
        );
        assert!(load.probability < 1e-3, "{}", load.probability);
        assert!(!load.overlay.ticks.is_empty());
        assert_eq!(p.fragments_closed_at(p.end_time()), 1);
    }

    #[test]
    fn a_kilogram_at_two_metres_breaks_the_pane() {
        let p = PatternView::grow(&loaded(1.0, 2.0)).unwrap();
        let load = p.load.as_ref().unwrap();
        assert!(!load.holds, "peak σ1 {} Pa", load.peak_sigma1);
        assert!(load.holds_label().is_none());
        assert!(load.dynamic_load_factor > 0.0);
        assert!(
            load.legend().starts_with("probability of breakage "),
            "{}",
            load.legend()
        );
        assert!(!load.origins.is_empty());
        assert!(p.fragments.len() > 10, "{} fragments", p.fragments.len());
        let area: f64 = p.fragments.iter().map(|f| f.area).sum();
        assert!((area - 1.0).abs() < 1e-6, "{area}");
        // a_c and the origins come from the blast, as `bake fracture --load blast` has them:
        // the scaled Griffith length at the largest stress the pane breaks under, and the
        // flaws that fail first.
        let b = load_stress(&loaded(1.0, 2.0))
            .unwrap()
            .unwrap()
            .breakage
            .unwrap();
        let griffith = fracture::coupling::DEFAULT_FIELD_CRACK_SCALE
            * Material::GLASS.critical_crack_length(b.reference_stress);
        assert_eq!(p.crack_length, griffith.clamp(3.0 / 2048.0, 0.5));
        assert_eq!(p.crack_length, b.crack_length);
        assert_ne!(p.crack_length, PatternSettings::default().crack_length);
        assert_eq!(p.origins, b.origins);
        assert_eq!(load.origins, b.origins);
        // 1 kg at 2 m bends the pane by several thicknesses: its largest σ1 is in a corner
        // (the membrane's corner tension), within half a stress cell of the diagonals.
        let d = (load.peak_at - DVec2::splat(0.5)).abs();
        assert!((d.x - d.y).abs() < 0.05, "{}", load.peak_at);
        // With the slider's a_c and the clicked origins (none: the centre) instead.
        let mut s = loaded(1.0, 2.0);
        s.crack_length = 0.03;
        s.load.crack_length_from_blast = false;
        let p = PatternView::grow(&s).unwrap();
        assert_eq!(p.crack_length, 0.03);
        assert_eq!(p.origins, vec![DVec2::splat(0.5)]);
        assert!(p.fragments.len() > 10, "{} fragments", p.fragments.len());
    }

    #[test]
    fn unsteered_growth_in_the_field_is_the_plain_pattern() {
        let mut s = loaded(1.0, 2.0);
        s.grid_resolution = 512;
        s.load.steering = 0.0;
        s.load.local_spacing = false;
        s.load.arrest = false;
        let view = PatternView::grow(&s).unwrap();
        assert!(!view.load.as_ref().unwrap().holds);
        assert_eq!(view.arrested, 0);
        let params = FractureParams {
            crack_length: view.crack_length,
            origins: view.origins.clone(),
            ..s.params()
        };
        let outline = Outline::rectangle(s.width, s.height).unwrap();
        let plain = Grown::new(&outline, &params).unwrap();
        let cracks: Vec<CrackSeg> = plain
            .pattern
            .cracks()
            .iter()
            .map(|c| CrackSeg {
                a: c.start,
                b: c.end,
                born: c.born_round,
            })
            .collect();
        assert!(cracks.len() > 10);
        assert_eq!(view.cracks, cracks, "the same cracks, bit for bit");
        // Steered, the cracks differ.
        s.load.steering = 1.0;
        let steered = PatternView::grow(&s).unwrap();
        assert_ne!(steered.cracks, cracks);
    }

    #[test]
    fn the_overlay_ticks_follow_sigma1() {
        let mut s = loaded(1.0, 2.0);
        s.width = 1.5;
        s.load.charge_offset = [0.13, -0.2];
        let view = PatternView::grow(&s).unwrap();
        let overlay = &view.load.as_ref().unwrap().overlay;
        // About 20 ticks along the longer side: 20 × 14 on a 1.5 m × 1 m pane.
        assert_eq!(overlay.ticks.len(), 20 * 14);
        let field = load_stress(&s).unwrap().unwrap().field;
        let mut longest: f64 = 0.0;
        for t in &overlay.ticks {
            let p = field.principal(t.at);
            assert!(
                (p.sigma1 - t.sigma1).abs() <= 1e-6 * overlay.max_sigma1,
                "{t:?} {p:?}"
            );
            // The same direction (angles mod 180°), where the stress has one.
            if p.sigma1 - p.sigma2 > 1e-6 * overlay.max_sigma1 {
                let d = (p.angle_deg - t.angle_deg).rem_euclid(180.0);
                assert!(d.min(180.0 - d) < 1e-6, "{t:?} vs {p:?}");
            }
            let [a, b] = t.ends();
            assert!((a.distance(b) - t.length).abs() < 1e-12);
            assert!(((a + b) * 0.5).distance(t.at) < 1e-12);
            let expected = overlay.full_length * (t.sigma1 / overlay.max_sigma1).max(0.0);
            assert!((t.length - expected).abs() < 1e-12, "{t:?}");
            longest = longest.max(t.length);
        }
        assert_eq!(longest, overlay.full_length);
        assert_eq!(sigma_ramp(0.0), [40, 90, 210]);
        assert_eq!(sigma_ramp(1.0), [200, 30, 30]);
    }

    #[test]
    fn a_loaded_export_writes_the_stress() {
        let dir = tempfile::tempdir().unwrap();
        let s = loaded(0.001, 30.0);
        let path = dir.path().join("held.json");
        export(&s, ExportFormat::Json, &path).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(json["stats"]["holds"], serde_json::Value::Bool(true));
        assert_eq!(json["fragments"].as_array().map(Vec::len), Some(0));
        assert_eq!(json["stress"]["nx"], 32);
        // A bad load is a message.
        let mut bad = loaded(-1.0, 2.0);
        let e = PatternView::grow(&bad).unwrap_err();
        assert!(e.starts_with("blast load:") && e.contains("tnt"), "{e}");
        bad.load.tnt_kg = 1.0;
        bad.load.thickness = 0.0;
        assert!(PatternView::grow(&bad).unwrap_err().contains("thickness"));
    }

    #[test]
    fn a_loaded_export_is_what_bake_fracture_writes() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = loaded(1.0, 2.0);
        s.grid_resolution = 512;
        s.load.charge_offset = [0.1, -0.05];
        s.load.steering = 0.7;
        let ours = dir.path().join("viewer.json");
        export(&s, ExportFormat::Json, &ours).unwrap();
        let theirs = dir.path().join("bake.json");
        let c = s.charge_at();
        let args: Vec<String> = [
            "bake",
            "fracture",
            "--grid",
            "512",
            "--angle-variation",
            "10",
            "--wiggle-prob",
            "0.2",
            "--wiggle-angle",
            "20",
            "--load",
            "blast",
            "--tnt",
            "1",
            "--standoff",
            "2",
            "--steering",
            "0.7",
        ]
        .into_iter()
        .map(String::from)
        .chain([
            "--charge-at".into(),
            format!("{},{}", c.x, c.y),
            "--json".into(),
            theirs.display().to_string(),
        ])
        .collect();
        let code = bake::cli::main_with_renderer(args, &mut std::io::sink(), None);
        assert_eq!(code, std::process::ExitCode::SUCCESS);
        let (a, b) = (
            std::fs::read_to_string(&ours).unwrap(),
            std::fs::read_to_string(&theirs).unwrap(),
        );
        let v: serde_json::Value = serde_json::from_str(&a).unwrap();
        assert_eq!(v["stats"]["holds"], serde_json::Value::Bool(false));
        assert!(v["fragments"].as_array().unwrap().len() > 10);
        assert!(a == b, "the viewer's export differs from bake fracture's");
    }
}
