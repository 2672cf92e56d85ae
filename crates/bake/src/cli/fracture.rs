//! `bake fracture`: grow a rapid-fracture crack pattern in a rectangular pane and write it as
//! JSON, PNG and/or SVG.
//!
//! The interface is fixed because other tools read it:
//!
//! ```text
//! bake fracture [--width 1.0] [--height 1.0] [--grid 2048] [--crack-length 0.02]
//!               [--branch-angle 35] [--angle-variation 0] [--wiggle-prob 0] [--wiggle-angle 0]
//!               [--origin X,Y] [--direction DEG] [--fork fifo|random] [--seed 1]
//!               [--json PATH] [--png PATH] [--svg PATH]
//! ```
//!
//! Lengths are metres and angles degrees; the outline is `[0, width] × [0, height]` and the
//! origin defaults to its centre. The branch angle is the angle *between* the two children of a
//! fork (see [`fracture::FractureParams::branch_angle_deg`]). Without `--direction` the initial
//! micro-crack's direction is drawn from the seed.
//!
//! The JSON schema and the drawings are those of [`crate::pattern`]. Timings go to stderr only.
//!
//! Every argument is checked before anything is computed or written; a bad one exits with
//! status 2 and one line naming it. Files are written to a temporary name in the same directory
//! and renamed into place only when all of them were written, so an error leaves nothing
//! partial behind.

use std::path::{Path, PathBuf};

use fracture::{ForkChoice, FractureParams, Outline};
use glam::DVec2;

use crate::error::BakeError;
use crate::mesh_io::write_all_atomic;
use crate::pattern::Grown;

/// Arguments of `bake fracture`. Values are taken as text and checked here, so that every
/// refusal names the argument and the accepted range.
#[derive(Debug, clap::Args)]
pub struct FractureArgs {
    /// Pane width in metres (> 0).
    #[arg(long, default_value = "1.0", allow_hyphen_values = true)]
    pub width: String,
    /// Pane height in metres (> 0).
    #[arg(long, default_value = "1.0", allow_hyphen_values = true)]
    pub height: String,
    /// Occupancy-grid cells along the longer side, 16..=65536.
    #[arg(long, default_value = "2048", allow_hyphen_values = true)]
    pub grid: String,
    /// Critical crack length a_c in metres (> 0, at least one grid cell): smaller, more fragments.
    #[arg(
        long = "crack-length",
        default_value = "0.02",
        allow_hyphen_values = true
    )]
    pub crack_length: String,
    /// Branch angle in degrees, in (0, 180): the angle between the two children of a fork.
    #[arg(
        long = "branch-angle",
        default_value = "35",
        allow_hyphen_values = true
    )]
    pub branch_angle: String,
    /// Angle variation in degrees, in [0, 180]: each fork's angle varies by up to half of it.
    #[arg(
        long = "angle-variation",
        default_value = "0",
        allow_hyphen_values = true
    )]
    pub angle_variation: String,
    /// Probability in [0, 1] that a straight extension wiggles.
    #[arg(long = "wiggle-prob", default_value = "0", allow_hyphen_values = true)]
    pub wiggle_prob: String,
    /// Maximum wiggle in degrees, in [0, 180]: a wiggle turns by up to half of it.
    #[arg(long = "wiggle-angle", default_value = "0", allow_hyphen_values = true)]
    pub wiggle_angle: String,
    /// Crack origin "X,Y" in metres, strictly inside the pane (default: its centre).
    #[arg(long, allow_hyphen_values = true)]
    pub origin: Option<String>,
    /// Initial crack direction in degrees from +x, in [-360, 360] (default: drawn from the seed).
    #[arg(long, allow_hyphen_values = true)]
    pub direction: Option<String>,
    /// Fork choice: "fifo" (the paper's bifurcation queue) or "random".
    #[arg(long, default_value = "fifo")]
    pub fork: String,
    /// Seed of the PCG32 generator (an unsigned 64-bit integer).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub seed: String,
    /// Write the pattern as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Draw the pattern as a PNG here.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Draw the pattern as an SVG here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// The checked arguments.
#[derive(Debug, Clone)]
struct Checked {
    width: f64,
    height: f64,
    params: FractureParams,
}

fn number(
    arg: &str,
    text: &str,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, BakeError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| BakeError::argument(arg, text, expected))?;
    if !v.is_finite() || !ok(v) {
        return Err(BakeError::argument(arg, text, expected));
    }
    Ok(v)
}

impl FractureArgs {
    fn check(&self) -> Result<Checked, BakeError> {
        const LEN: &str = "a finite length > 0 in metres";
        let width = number("--width", &self.width, |v| v > 0.0, LEN)?;
        let height = number("--height", &self.height, |v| v > 0.0, LEN)?;
        let grid = self
            .grid
            .trim()
            .parse::<u32>()
            .ok()
            .filter(|g| (16..=65536).contains(g))
            .ok_or_else(|| BakeError::argument("--grid", &self.grid, "an integer in 16..=65536"))?;
        let crack_length = number("--crack-length", &self.crack_length, |v| v > 0.0, LEN)?;
        let cell = width.max(height) / f64::from(grid);
        if crack_length < cell {
            return Err(BakeError::argument(
                "--crack-length",
                &self.crack_length,
                &format!("at least one grid cell ({cell} m); raise --grid or the length"),
            ));
        }
        let branch = number(
            "--branch-angle",
            &self.branch_angle,
            |v| v > 0.0 && v < 180.0,
            "degrees in (0, 180)",
        )?;
        let deg = |arg, text: &str| {
            number(
                arg,
                text,
                |v| (0.0..=180.0).contains(&v),
                "degrees in [0, 180]",
            )
        };
        let variation = deg("--angle-variation", &self.angle_variation)?;
        let wiggle_angle = deg("--wiggle-angle", &self.wiggle_angle)?;
        let wiggle_prob = number(
            "--wiggle-prob",
            &self.wiggle_prob,
            |v| (0.0..=1.0).contains(&v),
            "a probability in [0, 1]",
        )?;
        let direction = match &self.direction {
            None => None,
            Some(t) => Some(number(
                "--direction",
                t,
                |v| (-360.0..=360.0).contains(&v),
                "degrees in [-360, 360]",
            )?),
        };
        let origin = match &self.origin {
            None => DVec2::new(0.5 * width, 0.5 * height),
            Some(t) => {
                let expected = "X,Y in metres strictly inside the pane";
                let parts: Vec<&str> = t.split(',').collect();
                if parts.len() != 2 {
                    return Err(BakeError::argument("--origin", t, expected));
                }
                let x = number("--origin", parts[0], |_| true, expected)
                    .map_err(|_| BakeError::argument("--origin", t, expected))?;
                let y = number("--origin", parts[1], |_| true, expected)
                    .map_err(|_| BakeError::argument("--origin", t, expected))?;
                if !(x > 0.0 && x < width && y > 0.0 && y < height) {
                    return Err(BakeError::argument(
                        "--origin",
                        t,
                        &format!("X,Y strictly inside (0, {width}) × (0, {height}) m"),
                    ));
                }
                DVec2::new(x, y)
            }
        };
        let fork_choice = match self.fork.trim() {
            "fifo" => ForkChoice::Fifo,
            "random" => ForkChoice::Random,
            _ => return Err(BakeError::argument("--fork", &self.fork, "fifo or random")),
        };
        let seed = self.seed.trim().parse::<u64>().map_err(|_| {
            BakeError::argument(
                "--seed",
                &self.seed,
                "an integer in 0..=18446744073709551615",
            )
        })?;
        for (arg, p) in [
            ("--json", &self.json),
            ("--png", &self.png),
            ("--svg", &self.svg),
        ] {
            if let Some(p) = p
                && p.file_name().is_none()
            {
                return Err(BakeError::argument(arg, p.display(), "a file path"));
            }
        }
        Ok(Checked {
            width,
            height,
            params: FractureParams {
                crack_length,
                origins: vec![origin],
                direction_deg: direction,
                branch_angle_deg: branch,
                angle_variation_deg: variation,
                wiggle_probability: wiggle_prob,
                wiggle_angle_deg: wiggle_angle,
                fork_choice,
                grid_resolution: grid,
                seed,
                ..FractureParams::DEFAULT
            },
        })
    }

    /// Runs the subcommand.
    ///
    /// # Errors
    ///
    /// [`BakeError`] for a bad argument or a file that cannot be written (nothing is written
    /// then).
    pub fn run(&self, out: &mut dyn std::io::Write) -> Result<(), BakeError> {
        let c = self.check()?;
        let outline = Outline::rectangle(c.width, c.height).map_err(|e| {
            BakeError::argument(
                "--width/--height",
                format!("{}x{}", c.width, c.height),
                &e.to_string(),
            )
        })?;
        let grown = Grown::new(&outline, &c.params).map_err(BakeError::Pattern)?;
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        let [grow, extract, triangulate] = grown.timings;
        eprintln!(
            "fracture: grown in {:.2} ms, fragments in {:.2} ms, triangulated in {:.2} ms",
            ms(grow),
            ms(extract),
            ms(triangulate)
        );
        let (pattern, fragments) = (&grown.pattern, &grown.fragments);
        let stats = pattern.stats();
        let drawing = grown.drawing();
        let mut files: Vec<(&Path, Vec<u8>)> = Vec::new();
        if let Some(p) = &self.json {
            files.push((p, drawing.json().into_bytes()));
        }
        if let Some(p) = &self.png {
            files.push((p, drawing.png()?));
        }
        if let Some(p) = &self.svg {
            files.push((p, drawing.svg().into_bytes()));
        }
        if files.is_empty() {
            writeln!(
                out,
                "fracture: {} fragments, {} crack edges, {} rounds on a {} m x {} m pane (a_c {} m, branch angle {} deg, grid {}, seed {})",
                fragments.len(),
                stats.edges,
                stats.rounds,
                c.width,
                c.height,
                c.params.crack_length,
                c.params.branch_angle_deg,
                c.params.grid_resolution,
                c.params.seed
            )?;
            return Ok(());
        }
        let staged: Vec<(&Path, &[u8])> = files.iter().map(|(p, b)| (*p, b.as_slice())).collect();
        write_all_atomic(&staged)
    }
}
