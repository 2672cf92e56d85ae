//! Crack-pattern files: the pattern drawn as PNG and SVG (as in the paper's Figs 9–11: dark
//! cracks on a light pane, each fragment lightly tinted) and written as JSON.
//!
//! `bake fracture`, the scene bake (`<name>-pattern.png`) and the viewer's export all write
//! through [`PatternDrawing`], so the three give the same bytes for the same pattern.
//!
//! # JSON
//!
//! Deterministic: the same pattern gives byte-identical text.
//!
//! ```text
//! {"outline": [[x,y],...],
//!  "fragments": [{"polygon": [[x,y],...], "area": a, "triangles": [[i,j,k],...]}, ...],
//!  "cracks": [[[x0,y0],[x1,y1]], ...],
//!  "stats": {"fragments": n, "edges": n, "rounds": n}}
//! ```
//!
//! Polygons are counter-clockwise in metres; triangles index their own fragment's polygon.
//! Numbers are printed with Rust's shortest round-trip formatting.

use std::fmt::Write as _;

use fracture::{Crack, CrackPattern, Fragment};
use glam::DVec2;

use crate::error::BakeError;

mod draw;

/// A crack pattern with its fragments and their triangles, ready to be written.
#[derive(Clone, Copy, Debug)]
pub struct PatternDrawing<'a> {
    /// The pane's outline, counter-clockwise, m.
    pub outline: &'a [DVec2],
    /// The fragments.
    pub fragments: &'a [Fragment],
    /// Each fragment's triangles (indices into its own polygon), parallel to `fragments`.
    pub triangles: &'a [Vec<[u32; 3]>],
    /// The crack segments.
    pub cracks: &'a [Crack],
    /// Width of the drawn area (the outline's bounding box), m.
    pub width: f64,
    /// Height of the drawn area, m.
    pub height: f64,
    /// Growth rounds, for the JSON's `stats`.
    pub rounds: u32,
}

impl<'a> PatternDrawing<'a> {
    /// The drawing of `pattern` with its `fragments` and their `triangles` (parallel slices).
    pub fn new(
        pattern: &'a CrackPattern,
        fragments: &'a [Fragment],
        triangles: &'a [Vec<[u32; 3]>],
    ) -> Self {
        let (lo, hi) = pattern.outline().bounds();
        Self {
            outline: pattern.outline().points(),
            fragments,
            triangles,
            cracks: pattern.cracks(),
            width: hi.x - lo.x,
            height: hi.y - lo.y,
            rounds: pattern.stats().rounds,
        }
    }

    /// The PNG bytes: 1024 pixels along the longer side, plus a margin.
    ///
    /// # Errors
    /// [`BakeError::Encode`] if the PNG encoder fails.
    pub fn png(&self) -> Result<Vec<u8>, BakeError> {
        draw::png(self).map_err(|e| BakeError::Encode {
            what: "PNG",
            message: e.to_string(),
        })
    }

    /// The SVG text (y up in pane metres, flipped into SVG's y-down frame).
    pub fn svg(&self) -> String {
        draw::svg(self)
    }

    /// The JSON text (see the module docs for its schema).
    pub fn json(&self) -> String {
        let mut s = String::with_capacity(64 * 1024);
        let pt = |s: &mut String, p: DVec2| {
            let _ = write!(s, "[{},{}]", p.x, p.y);
        };
        s.push_str("{\"outline\": [");
        for (i, &p) in self.outline.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            pt(&mut s, p);
        }
        s.push_str("],\n\"fragments\": [");
        for (k, (f, tris)) in self.fragments.iter().zip(self.triangles).enumerate() {
            if k > 0 {
                s.push_str(",\n");
            }
            s.push_str("{\"polygon\": [");
            for (i, &p) in f.polygon.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                pt(&mut s, p);
            }
            let _ = write!(s, "], \"area\": {}, \"triangles\": [", f.area);
            for (i, t) in tris.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "[{},{},{}]", t[0], t[1], t[2]);
            }
            s.push_str("]}");
        }
        s.push_str("],\n\"cracks\": [");
        for (i, c) in self.cracks.iter().enumerate() {
            if i > 0 {
                s.push_str(",\n");
            }
            s.push('[');
            pt(&mut s, c.start);
            s.push(',');
            pt(&mut s, c.end);
            s.push(']');
        }
        let _ = write!(
            s,
            "],\n\"stats\": {{\"fragments\": {}, \"edges\": {}, \"rounds\": {}}}}}\n",
            self.fragments.len(),
            self.cracks.len(),
            self.rounds
        );
        s
    }
}
