//! Kingery–Bulmash blast curves: the peak parameters of a TNT blast wave against scaled distance
//! (the paper's Figs. 3 and 4).
//!
//! # The model
//!
//! A blast wave from W kilograms of TNT looks, at distance R, like the wave from 1 kg at distance
//! R / W^(1/3) with its times and impulses shrunk by W^(1/3) (Hopkinson–Cranz scaling). The
//! curves are therefore functions of the **scaled distance**
//!
//! ```text
//! Z = R / W^(1/3)        [m/kg^(1/3)]
//! ```
//!
//! and [`scaled`] returns, at one Z, every quantity in SI units: pressures in Pa, velocities in
//! m/s, density in kg/m³, and *scaled* times (s/kg^(1/3)) and impulses (Pa·s/kg^(1/3)).
//! [`Charge::parameters_at`] does the scaling for a given mass and distance.
//!
//! Two geometries are covered ([`Burst`]): a spherical charge in free air and a hemispherical
//! charge on the ground (a surface burst, stronger because the ground reflects the whole wave).
//!
//! # Sources
//!
//! Seven quantities come from the fits of Kingery & Bulmash 1984 (ARBRL-TR-02555), as tabulated
//! in UFC 3-340-02 (Figs. 2-7 and 2-15): peak side-on overpressure P_s, normally reflected
//! overpressure P_r, side-on and reflected positive-phase impulse, arrival time, positive-phase
//! duration and shock-front velocity U. Each is a polynomial in a shifted log10(Z), on one to
//! three segments of Z:
//!
//! ```text
//! U = K0 + K1·log10(Z),    log10(Y) = Σ C_i·U^i
//! ```
//!
//! The metric coefficients are those of the UFC 3-340-02 tabulation. Independent copies of the
//! tables disagree on a few coefficients; one case is open: the surface-burst side-on impulse,
//! segment 2, C2 = −0.02608 (most independent copies) or −0.02808 (CONWEP-lineage codes). This crate uses
//! **−0.02608**: it makes the joint at Z = 0.955 continuous to 0.39 % instead of 1.43 %, and the
//! Swisdak 1994 simplified fit (ADA526744) is closer to it at 30 of 39 tabulated points. The two
//! differ by at most 1.7 % (at Z = 40), 1.1 % at Z = 1.5 and 0 at Z = 6.4.
//!
//! The dynamic pressure q_s, the particle velocity and the density behind the front follow from
//! P_s by the Rankine–Hugoniot relations of [`crate::rankine_hugoniot`] (γ = 1.4,
//! P0 = 101.325 kPa, c0 = 340.29 m/s, ρ0 = 1.225 kg/m³): inside the fits' range they are
//! tabulated with the fits, within 2 ulp of the exact relations applied to the exact P_s (so
//! within a few ulp of the relations applied to the returned, rounded P_s).
//!
//! Inside the fits' range [`scaled`] evaluates no logarithm, power, square root or division:
//! the build script tabulates every quantity per cell of Z's floating-point bits (16 cells per
//! octave) as a polynomial of 10 to 13 terms, within 2 ulp of the exact fit. The tables are
//! about 135 KB of read-only data per burst type (270 KB in all), which matters only on small
//! embedded targets. What is known about the fits, and what the tests check: U agrees with Rankine–Hugoniot U from P_s to 0.5 % for Z ≥ 1
//! and 0.1 % for Z ≥ 2 (4–5 % low below Z = 0.2); 1/(dt_a/dZ) agrees with U to 1–6 %; P_r
//! agrees with the ideal-gas reflection of P_s within 2 % for Z ≥ 0.8 and reaches P_r/P_s ≈ 13
//! near the charge (real-air effects beyond the ideal-gas limit of 8).
//!
//! # Segment joints
//!
//! At a joint Z_j between two segments the upper segment is used (segment i covers
//! [Z_i, Z_(i+1))), as in the original report. The fits are not exactly continuous there: the
//! steps are at most about 1.7 % (impulse and duration) and are left as they are, because
//! blending would change the published values near the joints.
//!
//! # Outside the fitted range
//!
//! All fits start near the charge surface (Z = 0.0531 free air, 0.0674 surface; the duration fits
//! only at 0.147 and 0.178) and end at Z = 40. A polynomial in log Z diverges quickly outside its
//! range, so beyond it each quantity is continued by a simple, **continuous** rule and the
//! quantity's flag is set in [`ScaledParameters::extrapolated`]:
//!
//! | quantity | below the range (near field) | above Z = 40 (far field) |
//! |---|---|---|
//! | P_s, impulses, duration | held at the value at the start of the fit | log-log straight line with the fit's end slope |
//! | P_r | held (so P_r/P_s is held) | P_s × C_r, C_r relaxing to the acoustic value 2 as the ideal-gas C_r does |
//! | U | held | c0 + (U_end − c0)·(M_RH(P_s) − 1)/(M_RH(P_s,end) − 1): tends to c0 |
//! | t_a | t_a(Z_min)·Z/Z_min (tends to 0) | t_a,end + (Z − 40)/U_end |
//!
//! The near-field rule holds values constant because the fits start at the charge radius (1 kg of
//! TNT at 1.6 t/m³ has a radius of 0.053 m): inside it the curves have no meaning, and a finite,
//! flat continuation keeps simulations stable. The far-field rules follow the acoustic limit: the
//! end slopes of P_s and of the impulses are close to −1, U tends to the speed of sound and
//! P_r/P_s to 2. Every value is finite for every finite Z > 0, and nothing panics.
//! (CONWEP holds the duration constant below Z = 0.181 m/kg^(1/3) at a value of its own, with a
//! step of up to 4.4 %; here the hold starts where the fit starts, without a step.)
//!
//! # Example
//!
//! ```
//! use blast_core::curves::{self, Burst, Charge, Extrapolation};
//! use glam::DVec3;
//!
//! // 1 kg of TNT in free air, seen from 1 m: Z = 1 m/kg^(1/3).
//! let p = curves::scaled(1.0, Burst::FreeAir)?;
//! assert!(p.side_on_overpressure > 700e3 && p.side_on_overpressure < 1100e3); // ≈ 0.9 MPa
//! assert!(p.reflected_overpressure > 5.0 * p.side_on_overpressure);
//! assert!(p.extrapolated.is_none());
//!
//! // 8 kg seen from 2 m is the same Z; times and impulses scale with W^(1/3) = 2.
//! let charge = Charge::new(DVec3::ZERO, 8.0, Burst::FreeAir)?;
//! let at = charge.parameters_at(2.0)?;
//! assert!((at.side_on_overpressure / p.side_on_overpressure - 1.0).abs() < 1e-12);
//! assert!((at.arrival_time / p.arrival_time - 2.0).abs() < 1e-12);
//!
//! // Far beyond the fit the values are extended, and flagged.
//! let far = curves::scaled(100.0, Burst::FreeAir)?;
//! assert!(far.extrapolated.contains(Extrapolation::SIDE_ON_OVERPRESSURE));
//! # Ok::<(), blast_core::BlastError>(())
//! ```

use core::ops::{BitOr, BitOrAssign};

use glam::DVec3;

use crate::BlastError;
use crate::math::{cbrt, log10_fast};

mod eval;
mod kb1984;
#[cfg(test)]
mod tests;

use eval::{
    Fit, Q_U, Segment, cold_shock_velocity, evaluate, far_field_reflection_ratio,
    invert_side_on_overpressure, pow10, table,
};

/// Spherical free-air burst or hemispherical surface burst.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Burst {
    /// A spherical charge far from any surface (Kingery–Bulmash "spherical free-air burst").
    #[default]
    FreeAir,
    /// A hemispherical charge lying on a rigid ground plane ("hemispherical surface burst").
    Surface,
}

/// Which quantities of a [`ScaledParameters`] or [`BlastParameters`] came from outside their
/// fit's Z range (see the module docs for how they were extended).
///
/// A set of bit flags, one per quantity, plus [`NEAR_FIELD`](Self::NEAR_FIELD) and
/// [`FAR_FIELD`](Self::FAR_FIELD) saying on which side of the range Z lies. The derived
/// quantities (dynamic pressure, particle velocity, density) are flagged when P_s is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Extrapolation(pub u16);

impl Extrapolation {
    /// Nothing was extrapolated.
    pub const NONE: Self = Self(0);
    /// Peak side-on overpressure.
    pub const SIDE_ON_OVERPRESSURE: Self = Self(1 << 0);
    /// Peak normally reflected overpressure.
    pub const REFLECTED_OVERPRESSURE: Self = Self(1 << 1);
    /// Side-on impulse.
    pub const SIDE_ON_IMPULSE: Self = Self(1 << 2);
    /// Reflected impulse.
    pub const REFLECTED_IMPULSE: Self = Self(1 << 3);
    /// Arrival time.
    pub const ARRIVAL_TIME: Self = Self(1 << 4);
    /// Positive-phase duration.
    pub const POSITIVE_DURATION: Self = Self(1 << 5);
    /// Shock-front velocity.
    pub const SHOCK_VELOCITY: Self = Self(1 << 6);
    /// Dynamic pressure (derived from P_s).
    pub const DYNAMIC_PRESSURE: Self = Self(1 << 7);
    /// Particle velocity (derived from P_s).
    pub const PARTICLE_VELOCITY: Self = Self(1 << 8);
    /// Density behind the front (derived from P_s).
    pub const DENSITY: Self = Self(1 << 9);
    /// Z is below the start of at least one fit.
    pub const NEAR_FIELD: Self = Self(1 << 14);
    /// Z is above the end of the fits (40 m/kg^(1/3)).
    pub const FAR_FIELD: Self = Self(1 << 15);
    /// Every quantity flag (without [`NEAR_FIELD`](Self::NEAR_FIELD) and
    /// [`FAR_FIELD`](Self::FAR_FIELD)).
    pub const ALL_QUANTITIES: Self = Self((1 << 10) - 1);

    /// True when no quantity was extrapolated.
    pub fn is_none(self) -> bool {
        self.0 == 0
    }

    /// True when every flag of `flags` is set in `self`.
    pub const fn contains(self, flags: Self) -> bool {
        self.0 & flags.0 == flags.0
    }

    /// True when at least one flag of `flags` is set in `self`.
    pub const fn intersects(self, flags: Self) -> bool {
        self.0 & flags.0 != 0
    }

    /// `self` with the flags of `other` added.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

impl BitOr for Extrapolation {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        self.union(rhs)
    }
}

impl BitOrAssign for Extrapolation {
    fn bitor_assign(&mut self, rhs: Self) {
        *self = self.union(rhs);
    }
}

/// Blast parameters at one scaled distance, scaled by W^(1/3) where the quantity scales. SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaledParameters {
    /// Z, m/kg^(1/3).
    pub z: f64,
    /// Peak side-on (incident) overpressure P_s, Pa.
    pub side_on_overpressure: f64,
    /// Peak normally reflected overpressure P_r, Pa.
    pub reflected_overpressure: f64,
    /// Side-on positive-phase impulse / W^(1/3), Pa·s/kg^(1/3).
    pub side_on_impulse: f64,
    /// Normally reflected positive-phase impulse / W^(1/3), Pa·s/kg^(1/3).
    pub reflected_impulse: f64,
    /// Arrival time / W^(1/3), s/kg^(1/3).
    pub arrival_time: f64,
    /// Positive-phase duration / W^(1/3), s/kg^(1/3).
    pub positive_duration: f64,
    /// Shock-front velocity U, m/s.
    pub shock_velocity: f64,
    /// Peak dynamic pressure q_s behind the front (Rankine–Hugoniot from P_s, see the module
    /// docs), Pa.
    pub dynamic_pressure: f64,
    /// Particle velocity behind the front, m/s.
    pub particle_velocity: f64,
    /// Air density behind the front, kg/m³.
    pub density: f64,
    /// Which values were extrapolated beyond their fit's range.
    pub extrapolated: Extrapolation,
}

/// Blast parameters at a distance from a given charge (not scaled). SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlastParameters {
    /// Z, m/kg^(1/3).
    pub scaled_distance: f64,
    /// Peak side-on (incident) overpressure P_s, Pa.
    pub side_on_overpressure: f64,
    /// Peak normally reflected overpressure P_r, Pa.
    pub reflected_overpressure: f64,
    /// Side-on positive-phase impulse, Pa·s.
    pub side_on_impulse: f64,
    /// Normally reflected positive-phase impulse, Pa·s.
    pub reflected_impulse: f64,
    /// Arrival time of the front after detonation, s.
    pub arrival_time: f64,
    /// Positive-phase duration, s.
    pub positive_duration: f64,
    /// Shock-front velocity U, m/s.
    pub shock_velocity: f64,
    /// Peak dynamic pressure q_s behind the front, Pa.
    pub dynamic_pressure: f64,
    /// Particle velocity behind the front, m/s.
    pub particle_velocity: f64,
    /// Air density behind the front, kg/m³.
    pub density: f64,
    /// Which values were extrapolated beyond their fit's range.
    pub extrapolated: Extrapolation,
}

/// The smallest and largest Z (m/kg^(1/3)) covered by every fit of `burst` except the
/// positive-phase duration, which starts later (see [`duration_fit_range`]).
pub fn fit_range(burst: Burst) -> (f64, f64) {
    let f = &table(burst).ps;
    (f.z_min(), f.z_max())
}

/// The Z range (m/kg^(1/3)) of the positive-phase duration fit of `burst`.
pub fn duration_fit_range(burst: Burst) -> (f64, f64) {
    let f = &table(burst).t0;
    (f.z_min(), f.z_max())
}

/// All curve values at scaled distance `z` (m/kg^(1/3)) for a burst of type `burst`.
///
/// Inside the fitted range (see [`fit_range`]) these are the Kingery–Bulmash values; outside it
/// the documented extension, with [`ScaledParameters::extrapolated`] saying which.
///
/// # Errors
///
/// [`BlastError::InvalidParameter`] when `z` is NaN, infinite or not > 0.
pub fn scaled(z: f64, burst: Burst) -> Result<ScaledParameters, BlastError> {
    // Finite and positive (NaN excluded); a Z in the fits' common range is, without more tests.
    let [z0, z1] = table(burst).common_range;
    if !((z >= z0 && z <= z1) || (z > 0.0 && z <= f64::MAX)) {
        return Err(BlastError::invalid(
            "z",
            z,
            "a finite scaled distance > 0 m/kg^(1/3)",
        ));
    }
    Ok(evaluate(z, burst))
}

/// Shock-front velocity U (m/s) at scaled distance `z` (m/kg^(1/3)): the fast path of [`scaled`]
/// for one quantity. `z` is clamped to [1e-12, 1e12]; NaN reads as 1e-12. Never NaN.
pub fn shock_velocity(z: f64, burst: Burst) -> f64 {
    let z = if z > 1e-12 { z.min(1e12) } else { 1e-12 };
    let t = table(burst);
    if t.u.contains(z) {
        t.raw(Q_U, z) * 1e3
    } else {
        cold_shock_velocity(t, z, log10_fast(z)) * 1e3
    }
}

/// The scaled distance Z (m/kg^(1/3)) at which the peak side-on overpressure of `burst` equals
/// `side_on_overpressure` (Pa): the inverse of the P_s curve, including its far-field extension.
///
/// Overpressures at or above the near-field hold value P_s(Z_min) give Z_min (the curve is flat
/// there, so that is the largest Z with that pressure).
///
/// # Errors
///
/// [`BlastError::InvalidParameter`] when `side_on_overpressure` is NaN, infinite or not > 0.
pub fn scaled_distance_for_overpressure(
    side_on_overpressure: f64,
    burst: Burst,
) -> Result<f64, BlastError> {
    let ps = crate::error::positive("side_on_overpressure", side_on_overpressure)?;
    Ok(invert_side_on_overpressure(table(burst), ps * 1e-3))
}

/// The Kingery–Bulmash normal reflection coefficient P_r/P_s at the Z where P_s of `burst` equals
/// `ps_kpa`; used by [`crate::reflection::reflection_coefficient_free_air`]. Never NaN for
/// finite `ps_kpa > 0`.
pub(crate) fn normal_reflection_ratio_for_overpressure(ps_kpa: f64, burst: Burst) -> f64 {
    let t = table(burst);
    let (_, lps_end, _) = t.ps_ends.end;
    if ps_kpa < pow10(lps_end) {
        // Far field: the P_r extension depends on P_s only.
        return far_field_reflection_ratio(t, ps_kpa * 1e3);
    }
    let z = invert_side_on_overpressure(t, ps_kpa);
    let p = evaluate(z, burst);
    p.reflected_overpressure / p.side_on_overpressure
}

/// A TNT-equivalent charge at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Charge {
    /// Centre of the charge, m.
    pub position: DVec3,
    /// TNT-equivalent mass W, kg (see [`crate::explosive`] for other explosives).
    pub tnt_mass: f64,
    /// Free-air or surface burst.
    pub burst: Burst,
}

impl Charge {
    /// A charge of `tnt_mass_kg` kilograms of TNT (or TNT equivalent) centred at `position` (m).
    ///
    /// # Errors
    ///
    /// [`BlastError::InvalidParameter`] when a coordinate of `position` is not finite or
    /// `tnt_mass_kg` is not a finite number > 0.
    pub fn new(position: DVec3, tnt_mass_kg: f64, burst: Burst) -> Result<Self, BlastError> {
        for c in position.to_array() {
            crate::error::finite("position", c)?;
        }
        let tnt_mass = crate::error::positive("tnt_mass_kg", tnt_mass_kg)?;
        Ok(Self {
            position,
            tnt_mass,
            burst,
        })
    }

    /// All parameters at `distance` metres from the charge centre: the scaled values at
    /// Z = distance / W^(1/3), with times and impulses multiplied by W^(1/3).
    ///
    /// # Errors
    ///
    /// [`BlastError::InvalidParameter`] when `distance` is not a finite number > 0, or when the
    /// charge's `tnt_mass` (a public field) is not.
    pub fn parameters_at(&self, distance: f64) -> Result<BlastParameters, BlastError> {
        let w = crate::error::positive("tnt_mass_kg", self.tnt_mass)?;
        let distance = crate::error::positive("distance_m", distance)?;
        let w13 = cbrt(w);
        let z = distance / w13;
        let s = scaled(z, self.burst)?;
        Ok(BlastParameters {
            scaled_distance: z,
            side_on_overpressure: s.side_on_overpressure,
            reflected_overpressure: s.reflected_overpressure,
            side_on_impulse: s.side_on_impulse * w13,
            reflected_impulse: s.reflected_impulse * w13,
            arrival_time: s.arrival_time * w13,
            positive_duration: s.positive_duration * w13,
            shock_velocity: s.shock_velocity,
            dynamic_pressure: s.dynamic_pressure,
            particle_velocity: s.particle_velocity,
            density: s.density,
            extrapolated: s.extrapolated,
        })
    }

    /// Shock-front velocity (m/s) at `distance` metres; never NaN, never panics (the distance is
    /// clamped to a tiny positive value). The fast path for the front's predictor–corrector.
    ///
    /// A charge whose `tnt_mass` is not a finite number > 0 (possible only by writing the public
    /// field) is treated as 1 kg.
    pub fn shock_velocity_at(&self, distance: f64) -> f64 {
        let w = if self.tnt_mass.is_finite() && self.tnt_mass > 0.0 {
            self.tnt_mass
        } else {
            1.0
        };
        let d = if distance > 1e-12 { distance } else { 1e-12 };
        shock_velocity(d / cbrt(w), self.burst)
    }
}
