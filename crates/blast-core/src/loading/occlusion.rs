//! Occlusion, a heuristic (the paper defers it to Neff's thesis): is the line of sight from the
//! charge to a struck panel blocked by another body's mesh? See the [module docs](super).

use alloc::vec::Vec;

use glam::DVec3;

use super::BlastLoader;
use crate::body::Pose;
use crate::mesh::Mesh;

/// A body's triangles and their bounding box, body-local, m.
#[derive(Clone, Debug)]
pub(super) struct Occluder {
    triangles: Vec<[DVec3; 3]>,
    lo: DVec3,
    hi: DVec3,
}

impl Occluder {
    pub(super) fn from_mesh(mesh: &Mesh) -> Self {
        let (lo, hi) = mesh.aabb();
        Self {
            triangles: (0..mesh.triangles().len())
                .map(|i| mesh.corners(i))
                .collect(),
            lo,
            hi,
        }
    }
}

impl BlastLoader {
    /// True when the segment from the charge to `point` crosses a triangle of a live body other
    /// than the one in slot `own`; `poses` holds every live body's pose by slot. With `grid`
    /// (built for these poses) only the bodies whose boxes the segment passes are tested; the
    /// answer is the same.
    pub(super) fn occluded(
        &self,
        own: usize,
        point: DVec3,
        poses: &[Pose],
        grid: Option<&ShadowGrid>,
    ) -> bool {
        let origin = self.charge.position;
        let test = |i: usize| {
            if i == own {
                return false;
            }
            let Some(occ) = self.slots[i]
                .body
                .as_ref()
                .and_then(|b| b.occluder.as_ref())
            else {
                return false;
            };
            let inv = poses[i].rotation.inverse();
            let o = inv * (origin - poses[i].position);
            let e = inv * (point - poses[i].position);
            segment_hits(o, e - o, occ)
        };
        match grid {
            Some(g) => g.any_along(origin, point, |i| test(i as usize)),
            None => (0..self.slots.len()).any(test),
        }
    }

    /// A grid of the occluding bodies' world boxes at `poses`, worth building when many panels
    /// are struck at once among many bodies; `extra` are points the segments end at.
    pub(super) fn shadow_grid(&self, poses: &[Pose], extra: &[DVec3]) -> ShadowGrid {
        let boxes: Vec<(u32, DVec3, DVec3)> = self
            .slots
            .iter()
            .enumerate()
            .filter_map(|(i, slot)| {
                let occ = slot.body.as_ref()?.occluder.as_ref()?;
                let (lo, hi) = world_box(occ, &poses[i]);
                Some((i as u32, lo, hi))
            })
            .collect();
        ShadowGrid::new(&boxes, self.charge.position, extra)
    }
}

/// An occluder's local box, moved by `pose`, as a world box, widened by a micrometre per metre
/// of its size (plus a micrometre) so that rounding in the grid walk cannot miss it.
fn world_box(occ: &Occluder, pose: &Pose) -> (DVec3, DVec3) {
    let centre = pose.transform_point(0.5 * (occ.lo + occ.hi));
    let half = 0.5 * (occ.hi - occ.lo);
    // The rotated box's half extents: |R| half.
    let m = glam::DMat3::from_quat(pose.rotation);
    let ext = DVec3::new(
        m.row(0).abs().dot(half),
        m.row(1).abs().dot(half),
        m.row(2).abs().dot(half),
    );
    let margin = DVec3::splat(1e-6 * (1.0 + ext.max_element()));
    (centre - ext - margin, centre + ext + margin)
}

/// A uniform grid over the occluders' world boxes: each cell lists the bodies whose box
/// overlaps it. A segment walks the cells it passes (Amanatides–Woo) and tests their bodies.
#[derive(Clone, Debug)]
pub(super) struct ShadowGrid {
    lo: DVec3,
    cell: DVec3,
    n: [usize; 3],
    /// Cell `c`'s bodies: `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl ShadowGrid {
    /// The grid of `boxes` (slot, world min, world max); the charge and `extra` points are
    /// inside it too.
    fn new(boxes: &[(u32, DVec3, DVec3)], charge: DVec3, extra: &[DVec3]) -> Self {
        let mut lo = charge;
        let mut hi = charge;
        for &(_, a, b) in boxes {
            lo = lo.min(a);
            hi = hi.max(b);
        }
        for &p in extra {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let size = (hi - lo).max(DVec3::splat(1e-3));
        // About two cells per body, at most 128 along an axis, cubical where the extent allows.
        let target = (2 * boxes.len()).max(1) as f64;
        let side = crate::math::cbrt(size.x * size.y * size.z / target);
        let count = |extent: f64| (crate::math::ceil(extent / side) as usize).clamp(1, 128);
        let n = [count(size.x), count(size.y), count(size.z)];
        let cell = size / DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
        let cells = n[0] * n[1] * n[2];
        let index = |p: DVec3| -> [usize; 3] {
            let f = (p - lo) / cell;
            [0, 1, 2].map(|k| (f[k].max(0.0) as usize).min(n[k] - 1))
        };
        let mut start = alloc::vec![0u32; cells + 1];
        let each = |f: &mut dyn FnMut(usize, u32)| {
            for &(slot, a, b) in boxes {
                let (ia, ib) = (index(a), index(b));
                for z in ia[2]..=ib[2] {
                    for y in ia[1]..=ib[1] {
                        for x in ia[0]..=ib[0] {
                            f((z * n[1] + y) * n[0] + x, slot);
                        }
                    }
                }
            }
        };
        each(&mut |c, _| start[c + 1] += 1);
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = alloc::vec![0u32; start[cells] as usize];
        each(&mut |c, slot| {
            items[fill[c] as usize] = slot;
            fill[c] += 1;
        });
        Self {
            lo,
            cell,
            n,
            start,
            items,
        }
    }

    /// Whether `test` is true for a body listed in a cell the segment `a → b` passes (a body
    /// may be tested more than once).
    fn any_along(&self, a: DVec3, b: DVec3, mut test: impl FnMut(u32) -> bool) -> bool {
        let n = self.n;
        let d = b - a;
        // Cell coordinates of the walk, clamped into the grid (both ends are inside it, up to
        // rounding).
        let f = (a - self.lo) / self.cell;
        let mut c = [0, 1, 2].map(|k| (f[k].max(0.0) as usize).min(n[k] - 1));
        let mut step = [0i64; 3];
        let mut t_max = [f64::INFINITY; 3];
        let mut t_delta = [f64::INFINITY; 3];
        for k in 0..3 {
            if d[k] > 0.0 {
                step[k] = 1;
                let next = self.lo[k] + (c[k] + 1) as f64 * self.cell[k];
                t_max[k] = (next - a[k]) / d[k];
                t_delta[k] = self.cell[k] / d[k];
            } else if d[k] < 0.0 {
                step[k] = -1;
                let next = self.lo[k] + c[k] as f64 * self.cell[k];
                t_max[k] = (next - a[k]) / d[k];
                t_delta[k] = -self.cell[k] / d[k];
            }
        }
        loop {
            let cell = (c[2] * n[1] + c[1]) * n[0] + c[0];
            let (s, e) = (self.start[cell] as usize, self.start[cell + 1] as usize);
            if self.items[s..e].iter().any(|&slot| test(slot)) {
                return true;
            }
            let k = if t_max[0] <= t_max[1] && t_max[0] <= t_max[2] {
                0
            } else if t_max[1] <= t_max[2] {
                1
            } else {
                2
            };
            if t_max[k] > 1.0 {
                return false;
            }
            let next = c[k] as i64 + step[k];
            if next < 0 || next >= n[k] as i64 {
                return false;
            }
            c[k] = next as usize;
            t_max[k] += t_delta[k];
        }
    }
}

/// Segment `o + s d`, `s ∈ (0, 1)`, against an occluder (body-local).
fn segment_hits(o: DVec3, d: DVec3, occ: &Occluder) -> bool {
    // Slab test against the bounding box.
    let (mut s0, mut s1) = (0.0f64, 1.0f64);
    for k in 0..3 {
        let (ok, dk, lo, hi) = (o[k], d[k], occ.lo[k], occ.hi[k]);
        if dk == 0.0 {
            if ok < lo || ok > hi {
                return false;
            }
        } else {
            let (mut a, mut b) = ((lo - ok) / dk, (hi - ok) / dk);
            if a > b {
                core::mem::swap(&mut a, &mut b);
            }
            s0 = s0.max(a);
            s1 = s1.min(b);
            if s0 > s1 {
                return false;
            }
        }
    }
    occ.triangles.iter().any(|t| segment_triangle(o, d, t))
}

/// Möller–Trumbore, strictly inside the segment (`1e-9 < s < 1 − 1e-9`).
fn segment_triangle(o: DVec3, d: DVec3, [a, b, c]: &[DVec3; 3]) -> bool {
    let e1 = *b - *a;
    let e2 = *c - *a;
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return false;
    }
    let inv = 1.0 / det;
    let tv = o - *a;
    let u = tv.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = tv.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let s = e2.dot(q) * inv;
    s > 1e-9 && s < 1.0 - 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid finds exactly the segments that the test against every body finds: boxes and
    /// slabs in random poses (some touching, some on grid planes), segments from a charge to
    /// random points, end points inside bodies included.
    #[test]
    fn the_grid_walk_misses_no_occluder() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rand = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let charge = DVec3::new(0.3, 0.0, 12.0);
        for round in 0..4 {
            let mut bodies = Vec::new();
            for k in 0..300 {
                let size = DVec3::new(
                    0.05 + 0.5 * rand(),
                    0.02 + 0.3 * rand(),
                    if k % 3 == 0 {
                        0.006
                    } else {
                        0.1 * rand() + 0.01
                    },
                );
                let occ = Occluder::from_mesh(&Mesh::cuboid(size).unwrap());
                // Some on a lattice (their faces on common planes), the rest anywhere.
                let position = if round % 2 == 0 && k % 2 == 0 {
                    DVec3::new((k % 20) as f64 * 0.25, (k / 20) as f64 * 0.25, 0.0)
                } else {
                    DVec3::new(8.0 * rand() - 2.0, 5.0 * rand(), 3.0 * rand() - 1.0)
                };
                let rotation = if k % 4 == 0 {
                    glam::DQuat::IDENTITY
                } else {
                    glam::DQuat::from_euler(
                        glam::EulerRot::XYZ,
                        6.0 * rand(),
                        6.0 * rand(),
                        6.0 * rand(),
                    )
                };
                bodies.push((occ, Pose { position, rotation }));
            }
            let boxes: Vec<(u32, DVec3, DVec3)> = bodies
                .iter()
                .enumerate()
                .map(|(i, (occ, pose))| {
                    let (lo, hi) = world_box(occ, pose);
                    (i as u32, lo, hi)
                })
                .collect();
            let hits = |i: usize, point: DVec3| {
                let (occ, pose) = &bodies[i];
                let inv = pose.rotation.inverse();
                let o = inv * (charge - pose.position);
                let e = inv * (point - pose.position);
                segment_hits(o, e - o, occ)
            };
            let points: Vec<DVec3> = (0..400)
                .map(|k| {
                    if k % 2 == 0 {
                        // A point on a body's surface region, as a panel centre would be.
                        let (_, pose) = &bodies[k % bodies.len()];
                        pose.position + 0.01 * DVec3::new(rand(), rand(), rand())
                    } else {
                        DVec3::new(8.0 * rand() - 2.0, 5.0 * rand(), 3.0 * rand() - 2.0)
                    }
                })
                .collect();
            let grid = ShadowGrid::new(&boxes, charge, &points);
            let mut shadowed = 0;
            for (k, &p) in points.iter().enumerate() {
                let own = k % bodies.len();
                let brute = (0..bodies.len()).any(|i| i != own && hits(i, p));
                let walked =
                    grid.any_along(charge, p, |i| i as usize != own && hits(i as usize, p));
                assert_eq!(brute, walked, "round {round}, point {k} at {p}");
                shadowed += usize::from(brute);
            }
            // Both answers occur, so the comparison means something.
            assert!(shadowed > 20 && shadowed < points.len() - 20, "{shadowed}");
        }
    }

    #[test]
    fn segment_triangle_hits() {
        let occ = Occluder::from_mesh(&Mesh::cuboid(DVec3::ONE).unwrap());
        assert_eq!(occ.triangles.len(), 12);
        assert!(segment_hits(
            DVec3::new(0.1, 0.2, -5.0),
            DVec3::new(0.0, 0.0, 10.0),
            &occ
        ));
        assert!(!segment_hits(
            DVec3::new(0.1, 0.2, -5.0),
            DVec3::new(0.0, 0.0, 4.0),
            &occ
        ));
        assert!(!segment_hits(
            DVec3::new(2.0, 0.2, -5.0),
            DVec3::new(0.0, 0.0, 10.0),
            &occ
        ));
    }
}
