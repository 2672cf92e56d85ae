//! The coupling judged by the pane's whole stress field: [`Pane::respond_to_blast`], the one
//! call from charges and a pane to "it holds" or "it breaks, grow this".

use alloc::vec::Vec;

use blast_core::body::Pose;
use blast_core::curves::Charge;
use glam::DVec2;

use super::CouplingError;
use crate::math;
use crate::pane::Pane;
use crate::params::{FractureParams, SteerParams};
use crate::stress::{
    BlastStress, BlastStressParams, MAX_GRID_SIDE, PulseShape, SeriesTerms, StressError,
    StressGrid, blast_stress, blast_stress_posed,
};

/// Default multiplier from the Griffith flaw length at the field's peak σ1 to the pattern's
/// crack length ([`FieldCoupling::crack_scale`]). The field's σ1 includes the pane's dynamic
/// response, a tenth of the static stress under a short pulse (3 kg of TNT at 3 m on a
/// 1.1 m × 0.9 m, 6 mm pane: 0.52 GPa against 5.0 GPa), so its Griffith lengths are about 100
/// times longer than those of [`Pane::respond_to_charge`]; this scale keeps that pane's crack
/// length at the peak where the peak-pressure coupling's
/// [`DEFAULT_CRACK_SCALE`](super::DEFAULT_CRACK_SCALE) puts it (2.8 mm).
pub const DEFAULT_FIELD_CRACK_SCALE: f64 = 5.3e3;

/// The fewest stress cells along the pane's shorter side ([`FieldCoupling::stress_cells`]).
pub const STRESS_CELLS_SHORT_MIN: usize = 8;

/// Where the charges of [`Pane::respond_to_blast`] are given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChargeFrame<'a> {
    /// In the world, the pane posed at this pose: it lies in its frame's xy plane, centred on
    /// the origin, its faces at `z = ±t/2`; a charge's standoff is measured from the
    /// charge-side face.
    World(&'a Pose),
    /// In the pane's own frame: `x, y` in metres from its lower-left corner (as
    /// [`Outline::rectangle`](crate::Outline::rectangle)) give the foot of the charge's normal
    /// on the pane, and `|z|` is the standoff from the loaded face (as
    /// [`blast_stress`](crate::stress::blast_stress)).
    Pane,
}

/// How [`Pane::respond_to_blast`] samples the stress field and turns it into a steered
/// pattern. Plain data: `FieldCoupling { steering: 0.5, ..FieldCoupling::DEFAULT }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldCoupling {
    /// Multiplier from the Griffith length at the peak σ1 to the pattern's crack length,
    /// finite and > 0. Default [`DEFAULT_FIELD_CRACK_SCALE`] (5.3 × 10³).
    pub crack_scale: f64,
    /// Cells along the pane's longer side of the grid the pattern grows on
    /// ([`FractureParams::grid_resolution`], `16..=65536`, at least 6 × the aspect ratio: the
    /// crack length is clamped to [3 cells, half the shorter side]). Default 2048.
    pub grid_resolution: u32,
    /// Cells along the longer side of the stress grid whose peak σ1 decides whether the pane
    /// holds and where the cracks start, `8..=4096`; the shorter side has as many per metre
    /// (at least [`STRESS_CELLS_SHORT_MIN`]). Default 32.
    pub stress_cells: usize,
    /// Cells along the longer side of the field the crack tips steer in (nearest cell),
    /// `1..=4096`; as many per metre along the shorter side. Default 128 (under 8 mm a cell
    /// on a 1 m pane).
    pub steer_cells: usize,
    /// How far each extension turns across the local σ1, `[0, 1]`
    /// ([`SteerParams::steering`]). Default 1.
    pub steering: f64,
    /// The local crack length (fragments smaller where σ1 is higher), referred to the peak
    /// σ1 ([`SteerParams::reference_stress`]). Default `true`.
    pub local_spacing: bool,
    /// Crack arrest below the material's toughness K_IC / Y
    /// ([`SteerParams::arrest_toughness`]). Default `true`.
    pub arrest: bool,
    /// The Navier series' terms. Default [`SeriesTerms::DEFAULT`].
    pub terms: SeriesTerms,
    /// The cells' pulse shape. Default [`PulseShape::Friedlander`].
    pub pulse: PulseShape,
}

impl FieldCoupling {
    /// The documented defaults.
    pub const DEFAULT: Self = Self {
        crack_scale: DEFAULT_FIELD_CRACK_SCALE,
        grid_resolution: 2048,
        stress_cells: 32,
        steer_cells: 128,
        steering: 1.0,
        local_spacing: true,
        arrest: true,
        terms: SeriesTerms::DEFAULT,
        pulse: PulseShape::Friedlander,
    };

    /// Stress cells along a `width × height` pane: [`stress_cells`](Self::stress_cells)
    /// along the longer side, the same number per metre along the shorter (at least
    /// [`STRESS_CELLS_SHORT_MIN`]).
    pub fn stress_grid(&self, width: f64, height: f64) -> (usize, usize) {
        let long = self.stress_cells;
        let short = |s: f64, l: f64| {
            (math::round(long as f64 * s / l) as usize).clamp(STRESS_CELLS_SHORT_MIN, long)
        };
        if width >= height {
            (long, short(height, width))
        } else {
            (short(width, height), long)
        }
    }

    /// Steering cells along a `width × height` pane: [`steer_cells`](Self::steer_cells) along
    /// the longer side, as many per metre along the shorter (at least one).
    pub fn steer_grid(&self, width: f64, height: f64) -> (usize, usize) {
        let long = width.max(height);
        let cells = |side: f64| (math::ceil(self.steer_cells as f64 * side / long) as usize).max(1);
        (cells(width), cells(height))
    }

    /// [`CouplingError::OutOfRange`] for the first field out of its range (the crack scale
    /// and the grid are checked with the pane).
    fn check(&self) -> Result<(), CouplingError> {
        let out = |name, value: f64, expected| CouplingError::OutOfRange {
            name,
            value,
            expected,
        };
        if !(STRESS_CELLS_SHORT_MIN..=MAX_GRID_SIDE).contains(&self.stress_cells) {
            return Err(out(
                "stress_cells",
                self.stress_cells as f64,
                "cells in 8..=4096",
            ));
        }
        if !(1..=MAX_GRID_SIDE).contains(&self.steer_cells) {
            return Err(out(
                "steer_cells",
                self.steer_cells as f64,
                "cells in 1..=4096",
            ));
        }
        if !(0.0..=1.0).contains(&self.steering) {
            return Err(out("steering", self.steering, "[0, 1]"));
        }
        Ok(())
    }
}

impl Default for FieldCoupling {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What charges do to a pane: [`Pane::respond_to_blast`].
#[derive(Debug, Clone, PartialEq)]
pub struct BlastResponse {
    /// The largest peak reflected pressure on the pane's stress cells, over all charges, Pa.
    pub peak_pressure: f64,
    /// The strongest charge's largest σ1 on the stress grid, Pa (the first of equal ones).
    pub peak_sigma1: f64,
    /// The centre of its cell (pane coordinates, metres from the lower-left corner).
    pub peak_at: DVec2,
    /// The strongest charge's stress field and pulse response.
    pub stress: BlastStress,
    /// How it breaks; `None` when every charge's peak σ1 stays below the breaking stress.
    pub breakage: Option<Breakage>,
}

impl BlastResponse {
    /// Whether the pane holds.
    pub fn holds(&self) -> bool {
        self.breakage.is_none()
    }
}

/// How a pane breaks: the pattern's size and starts, and the field its cracks steer in.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakage {
    /// The shortest Griffith length at the peak σ1 of the charges that break the pane, m.
    pub griffith_crack_length: f64,
    /// The pattern's crack length: the shortest of those charges' `crack_scale × a_c`, each
    /// clamped to [3 grid cells, half the pane's shorter side], m.
    pub crack_length: f64,
    /// Where the cracks start: the peak cell of each charge that breaks the pane, the
    /// strongest first; one within a crack length of an earlier one is left out.
    pub origins: Vec<DVec2>,
    /// The grid the pattern grows on ([`FieldCoupling::grid_resolution`]).
    pub grid_resolution: u32,
    /// The strongest charge's field, sampled for steering.
    pub steer_field: StressGrid,
    /// How the cracks steer in it.
    pub steer: SteerParams,
}

impl Breakage {
    /// `shape` (angles, wiggles, fork choice, random seed, caps) with this pattern's crack
    /// length, origins and grid resolution: grow it with
    /// [`Fracturer::shatter_steered`](crate::Fracturer::shatter_steered) in
    /// [`steer_field`](Self::steer_field) with [`steer`](Self::steer).
    pub fn params(&self, shape: &FractureParams) -> FractureParams {
        FractureParams {
            crack_length: self.crack_length,
            origins: self.origins.clone(),
            grid_resolution: self.grid_resolution,
            ..shape.clone()
        }
    }
}

impl Pane {
    /// What `charges` (each with its detonation time, s, as
    /// [`World::with_charges`](blast_core::sim::World::with_charges) takes them) do to this
    /// pane, judged by its bending-stress field: the one call of the coupled mode, and the
    /// coupling to use (the peak-pressure [`respond_to_charge`](Self::respond_to_charge)
    /// takes the static plate stress at one point, ten times the dynamic one under a short
    /// pulse).
    ///
    /// Each charge is judged on its own ([`blast_stress`] on the stress grid: the Navier
    /// field of the reflected pressure on every cell, times the dynamic load factor of the
    /// pane's first mode under that charge's pulse), so a detonation time does not change the
    /// pattern (the superposition of the pulses that moves the shards is the loader's). The
    /// pane breaks when a charge's peak σ1 reaches the material's breaking stress; the
    /// crack length is then the shortest `crack_scale` × Griffith length at the peak σ1 of
    /// the charges that break it, clamped to [3 grid cells, half the shorter side]; every
    /// such charge starts cracks at its peak cell (the strongest first; an origin within a
    /// crack length of an earlier one is left out); the cracks steer in the strongest
    /// charge's field.
    ///
    /// # Errors
    ///
    /// [`CouplingError`] naming the value: an empty charge list or a detonation time that is
    /// not finite and ≥ 0, a pane dimension, a field of `coupling` out of range, or a field
    /// that cannot be computed or is not finite ([`CouplingError::Stress`]).
    pub fn respond_to_blast(
        &self,
        charges: &[(Charge, f64)],
        frame: ChargeFrame<'_>,
        coupling: &FieldCoupling,
    ) -> Result<BlastResponse, CouplingError> {
        let (shortest, longest) =
            self.check_pattern(coupling.crack_scale, coupling.grid_resolution)?;
        coupling.check()?;
        if charges.is_empty() {
            return Err(CouplingError::OutOfRange {
                name: "charges",
                value: 0.0,
                expected: "at least one charge",
            });
        }
        if let Some(&(_, t)) = charges.iter().find(|(_, t)| !(t.is_finite() && *t >= 0.0)) {
            return Err(CouplingError::OutOfRange {
                name: "detonation_time_s",
                value: t,
                expected: "a finite time >= 0 s",
            });
        }
        let (nx, ny) = coupling.stress_grid(self.width, self.height);
        let params = BlastStressParams {
            nx,
            ny,
            terms: coupling.terms,
            shape: coupling.pulse,
        };
        // Per charge: its peak σ1 and where, and the seed of a charge that breaks the pane.
        let mut peak_pressure = 0.0_f64;
        let mut strongest: Option<(f64, DVec2, BlastStress)> = None;
        let mut seeds: Vec<(f64, f64, f64, DVec2)> = Vec::new();
        for (charge, _) in charges {
            let field = match frame {
                ChargeFrame::World(pose) => blast_stress_posed(self, charge, pose, &params),
                ChargeFrame::Pane => blast_stress(self, charge, &params),
            }
            .map_err(CouplingError::Stress)?;
            let (sigma, at) = peak_of(&field)?;
            let cells = field.peak_pressure.values().iter().copied();
            peak_pressure = peak_pressure.max(cells.fold(0.0, f64::max));
            if sigma >= self.material.breaking_stress {
                let griffith = self.material.critical_crack_length(sigma);
                let crack = (coupling.crack_scale * griffith).clamp(shortest, longest);
                seeds.push((sigma, griffith, crack, at));
            }
            if strongest.as_ref().is_none_or(|s| sigma > s.0) {
                strongest = Some((sigma, at, field));
            }
        }
        // Some: the list is not empty.
        let Some((peak_sigma1, peak_at, stress)) = strongest else {
            unreachable!("at least one charge")
        };
        let breakage = if seeds.is_empty() {
            None
        } else {
            Some(self.breakage(&mut seeds, peak_sigma1, &stress, coupling)?)
        };
        Ok(BlastResponse {
            peak_pressure,
            peak_sigma1,
            peak_at,
            stress,
            breakage,
        })
    }

    /// The breakage of the charges' `seeds` (σ1, Griffith length, crack length, peak cell),
    /// steered in the strongest charge's field `stress` whose peak σ1 is `peak`.
    fn breakage(
        &self,
        seeds: &mut [(f64, f64, f64, DVec2)],
        peak: f64,
        stress: &BlastStress,
        coupling: &FieldCoupling,
    ) -> Result<Breakage, CouplingError> {
        // The strongest first (a stable sort: equal ones in the charges' order).
        seeds.sort_by(|a, b| b.0.total_cmp(&a.0));
        let crack_length = seeds.iter().map(|s| s.2).fold(f64::INFINITY, f64::min);
        let griffith_crack_length = seeds.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
        let mut origins: Vec<DVec2> = Vec::new();
        for &(_, _, _, at) in seeds.iter() {
            if origins.iter().all(|o| o.distance(at) >= crack_length) {
                origins.push(at);
            }
        }
        let (sx, sy) = coupling.steer_grid(self.width, self.height);
        let steer_field = stress.field.grid(sx, sy).map_err(CouplingError::Stress)?;
        let m = &self.material;
        let steer = SteerParams {
            steering: coupling.steering,
            reference_stress: coupling.local_spacing.then_some(peak),
            arrest_toughness: if coupling.arrest {
                m.fracture_toughness / m.geometry_factor
            } else {
                0.0
            },
        };
        Ok(Breakage {
            griffith_crack_length,
            crack_length,
            origins,
            grid_resolution: coupling.grid_resolution,
            steer_field,
            steer,
        })
    }
}

/// The largest σ1 of `field`'s grid and its cell's centre, when the whole grid is finite.
fn peak_of(field: &BlastStress) -> Result<(f64, DVec2), CouplingError> {
    let grid = &field.grid;
    let finite = [&grid.sigma1, &grid.sigma2, &grid.angle_deg]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()));
    match grid.max_sigma1().filter(|_| finite) {
        Some((sigma, i, j)) => Ok((sigma, grid.centre(i, j))),
        None => Err(CouplingError::Stress(StressError::OutOfRange {
            name: "sigma1",
            value: f64::NAN,
            expected: "a finite stress field",
        })),
    }
}

#[cfg(test)]
mod tests {
    use alloc::string::ToString;
    use alloc::vec;

    use blast_core::curves::Burst;
    use glam::{DQuat, DVec3};

    use super::*;
    use crate::coupling::pattern_crack_range;
    use crate::pane::Material;

    /// A charge of the same mass and burst at `position`.
    fn moved(charge: &Charge, position: DVec3) -> Charge {
        Charge {
            position,
            ..*charge
        }
    }

    fn window() -> Pane {
        Pane {
            width: 1.0,
            height: 0.8,
            thickness: 0.006,
            material: Material::GLASS,
        }
    }

    /// The posed response is the field of `blast_stress` in the pane's own frame (the posed
    /// charge moved there), breaks exactly when its peak σ1 reaches the breaking stress, and
    /// seeds the Griffith length at that σ1 at the peak's cell.
    #[test]
    fn the_response_is_the_posed_field_judged_by_its_peak() {
        let pane = window();
        // The pane centred at (0, 1, 0) facing +z; the charge 2 m from the charge-side face,
        // facing the pane point (0.7, 0.5) from its lower-left corner.
        let pose = Pose::new(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
        let coupling = FieldCoupling {
            stress_cells: 20,
            ..FieldCoupling::DEFAULT
        };
        let posed = Charge::new(DVec3::new(0.2, 1.1, 2.003), 1.0, Burst::FreeAir).unwrap();
        let r = pane
            .respond_to_blast(&[(posed, 0.0)], ChargeFrame::World(&pose), &coupling)
            .unwrap();
        // 20 cells along the 1 m side, 16 along the 0.8 m one.
        assert_eq!((r.stress.grid.nx, r.stress.grid.ny), (20, 16));
        let local = moved(&posed, DVec3::new(0.7, 0.5, 2.0));
        let params = BlastStressParams {
            nx: 20,
            ny: 16,
            ..BlastStressParams::DEFAULT
        };
        let direct = blast_stress(&pane, &local, &params).unwrap();
        let (peak, i, j) = direct.grid.max_sigma1().unwrap();
        assert!(
            (r.peak_sigma1 - peak).abs() <= 1e-9 * peak,
            "{}",
            r.peak_sigma1
        );
        assert!(r.peak_at.distance(direct.grid.centre(i, j)) < 1e-12);
        let b = r
            .breakage
            .as_ref()
            .expect("1 kg at 2 m breaks a 6 mm window");
        let griffith = Material::GLASS.critical_crack_length(r.peak_sigma1);
        assert_eq!(b.griffith_crack_length, griffith);
        let (lo, hi) = pattern_crack_range(1.0, 0.8, 2048).unwrap();
        assert_eq!(
            b.crack_length,
            (DEFAULT_FIELD_CRACK_SCALE * griffith).clamp(lo, hi)
        );
        assert_eq!(b.origins, vec![r.peak_at]);
        // The steering field: 128 cells along the longer side, K_IC / Y, the peak as the
        // local crack length's reference.
        assert_eq!((b.steer_field.nx, b.steer_field.ny), (128, 103));
        assert_eq!(b.steer.reference_stress, Some(r.peak_sigma1));
        assert_eq!(b.steer.arrest_toughness, 0.75e6 / 1.12);
        // The peak lies in the charge's quarter of the pane.
        assert!(r.peak_at.x > 0.5 && r.peak_at.y > 0.4, "{}", r.peak_at);
        // The same charge given in the pane's frame: the same field to rounding.
        let framed = pane
            .respond_to_blast(&[(local, 0.0)], ChargeFrame::Pane, &coupling)
            .unwrap();
        assert!((framed.peak_sigma1 - r.peak_sigma1).abs() <= 1e-9 * peak);
        // A stronger pane holds under the same blast: no breakage, the same field.
        let strong = Pane {
            material: Material {
                breaking_stress: 1.000_001 * r.peak_sigma1,
                ..Material::GLASS
            },
            ..pane
        };
        let held = strong
            .respond_to_blast(&[(posed, 0.0)], ChargeFrame::World(&pose), &coupling)
            .unwrap();
        assert!(held.holds());
        assert_eq!(held.peak_sigma1, r.peak_sigma1);
    }

    /// Two charges: the peak pressure is the larger, the crack length the shorter of the
    /// two that break it, one origin per charge (the stronger first) unless they are within
    /// a crack length, and the steering follows the stronger.
    #[test]
    fn several_charges_are_each_judged_on_their_own() {
        let pane = window();
        let near = Charge::new(DVec3::new(0.25, 0.2, 1.0), 1.0, Burst::FreeAir).unwrap();
        let far = Charge::new(DVec3::new(0.75, 0.6, 2.0), 1.0, Burst::FreeAir).unwrap();
        let one = |c: Charge| {
            pane.respond_to_blast(&[(c, 0.0)], ChargeFrame::Pane, &FieldCoupling::DEFAULT)
                .unwrap()
        };
        let (rn, rf) = (one(near), one(far));
        let both = pane
            .respond_to_blast(
                &[(far, 0.0), (near, 0.004)],
                ChargeFrame::Pane,
                &FieldCoupling::DEFAULT,
            )
            .unwrap();
        assert!(rn.peak_sigma1 > rf.peak_sigma1);
        assert_eq!(both.peak_sigma1, rn.peak_sigma1);
        assert_eq!(both.peak_pressure, rn.peak_pressure.max(rf.peak_pressure));
        let (bn, bf) = (rn.breakage.unwrap(), rf.breakage.unwrap());
        let b = both.breakage.unwrap();
        assert_eq!(b.crack_length, bn.crack_length.min(bf.crack_length));
        assert_eq!(b.origins, vec![bn.origins[0], bf.origins[0]]);
        assert_eq!(b.steer, bn.steer);
        assert_eq!(b.steer_field, bn.steer_field);
    }

    #[test]
    fn bad_input_is_named() {
        let pane = window();
        let c = Charge::new(DVec3::new(0.5, 0.4, 1.0), 1.0, Burst::FreeAir).unwrap();
        let err = |charges: &[(Charge, f64)], coupling: FieldCoupling| {
            pane.respond_to_blast(charges, ChargeFrame::Pane, &coupling)
                .unwrap_err()
                .to_string()
        };
        let d = FieldCoupling::DEFAULT;
        assert!(err(&[], d).contains("charges"));
        assert!(err(&[(c, f64::NAN)], d).contains("detonation_time_s"));
        assert!(err(&[(c, -1.0)], d).contains("detonation_time_s"));
        let bad_scale = FieldCoupling {
            crack_scale: -1.0,
            ..d
        };
        assert!(err(&[(c, 0.0)], bad_scale).contains("crack_scale"));
        let coarse = FieldCoupling {
            grid_resolution: 4,
            ..d
        };
        assert!(err(&[(c, 0.0)], coarse).contains("grid_resolution"));
        let few = FieldCoupling {
            stress_cells: 7,
            ..d
        };
        assert!(err(&[(c, 0.0)], few).contains("stress_cells 7"));
        let steer = FieldCoupling { steering: 1.5, ..d };
        assert!(err(&[(c, 0.0)], steer).contains("steering 1.5"));
        // A charge on the pane's face has no standoff.
        let on = moved(&c, DVec3::new(0.5, 0.4, 0.0));
        assert!(err(&[(on, 0.0)], d).contains("standoff"));
    }
}
