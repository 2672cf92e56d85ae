//! Waveforms: the time shape of a decaying wave, and the Friedlander part of a pulse.

use super::{FRIEDLANDER_MIN_DECAY, NEGATIVE_PHASE_CUTOFF};
use crate::BlastError;
use crate::error::positive;
use crate::math;

/// The time shape `w(τ)` of a decaying wave with `w(0) = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Waveform {
    /// `w = 1 − τ/duration` on `[0, duration]`, zero after.
    Triangular {
        /// Duration of the triangle, s.
        duration: f64,
    },
    /// `w = (1 − τ/duration) e^(−decay τ/duration)`, positive on `[0, duration]`; with
    /// `negative_phase` continued (negative) until the cut-off of the module docs.
    Friedlander {
        /// Positive-phase duration T, s.
        duration: f64,
        /// Decay coefficient b (dimensionless, ≥ [`FRIEDLANDER_MIN_DECAY`]).
        decay: f64,
        /// Whether the negative phase is included.
        negative_phase: bool,
    },
}

impl Waveform {
    /// The triangle whose area under `peak` is `impulse`: duration `2 impulse / peak`.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] unless both are finite and > 0.
    pub fn triangular_impulse_preserving(peak: f64, impulse: f64) -> Result<Self, BlastError> {
        let peak = positive("peak_pa", peak)?;
        let impulse = positive("impulse_pa_s", impulse)?;
        Ok(Self::Triangular {
            duration: 2.0 * impulse / peak,
        })
    }

    /// The Friedlander wave of positive duration `duration` whose positive phase under `peak`
    /// carries `impulse` (decay fitted, see the module docs).
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] unless all three are finite and > 0.
    pub fn friedlander_fitted(
        peak: f64,
        duration: f64,
        impulse: f64,
        negative_phase: bool,
    ) -> Result<Self, BlastError> {
        let peak = positive("peak_pa", peak)?;
        let duration = positive("duration_s", duration)?;
        let impulse = positive("impulse_pa_s", impulse)?;
        Ok(Self::Friedlander {
            duration,
            decay: friedlander_decay_for_ratio(impulse / (peak * duration)),
            negative_phase,
        })
    }

    /// Positive-phase duration, s.
    pub fn positive_duration(&self) -> f64 {
        match *self {
            Self::Triangular { duration } | Self::Friedlander { duration, .. } => duration,
        }
    }

    pub(super) fn validate(&self) -> Result<(), BlastError> {
        match *self {
            Self::Triangular { duration } => positive("duration_s", duration).map(|_| ()),
            Self::Friedlander {
                duration, decay, ..
            } => {
                positive("duration_s", duration)?;
                if decay.is_finite() && decay >= FRIEDLANDER_MIN_DECAY {
                    Ok(())
                } else {
                    Err(BlastError::invalid(
                        "friedlander_decay",
                        decay,
                        "a finite number >= 1e-3",
                    ))
                }
            }
        }
    }
}

/// `I/(P T)` of the Friedlander positive phase with decay `b`: `1/b − (1 − e^(−b))/b²`.
pub(super) fn friedlander_ratio(b: f64) -> f64 {
    1.0 / b - (1.0 - math::exp(-b)) / (b * b)
}

/// Solves `friedlander_ratio(b) = ratio` for `b` by bisection on `ln b` (the ratio is monotone
/// decreasing in `b`); clamps to `[FRIEDLANDER_MIN_DECAY, 1e4]`.
pub(crate) fn friedlander_decay_for_ratio(ratio: f64) -> f64 {
    let (mut lo, mut hi) = (math::ln(FRIEDLANDER_MIN_DECAY), math::ln(1e4));
    if ratio.is_nan() || ratio >= friedlander_ratio(FRIEDLANDER_MIN_DECAY) {
        return FRIEDLANDER_MIN_DECAY;
    }
    if ratio <= friedlander_ratio(1e4) {
        return 1e4;
    }
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if friedlander_ratio(math::exp(mid)) > ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    math::exp(0.5 * (lo + hi))
}

/// Friedlander part `amplitude (1 − τ/T) e^(−bτ/T)` on `[0, end]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FriedlanderPart {
    pub(super) amplitude: f64,
    pub(super) period: f64,
    pub(super) decay: f64,
    /// Truncation time, s (T without negative phase).
    pub(super) end: f64,
    /// `∫_0^end`, Pa·s.
    pub(super) total: f64,
}

impl FriedlanderPart {
    pub(super) fn new(amplitude: f64, period: f64, decay: f64, negative_phase: bool) -> Self {
        let end = if negative_phase {
            period * (1.0 + NEGATIVE_PHASE_CUTOFF / decay)
        } else {
            period
        };
        let mut part = Self {
            amplitude,
            period,
            decay,
            end,
            total: 0.0,
        };
        part.total = part.integral_to(end);
        part
    }

    /// `∫_0^τ` for `0 ≤ τ ≤ end`: `A T G(τ/T)`, `G(s) = 1/b − 1/b² + e^(−bs) ((s−1)/b + 1/b²)`.
    #[inline]
    pub(super) fn integral_to(&self, tau: f64) -> f64 {
        let b = self.decay;
        let s = tau / self.period;
        let inv_b = 1.0 / b;
        let inv_b2 = inv_b * inv_b;
        let g = inv_b - inv_b2 + math::exp(-b * s) * ((s - 1.0) * inv_b + inv_b2);
        self.amplitude * self.period * g
    }

    #[inline]
    pub(super) fn cumulative(&self, tau: f64) -> f64 {
        if tau >= self.end {
            self.total
        } else {
            self.integral_to(tau)
        }
    }

    #[inline]
    pub(super) fn pressure(&self, tau: f64) -> f64 {
        if tau >= self.end {
            return 0.0;
        }
        let s = tau / self.period;
        self.amplitude * (1.0 - s) * math::exp(-self.decay * s)
    }
}
