//! The blast-fracture desktop viewer: grow crack patterns with sliders, play back blasts.
//!
//! - [`app`]: the egui application (Fracture and Blast modes);
//! - [`render`]: its wgpu renderer, also used off-screen for contact sheets (`bake-gpu
//!   --frames`, through [`render::offscreen::ContactSheets`]).
//!
//! - [`platform`]: what differs between the desktop and the browser (threads, files, time);
//!   the browser's entry point is `web` (built for `wasm32-unknown-unknown` only).
//!
//! Scenes, the bake pipeline and the file writers are the `bake` crate's: the viewer calls the
//! same functions the `bake` command does.

pub mod app;
pub mod platform;
pub mod render;
#[cfg(target_arch = "wasm32")]
pub mod web;
