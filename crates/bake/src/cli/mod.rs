//! The `bake` command line: argument parsing and the subcommands.
//!
//! Every subcommand validates its arguments before it writes anything. A bad argument ends the
//! process with exit status 2 and a one-line message that names the argument and the accepted
//! range ([`BakeError`]); `--help` explains the units.
//!
//! The `bake` binary is [`main_with_args`] with no contact-sheet renderer; the viewer crate's
//! `bake-gpu` passes its wgpu renderer to [`main_with_renderer`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::BakeError;
use crate::sheet::SheetRenderer;

pub mod curves;
pub mod fracture;
pub mod hazard;
pub mod scene_bake;

/// The `bake` tool.
#[derive(Debug, Parser)]
#[command(
    name = "bake",
    version,
    about = "Bake blast-wave and fracture animations to glTF (Neff & Fiume 1999)",
    long_about = "Bake blast-wave and fracture animations to glTF (Neff & Fiume 1999).\n\nWith no subcommand, bakes a scene (default: the built-in 'window') into OUT/<name>.glb and OUT/<name>-pattern.png. The subcommands print blast curves, reflection coefficients, grow a crack pattern, or rate a pane's blast hazard in a simulated test cubicle.",
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// Options of the scene bake (when no subcommand is given).
    #[command(flatten)]
    pub bake: scene_bake::BakeArgs,
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands of `bake`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Kingery–Bulmash blast parameters at scaled distances, as CSV on stdout.
    Curves(curves::CurvesArgs),
    /// Reflection coefficient C_r against angle of incidence and side-on overpressure, as CSV.
    Reflect(curves::ReflectArgs),
    /// Grow a rapid-fracture crack pattern in a rectangular pane.
    Fracture(Box<fracture::FractureArgs>),
    /// Rate a pane's blast hazard (GSA TS01 / ISO 16933) from where its glass lands in a
    /// simulated test cubicle.
    Hazard(Box<hazard::HazardArgs>),
}

/// Parses `args` (including the program name) and runs the command; returns the exit code.
///
/// Output goes to `out`; usage errors are printed as one line to stderr. `bake --frames` exits
/// with status 2 and names the command that has a renderer.
pub fn main_with_args<I, T>(args: I, out: &mut dyn std::io::Write) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    main_with_renderer(args, out, None)
}

/// As [`main_with_args`], with `renderer` drawing the contact sheets of `--frames`.
pub fn main_with_renderer<I, T>(
    args: I,
    out: &mut dyn std::io::Write,
    renderer: Option<&dyn SheetRenderer>,
) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let args: Vec<std::ffi::OsString> = args.into_iter().map(Into::into).collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    ExitCode::SUCCESS
                }
                _ => {
                    let text = e.to_string();
                    let line = text
                        .lines()
                        .find(|l| !l.trim().is_empty())
                        .unwrap_or("invalid arguments");
                    eprintln!("{}", line.trim());
                    ExitCode::from(2)
                }
            };
        }
    };
    let result = match cli.command {
        Some(Command::Curves(a)) => a.run(out),
        Some(Command::Reflect(a)) => a.run(out),
        Some(Command::Fracture(a)) => a.run(out),
        Some(Command::Hazard(a)) => a.run(out),
        None => cli.bake.run(out, renderer, &args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// Parses a comma-separated list of numbers for argument `arg`, each checked by `check`
/// (which returns the accepted range in words when it refuses a value).
pub fn parse_list(
    arg: &str,
    text: &str,
    check: impl Fn(f64) -> Result<(), &'static str>,
) -> Result<Vec<f64>, BakeError> {
    let mut values = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        let v: f64 = item
            .parse()
            .map_err(|_| BakeError::argument(arg, item, "a comma-separated list of numbers"))?;
        check(v).map_err(|expected| BakeError::argument(arg, item, expected))?;
        values.push(v);
    }
    if values.is_empty() {
        return Err(BakeError::argument(arg, text, "at least one number"));
    }
    Ok(values)
}
