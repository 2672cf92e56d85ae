//! The settings a blast-loaded pane's pattern shares wherever it is grown (`bake fracture
//! --load blast`, the coupled mode of scenes, the viewer's blast load): the grids of its
//! stress field, the Griffith crack length at the peak, and how the cracks steer.

use fracture::SteerParams;
use fracture::coupling::{CouplingParams, Material, pattern_crack_range};

/// Cells along the pane's longer side of the stress grid whose peak σ1 decides whether the
/// pane holds, and where the cracks start.
pub const STRESS_CELLS_LONG: usize = 32;
/// The fewest stress cells along the shorter side.
pub const STRESS_CELLS_SHORT_MIN: usize = 8;
/// Cells along the longer side of the field the crack tips steer in (nearest cell): under
/// 8 mm a cell on a 1 m pane.
pub const STEER_CELLS: usize = 128;

/// Stress cells along the width and the height: [`STRESS_CELLS_LONG`] along the longer side,
/// the same number per metre along the shorter (at least [`STRESS_CELLS_SHORT_MIN`]).
pub fn stress_cells(width: f64, height: f64) -> (usize, usize) {
    let long = STRESS_CELLS_LONG as f64;
    let short = |s: f64, l: f64| {
        ((long * s / l).round() as usize).clamp(STRESS_CELLS_SHORT_MIN, STRESS_CELLS_LONG)
    };
    if width >= height {
        (STRESS_CELLS_LONG, short(height, width))
    } else {
        (short(width, height), STRESS_CELLS_LONG)
    }
}

/// Cells along the width and the height of the field the tips steer in: [`STEER_CELLS`]
/// along the longer side, as many per metre along the shorter (at least one).
pub fn steer_cells(width: f64, height: f64) -> (usize, usize) {
    let long = width.max(height);
    let cells = |side: f64| ((STEER_CELLS as f64 * side / long).ceil() as usize).max(1);
    (cells(width), cells(height))
}

/// The pattern's crack length for a peak σ1 of `peak` Pa on a `width × height` pane grown on
/// `grid` cells: the Griffith length of `material` at that stress times
/// [`CouplingParams::FIELD`]'s crack scale, clamped to [`pattern_crack_range`]; `None` when
/// the grid is too coarse for the pane.
pub fn griffith_crack_length(
    material: &Material,
    peak: f64,
    width: f64,
    height: f64,
    grid: u32,
) -> Option<f64> {
    let (shortest, longest) = pattern_crack_range(width, height, grid)?;
    let scale = CouplingParams::FIELD.crack_scale;
    Some((scale * material.critical_crack_length(peak)).clamp(shortest, longest))
}

/// How the cracks of a pane of `material` whose peak σ1 is `peak` Pa steer: by `steering`,
/// with the local crack length referred to the peak when `local_spacing`, and arrest below
/// the material's toughness (K_IC / Y) when `arrest`.
pub fn steer_params(
    material: &Material,
    peak: f64,
    steering: f64,
    local_spacing: bool,
    arrest: bool,
) -> SteerParams {
    SteerParams {
        steering,
        reference_stress: local_spacing.then_some(peak),
        arrest_toughness: if arrest {
            material.fracture_toughness / material.geometry_factor
        } else {
            0.0
        },
    }
}
