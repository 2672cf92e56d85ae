//! Pressure pulses: the pressure–time history a panel feels once the front has reached it
//! (paper Figs 1, 2 and 6).
//!
//! A [`Pulse`] is a function `p(τ)` of the time `τ` (s) since the front arrived at the panel,
//! in pascals, zero for `τ < 0` and for `τ ≥` [`Pulse::end`]. It is the sum of
//!
//! * a continuous **piecewise-linear** part with at most four knots (three segments), and
//! * an optional **modified Friedlander** part `A (1 − τ/T) e^(−bτ/T)`.
//!
//! Both parts integrate in closed form, so [`Pulse::impulse`] returns the exact `∫ p dτ` over any
//! interval (pa·s, per unit area) and the impulse a panel receives does not depend on the time
//! step. [`Pulse::cumulative`] is the running integral from the arrival; the loading engine keeps
//! the previous value and takes differences, one evaluation per panel and step.
//!
//! # The shapes
//!
//! * **Triangular, period-preserving** ([`Pulse::triangular`]): peak `P` at arrival, falling
//!   linearly to zero at the positive-phase duration `T`. Its impulse `P T / 2` is generally not the
//!   measured impulse.
//! * **Triangular, impulse-preserving** ([`Pulse::triangular_impulse_preserving`]): peak `P`,
//!   fictitious duration `2 I / P`, so that its impulse is the measured `I`.
//! * **Modified Friedlander** ([`Pulse::friedlander`]): `p(τ) = P (1 − τ/T) e^(−bτ/T)`, the decay
//!   `b` fitted so that the positive phase carries the measured impulse:
//!   `I / (P T) = 1/b − (1 − e^(−b))/b²`. The right side falls from 1/2 (b → 0, the triangle) to 0,
//!   so the fit exists for `I < P T / 2`. `b` is clamped to `1e-3` from below: the positive
//!   impulse is then `0.49983 P T`, which falls short of `I` when `I` is within 0.03 % of
//!   `P T / 2` or above it (no Friedlander wave carries more than the triangle; use the
//!   impulse-preserving triangle then). With `negative_phase`,
//!   the same formula is continued past `T`, where it goes negative, reaches its minimum
//!   `−(P/b) e^(−b−1)` at `τ = T (1 + 1/b)` and decays back; it is truncated at
//!   `τ = T (1 + 9.2335/b)`, where the tail left out is below 0.1 % of the negative impulse
//!   `−P T e^(−b)/b²` (the truncated pulse is what is integrated, so [`Pulse::total_impulse`] and
//!   the sum of step impulses agree). This is the standard modified Friedlander form (Baker,
//!   *Explosions in Air*, 1973; Smith & Hetherington 1994); its negative impulse is an estimate,
//!   not a Kingery–Bulmash fit.
//! * **Translatory front-face pulse** ([`Pulse::translatory`], paper Fig 6): the reflected
//!   pressure `C_r P_s` at arrival falls linearly to the drag pressure over the clearing time
//!   `t_c = 3 S / U_s` (paper eq. 3), superposed on the drag pulse `C_d q(τ)`:
//!   `p(τ) = max(C_r P_s − C_d q, 0) (1 − τ/t_c)⁺ + C_d q w(τ)`, where `w` is the chosen waveform
//!   (triangular or Friedlander) of the drag part. `t_c` is clamped to the waveform's positive
//!   duration: the reflected excess cannot outlast the positive phase.
//! * **Quasi-static loading** (the paper's assumption, §2.3): an object engulfed in a long pulse
//!   feels the static overpressure on every face, which cancels, leaving the net drag `C_d q w(τ)`
//!   on its front faces: [`Pulse::from_waveform`] with peak `C_d q`.
//!
//! Which curve values feed these (P_s, q, T, I, U) is decided in [`crate::loading`].
mod waveform;

use crate::BlastError;
use crate::error::{non_negative, positive};

use waveform::FriedlanderPart;
pub use waveform::Waveform;

/// Most knots of the piecewise-linear part.
const MAX_KNOTS: usize = 4;

/// Smallest Friedlander decay coefficient `b` (see the module docs).
pub const FRIEDLANDER_MIN_DECAY: f64 = 1e-3;

/// `X` with `e^(−X) (1 + X) = 1e-3`: the negative phase is cut at `τ = T (1 + X/b)`.
const NEGATIVE_PHASE_CUTOFF: f64 = 9.2335;

/// A pressure pulse on a panel as a function of the time since arrival. See the module docs.
///
/// `Copy` and allocation-free, so the loading engine can hold one per struck panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pulse {
    /// Start time of each linear segment, s (`knot_t[0] = 0`).
    knot_t: [f64; MAX_KNOTS],
    /// Pressure at the start of each segment, Pa.
    knot_p: [f64; MAX_KNOTS],
    /// Slope of each segment, Pa/s.
    knot_slope: [f64; MAX_KNOTS],
    /// Impulse from arrival to the start of each segment, Pa·s.
    knot_cum: [f64; MAX_KNOTS],
    /// Number of linear segments (0 to 3).
    segments: u8,
    /// End of the linear part, s.
    linear_end: f64,
    /// Impulse of the linear part, Pa·s.
    linear_total: f64,
    friedlander: Option<FriedlanderPart>,
    /// Time after which the pressure is zero, s.
    end: f64,
    /// Impulse of the whole pulse, Pa·s.
    total: f64,
}

impl Pulse {
    /// The pulse that is zero everywhere.
    pub const ZERO: Self = Self {
        knot_t: [0.0; MAX_KNOTS],
        knot_p: [0.0; MAX_KNOTS],
        knot_slope: [0.0; MAX_KNOTS],
        knot_cum: [0.0; MAX_KNOTS],
        segments: 0,
        linear_end: 0.0,
        linear_total: 0.0,
        friedlander: None,
        end: 0.0,
        total: 0.0,
    };

    /// A continuous piecewise-linear pulse through `knots` `(τ s, p Pa)`, zero after the last knot
    /// (a jump to zero there if its pressure is not zero). The first knot must be at `τ = 0`; times
    /// must increase strictly; at most four knots.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a non-finite value, a first time other than 0,
    /// non-increasing times, or more than four knots (or fewer than two).
    pub fn piecewise_linear(knots: &[(f64, f64)]) -> Result<Self, BlastError> {
        if knots.len() < 2 || knots.len() > MAX_KNOTS {
            return Err(BlastError::invalid(
                "knot_count",
                knots.len() as f64,
                "2 to 4 knots",
            ));
        }
        if knots[0].0 != 0.0 {
            return Err(BlastError::invalid(
                "first_knot_time_s",
                knots[0].0,
                "exactly 0",
            ));
        }
        for (i, &(t, p)) in knots.iter().enumerate() {
            crate::error::finite("knot_pressure_pa", p)?;
            crate::error::finite("knot_time_s", t)?;
            if i > 0 && t <= knots[i - 1].0 {
                return Err(BlastError::invalid(
                    "knot_time_s",
                    t,
                    "strictly increasing knot times",
                ));
            }
        }
        Ok(Self::from_knots_unchecked(knots, None))
    }

    /// Builds from knots already known to be valid (times strictly increasing from 0).
    fn from_knots_unchecked(knots: &[(f64, f64)], friedlander: Option<FriedlanderPart>) -> Self {
        let mut pulse = Self::ZERO;
        let mut cum = 0.0;
        for (k, w) in knots.windows(2).enumerate() {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            let slope = (p1 - p0) / (t1 - t0);
            pulse.knot_t[k] = t0;
            pulse.knot_p[k] = p0;
            pulse.knot_slope[k] = slope;
            pulse.knot_cum[k] = cum;
            cum += 0.5 * (p0 + p1) * (t1 - t0);
        }
        pulse.segments = knots.len().saturating_sub(1) as u8;
        pulse.linear_end = knots.last().map_or(0.0, |k| k.0);
        pulse.linear_total = cum;
        pulse.friedlander = friedlander;
        let (f_end, f_total) = friedlander.map_or((0.0, 0.0), |f| (f.end, f.total));
        pulse.end = if pulse.linear_end > f_end {
            pulse.linear_end
        } else {
            f_end
        };
        pulse.total = cum + f_total;
        pulse
    }

    /// Period-preserving triangle: `peak` Pa at arrival, zero at `duration` s.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] unless `peak ≥ 0` and `duration > 0`, both finite.
    pub fn triangular(peak: f64, duration: f64) -> Result<Self, BlastError> {
        let peak = non_negative("peak_pa", peak)?;
        let duration = positive("duration_s", duration)?;
        Ok(Self::from_knots_unchecked(
            &[(0.0, peak), (duration, 0.0)],
            None,
        ))
    }

    /// Impulse-preserving triangle: `peak` Pa at arrival, duration `2 impulse / peak`.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] unless both are finite and > 0.
    pub fn triangular_impulse_preserving(peak: f64, impulse: f64) -> Result<Self, BlastError> {
        let w = Waveform::triangular_impulse_preserving(peak, impulse)?;
        Ok(Self::from_waveform_unchecked(peak, &w))
    }

    /// Modified Friedlander pulse with peak `peak` Pa, positive duration `duration` s and the
    /// decay fitted to the positive impulse `impulse` Pa·s; with or without negative phase.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] unless all three are finite and > 0.
    pub fn friedlander(
        peak: f64,
        duration: f64,
        impulse: f64,
        negative_phase: bool,
    ) -> Result<Self, BlastError> {
        let w = Waveform::friedlander_fitted(peak, duration, impulse, negative_phase)?;
        Ok(Self::from_waveform_unchecked(peak, &w))
    }

    /// `peak · w(τ)` for a [`Waveform`] (the quasi-static drag pulse when `peak = C_d q`).
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for a negative or non-finite peak or an invalid waveform.
    pub fn from_waveform(peak: f64, waveform: &Waveform) -> Result<Self, BlastError> {
        non_negative("peak_pa", peak)?;
        waveform.validate()?;
        Ok(Self::from_waveform_unchecked(peak, waveform))
    }

    fn from_waveform_unchecked(peak: f64, waveform: &Waveform) -> Self {
        Self::translatory_unchecked(0.0, 0.0, peak, waveform)
    }

    /// The translatory front-face pulse of paper Fig 6: `reflected_peak` (`C_r P_s`, Pa) at
    /// arrival, falling linearly to the drag pressure over `clearing_time` s, superposed on
    /// `drag_peak · w(τ)` (`C_d q`). See the module docs; `clearing_time` is clamped to the
    /// waveform's positive duration, and a reflected peak below the drag peak adds nothing.
    ///
    /// # Errors
    /// [`BlastError::InvalidParameter`] for negative or non-finite pressures or clearing time, or
    /// an invalid waveform.
    pub fn translatory(
        reflected_peak: f64,
        clearing_time: f64,
        drag_peak: f64,
        waveform: &Waveform,
    ) -> Result<Self, BlastError> {
        non_negative("reflected_peak_pa", reflected_peak)?;
        non_negative("clearing_time_s", clearing_time)?;
        non_negative("drag_peak_pa", drag_peak)?;
        waveform.validate()?;
        Ok(Self::translatory_unchecked(
            reflected_peak,
            clearing_time,
            drag_peak,
            waveform,
        ))
    }

    /// Inputs are finite, non-negative; the waveform is valid.
    pub(crate) fn translatory_unchecked(
        reflected_peak: f64,
        clearing_time: f64,
        drag_peak: f64,
        waveform: &Waveform,
    ) -> Self {
        let duration = waveform.positive_duration();
        let tc = if clearing_time < duration {
            clearing_time
        } else {
            duration
        };
        let excess = if reflected_peak > drag_peak {
            reflected_peak - drag_peak
        } else {
            0.0
        };
        let has_excess = excess > 0.0 && tc > 0.0;
        match *waveform {
            Waveform::Triangular { duration } => {
                if !has_excess {
                    Self::from_knots_unchecked(&[(0.0, drag_peak), (duration, 0.0)], None)
                } else if tc < duration {
                    let at_tc = drag_peak * (1.0 - tc / duration);
                    Self::from_knots_unchecked(
                        &[(0.0, excess + drag_peak), (tc, at_tc), (duration, 0.0)],
                        None,
                    )
                } else {
                    Self::from_knots_unchecked(&[(0.0, excess + drag_peak), (duration, 0.0)], None)
                }
            }
            Waveform::Friedlander {
                duration,
                decay,
                negative_phase,
            } => {
                let f = (drag_peak > 0.0)
                    .then(|| FriedlanderPart::new(drag_peak, duration, decay, negative_phase));
                if has_excess {
                    Self::from_knots_unchecked(&[(0.0, excess), (tc, 0.0)], f)
                } else {
                    Self::from_knots_unchecked(&[], f)
                }
            }
        }
    }

    /// This pulse with every pressure multiplied by `factor` (≥ 0; the occlusion shadow factor).
    pub fn scaled(&self, factor: f64) -> Self {
        let mut p = *self;
        for k in 0..MAX_KNOTS {
            p.knot_p[k] *= factor;
            p.knot_slope[k] *= factor;
            p.knot_cum[k] *= factor;
        }
        p.linear_total *= factor;
        if let Some(f) = &mut p.friedlander {
            f.amplitude *= factor;
            f.total *= factor;
        }
        p.total *= factor;
        p
    }

    /// Pressure (Pa) at `tau` seconds after arrival; zero before arrival and after [`Self::end`].
    /// Right-continuous: `pressure(0)` is the peak.
    pub fn pressure(&self, tau: f64) -> f64 {
        if tau.is_nan() || tau < 0.0 || tau >= self.end {
            return 0.0;
        }
        let mut p = 0.0;
        if tau < self.linear_end {
            let k = self.segment(tau);
            p += self.knot_p[k] + self.knot_slope[k] * (tau - self.knot_t[k]);
        }
        if let Some(f) = &self.friedlander {
            p += f.pressure(tau);
        }
        p
    }

    #[inline]
    fn segment(&self, tau: f64) -> usize {
        let mut k = 0;
        while k + 1 < self.segments as usize && tau >= self.knot_t[k + 1] {
            k += 1;
        }
        k
    }

    /// `∫_0^tau p dτ` (Pa·s): zero for `tau ≤ 0`, [`Self::total_impulse`] for `tau ≥ end`.
    #[inline]
    pub fn cumulative(&self, tau: f64) -> f64 {
        if tau.is_nan() || tau <= 0.0 {
            return 0.0;
        }
        if tau >= self.end {
            return self.total;
        }
        let mut c = if tau >= self.linear_end {
            self.linear_total
        } else {
            let k = self.segment(tau);
            let d = tau - self.knot_t[k];
            self.knot_cum[k] + d * (self.knot_p[k] + (0.5 * self.knot_slope[k]) * d)
        };
        if let Some(f) = &self.friedlander {
            c += f.cumulative(tau);
        }
        c
    }

    /// The linear segment holding `tau` (≥ 0) for a pulse without a Friedlander part, as
    /// `(start, end, pressure at start, half slope, cumulative at start)`: on `[start, end)` the
    /// cumulative integral is `cum + d (p + h d)`, `d = tau − start`, with the same bits as
    /// [`Self::cumulative`]. `None` with a Friedlander part or past the linear part.
    #[inline]
    pub(crate) fn linear_segment(&self, tau: f64) -> Option<(f64, f64, f64, f64, f64)> {
        if self.friedlander.is_some() || tau.is_nan() || tau < 0.0 || tau >= self.linear_end {
            return None;
        }
        let k = self.segment(tau);
        let end = if k + 1 < self.segments as usize {
            self.knot_t[k + 1]
        } else {
            self.linear_end
        };
        Some((
            self.knot_t[k],
            end,
            self.knot_p[k],
            0.5 * self.knot_slope[k],
            self.knot_cum[k],
        ))
    }

    /// Exact impulse per unit area `∫_{tau0}^{tau1} p dτ` (Pa·s) over an interval of times since
    /// arrival (negative times contribute nothing). Negative when `tau1 < tau0`.
    pub fn impulse(&self, tau0: f64, tau1: f64) -> f64 {
        self.cumulative(tau1) - self.cumulative(tau0)
    }

    /// Impulse per unit area of the whole pulse, Pa·s (the negative phase included when present).
    pub fn total_impulse(&self) -> f64 {
        self.total
    }

    /// Time after arrival (s) after which the pressure is zero: the pulse's loading time.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Pressure at arrival, Pa.
    pub fn peak(&self) -> f64 {
        self.pressure(0.0)
    }
}

impl Default for Pulse {
    fn default() -> Self {
        Self::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math;

    /// Composite Simpson with many intervals per smooth piece (reference integral).
    fn simpson(p: &Pulse, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = p.pressure(a) + p.pressure(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * p.pressure(a + i as f64 * h);
        }
        s * h / 3.0
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn triangle_variants() {
        let t = Pulse::triangular(1000.0, 0.01).unwrap();
        assert_eq!(t.peak(), 1000.0);
        assert!(rel(t.total_impulse(), 5.0) < 1e-15);
        assert!(rel(t.pressure(0.005), 500.0) < 1e-12);
        assert_eq!(t.pressure(0.01), 0.0);
        let i = Pulse::triangular_impulse_preserving(1000.0, 3.0).unwrap();
        assert!(rel(i.total_impulse(), 3.0) < 1e-15);
        assert!(rel(i.end(), 0.006) < 1e-15);
        assert!(Pulse::triangular(-1.0, 1.0).is_err());
        assert!(Pulse::triangular_impulse_preserving(1.0, f64::NAN).is_err());
    }

    #[test]
    fn friedlander_fit_matches_impulse_and_integral() {
        // I/(P T) = 0.3 → b ≈ 1.5-ish; the positive impulse must be I.
        let (p, t, i) = (2.0e5, 4e-3, 0.3 * 2.0e5 * 4e-3);
        let f = Pulse::friedlander(p, t, i, false).unwrap();
        assert!(rel(f.cumulative(t), i) < 1e-10, "{}", f.cumulative(t));
        assert!(rel(f.total_impulse(), simpson(&f, 0.0, t, 20000)) < 1e-10);
        assert!(f.pressure(t * 0.999) > 0.0);
        assert_eq!(f.end(), t);
        let n = Pulse::friedlander(p, t, i, true).unwrap();
        assert!(n.end() > t);
        assert!(n.pressure(1.5 * t) < 0.0);
        // Negative impulse of the untruncated wave is −P T e^(−b)/b²; truncation keeps 99.9 %.
        let Waveform::Friedlander { decay: b, .. } =
            Waveform::friedlander_fitted(p, t, i, true).unwrap()
        else {
            unreachable!()
        };
        let neg = n.total_impulse() - i;
        let expected = -p * t * math::exp(-b) / (b * b);
        assert!(rel(neg, expected) < 1.1e-3, "{neg} vs {expected}");
        let reference =
            simpson(&n, 0.0, t, 20000) + simpson(&n, t, n.end() * (1.0 - 1e-13), 200000);
        assert!(
            rel(n.total_impulse(), reference) < 1e-9,
            "{} vs {reference}",
            n.total_impulse()
        );
    }

    #[test]
    fn friedlander_clamps_when_triangle_impulse_exceeded() {
        let f = Pulse::friedlander(1.0, 1.0, 0.7, false).unwrap();
        assert!(f.total_impulse() < 0.5 && f.total_impulse() > 0.4998);
    }

    #[test]
    fn translatory_shape() {
        let w = Waveform::Triangular { duration: 0.01 };
        // C_r P_s = 5e5, C_d q = 1e5, t_c = 1 ms.
        let p = Pulse::translatory(5e5, 1e-3, 1e5, &w).unwrap();
        assert_eq!(p.peak(), 5e5);
        assert!(rel(p.pressure(1e-3), 1e5 * 0.9) < 1e-12);
        assert!(rel(p.pressure(5e-3), 1e5 * 0.5) < 1e-12);
        let expected = 0.5 * 4e5 * 1e-3 + 0.5 * 1e5 * 0.01;
        assert!(rel(p.total_impulse(), expected) < 1e-14);
        // Clearing time longer than the pulse: the excess is cut at the duration.
        let long = Pulse::translatory(5e5, 1.0, 1e5, &w).unwrap();
        assert!(rel(long.total_impulse(), 0.5 * 5e5 * 0.01) < 1e-14);
        // Friedlander drag: same reflected excess.
        let wf = Waveform::friedlander_fitted(1e5, 0.01, 0.3 * 1e5 * 0.01, false).unwrap();
        let pf = Pulse::translatory(5e5, 1e-3, 1e5, &wf).unwrap();
        assert!(rel(pf.peak(), 5e5) < 1e-12);
        assert!(rel(pf.total_impulse(), 0.5 * 4e5 * 1e-3 + 0.3 * 1e5 * 0.01) < 1e-10);
        // Quasi-static: only the drag.
        let q = Pulse::from_waveform(1e5, &w).unwrap();
        assert!(rel(q.total_impulse(), 500.0) < 1e-14);
    }

    #[test]
    fn step_sums_are_exact_for_any_dt() {
        let w = Waveform::friedlander_fitted(1e5, 0.01, 0.25 * 1e5 * 0.01, true).unwrap();
        let pulses = [
            Pulse::translatory(5e5, 1.3e-3, 1e5, &Waveform::Triangular { duration: 0.01 }).unwrap(),
            Pulse::translatory(5e5, 1.3e-3, 1e5, &w).unwrap(),
        ];
        for p in pulses {
            for dt in [1e-5, 3.3e-4, 7.77e-4, 2.9e-3, 0.1] {
                // Arrival at a time that is not a multiple of dt.
                let t_arrival = 0.37 * dt + 2.0 * dt;
                let mut sum = 0.0;
                let mut t = 0.0;
                while t < t_arrival + p.end() + dt {
                    sum += p.impulse(t - t_arrival, t + dt - t_arrival);
                    t += dt;
                }
                assert!(rel(sum, p.total_impulse()) < 1e-12, "dt {dt}: {sum}");
            }
        }
    }

    #[test]
    fn scaled_and_piecewise() {
        let p = Pulse::piecewise_linear(&[(0.0, 10.0), (1.0, 4.0), (3.0, 0.0)]).unwrap();
        assert!(rel(p.total_impulse(), 7.0 + 4.0) < 1e-15);
        let s = p.scaled(0.5);
        assert!(rel(s.total_impulse(), 5.5) < 1e-15);
        assert!(rel(s.impulse(0.5, 2.0), 0.5 * p.impulse(0.5, 2.0)) < 1e-15);
        assert!(Pulse::piecewise_linear(&[(0.0, 1.0), (0.0, 1.0)]).is_err());
        assert!(Pulse::piecewise_linear(&[(0.1, 1.0), (1.0, 1.0)]).is_err());
        assert_eq!(Pulse::ZERO.impulse(-1.0, 1.0), 0.0);
    }
}
