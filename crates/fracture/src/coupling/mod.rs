//! Coupling to the blast (paper §3.3 and §4): from a pressure on a pane to the critical crack
//! length a_c that seeds the pattern, or to the statement that the pane holds.
//!
//! The chain is
//!
//! 1. **plate bending**: a simply supported rectangular plate of sides `a ≥ b` and thickness `t`
//!    under a uniform pressure `q` has its peak bending stress at the centre,
//!    `σ_max = β q b² / t²`, with `β` from the aspect ratio `a / b` (small-deflection theory,
//!    ν = 0.3): Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells* (2nd ed., 1959),
//!    §30 Table 8 (`β = 6 β₁` from the tabulated moment coefficient `β₁`), the same values as
//!    Roark's *Formulas for Stress and Strain*, Table 11.4 case 1a. Between tabulated ratios `β`
//!    is interpolated linearly; beyond `a / b = 5` it is interpolated in `b / a` towards the strip
//!    limit 0.75. (Real glass panes deflect more than their thickness under blast load, and
//!    membrane action then lowers the stress; ASTM E1300 charts cover that. The linear plate is
//!    the documented, conservative simplification here.)
//! 2. **breakage**: the pane breaks when `σ_max` reaches the material's
//!    [`breaking_stress`](Material::breaking_stress); below it, [`Pane::respond`] returns
//!    [`PaneResponse::Holds`].
//! 3. **Griffith**: a crack of length `a` propagates when `K = Y σ √(π a)` reaches the fracture
//!    toughness `K_IC`, so at stress `σ` the critical length is `a_c = (1/π) (K_IC / (Y σ))²`
//!    (Ashby & Jones, *Engineering Materials 1*, ch. 13). Higher pressure, higher stress,
//!    smaller a_c, smaller fragments.
//!
//! The physical a_c of glass at its breaking stress is a fraction of a millimetre (the size of
//! the surface flaws that start the fracture), which needs a fine grid; an animator can scale it
//! before growing a pattern, keeping the pressure dependence.
//!
//! # From a charge
//!
//! [`Pane::respond_to_charge`] runs the whole chain for a blast-core
//! [`Charge`](blast_core::curves::Charge) and a pane posed in the world
//! ([`Pose`](blast_core::body::Pose); the pane lies in its frame's xy plane, centred on the
//! origin, its faces at `z = ±t/2`):
//!
//! 1. [`pane_load`]: the peak pressure on the pane is the reflected pressure `C_r(α) P_s` at
//!    the point of the pane's charge-side face nearest the charge (blast-core's Kingery–Bulmash
//!    curves and reflection coefficient, α the angle of incidence there);
//! 2. [`Pane::respond`]: whether it breaks and, if it does, the Griffith a_c;
//! 3. the pattern: the Griffith length is the size of the flaw that starts the fracture, a few
//!    micrometres at blast stresses, far below a visible pattern, so the pattern's crack
//!    length is `crack_scale × a_c` ([`CouplingParams::crack_scale`]), clamped to
//!    [3 grid cells, half the pane's shorter side]. The scale keeps Griffith's dependence on
//!    pressure (`a_c ∝ 1/σ² ∝ 1/P²`: twice the pressure, a quarter of the crack length) and
//!    sets the absolute size; the default, [`DEFAULT_CRACK_SCALE`], gives a 1 m window a few
//!    hundred fragments. The cracks start at the nearest point, kept half a grid cell inside
//!    the outline (a charge on the pane's axis starts them at the centre, like the paper's
//!    window "held in a frame").
//!
//! ```
//! # #[cfg(feature = "triangulation")]
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use fracture::blast_core::body::Pose;
//! use fracture::blast_core::curves::{Burst, Charge};
//! use fracture::coupling::{CouplingParams, Material, Pane};
//! use fracture::glam::{DQuat, DVec3};
//! use fracture::{FractureParams, Outline, ShatterParams, shatter};
//!
//! // A 1 m × 0.8 m, 6 mm window facing +z at 1 m height, 1 kg of TNT 3 m in front of it.
//! let pane = Pane {
//!     width: 1.0,
//!     height: 0.8,
//!     thickness: 0.006,
//!     material: Material::GLASS,
//! };
//! let pose = Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
//! let charge = Charge::new(DVec3::new(0.0, 1.0, 3.0), 1.0, Burst::FreeAir)?;
//!
//! let blast = pane.respond_to_charge(&charge, &pose, &CouplingParams::DEFAULT)?;
//! println!("peak pressure {:.0} Pa", blast.load.peak_pressure);
//! let seed = blast.seed.expect("1 kg at 3 m breaks the window");
//! // The pattern's shape (angles, wiggles, seed) is the caller's; size and origin the blast's.
//! let shape = FractureParams { angle_variation_deg: 20.0, ..FractureParams::DEFAULT };
//! let params = seed.params(&shape);
//!
//! let outline = Outline::rectangle(pane.width, pane.height)?;
//! let slab = ShatterParams {
//!     thickness: pane.thickness,
//!     density: pane.material.density,
//!     ..ShatterParams::DEFAULT
//! };
//! let shattered = shatter(&outline, &params, &slab)?;
//! assert!(shattered.shards.len() > 10);
//! # Ok(())
//! # }
//! # #[cfg(not(feature = "triangulation"))]
//! # fn main() {}
//! ```

use core::fmt;

mod charge;

pub use charge::{
    ChargeResponse, CouplingError, CouplingParams, DEFAULT_CRACK_SCALE, DEFAULT_FIELD_CRACK_SCALE,
    PaneLoad, PatternSeed, StressResponse, pane_load, pattern_crack_range,
};

/// Material constants in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Mode-I fracture toughness K_IC, Pa·√m.
    pub fracture_toughness: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (dimensionless).
    pub poisson_ratio: f64,
    /// Bending stress at which a pane is taken to break, Pa.
    pub breaking_stress: f64,
    /// Geometry factor Y of the Griffith criterion (1 for a through crack in a wide plate,
    /// 1.12 for a shallow surface flaw).
    pub geometry_factor: f64,
}

impl Material {
    /// Annealed soda-lime float glass.
    ///
    /// - K_IC = 0.75 MPa·√m, E = 70 GPa, ν = 0.22, ρ = 2500 kg/m³: Ashby & Jones,
    ///   *Engineering Materials 1* (tables of fracture toughness and moduli), consistent with
    ///   the soda-lime glass values of EN 572-1 (E = 70 GPa, ν = 0.2, ρ = 2500 kg/m³).
    /// - breaking stress 45 MPa: the characteristic bending strength of annealed float glass
    ///   in EN 572-1 (also the basis of EN 16612 design values).
    /// - Y = 1.12: a shallow surface flaw, where glass fracture starts.
    pub const GLASS: Self = Self {
        fracture_toughness: 0.75e6,
        density: 2500.0,
        youngs_modulus: 70e9,
        poisson_ratio: 0.22,
        breaking_stress: 45e6,
        geometry_factor: 1.12,
    };

    /// The Griffith critical crack length at tensile stress `stress` (Pa), in metres.
    pub fn critical_crack_length(&self, stress: f64) -> f64 {
        griffith_critical_length(self.fracture_toughness, self.geometry_factor, stress)
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::GLASS
    }
}

/// Griffith critical crack length `a_c = (1/π) (K_IC / (Y σ))²` in metres, for toughness
/// `k_ic` (Pa·√m), geometry factor `y` and stress `stress` (Pa). Infinite for zero stress.
pub fn griffith_critical_length(k_ic: f64, y: f64, stress: f64) -> f64 {
    let r = k_ic / (y * stress);
    r * r / core::f64::consts::PI
}

/// `(a / b, β)` for a simply supported rectangular plate under uniform pressure, ν = 0.3:
/// Timoshenko & Woinowsky-Krieger Table 8 (`β = 6 β₁`), Roark Table 11.4 case 1a.
pub const PLATE_BETA: [(f64, f64); 10] = [
    (1.0, 0.2874),
    (1.2, 0.3762),
    (1.4, 0.4530),
    (1.6, 0.5172),
    (1.8, 0.5688),
    (2.0, 0.6102),
    (3.0, 0.7134),
    (4.0, 0.7410),
    (5.0, 0.7476),
    (f64::INFINITY, 0.7500),
];

/// The coefficient β of `σ_max = β q b² / t²` for aspect ratio `ratio = a / b ≥ 1`.
pub fn plate_beta(ratio: f64) -> f64 {
    let r = ratio.max(1.0);
    for w in PLATE_BETA.windows(2) {
        let ((r0, b0), (r1, b1)) = (w[0], w[1]);
        if r <= r1 {
            if r1.is_infinite() {
                // Interpolate in b/a between 1/5 and 0.
                let s = (1.0 / r) / (1.0 / r0);
                return b1 + (b0 - b1) * s;
            }
            return b0 + (b1 - b0) * (r - r0) / (r1 - r0);
        }
    }
    PLATE_BETA[PLATE_BETA.len() - 1].1
}

/// A rectangular pane, simply supported on all four edges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pane {
    /// Width in metres (> 0).
    pub width: f64,
    /// Height in metres (> 0).
    pub height: f64,
    /// Thickness in metres (> 0).
    pub thickness: f64,
    /// The material.
    pub material: Material,
}

/// What a pressure does to a [`Pane`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PaneResponse {
    /// The peak stress stays below the breaking stress: no fracture.
    Holds {
        /// Peak bending stress, Pa.
        peak_stress: f64,
        /// The pressure at which it would break, Pa.
        breaking_pressure: f64,
    },
    /// The pane breaks; seed the pattern with `critical_crack_length`.
    Breaks {
        /// Peak bending stress, Pa.
        peak_stress: f64,
        /// Griffith a_c at the peak stress, metres.
        critical_crack_length: f64,
    },
}

/// A pane's dimensions or the pressure are not usable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaneError {
    /// The offending quantity.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
}

impl fmt::Display for PaneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid {} {}: expected a finite value > 0 (SI units)",
            self.name, self.value
        )
    }
}

impl core::error::Error for PaneError {}

impl Pane {
    /// The peak bending stress (Pa) under uniform `pressure` (Pa).
    pub fn peak_stress(&self, pressure: f64) -> f64 {
        let (a, b) = if self.width >= self.height {
            (self.width, self.height)
        } else {
            (self.height, self.width)
        };
        plate_beta(a / b) * pressure * b * b / (self.thickness * self.thickness)
    }

    /// The uniform pressure (Pa) at which the peak stress reaches the breaking stress.
    pub fn breaking_pressure(&self) -> f64 {
        self.material.breaking_stress / self.peak_stress(1.0)
    }

    /// Whether `pressure` (Pa, e.g. a blast's peak reflected overpressure) breaks the pane,
    /// and with which a_c.
    ///
    /// # Errors
    ///
    /// [`PaneError`] when a dimension is not finite and > 0, or the pressure is negative or NaN.
    pub fn respond(&self, pressure: f64) -> Result<PaneResponse, PaneError> {
        self.check_dimensions()?;
        if !(pressure.is_finite() && pressure >= 0.0) {
            return Err(PaneError {
                name: "pressure",
                value: pressure,
            });
        }
        let peak_stress = self.peak_stress(pressure);
        if peak_stress < self.material.breaking_stress {
            return Ok(PaneResponse::Holds {
                peak_stress,
                breaking_pressure: self.breaking_pressure(),
            });
        }
        Ok(PaneResponse::Breaks {
            peak_stress,
            critical_crack_length: self.material.critical_crack_length(peak_stress),
        })
    }

    /// [`PaneError`] for the first dimension that is not finite and > 0.
    fn check_dimensions(&self) -> Result<(), PaneError> {
        for (name, value) in [
            ("width", self.width),
            ("height", self.height),
            ("thickness", self.thickness),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PaneError { name, value });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_matches_the_table_and_is_monotone() {
        assert_eq!(plate_beta(1.0), 0.2874);
        assert_eq!(plate_beta(2.0), 0.6102);
        assert!((plate_beta(1.1) - 0.3318).abs() < 1e-12);
        assert!((plate_beta(1e9) - 0.75).abs() < 1e-6);
        let mut prev = 0.0;
        for i in 0..200 {
            let b = plate_beta(1.0 + 0.05 * f64::from(i));
            assert!(b >= prev);
            prev = b;
        }
    }

    #[test]
    fn griffith_length_of_glass() {
        // (1/π)(0.75e6 / (1.12 · 45e6))² = 7.05e-5 m.
        let a = Material::GLASS.critical_crack_length(45e6);
        assert!((a - 7.048e-5).abs() < 1e-7, "{a}");
    }

    #[test]
    fn more_pressure_breaks_with_a_smaller_crack() {
        let pane = Pane {
            width: 1.0,
            height: 1.0,
            thickness: 0.006,
            material: Material::GLASS,
        };
        // 1 m², 6 mm: breaking pressure = 45e6 · 0.006² / 0.2874 ≈ 5.64 kPa.
        assert!(
            (pane.breaking_pressure() - 5636.7).abs() < 1.0,
            "{}",
            pane.breaking_pressure()
        );
        assert!(matches!(
            pane.respond(5000.0),
            Ok(PaneResponse::Holds { .. })
        ));
        let Ok(PaneResponse::Breaks {
            critical_crack_length: a1,
            ..
        }) = pane.respond(10e3)
        else {
            panic!()
        };
        let Ok(PaneResponse::Breaks {
            critical_crack_length: a2,
            ..
        }) = pane.respond(40e3)
        else {
            panic!()
        };
        assert!(a2 < a1);
        assert!((a1 / a2 - 16.0).abs() < 1e-9);
        assert!(pane.respond(f64::NAN).is_err());
    }
}
