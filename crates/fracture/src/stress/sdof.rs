//! The pane's dynamic response: an undamped single-degree-of-freedom model of its first mode
//! (Biggs, *Introduction to Structural Dynamics*, 1964, ch. 5; see the [module docs](super)).
//!
//! `K_LM m ÿ + k y = F(t)`, `y` the centre deflection, `y(0) = ẏ(0) = 0`. The load history is
//! given by its exact impulse over any interval; over each time step the force is taken
//! constant at the step's mean (so the impulse of every step is exact), and the oscillator is
//! advanced by its exact solution for a constant force. The peak inside a step is found
//! exactly from the step's closed form, and after the load has ended the free vibration's
//! amplitude `√(y² + (ẏ/ω)²)` gives the later peak exactly. The scheme is second order in the
//! step; steps are `T/512` (coarser only for loads longer than 32 periods, and never coarser
//! than `T/8`), and a step load reaches `DLF = 2` to 10⁻⁵.

use core::f64::consts::PI;

use blast_core::pulse::Pulse;

use super::navier::Plate;
use super::{StressError, positive};
use crate::math;

/// The load factor `K_L = ∫φ dA / A = 4/π²` of the first mode `φ = sin(πx/a) sin(πy/b)`
/// (centre value 1) of a simply supported rectangular plate, for a uniform load: the share of
/// the resultant that does work on the centre deflection. Derived from the mode shape.
pub const LOAD_FACTOR: f64 = 4.0 / (PI * PI);
/// The mass factor `K_M = ∫φ² dA / A = 1/4` of the same mode.
pub const MASS_FACTOR: f64 = 0.25;
/// The load–mass factor `K_LM = K_M / K_L = π²/16 ≈ 0.617`.
pub const LOAD_MASS_FACTOR: f64 = PI * PI / 16.0;

/// Steps per natural period.
const STEPS_PER_PERIOD: f64 = 512.0;
/// Steps a long load may be cut into before the step grows past `T/512`.
const LONG_LOAD_STEPS: usize = 16_384;
/// The coarsest step, in periods (keeps `ωh < π`, so a step holds at most one crest).
const MAX_STEP_PERIODS: f64 = 0.125;
/// The most steps of one response.
pub const MAX_STEPS: usize = 1 << 24;

/// An equivalent single-degree-of-freedom system `K_LM m ÿ + k y = F(t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sdof {
    /// The total mass `m` of the element, kg (finite, > 0).
    pub mass: f64,
    /// The static stiffness `k`: the resultant of a uniform load over the deflection it
    /// causes, N/m (finite, > 0).
    pub stiffness: f64,
    /// The load–mass factor `K_LM` (finite, > 0); [`LOAD_MASS_FACTOR`] for the plate.
    pub load_mass_factor: f64,
}

/// The extremes of an [`Sdof`]'s response to one load history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdofPeak {
    /// The largest deflection along the load, m (≥ 0).
    pub max_deflection: f64,
    /// When it is reached, s from the start of the load (where equal crests repeat, as under
    /// a held load, the first one up to rounding: any of them).
    pub time_of_max: f64,
    /// The smallest deflection (the rebound, ≤ 0), m.
    pub min_deflection: f64,
    /// The time steps taken.
    pub steps: usize,
}

impl Sdof {
    /// A system from its mass, stiffness and load–mass factor.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when a value is not finite and > 0.
    pub fn new(mass: f64, stiffness: f64, load_mass_factor: f64) -> Result<Self, StressError> {
        let s = Self {
            mass,
            stiffness,
            load_mass_factor,
        };
        s.validate()?;
        Ok(s)
    }

    /// The first mode of `plate` of density `density` (kg/m³): mass `ρ t a b`, stiffness
    /// [`Plate::uniform_stiffness`], `K_LM =` [`LOAD_MASS_FACTOR`].
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when the plate or the density is out of range.
    pub fn for_plate(plate: &Plate, density: f64) -> Result<Self, StressError> {
        plate.validate()?;
        positive("density", density)?;
        Self::new(
            density * plate.thickness * plate.area(),
            plate.uniform_stiffness(),
            LOAD_MASS_FACTOR,
        )
    }

    fn validate(&self) -> Result<(), StressError> {
        positive("mass", self.mass)?;
        positive("stiffness", self.stiffness)?;
        positive("load_mass_factor", self.load_mass_factor)?;
        Ok(())
    }

    /// The natural circular frequency `ω = √(k / (K_LM m))`, rad/s.
    pub fn omega(&self) -> f64 {
        math::sqrt(self.stiffness / (self.load_mass_factor * self.mass))
    }

    /// The natural period `T = 2π / ω`, s.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega()
    }

    /// The response to a load of `duration` seconds (zero after it) whose resultant's
    /// impulse over `[t0, t1]` (N·s) is `impulse(t0, t1)`.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when the system is out of range, `duration` is not finite
    /// and ≥ 0, the load would need more than [`MAX_STEPS`] steps (longer than about two
    /// million periods: a static load), or an impulse is not finite.
    pub fn respond(
        &self,
        duration: f64,
        mut impulse: impl FnMut(f64, f64) -> f64,
    ) -> Result<SdofPeak, StressError> {
        self.validate()?;
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(StressError::out_of_range(
                "duration",
                duration,
                "a finite duration >= 0 s",
            ));
        }
        let omega = self.omega();
        let period = 2.0 * PI / omega;
        let k = self.stiffness;
        let mut steps = math::ceil(duration / period * STEPS_PER_PERIOD);
        if steps > LONG_LOAD_STEPS as f64 {
            steps = math::ceil(duration / (period * MAX_STEP_PERIODS)).max(LONG_LOAD_STEPS as f64);
        }
        if steps > MAX_STEPS as f64 {
            return Err(StressError::out_of_range(
                "duration",
                duration,
                "at most 2097152 natural periods",
            ));
        }
        let steps = steps as usize;
        let (mut y, mut v) = (0.0_f64, 0.0_f64);
        let mut peak = SdofPeak {
            max_deflection: 0.0,
            time_of_max: 0.0,
            min_deflection: 0.0,
            steps,
        };
        if steps > 0 {
            let h = duration / steps as f64;
            let (s, c) = (math::sin(omega * h), math::cos(omega * h));
            for i in 0..steps {
                let t0 = i as f64 * h;
                let t1 = if i + 1 == steps { duration } else { t0 + h };
                let j = impulse(t0, t1);
                if !j.is_finite() {
                    return Err(StressError::out_of_range(
                        "impulse",
                        j,
                        "a finite impulse in N·s",
                    ));
                }
                let ys = j / (t1 - t0) / k;
                let (u0, w0) = (y - ys, v / omega);
                let u1 = u0 * c + w0 * s;
                let w1 = -u0 * s + w0 * c;
                // u(τ) = R cos(ωτ − φ): with ωh < π the step holds at most one crest (v goes
                // from + to −) or one trough.
                if (w0 > 0.0 && w1 <= 0.0) || (w0 < 0.0 && w1 >= 0.0) {
                    let r = math::hypot(u0, w0);
                    let crest = w0 > 0.0;
                    let extreme = if crest { ys + r } else { ys - r };
                    if crest && extreme > peak.max_deflection {
                        let phi = math::atan2(w0, u0);
                        peak.max_deflection = extreme;
                        peak.time_of_max = t0 + phi / omega;
                    } else if !crest && extreme < peak.min_deflection {
                        peak.min_deflection = extreme;
                    }
                }
                y = u1 + ys;
                v = w1 * omega;
                if y > peak.max_deflection {
                    peak.max_deflection = y;
                    peak.time_of_max = t1;
                }
                peak.min_deflection = peak.min_deflection.min(y);
            }
        }
        // Free vibration after the load: y = R cos(ω(t − T_end) − φ).
        let w = v / omega;
        let r = math::hypot(y, w);
        if r > peak.max_deflection {
            let mut phi = math::atan2(w, y);
            if phi < 0.0 {
                phi += 2.0 * PI;
            }
            peak.max_deflection = r;
            peak.time_of_max = duration + phi / omega;
        }
        peak.min_deflection = peak.min_deflection.min(-r);
        Ok(peak)
    }

    /// The response to the uniform pressure pulse `pulse` over `area` m² (the resultant is
    /// `area · p(t)`).
    ///
    /// # Errors
    ///
    /// As [`Sdof::respond`], and when `area` is not finite and > 0.
    pub fn respond_to_pulse(&self, pulse: &Pulse, area: f64) -> Result<SdofPeak, StressError> {
        positive("area", area)?;
        self.respond(pulse.end(), |t0, t1| area * pulse.impulse(t0, t1))
    }

    /// The dynamic load factor of `peak` for a reference resultant `force` (N): `k y_max / F`,
    /// the peak deflection over the static deflection under `F`.
    pub fn dynamic_load_factor(&self, peak: &SdofPeak, force: f64) -> f64 {
        self.stiffness * peak.max_deflection / force
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    fn unit() -> Sdof {
        // ω = 2π: T = 1 s.
        let m = 1.0;
        Sdof::new(m, 4.0 * PI * PI * LOAD_MASS_FACTOR * m, LOAD_MASS_FACTOR).unwrap()
    }

    /// The exact peak of the triangular pulse `P (1 − t/t_d)`, by dense evaluation of its
    /// closed-form response (Biggs 1964 §2.4): `y/y_st = 1 − cos ωt + sin ωt/(ω t_d) − t/t_d`
    /// for `t ≤ t_d`, then free vibration.
    fn triangle_dlf_closed_form(td_over_t: f64) -> f64 {
        let w = 2.0 * PI;
        let td = td_over_t;
        let y = |t: f64| 1.0 - math::cos(w * t) + math::sin(w * t) / (w * td) - t / td;
        let v = |t: f64| w * math::sin(w * t) + math::cos(w * t) / td - 1.0 / td;
        let mut best: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            best = best.max(y(td * f64::from(i) / f64::from(n)));
        }
        best.max(math::hypot(y(td), v(td) / w))
    }

    #[test]
    fn triangular_pulse_dlf_matches_the_closed_form() {
        let s = unit();
        let p = 1000.0;
        for ratio in [0.1, 0.2, 0.371, 0.5, 1.0, 2.0, 5.0] {
            let pulse = Pulse::triangular(p, ratio * s.period()).unwrap();
            let r = s.respond_to_pulse(&pulse, 2.0).unwrap();
            let dlf = s.dynamic_load_factor(&r, 2.0 * p);
            let exact = triangle_dlf_closed_form(ratio);
            assert!(
                (dlf / exact - 1.0).abs() < 1e-4,
                "t_d/T = {ratio}: {dlf} vs {exact}"
            );
        }
    }

    #[test]
    fn a_long_triangle_is_a_step_load_dlf_2() {
        let s = unit();
        for ratio in [100.0, 1000.0] {
            let pulse = Pulse::triangular(1.0, ratio).unwrap();
            let r = s.respond_to_pulse(&pulse, 1.0).unwrap();
            let dlf = s.dynamic_load_factor(&r, 1.0);
            assert!((dlf - 2.0).abs() < 0.02, "{ratio}: {dlf}");
            assert!(dlf < 2.0);
            // The first crest comes half a period after the load.
            assert!((r.time_of_max - 0.5).abs() < 0.02, "{}", r.time_of_max);
        }
        // A true step held for 100 periods: exactly 2.
        let step = Pulse::piecewise_linear(&[(0.0, 1.0), (100.25, 1.0)]).unwrap();
        let r = s.respond_to_pulse(&step, 1.0).unwrap();
        assert!((s.dynamic_load_factor(&r, 1.0) - 2.0).abs() < 1e-5);
    }

    #[test]
    fn ramped_loads_follow_the_rise_time_formula_and_a_slow_one_is_static() {
        // Rise to P over t_r, then constant: DLF = 1 + |sin(π t_r/T)| / (π t_r/T)
        // (Biggs 1964 §2.4, the ramp-and-hold load).
        let s = unit();
        for tr in [0.25, 0.75, 1.5, 20.5] {
            let hold = tr + 40.0;
            let pulse = Pulse::piecewise_linear(&[(0.0, 0.0), (tr, 1.0), (hold, 1.0)]).unwrap();
            let r = s.respond_to_pulse(&pulse, 1.0).unwrap();
            let dlf = s.dynamic_load_factor(&r, 1.0);
            let x = PI * tr;
            let exact = 1.0 + math::sin(x).abs() / x;
            assert!((dlf - exact).abs() < 1e-4, "t_r/T = {tr}: {dlf} vs {exact}");
        }
    }

    #[test]
    fn a_short_pulse_is_an_impulse_whatever_its_shape() {
        let s = unit();
        let area = 3.0;
        let (p, i) = (1e5, 30.0);
        // Friedlander of duration T/100 and the impulse-preserving triangle (0.6 × as long).
        let f = Pulse::friedlander(p, 0.01, i, false).unwrap();
        let t = Pulse::triangular_impulse_preserving(p, i).unwrap();
        assert!((f.total_impulse() / i - 1.0).abs() < 1e-6);
        let impulsive = area * i / (s.load_mass_factor * s.mass * s.omega());
        for pulse in [f, t] {
            let r = s.respond_to_pulse(&pulse, area).unwrap();
            assert!(
                (r.max_deflection / impulsive - 1.0).abs() < 0.01,
                "{} vs {impulsive}",
                r.max_deflection
            );
            // Undamped: the rebound is as large as the peak.
            assert!((r.min_deflection + r.max_deflection).abs() < 1e-3 * r.max_deflection);
            // The crest is a quarter period after the (short) pulse.
            assert!((r.time_of_max - 0.25).abs() < 0.01, "{}", r.time_of_max);
        }
    }

    #[test]
    fn plate_period_is_close_to_the_exact_first_mode() {
        // Exact: ω₁₁ = π² (1/a² + 1/b²) √(D / (ρ t)). The SDOF's static stiffness includes the
        // higher modes' static deflection, so it is a little stiffer: 1.2 % at a/b = 1, 2.5 %
        // at a/b = 2.
        for (a, b) in [(1.0, 1.0), (1.5, 1.0), (1.0, 2.0)] {
            let plate = Plate::new(a, b, 0.006, 70e9).unwrap();
            let rho = 2500.0;
            let s = Sdof::for_plate(&plate, rho).unwrap();
            let exact = PI
                * PI
                * (1.0 / (a * a) + 1.0 / (b * b))
                * math::sqrt(plate.flexural_rigidity() / (rho * plate.thickness));
            let ratio = s.omega() / exact;
            assert!(ratio > 1.0 && ratio < 1.03, "{a} × {b}: {ratio}");
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        assert!(Sdof::new(-1.0, 1.0, 0.6).is_err());
        let e = Sdof::new(1.0, f64::NAN, 0.6).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid stiffness NaN: expected a finite value > 0"
        );
        let s = unit();
        assert!(s.respond(f64::INFINITY, |_, _| 0.0).is_err());
        assert!(s.respond(1.0, |_, _| f64::NAN).is_err());
        assert!(s.respond(1e9, |_, _| 0.0).is_err());
        let none = s.respond(0.0, |_, _| 1.0).unwrap();
        assert_eq!(none.max_deflection, 0.0);
        assert!(
            s.respond_to_pulse(&Pulse::triangular(1.0, 1.0).unwrap(), 0.0)
                .is_err()
        );
    }
}
