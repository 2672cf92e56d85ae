//! Rankine–Hugoniot jump conditions for a shock moving into still air (ideal gas, γ = 1.4).
//!
//! The blast curves give the peak side-on overpressure P_s; everything else that the curves do
//! not give directly follows from the conservation of mass, momentum and energy across the front
//! (the Rankine–Hugoniot relations) for a calorically perfect gas. All functions take the peak
//! side-on **overpressure** `ps` in pascals (the jump above the ambient pressure, not the absolute
//! pressure) and use the sea-level ambient state [`AMBIENT_PRESSURE`], [`SOUND_SPEED`] and
//! [`AMBIENT_DENSITY`].
//!
//! | quantity | formula (γ = 1.4, p = P_s / P0) |
//! |---|---|
//! | shock Mach number | M = √(1 + (γ+1)/(2γ)·p) = √(1 + 6p/7) |
//! | shock velocity | U = c0·M |
//! | particle velocity | u = c0·p / (γ·M) |
//! | dynamic pressure | q = P_s² / ((γ−1)·P_s + 2γ·P0) = 5P_s² / (2(P_s + 7P0)) |
//! | density ratio | ρ1/ρ0 = (2γ + (γ+1)p) / (2γ + (γ−1)p) = (7 + 6p)/(7 + p) |
//! | normal reflection | C_r = 2 + (γ+1)p / ((γ−1)p + 2γ) = 2(7 + 4p)/(7 + p) |
//!
//! These are the ideal-gas shock relations as UFC 3-340-02 and Kinney & Graham (*Explosive
//! Shocks in Air*, 1985) give them.
//!
//! Checks that make these trustworthy (and that the tests assert): at P_s = 1 atm the dynamic
//! pressure is 4.59 psi and the normally reflected overpressure 40.4 psi; q = ½ρ1u² holds to the
//! rounding of the ambient constants; C_r tends to 2 for weak shocks and to (3γ−1)/(γ−1) = 8 for
//! strong ones. Real air is not ideal at high pressure: the Kingery–Bulmash normally reflected
//! pressure reaches C_r ≈ 12–13 close to the charge, which is why [`crate::curves`] takes P_r from
//! its own fit and uses these relations only for q, u and ρ (and for the far-field extension).
//!
//! Negative or NaN overpressures are treated as 0 (no shock), so every function returns a finite
//! value for every input.

use crate::math::sqrt;

/// Ratio of specific heats of air, γ.
pub const GAMMA: f64 = 1.4;
/// Ambient (sea-level) pressure P0, Pa.
pub const AMBIENT_PRESSURE: f64 = 101_325.0;
/// Ambient speed of sound c0, m/s.
pub const SOUND_SPEED: f64 = 340.29;
/// Ambient air density ρ0, kg/m³.
pub const AMBIENT_DENSITY: f64 = 1.225;

/// `ps / P0`, with negative and NaN overpressures read as 0 and +∞ kept finite.
#[inline]
#[expect(
    clippy::manual_clamp,
    reason = "`clamp` would pass NaN through, and NaN must read as 0 here"
)]
fn ratio(ps: f64) -> f64 {
    // `f64::max` returns the other operand when one is NaN.
    ps.max(0.0).min(f64::MAX) / AMBIENT_PRESSURE
}

/// Shock Mach number M = U/c0 of a front with peak side-on overpressure `ps` (Pa). At least 1.
#[inline]
pub fn shock_mach_number(ps: f64) -> f64 {
    sqrt(1.0 + (GAMMA + 1.0) / (2.0 * GAMMA) * ratio(ps))
}

/// Shock-front velocity U (m/s) of a front with peak side-on overpressure `ps` (Pa).
#[inline]
pub fn shock_velocity(ps: f64) -> f64 {
    SOUND_SPEED * shock_mach_number(ps)
}

/// Side-on overpressure (Pa) of a front moving at `shock_velocity` (m/s); the inverse of
/// [`shock_velocity`]. Velocities at or below the speed of sound give 0.
#[inline]
#[expect(
    clippy::manual_clamp,
    reason = "NaN must read as the speed of sound, which `clamp` would not do"
)]
pub fn overpressure_from_shock_velocity(shock_velocity: f64) -> f64 {
    let m = shock_velocity.max(SOUND_SPEED).min(1e150) / SOUND_SPEED;
    AMBIENT_PRESSURE * 2.0 * GAMMA / (GAMMA + 1.0) * (m * m - 1.0)
}

/// Particle (wind) velocity u (m/s) immediately behind a front with overpressure `ps` (Pa).
#[inline]
pub fn particle_velocity(ps: f64) -> f64 {
    let p = ratio(ps);
    SOUND_SPEED * p / (GAMMA * shock_mach_number(ps))
}

/// Peak dynamic pressure q = ½ρ1u² (Pa) behind a front with overpressure `ps` (Pa).
#[inline]
pub fn dynamic_pressure(ps: f64) -> f64 {
    let p = ratio(ps);
    AMBIENT_PRESSURE * p * p / ((GAMMA - 1.0) * p + 2.0 * GAMMA)
}

/// Density ratio ρ1/ρ0 across a front with overpressure `ps` (Pa); between 1 and
/// (γ+1)/(γ−1) = 6.
#[inline]
pub fn density_ratio(ps: f64) -> f64 {
    let p = ratio(ps);
    (2.0 * GAMMA + (GAMMA + 1.0) * p) / (2.0 * GAMMA + (GAMMA - 1.0) * p)
}

/// Air density ρ1 (kg/m³) immediately behind a front with overpressure `ps` (Pa).
#[inline]
pub fn density(ps: f64) -> f64 {
    AMBIENT_DENSITY * density_ratio(ps)
}

/// Ideal-gas normal reflection coefficient C_r = P_r/P_s for a front with overpressure `ps` (Pa)
/// striking a rigid wall head-on; 2 in the acoustic limit, 8 for infinitely strong shocks.
#[inline]
pub fn normal_reflection_coefficient(ps: f64) -> f64 {
    let p = ratio(ps);
    2.0 + (GAMMA + 1.0) * p / ((GAMMA - 1.0) * p + 2.0 * GAMMA)
}

/// Ideal-gas normally reflected overpressure P_r (Pa) for side-on overpressure `ps` (Pa).
#[inline]
pub fn reflected_overpressure(ps: f64) -> f64 {
    ratio(ps) * AMBIENT_PRESSURE * normal_reflection_coefficient(ps)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PSI: f64 = 6_894.757_293_168;

    #[test]
    fn one_atmosphere_gives_the_textbook_values() {
        // Published values (Kinney & Graham 1985): P_s = 1 atm -> q = 4.59 psi, P_r = 40.42 psi.
        let ps = AMBIENT_PRESSURE;
        assert!(
            (dynamic_pressure(ps) / PSI - 4.59).abs() < 0.01,
            "{}",
            dynamic_pressure(ps) / PSI
        );
        assert!((reflected_overpressure(ps) / PSI - 40.42).abs() < 0.02);
        assert!((normal_reflection_coefficient(ps) - 2.75).abs() < 1e-12);
    }

    #[test]
    fn dynamic_pressure_is_half_rho_u_squared() {
        for &ps in &[1.0, 1e3, 1e5, 1e6, 1e8] {
            let q = 0.5 * density(ps) * particle_velocity(ps).powi(2);
            // Only the rounding of (P0, c0, rho0) separates the two: gamma P0 / c0^2 = 1.22503.
            assert!((q / dynamic_pressure(ps) - 1.0).abs() < 1e-4, "ps {ps}");
        }
    }

    #[test]
    fn limits() {
        assert_eq!(shock_mach_number(0.0), 1.0);
        assert_eq!(particle_velocity(-5.0), 0.0);
        assert_eq!(dynamic_pressure(f64::NAN), 0.0);
        assert!((normal_reflection_coefficient(1e15) - 8.0).abs() < 1e-6);
        assert!((density_ratio(1e15) - 6.0).abs() < 1e-6);
        assert!(shock_velocity(f64::INFINITY).is_finite());
        let ps = 250e3;
        assert!((overpressure_from_shock_velocity(shock_velocity(ps)) / ps - 1.0).abs() < 1e-12);
        assert_eq!(overpressure_from_shock_velocity(100.0), 0.0);
    }
}
