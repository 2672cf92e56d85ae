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
//! The metric coefficients are those of the workspace reference
//! (`shared/reference/blast/kb1984_coefficients.csv`) with the verdicts of its discrepancy list
//! applied. One discrepancy is open: D5, the surface-burst side-on impulse, segment 2, C2 =
//! −0.02608 (most independent copies) or −0.02808 (CONWEP-lineage codes). This crate uses
//! **−0.02608**: it makes the joint at Z = 0.955 continuous to 0.39 % instead of 1.43 %, and the
//! Swisdak 1994 simplified fit (ADA526744) is closer to it at 30 of 39 tabulated points. The two
//! differ by at most 1.7 % (at Z = 40), 1.1 % at Z = 1.5 and 0 at Z = 6.4.
//!
//! The dynamic pressure q_s, the particle velocity and the density behind the front follow from
//! P_s by the Rankine–Hugoniot relations of [`crate::rankine_hugoniot`] (γ = 1.4,
//! P0 = 101.325 kPa, c0 = 340.29 m/s, ρ0 = 1.225 kg/m³). What the reference records about the
//! fits, and what the tests check: U agrees with Rankine–Hugoniot U from P_s to 0.5 % for Z ≥ 1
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
use crate::math::{
    LOG2_10_TIMES_256, ROUND_SHIFT, cbrt, exp10, log10_fast, log10_normal, pow2_256_lanes,
};
use crate::rankine_hugoniot as rh;

mod kb1984;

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
    /// Peak dynamic pressure q_s behind the front (Rankine–Hugoniot from P_s), Pa.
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
    let lz = log10_fast(z);
    if t.u.contains(z) {
        t.raw(U, z, lz) * 1e3
    } else {
        cold_shock_velocity(t, z, lz) * 1e3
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
    let (_, lps_end, _) = t.ps.end_state();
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

// ---------------------------------------------------------------------------------------------
// Evaluation
// ---------------------------------------------------------------------------------------------
//
// [`scaled`] costs seven polynomials of 4 to 15 terms in a shifted log10 Z, seven powers of ten
// and a logarithm. To keep that in the tens of nanoseconds, in plain `f64` arithmetic that gives
// the same bits on every platform:
//
// - log10 Z and the powers are the table-driven routines of `crate::math` (inlined, no library
//   call). The powers are 2^(t/256) with t = log10(Y)·256/log10(2): that factor is folded into
//   the coefficients, so the reduction is exact and needs no multiplication.
// - The Z range is cut into *zones* at the segment joints of all fits of the burst (four per
//   burst), chosen without branches. A zone holds every quantity's segment for that Z interval,
//   prepared at compile time ([`Lanes::new`]): each polynomial is re-centred on the zone (the
//   Taylor shift P(u) = Σ C′_j·(u − u_c)^j, computed in double-double arithmetic and rounded
//   once), which keeps every term small. (In u itself the terms of some fits reach 50 to 200 at
//   the ends of the range while the value is below 1: Horner's scheme loses tens of ulp there,
//   Estrin's more than a hundred; re-centred, the evaluation is within a few ulp of the exact
//   polynomial.)
// - The polynomials are evaluated by Estrin's scheme (four dependent multiply–add levels for
//   15 terms instead of 14 for Horner's), the seven quantities in lockstep as the pairs
//   (P_s, P_r), (I_s, I_r), (t_a, t_0) and the two halves of U, one vector register per pair.
//
// [`Lanes::single`] evaluates one quantity with exactly the operations of its lane, for
// [`shock_velocity`] and the out-of-range rules, so every path gives the same bits.

/// One polynomial segment of a Kingery–Bulmash fit.
#[derive(Debug)]
pub(crate) struct Segment {
    /// Start of the segment, m/kg^(1/3).
    z_min: f64,
    /// End of the segment, m/kg^(1/3).
    z_max: f64,
    k0: f64,
    k1: f64,
    /// C_0, C_1, ..., padded with zeros to [`MAX_TERMS`].
    c: [f64; MAX_TERMS],
}

/// The most coefficients of any fit (the surface-burst shock velocity, C_0..C_14).
pub(crate) const MAX_TERMS: usize = 15;

/// `c` padded with zeros to [`MAX_TERMS`] (at compile time, for the coefficient tables).
pub(crate) const fn pad(c: &[f64]) -> [f64; MAX_TERMS] {
    let mut out = [0.0; MAX_TERMS];
    let mut i = 0;
    while i < c.len() {
        out[i] = c[i];
        i += 1;
    }
    out
}

/// Σ c_i·u^i on `L` lanes by Estrin's scheme: terms paired with u, pairs paired with u², and so
/// on, an odd element at the end of a level carried up unchanged. `N` ≥ 1.
#[inline(always)]
fn estrin<const L: usize, const N: usize>(c: &[[f64; L]; N], u: [f64; L]) -> [f64; L] {
    let mut v = *c;
    let mut n = N;
    let mut p = u;
    while n > 1 {
        let half = n / 2;
        for i in 0..half {
            for l in 0..L {
                v[i][l] = v[2 * i][l] + v[2 * i + 1][l] * p[l];
            }
        }
        if n % 2 == 1 {
            v[half] = v[n - 1];
        }
        n -= half;
        for x in &mut p {
            *x *= *x;
        }
    }
    v[0]
}

impl Segment {
    /// (log10(Y), d log10(Y) / d log10(Z)) at log10(Z) = `lz`, by Horner's scheme (for the
    /// out-of-range rules and the inverse of P_s, which need the slope).
    fn log10_value_and_slope(&self, lz: f64) -> (f64, f64) {
        let u = self.k0 + self.k1 * lz;
        let mut acc = 0.0;
        let mut der = 0.0;
        for &c in self.c.iter().rev() {
            der = der * u + acc;
            acc = acc * u + c;
        }
        (acc, der * self.k1)
    }
}

/// A Kingery–Bulmash fit: contiguous segments, lowest Z first.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fit {
    segments: &'static [Segment],
}

impl Fit {
    #[inline(always)]
    const fn z_min(&self) -> f64 {
        self.segments[0].z_min
    }

    #[inline(always)]
    const fn z_max(&self) -> f64 {
        self.segments[self.segments.len() - 1].z_max
    }

    /// The segment that covers `z` (the upper one at a joint; the end ones outside the range).
    #[inline(always)]
    const fn segment(&self, z: f64) -> &Segment {
        let n = self.segments.len();
        let mut i = 0;
        while i + 1 < n {
            if z < self.segments[i].z_max {
                return &self.segments[i];
            }
            i += 1;
        }
        &self.segments[n - 1]
    }

    /// (log10 Z, log10 Y, slope) at the start of the fit.
    fn start_state(&self) -> (f64, f64, f64) {
        let lz = log10_fast(self.z_min());
        let (ly, s) = self.segments[0].log10_value_and_slope(lz);
        (lz, ly, s)
    }

    /// (log10 Z, log10 Y, slope) at the end of the fit.
    fn end_state(&self) -> (f64, f64, f64) {
        let lz = log10_fast(self.z_max());
        let (ly, s) = self.segments[self.segments.len() - 1].log10_value_and_slope(lz);
        (lz, ly, s)
    }

    #[inline(always)]
    fn contains(&self, z: f64) -> bool {
        z >= self.z_min() && z <= self.z_max()
    }

    /// Near-field hold / far-field log-log continuation with the end slope.
    #[cold]
    fn extend_log_log(&self, z: f64, lz: f64) -> f64 {
        if z < self.z_min() {
            exp10(self.start_state().1)
        } else {
            let (lz_end, ly_end, slope) = self.end_state();
            exp10(ly_end + slope * (lz - lz_end))
        }
    }
}

/// A double-double number hi + lo (|lo| ≤ ulp(hi)/2), for the compile-time preparation of the
/// coefficient tables only.
#[derive(Clone, Copy)]
struct DoubleDouble(f64, f64);

impl DoubleDouble {
    const fn new(x: f64) -> Self {
        Self(x, 0.0)
    }

    /// a + b with its rounding error (Knuth).
    const fn two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        let bb = s - a;
        Self(s, (a - (s - bb)) + (b - bb))
    }

    /// a + b with its rounding error, for |a| ≥ |b|.
    const fn fast_two_sum(a: f64, b: f64) -> Self {
        let s = a + b;
        Self(s, b - (s - a))
    }

    /// a·b with its rounding error (Dekker, without fused multiply-add).
    const fn two_prod(a: f64, b: f64) -> Self {
        const fn split(a: f64) -> (f64, f64) {
            let c = 134_217_729.0 * a;
            let hi = c - (c - a);
            (hi, a - hi)
        }
        let p = a * b;
        let (ah, al) = split(a);
        let (bh, bl) = split(b);
        Self(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    const fn add(self, o: Self) -> Self {
        let s = Self::two_sum(self.0, o.0);
        let t = Self::two_sum(self.1, o.1);
        let s = Self::fast_two_sum(s.0, s.1 + t.0);
        Self::fast_two_sum(s.0, s.1 + t.1)
    }

    const fn mul(self, o: Self) -> Self {
        let p = Self::two_prod(self.0, o.0);
        Self::fast_two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
    }
}

/// 256/log10(2) in double-double: t = log10(Y) times this, Y = 2^(t/256).
const LOG2_10_TIMES_256_DD: DoubleDouble =
    DoubleDouble(LOG2_10_TIMES_256, 4.253_740_843_452_395_5e-14);

/// Terms per lane pair: (P_s, P_r), (I_s, I_r), (t_a, t_0), the order of the fields of
/// [`ScaledParameters`], so that each pair also goes out as one vector; and U split into its low
/// and high halves, C′_0..C′_7 and C′_8..C′_14 (U = low + u⁸·high, which is exactly what
/// Estrin's tree computes for 15 terms). Each is the longest fit of the pair over both bursts
/// (checked at compile time). The same sizes for both bursts keep one copy of the code, which the
/// compiler cannot specialise on one burst's constant tables (it vectorizes the lanes less well
/// when it does).
const TERMS_A: usize = 12;
const TERMS_B: usize = 9;
const TERMS_C: usize = 10;
const TERMS_D: usize = 8;
/// The most segment joints of one burst's fits together (free air: I_s at 0.792, t_0 at 0.888
/// and 2.28; surface: 0.955, 1.01, 2.78).
const MAX_JOINTS: usize = 3;

/// Lane of each quantity in [`Lanes`] (U has lanes 6 and 7, its low and high halves).
const PS: usize = 0;
const PR: usize = 1;
const IS: usize = 2;
const IR: usize = 3;
const TA: usize = 4;
const T0: usize = 5;
const U: usize = 6;

/// Every quantity's segment on one zone, as lanes (see [`PS`]...[`U`]), re-centred: the lane
/// value is t = Σ a_j·(k0 + k1·log10 Z)^j = log10(Y)·256/log10(2), and Y = 2^(t/256)
/// ([`pow2_256_lanes`]).
#[derive(Debug, Clone, Copy)]
// 16-byte aligned (every field is a multiple of 16 bytes), so that the vector loads of coefficient
// pairs can be folded into the arithmetic instructions.
#[repr(C, align(16))]
struct Zone {
    k0: [f64; 8],
    k1: [f64; 8],
    a: [[f64; 2]; TERMS_A],
    b: [[f64; 2]; TERMS_B],
    c: [[f64; 2]; TERMS_C],
    d: [[f64; 2]; TERMS_D],
}

/// The lockstep evaluation tables of one burst.
#[derive(Debug)]
struct Lanes {
    /// Sorted segment joints of all fits (+∞ where there are fewer than [`MAX_JOINTS`]).
    joints: [f64; MAX_JOINTS],
    /// Zone k covers [joints[k−1], joints[k]).
    zones: [Zone; MAX_JOINTS + 1],
}

/// Copies `a[first..]` into lane `lane` of `dst`, checking that nothing non-zero is dropped.
const fn fill<const N: usize>(
    dst: &mut [[f64; 2]; N],
    lane: usize,
    a: &[f64; MAX_TERMS],
    first: usize,
) {
    let mut i = first;
    while i < MAX_TERMS {
        if i - first < N {
            dst[i - first][lane] = a[i];
        } else {
            assert!(a[i] == 0.0, "a fit has more terms than its lane pair");
        }
        i += 1;
    }
}

/// The coefficients of `seg` re-centred on the part of [`z_lo`, `z_hi`] that the segment covers,
/// times 256/log10(2), and the new k0: Σ a_j·(k0′ + k1·lz)^j = (Σ C_i·(k0 + k1·lz)^i)·256/log10(2).
const fn recentred(seg: &Segment, z_lo: f64, z_hi: f64) -> ([f64; MAX_TERMS], f64) {
    let lo = if z_lo > seg.z_min { z_lo } else { seg.z_min };
    let hi = if z_hi < seg.z_max { z_hi } else { seg.z_max };
    // The centre of the u interval, rounded to a multiple of 1/1024 for the new k0 (any centre
    // gives the same polynomial; this one keeps the terms small).
    let mid = seg.k0 + seg.k1 * 0.5 * (log10_normal(lo) + log10_normal(hi));
    let k0 = {
        let d = (seg.k0 - mid) * 1024.0;
        let r = (d + ROUND_SHIFT) - ROUND_SHIFT;
        r / 1024.0
    };
    // u = u_c + u′ with u′ = k0′ + k1·lz: u_c = k0 − k0′, exact in double-double.
    let uc = DoubleDouble::two_sum(seg.k0, -k0);
    let mut c = [DoubleDouble::new(0.0); MAX_TERMS];
    let mut i = 0;
    while i < MAX_TERMS {
        c[i] = DoubleDouble::new(seg.c[i]);
        i += 1;
    }
    // Taylor shift by repeated synthetic division: coefficients of P(u_c + u′) in u′.
    let mut j = 0;
    while j + 1 < MAX_TERMS {
        let mut i = MAX_TERMS - 1;
        while i > j {
            c[i - 1] = c[i - 1].add(uc.mul(c[i]));
            i -= 1;
        }
        j += 1;
    }
    let mut a = [0.0; MAX_TERMS];
    let mut i = 0;
    while i < MAX_TERMS {
        a[i] = c[i].mul(LOG2_10_TIMES_256_DD).0;
        i += 1;
    }
    (a, k0)
}

impl Lanes {
    /// The tables for the fits in lane order, P_s, P_r, I_s, I_r, t_a, t_0, U.
    const fn new(fits: [&Fit; 7]) -> Self {
        let mut joints = [f64::INFINITY; MAX_JOINTS];
        let mut count = 0;
        let mut f = 0;
        while f < 7 {
            let segs = fits[f].segments;
            let mut s = 0;
            while s + 1 < segs.len() {
                let j = segs[s].z_max;
                let mut seen = false;
                let mut k = 0;
                while k < count {
                    seen |= joints[k] == j;
                    k += 1;
                }
                if !seen {
                    assert!(count < MAX_JOINTS, "more segment joints than MAX_JOINTS");
                    // Insertion in order.
                    let mut k = count;
                    while k > 0 && joints[k - 1] > j {
                        joints[k] = joints[k - 1];
                        k -= 1;
                    }
                    joints[k] = j;
                    count += 1;
                }
                s += 1;
            }
            f += 1;
        }
        let empty = Zone {
            k0: [0.0; 8],
            k1: [0.0; 8],
            a: [[0.0; 2]; TERMS_A],
            b: [[0.0; 2]; TERMS_B],
            c: [[0.0; 2]; TERMS_C],
            d: [[0.0; 2]; TERMS_D],
        };
        let mut zones = [empty; MAX_JOINTS + 1];
        let mut k = 0;
        while k <= MAX_JOINTS {
            // The zone's Z interval; every fit's segment at its lower end is its segment on the
            // whole zone.
            let z_lo = if k == 0 { 0.0 } else { joints[k - 1] };
            let z_hi = if k == MAX_JOINTS {
                f64::INFINITY
            } else {
                joints[k]
            };
            let zone = &mut zones[k];
            let mut lane = 0;
            while lane < 7 {
                let seg = fits[lane].segment(z_lo);
                let (a, k0) = recentred(seg, z_lo, z_hi);
                zone.k0[lane] = k0;
                zone.k1[lane] = seg.k1;
                match lane {
                    PS | PR => fill(&mut zone.a, lane % 2, &a, 0),
                    IS | IR => fill(&mut zone.b, lane % 2, &a, 0),
                    TA | T0 => fill(&mut zone.c, lane % 2, &a, 0),
                    _ => {
                        // U: the low half in lane 6, the high half in lane 7.
                        zone.k0[U + 1] = k0;
                        zone.k1[U + 1] = seg.k1;
                        let mut i = 0;
                        while i < TERMS_D {
                            zone.d[i][0] = a[i];
                            i += 1;
                        }
                        fill(&mut zone.d, 1, &a, TERMS_D);
                    }
                }
                lane += 1;
            }
            k += 1;
        }
        Self { joints, zones }
    }

    /// The zone of `z` (branch-free: the number of joints at or below `z`).
    #[inline(always)]
    fn zone(&self, z: f64) -> &Zone {
        let mut k = 0;
        for j in self.joints {
            k += usize::from(z >= j);
        }
        &self.zones[k]
    }

    /// The fits' values (fit units) P_s, P_r, I_s, I_r, t_a, t_0, then the low and high halves
    /// of U's polynomial and u⁸ for it ([`shock_velocity_from_lanes`] finishes U), at `z` with
    /// log10(`z`) = `lz`. Outside a fit's range its polynomial is used as it is.
    ///
    /// Not inlined, and every pair stored as a pair: so the compiler's vectorizer pairs the lanes
    /// as they are paired here (one vector register per pair all the way), instead of mixing them
    /// with each other or with the caller's scalar work.
    #[inline(never)]
    fn values(&self, z: f64, lz: f64) -> [f64; 9] {
        let zone = self.zone(z);
        let u: [f64; 8] = core::array::from_fn(|i| zone.k0[i] + zone.k1[i] * lz);
        // The longest dependency chains first (U, then P_s, which the caller continues), so that
        // they are the oldest work when the lanes compete for the execution units.
        let d = estrin(&zone.d, [u[6], u[7]]);
        let u2 = u[6] * u[6];
        let u4 = u2 * u2;
        let a = pow2_256_lanes(estrin(&zone.a, [u[0], u[1]]));
        let b = pow2_256_lanes(estrin(&zone.b, [u[2], u[3]]));
        let c = pow2_256_lanes(estrin(&zone.c, [u[4], u[5]]));
        [a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1], u4 * u4]
    }

    /// The value (fit units) of the quantity in lane `lane` ([`PS`]...[`U`]) at `z` with
    /// log10(`z`) = `lz`, with exactly the operations of [`Lanes::values`].
    #[inline(always)]
    fn single(&self, lane: usize, z: f64, lz: f64) -> f64 {
        fn half<const N: usize>(c: &[[f64; 2]; N], l: usize, u: f64) -> f64 {
            estrin(&c.map(|p| [p[l]]), [u])[0]
        }
        let zone = self.zone(z);
        let u = zone.k0[lane] + zone.k1[lane] * lz;
        let t = match lane {
            PS | PR => half(&zone.a, lane % 2, u),
            IS | IR => half(&zone.b, lane % 2, u),
            TA | T0 => half(&zone.c, lane % 2, u),
            _ => {
                let u2 = u * u;
                let u4 = u2 * u2;
                return shock_velocity_from_halves(
                    half(&zone.d, 0, u),
                    half(&zone.d, 1, u),
                    u4 * u4,
                );
            }
        };
        pow2_256_lanes([t])[0]
    }
}

/// U (fit units) from the halves of its polynomial and u⁸: the last level of Estrin's scheme and
/// the power.
#[inline(always)]
fn shock_velocity_from_halves(low: f64, high: f64, u8: f64) -> f64 {
    pow2_256_lanes([low + u8 * high])[0]
}

/// U (fit units) from the last three values of [`Lanes::values`].
#[inline(always)]
fn shock_velocity_from_lanes(v: &[f64; 9]) -> f64 {
    shock_velocity_from_halves(v[6], v[7], v[8])
}

/// The fits of one burst type (values in the fits' own units: kPa, kPa·ms, ms, m/ms) and their
/// lockstep tables.
#[derive(Debug)]
struct Table {
    ps: Fit,
    is: Fit,
    ir: Fit,
    t0: Fit,
    u: Fit,
    /// Every fit (P_r and t_a included) in lockstep.
    lanes: Lanes,
    /// The Z range common to all fits.
    common_range: [f64; 2],
}

impl Table {
    const fn new(ps: Fit, pr: Fit, is: Fit, ir: Fit, ta: Fit, t0: Fit, u: Fit) -> Self {
        let fits = [&ps, &pr, &is, &ir, &ta, &t0, &u];
        let lanes = Lanes::new(fits);
        let mut common_range = [f64::NEG_INFINITY, f64::INFINITY];
        let mut f = 0;
        while f < 7 {
            common_range[0] = common_range[0].max(fits[f].z_min());
            common_range[1] = common_range[1].min(fits[f].z_max());
            f += 1;
        }
        Self {
            ps,
            is,
            ir,
            t0,
            u,
            lanes,
            common_range,
        }
    }

    /// The fit's own value (fit units) of the quantity in lane `lane` at `z` with log10(`z`) =
    /// `lz` (no range check: the end segments' polynomials are used outside the range).
    #[inline(always)]
    fn raw(&self, lane: usize, z: f64, lz: f64) -> f64 {
        self.lanes.single(lane, z, lz)
    }
}

static FREE_AIR: Table = Table::new(
    kb1984::FREE_AIR_SIDE_ON_OVERPRESSURE,
    kb1984::FREE_AIR_REFLECTED_OVERPRESSURE,
    kb1984::FREE_AIR_SIDE_ON_IMPULSE,
    kb1984::FREE_AIR_REFLECTED_IMPULSE,
    kb1984::FREE_AIR_ARRIVAL_TIME,
    kb1984::FREE_AIR_POSITIVE_DURATION,
    kb1984::FREE_AIR_SHOCK_VELOCITY,
);

static SURFACE: Table = Table::new(
    kb1984::SURFACE_SIDE_ON_OVERPRESSURE,
    kb1984::SURFACE_REFLECTED_OVERPRESSURE,
    kb1984::SURFACE_SIDE_ON_IMPULSE,
    kb1984::SURFACE_REFLECTED_IMPULSE,
    kb1984::SURFACE_ARRIVAL_TIME,
    kb1984::SURFACE_POSITIVE_DURATION,
    kb1984::SURFACE_SHOCK_VELOCITY,
);

#[inline(always)]
fn table(burst: Burst) -> &'static Table {
    match burst {
        Burst::FreeAir => &FREE_AIR,
        Burst::Surface => &SURFACE,
    }
}

/// 10^x (any x; see [`exp10`]).
#[inline(always)]
fn pow10(x: f64) -> f64 {
    exp10(x)
}

/// Every value at `z` (finite, > 0): the body of [`scaled`].
#[inline(always)]
fn evaluate(z: f64, burst: Burst) -> ScaledParameters {
    let t = table(burst);
    let [z0, z1] = t.common_range;
    let (ps, pr, is, ir, ta, t0, u, flags) = if z >= z0 && z <= z1 {
        // The common case: every fit in range (Z is normal here).
        let v = t.lanes.values(z, log10_normal(z));
        let u = shock_velocity_from_lanes(&v);
        (v[0], v[1], v[2], v[3], v[4], v[5], u, Extrapolation::NONE)
    } else if t.ps.contains(z) {
        // Only the duration is out of its range (its fit starts later).
        let lz = log10_fast(z);
        let v = t.lanes.values(z, lz);
        let u = shock_velocity_from_lanes(&v);
        let (t0, flags) = cold_duration(t, z, lz);
        (v[0], v[1], v[2], v[3], v[4], t0, u, flags)
    } else {
        cold_all(t, z, log10_fast(z))
    };
    // Exactly the functions of `rankine_hugoniot` (a documented property: q, u and ρ are the
    // Rankine–Hugoniot values of the returned P_s, to the bit).
    let ps_pa = ps * 1e3;
    ScaledParameters {
        z,
        side_on_overpressure: ps_pa,
        reflected_overpressure: pr * 1e3,
        // kPa·ms = Pa·s.
        side_on_impulse: is,
        reflected_impulse: ir,
        arrival_time: ta * 1e-3,
        positive_duration: t0 * 1e-3,
        shock_velocity: u * 1e3,
        dynamic_pressure: rh::dynamic_pressure(ps_pa),
        particle_velocity: rh::particle_velocity(ps_pa),
        density: rh::density(ps_pa),
        extrapolated: flags,
    }
}

/// The duration (fit units), extended outside its fit, and its flags.
#[cold]
#[inline(never)]
fn cold_duration(t: &Table, z: f64, lz: f64) -> (f64, Extrapolation) {
    if t.t0.contains(z) {
        (t.raw(T0, z, lz), Extrapolation::NONE)
    } else {
        let side = if z < t.t0.z_min() {
            Extrapolation::NEAR_FIELD
        } else {
            Extrapolation::FAR_FIELD
        };
        (
            t.t0.extend_log_log(z, lz),
            Extrapolation::POSITIVE_DURATION | side,
        )
    }
}

/// Every value (fit units) and the flags when Z is outside the P_s fit.
#[cold]
#[inline(never)]
fn cold_all(t: &Table, z: f64, lz: f64) -> (f64, f64, f64, f64, f64, f64, f64, Extrapolation) {
    let (ps, pr, is, ir, ta, u, flags) = cold_main(t, z, lz);
    let (t0, t0_flags) = cold_duration(t, z, lz);
    (ps, pr, is, ir, ta, t0, u, flags | t0_flags)
}

/// P_s, P_r, I_s, I_r, t_a, U (fit units) and flags outside the common range.
#[cold]
#[inline(never)]
fn cold_main(t: &Table, z: f64, lz: f64) -> (f64, f64, f64, f64, f64, f64, Extrapolation) {
    let ps = t.ps.extend_log_log(z, lz);
    let is = t.is.extend_log_log(z, lz);
    let ir = t.ir.extend_log_log(z, lz);
    let (pr, ta, side) = if z < t.ps.z_min() {
        // Near field: P_r/P_s held; t_a proportional to Z (a constant-speed start).
        let z0 = t.ps.z_min();
        let l0 = log10_fast(z0);
        (
            t.raw(PR, z0, l0),
            t.raw(TA, z0, l0) * (z / z0),
            Extrapolation::NEAR_FIELD,
        )
    } else {
        let z1 = t.ps.z_max();
        let l1 = log10_fast(z1);
        let u_end = t.raw(U, z1, l1);
        let pr = ps * far_field_reflection_ratio(t, ps * 1e3);
        // `min` keeps Z near f64::MAX finite.
        let ta = (t.raw(TA, z1, l1) + (z - z1) / u_end).min(f64::MAX);
        (pr, ta, Extrapolation::FAR_FIELD)
    };
    let u = cold_shock_velocity(t, z, lz);
    let flags = Extrapolation::SIDE_ON_OVERPRESSURE
        | Extrapolation::REFLECTED_OVERPRESSURE
        | Extrapolation::SIDE_ON_IMPULSE
        | Extrapolation::REFLECTED_IMPULSE
        | Extrapolation::ARRIVAL_TIME
        | Extrapolation::SHOCK_VELOCITY
        | Extrapolation::DYNAMIC_PRESSURE
        | Extrapolation::PARTICLE_VELOCITY
        | Extrapolation::DENSITY
        | side;
    (ps, pr, is, ir, ta, u, flags)
}

/// U (m/ms) outside the range: held in the near field, relaxing to c0 with the Rankine–Hugoniot
/// excess speed of the extended P_s in the far field.
#[cold]
#[inline(never)]
fn cold_shock_velocity(t: &Table, z: f64, lz: f64) -> f64 {
    if z < t.u.z_min() {
        return pow10(t.u.start_state().1);
    }
    let z1 = t.u.z_max();
    let l1 = log10_fast(z1);
    let u_end = t.raw(U, z1, l1) * 1e3;
    let ps_end = t.raw(PS, z1, l1) * 1e3;
    let ps = t.ps.extend_log_log(z, lz) * 1e3;
    let c0 = rh::SOUND_SPEED;
    let excess = (rh::shock_mach_number(ps) - 1.0) / (rh::shock_mach_number(ps_end) - 1.0);
    (c0 + (u_end - c0) * excess) * 1e-3
}

/// P_r/P_s in the far field for side-on overpressure `ps` (Pa, at most P_s(40)): the fit's value
/// at Z = 40 relaxing to 2 as the ideal-gas coefficient does,
/// C_r = 2 + (C_r,end − 2)·(C_RH(P_s) − 2)/(C_RH(P_s,end) − 2).
fn far_field_reflection_ratio(t: &Table, ps: f64) -> f64 {
    let z1 = t.ps.z_max();
    let l1 = log10_fast(z1);
    let ps_end = t.raw(PS, z1, l1) * 1e3;
    let cr_end = t.raw(PR, z1, l1) * 1e3 / ps_end;
    let rh_ratio = (rh::normal_reflection_coefficient(ps) - 2.0)
        / (rh::normal_reflection_coefficient(ps_end) - 2.0);
    2.0 + (cr_end - 2.0) * rh_ratio
}

/// Z with P_s(Z) = `ps_kpa` on the extended curve (> 0, finite).
fn invert_side_on_overpressure(t: &Table, ps_kpa: f64) -> f64 {
    let f = &t.ps;
    let (lz_end, ly_end, slope_end) = f.end_state();
    let target = log10_fast(ps_kpa);
    if target <= ly_end {
        // Far-field line: exact inverse (the end slope is negative).
        let lz = lz_end + (target - ly_end) / slope_end;
        return pow10(lz.min(300.0));
    }
    let (lz_start, ly_start, _) = f.start_state();
    if target >= ly_start {
        return f.z_min();
    }
    // Safeguarded Newton on log10 P_s(log10 Z), which decreases monotonically in the range.
    let (mut lo, mut hi) = (lz_start, lz_end);
    let mut lz = lz_start + (lz_end - lz_start) * (ly_start - target) / (ly_start - ly_end);
    for _ in 0..60 {
        let s = f.segment(pow10(lz));
        let (ly, slope) = s.log10_value_and_slope(lz);
        let r = ly - target;
        if r > 0.0 {
            lo = lz;
        } else {
            hi = lz;
        }
        let mut next = if slope < 0.0 {
            lz - r / slope
        } else {
            f64::NAN
        };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - lz).abs() < 1e-14 || hi - lo < 1e-14 {
            lz = next;
            break;
        }
        lz = next;
    }
    pow10(lz)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BURSTS: [Burst; 2] = [Burst::FreeAir, Burst::Surface];

    /// An independent, straightforward evaluation of every value, as this module computed them
    /// before the lockstep evaluation: each fit by Horner's scheme, 10^x as exp(x·ln 10) and
    /// log10 Z from the platform (`crate::math`), the Rankine–Hugoniot values from
    /// [`crate::rankine_hugoniot`], and the same out-of-range rules.
    mod reference {
        use super::super::*;
        use crate::math::{exp, log10};
        use core::f64::consts::LN_10;

        fn pow10(x: f64) -> f64 {
            exp(x * LN_10)
        }

        /// log10 Y of one segment by Horner's scheme.
        fn horner(s: &Segment, lz: f64) -> f64 {
            let u = s.k0 + s.k1 * lz;
            s.c.iter().rev().fold(0.0, |acc, &c| acc * u + c)
        }

        fn raw(f: &Fit, z: f64, lz: f64) -> f64 {
            pow10(horner(f.segment(z), lz))
        }

        fn state(s: &Segment, z: f64) -> (f64, f64, f64) {
            let lz = log10(z);
            let (ly, slope) = s.log10_value_and_slope(lz);
            (lz, ly, slope)
        }

        fn extend_log_log(f: &Fit, z: f64, lz: f64) -> f64 {
            if z < f.z_min() {
                pow10(state(&f.segments[0], f.z_min()).1)
            } else {
                let (lz_end, ly_end, slope) = state(&f.segments[f.segments.len() - 1], f.z_max());
                pow10(ly_end + slope * (lz - lz_end))
            }
        }

        /// The fits of one burst, from the coefficient tables.
        pub(in super::super) struct Fits {
            pub ps: Fit,
            pub pr: Fit,
            pub is: Fit,
            pub ir: Fit,
            pub ta: Fit,
            pub t0: Fit,
            pub u: Fit,
        }

        pub(in super::super) fn fits(burst: Burst) -> Fits {
            match burst {
                Burst::FreeAir => Fits {
                    ps: kb1984::FREE_AIR_SIDE_ON_OVERPRESSURE,
                    pr: kb1984::FREE_AIR_REFLECTED_OVERPRESSURE,
                    is: kb1984::FREE_AIR_SIDE_ON_IMPULSE,
                    ir: kb1984::FREE_AIR_REFLECTED_IMPULSE,
                    ta: kb1984::FREE_AIR_ARRIVAL_TIME,
                    t0: kb1984::FREE_AIR_POSITIVE_DURATION,
                    u: kb1984::FREE_AIR_SHOCK_VELOCITY,
                },
                Burst::Surface => Fits {
                    ps: kb1984::SURFACE_SIDE_ON_OVERPRESSURE,
                    pr: kb1984::SURFACE_REFLECTED_OVERPRESSURE,
                    is: kb1984::SURFACE_SIDE_ON_IMPULSE,
                    ir: kb1984::SURFACE_REFLECTED_IMPULSE,
                    ta: kb1984::SURFACE_ARRIVAL_TIME,
                    t0: kb1984::SURFACE_POSITIVE_DURATION,
                    u: kb1984::SURFACE_SHOCK_VELOCITY,
                },
            }
        }

        fn far_field_reflection_ratio(t: &Fits, ps: f64) -> f64 {
            let z1 = t.ps.z_max();
            let l1 = log10(z1);
            let ps_end = raw(&t.ps, z1, l1) * 1e3;
            let cr_end = raw(&t.pr, z1, l1) * 1e3 / ps_end;
            let rh_ratio = (rh::normal_reflection_coefficient(ps) - 2.0)
                / (rh::normal_reflection_coefficient(ps_end) - 2.0);
            2.0 + (cr_end - 2.0) * rh_ratio
        }

        fn shock_velocity_outside(t: &Fits, z: f64, lz: f64) -> f64 {
            if z < t.u.z_min() {
                return pow10(state(&t.u.segments[0], t.u.z_min()).1);
            }
            let z1 = t.u.z_max();
            let l1 = log10(z1);
            let u_end = raw(&t.u, z1, l1) * 1e3;
            let ps_end = raw(&t.ps, z1, l1) * 1e3;
            let ps = extend_log_log(&t.ps, z, lz) * 1e3;
            let c0 = rh::SOUND_SPEED;
            let excess = (rh::shock_mach_number(ps) - 1.0) / (rh::shock_mach_number(ps_end) - 1.0);
            (c0 + (u_end - c0) * excess) * 1e-3
        }

        pub(super) fn scaled(z: f64, burst: Burst) -> ScaledParameters {
            let t = &fits(burst);
            let lz = log10(z);
            let mut flags = Extrapolation::NONE;
            let (ps, pr, is, ir, ta, u);
            if t.ps.contains(z) {
                ps = raw(&t.ps, z, lz);
                pr = raw(&t.pr, z, lz);
                is = raw(&t.is, z, lz);
                ir = raw(&t.ir, z, lz);
                ta = raw(&t.ta, z, lz);
                u = raw(&t.u, z, lz);
            } else {
                ps = extend_log_log(&t.ps, z, lz);
                is = extend_log_log(&t.is, z, lz);
                ir = extend_log_log(&t.ir, z, lz);
                let side;
                if z < t.ps.z_min() {
                    let z0 = t.ps.z_min();
                    let l0 = log10(z0);
                    pr = raw(&t.pr, z0, l0);
                    ta = raw(&t.ta, z0, l0) * (z / z0);
                    side = Extrapolation::NEAR_FIELD;
                } else {
                    let z1 = t.ps.z_max();
                    let l1 = log10(z1);
                    pr = ps * far_field_reflection_ratio(t, ps * 1e3);
                    ta = (raw(&t.ta, z1, l1) + (z - z1) / raw(&t.u, z1, l1)).min(f64::MAX);
                    side = Extrapolation::FAR_FIELD;
                }
                u = shock_velocity_outside(t, z, lz);
                flags = Extrapolation(
                    Extrapolation::ALL_QUANTITIES.0 & !Extrapolation::POSITIVE_DURATION.0,
                ) | side;
            }
            let t0 = if t.t0.contains(z) {
                raw(&t.t0, z, lz)
            } else {
                flags |= Extrapolation::POSITIVE_DURATION;
                flags |= if z < t.t0.z_min() {
                    Extrapolation::NEAR_FIELD
                } else {
                    Extrapolation::FAR_FIELD
                };
                extend_log_log(&t.t0, z, lz)
            };
            let ps_pa = ps * 1e3;
            ScaledParameters {
                z,
                side_on_overpressure: ps_pa,
                reflected_overpressure: pr * 1e3,
                side_on_impulse: is,
                reflected_impulse: ir,
                arrival_time: ta * 1e-3,
                positive_duration: t0 * 1e-3,
                shock_velocity: u * 1e3,
                dynamic_pressure: rh::dynamic_pressure(ps_pa),
                particle_velocity: rh::particle_velocity(ps_pa),
                density: rh::density(ps_pa),
                extrapolated: flags,
            }
        }
    }

    /// Every value against [`reference::scaled`] on 10,000 log-spaced Z in 0.01..1000 (near
    /// field, every segment of both bursts, far field), plus every segment end and its
    /// neighbouring doubles: relative error at most 1e-13 and exactly the same flags.
    #[test]
    fn matches_the_reference_evaluation() {
        let mut zs: alloc::vec::Vec<f64> = (0..10_000)
            .map(|i| 0.01 * 1e5f64.powf(f64::from(i) / 9_999.0))
            .collect();
        for b in BURSTS {
            let t = reference::fits(b);
            for f in [&t.ps, &t.pr, &t.is, &t.ir, &t.ta, &t.t0, &t.u] {
                for s in f.segments {
                    for z in [s.z_min, s.z_max] {
                        zs.extend([
                            z,
                            f64::from_bits(z.to_bits() - 1),
                            f64::from_bits(z.to_bits() + 1),
                        ]);
                    }
                }
            }
        }
        let mut worst = [(0.0f64, 0.0f64); 10];
        for b in BURSTS {
            for &z in &zs {
                let p = scaled(z, b).unwrap();
                let r = reference::scaled(z, b);
                assert_eq!(p.extrapolated, r.extrapolated, "{b:?} z = {z}");
                assert_eq!(p.z, r.z);
                let pairs = [
                    (p.side_on_overpressure, r.side_on_overpressure),
                    (p.reflected_overpressure, r.reflected_overpressure),
                    (p.side_on_impulse, r.side_on_impulse),
                    (p.reflected_impulse, r.reflected_impulse),
                    (p.arrival_time, r.arrival_time),
                    (p.positive_duration, r.positive_duration),
                    (p.shock_velocity, r.shock_velocity),
                    (p.dynamic_pressure, r.dynamic_pressure),
                    (p.particle_velocity, r.particle_velocity),
                    (p.density, r.density),
                ];
                for (k, (a, e)) in pairs.into_iter().enumerate() {
                    let err = (a / e - 1.0).abs();
                    assert!(
                        err <= 1e-13,
                        "{b:?} z = {z}, value {k}: {a} vs {e} ({err:e})"
                    );
                    if err > worst[k].0 {
                        worst[k] = (err, z);
                    }
                }
            }
        }
        // Shown with `--nocapture`.
        #[cfg(feature = "std")]
        std::println!("largest relative errors (value: error at Z): {worst:?}");
    }

    /// Inside the fits' ranges every fitted value is within a few ulp of the exact value of its
    /// polynomial (computed here in double-double arithmetic by Horner's scheme, from the same
    /// rounded log10 Z), more accurate than the straightforward evaluation of the reference.
    #[test]
    fn fitted_values_are_within_a_few_ulp_of_the_exact_polynomials() {
        use crate::math::exp;
        type Dd = DoubleDouble;
        // ln 10 in double-double.
        const LN_10: Dd = DoubleDouble(core::f64::consts::LN_10, -2.170_756_223_382_249_4e-16);
        for b in BURSTS {
            let (t, f) = (table(b), reference::fits(b));
            let fits = [&f.ps, &f.pr, &f.is, &f.ir, &f.ta, &f.t0, &f.u];
            for (lane, f) in fits.into_iter().enumerate() {
                let mut worst: f64 = 0.0;
                for i in 0..4_000 {
                    let z = f.z_min() * (f.z_max() / f.z_min()).powf(f64::from(i) / 3_999.0);
                    let lz = log10_fast(z);
                    let s = f.segment(z);
                    let u = Dd::new(s.k0).add(Dd::two_prod(s.k1, lz));
                    let ly =
                        s.c.iter()
                            .rev()
                            .fold(Dd::new(0.0), |acc, &c| acc.mul(u).add(Dd::new(c)));
                    let x = ly.mul(LN_10);
                    let exact = exp(x.0) * (1.0 + x.1);
                    let err = (t.raw(lane, z, lz) / exact - 1.0).abs();
                    // Four ulp of Y, plus four ulp of log10 Y: the resolution of log10 Y itself,
                    // which any computation of 10^(log10 Y) inherits (ln 10·ulp relative).
                    let ulp = f64::EPSILON;
                    let tolerance = 4.0 * ulp + 4.0 * core::f64::consts::LN_10 * ulp * ly.0.abs();
                    worst = worst.max(err / tolerance);
                }
                assert!(worst <= 1.0, "lane {lane}: {worst} of the tolerance");
            }
        }
    }

    /// The lockstep lanes and a segment evaluated alone ([`Segment::value`], used by
    /// [`shock_velocity`] and the out-of-range rules) give the same bits.
    #[test]
    fn lanes_and_segments_agree_exactly() {
        for t in [&FREE_AIR, &SURFACE] {
            for i in 0..2_000 {
                let z = t.ps.z_min() * (t.ps.z_max() / t.ps.z_min()).powf(f64::from(i) / 1_999.0);
                let lz = log10_fast(z);
                let v = t.lanes.values(z, lz);
                let lane = [
                    v[0],
                    v[1],
                    v[2],
                    v[3],
                    v[4],
                    v[5],
                    shock_velocity_from_lanes(&v),
                ];
                for (k, v) in lane.into_iter().enumerate() {
                    assert_eq!(v.to_bits(), t.raw(k, z, lz).to_bits(), "z = {z}, fit {k}");
                }
            }
        }
    }

    #[test]
    fn errors_for_bad_z() {
        for z in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(scaled(z, Burst::FreeAir).is_err(), "{z}");
        }
        assert!(Charge::new(DVec3::ZERO, 0.0, Burst::FreeAir).is_err());
        assert!(Charge::new(DVec3::new(f64::NAN, 0.0, 0.0), 1.0, Burst::FreeAir).is_err());
        let c = Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap();
        assert!(c.parameters_at(0.0).is_err());
        assert!(c.parameters_at(f64::NAN).is_err());
    }

    #[test]
    fn kb_spot_values_at_z_one() {
        // Independent cross-check: Kinney & Graham 1985 (formulas.csv F1) is within ±10 % of KB
        // free air over Z = 0.06-20.
        let z: f64 = 1.0;
        let kg = 808.0 * (1.0 + (z / 4.5).powi(2))
            / ((1.0 + (z / 0.048).powi(2))
                * (1.0 + (z / 0.32).powi(2))
                * (1.0 + (z / 1.35).powi(2)))
            .sqrt()
            * rh::AMBIENT_PRESSURE;
        let p = scaled(z, Burst::FreeAir).unwrap();
        assert!(
            (p.side_on_overpressure / kg - 1.0).abs() < 0.10,
            "{} vs {kg}",
            p.side_on_overpressure
        );
    }

    #[test]
    fn joints_and_ends_are_finite_and_flags_exact() {
        for b in BURSTS {
            let (z0, z1) = fit_range(b);
            let (d0, _) = duration_fit_range(b);
            for z in [z0, z1, d0, 1.0, 2.0] {
                let p = scaled(z, b).unwrap();
                if z >= d0 {
                    assert!(p.extrapolated.is_none(), "{b:?} {z} {:?}", p.extrapolated);
                }
            }
            let below = scaled(z0 * 0.999, b).unwrap().extrapolated;
            assert!(below.contains(Extrapolation::ALL_QUANTITIES | Extrapolation::NEAR_FIELD));
            let above = scaled(z1 * 1.001, b).unwrap().extrapolated;
            assert!(above.contains(Extrapolation::ALL_QUANTITIES | Extrapolation::FAR_FIELD));
            let mid = scaled(0.5 * (z0 + d0), b).unwrap().extrapolated;
            assert_eq!(
                mid,
                Extrapolation::POSITIVE_DURATION | Extrapolation::NEAR_FIELD
            );
        }
    }

    #[test]
    fn shock_velocity_fast_path_matches_scaled() {
        for b in BURSTS {
            for z in [1e-3, 0.06, 0.3, 1.0, 7.0, 39.0, 80.0, 1e4] {
                let a = shock_velocity(z, b);
                let s = scaled(z, b).unwrap().shock_velocity;
                assert!((a / s - 1.0).abs() < 1e-14, "{b:?} {z}: {a} vs {s}");
            }
            assert!(shock_velocity(f64::NAN, b).is_finite());
            assert!(shock_velocity(-1.0, b).is_finite());
            assert!(shock_velocity(f64::INFINITY, b) >= rh::SOUND_SPEED);
        }
        let c = Charge {
            position: DVec3::ZERO,
            tnt_mass: f64::NAN,
            burst: Burst::FreeAir,
        };
        assert!(c.shock_velocity_at(f64::NAN).is_finite());
    }

    #[test]
    fn inverse_of_side_on_overpressure() {
        for b in BURSTS {
            let (z0, _) = fit_range(b);
            for z in [
                0.06, 0.07, 0.1, 0.5, 0.792, 0.955, 1.0, 3.0, 10.0, 39.9, 100.0, 1e4,
            ] {
                let ps = scaled(z, b).unwrap().side_on_overpressure;
                let back = scaled_distance_for_overpressure(ps, b).unwrap();
                let expected = z.max(z0);
                assert!((back / expected - 1.0).abs() < 1e-9, "{b:?} {z} -> {back}");
            }
            assert_eq!(scaled_distance_for_overpressure(1e12, b).unwrap(), z0);
            assert!(scaled_distance_for_overpressure(0.0, b).is_err());
        }
    }
}
