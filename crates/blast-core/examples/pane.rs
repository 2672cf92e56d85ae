//! A window pane hit by a charge: loading, then ballistic flight.
//!
//! `cargo run -p blastfx-core --example pane`
//!
//! 1 kg of TNT 4 m in front of a 1.2 m × 0.9 m × 6 mm glass pane (2500 kg/m³), the pane split
//! into panels of at most 1 cm². Prints the pulse on the centre panel, the loading time and the
//! pane's flight at 10 fps.

use blast_core::BlastError;
use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::mesh::Mesh;
use blast_core::panel::PanelGranularity;
use blast_core::sim::{SimParams, World};
use glam::{DQuat, DVec3};

fn main() -> Result<(), BlastError> {
    let charge = Charge::new(DVec3::new(0.0, 1.5, 0.0), 1.0, Burst::FreeAir)?;
    let mut world = World::new(charge, SimParams::DEFAULT)?;
    let pane = Mesh::pane(1.2, 0.9, 0.006)?;
    let id = world.add_body(
        &pane,
        2500.0,
        PanelGranularity::Subdivide { max_area: 1e-4 },
        Pose::new(DVec3::new(0.0, 1.5, 4.0), DQuat::IDENTITY),
    )?;
    println!(
        "pane: {} panels, mass {:.2} kg",
        world.panels(id)?.len(),
        world.body(id)?.mass()
    );

    let dt = 1e-5;
    while !world.all_loaded() {
        world.step(dt)?;
    }
    let finished = world.loading_finished_at(id)?.unwrap_or(f64::NAN);
    let received = world.received_impulse(id)?;
    println!(
        "loading finished at {:.3} ms; impulse {:.2} N·s; speed {:.2} m/s",
        finished * 1e3,
        received.linear.length(),
        world.body(id)?.linear_velocity().length()
    );

    // The pulse on the panel nearest the charge.
    let panels = world.panels(id)?;
    let pose = world.body(id)?.pose();
    let nearest = (0..panels.len())
        .min_by(|&a, &b| {
            let da = (pose.transform_point(panels[a].centre) - charge.position).length();
            let db = (pose.transform_point(panels[b].centre) - charge.position).length();
            da.total_cmp(&db)
        })
        .unwrap_or(0);
    if let Some(strike) = world.panel_record(id, nearest)?.strike {
        println!(
            "centre panel: struck at {:.3} ms, P_s {:.1} kPa, C_r {:.2}, t_c {:.3} ms, impulse {:.1} Pa·s",
            strike.time * 1e3,
            strike.side_on_overpressure * 1e-3,
            strike.reflection_coefficient,
            strike.clearing_time * 1e3,
            strike.pulse.total_impulse()
        );
        println!("  t_ms, p_kpa");
        for k in 0..=10 {
            let tau = strike.pulse.end() * k as f64 / 10.0;
            println!(
                "  {:.4}, {:.2}",
                tau * 1e3,
                strike.pulse.pressure(tau) * 1e-3
            );
        }
    }

    println!("flight (10 fps): t_s, x, y, z");
    for frame in 0..=10 {
        let p = world.body(id)?.center_of_mass();
        println!("  {:.2}, {:.3}, {:.3}, {:.3}", world.time(), p.x, p.y, p.z);
        if frame < 10 {
            for _ in 0..100 {
                world.step(1e-3)?;
            }
        }
    }
    Ok(())
}
