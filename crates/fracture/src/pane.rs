//! A pane and its material: the simply supported rectangular plate the blast loads, its
//! peak bending stress under a uniform pressure, whether that breaks it, the Griffith flaw
//! length at a stress, and the peak reflected pressure of a charge on a posed pane.
//!
//! [`coupling`](crate::coupling) turns these into a crack pattern;
//! [`stress`](crate::stress) gives the pane's whole stress field under a blast.

use core::fmt;

use blast_core::BlastError;
use blast_core::body::Pose;
use blast_core::curves::Charge;
use blast_core::reflection::reflection_coefficient;
use glam::{DVec2, DVec3};

use crate::math;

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
    pub(crate) fn check_dimensions(&self) -> Result<(), PaneError> {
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

/// The peak pressure on a pane and where it acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaneLoad {
    /// Peak reflected pressure at the nearest point, Pa.
    pub peak_pressure: f64,
    /// The nearest point in pane coordinates (m from the lower-left corner, as
    /// [`Outline::rectangle`](crate::Outline::rectangle) has it).
    pub nearest: DVec2,
}

/// The peak pressure of `charge` on a `width` × `height` × `thickness` pane (metres) posed at
/// `pose`: the pane lies in its frame's xy plane, centred on the origin, its faces at
/// `z = ±thickness/2`. The pressure is `C_r(α) P_s` at the point of the charge-side face
/// nearest the charge, α the angle of incidence there.
///
/// # Errors
///
/// [`BlastError::InvalidParameter`] when a dimension is not finite and > 0, or the charge is
/// on the pane (zero distance) or has an unusable mass.
pub fn pane_load(
    charge: &Charge,
    pose: &Pose,
    width: f64,
    height: f64,
    thickness: f64,
) -> Result<PaneLoad, BlastError> {
    for (name, value) in [
        ("width_m", width),
        ("height_m", height),
        ("thickness_m", thickness),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(BlastError::invalid(name, value, "a finite length > 0 m"));
        }
    }
    let c = pose.inverse_transform_point(charge.position);
    let face_z = thickness * 0.5 * c.z.signum();
    let nearest = DVec3::new(
        c.x.clamp(-0.5 * width, 0.5 * width),
        c.y.clamp(-0.5 * height, 0.5 * height),
        face_z,
    );
    let to_charge = c - nearest;
    let distance = to_charge.length();
    let blast = charge.parameters_at(distance)?;
    let cos_alpha = (to_charge.z.abs() / distance).clamp(0.0, 1.0);
    let cr0 = blast.reflected_overpressure / blast.side_on_overpressure;
    let alpha = math::acos(cos_alpha);
    let cr = reflection_coefficient(alpha, blast.side_on_overpressure, cr0);
    Ok(PaneLoad {
        peak_pressure: cr * blast.side_on_overpressure,
        nearest: DVec2::new(nearest.x + 0.5 * width, nearest.y + 0.5 * height),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use blast_core::curves::Burst;
    use glam::DQuat;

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

    #[test]
    fn head_on_charge_loads_the_centre_at_normal_reflection() {
        let charge = Charge::new(DVec3::new(0.0, 1.0, 3.0), 1.0, Burst::FreeAir).unwrap();
        let pose = Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
        let load = pane_load(&charge, &pose, 1.0, 0.8, 0.006).unwrap();
        let b = charge.parameters_at(3.0 - 0.003).unwrap();
        assert!(
            (load.peak_pressure - b.reflected_overpressure).abs() < 1e-9 * b.reflected_overpressure
        );
        assert!((load.nearest - DVec2::new(0.5, 0.4)).length() < 1e-12);
        // Off to the side, the nearest point is on the edge and the pressure is lower.
        let side = Charge::new(DVec3::new(2.0, 1.0, 1.0), 1.0, Burst::FreeAir).unwrap();
        let l2 = pane_load(&side, &pose, 1.0, 0.8, 0.006).unwrap();
        assert!((l2.nearest.x - 1.0).abs() < 1e-12);
    }
}
