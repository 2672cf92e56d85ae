//! `bake curves` and `bake reflect` run as a user runs them: the exact CSV interface, values that
//! match the library, and exit status 2 with one line naming the argument for every bad input.

use std::process::{Command, Output};

use blast_core::curves::{self, Burst};
use blast_core::reflection;

const CURVES_HEADER: &str = "z_m_per_kg13,ps_kpa,pr_kpa,is_kpa_ms_per_kg13,ir_kpa_ms_per_kg13,ta_ms_per_kg13,t0_ms_per_kg13,u_m_per_s,qs_kpa";

fn bake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bake"))
        .args(args)
        .output()
        .expect("the bake binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 output")
}

fn rows(o: &Output) -> Vec<Vec<f64>> {
    stdout(o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn curves_csv_matches_the_library() {
    for (burst_arg, burst) in [
        (None, Burst::FreeAir),
        (Some("free-air"), Burst::FreeAir),
        (Some("surface"), Burst::Surface),
    ] {
        let mut args = vec!["curves", "--z", "2,0.1,0.5,1,100"];
        if let Some(b) = burst_arg {
            args.extend(["--burst", b]);
        }
        let o = bake(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = stdout(&o);
        assert_eq!(text.lines().next(), Some(CURVES_HEADER));
        let rows = rows(&o);
        assert_eq!(rows.len(), 5);
        for (row, z) in rows.iter().zip([2.0, 0.1, 0.5, 1.0, 100.0]) {
            assert_eq!(row.len(), 9);
            let p = curves::scaled(z, burst).unwrap();
            let expected = [
                z,
                p.side_on_overpressure / 1e3,
                p.reflected_overpressure / 1e3,
                p.side_on_impulse,
                p.reflected_impulse,
                p.arrival_time * 1e3,
                p.positive_duration * 1e3,
                p.shock_velocity,
                p.dynamic_pressure / 1e3,
            ];
            for (i, (got, want)) in row.iter().zip(expected).enumerate() {
                assert!(
                    close(*got, want),
                    "{burst:?} z={z} column {i}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn reflect_csv_matches_the_library() {
    let o = bake(&[
        "reflect",
        "--ps",
        "10,100,1000",
        "--angle",
        "0,15,30,45,60,75,90",
    ]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert_eq!(text.lines().next(), Some("ps_kpa,angle_deg,cr"));
    let rows = rows(&o);
    assert_eq!(rows.len(), 21);
    let mut i = 0;
    for ps in [10.0, 100.0, 1000.0] {
        for a in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
            let row = &rows[i];
            assert_eq!((row[0], row[1]), (ps, a), "row {i} order");
            let cr =
                reflection::reflection_coefficient_free_air(f64::to_radians(a), ps * 1e3).unwrap();
            assert!(close(row[2], cr), "{ps} {a}: {} vs {cr}", row[2]);
            i += 1;
        }
    }
    assert_eq!(rows[6][2], 1.0, "grazing incidence gives exactly 1");
}

#[test]
fn bad_inputs_exit_2_with_one_line_naming_the_argument() {
    let cases: &[(&[&str], &str)] = &[
        (&["curves", "--z", "-1"], "--z"),
        (&["curves", "--z=-1"], "--z"),
        (&["curves", "--z", "0"], "--z"),
        (&["curves", "--z", "NaN"], "--z"),
        (&["curves", "--z", "inf"], "--z"),
        (&["curves", "--z", "1,abc"], "--z"),
        (&["curves", "--z", ""], "--z"),
        (&["curves", "--z", "1", "--burst", "underwater"], "--burst"),
        (&["reflect", "--ps", "-10"], "--ps"),
        (&["reflect", "--ps", "0"], "--ps"),
        (&["reflect", "--ps", "nan"], "--ps"),
        (&["reflect", "--ps", "ten"], "--ps"),
        (&["reflect", "--angle", "91"], "--angle"),
        (&["reflect", "--angle", "-5"], "--angle"),
        (&["reflect", "--angle", "NaN"], "--angle"),
        (&["reflect", "--angle", "45,x"], "--angle"),
        (&["curves", "--zz", "1"], "--zz"),
    ];
    for (args, name) in cases {
        let o = bake(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?} wrote to stdout");
    }
    // The accepted range is in the message.
    let err = String::from_utf8_lossy(&bake(&["reflect", "--angle", "91"]).stderr).to_string();
    assert!(err.contains("0 to 90"), "{err}");
    let err = String::from_utf8_lossy(&bake(&["curves", "--burst", "x"]).stderr).to_string();
    assert!(err.contains("free-air or surface"), "{err}");
}

#[test]
fn help_explains_units_and_exits_0() {
    for sub in ["curves", "reflect"] {
        let o = bake(&[sub, "--help"]);
        assert_eq!(o.status.code(), Some(0));
        let text = stdout(&o);
        assert!(text.contains("kg^(1/3)") || text.contains("kPa"), "{text}");
    }
    let text = stdout(&bake(&["reflect", "--help"]));
    assert!(text.contains("degrees") && text.contains("kPa"), "{text}");
}
