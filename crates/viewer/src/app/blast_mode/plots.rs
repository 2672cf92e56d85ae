//! Blast mode: the blast curves against Z and the pressure pulse on the selected fragment.

use super::*;

impl BlastMode {
    /// The charge of the tuned scene as blast-core sees it (TNT equivalent).
    pub(super) fn charge(&self) -> Option<Charge> {
        let s = self.tuned_scene()?;
        let c = s.scene.charges.first()?;
        let burst = match c.burst {
            BurstSpec::FreeAir => Burst::FreeAir,
            BurstSpec::Surface => Burst::Surface,
        };
        Charge::new(
            DVec3::from_array(c.position),
            c.tnt_mass().ok()?,
            burst,
        )
        .ok()
    }

    pub(super) fn plots(&mut self, ui: &mut egui::Ui) {
        let Some(charge) = self.charge() else {
            ui.label("no charge");
            return;
        };
        let selected_point = match (self.selected, &self.model) {
            (Some(i), Some(m)) if i < m.document_nodes => Some((
                m.node_sphere(i, 0.0).0.as_dvec3(),
                m.nodes[i].name.clone(),
                m.node_pose(i, 0.0).1,
            )),
            _ => self.model.as_ref().and_then(|m| {
                (0..m.document_nodes).find(|&i| m.nodes[i].glass).map(|i| {
                    (
                        m.node_sphere(i, 0.0).0.as_dvec3(),
                        m.nodes[i].name.clone(),
                        m.node_pose(i, 0.0).1,
                    )
                })
            }),
        };
        let w13 = charge.tnt_mass.cbrt();
        ui.heading("Blast curves");
        ui.label(
            egui::RichText::new(format!(
                "{:.2} kg TNT equivalent; log–log against Z",
                charge.tnt_mass
            ))
            .small(),
        );
        let zs: Vec<f64> = (0..=120)
            .map(|i| 10f64.powf(-0.7 + 2.3 * f64::from(i) / 120.0))
            .collect();
        let curve = |f: &dyn Fn(&blast_core::curves::ScaledParameters) -> f64| -> Vec<[f64; 2]> {
            zs.iter()
                .filter_map(|&z| {
                    blast_core::curves::scaled(z, charge.burst)
                        .ok()
                        .map(|p| [z.log10(), f(&p).max(1e-9).log10()])
                })
                .collect()
        };
        let ps = curve(&|p| p.side_on_overpressure / 1e3);
        let pr = curve(&|p| p.reflected_overpressure / 1e3);
        let is = curve(&|p| p.side_on_impulse * w13);
        let z_sel = selected_point
            .as_ref()
            .map(|(p, _, _)| p.distance(charge.position) / w13);
        let fmt10 = |m: egui_plot::GridMark, _: &std::ops::RangeInclusive<f64>| {
            format!("{:.3}", 10f64.powf(m.value))
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string()
        };
        Plot::new("blast curves")
            .height(230.0)
            .legend(Legend::default())
            .x_axis_label("Z (m/kg^1/3)")
            .y_axis_label("kPa, Pa·s")
            .x_axis_formatter(fmt10)
            .y_axis_formatter(fmt10)
            .allow_scroll(false)
            .show(ui, |p| {
                p.line(Line::new("P_s side-on (kPa)", PlotPoints::from(ps)));
                p.line(Line::new("P_r reflected (kPa)", PlotPoints::from(pr)));
                p.line(Line::new("i_s impulse (Pa·s)", PlotPoints::from(is)));
                if let Some(z) = z_sel.filter(|z| *z > 0.0) {
                    p.vline(
                        VLine::new("selected object", z.log10())
                            .color(Color32::from_rgb(255, 170, 40)),
                    );
                }
            });
        ui.separator();
        ui.heading("Pressure on the selected fragment");
        let Some((point, name, rot)) = selected_point else {
            ui.label("click a fragment to see its pulse");
            return;
        };
        let distance = point.distance(charge.position);
        let Ok(params) = charge.parameters_at(distance.max(1e-3)) else {
            return;
        };
        // Angle of incidence against the node's facing (+Z of its frame, a pane's normal).
        let normal = (rot * Vec3::Z).as_dvec3();
        let to_charge = (charge.position - point).normalize_or(DVec3::Z);
        let angle = normal.dot(to_charge).abs().clamp(0.0, 1.0).acos();
        let cr0 = params.reflected_overpressure / params.side_on_overpressure.max(1e-9);
        let cr =
            blast_core::reflection::reflection_coefficient(angle, params.side_on_overpressure, cr0);
        let peak = cr * params.side_on_overpressure;
        let impulse = params.reflected_impulse * (cr - 1.0).max(0.0) / (cr0 - 1.0).max(1e-9)
            + params.side_on_impulse * 0.0;
        let pulse = blast_core::pulse::Pulse::friedlander(
            peak,
            params.positive_duration,
            impulse.max(peak * params.positive_duration * 0.05),
            false,
        );
        ui.label(
            egui::RichText::new(format!(
                "{name}: {distance:.2} m, Z = {:.2}, incidence {:.0}°, C_r = {cr:.2}",
                params.scaled_distance,
                angle.to_degrees()
            ))
            .small(),
        );
        match pulse {
            Ok(pulse) => {
                let t0 = params.arrival_time;
                let span = pulse.end().max(params.positive_duration) * 1.3;
                // The pulse from its arrival; the jump at arrival is the shock front.
                let pts: Vec<[f64; 2]> = (0..=200)
                    .map(|i| {
                        let tau = span * f64::from(i) / 200.0;
                        [(t0 + tau) * 1e3, pulse.pressure(tau) / 1e3]
                    })
                    .collect();
                let now = f64::from(self.time) * 1e3;
                Plot::new("pulse")
                    .height(200.0)
                    .x_axis_label("t (ms)")
                    .y_axis_label("p (kPa)")
                    .allow_scroll(false)
                    .show(ui, |p| {
                        p.line(Line::new("reflected pulse", PlotPoints::from(pts)));
                        p.vline(VLine::new("arrival", t0 * 1e3).color(Color32::from_gray(140)));
                        if self.animated {
                            p.vline(VLine::new("now", now).color(Color32::from_rgb(120, 200, 255)));
                        }
                    });
            }
            Err(e) => {
                ui.label(format!("no pulse: {e}"));
            }
        }
    }
}
