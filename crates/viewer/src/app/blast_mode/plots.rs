//! Blast mode: the blast curves against Z and the pressure pulse on the selected fragment.

use super::*;

impl BlastMode {
    /// The first charge of the tuned scene as the bake simulates it (TNT equivalent).
    pub(super) fn charge(&self) -> Option<Charge> {
        let s = self.tuned_scene()?;
        bake::pipeline::charge(&s, 0).ok().map(|(c, _)| c)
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
        self.pulse_plots(ui);
    }

    /// The pulses the simulation applied to the selected body: all its struck panels summed,
    /// and one chosen panel.
    fn pulse_plots(&mut self, ui: &mut egui::Ui) {
        ui.heading("Pulses on the selected body");
        let Some(model) = self.model.clone() else {
            return;
        };
        if self.pulses.is_empty() {
            ui.label(if self.animated {
                "this animation came from a file: simulate the scene to see the pulses it applied"
            } else {
                "simulate to see the pulses the blast applies to each body"
            });
            return;
        }
        // The selected node, else the body that received the largest impulse.
        let node = self
            .selected
            .filter(|&i| i < model.document_nodes)
            .or_else(|| {
                (0..model.document_nodes.min(self.pulses.len()))
                    .filter_map(|i| Some((i, self.pulses[i].as_ref()?.impulse.length())))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(i, _)| i)
            });
        let Some(node) = node else {
            ui.label("click a body to see its pulses");
            return;
        };
        let Some(pulses) = self.pulses.get(node).and_then(Option::as_ref) else {
            ui.label(format!("{}: fixed, not loaded", model.nodes[node].name));
            return;
        };
        if self
            .pulse_plot
            .as_ref()
            .is_some_and(|(k, _)| k.model != self.model_id || k.node != node)
        {
            self.chosen_panel = None;
        }
        let key = PulsePlotKey {
            model: self.model_id,
            node,
            panel: self.chosen_panel,
        };
        if self.pulse_plot.as_ref().is_none_or(|(k, _)| *k != key) {
            let plot = PulsePlot::new(&model.nodes[node].name, pulses, self.chosen_panel);
            self.pulse_plot = Some((key, plot));
        }
        let Some((_, plot)) = &self.pulse_plot else {
            return;
        };
        ui.label(egui::RichText::new(&plot.summary).small());
        if plot.force.is_empty() {
            return;
        }
        let now = f64::from(self.time) * 1e3;
        let t0 = plot.force[0][0];
        let t1 = plot.force.last().map_or(t0, |p| p[0]);
        // The playback time, where it falls on the pulses (else the plot would stretch to it).
        let animated = self.animated && (t0..=t1).contains(&now);
        Plot::new("body pulse")
            .height(150.0)
            .x_axis_label("t (ms)")
            .y_axis_label("net force (kN)")
            .allow_scroll(false)
            .show(ui, |p| {
                p.line(Line::new(
                    "all panels, along the impulse",
                    PlotPoints::from(plot.force.clone()),
                ));
                p.vline(VLine::new("first strike", t0).color(Color32::from_gray(140)));
                if animated {
                    p.vline(VLine::new("now", now).color(Color32::from_rgb(120, 200, 255)));
                }
            });
        let mut chosen = plot.panel;
        egui::ComboBox::from_label("panel")
            .selected_text(plot.panel_labels.get(chosen).cloned().unwrap_or_default())
            .show_ui(ui, |ui| {
                for (k, label) in plot.panel_labels.iter().enumerate() {
                    ui.selectable_value(&mut chosen, k, label);
                }
            });
        Plot::new("panel pulse")
            .height(150.0)
            .x_axis_label("t (ms)")
            .y_axis_label("p (kPa)")
            .allow_scroll(false)
            .show(ui, |p| {
                p.line(
                    Line::new("chosen panel", PlotPoints::from(plot.pressure.clone()))
                        .color(Color32::from_rgb(255, 170, 40)),
                );
                if animated {
                    p.vline(VLine::new("now", now).color(Color32::from_rgb(120, 200, 255)));
                }
            });
        if chosen != plot.panel {
            self.chosen_panel = Some(chosen);
        }
    }
}

/// `x` to three significant digits (`0.000321`, `12.3`, `4560`).
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// What a cached [`PulsePlot`] was made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct PulsePlotKey {
    model: u64,
    node: usize,
    panel: Option<usize>,
}

/// Samples per plotted pulse.
const PULSE_SAMPLES: usize = 600;

/// The plotted pulses of one body, in plot units: t in ms, force in kN, pressure in kPa (so
/// that the area under each curve is N·s and Pa·s).
#[derive(Clone, Debug, PartialEq)]
pub struct PulsePlot {
    /// The net blast force along the body's impulse ([`BodyPulses::force`]): `[ms, kN]`.
    pub force: Vec<[f64; 2]>,
    /// The chosen panel's pressure: `[ms, kPa]`.
    pub pressure: Vec<[f64; 2]>,
    /// The chosen panel, an index into [`BodyPulses::panels`] and [`Self::panel_labels`].
    pub panel: usize,
    /// One line per struck panel: index, peak, strike time, duration, clearing time, incidence,
    /// C_r, shadowed.
    pub panel_labels: Vec<String>,
    /// What the body received.
    pub summary: String,
}

impl PulsePlot {
    /// The plot of `pulses` (body `name`) with panel `chosen`, by default the panel that
    /// delivered the most impulse.
    pub fn new(name: &str, pulses: &BodyPulses, chosen: Option<usize>) -> Self {
        let to_plot = |pts: Vec<[f64; 2]>| -> Vec<[f64; 2]> {
            pts.into_iter().map(|[t, v]| [t * 1e3, v * 1e-3]).collect()
        };
        let panel = chosen
            .filter(|&k| k < pulses.panels.len())
            .or_else(|| pulses.main_panel())
            .unwrap_or(0);
        let panel_labels = pulses
            .panels
            .iter()
            .map(|p| {
                let s = &p.strike;
                format!(
                    "{}panel {}: {:.1} kPa at {:.2} ms for {:.2} ms, clearing {:.2} ms, {:.0}°, C_r {:.2}{}",
                    if pulses.panels.iter().any(|q| q.charge > 0) {
                        format!("charge {}, ", p.charge + 1)
                    } else {
                        String::new()
                    },
                    p.panel,
                    s.pulse.peak() / 1e3,
                    s.time * 1e3,
                    s.pulse.end() * 1e3,
                    s.clearing_time * 1e3,
                    s.cos_incidence.clamp(-1.0, 1.0).acos().to_degrees(),
                    s.reflection_coefficient,
                    if s.shadowed { ", shadowed" } else { "" }
                )
            })
            .collect();
        let summary = if pulses.panels.is_empty() {
            format!("{name}: not struck ({} panels)", pulses.panel_count)
        } else {
            let mut struck: Vec<usize> = pulses.panels.iter().map(|p| p.panel).collect();
            struck.sort_unstable();
            struck.dedup();
            format!(
                "{name}: {} strikes on {} of {} panels; impulse {} N·s",
                pulses.panels.len(),
                struck.len(),
                pulses.panel_count,
                significant(pulses.impulse.length()),
            )
        };
        Self {
            force: to_plot(pulses.force_curve(PULSE_SAMPLES)),
            pressure: to_plot(pulses.pressure_curve(panel, PULSE_SAMPLES)),
            panel,
            panel_labels,
            summary,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bake::pulses::trapezoid_area;

    #[test]
    fn the_plotted_pulses_carry_the_impulse_each_body_received() {
        let scene = LoadedScene::open("window").unwrap();
        let sim = simulate(&scene, |_| {}).unwrap();
        // One entry per body (the first nodes), then the whole pane shown until it breaks, and
        // the scene's floor as the last node (contacts are on).
        assert_eq!(
            sim.doc.nodes.last().map(|n| n.name.as_str()),
            Some("ground")
        );
        assert_eq!(sim.doc.nodes[sim.pulses.len()].name, "pane");
        assert_eq!(sim.pulses.len() + 2, sim.doc.nodes.len());
        let mut shards = 0;
        for (node, pulses) in sim.doc.nodes.iter().zip(&sim.pulses) {
            let Some(pulses) = pulses else { continue };
            if pulses.panels.is_empty() || !node.name.contains("shard") {
                continue;
            }
            let plot = PulsePlot::new(&node.name, pulses, None);
            // ms × kN = N·s: the area under the body's curve is the impulse it received, for
            // a shard that barely turns while it is loaded (the curve is the force's
            // magnitude; a small shard spins in the milliseconds the window's pressure clears,
            // and the magnitude's area then exceeds the impulse's).
            let j = pulses.impulse.length();
            let area = trapezoid_area(&plot.force);
            let main = &pulses.panels[plot.panel];
            if main.area >= 2e-3 {
                assert!(
                    (area - j).abs() <= 0.02 * j,
                    "{}: {area} N·s plotted, {j} N·s received",
                    node.name
                );
            } else {
                assert!(area >= j * (1.0 - 1e-3), "{}: {area} < {j}", node.name);
            }
            // ms × kPa = Pa·s; times the panel's area: the panel's share of that impulse.
            let p = &pulses.panels[plot.panel];
            let share = trapezoid_area(&plot.pressure) * p.area;
            let want = p.area * p.received;
            assert!(
                (share - want).abs() <= 2e-3 * want,
                "{}: panel {share} against {want}",
                node.name
            );
            // Back faces are not loaded: every struck panel faced the charge or was shadowed.
            for q in &pulses.panels {
                assert!(
                    q.strike.cos_incidence > 0.0 || q.strike.shadowed,
                    "{}: back face struck",
                    node.name
                );
            }
            shards += 1;
        }
        assert!(shards > 50, "{shards} shards plotted");
    }

    #[test]
    fn impulses_print_to_three_significant_digits() {
        assert_eq!(significant(0.000_321_4), "0.000321");
        assert_eq!(significant(12.34), "12.3");
        assert_eq!(significant(4567.0), "4567");
        assert_eq!(significant(0.0), "0");
    }

    #[test]
    fn every_named_explosive_gives_its_own_tnt_mass() {
        use blast_core::explosive::Explosive;
        let mut mode = BlastMode {
            loaded: Some(LoadedScene::open("window").unwrap()),
            ..Default::default()
        };
        for e in Explosive::NAMED {
            let s = mode.loaded.as_mut().unwrap();
            s.scene.charges[0].explosive = bake::scene::ExplosiveSpec::Name(e.key().into());
            let mass = s.scene.charges[0].mass;
            let charge = mode.charge().unwrap();
            assert_eq!(charge.tnt_mass, e.tnt_equivalent_mass(mass), "{}", e.key());
        }
    }
}
