//! The static bending field of a simply supported rectangular plate: Navier's double sine
//! series (Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*, §28–30; see the
//! [module docs](super)).

use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

use glam::DVec2;

use super::{PlaneStress, Principal, StressError, StressField, StressGrid, check_grid, positive};
use crate::math;
use crate::pane::Pane;

/// The most terms of [`SeriesTerms`] along one axis.
pub const MAX_TERMS: usize = 2000;

/// A rectangular plate simply supported on its four edges. Plain data; [`Plate::validate`]
/// checks it, and every computation does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plate {
    /// Side `a` along x, m (finite, > 0).
    pub width: f64,
    /// Side `b` along y, m (finite, > 0).
    pub height: f64,
    /// Thickness `t`, m (finite, > 0).
    pub thickness: f64,
    /// Young's modulus `E`, Pa (finite, > 0).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, in `(−1, 0.5)`; [`Plate::DEFAULT_POISSON_RATIO`] unless set.
    pub poisson_ratio: f64,
}

impl Plate {
    /// ν = 0.3, the value of Roark's and Timoshenko's tables.
    pub const DEFAULT_POISSON_RATIO: f64 = 0.3;

    /// A `width` × `height` × `thickness` plate of modulus `youngs_modulus`, ν = 0.3.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when a value is not finite and > 0.
    pub fn new(
        width: f64,
        height: f64,
        thickness: f64,
        youngs_modulus: f64,
    ) -> Result<Self, StressError> {
        let plate = Self {
            width,
            height,
            thickness,
            youngs_modulus,
            poisson_ratio: Self::DEFAULT_POISSON_RATIO,
        };
        plate.validate()?;
        Ok(plate)
    }

    /// The plate of a [`Pane`]: its sides, thickness and material's E and ν.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when a dimension or E is not finite and > 0, or ν is
    /// outside `(−1, 0.5)`.
    pub fn from_pane(pane: &Pane) -> Result<Self, StressError> {
        let plate = Self {
            width: pane.width,
            height: pane.height,
            thickness: pane.thickness,
            youngs_modulus: pane.material.youngs_modulus,
            poisson_ratio: pane.material.poisson_ratio,
        };
        plate.validate()?;
        Ok(plate)
    }

    /// `Ok(())` when every field is in its range.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] naming the first field that is not.
    pub fn validate(&self) -> Result<(), StressError> {
        positive("width", self.width)?;
        positive("height", self.height)?;
        positive("thickness", self.thickness)?;
        positive("youngs_modulus", self.youngs_modulus)?;
        let nu = self.poisson_ratio;
        if !(nu > -1.0 && nu < 0.5) {
            return Err(StressError::out_of_range(
                "poisson_ratio",
                nu,
                "a ratio in (-1, 0.5)",
            ));
        }
        Ok(())
    }

    /// The flexural rigidity `D = E t³ / (12 (1 − ν²))`, N·m.
    pub fn flexural_rigidity(&self) -> f64 {
        let t = self.thickness;
        self.youngs_modulus * t * t * t / (12.0 * (1.0 - self.poisson_ratio * self.poisson_ratio))
    }

    /// The plate's area `a b`, m².
    pub fn area(&self) -> f64 {
        self.width * self.height
    }

    /// The centre deflection (m) under a uniform pressure of 1 Pa: the Navier series summed
    /// over odd `m, n ≤ 399` (its terms fall like `1/(m n (m² + n²)²)`; the tail is below
    /// 10⁻⁹ of the sum).
    pub fn uniform_centre_compliance(&self) -> f64 {
        let (a, b) = (self.width, self.height);
        let d = self.flexural_rigidity();
        let pi4 = PI * PI * PI * PI;
        let mut w = 0.0;
        for m in (1..=399usize).step_by(2) {
            let sm = if m % 4 == 1 { 1.0 } else { -1.0 };
            let mm = (m * m) as f64 / (a * a);
            for n in (1..=399usize).step_by(2) {
                let sn = if n % 4 == 1 { 1.0 } else { -1.0 };
                let k = mm + (n * n) as f64 / (b * b);
                w += sm * sn * 16.0 / (PI * PI * (m * n) as f64) / (d * pi4 * k * k);
            }
        }
        w
    }

    /// The static stiffness `k` of [`Sdof`](super::Sdof): the resultant of a uniform
    /// pressure over the centre deflection it causes, `A / w_c(1 Pa)`, N/m.
    pub fn uniform_stiffness(&self) -> f64 {
        self.area() / self.uniform_centre_compliance()
    }

    /// The field of `load` (cells over the whole plate) summed to `terms`.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when the plate or `terms` is out of range or a load value
    /// is not finite.
    pub fn solve(
        &self,
        load: &PressureGrid,
        terms: SeriesTerms,
    ) -> Result<PlateStress, StressError> {
        self.validate()?;
        terms.validate()?;
        load.validate()?;
        let (a, b) = (self.width, self.height);
        let (mt, nt) = (terms.m, terms.n);
        let (nx, ny) = (load.nx, load.ny);
        // Cell integrals of the sines along each axis: sx[m·nx + i] = ∫ sin(mπx/a) over cell i.
        let sx = cell_sine_integrals(a, nx, mt);
        let sy = cell_sine_integrals(b, ny, nt);
        // r[m·ny + j] = Σ_i q_ij sx[m, i], then q_mn = 4/(ab) Σ_j r[m, j] sy[n, j].
        let mut r = vec![0.0; mt * ny];
        for j in 0..ny {
            let row = &load.pressure[j * nx..(j + 1) * nx];
            for m in 0..mt {
                let s = &sx[m * nx..(m + 1) * nx];
                r[m * ny + j] = row.iter().zip(s).map(|(q, s)| q * s).sum();
            }
        }
        let d = self.flexural_rigidity();
        let nu = self.poisson_ratio;
        let t = self.thickness;
        let face = 6.0 * d / (t * t);
        let len = mt * nt;
        let (mut w, mut cx, mut cy, mut cxy) = (
            Vec::with_capacity(len),
            Vec::with_capacity(len),
            Vec::with_capacity(len),
            Vec::with_capacity(len),
        );
        for m in 0..mt {
            let km = (m + 1) as f64 * PI / a;
            let rm = &r[m * ny..(m + 1) * ny];
            for n in 0..nt {
                let kn = (n + 1) as f64 * PI / b;
                let s = &sy[n * ny..(n + 1) * ny];
                let qmn = 4.0 / (a * b) * rm.iter().zip(s).map(|(r, s)| r * s).sum::<f64>();
                let k2 = km * km + kn * kn;
                // W_mn = q_mn / (D π⁴ (m²/a² + n²/b²)²) = q_mn / (D (k_m² + k_n²)²).
                let wmn = qmn / (d * k2 * k2);
                w.push(wmn);
                cx.push(face * wmn * (km * km + nu * kn * kn));
                cy.push(face * wmn * (kn * kn + nu * km * km));
                cxy.push(-face * (1.0 - nu) * wmn * km * kn);
            }
        }
        Ok(PlateStress {
            plate: *self,
            terms,
            w,
            cx,
            cy,
            cxy,
        })
    }
}

/// `out[m·n_cells + i] = ∫ sin((m+1)πx/len) dx` over cell `i` of `n_cells` equal cells of
/// `[0, len]`, in the product form `(2 len/(kπ)) sin(kπ x_c/len) sin(kπ h/(2 len))`, which has
/// no cancellation for narrow cells.
fn cell_sine_integrals(len: f64, n_cells: usize, terms: usize) -> Vec<f64> {
    let h = len / n_cells as f64;
    let mut out = Vec::with_capacity(terms * n_cells);
    for m in 1..=terms {
        let k = m as f64 * PI / len;
        let half = 2.0 / k * math::sin(0.5 * k * h);
        for i in 0..n_cells {
            let xc = (i as f64 + 0.5) * h;
            out.push(half * math::sin(k * xc));
        }
    }
    out
}

/// How many terms of the double series: `m = 1 ..= m`, `n = 1 ..= n` (odd and even).
///
/// The centre stress of a uniform load converges like the square of the inverse term count;
/// moments near a concentrated load converge like its inverse, so a load with sharp features
/// of width `w` needs terms well past `a / w` (the default, 101 each way, resolves cells down
/// to about a fiftieth of a side). Work is `O(m·n)` per point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeriesTerms {
    /// Terms along x, in `1..=`[`MAX_TERMS`].
    pub m: usize,
    /// Terms along y, in `1..=`[`MAX_TERMS`].
    pub n: usize,
}

impl SeriesTerms {
    /// 101 terms each way.
    pub const DEFAULT: Self = Self { m: 101, n: 101 };

    /// `Ok(())` when both counts are in `1..=`[`MAX_TERMS`].
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] naming the count that is not.
    pub fn validate(&self) -> Result<(), StressError> {
        for (name, v) in [("terms_m", self.m), ("terms_n", self.n)] {
            if !(1..=MAX_TERMS).contains(&v) {
                return Err(StressError::out_of_range(
                    name,
                    v as f64,
                    "terms in 1..=2000",
                ));
            }
        }
        Ok(())
    }
}

impl Default for SeriesTerms {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A pressure distribution over a plate: one value per cell of an `nx × ny` grid covering the
/// plate, row-major (ny rows of nx, row 0 at y = 0), constant over each cell, Pa. A pressure
/// pushes the plate towards the face whose stresses are reported (positive pressure, tension
/// there at the centre).
#[derive(Debug, Clone, PartialEq)]
pub struct PressureGrid {
    nx: usize,
    ny: usize,
    pressure: Vec<f64>,
}

impl PressureGrid {
    /// A grid from its values.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] for a grid size outside
    /// `1..=`[`MAX_GRID_SIDE`](super::MAX_GRID_SIDE) (or over
    /// [`MAX_GRID_CELLS`](super::MAX_GRID_CELLS)) or a value that is not finite;
    /// [`StressError::Length`] when `pressure` does not have `nx·ny` values.
    pub fn new(nx: usize, ny: usize, pressure: Vec<f64>) -> Result<Self, StressError> {
        check_grid(nx, ny)?;
        if pressure.len() != nx * ny {
            return Err(StressError::Length {
                name: "pressure",
                expected: nx * ny,
                got: pressure.len(),
            });
        }
        let grid = Self { nx, ny, pressure };
        grid.validate()?;
        Ok(grid)
    }

    /// A uniform pressure (one cell).
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] when `pressure` is not finite.
    pub fn uniform(pressure: f64) -> Result<Self, StressError> {
        Self::new(1, 1, vec![pressure])
    }

    /// A grid of `nx × ny` cells over `plate`, each cell's value `f(centre)`.
    ///
    /// # Errors
    ///
    /// As [`PressureGrid::new`], and when the plate's sides are not finite and > 0.
    pub fn from_fn(
        plate: &Plate,
        nx: usize,
        ny: usize,
        mut f: impl FnMut(DVec2) -> f64,
    ) -> Result<Self, StressError> {
        check_grid(nx, ny)?;
        positive("width", plate.width)?;
        positive("height", plate.height)?;
        let (dx, dy) = (plate.width / nx as f64, plate.height / ny as f64);
        let mut pressure = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                pressure.push(f(DVec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy)));
            }
        }
        Self::new(nx, ny, pressure)
    }

    /// Cells along x.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Cells along y.
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// The values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.pressure
    }

    /// The mean pressure over the plate (the resultant over the area), Pa.
    pub fn mean(&self) -> f64 {
        self.pressure.iter().sum::<f64>() / self.pressure.len() as f64
    }

    fn validate(&self) -> Result<(), StressError> {
        for &p in &self.pressure {
            if !p.is_finite() {
                return Err(StressError::out_of_range(
                    "pressure",
                    p,
                    "a finite pressure in Pa",
                ));
            }
        }
        Ok(())
    }
}

/// The Navier solution of a [`Plate`] under a [`PressureGrid`]: deflection and stresses
/// anywhere on the plate ([`Plate::solve`]).
///
/// Stresses are those of the face away from the load, `σ = 6 M / t²`, tension positive.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateStress {
    plate: Plate,
    terms: SeriesTerms,
    /// `W_mn` at `m·n_terms + n` (indices from 0 for m = 1, n = 1).
    w: Vec<f64>,
    /// σ_xx coefficient of `sin sin`: `(6D/t²) W (k_m² + ν k_n²)`.
    cx: Vec<f64>,
    /// σ_yy coefficient of `sin sin`: `(6D/t²) W (k_n² + ν k_m²)`.
    cy: Vec<f64>,
    /// τ_xy coefficient of `cos cos`: `−(6D/t²)(1 − ν) W k_m k_n`.
    cxy: Vec<f64>,
}

impl PlateStress {
    /// The plate.
    pub fn plate(&self) -> &Plate {
        &self.plate
    }

    /// The series' term counts.
    pub fn terms(&self) -> SeriesTerms {
        self.terms
    }

    /// This field with every deflection and stress multiplied by `factor` (a dynamic load
    /// factor).
    pub fn scaled(&self, factor: f64) -> Self {
        let s = |v: &[f64]| v.iter().map(|c| c * factor).collect::<Vec<_>>();
        Self {
            plate: self.plate,
            terms: self.terms,
            w: s(&self.w),
            cx: s(&self.cx),
            cy: s(&self.cy),
            cxy: s(&self.cxy),
        }
    }

    /// `sin(kπu/len)` and `cos(kπu/len)` for `k = 1 ..= terms`.
    fn trig(u: f64, len: f64, terms: usize) -> (Vec<f64>, Vec<f64>) {
        let mut s = Vec::with_capacity(terms);
        let mut c = Vec::with_capacity(terms);
        for k in 1..=terms {
            let th = k as f64 * PI * u / len;
            s.push(math::sin(th));
            c.push(math::cos(th));
        }
        (s, c)
    }

    /// The deflection at `p` (m, along the load).
    pub fn deflection(&self, p: DVec2) -> f64 {
        let (sx, _) = Self::trig(p.x, self.plate.width, self.terms.m);
        let (sy, _) = Self::trig(p.y, self.plate.height, self.terms.n);
        double_sum(&self.w, &sx, &sy)
    }

    /// The stress tensor at `p` on the face away from the load, Pa.
    pub fn stress(&self, p: DVec2) -> PlaneStress {
        let (sx, cx) = Self::trig(p.x, self.plate.width, self.terms.m);
        let (sy, cy) = Self::trig(p.y, self.plate.height, self.terms.n);
        PlaneStress {
            xx: double_sum(&self.cx, &sx, &sy),
            yy: double_sum(&self.cy, &sx, &sy),
            xy: double_sum(&self.cxy, &cx, &cy),
        }
    }

    /// The principal stresses at the centres of an `nx × ny` grid of cells covering the plate
    /// (`x0 = y0 = 0`, `dx = a/nx`, `dy = b/ny`), by separable sums.
    ///
    /// # Errors
    ///
    /// [`StressError::OutOfRange`] for a grid size outside
    /// `1..=`[`MAX_GRID_SIDE`](super::MAX_GRID_SIDE) or over
    /// [`MAX_GRID_CELLS`](super::MAX_GRID_CELLS).
    pub fn grid(&self, nx: usize, ny: usize) -> Result<StressGrid, StressError> {
        let (a, b) = (self.plate.width, self.plate.height);
        let cell = DVec2::new(a / nx.max(1) as f64, b / ny.max(1) as f64);
        let mut grid = StressGrid::empty(nx, ny, DVec2::ZERO, cell)?;
        let (mt, nt) = (self.terms.m, self.terms.n);
        // Per-axis tables, [k·n_cells + i].
        let table = |len: f64, cells: usize, terms: usize, h: f64| {
            let mut s = Vec::with_capacity(terms * cells);
            let mut c = Vec::with_capacity(terms * cells);
            for k in 1..=terms {
                for i in 0..cells {
                    let th = k as f64 * PI * (i as f64 + 0.5) * h / len;
                    s.push(math::sin(th));
                    c.push(math::cos(th));
                }
            }
            (s, c)
        };
        let (sxt, cxt) = table(a, nx, mt, cell.x);
        let (syt, cyt) = table(b, ny, nt, cell.y);
        let mut tx = vec![0.0; mt];
        let mut ty = vec![0.0; mt];
        let mut txy = vec![0.0; mt];
        for j in 0..ny {
            for m in 0..mt {
                let row = m * nt..(m + 1) * nt;
                let (mut ax, mut ay, mut axy) = (0.0, 0.0, 0.0);
                for (n, k) in row.enumerate() {
                    let (s, c) = (syt[n * ny + j], cyt[n * ny + j]);
                    ax += self.cx[k] * s;
                    ay += self.cy[k] * s;
                    axy += self.cxy[k] * c;
                }
                tx[m] = ax;
                ty[m] = ay;
                txy[m] = axy;
            }
            for i in 0..nx {
                let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
                for m in 0..mt {
                    let (s, c) = (sxt[m * nx + i], cxt[m * nx + i]);
                    xx += tx[m] * s;
                    yy += ty[m] * s;
                    xy += txy[m] * c;
                }
                grid.push(PlaneStress { xx, yy, xy }.principal());
            }
        }
        Ok(grid)
    }
}

/// `Σ_m Σ_n coef[m·N + n] u[m] v[n]`.
fn double_sum(coef: &[f64], u: &[f64], v: &[f64]) -> f64 {
    let nt = v.len();
    u.iter()
        .enumerate()
        .map(|(m, um)| {
            let row = &coef[m * nt..(m + 1) * nt];
            um * row.iter().zip(v).map(|(c, vn)| c * vn).sum::<f64>()
        })
        .sum()
}

impl StressField for PlateStress {
    fn principal(&self, p: DVec2) -> Principal {
        self.stress(p).principal()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pane::PLATE_BETA;
    use alloc::string::ToString;
    use core::f64::consts::FRAC_PI_4;

    fn plate(a: f64, b: f64) -> Plate {
        Plate::new(a, b, 0.01, 70e9).unwrap()
    }

    #[test]
    fn uniform_load_centre_stress_matches_roark_table_11_4_case_1a() {
        let q = 1000.0;
        let load = PressureGrid::uniform(q).unwrap();
        for &(ratio, beta) in &PLATE_BETA[..6] {
            let b = 0.8;
            // Long side along x, and again along y: the same β.
            for (w, h) in [(ratio * b, b), (b, ratio * b)] {
                let p = plate(w, h);
                let s = p.solve(&load, SeriesTerms::DEFAULT).unwrap();
                let c = s.principal(DVec2::new(0.5 * w, 0.5 * h));
                let computed = c.sigma1 * p.thickness * p.thickness / (q * b * b);
                // Within 0.2 % (the table has four digits; Roark's own values are rounded).
                assert!(
                    (computed / beta - 1.0).abs() < 0.002,
                    "a/b = {ratio}: β = {computed}, table {beta}"
                );
                // σ1 spans the short side.
                let across_short = if w >= h {
                    core::f64::consts::FRAC_PI_2
                } else {
                    0.0
                };
                if ratio > 1.0 {
                    assert!(
                        math::sin(c.angle_deg.to_radians() - across_short).abs() < 1e-9,
                        "{}",
                        c.angle_deg.to_radians()
                    );
                }
            }
        }
    }

    #[test]
    fn square_plate_deflection_and_corner_twist_match_timoshenko_table_8() {
        // T-WK §30 Table 8, b/a = 1, ν = 0.3: w_max = 0.00406 q a⁴ / D; corner reaction
        // R = 0.065 q a² = 2 M_xy at the corner.
        let p = plate(1.0, 1.0);
        let d = p.flexural_rigidity();
        let q = 1.0;
        let s = p
            .solve(&PressureGrid::uniform(q).unwrap(), SeriesTerms::DEFAULT)
            .unwrap();
        let wc = s.deflection(DVec2::splat(0.5));
        assert!((wc * d / q / 0.00406 - 1.0).abs() < 0.005, "{}", wc * d);
        assert!((p.uniform_centre_compliance() * d / 0.00406 - 1.0).abs() < 0.005);
        let corner = s.stress(DVec2::ZERO);
        let mxy = corner.xy * p.thickness * p.thickness / 6.0;
        assert!((2.0 * mxy.abs() / 0.065 - 1.0).abs() < 0.015, "{mxy}");
    }

    #[test]
    fn normal_stresses_vanish_on_the_simply_supported_edges() {
        let p = plate(1.2, 0.8);
        // A lopsided load, so that nothing is zero by symmetry.
        let load = PressureGrid::from_fn(&p, 12, 8, |c| 1000.0 + 3000.0 * c.x * c.y).unwrap();
        let s = p.solve(&load, SeriesTerms::DEFAULT).unwrap();
        let peak = s.grid(24, 16).unwrap().max_sigma1().unwrap().0;
        assert!(peak > 0.0);
        for k in 0..=10 {
            let u = f64::from(k) / 10.0;
            for e in [
                DVec2::new(0.0, 0.8 * u),
                DVec2::new(1.2, 0.8 * u),
                DVec2::new(1.2 * u, 0.0),
                DVec2::new(1.2 * u, 0.8),
            ] {
                let t = s.stress(e);
                assert!(
                    t.xx.abs() < 1e-9 * peak && t.yy.abs() < 1e-9 * peak,
                    "{e} {t:?}"
                );
                assert!(s.deflection(e).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn a_symmetric_load_gives_a_mirrored_field() {
        let p = plate(1.0, 0.7);
        // Symmetric about x = 0.5 and y = 0.35, not uniform.
        let load = PressureGrid::from_fn(&p, 20, 14, |c| {
            let (u, v) = (c.x - 0.5, c.y - 0.35);
            2000.0 + 5000.0 * math::exp(-20.0 * (u * u + 2.0 * v * v))
        })
        .unwrap();
        let s = p.solve(&load, SeriesTerms::DEFAULT).unwrap();
        let g = s.grid(20, 14).unwrap();
        let mut sheared = false;
        for j in 0..14 {
            for i in 0..20 {
                let a = g.get(i, j).unwrap();
                for (mi, mj) in [(19 - i, j), (i, 13 - j)] {
                    let m = g.get(mi, mj).unwrap();
                    let scale = 1e-9 * a.sigma1.abs().max(1.0);
                    assert!((a.sigma1 - m.sigma1).abs() < scale);
                    assert!((a.sigma2 - m.sigma2).abs() < scale);
                    // A mirror turns a direction θ into −θ (mod π).
                    let diff = math::sin(a.angle_deg.to_radians() + m.angle_deg.to_radians());
                    assert!(
                        diff.abs() < 1e-6,
                        "({i}, {j}): {} {}",
                        a.angle_deg.to_radians(),
                        m.angle_deg.to_radians()
                    );
                }
                sheared |=
                    a.angle_deg.to_radians().abs() > 0.1 && a.angle_deg.to_radians().abs() < 1.4;
            }
        }
        assert!(sheared, "the mirror test saw only axis-aligned directions");
    }

    #[test]
    fn uniform_square_plate_principal_directions_on_the_diagonal_are_at_45_degrees() {
        let p = plate(1.0, 1.0);
        let s = p
            .solve(&PressureGrid::uniform(1e4).unwrap(), SeriesTerms::DEFAULT)
            .unwrap();
        for k in 1..10 {
            let u = 0.05 * f64::from(k);
            for at in [DVec2::splat(u), DVec2::new(u, 1.0 - u)] {
                let pr = s.principal(at);
                let t = s.stress(at);
                assert!((t.xx - t.yy).abs() < 1e-9 * t.xx.abs());
                assert!(pr.sigma1 - pr.sigma2 > 1e-3 * pr.sigma1.abs());
                assert!(
                    (pr.angle_deg.to_radians().abs() - FRAC_PI_4).abs() < 1e-9,
                    "{at}: {}",
                    pr.angle_deg.to_radians()
                );
            }
        }
        // The centre is isotropic: σ1 = σ2.
        let c = s.principal(DVec2::splat(0.5));
        assert!((c.sigma1 - c.sigma2).abs() < 1e-9 * c.sigma1);
    }

    #[test]
    fn a_concentrated_load_peaks_at_its_cell_with_tangential_sigma1_around_it() {
        let p = plate(1.0, 1.0);
        let n = 41;
        let terms = SeriesTerms { m: 301, n: 301 };
        let hot = |ci: usize, cj: usize| {
            let mut q = vec![0.0; n * n];
            q[cj * n + ci] = 1e6;
            p.solve(&PressureGrid::new(n, n, q).unwrap(), terms)
                .unwrap()
        };
        // An off-centre hot cell (column 14, row 22): the tension peaks there.
        let g = hot(14, 22).grid(n, n).unwrap();
        let (_, i, j) = g.max_sigma1().unwrap();
        assert_eq!((i, j), (14, 22));
        // Around a small loaded patch at the centre the plate is locally axisymmetric (the
        // square's boundary adds a deviator that vanishes at the centre by the 4-fold
        // symmetry and grows like r²): M_t − M_r = P(1 − ν)/(4π) as for a circular plate
        // under a central load (Timoshenko & Woinowsky-Krieger §19), so σ1 is tangential.
        let s = hot(20, 20);
        let centre = DVec2::splat(0.5);
        let force = 1e6 * (1.0 / 41.0) * (1.0 / 41.0);
        let gap = force * 0.7 / (4.0 * PI) * 6.0 / (p.thickness * p.thickness);
        for deg in [10.0_f64, 35.0, 60.0, 100.0, 145.0, 200.0, 250.0, 315.0] {
            let th = deg.to_radians();
            let radial = DVec2::new(math::cos(th), math::sin(th));
            let at = centre + 0.08 * radial;
            let pr = s.principal(at);
            let along = pr.direction().dot(radial).abs();
            // Within 2° of tangential: |cos(angle to radial)| < sin 2°.
            assert!(
                along < 0.0349,
                "at {deg}°: σ1 at {} rad",
                pr.angle_deg.to_radians()
            );
            assert!(
                ((pr.sigma1 - pr.sigma2) / gap - 1.0).abs() < 0.06,
                "at {deg}°: {} vs {gap}",
                pr.sigma1 - pr.sigma2
            );
        }
    }

    #[test]
    fn stress_is_linear_in_the_load_and_the_uniform_load_integrates_exactly() {
        let p = plate(1.5, 1.0);
        // A 1×1 grid and a 7×5 grid of the same uniform value are the same load.
        let one = p
            .solve(&PressureGrid::uniform(500.0).unwrap(), SeriesTerms::DEFAULT)
            .unwrap();
        let many = p
            .solve(
                &PressureGrid::new(7, 5, vec![500.0; 35]).unwrap(),
                SeriesTerms::DEFAULT,
            )
            .unwrap();
        let twice = p
            .solve(
                &PressureGrid::uniform(1000.0).unwrap(),
                SeriesTerms::DEFAULT,
            )
            .unwrap();
        for at in [
            DVec2::new(0.3, 0.2),
            DVec2::new(0.75, 0.5),
            DVec2::new(1.4, 0.9),
        ] {
            let (a, b, c) = (one.stress(at), many.stress(at), twice.stress(at));
            assert!((a.xx - b.xx).abs() < 1e-9 * a.xx.abs());
            assert!((a.xy - b.xy).abs() < 1e-9 * a.xy.abs().max(1.0));
            assert!((2.0 * a.yy - c.yy).abs() < 1e-9 * c.yy.abs());
            assert!((one.scaled(2.0).stress(at).xx - c.xx).abs() < 1e-9 * c.xx.abs());
        }
        // The grid and the point evaluation agree.
        let g = many.grid(6, 4).unwrap();
        let pr = many.principal(g.centre(4, 1));
        assert!((g.get(4, 1).unwrap().sigma1 - pr.sigma1).abs() < 1e-9 * pr.sigma1.abs());
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let e = Plate::new(1.0, -1.0, 0.01, 70e9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid height -1: expected a finite value > 0"
        );
        let bad_nu = Plate {
            poisson_ratio: 0.5,
            ..plate(1.0, 1.0)
        };
        assert!(matches!(
            bad_nu.validate(),
            Err(StressError::OutOfRange {
                name: "poisson_ratio",
                ..
            })
        ));
        let load = PressureGrid::uniform(1.0).unwrap();
        assert!(bad_nu.solve(&load, SeriesTerms::DEFAULT).is_err());
        assert!(
            plate(1.0, 1.0)
                .solve(&load, SeriesTerms { m: 0, n: 5 })
                .is_err()
        );
        assert!(matches!(
            PressureGrid::new(2, 2, vec![1.0; 3]),
            Err(StressError::Length {
                expected: 4,
                got: 3,
                ..
            })
        ));
        assert!(PressureGrid::uniform(f64::INFINITY).is_err());
        assert!(PressureGrid::new(5000, 1, vec![0.0; 5000]).is_err());
        let s = plate(1.0, 1.0).solve(&load, SeriesTerms::DEFAULT).unwrap();
        assert!(s.grid(0, 4).is_err());
    }
}
