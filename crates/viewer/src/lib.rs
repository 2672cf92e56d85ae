//! The blast-fracture desktop viewer: grow crack patterns with sliders, play back blasts.
//!
//! - [`app`]: the egui application (Fracture and Blast modes);
//! - [`render`]: its wgpu renderer, also used off-screen for contact sheets (`bake-gpu
//!   --frames`, through [`render::offscreen::ContactSheets`]).
//!
//! Scenes, the bake pipeline and the file writers are the `bake` crate's: the viewer calls the
//! same functions the `bake` command does.

pub mod app;
pub mod render;
