//! The pane's pressure–impulse (P–I) diagram: the pairs of peak pressure and impulse of a blast
//! pulse that just break it, the curve blast engineers read a glazing's breakage from.
//!
//! The pulse is the ideal blast load, a uniform pressure rising at once to `p` and falling
//! linearly to zero over `t_d = 2 i / p` (impulse `i`). Its peak stress is the static stress
//! under `p` times the dynamic load factor of the pane's first mode ([`Sdof`], Biggs), so the
//! pane breaks when `DLF(t_d / T) · p ≥ p_s`, `p_s` the static breaking pressure
//! ([`Pane::breaking_pressure`], Roark's coefficients; the Navier field agrees within
//! 0.07 %). The curve has two asymptotes, both in closed form:
//!
//! - **pressure** `p_s / 2`: a long pulse is a load applied at once and held, DLF → 2 (a
//!   slowly rising load would need the whole `p_s`);
//! - **impulse** `p_s / ω`: a short pulse acts by its impulse alone, `y_max = i A / (K_LM m ω)`,
//!   which reaches the breaking deflection `p_s A / k` at `i = p_s / ω` (`ω² = k / (K_LM m)`).
//!
//! Pulses above and to the right of the curve break the pane; those below or left of it (or
//! left of the impulse asymptote, or below the pressure one, whatever the other) do not.

use alloc::vec::Vec;

use blast_core::pulse::Pulse;

use super::navier::Plate;
use super::sdof::Sdof;
use super::{StressError, positive};
use crate::math;
use crate::pane::Pane;

/// One point of the breakage threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiPoint {
    /// The pulse's impulse, Pa·s.
    pub impulse: f64,
    /// Its peak pressure, Pa.
    pub pressure: f64,
}

/// The P–I curve's two asymptotes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiAsymptotes {
    /// The least peak pressure that breaks the pane, whatever the impulse: `p_s / 2`, Pa.
    pub pressure: f64,
    /// The least impulse that breaks it, whatever the pressure: `p_s / ω`, Pa·s.
    pub impulse: f64,
}

/// The impulses of [`pressure_impulse_curve`] run from this many times the impulse asymptote…
const FIRST_IMPULSE: f64 = 1.01;
/// … to this many times it (the pressure there is within 1 % of its asymptote).
const LAST_IMPULSE: f64 = 100.0;

/// The static breaking pressure and the first mode's circular frequency of `pane`.
fn pane_basics(pane: &Pane) -> Result<(f64, Sdof), StressError> {
    positive("width", pane.width)?;
    positive("height", pane.height)?;
    positive("thickness", pane.thickness)?;
    positive("breaking_stress", pane.material.breaking_stress)?;
    positive("density", pane.material.density)?;
    let plate = Plate::new(
        pane.width,
        pane.height,
        pane.thickness,
        pane.material.youngs_modulus,
    )?;
    let sdof = Sdof::for_plate(&plate, pane.material.density)?;
    Ok((pane.breaking_pressure(), sdof))
}

/// The asymptotes of `pane`'s P–I curve (see the [module docs](self)).
///
/// # Errors
///
/// [`StressError::OutOfRange`] for a pane dimension or material constant that is not finite
/// and > 0.
pub fn pi_asymptotes(pane: &Pane) -> Result<PiAsymptotes, StressError> {
    let (p_s, sdof) = pane_basics(pane)?;
    Ok(PiAsymptotes {
        pressure: 0.5 * p_s,
        impulse: p_s / sdof.omega(),
    })
}

/// `points` (2 to 4096) points of `pane`'s breakage threshold, impulses ascending and evenly
/// spaced in their logarithm from 1.01 to 100 times the impulse asymptote, each with the peak
/// pressure that just breaks the pane (to 10⁻⁹, by bisection of the dynamic response, which
/// is exact for the triangle to 10⁻⁴ of its DLF): the pressures descend from far above the
/// pressure asymptote to within 1 % of it.
///
/// # Errors
///
/// As [`pi_asymptotes`], and [`StressError::OutOfRange`] for `points` out of range.
pub fn pressure_impulse_curve(pane: &Pane, points: usize) -> Result<Vec<PiPoint>, StressError> {
    if !(2..=4096).contains(&points) {
        return Err(StressError::out_of_range(
            "points",
            points as f64,
            "points in 2..=4096",
        ));
    }
    let (p_s, sdof) = pane_basics(pane)?;
    let i_star = p_s / sdof.omega();
    // The peak stress over the breaking stress of the pulse (p, i): DLF · p / p_s, by the
    // response of the pane's own SDOF to the triangle (the area cancels).
    let ratio = |p: f64, i: f64| -> Result<f64, StressError> {
        let pulse = Pulse::triangular(p, 2.0 * i / p).map_err(StressError::Blast)?;
        let peak = sdof.respond_to_pulse(&pulse, 1.0)?;
        Ok(sdof.dynamic_load_factor(&peak, p) * p / p_s)
    };
    let mut curve = Vec::with_capacity(points);
    let span = math::ln(LAST_IMPULSE / FIRST_IMPULSE);
    for k in 0..points {
        let i = i_star * FIRST_IMPULSE * math::exp(span * k as f64 / (points - 1) as f64);
        // Bracket: at p_s / 2 the DLF (≤ 2) cannot break it; above, double until it does
        // (it must: as p grows the pulse tends to the impulse i > i*).
        let (mut lo, mut hi) = (0.5 * p_s, p_s);
        while ratio(hi, i)? < 1.0 {
            lo = hi;
            hi *= 2.0;
            if hi > 1e12 * p_s {
                return Err(StressError::out_of_range(
                    "impulse",
                    i,
                    "an impulse the bisection can bracket",
                ));
            }
        }
        while hi - lo > 1e-9 * hi {
            let mid = math::sqrt(lo * hi);
            if ratio(mid, i)? < 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        curve.push(PiPoint {
            impulse: i,
            pressure: hi,
        });
    }
    Ok(curve)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pane::Material;

    fn pane() -> Pane {
        Pane {
            width: 1.2,
            height: 1.5,
            thickness: 0.006,
            material: Material::GLASS,
        }
    }

    /// The asymptotes against the pane's own response: the pressure one is half Roark's
    /// static breaking pressure; at the impulse one a very short pulse (a thousandth of a
    /// period) just reaches the breaking stress, and 2 % less impulse does not. ω itself is
    /// within 5 % of the exact first mode of the plate, π² (1/a² + 1/b²) √(D / ρt).
    #[test]
    fn the_asymptotes_are_half_the_static_pressure_and_its_ratio_to_omega() {
        let p = pane();
        let a = pi_asymptotes(&p).unwrap();
        let p_s = p.breaking_pressure();
        // Roark 11.4 case 1a, a/b = 1.25: β between 0.3762 (1.2) and 0.4530 (1.4).
        let beta = 45e6 * 0.006 * 0.006 / (p_s * 1.2 * 1.2);
        assert!(beta > 0.376 && beta < 0.453, "β {beta}");
        assert!((a.pressure - 0.5 * p_s).abs() < 1e-12 * p_s);
        let (_, sdof) = pane_basics(&p).unwrap();
        let short = |i: f64| {
            let td = 1e-3 * sdof.period();
            let pressure = 2.0 * i / td;
            let pulse = Pulse::triangular(pressure, td).unwrap();
            let peak = sdof.respond_to_pulse(&pulse, 1.0).unwrap();
            sdof.dynamic_load_factor(&peak, pressure) * pressure / p_s
        };
        assert!(
            (short(a.impulse) - 1.0).abs() < 1e-3,
            "{}",
            short(a.impulse)
        );
        assert!(short(0.98 * a.impulse) < 1.0);
        let d = 70e9 * 0.006_f64.powi(3) / (12.0 * (1.0 - 0.22 * 0.22));
        let omega = core::f64::consts::PI.powi(2)
            * (1.0 / (1.2 * 1.2) + 1.0 / (1.5 * 1.5))
            * math::sqrt(d / (2500.0 * 0.006));
        assert!(
            (sdof.omega() / omega - 1.0).abs() < 0.05,
            "{} vs {omega}",
            sdof.omega()
        );
    }

    /// The curve lies between its asymptotes and tends to both; on it the pane just breaks (a
    /// pulse 1 % weaker in pressure holds); pressures fall as impulses rise.
    #[test]
    fn the_curve_falls_from_the_impulse_asymptote_to_the_pressure_one() {
        let p = pane();
        let a = pi_asymptotes(&p).unwrap();
        let curve = pressure_impulse_curve(&p, 24).unwrap();
        assert_eq!(curve.len(), 24);
        for w in curve.windows(2) {
            assert!(w[1].impulse > w[0].impulse);
            assert!(w[1].pressure <= w[0].pressure, "{w:?}");
        }
        for pt in &curve {
            assert!(pt.impulse > a.impulse && pt.pressure > a.pressure, "{pt:?}");
        }
        let first = curve[0];
        let last = curve[curve.len() - 1];
        assert!((first.impulse / a.impulse - 1.01).abs() < 1e-9);
        assert!(first.pressure > 5.0 * a.pressure, "{first:?}");
        assert!(last.pressure < 1.02 * a.pressure, "{last:?} against {a:?}");
        // On the curve the pane breaks, just: 1 % less pressure at the same impulse holds.
        let (p_s, sdof) = pane_basics(&p).unwrap();
        for pt in [curve[3], curve[12], curve[20]] {
            let stress = |pressure: f64| {
                let pulse = Pulse::triangular(pressure, 2.0 * pt.impulse / pressure).unwrap();
                let peak = sdof.respond_to_pulse(&pulse, 1.0).unwrap();
                sdof.dynamic_load_factor(&peak, pressure) * pressure / p_s
            };
            assert!(stress(pt.pressure) >= 1.0 - 1e-9, "{pt:?}");
            assert!(stress(0.99 * pt.pressure) < 1.0, "{pt:?}");
        }
    }

    #[test]
    fn bad_panes_and_point_counts_are_named() {
        let e = pressure_impulse_curve(&pane(), 1).unwrap_err();
        assert!(alloc::format!("{e}").contains("points"), "{e}");
        let thin = Pane {
            thickness: 0.0,
            ..pane()
        };
        let e = pi_asymptotes(&thin).unwrap_err();
        assert!(alloc::format!("{e}").contains("thickness"), "{e}");
    }
}
