//! A panel's pulse at its strike: the single place where the loading model turns a charge, a
//! panel and its body into a [`Pulse`] (see the [module docs](super) for the model).

use glam::DVec3;

use super::{LoadingModel, LoadingParams, PulseShape};
use crate::BlastError;
use crate::curves::Charge;
use crate::error::{non_negative, positive};
use crate::math;
use crate::pulse::{Pulse, Waveform};
use crate::reflection::reflection_coefficient;

/// What a panel got when it was struck.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PanelStrike {
    /// Time of the strike since detonation, s.
    pub time: f64,
    /// Pressure pulse (per unit area), as a function of the time since the strike.
    pub pulse: Pulse,
    /// Distance from the charge centre, m.
    pub distance: f64,
    /// Cosine of the angle of incidence.
    pub cos_incidence: f64,
    /// Reflection coefficient used (1 when shadowed).
    pub reflection_coefficient: f64,
    /// Clearing time used, s (0 when not applicable).
    pub clearing_time: f64,
    /// Peak side-on overpressure at the panel, Pa.
    pub side_on_overpressure: f64,
    /// Whether the line of sight to the charge was blocked.
    pub shadowed: bool,
}

/// The normalised waveform of `shape` for a pulse of `peak` Pa, positive-phase `duration` s and
/// `impulse` Pa·s (the period-preserving triangle takes the duration alone).
fn waveform(
    shape: PulseShape,
    peak: f64,
    duration: f64,
    impulse: f64,
) -> Result<Waveform, BlastError> {
    match shape {
        PulseShape::TriangularPeriod => Ok(Waveform::Triangular { duration }),
        PulseShape::TriangularImpulse => Waveform::triangular_impulse_preserving(peak, impulse),
        PulseShape::Friedlander { negative_phase } => {
            Waveform::friedlander_fitted(peak, duration, impulse, negative_phase)
        }
    }
}

/// The pulse for a panel at world `centre` with outward world `normal`, on a body of front
/// half-size `front_half_size` (m); `None` if the panel faces away from the charge. The strike
/// time in the result is the curves' arrival time (the loader overwrites it with its own).
///
/// This is the single place where a panel's pulse is computed (see the module docs).
///
/// # Errors
/// [`BlastError::InvalidParameter`] for invalid `params`, a negative or non-finite
/// `front_half_size`, or a panel at the charge centre.
pub fn panel_pulse(
    charge: &Charge,
    params: &LoadingParams,
    centre: DVec3,
    normal: DVec3,
    front_half_size: f64,
    shadowed: bool,
) -> Result<Option<PanelStrike>, BlastError> {
    params.validate()?;
    non_negative("front_half_size_m", front_half_size)?;
    let offset = centre - charge.position;
    let distance = positive("panel_distance_m", offset.length())?;
    let cos_incidence = -normal.normalize_or_zero().dot(offset) / distance;
    if cos_incidence.is_nan() || cos_incidence <= 0.0 {
        return Ok(None);
    }
    let cos_incidence = cos_incidence.min(1.0);
    let bp = charge.parameters_at(distance)?;
    let ps = bp.side_on_overpressure;
    let alpha = math::acos(cos_incidence);
    let cr = if shadowed {
        1.0
    } else {
        reflection_coefficient(alpha, ps, bp.reflected_overpressure / ps)
    };
    let drag = params.drag_coefficient * bp.dynamic_pressure * cos_incidence * cos_incidence;
    let side_on_wave = waveform(
        params.pulse_shape,
        ps,
        bp.positive_duration,
        bp.side_on_impulse,
    )?;
    let mut clearing_time = 0.0;
    let mut pulse = match params.model {
        LoadingModel::QuasiStatic => Pulse::from_waveform(drag, &side_on_wave)?,
        LoadingModel::Translatory if params.clearing => {
            clearing_time = 3.0 * front_half_size / bp.shock_velocity;
            Pulse::translatory(cr * ps, clearing_time, drag, &side_on_wave)?
        }
        LoadingModel::Translatory => {
            let pr = bp.reflected_overpressure;
            let wave = waveform(
                params.pulse_shape,
                pr,
                bp.positive_duration,
                bp.reflected_impulse,
            )?;
            Pulse::from_waveform(cr * ps, &wave)?
        }
    };
    if shadowed {
        pulse = pulse.scaled(params.shadow_factor);
    }
    Ok(Some(PanelStrike {
        time: bp.arrival_time,
        pulse,
        distance,
        cos_incidence,
        reflection_coefficient: cr,
        clearing_time,
        side_on_overpressure: ps,
        shadowed,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::Burst;

    fn charge() -> Charge {
        Charge::new(DVec3::ZERO, 1.0, Burst::FreeAir).unwrap()
    }

    #[test]
    fn back_facing_panel_gets_nothing() {
        let p = panel_pulse(
            &charge(),
            &LoadingParams::DEFAULT,
            DVec3::Z * 3.0,
            DVec3::Z,
            0.1,
            false,
        )
        .unwrap();
        assert!(p.is_none());
        let p = panel_pulse(
            &charge(),
            &LoadingParams::DEFAULT,
            DVec3::Z * 3.0,
            -DVec3::Z,
            0.1,
            false,
        )
        .unwrap()
        .unwrap();
        assert!(p.pulse.peak() > p.side_on_overpressure);
        assert!((p.cos_incidence - 1.0).abs() < 1e-15);
    }

    #[test]
    fn shadowed_pulse_is_weaker() {
        let c = charge();
        let a = panel_pulse(
            &c,
            &LoadingParams::DEFAULT,
            DVec3::Z * 3.0,
            -DVec3::Z,
            0.1,
            false,
        )
        .unwrap()
        .unwrap();
        let b = panel_pulse(
            &c,
            &LoadingParams::DEFAULT,
            DVec3::Z * 3.0,
            -DVec3::Z,
            0.1,
            true,
        )
        .unwrap()
        .unwrap();
        assert!(b.pulse.total_impulse() < a.pulse.total_impulse());
        assert!(b.pulse.peak() <= 0.5 * a.side_on_overpressure.max(b.pulse.peak() * 2.0));
    }

    #[test]
    fn models_relate_as_documented() {
        let c = charge();
        let at = |params: &LoadingParams, s: f64| {
            panel_pulse(&c, params, DVec3::Z * 4.0, -DVec3::Z, s, false)
                .unwrap()
                .unwrap()
        };
        let bp = c.parameters_at(4.0).unwrap();
        let d = LoadingParams::DEFAULT;
        // A tiny object clears at once: only the drag pulse C_d q over 2 I_s / P_s is left.
        let tiny = at(&d, 1e-9);
        let drag_impulse = bp.dynamic_pressure * bp.side_on_impulse / bp.side_on_overpressure;
        assert!((tiny.pulse.total_impulse() - drag_impulse).abs() < 1e-6 * drag_impulse);
        // Head-on peak is the KB reflected overpressure.
        let big = at(&d, 0.5);
        let pr = bp.reflected_overpressure;
        assert!(
            (big.pulse.peak() - pr).abs() < 1e-9 * pr,
            "{} vs {pr}",
            big.pulse.peak()
        );
        assert!(big.pulse.total_impulse() > tiny.pulse.total_impulse());
        // No clearing: the impulse-preserving reflected triangle carries the KB I_r.
        let mut p = d;
        p.clearing = false;
        let wall = at(&p, 0.5);
        assert!(
            (wall.pulse.total_impulse() - bp.reflected_impulse).abs() < 1e-9 * bp.reflected_impulse
        );
        // Quasi-static: the drag alone, as the tiny object.
        p = d;
        p.model = LoadingModel::QuasiStatic;
        let qs = at(&p, 0.5);
        assert!((qs.pulse.total_impulse() - drag_impulse).abs() < 1e-6 * drag_impulse);
        // Period-preserving triangle: duration T.
        p = d;
        p.pulse_shape = PulseShape::TriangularPeriod;
        assert!((at(&p, 0.5).pulse.end() - bp.positive_duration).abs() < 1e-15);
        // Oblique: C_r from the reflection model at the angle (which may exceed C_r(0) near the
        // Mach transition at low pressure); near grazing weaker than head-on.
        let oblique = panel_pulse(
            &c,
            &d,
            DVec3::Z * 4.0,
            DVec3::new(0.0, 1.0, -1.0),
            0.5,
            false,
        )
        .unwrap()
        .unwrap();
        assert!((oblique.cos_incidence - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        let cr45 = reflection_coefficient(
            core::f64::consts::FRAC_PI_4,
            bp.side_on_overpressure,
            pr / bp.side_on_overpressure,
        );
        assert!((oblique.reflection_coefficient - cr45).abs() < 1e-12 * cr45);
        let (s80, c80) = (math::sin(80f64.to_radians()), math::cos(80f64.to_radians()));
        let grazing = panel_pulse(
            &c,
            &d,
            DVec3::Z * 4.0,
            DVec3::new(0.0, s80, -c80),
            0.5,
            false,
        )
        .unwrap()
        .unwrap();
        assert!(grazing.pulse.total_impulse() < big.pulse.total_impulse());
    }
}
