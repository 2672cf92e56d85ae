//! Fragments: the faces of the planar arrangement of crack edges and outline.
//!
//! The growth already knows every intersection exactly: an edge that hits another ends on a
//! vertex it shares with the hit edge (a split point of that edge), and crack edges never
//! cross. So the arrangement is built without any intersection search:
//!
//! 1. every edge (outline sides included) is cut at its split points, sorted by distance from
//!    its start; split points closer than the snap tolerance (10⁻⁷ of a 2048th of the outline's
//!    longer side) are merged;
//! 2. vertices of degree one are pruned, repeatedly: crack branches that end without closing a
//!    face stay in [`CrackPattern::cracks`] but split no fragment;
//! 3. the half-edges leaving each vertex are sorted counter-clockwise (by a pseudo-angle, no
//!    trigonometry) and faces are traced with the next-counter-clockwise rule
//!    (`next(u→v)` = the half-edge after `v→u` clockwise around `v`), which keeps each face
//!    on the left;
//! 4. faces with positive signed area are the fragments (counter-clockwise simple polygons);
//!    the one negative face is the outside of the outline.
//!
//! A fragment's [`round`](Fragment::round) is the latest creation round among its boundary
//! vertices: the round in which its outline closed, so a viewer can animate fragments appearing.

use alloc::vec::Vec;

use glam::DVec2;

use crate::geom::pseudo_angle;
use crate::outline::signed_area;
use crate::pattern::CrackPattern;

/// One fragment: a face of the crack arrangement.
#[derive(Debug, Clone, PartialEq)]
pub struct Fragment {
    /// The boundary, counter-clockwise, in metres. It includes every arrangement vertex on the
    /// boundary (T-junctions too), so neighbouring fragments share their vertices exactly.
    pub polygon: Vec<DVec2>,
    /// The area in m² (positive).
    pub area: f64,
    /// The growth round in which the fragment's boundary closed.
    pub round: u32,
}

/// Scratch buffers of the face extraction, kept by [`Fracturer`](crate::Fracturer).
#[derive(Debug, Default)]
pub(crate) struct FaceScratch {
    splits: Vec<(u32, f64, u32)>,
    root: Vec<u32>,
    segs: Vec<[u32; 2]>,
    degree: Vec<u32>,
    offsets: Vec<u32>,
    incident: Vec<u32>,
    live: Vec<bool>,
    stack: Vec<u32>,
    /// Half-edges sorted around their origin, vertex by vertex: (origin, pseudo-angle,
    /// half-edge id).
    around: Vec<(u32, f64, u32)>,
    /// Where each vertex's run in `around` starts (one more entry at the end).
    run_start: Vec<u32>,
    /// Position of each half-edge in `around`.
    pos: Vec<u32>,
    visited: Vec<bool>,
    ring: Vec<u32>,
    /// Bucket counts for [`bucket_by`].
    counts: Vec<u32>,
    /// The unsorted segments' buffer, swapped with `segs`, kept for its allocation.
    spare: Vec<[u32; 2]>,
}

/// Fills `out` with `items` ordered by `key` (below `n_keys`), then by `order` within a key:
/// a counting sort by key and an insertion sort of each key's (few) items.
fn bucket_by<T: Copy>(
    out: &mut Vec<T>,
    counts: &mut Vec<u32>,
    n_keys: usize,
    items: impl Iterator<Item = T> + Clone,
    key: impl Fn(&T) -> u32,
    order: impl Fn(&T, &T) -> core::cmp::Ordering,
) {
    out.clear();
    let Some(first) = items.clone().next() else {
        return;
    };
    // counts[k]: first the start of bucket k, then (as it fills) its end.
    counts.clear();
    counts.resize(n_keys + 1, 0);
    for x in items.clone() {
        counts[key(&x) as usize + 1] += 1;
    }
    for i in 1..=n_keys {
        counts[i] += counts[i - 1];
    }
    out.resize(counts[n_keys] as usize, first);
    for x in items {
        let k = key(&x) as usize;
        out[counts[k] as usize] = x;
        counts[k] += 1;
    }
    let mut lo = 0;
    for &hi in &counts[..n_keys] {
        let bucket = &mut out[lo..hi as usize];
        for i in 1..bucket.len() {
            let x = bucket[i];
            let mut j = i;
            while j > 0 && order(&bucket[j - 1], &x).is_gt() {
                bucket[j] = bucket[j - 1];
                j -= 1;
            }
            bucket[j] = x;
        }
        lo = hi as usize;
    }
}

impl CrackPattern {
    /// The fragments: faces of the arrangement of cracks and outline (see the
    /// [module docs](crate::arrangement)).
    ///
    /// Allocates fresh scratch buffers; [`Fracturer::fragments`](crate::Fracturer::fragments)
    /// reuses an engine's.
    pub fn fragments(&self) -> Vec<Fragment> {
        extract(self, &mut FaceScratch::default())
    }
}

fn find(root: &mut [u32], mut v: u32) -> u32 {
    while root[v as usize] != v {
        let up = root[root[v as usize] as usize];
        root[v as usize] = up;
        v = up;
    }
    v
}

pub(crate) fn extract(p: &CrackPattern, s: &mut FaceScratch) -> Vec<Fragment> {
    let nv = p.vertices.len();
    // 1. Cut edges at their split points.
    // Split points ordered by (edge, distance): bucketed by edge (an edge has a few), then an
    // insertion sort by distance (and vertex, on a tie) within each bucket.
    bucket_by(
        &mut s.splits,
        &mut s.counts,
        p.edges.len(),
        p.splits.iter().map(|x| (x.edge, x.dist, x.v)),
        |x| x.0,
        |a, b| a.1.total_cmp(&b.1).then(a.2.cmp(&b.2)),
    );
    s.root.clear();
    s.root.extend(0..nv as u32);
    s.segs.clear();
    let mut k = 0;
    for (id, e) in p.edges.iter().enumerate() {
        let mut prev = e.start_v;
        let mut prev_d = 0.0;
        while k < s.splits.len() && s.splits[k].0 == id as u32 {
            let (_, d, v) = s.splits[k];
            k += 1;
            if d - prev_d <= p.snap {
                let (a, b) = (find(&mut s.root, prev), find(&mut s.root, v));
                if a != b {
                    s.root[b as usize] = a;
                }
            } else {
                s.segs.push([prev, v]);
                prev = v;
                prev_d = d;
            }
        }
        if e.len - prev_d <= p.snap && prev != e.end_v {
            let (a, b) = (find(&mut s.root, prev), find(&mut s.root, e.end_v));
            if a != b {
                s.root[b as usize] = a;
            }
        } else {
            s.segs.push([prev, e.end_v]);
        }
    }
    for seg in &mut s.segs {
        let a = find(&mut s.root, seg[0]);
        let b = find(&mut s.root, seg[1]);
        *seg = if a < b { [a, b] } else { [b, a] };
    }
    s.segs.retain(|g| g[0] != g[1]);
    // Sorted (by first then second vertex, as `sort_unstable` would) and deduplicated.
    let segs = core::mem::replace(&mut s.segs, core::mem::take(&mut s.spare));
    bucket_by(
        &mut s.segs,
        &mut s.counts,
        nv,
        segs.iter().copied(),
        |g| g[0],
        |a, b| a[1].cmp(&b[1]),
    );
    s.segs.dedup();
    s.spare = segs;
    let ns = s.segs.len();

    // 2. Prune dangling edges.
    s.degree.clear();
    s.degree.resize(nv, 0);
    for g in &s.segs {
        s.degree[g[0] as usize] += 1;
        s.degree[g[1] as usize] += 1;
    }
    s.offsets.clear();
    s.offsets.push(0);
    let mut acc = 0;
    for &d in &s.degree {
        acc += d;
        s.offsets.push(acc);
    }
    s.incident.clear();
    s.incident.resize(acc as usize, 0);
    {
        let mut fill: Vec<u32> = s.offsets[..nv].to_vec();
        for (i, g) in s.segs.iter().enumerate() {
            for &v in g {
                s.incident[fill[v as usize] as usize] = i as u32;
                fill[v as usize] += 1;
            }
        }
    }
    s.live.clear();
    s.live.resize(ns, true);
    s.stack.clear();
    s.stack
        .extend((0..nv as u32).filter(|&v| s.degree[v as usize] == 1));
    while let Some(v) = s.stack.pop() {
        if s.degree[v as usize] != 1 {
            continue;
        }
        let (lo, hi) = (s.offsets[v as usize], s.offsets[v as usize + 1]);
        let Some(&g) = s.incident[lo as usize..hi as usize]
            .iter()
            .find(|&&g| s.live[g as usize])
        else {
            continue;
        };
        s.live[g as usize] = false;
        for &w in &s.segs[g as usize] {
            s.degree[w as usize] -= 1;
            if s.degree[w as usize] == 1 {
                s.stack.push(w);
            }
        }
    }

    // 3. Half-edges (2g: a→b, 2g+1: b→a) sorted counter-clockwise around their origin:
    // vertex by vertex from the incidence lists (a vertex has a handful of edges, so an
    // insertion sort each, not one sort of them all).
    s.around.clear();
    s.run_start.clear();
    for v in 0..nv {
        let (lo, hi) = (s.offsets[v] as usize, s.offsets[v + 1] as usize);
        let start = s.around.len();
        for &g in &s.incident[lo..hi] {
            if !s.live[g as usize] {
                continue;
            }
            let [a, b] = s.segs[g as usize];
            let (h, to) = if a as usize == v {
                (2 * g, b)
            } else {
                (2 * g + 1, a)
            };
            let key = pseudo_angle(p.vertices[to as usize] - p.vertices[v]);
            // Insertion in order of (angle, half-edge id).
            let mut i = s.around.len();
            s.around.push((v as u32, key, h));
            while i > start {
                let prev = s.around[i - 1];
                if prev.1.total_cmp(&key).then(prev.2.cmp(&h)).is_le() {
                    break;
                }
                s.around[i] = prev;
                i -= 1;
            }
            s.around[i] = (v as u32, key, h);
        }
        s.run_start.push(start as u32);
    }
    s.run_start.push(s.around.len() as u32);
    s.pos.clear();
    s.pos.resize(2 * ns, u32::MAX);
    for (i, &(_, _, h)) in s.around.iter().enumerate() {
        s.pos[h as usize] = i as u32;
    }

    // 4. Trace faces.
    s.visited.clear();
    s.visited.resize(2 * ns, false);
    let mut fragments = Vec::new();
    let origin = |seg: &[u32; 2], h: u32| if h & 1 == 0 { seg[0] } else { seg[1] };
    for i in 0..s.around.len() {
        let start = s.around[i].2;
        if s.visited[start as usize] {
            continue;
        }
        s.ring.clear();
        let mut h = start;
        loop {
            s.visited[h as usize] = true;
            let seg = &s.segs[(h >> 1) as usize];
            s.ring.push(origin(seg, h));
            // next(h): around tip(h), the half-edge before twin(h) counter-clockwise.
            let twin = h ^ 1;
            let at = s.pos[twin as usize] as usize;
            let v = s.around[at].0 as usize;
            let (f, n) = (
                s.run_start[v] as usize,
                (s.run_start[v + 1] - s.run_start[v]) as usize,
            );
            let next = f + (at - f + n - 1) % n;
            h = s.around[next].2;
            if h == start {
                break;
            }
            if s.ring.len() > 2 * ns {
                break; // cannot happen for a consistent embedding; never loop forever
            }
        }
        let polygon: Vec<DVec2> = s.ring.iter().map(|&v| p.vertices[v as usize]).collect();
        let area = signed_area(&polygon);
        if area > 0.0 {
            let round = s
                .ring
                .iter()
                .map(|&v| p.vertex_rounds[v as usize])
                .max()
                .unwrap_or(0);
            fragments.push(Fragment {
                polygon,
                area,
                round,
            });
        }
    }
    fragments
}
