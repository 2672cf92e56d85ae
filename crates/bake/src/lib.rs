//! # bake
//!
//! The scene pipeline of blast-fracture and the `bake` command line: a scene file in, an
//! animated glTF and crack-pattern pictures out. It builds without any GUI or GPU crate.
//!
//! One forward data path, each step a module:
//!
//! 1. [`scene`]: the scene format (TOML) and the built-in scenes → charges and objects;
//! 2. [`shards`]: each pane's load from the charge → its crack pattern (through
//!    [`fracture::coupling`] and [`fracture::shatter()`]) → shards as rigid bodies;
//! 3. [`pipeline`]: every body into blast-core's [`World`](blast_core::sim::World) →
//!    the simulation → poses sampled at the frame rate ([`Baked`]) → a glTF document;
//! 4. [`glb`]: the deterministic binary glTF writer; [`pattern`]: the pattern as PNG, SVG and
//!    JSON; [`mesh_io`]: glTF mesh input and atomic (all-or-nothing) file writes;
//! 5. [`cli`]: the `bake` command line on top of them; [`sheet`]: the hook through which a
//!    GPU renderer draws contact sheets (`bake --frames`, in the viewer crate's `bake-gpu`);
//!    [`hazard`]: a glazing hazard rating (GSA TS01 / ISO 16933) from a simulated test
//!    cubicle (`bake hazard`).
//!
//! Nothing below [`cli`] parses arguments, and the viewer calls the same functions.
//!
//! ```no_run
//! use bake::scene::LoadedScene;
//! use bake::{Overrides, bake};
//!
//! let scene = LoadedScene::open("window")?; // a built-in scene, or a path to a .toml file
//! let report = bake(&scene, &Overrides::default(), std::path::Path::new("out"), |_| {})?;
//! for pane in &report.baked.panes {
//!     println!("{}: {} fragments", pane.name, pane.fragments);
//! }
//! # Ok::<(), bake::BakeError>(())
//! ```
//!
//! Errors are [`BakeError`] (and [`SceneError`] inside it): one line naming the file, scene,
//! object or argument and the problem. The same scene and seed give the same bytes on every
//! run and platform.

pub mod cli;
pub mod contacts;
pub mod error;
#[cfg(target_os = "linux")]
pub mod fpmath;
pub mod glb;
pub mod hazard;
pub mod mesh_io;
pub mod pattern;
pub mod pipeline;
pub mod pulses;
pub mod scene;
pub mod shards;
pub mod sheet;

pub use error::{BakeError, SceneError};
pub use pipeline::{
    BakeReport, Baked, BakedBody, ContactSummary, Overrides, Phase, Progress, Simulation, Timings,
    bake, simulate, simulate_with, write,
};
pub use shards::PaneReport;
