//! `bake` with no subcommand: bake a scene to glTF.

use std::io::IsTerminal;
use std::path::PathBuf;

use crate::error::BakeError;
use crate::pipeline::{self, Overrides};
use crate::scene::{BUILT_IN, Contacts, LoadedScene};
use crate::sheet::{ClipRequest, GPU_BAKE_COMMAND, SheetRenderer, SheetRequest, View};

/// Options of the scene bake.
#[derive(Debug, Clone, clap::Args)]
pub struct BakeArgs {
    /// Directory the files are written into (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// A built-in scene name (see --list-scenes) or a scene file (.toml).
    #[arg(long, value_name = "NAME|PATH", default_value = "window")]
    pub scene: String,
    /// List the built-in scenes and exit.
    #[arg(long)]
    pub list_scenes: bool,
    /// Seed of the crack patterns (overrides the scene's).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub seed: Option<u64>,
    /// Animation samples per second, 1 to 1000 (overrides the scene's; default 60).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub fps: Option<f64>,
    /// Animation length in seconds, up to 60 (overrides the scene's).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// What the moving bodies collide with: full, ground or none (the paper's ballistic
    /// flight, about 10 times cheaper). Overrides the scene's `[simulation] contacts`.
    #[arg(long, value_name = "KIND", allow_hyphen_values = true)]
    pub contacts: Option<String>,
    /// Threads of the contact simulation, 1 to 1024 (default: every core). The bytes are the
    /// same for any count.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<String>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    /// Print the time of each phase to stderr.
    #[arg(long)]
    pub timings: bool,
    /// Also render this many frames (1 to 64) off-screen with the viewer's renderer and write
    /// them as a contact sheet `<name>-<view>.png` next to the .glb (the paper's Figs 13-15).
    /// Their times follow the motion: the first as the wave strikes, then the break-up, the
    /// flight and the rest. Needs the GPU renderer: `bake-gpu` of the viewer crate, and a GPU
    /// adapter (Mesa lavapipe will do).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub frames: Option<usize>,
    /// The contact sheet's tile times instead, in seconds: `T1,T2,…` (1 to 64 times within the
    /// animation; between samples the poses are interpolated, as a glTF player does).
    #[arg(long, value_name = "T1,T2,…", allow_hyphen_values = true)]
    pub times: Option<String>,
    /// Also render the blast as an animated GIF at PATH, 640 pixels wide: slowed down while
    /// the glass breaks (1/40 of real time), real time once things slow down, the time shown.
    /// Needs `bake-gpu`, as `--frames` does.
    #[arg(long, value_name = "PATH.gif")]
    pub clip: Option<PathBuf>,
    /// Camera of the contact sheet and the clip: front (from the room, the fragments coming
    /// at it), side (across their path), back (from the charge) or perspective.
    #[arg(long, value_name = "VIEW", default_value = "front")]
    pub view: String,
}

impl BakeArgs {
    /// Runs the bake; the summary goes to `out`. `renderer` draws the contact sheet of
    /// `--frames`; `args` (the whole command line) goes into the message that names the command
    /// with a renderer when there is none.
    ///
    /// # Errors
    /// A [`BakeError`] (exit status 2) for a bad option, scene or mesh file; nothing is written.
    pub fn run(
        &self,
        out: &mut dyn std::io::Write,
        renderer: Option<&dyn SheetRenderer>,
        args: &[std::ffi::OsString],
    ) -> Result<(), BakeError> {
        let started = std::time::Instant::now();
        if self.list_scenes {
            for (name, what) in BUILT_IN {
                writeln!(out, "{name:<18} {what}")?;
            }
            return Ok(());
        }
        if let Some(fps) = self.fps
            && !(fps.is_finite() && (1.0..=1000.0).contains(&fps))
        {
            return Err(BakeError::argument(
                "--fps",
                fps,
                "a number of frames per second in [1, 1000]",
            ));
        }
        if let Some(d) = self.duration
            && !(d.is_finite() && d > 0.0 && d <= 60.0)
        {
            return Err(BakeError::argument(
                "--duration",
                d,
                "a number of seconds in (0, 60]",
            ));
        }
        let threads = match self.threads.as_deref() {
            None => None,
            Some(t) => match t.parse::<usize>() {
                Ok(n) if (1..=1024).contains(&n) => Some(n),
                _ => {
                    return Err(BakeError::argument(
                        "--threads",
                        t,
                        "a thread count from 1 to 1024",
                    ));
                }
            },
        };
        let view = View::from_name(&self.view).ok_or_else(|| {
            BakeError::argument("--view", &self.view, "front, side, back or perspective")
        })?;
        if let Some(n) = self.frames
            && !(1..=64).contains(&n)
        {
            return Err(BakeError::argument(
                "--frames",
                n,
                "a frame count from 1 to 64",
            ));
        }
        let times = self.times.as_deref().map(parse_times).transpose()?;
        if let (Some(n), Some(t)) = (self.frames, &times)
            && n != t.len()
        {
            return Err(BakeError::argument(
                "--times",
                self.times.as_deref().unwrap_or_default(),
                &format!("as many times as --frames ({n}), or --times alone"),
            ));
        }
        if let Some(path) = &self.clip {
            check_clip_path(path)?;
        }
        let wants_sheet = self.frames.is_some() || times.is_some();
        let renderer = if wants_sheet || self.clip.is_some() {
            Some(renderer.ok_or_else(|| BakeError::NoRenderer {
                command: gpu_command(args),
            })?)
        } else {
            None
        };
        let contacts = match self.contacts.as_deref() {
            None => None,
            Some("full") => Some(Contacts::Full),
            Some("ground") => Some(Contacts::Ground),
            Some("none") => Some(Contacts::None),
            Some(other) => {
                return Err(BakeError::argument(
                    "--contacts",
                    other,
                    "full, ground or none",
                ));
            }
        };
        let mut scene = LoadedScene::open(&self.scene)?;
        if let Some(contacts) = contacts {
            scene.scene.simulation.contacts = contacts;
        }
        let overrides = Overrides {
            seed: self.seed,
            fps: self.fps,
            duration: self.duration,
            threads,
        };
        let show = !self.quiet && std::io::stderr().is_terminal();
        let bar = if show {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{msg:<44} [{bar:30}] {percent:>3}% {elapsed_precise}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b.set_message("fracture");
            b
        } else {
            indicatif::ProgressBar::hidden()
        };
        let baked = pipeline::simulate_with(&scene, &overrides, |p| {
            bar.set_position((p.fraction * 1000.0) as u64);
            bar.set_message(match p.phase {
                pipeline::Phase::Fracture => "fracture".to_string(),
                phase => format!(
                    "{} {:.2} s, {} awake, {} at rest",
                    phase.name(),
                    p.time,
                    p.awake,
                    p.frozen
                ),
            });
        });
        bar.finish_and_clear();
        let baked = baked?;
        let mut extra = Vec::new();
        let mut clip = None;
        if let Some(renderer) = renderer {
            let charges = crate::sheet::charge_markers(&scene);
            let document = baked.to_document();
            let motion = crate::sheet::Motion::of(&document);
            if wants_sheet {
                let times = match &times {
                    Some(t) => {
                        if let Some(&bad) = t.iter().find(|&&x| x > motion.end + 1e-6) {
                            return Err(BakeError::argument(
                                "--times",
                                bad,
                                &format!(
                                    "times in [0, {:.3}] s (the animation ends there)",
                                    motion.end
                                ),
                            ));
                        }
                        t.clone()
                    }
                    None => crate::sheet::sheet_times(&document, self.frames.unwrap_or(6)),
                };
                let sheet = renderer
                    .render(&SheetRequest {
                        document: &document,
                        charges: &charges,
                        times: &times,
                        view,
                        tile: [480, 360],
                    })
                    .map_err(BakeError::Render)?;
                let mut png = Vec::new();
                sheet
                    .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                    .map_err(|e| BakeError::Encode {
                        what: "contact sheet",
                        message: e.to_string(),
                    })?;
                extra.push((format!("{}-{}.png", scene.scene.name, view.name()), png));
            }
            if let Some(path) = &self.clip {
                let times = crate::sheet::clip_times(&document, CLIP_MAX_FRAMES);
                let gif = renderer
                    .clip(&ClipRequest {
                        document: &document,
                        charges: &charges,
                        times: &times,
                        view,
                        size: [640, 360],
                    })
                    .map_err(BakeError::Render)?;
                clip = Some((path.clone(), gif));
            }
        }
        let report = pipeline::write(baked, &self.out, extra)?;
        if let Some((path, gif)) = clip {
            write_whole(&path, &gif)?;
        }
        let b = &report.baked;
        if self.timings {
            let t = b.timings;
            eprintln!(
                "timings: setup {:.3} s, fracture {:.3} s, simulate {:.3} s, write {:.3} s, total {:.3} s",
                t.setup,
                t.fracture,
                t.simulate,
                t.write,
                started.elapsed().as_secs_f64()
            );
        }
        if self.quiet {
            return Ok(());
        }
        let files: Vec<String> = report
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        writeln!(
            out,
            "baked '{}' in {:.2} s: {}",
            scene.scene.name,
            started.elapsed().as_secs_f64(),
            files.join(", ")
        )?;
        for p in &b.panes {
            let mut line = format!(
                "  pane '{}': peak pressure {:.1} kPa",
                p.name,
                p.peak_pressure / 1e3
            );
            match (p.griffith_crack_length, p.crack_length) {
                (Some(g), Some(a)) => {
                    line += &format!(
                        ", Griffith a_c {:.3} µm, pattern a_c {:.1} mm, {} fragments",
                        g * 1e6,
                        a * 1e3,
                        p.fragments
                    )
                }
                (None, Some(a)) => {
                    line += &format!(
                        ", a_c {:.1} mm (manual), {} fragments",
                        a * 1e3,
                        p.fragments
                    )
                }
                _ => line += ", holds (does not break)",
            }
            if p.specks.0 > 0 {
                line += &format!(
                    " ({} under 1 mm², {:.2} g, left out as dust)",
                    p.specks.0,
                    p.specks.1 * 1e3
                );
            }
            writeln!(out, "{line}")?;
        }
        let moving = b.bodies.iter().filter(|x| !x.fixed).count();
        let fragments = b.bodies.iter().filter(|x| x.fragment).count();
        writeln!(
            out,
            "  {} bodies ({moving} moving, {fragments} fragments), {} frames over {:.2} s",
            b.bodies.len(),
            b.times.len(),
            b.times.last().copied().unwrap_or(0.0)
        )?;
        if let Some((name, speed)) = b.fastest() {
            writeln!(out, "  fastest after loading: {name} at {speed:.2} m/s")?;
        }
        let mode = match b.scene.scene.simulation.contacts {
            Contacts::Full => "full",
            Contacts::Ground => "ground",
            Contacts::None => "none",
        };
        match &b.contacts {
            None => writeln!(out, "  contacts: none (ballistic flight)")?,
            Some(c) => match c.rest_time {
                Some(t) => writeln!(
                    out,
                    "  contacts: {mode}; everything at rest after {t:.2} s ({} bodies frozen once settled)",
                    c.frozen
                )?,
                None => writeln!(
                    out,
                    "  contacts: {mode}; still moving at the end ({:.2} s)",
                    b.times.last().copied().unwrap_or(0.0)
                )?,
            },
        }
        Ok(())
    }
}

/// The most frames a clip holds (40 s at 25 frames a second).
const CLIP_MAX_FRAMES: usize = 1000;

/// `--times T1,T2,…`: 1 to 64 finite times of at least 0 s, increasing or not.
fn parse_times(list: &str) -> Result<Vec<f32>, BakeError> {
    let bad = || {
        BakeError::argument(
            "--times",
            list,
            "1 to 64 comma-separated times in seconds, each 0 or more",
        )
    };
    let times = list
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f32>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
        })
        .collect::<Option<Vec<f32>>>()
        .ok_or_else(bad)?;
    if !(1..=64).contains(&times.len()) {
        return Err(bad());
    }
    Ok(times)
}

/// `--clip PATH`: a `.gif` file whose folder exists (checked before the bake, so a bake of
/// minutes does not end in an error).
fn check_clip_path(path: &std::path::Path) -> Result<(), BakeError> {
    let gif = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    if !gif || path.is_dir() {
        return Err(BakeError::argument(
            "--clip",
            path.display(),
            "a path ending in .gif",
        ));
    }
    if !dir.is_dir() {
        return Err(BakeError::argument(
            "--clip",
            path.display(),
            "a .gif path in an existing folder",
        ));
    }
    Ok(())
}

/// Writes `bytes` to `path` whole or not at all: into a temporary file beside it, then renamed.
fn write_whole(path: &std::path::Path, bytes: &[u8]) -> Result<(), BakeError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial"));
    std::fs::write(&tmp, bytes).map_err(|error| BakeError::Write {
        path: tmp.clone(),
        action: "cannot write",
        error,
    })?;
    std::fs::rename(&tmp, path).map_err(|error| {
        let _ = std::fs::remove_file(&tmp);
        BakeError::Write {
            path: path.to_path_buf(),
            action: "cannot replace",
            error,
        }
    })
}

/// `cargo run --release --bin bake-gpu -- <the same arguments>`, each argument quoted for a
/// POSIX shell where it needs it.
fn gpu_command(args: &[std::ffi::OsString]) -> String {
    let mut command = GPU_BAKE_COMMAND.to_string();
    for a in args.iter().skip(1) {
        let a = a.to_string_lossy();
        let plain = !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+@%".contains(c));
        command.push(' ');
        if plain {
            command.push_str(&a);
        } else {
            command.push('\'');
            command.push_str(&a.replace('\'', "'\\''"));
            command.push('\'');
        }
    }
    command
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gpu_command_repeats_the_arguments_quoted() {
        let args: Vec<std::ffi::OsString> =
            ["bake", "--frames", "6", "--scene", "my scene.toml", "it's"]
                .iter()
                .map(Into::into)
                .collect();
        assert_eq!(
            gpu_command(&args),
            "cargo run --release --bin bake-gpu -- --frames 6 --scene 'my scene.toml' 'it'\\''s'"
        );
    }
}
