//! `bake curves` and `bake reflect`: the Kingery–Bulmash curves and the reflection coefficient as
//! CSV on stdout, for plotting and for other tools (a fixed interface: other tools read it).
//!
//! Numbers are printed in Rust's shortest round-trip form, so a reader that parses them gets the
//! library's `f64` values exactly; the output is deterministic.

use std::io::Write;

use blast_core::curves::{self, Burst};
use blast_core::reflection;

use super::parse_list;
use crate::error::BakeError;

/// The CSV header of `bake curves` (fixed: other tools read it).
pub const CURVES_HEADER: &str = "z_m_per_kg13,ps_kpa,pr_kpa,is_kpa_ms_per_kg13,ir_kpa_ms_per_kg13,ta_ms_per_kg13,t0_ms_per_kg13,u_m_per_s,qs_kpa";

/// The CSV header of `bake reflect` (fixed: other tools read it).
pub const REFLECT_HEADER: &str = "ps_kpa,angle_deg,cr";

/// Arguments of `bake curves`.
///
/// Prints, for each scaled distance Z = R/W^(1/3), the peak side-on and normally reflected
/// overpressures (kPa), the side-on and reflected impulses and the arrival time and positive-phase
/// duration scaled by W^(1/3) (kPa·ms/kg^(1/3), ms/kg^(1/3)), the shock-front velocity (m/s) and
/// the peak dynamic pressure (kPa) of TNT. Values outside the fitted range 0.0531–40 m/kg^(1/3)
/// (0.0674–40 for surface bursts) are extrapolated, with a note on stderr.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Output columns: z_m_per_kg13 (Z, m/kg^(1/3)); ps_kpa, pr_kpa (peak side-on and \
normally reflected overpressure, kPa); is_kpa_ms_per_kg13, ir_kpa_ms_per_kg13 (side-on and reflected \
impulse / W^(1/3), kPa·ms/kg^(1/3)); ta_ms_per_kg13, t0_ms_per_kg13 (arrival time and positive-phase \
duration / W^(1/3), ms/kg^(1/3)); u_m_per_s (shock-front velocity, m/s); qs_kpa (peak dynamic \
pressure, kPa). Multiply scaled times and impulses by W^(1/3) for a charge of W kg of TNT."
)]
pub struct CurvesArgs {
    /// Scaled distances Z in m/kg^(1/3), comma-separated, each finite and > 0 (Z = R / W^(1/3),
    /// R in metres, W in kilograms of TNT). Rows come out in this order.
    #[arg(
        long,
        value_name = "Z,...",
        default_value = "0.1,0.2,0.5,1,2,5,10,20,40",
        allow_hyphen_values = true
    )]
    pub z: String,
    /// Burst geometry: `free-air` (spherical charge in free air) or `surface` (hemispherical
    /// charge on the ground).
    #[arg(
        long,
        value_name = "BURST",
        default_value = "free-air",
        allow_hyphen_values = true
    )]
    pub burst: String,
}

impl CurvesArgs {
    /// Runs the subcommand: validates every argument, then writes the CSV to `out`.
    pub fn run(&self, out: &mut dyn Write) -> Result<(), BakeError> {
        let zs = parse_list("--z", &self.z, |z| {
            if z.is_finite() && z > 0.0 {
                Ok(())
            } else {
                Err("finite scaled distances > 0 in m/kg^(1/3), comma-separated")
            }
        })?;
        let burst = parse_burst(&self.burst)?;
        let mut text = String::with_capacity(64 * (zs.len() + 1));
        text.push_str(CURVES_HEADER);
        text.push('\n');
        let mut extrapolated = Vec::new();
        for &z in &zs {
            let p = curves::scaled(z, burst)
                .map_err(|e| BakeError::argument("--z", z, &e.to_string()))?;
            if !p.extrapolated.is_none() {
                extrapolated.push(z.to_string());
            }
            let row = [
                z,
                p.side_on_overpressure * 1e-3,
                p.reflected_overpressure * 1e-3,
                // Pa·s = kPa·ms.
                p.side_on_impulse,
                p.reflected_impulse,
                p.arrival_time * 1e3,
                p.positive_duration * 1e3,
                p.shock_velocity,
                p.dynamic_pressure * 1e-3,
            ];
            push_row(&mut text, &row);
        }
        write_all(out, &text)?;
        if !extrapolated.is_empty() {
            let (lo, hi) = curves::fit_range(burst);
            eprintln!(
                "note: extrapolated beyond the Kingery-Bulmash range ({lo}-{hi} m/kg^(1/3); duration from {}) at z = {}",
                curves::duration_fit_range(burst).0,
                extrapolated.join(", ")
            );
        }
        Ok(())
    }
}

/// Arguments of `bake reflect`.
///
/// Prints the reflection coefficient C_r = P_r(α)/P_s of a free-air blast front for every pair of
/// side-on overpressure and angle of incidence (overpressure in the outer loop). α is the angle
/// between the direction of propagation and the surface normal: 0 is head-on, 90 grazing. The
/// head-on value is the Kingery–Bulmash P_r/P_s at the Z where P_s matches.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Output columns: ps_kpa (side-on overpressure, kPa), angle_deg (angle of \
incidence between the direction of propagation and the surface normal, degrees: 0 head-on, 90 \
grazing), cr (reflection coefficient P_r/P_s, both overpressures)."
)]
pub struct ReflectArgs {
    /// Peak side-on overpressures P_s in kPa, comma-separated, each finite and > 0.
    #[arg(
        long,
        value_name = "KPA,...",
        default_value = "10,100,1000",
        allow_hyphen_values = true
    )]
    pub ps: String,
    /// Angles of incidence in degrees, comma-separated, each from 0 (head-on) to 90 (grazing).
    #[arg(
        long,
        value_name = "DEG,...",
        default_value = "0,15,30,45,60,75,90",
        allow_hyphen_values = true
    )]
    pub angle: String,
}

impl ReflectArgs {
    /// Runs the subcommand: validates every argument, then writes the CSV to `out`.
    pub fn run(&self, out: &mut dyn Write) -> Result<(), BakeError> {
        let ps = parse_list("--ps", &self.ps, |p| {
            if p.is_finite() && p > 0.0 {
                Ok(())
            } else {
                Err("finite side-on overpressures > 0 in kPa, comma-separated")
            }
        })?;
        let angles = parse_list("--angle", &self.angle, |a| {
            if (0.0..=90.0).contains(&a) {
                Ok(())
            } else {
                Err("angles of incidence from 0 to 90 degrees, comma-separated")
            }
        })?;
        let mut text = String::with_capacity(32 * (ps.len() * angles.len() + 1));
        text.push_str(REFLECT_HEADER);
        text.push('\n');
        for &p in &ps {
            for &a in &angles {
                let cr = reflection::reflection_coefficient_free_air(a.to_radians(), p * 1e3)
                    .map_err(|e| BakeError::argument("--ps", p, &e.to_string()))?;
                push_row(&mut text, &[p, a, cr]);
            }
        }
        write_all(out, &text)
    }
}

/// Parses `--burst`.
fn parse_burst(text: &str) -> Result<Burst, BakeError> {
    match text.trim() {
        "free-air" => Ok(Burst::FreeAir),
        "surface" => Ok(Burst::Surface),
        other => Err(BakeError::argument("--burst", other, "free-air or surface")),
    }
}

/// Appends `values` as one CSV row (shortest round-trip form).
fn push_row(text: &mut String, values: &[f64]) {
    use std::fmt::Write as _;
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            text.push(',');
        }
        // Writing to a String cannot fail.
        let _ = write!(text, "{v}");
    }
    text.push('\n');
}

fn write_all(out: &mut dyn Write, text: &str) -> Result<(), BakeError> {
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(BakeError::Output)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curves_csv(z: &str, burst: &str) -> Result<String, BakeError> {
        let mut out = Vec::new();
        CurvesArgs {
            z: z.into(),
            burst: burst.into(),
        }
        .run(&mut out)?;
        Ok(String::from_utf8(out).unwrap())
    }

    #[test]
    fn rows_in_order() {
        let csv = curves_csv("2,0.5,1", "surface").unwrap();
        let lines: Vec<_> = csv.lines().collect();
        assert_eq!(lines[0], CURVES_HEADER);
        assert_eq!(lines.len(), 4);
        assert!(
            lines[1].starts_with("2,")
                && lines[2].starts_with("0.5,")
                && lines[3].starts_with("1,")
        );
    }

    #[test]
    fn bad_inputs_name_the_argument() {
        for (z, burst, arg) in [
            ("-1", "free-air", "--z"),
            ("0", "free-air", "--z"),
            ("1,x", "free-air", "--z"),
            ("nan", "free-air", "--z"),
            ("1", "air", "--burst"),
        ] {
            let e = curves_csv(z, burst).unwrap_err().to_string();
            assert!(e.contains(arg) && !e.contains('\n'), "{e}");
        }
        let mut out = Vec::new();
        let e = ReflectArgs {
            ps: "100".into(),
            angle: "91".into(),
        }
        .run(&mut out)
        .unwrap_err()
        .to_string();
        assert!(e.contains("--angle") && e.contains("0 to 90"), "{e}");
        assert!(out.is_empty());
    }
}
