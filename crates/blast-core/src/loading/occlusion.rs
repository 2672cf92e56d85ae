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
    /// than the one in slot `own`; `poses` holds every live body's pose by slot.
    pub(super) fn occluded(&self, own: usize, point: DVec3, poses: &[Pose]) -> bool {
        let origin = self.charge.position;
        self.slots.iter().enumerate().any(|(i, slot)| {
            if i == own {
                return false;
            }
            let Some(occ) = slot.body.as_ref().and_then(|b| b.occluder.as_ref()) else {
                return false;
            };
            let inv = poses[i].rotation.inverse();
            let o = inv * (origin - poses[i].position);
            let e = inv * (point - poses[i].position);
            segment_hits(o, e - o, occ)
        })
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
