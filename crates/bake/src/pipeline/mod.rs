//! The scene bake: a scene → fractured panes → the blast simulation → sampled poses → glTF.
//!
//! [`simulate()`] runs a [`LoadedScene`] into a [`Baked`] animation (body meshes and sampled
//! poses); [`Baked::to_document`] turns it into a glTF [`Document`](crate::glb::Document);
//! [`bake`] does both and writes the files the `bake` command writes. The viewer uses the same
//! functions: [`rest_document`] for the scene before the blast, [`charge`] for a charge as
//! the simulation sees it, [`material`] for the bake's materials.
//!
//! # What happens, in order
//!
//! 1. Every object (arrays expanded) becomes a closed mesh in its own frame: a box, a pane, or
//!    the triangles of a glTF file. A charge inside an object is refused.
//! 2. Each pane with a fracture mode is cracked (see [`crate::shards`]): the
//!    coupled mode asks the fracture crate for the crack length that the peak pressure on the
//!    pane gives, starting the cracks at the point of the pane nearest the charge; the manual
//!    mode uses the scene's parameters. Every fragment becomes an extruded shard, a rigid body
//!    of its own with the fracture crate's exact mass properties.
//! 3. The bodies go into a [`World`] with every charge (each with its own front and detonation
//!    time; the pulses on a panel add, see [`World::with_charges`] for what that superposition
//!    leaves out); fixed objects (walls, frames) take no load and do not move, but they cast
//!    blast shadows. The world is stepped at the loading time step until every
//!    body has finished loading, then at the ballistic time step, and every body's pose is
//!    sampled at the output frame rate.
//! 4. With `[simulation] contacts = "full"` or `"ground"`, rapier3d moves the bodies instead
//!    (see [`crate::contacts`]): the world computes the blast loads at rapier's poses each
//!    loading step, rapier integrates them with gravity and contacts, and the animation ends
//!    once everything is at rest.

use std::path::{Path, PathBuf};
use web_time::Instant;

use blast_core::body::Pose;
use blast_core::sim::World;

use crate::error::BakeError;
use crate::glb::{self, Material};
use crate::mesh_io;
use crate::scene::LoadedScene;
use crate::shards::PaneReport;

// One module per stage, in the order of the data: the scene's objects with arrays expanded
// and its charges (`expand`), those objects as bodies of the world (`bodies`), the stepping
// and sampling (`simulate`), the glTF document (`document`); `materials` is shared.
mod bodies;
mod document;
mod expand;
mod materials;
mod simulate;

pub use document::{BrokenPane, flat_render_mesh, rest_document};
pub use expand::{MAX_CHARGES, charge};
pub use materials::material;
pub use simulate::{LOADING_CONTACT_DT, Phase, Progress, Simulation, simulate, simulate_with};

/// Settings of [`simulate()`] that override the scene's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Crack-pattern seed.
    pub seed: Option<u64>,
    /// Animation samples per second.
    pub fps: Option<f64>,
    /// Animation length, s.
    pub duration: Option<f64>,
    /// Threads of the contact simulation, ≥ 1 (default: every core the system offers). The
    /// bytes are the same for any count.
    pub threads: Option<usize>,
}

/// One body of a baked animation.
#[derive(Clone, Debug)]
pub struct BakedBody {
    /// Node name.
    pub name: String,
    /// Index into [`Baked::meshes`].
    pub mesh: usize,
    /// True for fixed objects (they never move).
    pub fixed: bool,
    /// True for a fracture shard.
    pub fragment: bool,
    /// Pose at each sample time.
    pub poses: Vec<Pose>,
    /// Mass, kg.
    pub mass: f64,
    /// Area of the largest face (a shard's front), m².
    pub front_area: f64,
    /// When the blast first struck the body (the first strike on any of its panels, by any
    /// charge), s, as the world records it (`None` if never struck during the bake). A pane
    /// breaks at the earliest of its shards' (see [`BrokenPane::break_time`]).
    pub loading_started: Option<f64>,
    /// Time the body finished loading, s (`None` if never loaded).
    pub loading_finished: Option<f64>,
    /// Speed when loading finished (or at the end), m/s.
    pub speed_after_loading: f64,
    /// Index of the body in [`Baked::world`] (`None` for fixed objects).
    pub world_index: Option<usize>,
    /// For a shard: the index of the pane it broke from among the scene's objects with arrays
    /// expanded, which is the index of the whole pane's node in [`rest_document`].
    pub pane: Option<usize>,
}

/// Seconds spent in each phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Reading the scene and building meshes.
    pub setup: f64,
    /// Crack growth, fragments, triangulation, shards.
    pub fracture: f64,
    /// The blast simulation and sampling.
    pub simulate: f64,
    /// Building and writing the output files.
    pub write: f64,
}

/// A baked animation, ready to write or to play back.
#[derive(Debug)]
pub struct Baked {
    /// The scene it came from.
    pub scene: LoadedScene,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Bodies, in node order.
    pub bodies: Vec<BakedBody>,
    /// Render meshes (shared between identical bodies).
    pub meshes: Vec<glb::Mesh>,
    /// Materials referenced by the meshes.
    pub materials: Vec<Material>,
    /// Panes that were considered for fracture.
    pub panes: Vec<PaneReport>,
    /// The simulation at its end (for per-panel pulses and curves).
    pub world: World,
    /// Phase times.
    pub timings: Timings,
    /// What the contact simulation measured (`None` without contacts).
    pub contacts: Option<ContactSummary>,
}

/// What the contact simulation of a bake measured ([`Baked::contacts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSummary {
    /// When every moving body had come to rest, s (`None` if they had not by the end). The
    /// animation ends there.
    pub rest_time: Option<f64>,
    /// Kinetic plus potential energy of the moving bodies at each sample, J.
    pub energy: Vec<f64>,
    /// The first sample at which every body had finished loading.
    pub loaded_at_sample: Option<usize>,
    /// Bodies frozen in place once they had settled (see [`crate::contacts`]).
    pub frozen: usize,
}

impl Baked {
    /// The pulses the loader integrated on `body`'s panels (`None` for a fixed body).
    pub fn pulses(&self, body: &BakedBody) -> Option<crate::pulses::BodyPulses> {
        crate::pulses::BodyPulses::from_world(&self.world, body.world_index?)
    }

    /// The fastest fragment (or moving body) after loading: (name, speed m/s).
    pub fn fastest(&self) -> Option<(&str, f64)> {
        self.bodies
            .iter()
            .filter(|b| !b.fixed)
            .map(|b| (b.name.as_str(), b.speed_after_loading))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// What [`bake`] wrote and measured.
#[derive(Debug)]
pub struct BakeReport {
    /// Files written.
    pub files: Vec<PathBuf>,
    /// The bake.
    pub baked: Baked,
}

/// An object name as part of a file name: letters, digits, `-`, `_` and `.` kept, anything else
/// `_`.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Simulates `scene` and writes `<name>.glb` (and `<name>-pattern.png` when a pane fractured)
/// into `out_dir`, creating it if needed. Every file is written atomically.
///
/// # Errors
/// A [`BakeError`]; on error nothing is written.
pub fn bake(
    scene: &LoadedScene,
    overrides: &Overrides,
    out_dir: &Path,
    progress: impl FnMut(f64),
) -> Result<BakeReport, BakeError> {
    let baked = simulate(scene, overrides, progress)?;
    write(baked, out_dir, Vec::new())
}

/// Writes a simulated bake into `out_dir` (created if needed): `<name>.glb`, `<name>-pattern.png`
/// for the first pane that fractured and `<name>-<pane>-pattern.png` for every other, and the
/// `extra` files (name, bytes), all or none: every file is
/// first written in full next to its destination, then renamed into place.
///
/// # Errors
/// A [`BakeError`] naming the file that could not be written.
pub fn write(
    mut baked: Baked,
    out_dir: &Path,
    extra: Vec<(String, Vec<u8>)>,
) -> Result<BakeReport, BakeError> {
    let tw = Instant::now();
    let scene = &baked.scene;
    let glb_bytes = baked
        .to_document()
        .to_glb()
        .map_err(|error| BakeError::Gltf {
            scene: scene.source.clone(),
            error,
        })?;
    std::fs::create_dir_all(out_dir).map_err(|error| BakeError::Write {
        path: out_dir.to_path_buf(),
        action: "cannot create the output directory",
        error,
    })?;
    let outputs = output_files(&baked, out_dir, &glb_bytes, &extra);
    let staged: Vec<(&Path, &[u8])> = outputs.iter().map(|(p, b)| (p.as_path(), *b)).collect();
    mesh_io::write_all_atomic(&staged)?;
    let files = outputs.iter().map(|(p, _)| p.clone()).collect();
    baked.timings.write = tw.elapsed().as_secs_f64();
    Ok(BakeReport { files, baked })
}

/// The files [`write()`] writes, in order: the glTF, the patterns (when the scene asks for
/// them), the `extra` files.
fn output_files<'a>(
    baked: &'a Baked,
    out_dir: &Path,
    glb_bytes: &'a [u8],
    extra: &'a [(String, Vec<u8>)],
) -> Vec<(PathBuf, &'a [u8])> {
    let scene = &baked.scene;
    let name = &scene.scene.name;
    let mut outputs: Vec<(PathBuf, &[u8])> = vec![(out_dir.join(format!("{name}.glb")), glb_bytes)];
    if scene.scene.output.pattern_png {
        // The first fractured pane's pattern is `<name>-pattern.png`; every other one's is
        // `<name>-<pane>-pattern.png`.
        let drawn = baked
            .panes
            .iter()
            .filter_map(|p| Some((p.name.as_str(), p.pattern_png.as_deref()?)));
        for (k, (pane, png)) in drawn.enumerate() {
            let file = if k == 0 {
                format!("{name}-pattern.png")
            } else {
                format!("{name}-{}-pattern.png", file_safe(pane))
            };
            outputs.push((out_dir.join(file), png));
        }
    }
    for (file, bytes) in extra {
        outputs.push((out_dir.join(file), bytes));
    }
    outputs
}

/// What the stages' tests build their scenes from.
#[cfg(test)]
mod testing {
    use std::path::Path;

    use crate::scene::LoadedScene;

    /// The scene of TOML `text`, checked.
    pub(super) fn scene(text: &str) -> LoadedScene {
        LoadedScene::from_toml(text, "test scene", Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A scene of `objects` (TOML `[[objects]]` tables) and one charge of 1 kg of TNT at
    /// (0, 1, 5).
    pub(super) fn scene_of(objects: &str) -> LoadedScene {
        scene(&format!(
            "[[charges]]\nposition = [0.0, 1.0, 5.0]\nmass = 1.0\n{objects}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::document::tests::baked;
    use super::testing::{scene, scene_of};
    use super::*;

    const CUBE: &str =
        "[[objects]]\nname = 'b'\nshape = { kind = 'box', size = [0.2, 0.2, 0.2] }\n";

    /// `baked` with a pane report per name, each with a pattern or not.
    fn with_panes(output: &str, panes: &[(&str, bool)]) -> Baked {
        let text = format!(
            "name = 'w'\n[[charges]]\nposition = [0.0, 1.0, 5.0]\nmass = 1.0\n{CUBE}{output}"
        );
        let mut b = baked(scene(&text), 3);
        b.panes = panes
            .iter()
            .map(|&(name, drawn)| PaneReport {
                name: name.into(),
                peak_pressure: 0.0,
                griffith_crack_length: None,
                crack_length: None,
                probability_of_breakage: None,
                clearing_half_size: None,
                fragments: 1,
                specks: (0, 0.0),
                pattern_png: drawn.then(|| name.as_bytes().to_vec()),
            })
            .collect();
        b
    }

    fn names(files: &[(PathBuf, &[u8])]) -> Vec<String> {
        files
            .iter()
            .map(|(p, _)| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect()
    }

    #[test]
    fn the_first_pattern_is_the_scenes_and_the_others_are_named_after_their_panes() {
        let b = with_panes(
            "",
            &[("whole", false), ("left pane", true), ("right/2", true)],
        );
        let extra = vec![("notes.txt".to_string(), b"x".to_vec())];
        let files = output_files(&b, Path::new("out"), b"glb", &extra);
        assert_eq!(
            names(&files),
            [
                "w.glb",
                "w-pattern.png",
                "w-right_2-pattern.png",
                "notes.txt"
            ]
        );
        assert!(
            files
                .iter()
                .all(|(p, _)| p.parent() == Some(Path::new("out")))
        );
        assert_eq!(files[1].1, b"left pane");
        assert_eq!(files[2].1, b"right/2");
        // Without patterns: the glTF and the extras.
        let b = with_panes("[output]\npattern_png = false\n", &[("left", true)]);
        let files = output_files(&b, Path::new("out"), b"glb", &extra);
        assert_eq!(names(&files), ["w.glb", "notes.txt"]);
    }

    #[test]
    fn file_safe_keeps_letters_digits_and_three_marks() {
        assert_eq!(file_safe("Pane_2.a-b"), "Pane_2.a-b");
        assert_eq!(file_safe("a b/c\\d:é"), "a_b_c_d__");
    }

    #[test]
    fn write_puts_every_file_in_place() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("new");
        let b = with_panes("", &[("p", true)]);
        let report = write(b, &out, vec![("x.bin".into(), vec![1, 2, 3])]).unwrap();
        let files: Vec<PathBuf> = ["w.glb", "w-pattern.png", "x.bin"]
            .iter()
            .map(|f| out.join(f))
            .collect();
        assert_eq!(report.files, files);
        assert_eq!(&std::fs::read(&files[0]).unwrap()[..4], b"glTF");
        assert_eq!(std::fs::read(&files[1]).unwrap(), b"p");
        assert_eq!(std::fs::read(&files[2]).unwrap(), [1, 2, 3]);
    }

    #[test]
    fn the_fastest_moving_body_after_loading() {
        let mut b = baked(scene_of(CUBE), 2);
        for (body, v) in b.bodies.iter_mut().zip([3.0, 9.0, 5.0, 1.0]) {
            body.speed_after_loading = v;
        }
        // The wall (9 m/s) is fixed and left out.
        assert_eq!(b.fastest(), Some(("stopping", 5.0)));
        assert!(b.pulses(&b.bodies[0]).is_none());
    }
}
