//! The reusable engine: one [`Fracturer`] grows patterns, finds their fragments and (with the
//! `triangulation` feature) shatters panes, keeping every buffer between calls.

use alloc::vec::Vec;

use crate::arrangement::{FaceScratch, Fragment, extract};
use crate::grid::GridMemory;
use crate::growth::GrowthScratch;
use crate::outline::Outline;
use crate::params::{FractureError, FractureParams};
use crate::pattern::CrackPattern;

/// The reusable fracture engine: keeps the occupancy grid's tiles, the growth's scratch
/// buffers, the face extraction's and (with the `triangulation` feature) a triangulator
/// between patterns, so that growing many patterns allocates little after the first.
///
/// One engine gives exactly the patterns that fresh engines give: the buffers carry
/// allocations, never state.
#[derive(Debug, Default)]
pub struct Fracturer {
    pub(crate) growth: GrowthScratch,
    faces: FaceScratch,
    #[cfg(feature = "triangulation")]
    pub(crate) triangulator: crate::triangulate::Triangulator,
}

impl Fracturer {
    /// A new engine with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Grows the crack pattern of `params` in `outline`.
    ///
    /// # Errors
    ///
    /// [`FractureError::Param`] when a parameter is out of range or an origin is not inside
    /// the outline.
    pub fn grow(
        &mut self,
        outline: &Outline,
        params: &FractureParams,
    ) -> Result<CrackPattern, FractureError> {
        self.growth.grow(outline, params, 1.0)
    }

    /// [`CrackPattern::fragments`], reusing this engine's scratch buffers.
    pub fn fragments(&mut self, pattern: &CrackPattern) -> Vec<Fragment> {
        extract(pattern, &mut self.faces)
    }

    /// The occupancy grid's memory for the last pattern grown (all zero before the first).
    pub fn grid_memory(&self) -> GridMemory {
        self.growth.grid_memory()
    }
}
