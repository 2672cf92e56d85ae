//! Contact sheets (`bake --frames`): the camera presets and the renderer hook.
//!
//! A contact sheet is a few equally spaced frames of a baked animation drawn side by side, as
//! in the paper's Figs 13–15. Drawing them needs a GPU renderer, which this crate leaves out so
//! that the `bake` binary builds without a graphics stack. The viewer crate implements
//! [`SheetRenderer`] with its wgpu renderer and ships it as the `bake-gpu` binary
//! ([`GPU_BAKE_COMMAND`]); the plain `bake` refuses `--frames` with exit status 2 and prints that
//! command.

use crate::glb::Document;

/// The command that runs `bake` with the renderer that draws contact sheets.
pub const GPU_BAKE_COMMAND: &str = "cargo run --release --bin bake-gpu --";

/// The preset views of the paper's Figs 13 and 14.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum View {
    /// From the charge's side, looking along −Z at the window (Fig 13).
    #[default]
    Front,
    /// From +X, looking along −X: fragments fly left to right across the picture (Fig 14).
    Side,
    /// From behind the window (−Z, inside the room), looking back at it and the charge:
    /// fragments fly towards the camera.
    Back,
    /// Three-quarter view from above.
    Perspective,
}

impl View {
    /// Parses `front`, `side`, `back` or `perspective` (`3/4` is another name for it).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "front" => Some(Self::Front),
            "side" => Some(Self::Side),
            "back" => Some(Self::Back),
            "perspective" | "3/4" => Some(Self::Perspective),
            _ => None,
        }
    }

    /// The name used in file names: `front`, `side`, `back` or `perspective`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Front => "front",
            Self::Side => "side",
            Self::Back => "back",
            Self::Perspective => "perspective",
        }
    }
}

/// The charge markers of a scene's contact sheets: each charge's position (m) and a marker radius
/// of 5 cm per kg^(1/3) of explosive.
pub fn charge_markers(scene: &crate::scene::LoadedScene) -> Vec<([f32; 3], f32)> {
    scene
        .scene
        .charges
        .iter()
        .map(|c| (c.position.map(|x| x as f32), (0.05 * c.mass.cbrt()) as f32))
        .collect()
}

/// What a contact sheet shows: the document, the charges as markers, the frames and the view.
#[derive(Clone, Copy, Debug)]
pub struct SheetRequest<'a> {
    /// The baked animation.
    pub document: &'a Document,
    /// Each charge as (position in m, marker radius in m).
    pub charges: &'a [([f32; 3], f32)],
    /// Equally spaced frames to draw, 1 to 64.
    pub frames: usize,
    /// The camera preset.
    pub view: View,
    /// Size of one frame, pixels.
    pub tile: [u32; 2],
}

/// A renderer of contact sheets (the viewer crate's wgpu renderer is one).
pub trait SheetRenderer {
    /// Draws `request` into one RGBA image.
    ///
    /// # Errors
    /// A one-line reason (no GPU adapter, a device error, an invalid size).
    fn render(&self, request: &SheetRequest<'_>) -> Result<image::RgbaImage, String>;
}
