//! From a blast-core charge and a posed pane to the pane's load, its response and the
//! pattern's size and origin (see the [module docs](super)).

use alloc::vec;
use core::fmt;

use blast_core::BlastError;
use blast_core::body::Pose;
use blast_core::curves::Charge;
use blast_core::reflection::reflection_coefficient;
use glam::{DVec2, DVec3};

use super::{Pane, PaneError, PaneResponse};
use crate::math;
use crate::params::FractureParams;

/// Default multiplier from the Griffith flaw length to the pattern's crack length
/// ([`CouplingParams::crack_scale`]) of [`Pane::respond_to_charge`], whose stress is the
/// static plate stress under the peak pressure.
pub const DEFAULT_CRACK_SCALE: f64 = 5.0e5;

/// Default multiplier from the Griffith flaw length to the pattern's crack length of
/// [`Pane::respond_to_blast_stress`] ([`CouplingParams::FIELD`]). Its σ1 includes the pane's
/// dynamic response, a tenth of the static stress under a short pulse (3 kg of TNT at 3 m on
/// a 1.1 m × 0.9 m, 6 mm pane: 0.52 GPa against 5.0 GPa), so its Griffith lengths are about
/// 100 times longer; this scale keeps that pane's crack length at the peak where the static
/// coupling puts it (2.8 mm).
pub const DEFAULT_FIELD_CRACK_SCALE: f64 = 5.3e3;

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

/// How [`Pane::respond_to_charge`] turns a Griffith length into a visible pattern. Plain data:
/// `CouplingParams { crack_scale: 1e6, ..CouplingParams::DEFAULT }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingParams {
    /// Multiplier from the Griffith critical crack length to the pattern's crack length
    /// (dimensionless), finite and > 0. Default [`DEFAULT_CRACK_SCALE`] (5 × 10⁵).
    pub crack_scale: f64,
    /// Cells along the pane's longer side of the grid the pattern will grow on, as
    /// [`FractureParams::grid_resolution`] (`16..=65536`), and at least 6 times the pane's
    /// aspect ratio (longer / shorter side): the crack length is at least 3 cells, the origin
    /// at least half a cell inside the outline. Default 2048.
    pub grid_resolution: u32,
}

impl CouplingParams {
    /// The documented defaults.
    pub const DEFAULT: Self = Self {
        crack_scale: DEFAULT_CRACK_SCALE,
        grid_resolution: 2048,
    };

    /// The defaults of [`Pane::respond_to_blast_stress`]: [`DEFAULT_FIELD_CRACK_SCALE`],
    /// 2048 cells.
    pub const FIELD: Self = Self {
        crack_scale: DEFAULT_FIELD_CRACK_SCALE,
        grid_resolution: 2048,
    };
}

impl Default for CouplingParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What a charge does to a posed pane: [`Pane::respond_to_charge`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargeResponse {
    /// The peak pressure and where it acts.
    pub load: PaneLoad,
    /// Whether the pane holds or breaks at that pressure, with the peak stress.
    pub response: PaneResponse,
    /// The pattern to grow: `Some` exactly when the pane breaks.
    pub seed: Option<PatternSeed>,
}

/// The range a pattern's crack length is clamped to on a `width × height` pane grown on
/// `grid_resolution` cells along its longer side: [3 grid cells, half the shorter side].
/// `None` when the grid is too coarse for the pane (3 cells longer than half its shorter
/// side: fewer than 6 × its aspect ratio).
pub fn pattern_crack_range(width: f64, height: f64, grid_resolution: u32) -> Option<(f64, f64)> {
    let cell = width.max(height) / f64::from(grid_resolution);
    let (shortest, longest) = (3.0 * cell, 0.5 * width.min(height));
    (shortest <= longest).then_some((shortest, longest))
}

/// The size and start of the crack pattern of a broken pane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternSeed {
    /// The Griffith critical crack length a_c at the peak stress, metres.
    pub griffith_crack_length: f64,
    /// The pattern's crack length: `crack_scale × a_c` clamped to [3 grid cells, half the
    /// pane's shorter side], metres.
    pub crack_length: f64,
    /// Where the cracks start: the nearest point, kept half a grid cell inside the outline
    /// (pane coordinates, metres from the lower-left corner).
    pub origin: DVec2,
    /// The grid resolution the clamps were computed for.
    pub grid_resolution: u32,
}

impl PatternSeed {
    /// `shape` (angles, wiggles, fork choice, random seed, caps) with this pattern's crack
    /// length, its one origin and its grid resolution.
    pub fn params(&self, shape: &FractureParams) -> FractureParams {
        FractureParams {
            crack_length: self.crack_length,
            origins: vec![self.origin],
            grid_resolution: self.grid_resolution,
            ..shape.clone()
        }
    }
}

/// Why [`Pane::respond_to_charge`] gave no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum CouplingError {
    /// A pane dimension is not finite and > 0.
    Pane(PaneError),
    /// The blast at the pane could not be evaluated (a charge on the pane, a bad mass).
    Blast(BlastError),
    /// The pane's stress field could not be computed ([`Pane::respond_to_blast_stress`]).
    Stress(crate::stress::StressError),
    /// A field of [`CouplingParams`] is out of range.
    OutOfRange {
        /// The field name, as in [`CouplingParams`].
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },
}

impl fmt::Display for CouplingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Pane(e) => e.fmt(f),
            Self::Blast(e) => e.fmt(f),
            Self::Stress(e) => e.fmt(f),
            Self::OutOfRange {
                name,
                value,
                expected,
            } => write!(f, "invalid {name} {value}: expected {expected}"),
        }
    }
}

impl core::error::Error for CouplingError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Pane(e) => Some(e),
            Self::Blast(e) => Some(e),
            Self::Stress(e) => Some(e),
            Self::OutOfRange { .. } => None,
        }
    }
}

impl From<PaneError> for CouplingError {
    fn from(e: PaneError) -> Self {
        Self::Pane(e)
    }
}

impl From<BlastError> for CouplingError {
    fn from(e: BlastError) -> Self {
        Self::Blast(e)
    }
}

impl Pane {
    /// This pane's dimensions and `coupling`, checked: the crack scale, the grid resolution
    /// and the pattern crack length's range on that grid.
    fn check_coupling(
        &self,
        coupling: &CouplingParams,
    ) -> Result<(f64, u32, (f64, f64)), CouplingError> {
        self.check_dimensions()?;
        let k = coupling.crack_scale;
        if !(k.is_finite() && k > 0.0) {
            return Err(CouplingError::OutOfRange {
                name: "crack_scale",
                value: k,
                expected: "a finite factor > 0",
            });
        }
        let g = coupling.grid_resolution;
        if !(16..=65536).contains(&g) {
            return Err(CouplingError::OutOfRange {
                name: "grid_resolution",
                value: f64::from(g),
                expected: "cells in 16..=65536",
            });
        }
        let Some(range) = pattern_crack_range(self.width, self.height, g) else {
            return Err(CouplingError::OutOfRange {
                name: "grid_resolution",
                value: f64::from(g),
                expected: "at least 6 × the pane's aspect ratio (longer / shorter side)",
            });
        };
        Ok((k, g, range))
    }

    /// What `charge` does to this pane posed at `pose` (see the
    /// [module docs](crate::coupling)): the load ([`pane_load`]), the response
    /// ([`Pane::respond`]) and, if it breaks, the pattern's
    /// crack length and origin for `coupling`.
    ///
    /// # Errors
    ///
    /// [`CouplingError`] when a pane dimension or a coupling parameter is out of range, or
    /// the blast cannot be evaluated at the pane (a charge on it).
    pub fn respond_to_charge(
        &self,
        charge: &Charge,
        pose: &Pose,
        coupling: &CouplingParams,
    ) -> Result<ChargeResponse, CouplingError> {
        let (width, height) = (self.width, self.height);
        let (k, g, (shortest, longest)) = self.check_coupling(coupling)?;
        let cell = width.max(height) / f64::from(g);
        let load = pane_load(charge, pose, width, height, self.thickness)?;
        let response = self.respond(load.peak_pressure)?;
        let seed = match response {
            PaneResponse::Holds { .. } => None,
            PaneResponse::Breaks {
                critical_crack_length,
                ..
            } => {
                let crack_length = (k * critical_crack_length).clamp(shortest, longest);
                // Strictly inside the outline, as the growth requires.
                let inset = 0.5 * cell;
                let origin = load.nearest.clamp(
                    DVec2::splat(inset),
                    DVec2::new(width - inset, height - inset),
                );
                Some(PatternSeed {
                    griffith_crack_length: critical_crack_length,
                    crack_length,
                    origin,
                    grid_resolution: g,
                })
            }
        };
        Ok(ChargeResponse {
            load,
            response,
            seed,
        })
    }
}

/// What a charge does to a posed pane's whole stress field: [`Pane::respond_to_blast_stress`].
#[derive(Debug, Clone, PartialEq)]
pub struct StressResponse {
    /// The field ([`blast_stress_posed`](crate::stress::blast_stress_posed)).
    pub stress: crate::stress::BlastStress,
    /// The largest σ1 of the field's grid, Pa.
    pub peak_sigma1: f64,
    /// The centre of its cell (pane coordinates, metres from the lower-left corner).
    pub peak_at: DVec2,
    /// The pattern to grow: `Some` exactly when the peak σ1 reaches the breaking stress, with
    /// the Griffith length at the peak σ1 and the origin at its cell's centre.
    pub seed: Option<PatternSeed>,
}

impl Pane {
    /// What `charge` does to this pane posed at `pose`, judged by its whole bending-stress
    /// field under the blast ([`blast_stress_posed`](crate::stress::blast_stress_posed) on
    /// the grid of `stress`) instead of the peak pressure at one point: the pane breaks when
    /// the field's peak σ1, which includes the pane's dynamic response to the pulse, reaches
    /// the breaking stress; the pattern's crack length is then `crack_scale` times the
    /// Griffith length at that σ1, clamped as in
    /// [`respond_to_charge`](Self::respond_to_charge), and the cracks start at the centre of
    /// the peak's cell. Use [`CouplingParams::FIELD`], whose crack scale is calibrated for
    /// this σ1.
    ///
    /// # Errors
    ///
    /// As [`respond_to_charge`](Self::respond_to_charge), and
    /// [`CouplingError::Stress`] when the field cannot be computed or is not finite.
    pub fn respond_to_blast_stress(
        &self,
        charge: &Charge,
        pose: &Pose,
        coupling: &CouplingParams,
        stress: &crate::stress::BlastStressParams,
    ) -> Result<StressResponse, CouplingError> {
        use crate::stress::StressError;
        let (k, g, (shortest, longest)) = self.check_coupling(coupling)?;
        let field = crate::stress::blast_stress_posed(self, charge, pose, stress)
            .map_err(CouplingError::Stress)?;
        let grid = &field.grid;
        let finite = grid
            .sigma1
            .iter()
            .chain(&grid.sigma2)
            .all(|v| v.is_finite());
        let peak = grid.max_sigma1().filter(|_| finite);
        let Some((peak_sigma1, i, j)) = peak else {
            return Err(CouplingError::Stress(StressError::OutOfRange {
                name: "sigma1",
                value: f64::NAN,
                expected: "a finite stress field",
            }));
        };
        let peak_at = grid.centre(i, j);
        let seed = (peak_sigma1 >= self.material.breaking_stress).then(|| {
            let griffith = self.material.critical_crack_length(peak_sigma1);
            PatternSeed {
                griffith_crack_length: griffith,
                crack_length: (k * griffith).clamp(shortest, longest),
                origin: peak_at,
                grid_resolution: g,
            }
        });
        Ok(StressResponse {
            stress: field,
            peak_sigma1,
            peak_at,
            seed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::Material;
    use alloc::string::ToString;

    #[test]
    fn head_on_charge_loads_the_centre_at_normal_reflection() {
        use blast_core::curves::Burst;
        use glam::DQuat;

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

    /// The stress-field coupling is the field of `blast_stress` in the pane's own frame (the
    /// posed charge moved there), breaks exactly when its peak σ1 reaches the breaking stress,
    /// and seeds the Griffith length at that σ1 at the peak's cell.
    #[test]
    fn the_stress_response_is_the_posed_field_judged_by_its_peak() {
        use crate::stress::{BlastStressParams, blast_stress};
        use blast_core::curves::Burst;
        use glam::DQuat;

        let pane = Pane {
            width: 1.0,
            height: 0.8,
            thickness: 0.006,
            material: Material::GLASS,
        };
        // The pane centred at (0, 1, 0) facing +z; the charge 2 m from the charge-side face,
        // facing the pane point (0.7, 0.5) from its lower-left corner.
        let pose = Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
        let params = BlastStressParams {
            nx: 20,
            ny: 16,
            ..BlastStressParams::DEFAULT
        };
        let posed = Charge::new(DVec3::new(0.2, 1.1, 2.003), 1.0, Burst::FreeAir).unwrap();
        let r = pane
            .respond_to_blast_stress(&posed, &pose, &CouplingParams::FIELD, &params)
            .unwrap();
        let local = Charge::new(DVec3::new(0.7, 0.5, 2.0), 1.0, Burst::FreeAir).unwrap();
        let direct = blast_stress(&pane, &local, &params).unwrap();
        let (peak, i, j) = direct.grid.max_sigma1().unwrap();
        assert!(
            (r.peak_sigma1 - peak).abs() <= 1e-9 * peak,
            "{} {peak}",
            r.peak_sigma1
        );
        assert!(r.peak_at.distance(direct.grid.centre(i, j)) < 1e-12);
        let seed = r.seed.expect("1 kg at 2 m breaks a 6 mm window");
        let griffith = Material::GLASS.critical_crack_length(r.peak_sigma1);
        assert_eq!(seed.griffith_crack_length, griffith);
        let (lo, hi) = pattern_crack_range(1.0, 0.8, 2048).unwrap();
        assert_eq!(
            seed.crack_length,
            (DEFAULT_FIELD_CRACK_SCALE * griffith).clamp(lo, hi)
        );
        assert_eq!(seed.origin, r.peak_at);
        // The peak lies in the charge's quarter of the pane.
        assert!(r.peak_at.x > 0.5 && r.peak_at.y > 0.4, "{}", r.peak_at);
        // A stronger pane holds under the same blast: no seed, the same field.
        let strong = Pane {
            material: Material {
                breaking_stress: 1.000_001 * r.peak_sigma1,
                ..Material::GLASS
            },
            ..pane
        };
        let held = strong
            .respond_to_blast_stress(&posed, &pose, &CouplingParams::FIELD, &params)
            .unwrap();
        assert!(held.seed.is_none());
        assert_eq!(held.peak_sigma1, r.peak_sigma1);
        // A bad crack scale is named.
        let bad = CouplingParams {
            crack_scale: -1.0,
            ..CouplingParams::FIELD
        };
        let e = pane
            .respond_to_blast_stress(&posed, &pose, &bad, &params)
            .unwrap_err();
        assert!(e.to_string().contains("crack_scale"), "{e}");
    }

    #[test]
    fn a_charge_breaks_a_pane_with_a_clamped_crack_length_from_the_nearest_point() {
        use blast_core::curves::Burst;
        use glam::DQuat;

        let pane = Pane {
            width: 1.0,
            height: 0.8,
            thickness: 0.006,
            material: Material::GLASS,
        };
        let pose = Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
        let near = Charge::new(DVec3::new(0.2, 1.1, 2.0), 1.0, Burst::FreeAir).unwrap();
        let r = pane
            .respond_to_charge(&near, &pose, &CouplingParams::DEFAULT)
            .unwrap();
        let seed = r.seed.expect("1 kg at 2 m breaks a 6 mm window");
        let PaneResponse::Breaks {
            critical_crack_length,
            ..
        } = r.response
        else {
            panic!("{r:?}")
        };
        assert_eq!(seed.griffith_crack_length, critical_crack_length);
        assert_eq!(seed.origin, r.load.nearest);
        assert!((seed.origin - DVec2::new(0.7, 0.5)).length() < 1e-12);
        let cell = 1.0 / 2048.0;
        let scaled = DEFAULT_CRACK_SCALE * critical_crack_length;
        assert_eq!(seed.crack_length, scaled.clamp(3.0 * cell, 0.4));
        // Twice the scale, twice the length (while inside the clamp), the same origin.
        let twice = CouplingParams {
            crack_scale: 2.0 * DEFAULT_CRACK_SCALE,
            ..CouplingParams::DEFAULT
        };
        let s2 = pane
            .respond_to_charge(&near, &pose, &twice)
            .unwrap()
            .seed
            .unwrap();
        assert!(scaled < 0.2, "{scaled}");
        assert_eq!(s2.crack_length, 2.0 * seed.crack_length);
        // Far away, the pane holds; behind, the same as in front.
        let far = Charge::new(DVec3::new(0.0, 1.0, 200.0), 1.0, Burst::FreeAir).unwrap();
        let held = pane
            .respond_to_charge(&far, &pose, &CouplingParams::DEFAULT)
            .unwrap();
        assert!(held.seed.is_none() && matches!(held.response, PaneResponse::Holds { .. }));
        let behind = Charge::new(DVec3::new(0.2, 1.1, -2.0), 1.0, Burst::FreeAir).unwrap();
        let b = pane
            .respond_to_charge(&behind, &pose, &CouplingParams::DEFAULT)
            .unwrap();
        assert_eq!(b.load, r.load);
        // A corner charge's origin is kept half a cell inside the outline.
        let corner = Charge::new(DVec3::new(3.0, -2.0, 0.5), 5.0, Burst::FreeAir).unwrap();
        if let Some(s) = pane
            .respond_to_charge(&corner, &pose, &CouplingParams::DEFAULT)
            .unwrap()
            .seed
        {
            assert_eq!(s.origin, DVec2::new(1.0 - 0.5 * cell, 0.5 * cell));
        }
    }

    #[test]
    fn bad_coupling_input_is_a_typed_error_not_a_panic() {
        use blast_core::curves::Burst;

        let pose = Pose::IDENTITY;
        let charge = Charge::new(DVec3::new(0.0, 0.0, 1.0), 1.0, Burst::FreeAir).unwrap();
        let pane = Pane {
            width: 1.0,
            height: 1.0,
            thickness: 0.006,
            material: Material::GLASS,
        };
        let d = CouplingParams::DEFAULT;
        let bad = |p: Pane, c: CouplingParams| pane_err(p.respond_to_charge(&charge, &pose, &c));
        fn pane_err(r: Result<ChargeResponse, CouplingError>) -> CouplingError {
            r.expect_err("must be refused")
        }
        let nan = Pane {
            width: f64::NAN,
            ..pane
        };
        assert!(matches!(
            bad(nan, d),
            CouplingError::Pane(PaneError { name: "width", .. })
        ));
        let e = bad(
            pane,
            CouplingParams {
                crack_scale: -1.0,
                ..d
            },
        );
        assert_eq!(
            e.to_string(),
            "invalid crack_scale -1: expected a finite factor > 0"
        );
        // A strip far narrower than the grid's cells.
        let strip = Pane {
            height: 0.001,
            ..pane
        };
        assert!(matches!(
            bad(strip, d),
            CouplingError::OutOfRange {
                name: "grid_resolution",
                ..
            }
        ));
        // A charge on the pane's face: zero distance.
        let on = Charge::new(DVec3::new(0.0, 0.0, 0.003), 1.0, Burst::FreeAir).unwrap();
        assert!(matches!(
            pane.respond_to_charge(&on, &pose, &d),
            Err(CouplingError::Blast(_))
        ));
        assert!(pane_load(&charge, &pose, -1.0, 1.0, 0.006).is_err());
    }
}
