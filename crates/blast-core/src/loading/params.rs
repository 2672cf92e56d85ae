//! The parameters of the loading model: plain data, validated once at the entry point.

use crate::BlastError;
use crate::error::non_negative;

/// The waveform of the side-on and drag parts of a pulse. See the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PulseShape {
    /// Triangle of the positive-phase duration `T` (period-preserving).
    TriangularPeriod,
    /// Triangle of duration `2 I / P` (impulse-preserving).
    #[default]
    TriangularImpulse,
    /// Modified Friedlander of duration `T`, decay fitted to the impulse.
    Friedlander {
        /// Include the negative (suction) phase.
        negative_phase: bool,
    },
}

/// What loads a front face. See the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LoadingModel {
    /// Reflected pressure relieved to the drag pressure over the clearing time (paper Fig 6).
    #[default]
    Translatory,
    /// Net drag only (static pressure cancels round an engulfed object).
    QuasiStatic,
}

/// How the strike time of a panel is found. See the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrontModel {
    /// The paper's predictor–corrector on the shock velocity.
    #[default]
    PredictorCorrector,
    /// The Kingery–Bulmash arrival time at the panel's distance.
    ArrivalTime,
}

/// The smallest [`LoadingParams::max_front_step`]: sub-steps of 0.1 % of the radius, ten times
/// finer than the default and far finer than the curves' 1–6 % accuracy. The front takes about
/// `ln(r_1 / r_0) / max_front_step` sub-steps to go from `r_0` to `r_1` (about 700 000 for the
/// longest finite step at this minimum), so a smaller value (down to the 2.2e-308 that `> 0`
/// used to accept) made a step run for hours or forever.
pub const MIN_FRONT_STEP: f64 = 1e-3;

/// Parameters of the loading model. Plain data, as every parameter struct of these crates: set
/// fields with struct update syntax, `LoadingParams { clearing: false, ..LoadingParams::DEFAULT }`;
/// [`LoadingParams::DEFAULT`] documents each
/// default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadingParams {
    /// Front-face loading model. Default [`LoadingModel::Translatory`].
    pub model: LoadingModel,
    /// Waveform. Default [`PulseShape::TriangularImpulse`].
    pub pulse_shape: PulseShape,
    /// Relieve the reflected pressure over the clearing time `3 S / U` (eq. 3). Default `true`.
    pub clearing: bool,
    /// Drag coefficient `C_d` of a front face (dimensionless, ≥ 0). Default 1.
    pub drag_coefficient: f64,
    /// Test each struck panel's line of sight to the charge against the other bodies. Default
    /// `true`.
    pub occlusion: bool,
    /// Pressure factor of a shadowed panel (on its side-on pulse), in `[0, 1]`. Default 0.5.
    pub shadow_factor: f64,
    /// Strike-time rule. Default [`FrontModel::PredictorCorrector`].
    pub front: FrontModel,
    /// Largest front sub-step as a fraction of the radius (`U h ≤ max_front_step · r`), at
    /// least [`MIN_FRONT_STEP`]; `f64::INFINITY` gives the paper's scheme exactly (one
    /// predictor–corrector step per `dt`).
    /// Default 0.01.
    pub max_front_step: f64,
}

impl LoadingParams {
    /// The defaults (see each field).
    pub const DEFAULT: Self = Self {
        model: LoadingModel::Translatory,
        pulse_shape: PulseShape::TriangularImpulse,
        clearing: true,
        drag_coefficient: 1.0,
        occlusion: true,
        shadow_factor: 0.5,
        front: FrontModel::PredictorCorrector,
        max_front_step: 0.01,
    };

    /// Checks every field.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), BlastError> {
        non_negative("drag_coefficient", self.drag_coefficient)?;
        if !(0.0..=1.0).contains(&self.shadow_factor) {
            return Err(BlastError::invalid(
                "shadow_factor",
                self.shadow_factor,
                "a number in [0, 1]",
            ));
        }
        if self.max_front_step.is_nan() || self.max_front_step < MIN_FRONT_STEP {
            return Err(BlastError::invalid(
                "max_front_step",
                self.max_front_step,
                "a number >= 1e-3 (infinity: one step per dt, as the paper)",
            ));
        }
        Ok(())
    }
}

impl Default for LoadingParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}
