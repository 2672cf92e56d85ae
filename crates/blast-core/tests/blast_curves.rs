//! Scenario tests of the Kingery–Bulmash curves against independent numbers: Rankine–Hugoniot
//! consistency (the fits agree to 1–6 %), the arrival-time derivative,
//! closed-form ideal-gas values, the Kinney–Graham formula, and the invariants of the extension.
//!
//! Each test prints the worst deviation it found, so `cargo test -- --nocapture` shows the
//! measured agreement next to the bound.

use blast_core::curves::{self, Burst, Charge, Extrapolation, ScaledParameters};
use blast_core::rankine_hugoniot as rh;
use glam::DVec3;

const BURSTS: [Burst; 2] = [Burst::FreeAir, Burst::Surface];
const PSI: f64 = 6_894.757_293_168;

fn at(z: f64, b: Burst) -> ScaledParameters {
    curves::scaled(z, b).expect("valid z")
}

/// `n` log-spaced Z values over [lo, hi].
fn log_space(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    let (a, b) = (lo.log10(), hi.log10());
    (0..n).map(move |i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
}

/// The worst |rel. deviation| of `f(z)` over log-spaced Z in [lo, hi].
fn worst(lo: f64, hi: f64, b: Burst, f: impl Fn(&ScaledParameters) -> f64) -> (f64, f64) {
    log_space(lo, hi, 400)
        .map(|z| (f(&at(z, b)).abs(), z))
        .fold((0.0, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc })
}

#[test]
fn shock_velocity_agrees_with_rankine_hugoniot_from_side_on_overpressure() {
    // Published agreement of the fits with Rankine–Hugoniot: 0.5 % for Z >= 1, 0.1 % for Z >= 2. That is the free-air fit (measured
    // 0.43 % and 0.101 %, the latter at Z = 40, so the bound is 0.11 %); the surface fit is
    // looser (measured 0.54 % and 0.23 %), bounded at 0.6 % and 0.25 %.
    for (b, bound1, bound2) in [
        (Burst::FreeAir, 0.005, 0.0011),
        (Burst::Surface, 0.006, 0.0025),
    ] {
        let dev = |p: &ScaledParameters| {
            p.shock_velocity / rh::shock_velocity(p.side_on_overpressure) - 1.0
        };
        let (w1, z1) = worst(1.0, 40.0, b, dev);
        let (w2, z2) = worst(2.0, 40.0, b, dev);
        println!(
            "{b:?}: U vs R-H(P_s): worst {:.3} % (Z={z1:.2}) for Z>=1, {:.3} % (Z={z2:.2}) for Z>=2",
            w1 * 100.0,
            w2 * 100.0
        );
        assert!(w1 < bound1, "{b:?}: {w1} at Z={z1}");
        assert!(w2 < bound2, "{b:?}: {w2} at Z={z2}");
        // ... and 4-5 % low below Z = 0.2 (free air): U is below the R-H value there.
        if b == Burst::FreeAir {
            let p = at(0.1, b);
            let d = p.shock_velocity / rh::shock_velocity(p.side_on_overpressure) - 1.0;
            println!("{b:?}: at Z=0.1 U is {:.2} % off R-H", d * 100.0);
            assert!(d < -0.02 && d > -0.07, "{d}");
        }
    }
}

#[test]
fn reflected_overpressure_agrees_with_ideal_gas_reflection() {
    // Published agreement: within 2 % for Z >= 0.8. That holds for the free-air fit; the surface
    // fit is 3.8 % above the ideal-gas value at Z = 0.8 and within 2 % from Z = 1 on.
    for (b, from) in [(Burst::FreeAir, 0.8), (Burst::Surface, 1.0)] {
        let (w, z) = worst(from, 40.0, b, |p| {
            p.reflected_overpressure / rh::reflected_overpressure(p.side_on_overpressure) - 1.0
        });
        println!(
            "{b:?}: P_r vs ideal-gas R-H P_r: worst {:.3} % at Z={z:.2} (Z >= {from})",
            w * 100.0
        );
        assert!(w < 0.02, "{b:?}: {w} at Z={z}");
    }
    // Near the charge KB C_r exceeds the ideal-gas limit of 8 (real air), reaching 12-13.
    let p = at(0.0531, Burst::FreeAir);
    let cr = p.reflected_overpressure / p.side_on_overpressure;
    println!("free air C_r at Z=0.0531: {cr:.2}");
    assert!(cr > 8.0 && cr < 14.0, "{cr}");
}

#[test]
fn arrival_time_derivative_matches_shock_velocity() {
    // Published agreement: U from d(t_a)/dZ agrees to 1-6 %. Central differences in log Z.
    for b in BURSTS {
        // The derivative of the t_a fit is poorer within a few per cent of its ends (11.6 % at
        // Z = 0.054, 5-8 % above Z = 38), so the bulk of the range is checked:
        // Z from 1.1 times the start of the fit to 38 (measured worst: 6.1 % free air at Z = 0.058,
        // 4.7 % surface), against the README's 1-6 %.
        let mut w: f64 = 0.0;
        for z in log_space(curves::fit_range(b).0 * 1.1, 38.0, 300) {
            let h = 1e-4 * z;
            let dt = (at(z + h, b).arrival_time - at(z - h, b).arrival_time) / (2.0 * h);
            w = w.max((1.0 / dt / at(z, b).shock_velocity - 1.0).abs());
        }
        println!("{b:?}: 1/(dt_a/dZ) vs U: worst {:.2} %", w * 100.0);
        assert!(w < 0.065, "{b:?}: {w}");
    }
}

#[test]
fn ideal_gas_checks_at_one_atmosphere() {
    // Rankine–Hugoniot relations (ideal gas, gamma = 1.4): P_s = 1 atm (14.696 psi) -> q = 4.59 psi, P_r = 40.4 psi.
    let ps = rh::AMBIENT_PRESSURE;
    let q = rh::dynamic_pressure(ps) / PSI;
    let pr = rh::reflected_overpressure(ps) / PSI;
    println!("1 atm: q = {q:.3} psi, P_r = {pr:.3} psi");
    assert!((q - 4.59).abs() < 0.005);
    assert!((pr - 40.4).abs() < 0.05);
    // The curves' q, u, rho are the R-H values of their own P_s (tabulated from the exact P_s,
    // so within a few ulp of the formulas applied to the rounded one), across the range.
    for b in [Burst::FreeAir, Burst::Surface] {
        for z in [0.07, 0.3, 1.0, 3.0, 10.0, 39.0] {
            let p = at(z, b);
            let ps = p.side_on_overpressure;
            for (got, want) in [
                (p.dynamic_pressure, rh::dynamic_pressure(ps)),
                (p.particle_velocity, rh::particle_velocity(ps)),
                (p.density, rh::density(ps)),
            ] {
                assert!(
                    (got / want - 1.0).abs() < 1e-14,
                    "{b:?} Z = {z}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn side_on_overpressure_within_kinney_graham_band() {
    // Kinney & Graham, Explosive Shocks in Air (1985), is within +-10 % of KB free air for Z = 0.06-20.
    // Measured: 11.2 % at Z = 9.1 (KB above K&G), so the bound is 12 %; a wrong coefficient
    // would move P_s by far more.
    let kg = |z: f64| {
        let s = |a: f64| 1.0 + (z / a) * (z / a);
        808.0 * s(4.5) / (s(0.048) * s(0.32) * s(1.35)).sqrt() * rh::AMBIENT_PRESSURE
    };
    let (w, z) = worst(0.06, 20.0, Burst::FreeAir, |p| {
        p.side_on_overpressure / kg(p.z) - 1.0
    });
    println!(
        "free air P_s vs Kinney-Graham: worst {:.2} % at Z={z:.3}",
        w * 100.0
    );
    assert!(w < 0.12, "{w} at {z}");
    // Spot value: Z = 1 m/kg^(1/3) is about 0.9-1 MPa in every KB-based tool.
    let p1 = at(1.0, Burst::FreeAir).side_on_overpressure;
    println!("free air P_s(Z=1) = {:.1} kPa", p1 / 1e3);
    assert!(p1 > 800e3 && p1 < 1100e3);
    // A surface burst is stronger than a free-air one at the same Z (ground reflection).
    for z in log_space(0.07, 40.0, 50) {
        assert!(
            at(z, Burst::Surface).side_on_overpressure > at(z, Burst::FreeAir).side_on_overpressure
        );
    }
}

#[test]
fn side_on_overpressure_decreases_monotonically() {
    for b in BURSTS {
        let mut last = f64::INFINITY;
        for z in log_space(1e-3, 1e4, 5000) {
            let ps = at(z, b).side_on_overpressure;
            assert!(ps <= last, "{b:?}: P_s rises at Z={z}");
            last = ps;
        }
    }
}

#[test]
fn no_nan_anywhere() {
    for b in BURSTS {
        for z in log_space(1e-6, 1e6, 3000).chain([f64::MIN_POSITIVE, 1e-300, 1e300, f64::MAX]) {
            let p = at(z, b);
            let v = [
                p.side_on_overpressure,
                p.reflected_overpressure,
                p.side_on_impulse,
                p.reflected_impulse,
                p.arrival_time,
                p.positive_duration,
                p.shock_velocity,
                p.dynamic_pressure,
                p.particle_velocity,
                p.density,
            ];
            assert!(
                v.iter().all(|x| x.is_finite() && *x >= 0.0),
                "{b:?} Z={z}: {p:?}"
            );
            assert!(p.shock_velocity >= rh::SOUND_SPEED * 0.99, "{b:?} Z={z}");
        }
    }
}

#[test]
fn extension_is_continuous_at_the_range_ends() {
    for b in BURSTS {
        let (lo, hi) = curves::fit_range(b);
        let (d0, _) = curves::duration_fit_range(b);
        for (edge, eps) in [(lo, 1e-9), (hi, 1e-9), (d0, 1e-9)] {
            let inside = if edge == hi {
                at(edge * (1.0 - eps), b)
            } else {
                at(edge * (1.0 + eps), b)
            };
            let outside = if edge == hi {
                at(edge * (1.0 + eps), b)
            } else {
                at(edge * (1.0 - eps), b)
            };
            let pairs = [
                (inside.side_on_overpressure, outside.side_on_overpressure),
                (
                    inside.reflected_overpressure,
                    outside.reflected_overpressure,
                ),
                (inside.side_on_impulse, outside.side_on_impulse),
                (inside.reflected_impulse, outside.reflected_impulse),
                (inside.arrival_time, outside.arrival_time),
                (inside.positive_duration, outside.positive_duration),
                (inside.shock_velocity, outside.shock_velocity),
            ];
            for (i, (a, o)) in pairs.iter().enumerate() {
                assert!(
                    (o / a - 1.0).abs() < 1e-6,
                    "{b:?} edge {edge} quantity {i}: {a} vs {o}"
                );
            }
        }
    }
}

#[test]
fn far_field_tends_to_the_acoustic_limit() {
    for b in BURSTS {
        let p = at(1e5, b);
        assert!(
            (p.shock_velocity / rh::SOUND_SPEED - 1.0).abs() < 1e-4,
            "{}",
            p.shock_velocity
        );
        let cr = p.reflected_overpressure / p.side_on_overpressure;
        assert!((cr - 2.0).abs() < 1e-3, "{cr}");
        // Impulse and pressure keep falling roughly like 1/Z (end slopes near -1).
        let (a, c) = (at(100.0, b), at(1000.0, b));
        let slope_ps = (c.side_on_overpressure / a.side_on_overpressure).log10();
        let slope_is = (c.side_on_impulse / a.side_on_impulse).log10();
        println!("{b:?}: far-field log-log slopes P_s {slope_ps:.3}, I_s {slope_is:.3}");
        assert!(slope_ps < -0.9 && slope_ps > -1.5);
        assert!(slope_is < -0.8 && slope_is > -1.5);
        // t_a grows at the speed of sound.
        let dt = c.arrival_time - a.arrival_time;
        assert!((900.0 / dt / rh::SOUND_SPEED - 1.0).abs() < 0.01);
    }
}

#[test]
fn extrapolation_flags_are_set_exactly_outside_the_ranges() {
    for b in BURSTS {
        let (lo, hi) = curves::fit_range(b);
        let (d0, d1) = curves::duration_fit_range(b);
        assert_eq!(d1, hi);
        for z in log_space(1e-4, 1e4, 2000).chain([lo, hi, d0]) {
            let f = at(z, b).extrapolated;
            let main_out = z < lo || z > hi;
            let dur_out = z < d0 || z > d1;
            for flag in [
                Extrapolation::SIDE_ON_OVERPRESSURE,
                Extrapolation::REFLECTED_OVERPRESSURE,
                Extrapolation::SIDE_ON_IMPULSE,
                Extrapolation::REFLECTED_IMPULSE,
                Extrapolation::ARRIVAL_TIME,
                Extrapolation::SHOCK_VELOCITY,
                Extrapolation::DYNAMIC_PRESSURE,
                Extrapolation::PARTICLE_VELOCITY,
                Extrapolation::DENSITY,
            ] {
                assert_eq!(f.contains(flag), main_out, "{b:?} Z={z} {flag:?}");
            }
            assert_eq!(
                f.contains(Extrapolation::POSITIVE_DURATION),
                dur_out,
                "{b:?} Z={z}"
            );
            assert_eq!(f.is_none(), !dur_out, "{b:?} Z={z}");
            assert_eq!(f.contains(Extrapolation::NEAR_FIELD), z < d0);
            assert_eq!(f.contains(Extrapolation::FAR_FIELD), z > hi);
        }
    }
}

#[test]
fn scaling_law() {
    for b in BURSTS {
        for (w, r) in [
            (1.0, 1.0),
            (8.0, 3.0),
            (1000.0, 25.0),
            (0.001, 0.05),
            (250.0, 400.0),
        ] {
            let c = Charge::new(DVec3::new(1.0, 2.0, 3.0), w, b).unwrap();
            let p = c.parameters_at(r).unwrap();
            let w13 = f64::cbrt(w);
            let s = at(r / w13, b);
            let close = |a: f64, e: f64| (a / e - 1.0).abs() < 1e-12;
            assert!(close(p.scaled_distance, r / w13));
            assert!(close(p.side_on_overpressure, s.side_on_overpressure));
            assert!(close(p.reflected_overpressure, s.reflected_overpressure));
            assert!(close(p.side_on_impulse, s.side_on_impulse * w13));
            assert!(close(p.reflected_impulse, s.reflected_impulse * w13));
            assert!(close(p.arrival_time, s.arrival_time * w13));
            assert!(close(p.positive_duration, s.positive_duration * w13));
            assert!(close(p.shock_velocity, s.shock_velocity));
            assert!(close(c.shock_velocity_at(r), s.shock_velocity));
            assert_eq!(p.extrapolated, s.extrapolated);
        }
    }
}

#[test]
fn segment_joints_step_at_most_as_the_reference_says() {
    // The fits' segments are not perfectly continuous at their joints (up to about 1.7 % in impulse and
    // duration). Measured: at most 1.81 % (surface duration at Z = 1.01).
    let joints = [
        (Burst::FreeAir, 0.792),
        (Burst::FreeAir, 0.888),
        (Burst::FreeAir, 2.28),
        (Burst::Surface, 0.955),
        (Burst::Surface, 1.01),
        (Burst::Surface, 2.78),
    ];
    for (b, zj) in joints {
        let (a, c) = (at(zj * (1.0 - 1e-12), b), at(zj, b));
        let si = (c.side_on_impulse / a.side_on_impulse - 1.0).abs();
        let sd = (c.positive_duration / a.positive_duration - 1.0).abs();
        println!(
            "{b:?} joint Z={zj}: impulse step {:.2} %, duration step {:.2} %",
            si * 100.0,
            sd * 100.0
        );
        assert!(si < 0.02 && sd < 0.02, "{b:?} {zj}: {si} {sd}");
    }
}
