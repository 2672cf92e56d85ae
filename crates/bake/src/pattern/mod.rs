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
//!
//! A pattern of a loaded pane ([`PatternDrawing::json_with_load`], `bake fracture --load`)
//! adds `holds` and `arrested` (tips stopped by crack arrest) to `stats` and the pane's stress
//! field:
//!
//! ```text
//!  "stats": {"fragments": n, "edges": n, "rounds": n, "holds": false, "arrested": n},
//!  "stress": {"nx": nx, "ny": ny, "x0": x, "y0": y, "dx": dx, "dy": dy,
//!             "sigma1_mpa": [...], "sigma2_mpa": [...], "angle_deg": [...]}}
//! ```
//!
//! The stress arrays are row-major, `ny` rows of `nx` values; the value at index `j·nx + i` is
//! that at the centre of cell `(i, j)`, which covers `[x0 + i·dx, x0 + (i+1)·dx] ×
//! [y0 + j·dy, y0 + (j+1)·dy]` (metres). `sigma1_mpa ≥ sigma2_mpa` are the principal bending
//! stresses in MPa (tension positive, on the face away from the charge) and `angle_deg` the
//! direction of σ1 in degrees counter-clockwise from +x, in `(−90, 90]`. A pane that holds has
//! no fragments and no cracks.

use std::fmt::Write as _;
use std::time::Duration;

use web_time::Instant;

use fracture::shatter::ShatterError;
use fracture::stress::{StressField, StressGrid};
use fracture::triangulate::Triangulator;
use fracture::{Crack, CrackPattern, FractureParams, Fracturer, Fragment, Outline, SteerParams};
use glam::DVec2;

use crate::error::BakeError;

/// A pattern grown, its fragments found and triangulated: what the pattern files show.
/// `bake fracture` and the viewer's export both start here.
#[derive(Clone, Debug)]
pub struct Grown {
    /// The crack pattern.
    pub pattern: CrackPattern,
    /// Its fragments.
    pub fragments: Vec<Fragment>,
    /// Each fragment's triangles, parallel to `fragments`.
    pub triangles: Vec<Vec<[u32; 3]>>,
    /// Wall time of growth, fragment extraction and triangulation.
    pub timings: [Duration; 3],
}

impl Grown {
    /// Grows `params` in `outline`, extracts the fragments and triangulates them.
    ///
    /// # Errors
    /// [`ShatterError::Fracture`] for a parameter out of range or an origin outside the
    /// outline, [`ShatterError::Triangulation`] naming the fragment that cannot be
    /// triangulated.
    pub fn new(outline: &Outline, params: &FractureParams) -> Result<Self, ShatterError> {
        Self::grow_with(outline, params, None)
    }

    /// As [`Grown::new`], the cracks steered in `field` as `steer` says
    /// ([`Fracturer::grow_steered`]).
    ///
    /// # Errors
    /// As [`Grown::new`], and [`ShatterError::Fracture`] for a field of `steer` out of range.
    pub fn new_steered(
        outline: &Outline,
        params: &FractureParams,
        field: &dyn StressField,
        steer: &SteerParams,
    ) -> Result<Self, ShatterError> {
        Self::grow_with(outline, params, Some((field, steer)))
    }

    fn grow_with(
        outline: &Outline,
        params: &FractureParams,
        steer: Option<(&dyn StressField, &SteerParams)>,
    ) -> Result<Self, ShatterError> {
        let t0 = Instant::now();
        let mut engine = Fracturer::new();
        let pattern = match steer {
            None => engine.grow(outline, params)?,
            Some((field, steer)) => engine.grow_steered(outline, params, field, steer)?,
        };
        let t1 = Instant::now();
        let fragments = match steer {
            None => engine.fragments(&pattern),
            Some((field, steer)) => engine.fragments_steered(&pattern, params, field, steer),
        };
        let t2 = Instant::now();
        let mut triangles = Vec::with_capacity(fragments.len());
        let mut triangulator = Triangulator::new();
        for (fragment, f) in fragments.iter().enumerate() {
            let mut tris = Vec::with_capacity(f.polygon.len().saturating_sub(2));
            triangulator
                .triangulate_into(&f.polygon, &mut tris)
                .map_err(|error| ShatterError::Triangulation { fragment, error })?;
            triangles.push(tris);
        }
        let t3 = Instant::now();
        Ok(Self {
            pattern,
            fragments,
            triangles,
            timings: [t1 - t0, t2 - t1, t3 - t2],
        })
    }

    /// The drawing of the pattern.
    pub fn drawing(&self) -> PatternDrawing<'_> {
        PatternDrawing {
            outline: self.pattern.outline().points(),
            fragments: &self.fragments,
            triangles: &self.triangles,
            cracks: self.pattern.cracks(),
            size: bounds_size(&self.pattern),
            rounds: self.pattern.stats().rounds,
            arrested: self.pattern.stats().arrested,
        }
    }
}

fn bounds_size(pattern: &CrackPattern) -> DVec2 {
    let (lo, hi) = pattern.outline().bounds();
    DVec2::new(hi.x - lo.x, hi.y - lo.y)
}

mod draw;

/// A crack pattern with its fragments and their triangles, ready to be written: from
/// [`Grown::drawing`] or [`PatternDrawing::new`], which check that the triangles fit.
#[derive(Clone, Copy, Debug)]
pub struct PatternDrawing<'a> {
    outline: &'a [DVec2],
    fragments: &'a [Fragment],
    triangles: &'a [Vec<[u32; 3]>],
    cracks: &'a [Crack],
    /// Width and height of the drawn area (the outline's bounding box), m.
    size: DVec2,
    rounds: u32,
    /// Tips arrested in steered growth.
    arrested: usize,
}

impl<'a> PatternDrawing<'a> {
    /// The drawing of `pattern` with its `fragments` and their `triangles` (parallel slices,
    /// each triangle indexing its own fragment's polygon).
    ///
    /// # Errors
    /// [`BakeError::Argument`] when the slices differ in length or a triangle indexes past its
    /// polygon.
    pub fn new(
        pattern: &'a CrackPattern,
        fragments: &'a [Fragment],
        triangles: &'a [Vec<[u32; 3]>],
    ) -> Result<Self, BakeError> {
        if fragments.len() != triangles.len() {
            return Err(BakeError::argument(
                "triangles",
                format!("{} lists", triangles.len()),
                &format!("one list per fragment ({})", fragments.len()),
            ));
        }
        for (k, (f, tris)) in fragments.iter().zip(triangles).enumerate() {
            let n = f.polygon.len();
            if let Some(t) = tris.iter().find(|t| t.iter().any(|&i| i as usize >= n)) {
                return Err(BakeError::argument(
                    &format!("triangles[{k}]"),
                    format!("{t:?}"),
                    &format!("indices below the fragment's {n} vertices"),
                ));
            }
        }
        Ok(Self {
            outline: pattern.outline().points(),
            fragments,
            triangles,
            cracks: pattern.cracks(),
            size: bounds_size(pattern),
            rounds: pattern.stats().rounds,
            arrested: pattern.stats().arrested,
        })
    }

    /// The drawing of a pane that holds: `outline` alone, with no fragments and no cracks.
    pub fn whole(outline: &'a Outline) -> Self {
        let (lo, hi) = outline.bounds();
        Self {
            outline: outline.points(),
            fragments: &[],
            triangles: &[],
            cracks: &[],
            size: hi - lo,
            rounds: 0,
            arrested: 0,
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
        self.json_text(None)
    }

    /// The JSON text of a loaded pane: [`PatternDrawing::json`] with `stats.holds` and the
    /// `stress` object (see the module docs).
    pub fn json_with_load(&self, load: &LoadReport<'_>) -> String {
        self.json_text(Some(load))
    }

    fn json_text(&self, load: Option<&LoadReport<'_>>) -> String {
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
            "],\n\"stats\": {{\"fragments\": {}, \"edges\": {}, \"rounds\": {}",
            self.fragments.len(),
            self.cracks.len(),
            self.rounds
        );
        match load {
            None => s.push_str("}}\n"),
            Some(load) => {
                let g = load.stress;
                let _ = write!(
                    s,
                    ", \"holds\": {}, \"arrested\": {}, \"probability_of_breakage\": {}, \"origins\": {}, \"grid\": {}, \"grid_limited\": {}}},\n\"stress\": ",
                    load.holds,
                    self.arrested,
                    load.probability_of_breakage,
                    load.origins,
                    load.grid,
                    load.grid_limited,
                );
                grid_json(&mut s, g);
                if let Some(b) = load.breaking_stress {
                    s.push_str(",\n\"breaking_stress\": ");
                    grid_json(&mut s, b);
                }
                s.push_str("}\n");
            }
        }
        s
    }
}

/// `g` as a JSON object: `nx`, `ny`, `x0`, `y0`, `dx`, `dy` and the lists `sigma1_mpa`,
/// `sigma2_mpa`, `angle_deg`.
fn grid_json(s: &mut String, g: &StressGrid) {
    let _ = write!(
        s,
        "{{\"nx\": {}, \"ny\": {}, \"x0\": {}, \"y0\": {}, \"dx\": {}, \"dy\": {},",
        g.nx, g.ny, g.x0, g.y0, g.dx, g.dy
    );
    let list = |s: &mut String, name: &str, values: &[f64], unit: f64, last: bool| {
        let _ = write!(s, "\n\"{name}\": [");
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{}", v / unit);
        }
        s.push_str(if last { "]" } else { "]," });
    };
    list(s, "sigma1_mpa", &g.sigma1, 1e6, false);
    list(s, "sigma2_mpa", &g.sigma2, 1e6, false);
    list(s, "angle_deg", &g.angle_deg, 1.0, true);
    s.push('}');
}

/// What a load adds to a pattern's JSON ([`PatternDrawing::json_with_load`]).
#[derive(Clone, Copy, Debug)]
pub struct LoadReport<'a> {
    /// Whether the pane held (then the drawing has no fragments and no cracks).
    pub holds: bool,
    /// The pane's probability of breakage under the load, in `[0, 1]`.
    pub probability_of_breakage: f64,
    /// The crack origins (0 when it holds).
    pub origins: usize,
    /// The grid the pattern grew on (cells along the longer side).
    pub grid: u32,
    /// Whether the grid's largest resolution bound the crack length.
    pub grid_limited: bool,
    /// The pane's stress field, Pa (written in MPa): the face away from the load at its
    /// largest deflection.
    pub stress: &'a StressGrid,
    /// When it breaks, the stress each point breaks under (when the first crack reaches it),
    /// the field the pattern grows in, Pa (written in MPa as `breaking_stress`).
    pub breaking_stress: Option<&'a StressGrid>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grown() -> Grown {
        let outline = Outline::rectangle(1.0, 0.5).unwrap();
        let params = FractureParams {
            crack_length: 0.1,
            origins: vec![DVec2::new(0.5, 0.25)],
            grid_resolution: 256,
            ..FractureParams::DEFAULT
        };
        Grown::new(&outline, &params).unwrap()
    }

    #[test]
    fn the_drawing_of_grown_and_of_new_are_the_same_bytes() {
        let g = grown();
        let d = PatternDrawing::new(&g.pattern, &g.fragments, &g.triangles).unwrap();
        assert_eq!(d.json(), g.drawing().json());
        assert_eq!(d.svg(), g.drawing().svg());
        assert_eq!(d.png().unwrap(), g.drawing().png().unwrap());
        let v: serde_json::Value = serde_json::from_str(&d.json()).unwrap();
        assert_eq!(v["fragments"].as_array().unwrap().len(), g.fragments.len());
    }

    #[test]
    fn the_load_adds_holds_and_the_stress_and_changes_nothing_else() {
        let g = grown();
        let stress = StressGrid {
            nx: 2,
            ny: 1,
            x0: 0.0,
            y0: 0.0,
            dx: 0.5,
            dy: 0.5,
            sigma1: vec![50e6, 1.5e6],
            sigma2: vec![-2e6, 0.0],
            angle_deg: vec![90.0, -45.5],
        };
        let plain = g.drawing().json();
        let loaded = g.drawing().json_with_load(&LoadReport {
            holds: false,
            probability_of_breakage: 0.25,
            origins: 1,
            grid: 256,
            grid_limited: false,
            stress: &stress,
            breaking_stress: None,
        });
        let head = plain.strip_suffix("}}\n").unwrap();
        assert!(loaded.starts_with(head), "the pattern's part differs");
        let v: serde_json::Value = serde_json::from_str(&loaded).unwrap();
        let p: serde_json::Value = serde_json::from_str(&plain).unwrap();
        assert_eq!(v["fragments"], p["fragments"]);
        assert_eq!(v["stats"]["holds"], serde_json::Value::Bool(false));
        assert_eq!(v["stats"]["probability_of_breakage"], 0.25);
        assert_eq!(v["stats"]["origins"], 1);
        assert_eq!(v["stats"]["grid"], 256);
        assert_eq!(v["stats"]["grid_limited"], false);
        assert_eq!(v["stress"]["nx"], 2);
        let floats = |k: &str| -> Vec<f64> {
            let a = v["stress"][k].as_array().unwrap();
            a.iter().map(|x| x.as_f64().unwrap()).collect()
        };
        assert_eq!(floats("sigma1_mpa"), [50.0, 1.5]);
        assert_eq!(floats("sigma2_mpa"), [-2.0, 0.0]);
        assert_eq!(floats("angle_deg"), [90.0, -45.5]);
        // A pane that holds: the outline alone.
        let outline = Outline::rectangle(1.0, 0.5).unwrap();
        let whole = PatternDrawing::whole(&outline);
        let w: serde_json::Value = serde_json::from_str(&whole.json_with_load(&LoadReport {
            holds: true,
            probability_of_breakage: 0.0,
            origins: 0,
            grid: 256,
            grid_limited: false,
            stress: &stress,
            breaking_stress: None,
        }))
        .unwrap();
        assert_eq!(w["fragments"], serde_json::json!([]));
        assert_eq!(w["cracks"], serde_json::json!([]));
        assert_eq!(w["stats"]["holds"], serde_json::Value::Bool(true));
        assert_eq!(w["outline"], p["outline"]);
        assert!(!whole.svg().contains("<polygon fill=\"#"));
        assert_eq!(&whole.png().unwrap()[..4], b"\x89PNG");
    }

    #[test]
    fn triangles_that_do_not_fit_are_an_error_not_a_panic() {
        let g = grown();
        let short = &g.triangles[..g.triangles.len() - 1];
        let e = PatternDrawing::new(&g.pattern, &g.fragments, short).unwrap_err();
        assert!(e.to_string().contains("one list per fragment"), "{e}");
        let mut bad = g.triangles.clone();
        bad[0][0] = [0, 1, 9999];
        let e = PatternDrawing::new(&g.pattern, &g.fragments, &bad).unwrap_err();
        assert!(e.to_string().contains("triangles[0]"), "{e}");
    }
}
