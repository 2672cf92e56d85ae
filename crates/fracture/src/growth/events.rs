//! The collisions of the growth: marking the grid ahead of each tip, testing the pairs of
//! edges it reports, and running the scheduled collisions in time order (see the
//! [module docs](super) for the model).

use super::{Branch, Event, Ray, Run, round_end};
use crate::geom::cross;
use crate::pattern::{CrackEnd, NONE, Split};

impl Run<'_> {
    /// Marks every propagating edge due in round `round` up to its tip's position at the end
    /// of it (growth time `until`) and beyond, scheduling the collisions that reveals, and
    /// schedules each edge again for the round its marked part runs out.
    ///
    /// A safety net: an edge whose next stretch lies wholly outside the grid and whose tip is
    /// outside the outline's bounding box at the start of the round (so it missed the outline,
    /// which no correct collision lets happen) stops there as [`CrackEnd::Capped`] and the
    /// pattern reports a cap, instead of growing on until the round cap.
    pub(super) fn extend_due(&mut self, round: u32, until: f64, branches: &mut [Branch]) {
        let ring = self.due.len();
        let mut now = core::mem::take(&mut self.due_now);
        core::mem::swap(&mut now, &mut self.due[round as usize % ring]);
        for &id in &now {
            let ray = self.rays[id as usize];
            if !ray.propagating {
                continue;
            }
            let need = (until - ray.birth) * ray.speed;
            let mut next = round + 1;
            if ray.marked < need {
                let (from, mut to) = (ray.marked, need + self.ahead * ray.speed);
                // With the FIFO fork choice every round's fork takes at least one entry from
                // the queue, so a branch forks by the end of the round that takes the entries
                // queued before it: nothing beyond is ever needed. (Only work rests on this
                // bound: a tip that outlived its marked part would mark again next round.)
                let br = branches[self.branch_of[id as usize] as usize];
                if br.seq != u64::MAX {
                    let before = br.seq.saturating_sub(self.popped[br.tree as usize]);
                    let last = round.max(1).saturating_add(before.min(1 << 31) as u32);
                    to = to.min((round_end(last, self.a_c) - ray.birth) * ray.speed);
                }
                let (p0, p1) = (ray.a + ray.dir * from, ray.a + ray.dir * to);
                self.rays[id as usize].marked = to;
                self.found.clear();
                // A stretch wholly outside the grid (the outline's box and a cell more) is
                // where an escaped tip's would be (the tip is less than a round behind it).
                if !self.grid.mark_segment(p0, p1, id, &mut self.found)
                    && self.escape(id, until - self.a_c, branches)
                {
                    continue;
                }
                if !self.found.is_empty() {
                    self.test_found(id, to);
                }
                // The first round whose end lies beyond the marked part (to within rounding,
                // erring early: it is checked again then).
                let k = ((to / ray.speed + ray.birth) / self.a_c - 0.5 - 1e-9) as u32;
                next = next.max(k.saturating_add(1));
            }
            self.schedule(next.min(round.saturating_add(ring as u32 - 1)), id);
        }
        now.clear();
        self.due_now = now;
    }

    /// Stops propagating edge `id` at growth time `start` (the start of the round) if its tip
    /// is then outside the outline's box; returns whether it did.
    #[cold]
    #[inline(never)]
    fn escape(&mut self, id: u32, start: f64, branches: &mut [Branch]) -> bool {
        let ray = self.rays[id as usize];
        let start = start.max(ray.birth);
        let tip = ray.a + ray.dir * ((start - ray.birth) * ray.speed);
        let (lo, hi) = self.inside;
        if tip.cmpge(lo).all() && tip.cmple(hi).all() {
            return false;
        }
        self.end_at(id, start, CrackEnd::Capped);
        branches[self.branch_of[id as usize] as usize].alive = false;
        self.escaped += 1;
        true
    }

    /// Puts edge `id` in the bucket of round `round` (which the ring must reach).
    #[inline]
    pub(super) fn schedule(&mut self, round: u32, id: u32) {
        let ring = self.due.len();
        self.due[round as usize % ring].push(id);
    }

    /// Tests edge `w`, marked up to length `to`, against every edge in `found`.
    #[cold]
    #[inline(never)]
    fn test_found(&mut self, w: u32, to: f64) {
        let mut found = core::mem::take(&mut self.found);
        found.sort_unstable();
        found.dedup();
        for &o in &found {
            self.test_pair(w, o, to);
        }
        self.found = found;
    }

    /// Tests edge `w`, marked up to length `to`, against edge `o` as far as `o` got, and
    /// schedules the collision of whichever tip reaches their meeting point later.
    ///
    /// The meeting point is computed from the two rays alone, always in the same order (the
    /// lower id first), never from the stretches marked: so an event is the same to the bit
    /// whichever edge finds it and whatever stretch or grid it was found with, and a pattern
    /// does not depend on them.
    #[inline(always)]
    fn test_pair(&mut self, w: u32, o: u32, to: f64) {
        let rw = self.rays[w as usize];
        if o == rw.parent || o == rw.sibling {
            return;
        }
        let ro = self.rays[o as usize];
        if ro.parent == w {
            return;
        }
        // A quarter of the snap distance: below the grid's tie margin (2 · 10⁻⁶ cell, both
        // segments together) even at 65536 cells, so that every touch counted here is one the
        // grid reports, whatever its resolution.
        let tol = 0.25 * self.snap;
        let meeting = if w < o {
            meet(&rw, &ro, tol)
        } else {
            meet(&ro, &rw, tol).map(|(s, t, touch)| (t, s, touch))
        };
        let Some((s_w, s_o, touch)) = meeting else {
            return;
        };
        // Only a meeting within both marked parts counts now: one beyond either is found
        // (with the same bits) when the later edge marks it.
        if s_w > to + tol || s_o > ro.marked.min(ro.end_len) + tol {
            return;
        }
        let (t_w, t_o) = (rw.birth + s_w / rw.speed, ro.birth + s_o / ro.speed);
        // The later arrival runs into the earlier one. Tips meeting at the same time (which
        // the round structure makes common: births at round ends, equal speeds) are a tie
        // whatever the rounding of the two times, and the younger edge is the one that stops.
        let ev = if t_w - t_o > self.tie || ((t_w - t_o).abs() <= self.tie && w > o) {
            Event {
                t: t_w,
                victim: w,
                other: o,
                s_victim: s_w,
                s_other: s_o,
            }
        } else {
            Event {
                t: t_o,
                victim: o,
                other: w,
                s_victim: s_o,
                s_other: s_w,
            }
        };
        // A touch at the victim's own start vertex is where it was born, not a collision (an
        // edge born on another and running along it, though, stops at once).
        if touch && ev.s_victim <= self.snap {
            return;
        }
        if !touch && rw.dir.dot(ro.dir) < 0.0 {
            self.head_on.push((ev.victim, ev.other));
        }
        self.events.push(ev);
    }

    /// Runs every scheduled collision up to growth time `until`.
    pub(super) fn run_until(&mut self, until: f64, branches: &mut [Branch]) {
        while let Some(&ev) = self.events.peek() {
            // A collision at the end of the round (to within rounding) comes before the forks.
            if ev.t > until + self.tie {
                return;
            }
            self.events.pop();
            let v = ev.victim as usize;
            // Events are many; the rare head-on ones are listed on the side.
            if !self.head_on.is_empty() && self.head_on.contains(&(ev.victim, ev.other)) {
                self.run_head_on(ev, branches);
                continue;
            }
            if !self.rays[v].propagating {
                continue;
            }
            // The other edge must really have got there (it may have ended before).
            if ev.s_other > self.rays[ev.other as usize].end_len + self.snap {
                continue;
            }
            self.terminate(ev.victim, ev.other, ev.s_other);
            self.stopped(ev.victim, branches);
        }
    }

    /// Takes the just-ended edge `id`'s branch out of the propagating ones.
    #[inline(always)]
    fn stopped(&mut self, id: u32, branches: &mut [Branch]) {
        branches[self.branch_of[id as usize] as usize].alive = false;
    }

    /// Marks edge `id` as ended and takes it out of the propagating count; returns whether it
    /// was propagating. The one place the count falls: an edge that already ended (which no
    /// caller should ask for) changes nothing, so the count stays the number of propagating
    /// edges in every build, and growth ends exactly when the last one stops.
    #[inline(always)]
    fn close(&mut self, id: u32) -> bool {
        let ray = &mut self.rays[id as usize];
        let was = ray.propagating;
        debug_assert!(was, "edge {id} ended twice");
        ray.propagating = false;
        self.live -= usize::from(was);
        was
    }

    /// Runs a scheduled collision of two edges running head on along one line, computed while
    /// both propagated: their tips meet there at the same time, so both stop there; where one
    /// stopped short, its end is in the other's way, and they meet again with its final length.
    #[cold]
    #[inline(never)]
    fn run_head_on(&mut self, ev: Event, branches: &mut [Branch]) {
        let (v, o) = (ev.victim, ev.other);
        let (other_len, other_runs) = {
            let r = &self.rays[o as usize];
            (r.end_len, r.propagating)
        };
        if !self.rays[v as usize].propagating {
            if other_runs {
                self.test_pair(o, v, f64::INFINITY);
            }
            return;
        }
        if ev.s_other > other_len + self.snap {
            self.test_pair(v, o, f64::INFINITY);
            return;
        }
        self.terminate(v, o, ev.s_other);
        self.stopped(v, branches);
        if other_runs {
            self.stop_on_tip(o, v);
            self.stopped(o, branches);
        }
    }

    /// Ends the propagating edge `id` on the end vertex of edge `tip`, which just stopped on
    /// it head on (and so split `id` there: that split is now `id`'s end).
    fn stop_on_tip(&mut self, id: u32, tip: u32) {
        let v = self.edges[tip as usize].end_v;
        if self
            .splits
            .last()
            .is_some_and(|sp| sp.edge == id && sp.v == v)
        {
            self.splits.pop();
        }
        self.end_on(id, v, tip);
    }

    /// Ends the propagating edge `id` at vertex `v`, on edge `hit` (nothing if it has ended).
    #[inline(always)]
    fn end_on(&mut self, id: u32, v: u32, hit: u32) {
        if !self.close(id) {
            return;
        }
        let p = self.vertices[v as usize];
        let len = (p - self.edges[id as usize].a).length();
        self.rays[id as usize].end_len = len;
        let e = &mut self.edges[id as usize];
        e.b = p;
        e.len = len;
        e.end_v = v;
        e.ended = Some(CrackEnd::HitCrack(hit));
        e.ended_round = self.round;
        self.collisions += 1;
    }

    /// Ends the propagating edge `id` at growth time `t` (a fork, a wiggle or a cap); returns
    /// its end vertex.
    /// (An edge that has already ended keeps its end, which is returned.)
    pub(super) fn end_at(&mut self, id: u32, t: f64, how: CrackEnd) -> u32 {
        if !self.close(id) {
            return self.edges[id as usize].end_v;
        }
        let ray = self.rays[id as usize];
        let len = (t - ray.birth) * ray.speed;
        let tip = ray.a + ray.dir * len;
        let v = self.vertex(tip);
        self.rays[id as usize].end_len = len;
        let e = &mut self.edges[id as usize];
        e.b = tip;
        e.len = len;
        e.end_v = v;
        e.ended = Some(how);
        e.ended_round = self.round;
        v
    }

    /// Ends edge `id` on edge `hit` at distance `dist` along it, sharing one vertex with it.
    #[inline(always)]
    fn terminate(&mut self, id: u32, hit: u32, dist: f64) {
        let c = self.edges[hit as usize];
        let c_len = self.rays[hit as usize].end_len;
        let e = self.edges[id as usize];
        let dist = dist.clamp(0.0, c_len);
        let on_c = c.a + c.dir * dist;
        let snap = self.snap;
        let v = if (on_c - e.a).length() <= snap {
            e.start_v
        } else if dist <= snap {
            c.start_v
        } else if c.end_v != NONE && c_len - dist <= snap {
            c.end_v
        } else {
            self.vertex(on_c)
        };
        if v != c.start_v && v != c.end_v {
            self.splits.push(Split { edge: hit, dist, v });
        }
        self.end_on(id, v, hit);
    }
}

/// Where the trails of two edges meet, as distances `(s_p, s_q, touch)` from their starts:
/// each edge's trail is its ray from `a` along `dir` up to `end_len` (unbounded while it
/// propagates), and `tol` (metres; growth uses a quarter of the snap distance) is the
/// tolerance of touches at the ends and of collinearity. `touch` is true for a crossing or a
/// touch, false for a collinear overlap, where the meeting is where the tips' arrival times cross: running the same way, the
/// overlap's start (the one behind enters the other's trail there); running head on, where
/// the tips meet, or the overlap's end first reached by the later one.
///
/// The result depends only on the two rays, their births and their final lengths.
#[inline]
fn meet(p: &Ray, q: &Ray, tol: f64) -> Option<(f64, f64, bool)> {
    let (lp, lq) = (p.end_len, q.end_len);
    let w = q.a - p.a;
    let den = cross(p.dir, q.dir);
    if den.abs() > 1e-12 {
        let sp = cross(w, q.dir) / den;
        let sq = cross(w, p.dir) / den;
        if sp < -tol || sq < -tol || sp > lp + tol || sq > lq + tol {
            return None;
        }
        return Some((sp.clamp(0.0, lp), sq.clamp(0.0, lq), true));
    }
    // Parallel: only a collinear overlap counts.
    if cross(w, p.dir).abs() > tol {
        return None;
    }
    // q's trail along p's line, in distances along p.
    let sign = if p.dir.dot(q.dir) >= 0.0 { 1.0 } else { -1.0 };
    let q0 = w.dot(p.dir);
    let q1 = q0 + sign * lq;
    let (t0, t1) = (q0.min(q1).max(0.0), q0.max(q1).min(lp));
    if t0 > t1 + tol {
        return None;
    }
    let along = |t: f64| ((t - q0) * sign).clamp(0.0, lq);
    if t1 - t0 <= tol {
        return Some((t0.min(lp), along(t0), true));
    }
    let t = if sign > 0.0 {
        t0
    } else {
        // p reaches distance x at p.birth + x / v_p, q at q.birth + (q0 − x) / v_q.
        let x = if p.speed == q.speed {
            0.5 * (q.birth * p.speed + q0 - p.birth * p.speed)
        } else {
            (q.birth - p.birth + q0 / q.speed) / (1.0 / p.speed + 1.0 / q.speed)
        };
        x.clamp(t0, t1)
    };
    Some((t, along(t), false))
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    /// A ray from `a` towards `b`, born at `birth`, of final length `len` (∞: propagating).
    fn ray(a: DVec2, b: DVec2, birth: f64, len: f64) -> Ray {
        Ray {
            a,
            dir: (b - a).normalize(),
            birth,
            speed: 1.0,
            marked: len,
            end_len: len,
            propagating: len.is_infinite(),
            parent: NONE,
            sibling: NONE,
        }
    }

    #[test]
    fn meetings() {
        let (z, inf) = (DVec2::ZERO, f64::INFINITY);
        let x = |v: f64| DVec2::new(v, 0.0);
        // A crossing, as distances along each from its start.
        let p = ray(z, x(1.0), 0.0, inf);
        let q = ray(DVec2::new(1.5, -1.0), DVec2::new(1.5, 1.0), 0.0, 2.0);
        let (s, t, touch) = meet(&p, &q, 1e-12).expect("they cross");
        assert!(touch && (s - 1.5).abs() < 1e-15 && (t - 1.0).abs() < 1e-15);
        // Beyond an edge's final length: no meeting; exactly at its end: a touch.
        let short = ray(DVec2::new(1.5, -1.0), DVec2::new(1.5, 1.0), 0.0, 0.5);
        assert!(meet(&p, &short, 1e-12).is_none());
        let reach = ray(DVec2::new(1.5, -1.0), DVec2::new(1.5, 1.0), 0.0, 1.0);
        assert_eq!(meet(&p, &reach, 1e-12), Some((1.5, 1.0, true)));
        // Parallel, not collinear: none.
        let above = ray(DVec2::new(0.0, 1.0), DVec2::new(1.0, 1.0), 0.0, inf);
        assert!(meet(&p, &above, 1e-12).is_none());
        // Collinear, head on, born together 4 apart: the tips meet half way.
        let back = ray(x(4.0), x(3.0), 0.0, inf);
        assert_eq!(meet(&p, &back, 1e-12), Some((2.0, 2.0, false)));
        // The same, but the other one was born 1 later: they meet where p has run 2.5.
        let late = ray(x(4.0), x(3.0), 1.0, inf);
        assert_eq!(meet(&p, &late, 1e-12), Some((2.5, 1.5, false)));
        // Head on again, p twice as fast: they meet where p has run 8/3 (at time 8/3 · 1/2).
        let fast = Ray { speed: 2.0, ..p };
        let (s3, t3, _) = meet(&fast, &back, 1e-12).unwrap();
        assert!((s3 - 8.0 / 3.0).abs() < 1e-12 && (t3 - 4.0 / 3.0).abs() < 1e-12);
        // Collinear, the same way: the one behind enters the other's trail at its start.
        let ahead = ray(x(3.0), x(4.0), 0.0, inf);
        assert_eq!(meet(&p, &ahead, 1e-12), Some((3.0, 0.0, false)));
        // Collinear end to end: a touch.
        let unit = ray(z, x(1.0), 0.0, 1.0);
        assert_eq!(
            meet(&unit, &ray(x(1.0), x(2.0), 0.0, 1.0), 1e-12),
            Some((1.0, 0.0, true))
        );
        // The order of the two only swaps the distances.
        let (t2, s2, _) = meet(&q, &p, 1e-12).unwrap();
        assert!((s2 - s).abs() < 1e-15 && (t2 - t).abs() < 1e-15);
    }
}
