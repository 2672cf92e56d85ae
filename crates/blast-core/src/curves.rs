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
//! P0 = 101.325 kPa, c0 = 340.29 m/s, ρ0 = 1.225 kg/m³): inside the fits' range they are
//! tabulated with the fits, within 2 ulp of the exact relations applied to the exact P_s (so
//! within a few ulp of the relations applied to the returned, rounded P_s).
//!
//! Inside the fits' range [`scaled`] evaluates no logarithm, power, square root or division:
//! the build script tabulates every quantity per cell of Z's floating-point bits (16 cells per
//! octave) as a polynomial of 10 to 13 terms, within 2 ulp of the exact fit. The tables are
//! about 135 KB of read-only data per burst type (270 KB in all), which matters only on small
//! embedded targets. What the reference records about the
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
use crate::math::{cbrt, exp10, log10_fast, log10_normal};
use crate::rankine_hugoniot as rh;

mod kb1984;
use kb1984::MAX_TERMS;

/// Double-double arithmetic, shared with the build script, for the tests of the tables.
#[cfg(test)]
#[path = "../build/dd.rs"]
mod dd;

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

// ---------------------------------------------------------------------------------------------
// Evaluation
// ---------------------------------------------------------------------------------------------
//
// Each fit is Y = 10^(Σ C_i·(K0 + K1·log10 Z)^i): evaluated as written, [`scaled`] would cost
// a logarithm, seven polynomials of up to 15 terms, seven powers of ten, and a square root and
// divisions for the Rankine–Hugoniot values. Instead the build script (`build.rs`) tabulates
// every quantity, as the fit gives it, by *cells*: a cell is a Z interval on which the leading
// bits of the `f64` Z (its exponent and the first [`GRID_BITS`] = 4 bits of its mantissa) are
// constant, 16 cells per octave, about 150 cells per burst. On each cell every quantity is one
// polynomial in the position x in [−1, 1) of Z in the cell: its Taylor series there (the series
// of log10 Z composed with the fit's polynomial, then its exponential; for q, u and ρ the
// Rankine–Hugoniot relations applied to the series of P_s), computed in double-double
// arithmetic, economised with Chebyshev polynomials to 10 to 13 terms at a cost below 1e-16
// relative (the build checks it; the largest is 8e-17), and rounded once. A cell with a segment
// joint inside holds one polynomial for each side. The tables take about 135 KB per burst.
//
// So an evaluation is a shift of Z's bits (the cell), a mask (x, exactly) and Estrin's scheme
// on five lane pairs, (P_s, P_r), (I_s, I_r), (t_a, t_0), (U, ρ), (q, u), one vector register
// per pair: no logarithm, no power, no division. Every value is within 2 ulp of the exact value
// of its fit (tested against a double-double evaluation of the fits' own polynomials and of the
// Rankine–Hugoniot relations), more accurate than evaluating the fits as written, and needs
// plain `f64` additions and multiplications only: the same bits on every platform.
// [`Grid::single`] gives one quantity with exactly the operations of its lane, for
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

impl Segment {
    /// (log10(Y), d log10(Y) / d log10(Z)) at log10(Z) = `lz`, by Horner's scheme (for the
    /// out-of-range rules and the inverse of P_s, which need the slope).
    const fn log10_value_and_slope(&self, lz: f64) -> (f64, f64) {
        let u = self.k0 + self.k1 * lz;
        let mut acc = 0.0;
        let mut der = 0.0;
        let mut i = MAX_TERMS;
        while i > 0 {
            i -= 1;
            der = der * u + acc;
            acc = acc * u + self.c[i];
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

    /// (log10 Z, log10 Y, slope) at the start of the fit (at compile time: `log10_normal` is
    /// `log10_fast` for a normal Z, so these are the bits a run-time evaluation would give).
    const fn start_state(&self) -> (f64, f64, f64) {
        let lz = log10_normal(self.z_min());
        let (ly, s) = self.segments[0].log10_value_and_slope(lz);
        (lz, ly, s)
    }

    /// (log10 Z, log10 Y, slope) at the end of the fit.
    const fn end_state(&self) -> (f64, f64, f64) {
        let lz = log10_normal(self.z_max());
        let (ly, s) = self.segments[self.segments.len() - 1].log10_value_and_slope(lz);
        (lz, ly, s)
    }

    #[inline(always)]
    fn contains(&self, z: f64) -> bool {
        z >= self.z_min() && z <= self.z_max()
    }

    /// The fit's ends, for its extension.
    const fn ends(&self) -> Ends {
        Ends {
            z_min: self.z_min(),
            start: self.start_state(),
            end: self.end_state(),
        }
    }
}

/// A fit's ends, prepared at compile time: Z at its start, and (log10 Z, log10 Y, slope) at its
/// start and end.
#[derive(Debug, Clone, Copy)]
struct Ends {
    z_min: f64,
    start: (f64, f64, f64),
    end: (f64, f64, f64),
}

impl Ends {
    /// Near-field hold / far-field log-log continuation with the end slope.
    #[cold]
    fn extend_log_log(&self, z: f64, lz: f64) -> f64 {
        if z < self.z_min {
            exp10(self.start.1)
        } else {
            let (lz_end, ly_end, slope) = self.end;
            exp10(ly_end + slope * (lz - lz_end))
        }
    }
}

/// `f64::from_bits`, short, for the generated tables.
const fn bits(b: u64) -> f64 {
    f64::from_bits(b)
}

/// The tables that `build.rs` generates: one grid per burst, its cell size and the term counts
/// of the lane pairs.
mod cells {
    use super::{Block, Cell, Grid, bits};
    include!(concat!(env!("OUT_DIR"), "/kb_cells.rs"));
}
use cells::{GRID_BITS, TERMS_A, TERMS_B, TERMS_C, TERMS_D, TERMS_E};

/// One cell of a grid: the block of coefficients for Z below `split` and the one from `split`
/// on (the same block, and `split` = 0, where no segment joint falls inside the cell).
#[derive(Debug)]
struct Cell {
    split: f64,
    below: u32,
    above: u32,
}

/// Every quantity's polynomial on one cell, as lane pairs: `a[n]` holds the coefficients of x^n
/// of (P_s, P_r) in kPa, `b` of (I_s, I_r) in kPa·ms, `c` of (t_a, t_0) in ms, `d` of (U in
/// m/ms, ρ in kg/m³), `e` of (q in Pa, u in m/s). Zeros for t_0 below its fit's range.
#[derive(Debug)]
// 16-byte aligned (every field is a multiple of 16 bytes), so that the vector loads of
// coefficient pairs fold into the arithmetic.
#[repr(C, align(16))]
struct Block {
    a: [[f64; 2]; TERMS_A],
    b: [[f64; 2]; TERMS_B],
    c: [[f64; 2]; TERMS_C],
    d: [[f64; 2]; TERMS_D],
    e: [[f64; 2]; TERMS_E],
}

/// A grid of cells: cell i covers the Z whose bits, shifted right by 52 − [`GRID_BITS`], are
/// `first_key + i`.
#[derive(Debug)]
struct Grid {
    first_key: u64,
    cells: &'static [Cell],
    blocks: &'static [Block],
}

impl Grid {
    /// The block of the cell of `z` (in the grid's range; a `z` outside gives an end cell's
    /// block, never a panic) and x in [−1, 1), exactly: Z = centre + x·half-width.
    #[inline(always)]
    fn locate(&self, z: f64) -> (&Block, f64) {
        const MANTISSA: u64 = (1 << 52) - 1;
        const ONE: u64 = 0x3ff0_0000_0000_0000;
        let ix = z.to_bits();
        let i = usize::try_from((ix >> (52 - GRID_BITS)).wrapping_sub(self.first_key))
            .unwrap_or(usize::MAX)
            .min(self.cells.len() - 1);
        let cell = &self.cells[i];
        let b = if z >= cell.split {
            cell.above
        } else {
            cell.below
        };
        // The mantissa bits below the cell's, as a number m in [1, 2): x = 2m − 3, exact.
        let x = f64::from_bits(((ix << GRID_BITS) & MANTISSA) | ONE) * 2.0 - 3.0;
        (&self.blocks[b as usize], x)
    }

    /// Every quantity at `z` in the grid's range, in the order of [`Q_PS`]...[`Q_UP`] (fit
    /// units for the fits, SI for ρ, q and u).
    ///
    /// Not inlined, and every pair kept as a pair: so the compiler's vectorizer pairs the lanes
    /// as they are paired here (one vector register per pair all the way).
    #[inline(never)]
    fn values(&self, z: f64) -> [f64; 10] {
        let (b, x) = self.locate(z);
        let [ps, pr] = estrin(&b.a, x);
        let [is, ir] = estrin(&b.b, x);
        let [ta, t0] = estrin(&b.c, x);
        let [u, rho] = estrin(&b.d, x);
        let [q, up] = estrin(&b.e, x);
        [ps, pr, is, ir, ta, t0, u, rho, q, up]
    }

    /// One quantity of [`values`](Self::values) ([`Q_PS`]...[`Q_UP`]), with exactly the
    /// operations of its lane.
    #[inline(always)]
    fn single(&self, quantity: usize, z: f64) -> f64 {
        fn lane<const N: usize>(c: &[[f64; 2]; N], l: usize, x: f64) -> f64 {
            estrin(&c.map(|p| [p[l]]), x)[0]
        }
        let (b, x) = self.locate(z);
        let l = quantity % 2;
        match quantity / 2 {
            0 => lane(&b.a, l, x),
            1 => lane(&b.b, l, x),
            2 => lane(&b.c, l, x),
            3 => lane(&b.d, l, x),
            _ => lane(&b.e, l, x),
        }
    }
}

/// Index of each quantity in [`Grid::values`]: the fits first, in the order of the fields of
/// [`ScaledParameters`], then the Rankine–Hugoniot values.
const Q_PS: usize = 0;
const Q_PR: usize = 1;
const Q_IS: usize = 2;
const Q_IR: usize = 3;
const Q_TA: usize = 4;
const Q_T0: usize = 5;
const Q_U: usize = 6;
const Q_RHO: usize = 7;
const Q_Q: usize = 8;
const Q_UP: usize = 9;

/// Σ c_n·x^n on `L` lanes by Estrin's scheme: terms paired with x, pairs paired with x², and so
/// on, an odd element at the end of a level carried up unchanged (four dependent multiply–add
/// levels for up to 16 terms instead of up to 15 for Horner's scheme). `N` ≥ 1.
#[inline(always)]
// Indexed: the same lane `l` of three rows of `v` in one statement.
#[allow(clippy::needless_range_loop)]
fn estrin<const L: usize, const N: usize>(c: &[[f64; L]; N], x: f64) -> [f64; L] {
    let mut v = *c;
    let mut n = N;
    let mut p = x;
    while n > 1 {
        let half = n / 2;
        for i in 0..half {
            for l in 0..L {
                v[i][l] = v[2 * i][l] + v[2 * i + 1][l] * p;
            }
        }
        if n % 2 == 1 {
            v[half] = v[n - 1];
        }
        n -= half;
        p *= p;
    }
    v[0]
}

/// The fits of one burst type (values in the fits' own units: kPa, kPa·ms, ms, m/ms) and their
/// table.
#[derive(Debug)]
struct Table {
    ps: Fit,
    t0: Fit,
    u: Fit,
    grid: &'static Grid,
    /// The ends of P_s, I_s, I_r, t_0 and U, for the extensions.
    ps_ends: Ends,
    is_ends: Ends,
    ir_ends: Ends,
    t0_ends: Ends,
    u_ends: Ends,
    /// The Z range common to all fits.
    common_range: [f64; 2],
}

impl Table {
    const fn new(fits: [Fit; 7], grid: &'static Grid) -> Self {
        let [ps, pr, is, ir, ta, t0, u] = fits;
        let all = [&ps, &pr, &is, &ir, &ta, &t0, &u];
        let mut common_range = [f64::NEG_INFINITY, f64::INFINITY];
        let mut f = 0;
        while f < 7 {
            common_range[0] = common_range[0].max(all[f].z_min());
            common_range[1] = common_range[1].min(all[f].z_max());
            // Every fit but the duration shares P_s's range (the duration's starts later), as
            // `evaluate` assumes.
            assert!(f == Q_T0 || (all[f].z_min() == ps.z_min() && all[f].z_max() == ps.z_max()));
            f += 1;
        }
        Self {
            ps_ends: ps.ends(),
            is_ends: is.ends(),
            ir_ends: ir.ends(),
            t0_ends: t0.ends(),
            u_ends: u.ends(),
            ps,
            t0,
            u,
            grid,
            common_range,
        }
    }

    /// The fit's own value (fit units) of the fitted quantity `q` ([`Q_PS`]...[`Q_U`], the
    /// order of the fits and of the fields of [`ScaledParameters`]) at `z`, which must be in
    /// the quantity's fit range (elsewhere: an end cell's polynomial, meaningless).
    #[inline(always)]
    fn raw(&self, q: usize, z: f64) -> f64 {
        self.grid.single(q, z)
    }
}

static FREE_AIR: Table = Table::new(
    [
        kb1984::FREE_AIR_SIDE_ON_OVERPRESSURE,
        kb1984::FREE_AIR_REFLECTED_OVERPRESSURE,
        kb1984::FREE_AIR_SIDE_ON_IMPULSE,
        kb1984::FREE_AIR_REFLECTED_IMPULSE,
        kb1984::FREE_AIR_ARRIVAL_TIME,
        kb1984::FREE_AIR_POSITIVE_DURATION,
        kb1984::FREE_AIR_SHOCK_VELOCITY,
    ],
    &cells::FREE_AIR_GRID,
);

static SURFACE: Table = Table::new(
    [
        kb1984::SURFACE_SIDE_ON_OVERPRESSURE,
        kb1984::SURFACE_REFLECTED_OVERPRESSURE,
        kb1984::SURFACE_SIDE_ON_IMPULSE,
        kb1984::SURFACE_REFLECTED_IMPULSE,
        kb1984::SURFACE_ARRIVAL_TIME,
        kb1984::SURFACE_POSITIVE_DURATION,
        kb1984::SURFACE_SHOCK_VELOCITY,
    ],
    &cells::SURFACE_GRID,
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
    if z >= z0 && z <= z1 {
        // The common case: every fit in range (Z is normal here).
        let v = t.grid.values(z);
        return from_values(z, &v, Extrapolation::NONE);
    }
    if t.ps.contains(z) {
        // Only the duration is out of its range (its fit starts later).
        let mut v = t.grid.values(z);
        let (t0, flags) = cold_duration(t, z, log10_fast(z));
        v[Q_T0] = t0;
        return from_values(z, &v, flags);
    }
    let (ps, pr, is, ir, ta, t0, u, flags) = cold_all(t, z, log10_fast(z));
    // Outside the table: the Rankine–Hugoniot values of the extended P_s.
    let ps_pa = ps * 1e3;
    let rh = [
        rh::density(ps_pa),
        rh::dynamic_pressure(ps_pa),
        rh::particle_velocity(ps_pa),
    ];
    from_values(z, &[ps, pr, is, ir, ta, t0, u, rh[0], rh[1], rh[2]], flags)
}

/// The parameters from the quantities in the order of [`Grid::values`] (fit units for the
/// fits, SI for the Rankine–Hugoniot values).
#[inline(always)]
fn from_values(z: f64, v: &[f64; 10], extrapolated: Extrapolation) -> ScaledParameters {
    ScaledParameters {
        z,
        side_on_overpressure: v[Q_PS] * 1e3,
        reflected_overpressure: v[Q_PR] * 1e3,
        // kPa·ms = Pa·s.
        side_on_impulse: v[Q_IS],
        reflected_impulse: v[Q_IR],
        arrival_time: v[Q_TA] * 1e-3,
        positive_duration: v[Q_T0] * 1e-3,
        shock_velocity: v[Q_U] * 1e3,
        dynamic_pressure: v[Q_Q],
        particle_velocity: v[Q_UP],
        density: v[Q_RHO],
        extrapolated,
    }
}

/// The duration (fit units), extended outside its fit, and its flags.
#[cold]
#[inline(never)]
fn cold_duration(t: &Table, z: f64, lz: f64) -> (f64, Extrapolation) {
    if t.t0.contains(z) {
        (t.raw(Q_T0, z), Extrapolation::NONE)
    } else {
        let side = if z < t.t0.z_min() {
            Extrapolation::NEAR_FIELD
        } else {
            Extrapolation::FAR_FIELD
        };
        (
            t.t0_ends.extend_log_log(z, lz),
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
    let ps = t.ps_ends.extend_log_log(z, lz);
    let is = t.is_ends.extend_log_log(z, lz);
    let ir = t.ir_ends.extend_log_log(z, lz);
    let (pr, ta, side) = if z < t.ps.z_min() {
        // Near field: P_r/P_s held; t_a proportional to Z (a constant-speed start).
        let z0 = t.ps.z_min();
        (
            t.raw(Q_PR, z0),
            t.raw(Q_TA, z0) * (z / z0),
            Extrapolation::NEAR_FIELD,
        )
    } else {
        let z1 = t.ps.z_max();
        let u_end = t.raw(Q_U, z1);
        let pr = ps * far_field_reflection_ratio(t, ps * 1e3);
        // `min` keeps Z near f64::MAX finite.
        let ta = (t.raw(Q_TA, z1) + (z - z1) / u_end).min(f64::MAX);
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
        return pow10(t.u_ends.start.1);
    }
    let z1 = t.u.z_max();
    let u_end = t.raw(Q_U, z1) * 1e3;
    let ps_end = t.raw(Q_PS, z1) * 1e3;
    let ps = t.ps_ends.extend_log_log(z, lz) * 1e3;
    let c0 = rh::SOUND_SPEED;
    let excess = (rh::shock_mach_number(ps) - 1.0) / (rh::shock_mach_number(ps_end) - 1.0);
    (c0 + (u_end - c0) * excess) * 1e-3
}

/// P_r/P_s in the far field for side-on overpressure `ps` (Pa, at most P_s(40)): the fit's value
/// at Z = 40 relaxing to 2 as the ideal-gas coefficient does,
/// C_r = 2 + (C_r,end − 2)·(C_RH(P_s) − 2)/(C_RH(P_s,end) − 2).
fn far_field_reflection_ratio(t: &Table, ps: f64) -> f64 {
    let z1 = t.ps.z_max();
    let ps_end = t.raw(Q_PS, z1) * 1e3;
    let cr_end = t.raw(Q_PR, z1) * 1e3 / ps_end;
    let rh_ratio = (rh::normal_reflection_coefficient(ps) - 2.0)
        / (rh::normal_reflection_coefficient(ps_end) - 2.0);
    2.0 + (cr_end - 2.0) * rh_ratio
}

/// Z with P_s(Z) = `ps_kpa` on the extended curve (> 0, finite).
fn invert_side_on_overpressure(t: &Table, ps_kpa: f64) -> f64 {
    let f = &t.ps;
    let (lz_end, ly_end, slope_end) = t.ps_ends.end;
    let target = log10_fast(ps_kpa);
    if target <= ly_end {
        // Far-field line: exact inverse (the end slope is negative).
        let lz = lz_end + (target - ly_end) / slope_end;
        return pow10(lz.min(300.0));
    }
    let (lz_start, ly_start, _) = t.ps_ends.start;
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

    /// Inside the fits' ranges every tabulated value is within a few ulp of the exact value of
    /// its fit: the polynomial evaluated in double-double arithmetic (`build/dd.rs`, checked
    /// against the platform's exp and ln below) at the exact log10 Z, and its power of ten.
    /// Also at every cell's ends, where the tables' polynomials are furthest from their centre.
    #[test]
    fn tabulated_values_are_within_a_few_ulp_of_the_exact_fits() {
        use dd::Dd;
        for b in BURSTS {
            let (t, f) = (table(b), reference::fits(b));
            let fits = [&f.ps, &f.pr, &f.is, &f.ir, &f.ta, &f.t0, &f.u];
            for (q, f) in fits.into_iter().enumerate() {
                let mut zs: alloc::vec::Vec<f64> = (0..4_000)
                    .map(|i| f.z_min() * (f.z_max() / f.z_min()).powf(f64::from(i) / 3_999.0))
                    .collect();
                // Cell ends (both grids' cells) and their neighbours.
                let mut z = f.z_min();
                while z < f.z_max() {
                    let bits = z.to_bits() >> 48 << 48;
                    zs.extend([f64::from_bits(bits), f64::from_bits(bits - 1)]);
                    z = f64::from_bits(bits + (1 << 48));
                }
                zs.retain(|&z| f.contains(z));
                let mut worst: f64 = 0.0;
                for z in zs {
                    let s = f.segment(z);
                    let u = Dd::new(s.k0).add(Dd::log10(z).mul_f64(s.k1));
                    let ly =
                        s.c.iter()
                            .rev()
                            .fold(Dd::ZERO, |acc, &c| acc.mul(u).add(Dd::new(c)));
                    let exact = ly.mul(dd::LN_10).exp().to_f64();
                    let err = (t.raw(q, z) / exact - 1.0).abs() / f64::EPSILON;
                    worst = worst.max(err);
                    assert!(err <= 4.0, "{b:?} quantity {q} at Z = {z}: {err} ulp");
                }
                // Shown with `--nocapture`.
                #[cfg(feature = "std")]
                std::println!("{b:?} quantity {q}: largest error {worst:.2} ulp");
            }
        }
    }

    /// The double-double routines that the tables and the test above rest on agree with the
    /// platform's exp and ln to within an ulp, and ln inverts exp to double-double accuracy.
    #[test]
    fn double_double_exp_and_ln() {
        use crate::math::{exp, ln};
        use dd::Dd;
        for i in 0..2_000 {
            let x = -40.0 + 80.0 * f64::from(i) / 1_999.0;
            let e = Dd::new(x).exp();
            assert!(
                (e.to_f64() / exp(x) - 1.0).abs() <= 2.0 * f64::EPSILON,
                "exp {x}"
            );
            let y = 1e-3 * 1e6f64.powf(f64::from(i) / 1_999.0);
            let l = Dd::ln(y);
            assert!((l.to_f64() - ln(y)).abs() <= 2.0 * f64::EPSILON * ln(y).abs().max(1.0));
            // e^(ln y) = y to far below an ulp of y.
            let back = l.exp().sub(Dd::new(y));
            assert!(back.to_f64().abs() <= 1e-28 * y, "ln {y}: {back:?}");
        }
    }

    /// Inside the range the dynamic pressure, particle velocity and density are within a few
    /// ulp of the exact Rankine–Hugoniot values (closed forms in double-double arithmetic) of
    /// the exact P_s of the fit.
    #[test]
    fn tabulated_rankine_hugoniot_values_are_within_a_few_ulp_of_the_exact_ones() {
        use dd::Dd;
        for b in BURSTS {
            let f = reference::fits(b);
            let mut worst = [0.0f64; 3];
            for i in 0..4_000 {
                let z = f.ps.z_min() * (f.ps.z_max() / f.ps.z_min()).powf(f64::from(i) / 3_999.0);
                let s = f.ps.segment(z);
                let u = Dd::new(s.k0).add(Dd::log10(z).mul_f64(s.k1));
                let ly =
                    s.c.iter()
                        .rev()
                        .fold(Dd::ZERO, |acc, &c| acc.mul(u).add(Dd::new(c)));
                // p = P_s/P0 with P_s in Pa.
                let p = ly
                    .mul(dd::LN_10)
                    .exp()
                    .mul_f64(1e3)
                    .div(Dd::new(rh::AMBIENT_PRESSURE));
                let den = p.mul_f64(0.4).add(Dd::new(2.8));
                let q = p.mul(p).div(den).mul_f64(rh::AMBIENT_PRESSURE);
                let m = Dd::ONE.add(p.mul_f64(2.4).div(Dd::new(2.8))).sqrt();
                let up = p.mul_f64(rh::SOUND_SPEED).div(m.mul_f64(1.4));
                let rho = p
                    .mul_f64(2.4)
                    .add(Dd::new(2.8))
                    .div(den)
                    .mul_f64(rh::AMBIENT_DENSITY);
                let got = scaled(z, b).unwrap();
                let pairs = [
                    (got.dynamic_pressure, q),
                    (got.particle_velocity, up),
                    (got.density, rho),
                ];
                for (k, (a, e)) in pairs.into_iter().enumerate() {
                    let err = (a / e.to_f64() - 1.0).abs() / f64::EPSILON;
                    assert!(err <= 4.0, "{b:?} Z = {z}, quantity {k}: {err} ulp");
                    worst[k] = worst[k].max(err);
                }
            }
            #[cfg(feature = "std")]
            std::println!("{b:?}: q, u, rho largest errors {worst:.2?} ulp");
        }
    }

    /// The lockstep lanes and a quantity evaluated alone ([`Grid::single`], used by
    /// [`shock_velocity`] and the out-of-range rules) give the same bits.
    #[test]
    fn lanes_and_single_quantities_agree_exactly() {
        for t in [&FREE_AIR, &SURFACE] {
            for i in 0..2_000 {
                let z = t.ps.z_min() * (t.ps.z_max() / t.ps.z_min()).powf(f64::from(i) / 1_999.0);
                let v = t.grid.values(z);
                for (k, v) in v.into_iter().enumerate() {
                    assert_eq!(v.to_bits(), t.grid.single(k, z).to_bits(), "z = {z}, {k}");
                }
                for (q, v) in v.iter().enumerate().take(Q_U + 1) {
                    assert_eq!(v.to_bits(), t.raw(q, z).to_bits());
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
