//! A grown crack pattern as the Fracture mode shows it: cracks with the rounds they grew in,
//! fragments with the round they closed in, triangulated for filling.
//!
//! This is the only place the app calls the fracture crate's growth; the UI draws a
//! [`PatternView`] and never touches the crate's types.

use std::time::Duration;

use fracture::{ForkChoice, FractureParams, Outline};
use glam::DVec2;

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
        }
    }
}

impl PatternSettings {
    /// The fracture crate's parameters for these settings.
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
}

impl PatternView {
    /// Grows the pattern of `settings`.
    ///
    /// # Errors
    /// A readable message naming the bad parameter (the fracture crate's error text).
    pub fn grow(settings: &PatternSettings) -> Result<Self, String> {
        let outline = Outline::rectangle(settings.width, settings.height)
            .map_err(|e| format!("pane outline: {e}"))?;
        // The bake's one grow → fragments → triangles path: a fragment that cannot be
        // triangulated is an error naming it, never a wrong fill.
        let grown =
            bake::pattern::Grown::new(&outline, &settings.params()).map_err(|e| e.to_string())?;
        let bake::pattern::Grown {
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
        Ok(Self {
            settings: settings.clone(),
            outline: outline.points().to_vec(),
            cracks,
            fragments,
            rounds: stats.rounds,
            capped: stats.capped,
            growth_time,
        })
    }

    /// How much of a crack is visible at display time `t` (rounds, continuous): cracks grow
    /// a_c per round from the round they were born in.
    pub fn crack_end_at(&self, c: &CrackSeg, t: f64) -> Option<DVec2> {
        let grown = (t - f64::from(c.born)) * self.settings.crack_length;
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

/// Grows the pattern of `settings` (every origin) and writes it as `format` to `path`
/// atomically with the bake crate's writers, creating the directory first. The bytes are those
/// `bake fracture` writes for the same parameters.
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
    let outline = Outline::rectangle(settings.width, settings.height)
        .map_err(|e| format!("pane outline: {e}"))?;
    let grown =
        bake::pattern::Grown::new(&outline, &settings.params()).map_err(|e| e.to_string())?;
    let drawing = grown.drawing();
    let bytes = match format {
        ExportFormat::Png => drawing.png().map_err(|e| e.to_string())?,
        ExportFormat::Svg => drawing.svg().into_bytes(),
        ExportFormat::Json => drawing.json().into_bytes(),
    };
    bake::mesh_io::write_atomic(path, &bytes).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
