//! The reflection coefficient C_r(α, P_s) of a blast front striking a rigid surface obliquely
//! (the paper's Fig. 5; UFC 3-340-02 Fig. 2-193).
//!
//! # Convention
//!
//! The **angle of incidence** α is the angle between the direction in which the front propagates
//! and the surface normal (pointing into the air): α = 0 is head-on (normal) reflection, α = π/2
//! grazing (side-on) incidence. All angles are in **radians**. C_r = P_r(α)/P_s, both
//! overpressures; C_r(0) is the normal reflection coefficient and C_r(π/2) = 1.
//!
//! # The model
//!
//! **Regular reflection** (α below the transition angle α_t): two-shock theory for an ideal gas
//! with γ = 1.4 (the standard oblique-shock relations). In the frame that moves
//! with the point where the incident front meets the wall, air arrives along the wall at Mach
//! M1 = M_s / sin α and crosses the incident shock (wave angle α), which turns it towards the wall
//! by θ1 (the θ–β–M relation); the reflected shock must turn the flow, now at Mach M2, back by
//! θ1. Its pressure ratio gives the wall pressure p3 and C_r = (p3 − P0)/P_s. The weak reflected
//! shock is found by bisection on its normal Mach number between 1 and the detachment value
//! (robust; it stops at a relative width of 1e-14, about 50 halvings).
//!
//! **Transition**: regular reflection is impossible once θ1 exceeds the largest deflection
//! θ_max(M2) an oblique shock can give (the detachment criterion), which fixes α_t(P_s): 39.97°
//! for strong shocks, rising to 65.6° at 1 psi and towards 90° in the acoustic limit. α_t is
//! found by bisection on α (44 halvings of [0, π/2], to 1e-13 rad; θ_max in closed form). Near detachment the regular
//! reflection pressure rises steeply: for weak shocks C_r climbs from about 2 to about 2.9, above
//! the normal coefficient — the rise before and at the transition that the UFC chart shows.
//!
//! **Mach reflection** (α_t ≤ α ≤ π/2): the Mach stem, at the wall, is a shock normal to the wall
//! whose foot travels along the wall at the speed U/sin α of the incident front's trace (exactly
//! that speed when the triple-point path is at zero angle to the wall, as at the transition). A
//! normal shock of Mach number M_s/sin α has the reflection coefficient
//! C_stem = 1 + cot²α · M_s²/(M_s² − 1): its excess over 1 is proportional to **cot²α** for every
//! shock strength. The model keeps that angular law and fixes its amplitude by continuity with
//! regular reflection at α_t:
//!
//! ```text
//! C_r(α) = 1 + (C_r(α_t) − 1) · (cot α / cot α_t)²      for α ≥ α_t
//! ```
//!
//! so C_r is continuous at the transition, peaks there (at the regular-reflection detachment
//! value) and falls to exactly 1 at grazing incidence. (The full normal-stem value would jump
//! above the regular value at α_t; holding the amplitude to the regular value is the
//! conservative, continuous choice.)
//!
//! **Real air**: ideal-gas theory caps the normal coefficient at 8, while the Kingery–Bulmash fit
//! (real air) reaches about 13 near the charge. The caller passes the normal coefficient it wants
//! (normally the Kingery–Bulmash P_r/P_s at the same Z), and the ideal-gas curve is mapped onto
//! it affinely in its excess over 1:
//!
//! ```text
//! C_r(α) = 1 + (C_ideal(α) − 1) · (C_normal − 1) / (C_ideal(0) − 1)
//! ```
//!
//! which keeps the theory's shape, makes C_r(0) equal the given normal coefficient and keeps
//! C_r(π/2) = 1.
//!
//! Sources: the oblique-shock relations (NACA Report 1135, *Equations, Tables and Charts for
//! Compressible Flow*, 1953), von Neumann's two-shock theory and detachment criterion (as in Ben-Dor,
//! *Shock Wave Reflection Phenomena*, 2007), whose critical angles the tests check (39.97° for
//! a strong shock, 65.6° at 1 psi). CONWEP's cos²-blend has no Mach-stem effect
//! and is used in the tests only as a comparison in the regular region.
//!
//! # Cost
//!
//! A call does two bisections of closed-form arithmetic (about 100 evaluations of square roots
//! and one sine/cosine pair each: microseconds, as `benches/curves.rs` measures); the simulation calls it once per panel when the front strikes.

use core::f64::consts::FRAC_PI_2;

use crate::BlastError;
use crate::curves::{self, Burst};
use crate::math::{sin, sqrt, tan};
use crate::rankine_hugoniot::{self as rh, AMBIENT_PRESSURE, GAMMA};

/// Smallest side-on overpressure (Pa) the theory is evaluated at; smaller ones (and NaN, zero,
/// negative) are raised to it. It is deep in the acoustic limit (C_r = 2 to 1e-6).
const MIN_OVERPRESSURE: f64 = 1e-6 * AMBIENT_PRESSURE;
/// Largest side-on overpressure (Pa) the theory is evaluated at; larger ones are lowered to it
/// (the strong-shock limit is reached long before).
const MAX_OVERPRESSURE: f64 = 1e6 * AMBIENT_PRESSURE;
/// Below this angle (rad) the regular-reflection coefficient equals its normal limit to ~1e-12.
const MIN_ANGLE: f64 = 1e-6;

/// C_r = P_r(α)/P_s for angle of incidence `angle_of_incidence` (radians, 0 = head-on, π/2 =
/// grazing), side-on overpressure `side_on_overpressure` (Pa), and the normal-reflection
/// coefficient `normal_coefficient` (the Kingery–Bulmash P_r/P_s at the same Z), which is C_r(0).
///
/// Angles outside [0, π/2] are clamped (NaN reads as 0). Overpressures are clamped to
/// [1e-6, 1e6] atmospheres (NaN reads as the lower bound). A `normal_coefficient` below 1 is
/// raised to 1 and a NaN or infinite one replaced by the ideal-gas value. The result is finite and
/// ≥ 1 for every input; C_r(0) equals `normal_coefficient` exactly and C_r(π/2) is exactly 1.
pub fn reflection_coefficient(
    angle_of_incidence: f64,
    side_on_overpressure: f64,
    normal_coefficient: f64,
) -> f64 {
    let alpha = clamp_angle(angle_of_incidence);
    let ps = clamp_overpressure(side_on_overpressure);
    let ideal_normal = rh::normal_reflection_coefficient(ps);
    let normal = if normal_coefficient.is_finite() {
        normal_coefficient.max(1.0)
    } else {
        ideal_normal
    };
    if alpha <= 0.0 {
        return normal;
    }
    if alpha >= FRAC_PI_2 {
        return 1.0;
    }
    let ideal = ideal_gas_coefficient_clamped(alpha, ps);
    1.0 + (ideal - 1.0) * ((normal - 1.0) / (ideal_normal - 1.0))
}

/// C_r for a free-air burst given only P_s (Pa): the normal coefficient comes from the
/// Kingery–Bulmash curves at the Z where the free-air P_s equals `side_on_overpressure`.
///
/// Above the largest fitted P_s (the charge surface) the normal coefficient is the one at the
/// start of the fit; below the smallest (Z > 40) it is the far-field extension of
/// [`crate::curves`], which tends to 2.
///
/// # Errors
///
/// [`BlastError::InvalidParameter`] when `side_on_overpressure` is not a finite number > 0 or
/// `angle_of_incidence` is NaN or infinite.
pub fn reflection_coefficient_free_air(
    angle_of_incidence: f64,
    side_on_overpressure: f64,
) -> Result<f64, BlastError> {
    crate::error::finite("angle_of_incidence", angle_of_incidence)?;
    let ps = crate::error::positive("side_on_overpressure", side_on_overpressure)?;
    let normal = curves::normal_reflection_ratio_for_overpressure(ps * 1e-3, Burst::FreeAir);
    Ok(reflection_coefficient(angle_of_incidence, ps, normal))
}

/// The transition angle α_t (rad) between regular and Mach reflection for side-on overpressure
/// `side_on_overpressure` (Pa), by the detachment criterion of two-shock theory (ideal gas,
/// γ = 1.4): about 0.6976 rad (39.97°) for strong shocks, 1.146 rad (65.6°) at 1 psi, tending to
/// π/2 for very weak ones. Clamped like [`reflection_coefficient`].
pub fn transition_angle(side_on_overpressure: f64) -> f64 {
    let ps = clamp_overpressure(side_on_overpressure);
    transition(mach_squared(ps))
}

/// The ideal-gas (γ = 1.4) reflection coefficient of the model, before the real-air anchoring:
/// two-shock regular reflection below [`transition_angle`], the cot² Mach-stem law above it.
/// C_r(0) is the ideal-gas normal coefficient of [`rh::normal_reflection_coefficient`].
pub fn ideal_gas_reflection_coefficient(angle_of_incidence: f64, side_on_overpressure: f64) -> f64 {
    let alpha = clamp_angle(angle_of_incidence);
    let ps = clamp_overpressure(side_on_overpressure);
    if alpha >= FRAC_PI_2 {
        return 1.0;
    }
    ideal_gas_coefficient_clamped(alpha, ps)
}

/// The two-shock regular-reflection coefficient (ideal gas, γ = 1.4) at `angle_of_incidence`
/// (rad) for `side_on_overpressure` (Pa), or `None` beyond the detachment (transition) angle,
/// where regular reflection has no solution.
pub fn regular_reflection_coefficient(
    angle_of_incidence: f64,
    side_on_overpressure: f64,
) -> Option<f64> {
    let alpha = clamp_angle(angle_of_incidence);
    let ps = clamp_overpressure(side_on_overpressure);
    let ms2 = mach_squared(ps);
    if alpha < MIN_ANGLE {
        return Some(rh::normal_reflection_coefficient(ps));
    }
    let st = flow_state(ms2, alpha)?;
    if st.tan_theta1 > st.tan_theta_max() {
        return None;
    }
    Some(regular(ms2, &st))
}

// ---------------------------------------------------------------------------------------------

#[expect(
    clippy::manual_clamp,
    reason = "`clamp` passes NaN through, and NaN must read as the lower bound"
)]
fn clamp_angle(a: f64) -> f64 {
    // `max` turns NaN into 0.
    a.max(0.0).min(FRAC_PI_2)
}

#[expect(
    clippy::manual_clamp,
    reason = "`clamp` passes NaN through, and NaN must read as the lower bound"
)]
fn clamp_overpressure(ps: f64) -> f64 {
    ps.max(MIN_OVERPRESSURE).min(MAX_OVERPRESSURE)
}

/// M_s² from P_s (Pa).
fn mach_squared(ps: f64) -> f64 {
    1.0 + (GAMMA + 1.0) / (2.0 * GAMMA) * ps / AMBIENT_PRESSURE
}

/// Pressure ratio across a normal shock of Mach number squared `m2`.
fn pressure_ratio(m2: f64) -> f64 {
    1.0 + 2.0 * GAMMA / (GAMMA + 1.0) * (m2 - 1.0)
}

/// tan θ of the deflection by an oblique shock with normal Mach number `w` in a flow of Mach `m`
/// (θ–β–M relation with sin β = w/m).
fn tan_deflection(m: f64, w: f64) -> f64 {
    let m2 = m * m;
    let w2 = w * w;
    2.0 * sqrt((m2 - w2).max(0.0)) * (w2 - 1.0) / (w * (m2 * (GAMMA + 1.0) - 2.0 * w2 + 2.0))
}

/// Normal Mach number of the detachment (maximum-deflection) oblique shock in a flow of Mach `m`.
fn detachment_normal_mach(m: f64) -> f64 {
    let m2 = m * m;
    let g = GAMMA;
    let s2 = ((g + 1.0) * m2 / 4.0 - 1.0
        + sqrt((g + 1.0) * (1.0 + (g - 1.0) * m2 / 2.0 + (g + 1.0) * m2 * m2 / 16.0)))
        / (g * m2);
    m * sqrt(s2.min(1.0))
}

/// The flow behind the incident shock, in the frame of the reflection point.
struct FlowState {
    /// tan of the deflection θ1 by the incident shock.
    tan_theta1: f64,
    /// Mach number M2 behind the incident shock (> 1).
    m2: f64,
}

impl FlowState {
    fn tan_theta_max(&self) -> f64 {
        tan_deflection(self.m2, detachment_normal_mach(self.m2))
    }
}

/// The state behind the incident shock for M_s² = `ms2` at angle `alpha` (0 < α < π/2), or
/// `None` when that flow is subsonic (no regular reflection).
fn flow_state(ms2: f64, alpha: f64) -> Option<FlowState> {
    let (s, c) = (sin(alpha), sin(FRAC_PI_2 - alpha));
    // θ–β–M with β = α and M1·sin α = M_s, written so that α → 0 is regular.
    let tan_theta1 = 2.0 * c * s * (ms2 - 1.0) / (ms2 * (GAMMA + 1.0 - 2.0 * s * s) + 2.0 * s * s);
    let cos1 = 1.0 / sqrt(1.0 + tan_theta1 * tan_theta1);
    let sin1 = tan_theta1 * cos1;
    let mn2 = sqrt((1.0 + 0.5 * (GAMMA - 1.0) * ms2) / (GAMMA * ms2 - 0.5 * (GAMMA - 1.0)));
    let sin_turned = s * cos1 - c * sin1; // sin(α − θ1)
    if sin_turned <= 0.0 {
        return None;
    }
    let m2 = mn2 / sin_turned;
    if m2 > 1.0 && m2.is_finite() {
        Some(FlowState { tan_theta1, m2 })
    } else {
        None
    }
}

/// Regular-reflection C_r for the state `st` (which admits regular reflection).
fn regular(ms2: f64, st: &FlowState) -> f64 {
    let w_max = detachment_normal_mach(st.m2);
    let (mut lo, mut hi) = (1.0, w_max);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if tan_deflection(st.m2, mid) < st.tan_theta1 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    let w = 0.5 * (lo + hi);
    coefficient_from(ms2, w * w)
}

/// C_r from the incident M_s² and the reflected shock's normal Mach number squared.
fn coefficient_from(ms2: f64, w2: f64) -> f64 {
    let p2 = pressure_ratio(ms2);
    (p2 * pressure_ratio(w2) - 1.0) / (p2 - 1.0)
}

/// The detachment angle for M_s² = `ms2` (bisection on α; regular reflection holds below it).
fn transition(ms2: f64) -> f64 {
    let admits = |alpha: f64| match flow_state(ms2, alpha) {
        Some(st) => st.tan_theta1 <= st.tan_theta_max(),
        None => false,
    };
    let (mut lo, mut hi) = (0.0, FRAC_PI_2);
    for _ in 0..44 {
        let mid = 0.5 * (lo + hi);
        if admits(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The ideal-gas model at 0 ≤ α < π/2 for clamped `ps`.
fn ideal_gas_coefficient_clamped(alpha: f64, ps: f64) -> f64 {
    let ms2 = mach_squared(ps);
    if alpha < MIN_ANGLE {
        return rh::normal_reflection_coefficient(ps);
    }
    let alpha_t = transition(ms2);
    if alpha < alpha_t {
        if let Some(st) = flow_state(ms2, alpha) {
            if st.tan_theta1 <= st.tan_theta_max() {
                return regular(ms2, &st);
            }
        }
    }
    // Mach region (or the last ulp below α_t): continuous at α_t, cot² decay to 1.
    let c_t = match flow_state(ms2, alpha_t) {
        Some(st) => coefficient_from(ms2, {
            let w = detachment_normal_mach(st.m2);
            w * w
        }),
        None => rh::normal_reflection_coefficient(ps),
    };
    let ratio = tan(alpha_t) / tan(alpha);
    1.0 + (c_t - 1.0) * (ratio * ratio).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_exact() {
        for ps in [1.0, 1e3, 1e5, 1e7] {
            assert_eq!(reflection_coefficient(0.0, ps, 3.3), 3.3);
            assert_eq!(reflection_coefficient(FRAC_PI_2, ps, 3.3), 1.0);
            assert_eq!(reflection_coefficient(2.0, ps, 3.3), 1.0);
            assert_eq!(reflection_coefficient(-1.0, ps, 3.3), 3.3);
        }
    }

    #[test]
    fn regular_reflection_tends_to_normal_reflection() {
        for ps in [1e2, 1e4, 1e6, 1e8] {
            let rr = regular_reflection_coefficient(1e-4, ps).unwrap();
            let n = rh::normal_reflection_coefficient(ps);
            assert!((rr / n - 1.0).abs() < 1e-7, "{ps}: {rr} vs {n}");
        }
    }

    #[test]
    fn critical_angles_of_the_reference() {
        // Von Neumann's detachment criterion (Ben-Dor 2007): strong shock 39.97 deg, 1 psi 65.6 deg.
        let strong = transition_angle(1e11).to_degrees();
        assert!((strong - 39.97).abs() < 0.02, "{strong}");
        let one_psi = transition_angle(6_894.757).to_degrees();
        assert!((one_psi - 65.6).abs() < 0.1, "{one_psi}");
    }

    #[test]
    fn never_nan() {
        for ps in [f64::NAN, -1.0, 0.0, 1e-9, 1.0, 1e5, 1e20, f64::INFINITY] {
            for a in [
                f64::NAN,
                -1.0,
                0.0,
                1e-9,
                0.3,
                0.7,
                1.2,
                FRAC_PI_2 - 1e-4,
                3.0,
            ] {
                for n in [f64::NAN, 0.0, 2.0, 13.0, f64::INFINITY] {
                    let c = reflection_coefficient(a, ps, n);
                    assert!(c.is_finite() && c >= 1.0, "{a} {ps} {n} -> {c}");
                }
            }
        }
    }
}
