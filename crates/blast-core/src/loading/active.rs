//! The struck panels and the hot loop: every active panel's pulse integrated exactly over a step.

use glam::DVec3;

use super::{BlastLoader, BodyState};
use crate::pulse::Pulse;

/// Hot per-struck-panel state.
///
/// Kept small for the hot loop: the current linear segment of the pulse is cached (`seg_*`); the
/// full pulse lives in the panel's record and is read only when a segment ends, for Friedlander
/// pulses, and at the end.
#[derive(Clone, Copy, Debug)]
pub(super) struct Active {
    pub(super) strike_time: f64,
    /// Cumulative pulse integral so far, Pa·s.
    pub(super) prev: f64,
    /// The cached segment `[seg_start, seg_end)` (`seg_end = −∞`: no cache, use the pulse).
    seg_start: f64,
    seg_end: f64,
    seg_p: f64,
    seg_half_slope: f64,
    seg_cum: f64,
    /// `−A n`, body-local, m².
    force: DVec3,
    /// `(c − com) × (−A n)`, body-local, m³.
    moment: DVec3,
    /// The panel's index in its body.
    panel: u32,
    done: bool,
}

impl Active {
    /// A panel struck at `strike_time` s with `pulse`, nothing delivered yet.
    pub(super) fn new(
        strike_time: f64,
        force: DVec3,
        moment: DVec3,
        panel: u32,
        pulse: &Pulse,
    ) -> Self {
        let mut a = Self {
            strike_time,
            prev: 0.0,
            seg_start: 0.0,
            seg_end: f64::NEG_INFINITY,
            seg_p: 0.0,
            seg_half_slope: 0.0,
            seg_cum: 0.0,
            force,
            moment,
            panel,
            done: false,
        };
        a.cache_segment(pulse, 0.0);
        a
    }

    /// Caches the segment of `pulse` holding `tau`, or marks the cache empty.
    #[inline]
    fn cache_segment(&mut self, pulse: &Pulse, tau: f64) {
        match pulse.linear_segment(tau) {
            Some((start, end, p, h, cum)) => {
                self.seg_start = start;
                self.seg_end = end;
                self.seg_p = p;
                self.seg_half_slope = h;
                self.seg_cum = cum;
            }
            None => self.seg_end = f64::NEG_INFINITY,
        }
    }
}

impl BlastLoader {
    /// Integrates every active panel up to `t1` and sums the impulses per body: the hot loop.
    ///
    /// Each body sums its own panels, in the order they were struck and retired, so a body's
    /// impulses do not depend, to the bit, on which other bodies there are.
    pub(super) fn integrate(&mut self, t1: f64) {
        for body in self.slots.iter_mut().filter_map(|s| s.body.as_mut()) {
            body.loaded = !body.active.is_empty();
            if body.loaded {
                body.integrate(t1);
            }
        }
    }
}

impl BodyState {
    fn integrate(&mut self, t1: f64) {
        let records = &self.records;
        let (mut impulse, mut moment) = (DVec3::ZERO, DVec3::ZERO);
        let mut any_done = false;
        for a in &mut self.active {
            let tau = t1 - a.strike_time;
            let c = if tau < a.seg_end {
                let d = tau - a.seg_start;
                a.seg_cum + d * (a.seg_p + a.seg_half_slope * d)
            } else {
                // Cold path: next segment, Friedlander part, or the end of the pulse.
                let pulse = records[a.panel as usize]
                    .strike
                    .as_ref()
                    .map_or(&Pulse::ZERO, |s| &s.pulse);
                if tau >= pulse.end() {
                    a.done = true;
                    any_done = true;
                    pulse.total_impulse()
                } else {
                    a.cache_segment(pulse, tau);
                    pulse.cumulative(tau)
                }
            };
            let s = c - a.prev;
            a.prev = c;
            impulse += s * a.force;
            moment += s * a.moment;
        }
        self.acc = (impulse, moment);
        if any_done {
            self.retire_done();
        }
    }

    /// Removes the finished panels from the active list, in a deterministic order.
    fn retire_done(&mut self) {
        let mut i = 0;
        while i < self.active.len() {
            if !self.active[i].done {
                i += 1;
                continue;
            }
            let a = self.active.swap_remove(i);
            let idx = a.panel as usize;
            self.active_slot[idx] = u32::MAX;
            if let Some(moved) = self.active.get(i) {
                self.active_slot[moved.panel as usize] = i as u32;
            }
            let rec = &mut self.records[idx];
            rec.received = a.prev;
            rec.finished = true;
            let end = rec.strike.as_ref().map_or(0.0, |s| s.pulse.end());
            self.last_end = self.last_end.max(a.strike_time + end);
        }
        if self.queued == 0 && self.active.is_empty() {
            self.finished = true;
        }
    }
}
