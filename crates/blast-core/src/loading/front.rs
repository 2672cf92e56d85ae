//! The front and the event queue: when each panel is struck (see the [module docs](super)).

use alloc::vec::Vec;
use core::cmp::{Ordering, Reverse};

use glam::DVec3;

use super::active::Active;
use super::occlusion::ShadowGrid;
use super::{BlastLoader, FrontModel, panel_pulse};
use crate::BlastError;
use crate::body::{Pose, front_half_size};

/// Struck panels times bodies above which a step's blast shadows use a [`ShadowGrid`].
const GRID_WORTH: usize = 4096;

/// Starting scaled radius of the predictor–corrector front, m/kg^(1/3): inside every fit (below
/// Z ≈ 0.2 the fitted U is 4–5 % low).
pub(crate) const FRONT_START_Z: f64 = 0.5;

/// A queued front-facing panel: its distance from the charge when queued, m, and which panel it
/// is. Ordered by distance (`total_cmp`), then slot, panel and generation, so that ties pop in
/// a fixed order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Queued {
    pub(super) distance: f64,
    pub(super) slot: u32,
    pub(super) panel: u32,
    pub(super) generation: u32,
}

impl Eq for Queued {}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        self.distance
            .total_cmp(&other.distance)
            .then(self.slot.cmp(&other.slot))
            .then(self.panel.cmp(&other.panel))
            .then(self.generation.cmp(&other.generation))
    }
}

/// A panel the front reached in this step: `(slot, panel, strike time s)`.
pub(super) type Struck = (u32, u32, f64);

impl BlastLoader {
    /// Pops every panel the front reaches by `t1`, computes its pulse and activates it. `poses`
    /// holds every live body's pose by slot.
    pub(super) fn strike(&mut self, t0: f64, t1: f64, poses: &[Pose]) -> Result<(), BlastError> {
        let mut struck = core::mem::take(&mut self.struck_scratch);
        struck.clear();
        let arrival_mode = self.params.front == FrontModel::ArrivalTime;
        let r0 = self.start_radius;
        // Near field (and every panel in arrival-time mode): the curves' arrival time.
        let charge = self.charge;
        self.pop_struck(poses, &mut struck, |d| {
            if arrival_mode || d <= r0 {
                let ta = charge
                    .parameters_at(d.max(1e-9))
                    .map_or(0.0, |p| p.arrival_time);
                (ta <= t1).then_some(ta.max(t0))
            } else {
                None
            }
        });
        // The predictor–corrector front, in sub-steps.
        while self.front_time < t1 {
            let (ta, ra) = (self.front_time, self.front_radius);
            let u0 = self.charge.shock_velocity_at(ra);
            let h_max = self.params.max_front_step * ra / u0;
            let h = if t1 - ta < h_max { t1 - ta } else { h_max };
            let u1 = self.charge.shock_velocity_at(ra + u0 * h);
            let rb = ra + 0.5 * (u0 + u1) * h;
            let tb = if t1 - ta < h_max { t1 } else { ta + h };
            self.front_time = tb;
            self.front_radius = rb;
            if !arrival_mode {
                self.pop_struck(poses, &mut struck, |d| {
                    (d <= rb).then(|| {
                        let s = ta + (tb - ta) * (d - ra) / (rb - ra);
                        s.clamp(ta.max(t0), tb)
                    })
                });
            }
        }
        // Every struck panel is activated or retired, even after one fails, so that the loader
        // stays consistent; the first error is returned once the step is complete.
        let mut result = Ok(());
        // Blast shadows test each struck panel's line of sight against every other body: with
        // many of both, against those whose boxes a grid says it passes (the same answer).
        let grid =
            (self.params.occlusion && struck.len() * self.slots.len() > GRID_WORTH).then(|| {
                let ends: Vec<DVec3> = struck
                    .iter()
                    .filter_map(|&(slot, panel, _)| {
                        let b = self.slots[slot as usize].body.as_ref()?;
                        Some(poses[slot as usize].transform_point(b.panels[panel as usize].centre))
                    })
                    .collect();
                self.shadow_grid(poses, &ends)
            });
        for &(slot, panel, time) in &struck {
            if let Err(e) = self.activate(slot, panel, time, poses, grid.as_ref()) {
                if result.is_ok() {
                    result = Err(e);
                }
            }
        }
        self.struck_scratch = struck;
        result
    }

    /// Pops queued panels while `rule(distance)` gives a strike time; re-measures each popped
    /// panel's distance at its body's current pose and re-queues it if it is not reached. The
    /// entries of removed bodies are dropped as they come.
    fn pop_struck(
        &mut self,
        poses: &[Pose],
        struck: &mut Vec<Struck>,
        rule: impl Fn(f64) -> Option<f64>,
    ) {
        while let Some(&Reverse(q)) = self.queue.peek() {
            if rule(q.distance).is_none() {
                break;
            }
            self.queue.pop();
            let slot = &self.slots[q.slot as usize];
            let Some(body) = slot
                .body
                .as_ref()
                .filter(|_| slot.generation == q.generation)
            else {
                self.stale_queued -= 1;
                continue;
            };
            let panel = body.panels[q.panel as usize];
            let c = poses[q.slot as usize].transform_point(panel.centre);
            let d = (c - self.charge.position).length();
            match rule(d) {
                Some(time) => struck.push((q.slot, q.panel, time)),
                None => self.queue.push(Reverse(Queued { distance: d, ..q })),
            }
        }
    }

    /// Computes and freezes the pulse of panel `local` of the body in `slot`, struck at `time`.
    fn activate(
        &mut self,
        slot: u32,
        local: u32,
        time: f64,
        poses: &[Pose],
        grid: Option<&ShadowGrid>,
    ) -> Result<(), BlastError> {
        let (si, li) = (slot as usize, local as usize);
        let pose = poses[si];
        let Some(b) = self.slots[si].body.as_ref() else {
            return Ok(());
        };
        let panel = b.panels[li];
        let centre = pose.transform_point(panel.centre);
        let normal = pose.transform_vector(panel.normal);
        let s = match b.front_half_size {
            Some(s) => s,
            None => {
                let dir = pose.transform_point(b.com) - self.charge.position;
                front_half_size(&b.outline, pose.rotation, dir)
            }
        };
        let shadowed = self.params.occlusion && self.occluded(si, centre, poses, grid);
        let pulse = panel_pulse(&self.charge, &self.params, centre, normal, s, shadowed);
        let Some(b) = self.slots[si].body.as_mut() else {
            return Ok(());
        };
        b.front_half_size.get_or_insert(s);
        b.queued -= 1;
        b.first_strike.get_or_insert(time);
        // A panel whose pulse cannot be computed (its centre on the charge) is retired without
        // load, like one that faces away; the step reports the error.
        let (strike, error) = match pulse {
            Ok(strike) => (strike, None),
            Err(e) => (None, Some(e)),
        };
        match strike {
            Some(mut st) => {
                st.time = time;
                b.records[li].strike = Some(st);
                let force = -panel.area * panel.normal;
                let moment = (panel.centre - b.com).cross(force);
                b.active_slot[li] = b.active.len() as u32;
                b.active
                    .push(Active::new(time, force, moment, local, &st.pulse));
            }
            None => {
                b.records[li].finished = true;
                if b.queued == 0 && b.active.is_empty() {
                    b.finished = true;
                    b.last_end = b.last_end.max(time);
                }
            }
        }
        error.map_or(Ok(()), Err)
    }
}
