//! Tests of the curves: the tables against an independent evaluation of the fits, published
//! values, and the out-of-range rules.

use super::eval::*;
use crate::rankine_hugoniot as rh;

/// Double-double arithmetic, shared with the build script, for the tests of the tables.
#[path = "../../build/dd.rs"]
mod dd;
use super::*;

const BURSTS: [Burst; 2] = [Burst::FreeAir, Burst::Surface];

/// An independent, straightforward evaluation of every value, as this module computed them
/// before the lockstep evaluation: each fit by Horner's scheme, 10^x as exp(x·ln 10) and
/// log10 Z from the platform (`crate::math`), the Rankine–Hugoniot values from
/// [`crate::rankine_hugoniot`], and the same out-of-range rules.
mod reference {
    use super::super::eval::*;
    use super::super::*;
    use crate::math::{exp, log10};
    use crate::rankine_hugoniot as rh;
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
    // Independent cross-check: Kinney & Graham 1985 (their fit of P_s) is within ±10 % of KB
    // free air over Z = 0.06-20.
    let z: f64 = 1.0;
    let kg = 808.0 * (1.0 + (z / 4.5).powi(2))
        / ((1.0 + (z / 0.048).powi(2)) * (1.0 + (z / 0.32).powi(2)) * (1.0 + (z / 1.35).powi(2)))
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
