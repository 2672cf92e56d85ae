//! The reusable engine: one [`Fracturer`] grows patterns, finds their fragments and (with the
//! `triangulation` feature) shatters panes, keeping every buffer between calls.

use alloc::vec::Vec;

use crate::arrangement::{FaceScratch, Fragment, extract};
use crate::grid::GridMemory;
use crate::growth::{GrowthScratch, Steer};
use crate::outline::Outline;
use crate::params::{FractureError, FractureParams, ParamError};
use crate::pattern::CrackPattern;
use crate::stress::StressField;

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
        self.growth.grow(outline, params, 1.0, None)
    }

    /// Grows the crack pattern of `params` in `outline`, each extension turning towards the
    /// direction across the local σ1 of `field` (the largest principal stress: a crack opens
    /// against it, mode I) by the fraction `steering` of the angle between them: 0 is
    /// [`grow`](Self::grow) to the bit, 1 runs across σ1. At the start of every round each
    /// tip that has grown for a round (not a fork's children, which start at the branch
    /// angle) turns, where σ1 is a tension and the stress is not nearly isotropic, by more
    /// than half a degree; a wiggle turns from the steered direction. A turn starts a new
    /// straight edge at the tip, as a wiggle does, so the pattern stays a tree of straight
    /// edges with exact collisions. `field` is in the outline's coordinates: the pane's own
    /// field from [`stress`](crate::stress), or any other through [`StressField`].
    ///
    /// # Errors
    ///
    /// As [`grow`](Self::grow), and [`FractureError::Param`] when `steering` is not in
    /// `[0, 1]`.
    pub fn grow_steered(
        &mut self,
        outline: &Outline,
        params: &FractureParams,
        field: &dyn StressField,
        steering: f64,
    ) -> Result<CrackPattern, FractureError> {
        if !(0.0..=1.0).contains(&steering) {
            return Err(FractureError::Param(ParamError::OutOfRange {
                name: "steering",
                value: steering,
                expected: "[0, 1]",
            }));
        }
        let steer = (steering > 0.0).then_some(Steer { field, steering });
        self.growth.grow(outline, params, 1.0, steer)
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
