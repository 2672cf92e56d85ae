//! `bake` with no subcommand: bake a scene to glTF.

use std::io::IsTerminal;
use std::path::PathBuf;

use crate::error::BakeError;
use crate::pipeline::{self, Overrides};
use crate::scene::{BUILT_IN, Contacts, LoadedScene};
use crate::sheet::{GPU_BAKE_COMMAND, SheetRenderer, SheetRequest, View};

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
    /// Also render this many equally spaced frames (1 to 64) off-screen with the viewer's
    /// renderer and write them as a contact sheet `<name>-<view>.png` next to the .glb (the
    /// paper's Figs 13-15). Needs the GPU renderer: `bake-gpu` of the viewer crate, and a GPU
    /// adapter (Mesa lavapipe will do).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub frames: Option<usize>,
    /// Camera of the contact sheet: front, side, back or perspective.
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
        let renderer = match self.frames {
            Some(n) if !(1..=64).contains(&n) => {
                return Err(BakeError::argument(
                    "--frames",
                    n,
                    "a frame count from 1 to 64",
                ));
            }
            Some(_) => Some(renderer.ok_or_else(|| BakeError::NoRenderer {
                command: gpu_command(args),
            })?),
            None => None,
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
        if let (Some(frames), Some(renderer)) = (self.frames, renderer) {
            let charges = crate::sheet::charge_markers(&scene);
            let document = baked.to_document();
            let sheet = renderer
                .render(&SheetRequest {
                    document: &document,
                    charges: &charges,
                    frames,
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
        let report = pipeline::write(baked, &self.out, extra)?;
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
