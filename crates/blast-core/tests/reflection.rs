//! Scenario tests of the reflection coefficient C_r(α, P_s): its anchors (Kingery–Bulmash normal
//! reflection, grazing incidence), continuity, the transition angles of two-shock theory given in
//! the reference notes, the Mach-region rise, and a comparison with CONWEP's cos² blend.

use std::f64::consts::FRAC_PI_2;

use blast_core::curves::{self, Burst};
use blast_core::rankine_hugoniot as rh;
use blast_core::reflection::{
    ideal_gas_reflection_coefficient, reflection_coefficient, reflection_coefficient_free_air,
    regular_reflection_coefficient, transition_angle,
};

const PSI: f64 = 6_894.757_293_168;

/// Side-on overpressures (Pa) from the acoustic range to the charge surface.
const PRESSURES: [f64; 9] = [100.0, 1.0 * PSI, 10e3, 50e3, 100e3, 300e3, 1e6, 5e6, 40e6];

#[test]
fn normal_incidence_is_the_kingery_bulmash_ratio() {
    for z in [0.06, 0.1, 0.3, 0.8, 1.0, 2.0, 5.0, 10.0, 39.0, 100.0] {
        let p = curves::scaled(z, Burst::FreeAir).unwrap();
        let kb = p.reflected_overpressure / p.side_on_overpressure;
        let cr = reflection_coefficient_free_air(0.0, p.side_on_overpressure).unwrap();
        assert!((cr / kb - 1.0).abs() < 1e-9, "Z={z}: {cr} vs {kb}");
        assert_eq!(reflection_coefficient(0.0, p.side_on_overpressure, kb), kb);
    }
    // Above the largest fitted P_s the normal coefficient is held at its charge-surface value.
    let top = curves::scaled(0.0531, Burst::FreeAir).unwrap();
    let held = reflection_coefficient_free_air(0.0, 10.0 * top.side_on_overpressure).unwrap();
    assert!((held - top.reflected_overpressure / top.side_on_overpressure).abs() < 1e-9);
    assert!(reflection_coefficient_free_air(0.0, 0.0).is_err());
    assert!(reflection_coefficient_free_air(f64::NAN, 1e5).is_err());
    assert!(reflection_coefficient_free_air(0.0, f64::INFINITY).is_err());
}

#[test]
fn grazing_incidence_is_one() {
    for ps in PRESSURES {
        assert_eq!(reflection_coefficient(FRAC_PI_2, ps, 5.0), 1.0);
        assert_eq!(reflection_coefficient_free_air(FRAC_PI_2, ps).unwrap(), 1.0);
        // Just short of grazing it is just above 1.
        let c = reflection_coefficient(FRAC_PI_2 - 1e-6, ps, 5.0);
        assert!(c > 1.0 && c < 1.0 + 1e-6, "{ps}: {c}");
    }
}

#[test]
fn continuous_in_angle() {
    // Steps of 0.01 degree. Regular reflection rises like a square root just below detachment,
    // so the largest step sits there; 0.2 bounds it with room and would catch a jump at the
    // transition (which is checked more tightly below).
    for ps in PRESSURES {
        let normal = reflection_coefficient_free_air(0.0, ps).unwrap();
        let mut last = normal;
        let mut worst: f64 = 0.0;
        for i in 1..=9000 {
            let a = (i as f64 * 0.01).to_radians();
            let c = reflection_coefficient(a, ps, normal);
            assert!(c.is_finite() && c >= 1.0, "{ps} {a}: {c}");
            worst = worst.max((c - last).abs());
            last = c;
        }
        println!(
            "P_s = {:9.1} kPa: largest step over 0.01 deg = {worst:.4}",
            ps / 1e3
        );
        assert!(worst < 0.2, "{ps}: {worst}");
        let at = transition_angle(ps);
        let below = reflection_coefficient(at - 1e-9, ps, normal);
        let above = reflection_coefficient(at + 1e-9, ps, normal);
        assert!(
            (below - above).abs() < 1e-3 * below,
            "{ps}: {below} vs {above} at transition"
        );
    }
}

#[test]
fn continuous_in_overpressure() {
    for deg in [10.0_f64, 30.0, 45.0, 60.0, 75.0, 85.0] {
        let a = deg.to_radians();
        let mut last = reflection_coefficient_free_air(a, 1e3).unwrap();
        for i in 1..=2000 {
            let ps = 1e3 * 10f64.powf(4.0 * i as f64 / 2000.0); // 1 kPa .. 10 MPa
            let c = reflection_coefficient_free_air(a, ps).unwrap();
            assert!((c - last).abs() < 0.2, "{deg} deg, {ps} Pa: {last} -> {c}");
            last = c;
        }
    }
}

#[test]
fn transition_angles_of_two_shock_theory() {
    // Oblique-shock detachment angle (ideal gas, gamma = 1.4): 39.97 deg for strong shocks, 65.6 deg at 1 psi, larger for weaker ones.
    let strong = transition_angle(1e9).to_degrees();
    let one_psi = transition_angle(PSI).to_degrees();
    println!("transition: strong {strong:.3} deg, 1 psi {one_psi:.3} deg");
    assert!((strong - 39.97).abs() < 0.05, "{strong}");
    assert!((one_psi - 65.6).abs() < 0.1, "{one_psi}");
    let weak = transition_angle(100.0).to_degrees();
    assert!(weak > 80.0 && weak < 90.0, "{weak}");
    // About 40 degrees over the strong range, the paper's "about forty degrees in air".
    for ps in [1e6, 5e6, 40e6] {
        let d = transition_angle(ps).to_degrees();
        assert!((d - 40.0).abs() < 1.0, "{ps}: {d}");
    }
    // Regular reflection exists below and not above.
    for ps in PRESSURES {
        let at = transition_angle(ps);
        assert!(regular_reflection_coefficient(at * 0.999, ps).is_some());
        assert!(regular_reflection_coefficient((at * 1.001).min(FRAC_PI_2), ps).is_none());
    }
}

#[test]
fn weak_shocks_rise_near_and_past_the_transition() {
    // UFC 3-340-02 Fig. 2-193 and the paper: at low overpressure C_r rises near the transition,
    // above the head-on value, then falls to 1 at grazing incidence.
    for ps in [1.0 * PSI, 10e3, 34e3] {
        let normal = reflection_coefficient_free_air(0.0, ps).unwrap();
        let at = transition_angle(ps);
        let before = reflection_coefficient(at - 10f64.to_radians(), ps, normal);
        let just_past = reflection_coefficient(at + 0.5f64.to_radians(), ps, normal);
        println!(
            "P_s {:.1} kPa: C_r(0) {normal:.3}, C_r(a_t - 10) {before:.3}, C_r(a_t + 0.5) {just_past:.3}, a_t {:.2} deg",
            ps / 1e3,
            at.to_degrees()
        );
        assert!(just_past > normal * 1.2, "{ps}: {just_past} vs {normal}");
        assert!(just_past > before * 1.2, "{ps}: {just_past} vs {before}");
        // Beyond the transition C_r falls steadily to 1.
        let mut last = f64::INFINITY;
        let mut a = at + 1e-6;
        while a < FRAC_PI_2 {
            let c = reflection_coefficient(a, ps, normal);
            assert!(c <= last + 1e-12);
            last = c;
            a += 0.002;
        }
    }
    // Strong shocks: the Mach region starts below the head-on value (no rise above it).
    let ps = 5e6;
    let normal = reflection_coefficient_free_air(0.0, ps).unwrap();
    assert!(reflection_coefficient(transition_angle(ps) + 0.01, ps, normal) < normal);
}

#[test]
fn regular_region_near_conwep() {
    // The CONWEP / LS-DYNA reflection interpolation: C_r = 1 + cos a - 2 cos^2 a + C_r0 cos^2 a, a smooth
    // blend with no Mach-stem effect. Both share C_r0; in the regular region up to 30 degrees
    // they agree to within 10 % (measured worst: 9.3 %, at 30 degrees).
    let mut worst: f64 = 0.0;
    for ps in PRESSURES {
        let normal = reflection_coefficient_free_air(0.0, ps).unwrap();
        for deg in [5.0_f64, 10.0, 15.0, 20.0, 25.0, 30.0] {
            let a = deg.to_radians();
            let c = a.cos();
            let conwep = 1.0 + c - 2.0 * c * c + normal * c * c;
            let ours = reflection_coefficient(a, ps, normal);
            worst = worst.max((ours / conwep - 1.0).abs());
        }
    }
    println!(
        "regular region vs CONWEP, 0-30 deg: worst {:.2} %",
        worst * 100.0
    );
    assert!(worst < 0.10, "{worst}");
}

#[test]
fn ideal_gas_curve_and_anchoring() {
    for ps in PRESSURES {
        // The ideal-gas model starts at the Rankine-Hugoniot normal coefficient ...
        let c0 = ideal_gas_reflection_coefficient(0.0, ps);
        assert!((c0 / rh::normal_reflection_coefficient(ps) - 1.0).abs() < 1e-12);
        // ... and passing that coefficient reproduces it unchanged.
        for deg in [10.0_f64, 35.0, 50.0, 70.0] {
            let a = deg.to_radians();
            let direct = ideal_gas_reflection_coefficient(a, ps);
            let via = reflection_coefficient(a, ps, c0);
            assert!((direct - via).abs() < 1e-12 * direct, "{ps} {deg}");
        }
    }
}
