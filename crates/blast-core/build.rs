//! Prepares the evaluation tables of the Kingery–Bulmash curves (see `src/curves/eval.rs`).
//!
//! Every fit Y(Z) = 10^(Σ C_i·(K0 + K1·log10 Z)^i) is tabulated, exactly as the fit, as one
//! polynomial in Z per *cell*: the cells are the Z intervals on which the leading bits of the
//! `f64` Z are constant (2^GRID_BITS cells per octave), so a cell is found from Z's bits and the
//! position in it, x in [−1, 1), is exact. On each cell the build computes, in double-double
//! arithmetic, the Taylor series of Y in x (the series of log10 Z, composed with the fit's
//! polynomial, then its exponential), and from the series of P_s those of the Rankine–Hugoniot
//! dynamic pressure, particle velocity and density; economises each to its lane pair's number
//! of terms with Chebyshev polynomials, and checks that the economisation costs less than 1e-16
//! relative. A cell that holds a segment joint of a fit gets two polynomials, one on each side
//! of the joint.
//!
//! Only IEEE additions, multiplications and divisions: the tables have the same bits on every
//! build host.

use std::fmt::Write as _;
use std::{env, fs, path::Path};

#[path = "build/dd.rs"]
mod dd;
use dd::Dd;

/// The coefficient tables' segment type (the same fields as in `src/curves/eval.rs`).
struct Segment {
    z_min: f64,
    z_max: f64,
    k0: f64,
    k1: f64,
    c: [f64; MAX_TERMS],
}

struct Fit {
    segments: &'static [Segment],
}

#[path = "src/curves/kb1984.rs"]
#[allow(dead_code)]
mod kb1984;
use kb1984::MAX_TERMS;

/// Cells per octave, as a power of two.
const GRID_BITS: u32 = 4;
/// Polynomial terms of each lane pair (see [`LANES`]): the duration's middle segment is the
/// steepest fit (K1 = 9.3), and q ∝ P_s² for weak shocks doubles the variation of P_s.
const PAIR_TERMS: [usize; 5] = [10, 10, 13, 11, 11];

/// Taylor terms computed before the economisation (the rest is below 1e-25 relative).
const SERIES: usize = 26;
/// The largest economisation error accepted, relative to the cell's centre value.
const MAX_ECONOMISATION_ERROR: f64 = 1e-16;

fn series_mul(a: &[Dd], b: &[Dd]) -> Vec<Dd> {
    let mut r = vec![Dd::ZERO; SERIES];
    for (i, &x) in a.iter().enumerate() {
        for j in 0..SERIES - i {
            r[i + j] = r[i + j].add(x.mul(b[j]));
        }
    }
    r
}

/// Monomial coefficients of the Chebyshev polynomials T_0..T_{SERIES−1} (exact integers).
fn chebyshev() -> Vec<Vec<f64>> {
    let mut t = vec![vec![0.0; SERIES]; SERIES];
    t[0][0] = 1.0;
    t[1][1] = 1.0;
    for n in 2..SERIES {
        for k in 0..SERIES {
            let up = if k > 0 { 2.0 * t[n - 1][k - 1] } else { 0.0 };
            t[n][k] = up - t[n - 2][k];
        }
    }
    t
}

/// The segment of `fit` that covers `z` (the upper one at a joint, the end ones outside).
fn segment(fit: &Fit, z: f64) -> &Segment {
    let n = fit.segments.len();
    fit.segments[..n - 1]
        .iter()
        .find(|s| z < s.z_max)
        .unwrap_or(&fit.segments[n - 1])
}

/// The Taylor series in x of log10(z_c + h·x) on the cell [lo, hi) (x in [−1, 1), z_c and h
/// the cell's centre and half-width), shared by every fit on the cell.
fn log10_series(lo: f64, hi: f64) -> Vec<Dd> {
    let zc = 0.5 * (lo + hi); // Exact: lo and hi have few significant bits.
    let h = 0.5 * (hi - lo);
    assert!(zc - h == lo && zc + h == hi, "cell bounds not exact");
    let rho = Dd::new(h).div(Dd::new(zc));
    // log10(z_c + h·x) = log10 z_c + Σ (−1)^(n+1)·(ρx)^n / (n·ln 10).
    let mut l = vec![Dd::ZERO; SERIES];
    l[0] = Dd::log10(zc);
    let mut p = Dd::ONE;
    for (n, ln) in l.iter_mut().enumerate().skip(1) {
        p = p.mul(rho);
        let term = p.div(dd::LN_10.mul_f64(n as f64));
        *ln = if n % 2 == 1 { term } else { term.neg() };
    }
    l
}

/// The Taylor series in x of Y for segment `seg`, from the cell's series `l` of log10 Z.
fn fit_series(seg: &Segment, l: &[Dd]) -> Vec<Dd> {
    // u = K0 + K1·log10 Z.
    let mut u: Vec<Dd> = l.iter().map(|&x| x.mul_f64(seg.k1)).collect();
    u[0] = u[0].add(Dd::new(seg.k0));
    // ln Y = ln 10 · Σ C_i·u^i.
    let mut acc = vec![Dd::ZERO; SERIES];
    for &c in seg.c.iter().rev() {
        acc = series_mul(&acc, &u);
        acc[0] = acc[0].add(Dd::new(c));
    }
    let lny: Vec<Dd> = acc.iter().map(|&x| x.mul(dd::LN_10)).collect();
    // Y = e^(ln Y_0) · g, g = exp(Σ_{n≥1} ln Y_n x^n): g_n = Σ_k (k/n)·lnY_k·g_{n−k}.
    let e0 = lny[0].exp();
    let mut g = vec![Dd::ZERO; SERIES];
    g[0] = Dd::ONE;
    for n in 1..SERIES {
        let mut s = Dd::ZERO;
        for k in 1..=n {
            s = s.add(lny[k].mul(g[n - k]).mul_f64(k as f64));
        }
        g[n] = s.div(Dd::new(n as f64));
    }
    g.iter().map(|&x| x.mul(e0)).collect()
}

/// 1/a as a series (a_0 ≠ 0).
fn series_recip(a: &[Dd]) -> Vec<Dd> {
    let mut b = vec![Dd::ZERO; SERIES];
    b[0] = Dd::ONE.div(a[0]);
    for n in 1..SERIES {
        let mut s = Dd::ZERO;
        for k in 1..=n {
            s = s.add(a[k].mul(b[n - k]));
        }
        b[n] = s.neg().mul(b[0]);
    }
    b
}

/// √a as a series (a_0 > 0).
fn series_sqrt(a: &[Dd]) -> Vec<Dd> {
    let mut s = vec![Dd::ZERO; SERIES];
    s[0] = a[0].sqrt();
    let two_s0 = s[0].mul_f64(2.0);
    for n in 1..SERIES {
        let mut t = a[n];
        for k in 1..n {
            t = t.sub(s[k].mul(s[n - k]));
        }
        s[n] = t.div(two_s0);
    }
    s
}

fn series_affine(a: &[Dd], scale: Dd, offset: Dd) -> Vec<Dd> {
    let mut r: Vec<Dd> = a.iter().map(|&x| x.mul(scale)).collect();
    r[0] = r[0].add(offset);
    r
}

/// The Rankine–Hugoniot series (γ = 1.4; the constants of `src/rankine_hugoniot.rs`) from the
/// series of P_s in kPa: dynamic pressure (Pa), particle velocity (m/s), density (kg/m³).
fn rankine_hugoniot_series(ps_kpa: &[Dd]) -> [Vec<Dd>; 3] {
    // Copies (the build script cannot use the crate); the curves test
    // `tabulated_rankine_hugoniot_values_are_within_a_few_ulp_of_the_exact_ones` compares the
    // tables with the crate's own constants, so a change on one side only fails it.
    const AMBIENT_PRESSURE: f64 = 101_325.0;
    const SOUND_SPEED: f64 = 340.29;
    const AMBIENT_DENSITY: f64 = 1.225;
    // p = P_s/P0.
    let p: Vec<Dd> = ps_kpa
        .iter()
        .map(|&x| x.mul_f64(1e3).div(Dd::new(AMBIENT_PRESSURE)))
        .collect();
    let (gm1, two_g) = (Dd::new(0.4), Dd::new(2.8));
    // q = P0·p² / ((γ−1)·p + 2γ).
    let den = series_affine(&p, gm1, two_g);
    let q = series_mul(&series_mul(&p, &p), &series_recip(&den));
    let q: Vec<Dd> = q.iter().map(|&x| x.mul_f64(AMBIENT_PRESSURE)).collect();
    // u = c0·p / (γ·M), M = √(1 + (γ+1)/(2γ)·p).
    let m = series_sqrt(&series_affine(&p, Dd::new(2.4).div(two_g), Dd::ONE));
    let u = series_mul(&p, &series_recip(&m));
    let c = Dd::new(SOUND_SPEED).div(Dd::new(1.4));
    let u: Vec<Dd> = u.iter().map(|&x| x.mul(c)).collect();
    // ρ = ρ0·(2γ + (γ+1)·p) / (2γ + (γ−1)·p).
    let num = series_affine(&p, Dd::new(2.4), two_g);
    let rho = series_mul(&num, &series_recip(&den));
    let rho: Vec<Dd> = rho.iter().map(|&x| x.mul_f64(AMBIENT_DENSITY)).collect();
    [q, u, rho]
}

/// The series economised to `terms` coefficients with Chebyshev polynomials (the top term
/// removed with T_n/2^(n−1), |T_n| ≤ 1 on [−1, 1], repeatedly), rounded, and the error bound
/// relative to c_0.
fn economise(mut y: Vec<Dd>, terms: usize, t: &[Vec<f64>]) -> (Vec<f64>, f64) {
    let mut err = 0.0;
    for n in (terms..SERIES).rev() {
        let coef = y[n].scale2(1 - n as i32);
        for k in 0..=n {
            if t[n][k] != 0.0 {
                y[k] = y[k].sub(coef.mul_f64(t[n][k]));
            }
        }
        err += coef.to_f64().abs();
    }
    let c = y[..terms].iter().map(|&x| x.to_f64()).collect::<Vec<_>>();
    let rel = err / c[0].abs();
    (c, rel)
}

/// One grid: first key, cells (split, below, above) and blocks (one coefficient vector per
/// lane, in [`LANES`] order), and the largest economisation error of each lane.
struct Grid {
    first_key: u64,
    cells: Vec<(f64, usize, usize)>,
    blocks: Vec<Vec<Vec<f64>>>,
    worst: [f64; 10],
}

/// The blocks' lanes, as pairs: (P_s, P_r), (I_s, I_r), (t_a, t_0), (U, ρ), (q, u).
const LANES: [&str; 10] = [
    "P_s", "P_r", "I_s", "I_r", "t_a", "t_0", "U", "rho", "q", "u",
];

/// `fits` in the order P_s, P_r, I_s, I_r, t_a, t_0, U.
fn grid(fits: [&Fit; 7]) -> Grid {
    let t = chebyshev();
    let shift = 52 - GRID_BITS;
    let z_min = fits
        .iter()
        .map(|f| f.segments[0].z_min)
        .fold(f64::INFINITY, f64::min);
    let z_max = fits
        .iter()
        .map(|f| f.segments[f.segments.len() - 1].z_max)
        .fold(0.0, f64::max);
    let first_key = z_min.to_bits() >> shift;
    let last_key = z_max.to_bits() >> shift;
    let mut g = Grid {
        first_key,
        cells: Vec::new(),
        blocks: Vec::new(),
        worst: [0.0; 10],
    };
    for key in first_key..=last_key {
        let lo = f64::from_bits(key << shift);
        let hi = f64::from_bits((key + 1) << shift);
        let mut joints: Vec<f64> = fits
            .iter()
            .flat_map(|f| f.segments[..f.segments.len() - 1].iter().map(|s| s.z_max))
            .filter(|&j| j > lo && j < hi)
            .collect();
        joints.dedup();
        assert!(
            joints.len() <= 1,
            "two segment joints in one cell at Z = {lo}"
        );
        let l = log10_series(lo, hi);
        let mut block = |z_seg: f64| {
            let series = |f: &Fit| {
                let (f0, f1) = (f.segments[0].z_min, f.segments[f.segments.len() - 1].z_max);
                // A cell outside the fit's range (the duration's, below its start) holds zeros.
                (hi > f0 && lo <= f1).then(|| fit_series(segment(f, z_seg), &l))
            };
            let mut s: Vec<Option<Vec<Dd>>> = fits.iter().map(|f| series(f)).collect();
            let ps = s[0].clone().expect("P_s covers the grid");
            let [q, u, rho] = rankine_hugoniot_series(&ps);
            // Block order: ..., U, ρ, q, u.
            s.extend([Some(rho), Some(q), Some(u)]);
            let lanes = s
                .into_iter()
                .enumerate()
                .map(|(lane, y)| {
                    let terms = PAIR_TERMS[lane / 2];
                    let Some(y) = y else { return vec![0.0; terms] };
                    let (c, err) = economise(y, terms, &t);
                    assert!(
                        err <= MAX_ECONOMISATION_ERROR,
                        "{}: economisation error {err:e} at Z = {lo}",
                        LANES[lane]
                    );
                    g.worst[lane] = g.worst[lane].max(err);
                    c
                })
                .collect();
            g.blocks.push(lanes);
            g.blocks.len() - 1
        };
        let below = block(lo);
        match joints.first() {
            Some(&j) => {
                let above = block(j);
                g.cells.push((j, below, above));
            }
            None => g.cells.push((0.0, below, below)),
        }
    }
    g
}

fn f(x: f64) -> String {
    format!("bits({:#018x})", x.to_bits())
}

fn write_grid(out: &mut String, name: &str, g: &Grid) {
    for (lane, w) in LANES.iter().zip(g.worst) {
        writeln!(
            out,
            "// {name}, {lane}: largest economisation error {w:.1e} (relative)"
        )
        .unwrap();
    }
    writeln!(out, "pub(super) static {name}: Grid = Grid {{").unwrap();
    writeln!(out, "    first_key: {:#x},", g.first_key).unwrap();
    writeln!(out, "    cells: &[").unwrap();
    for &(split, below, above) in &g.cells {
        writeln!(
            out,
            "        Cell {{ split: {}, below: {below}, above: {above} }},",
            f(split)
        )
        .unwrap();
    }
    writeln!(out, "    ],\n    blocks: &[").unwrap();
    for lanes in &g.blocks {
        write!(out, "        Block {{").unwrap();
        for (pair, name) in lanes.chunks(2).zip(["a", "b", "c", "d", "e"]) {
            write!(out, " {name}: [").unwrap();
            for (a, b) in pair[0].iter().zip(&pair[1]) {
                write!(out, "[{}, {}],", f(*a), f(*b)).unwrap();
            }
            write!(out, "],").unwrap();
        }
        writeln!(out, " }},").unwrap();
    }
    writeln!(out, "    ],\n}};").unwrap();
}

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=build/dd.rs");
    println!("cargo::rerun-if-changed=src/curves/kb1984.rs");
    use kb1984::*;
    let mut out = String::new();
    writeln!(
        out,
        "// Generated by build.rs: the Kingery–Bulmash fits tabulated per cell.\n"
    )
    .unwrap();
    writeln!(out, "pub(super) const GRID_BITS: u32 = {GRID_BITS};").unwrap();
    for (name, terms) in ["A", "B", "C", "D", "E"].iter().zip(PAIR_TERMS) {
        writeln!(out, "pub(super) const TERMS_{name}: usize = {terms};").unwrap();
    }
    let free_air = grid([
        &FREE_AIR_SIDE_ON_OVERPRESSURE,
        &FREE_AIR_REFLECTED_OVERPRESSURE,
        &FREE_AIR_SIDE_ON_IMPULSE,
        &FREE_AIR_REFLECTED_IMPULSE,
        &FREE_AIR_ARRIVAL_TIME,
        &FREE_AIR_POSITIVE_DURATION,
        &FREE_AIR_SHOCK_VELOCITY,
    ]);
    write_grid(&mut out, "FREE_AIR_GRID", &free_air);
    let surface = grid([
        &SURFACE_SIDE_ON_OVERPRESSURE,
        &SURFACE_REFLECTED_OVERPRESSURE,
        &SURFACE_SIDE_ON_IMPULSE,
        &SURFACE_REFLECTED_IMPULSE,
        &SURFACE_ARRIVAL_TIME,
        &SURFACE_POSITIVE_DURATION,
        &SURFACE_SHOCK_VELOCITY,
    ]);
    write_grid(&mut out, "SURFACE_GRID", &surface);
    let dir = env::var_os("OUT_DIR").expect("OUT_DIR");
    fs::write(Path::new(&dir).join("kb_cells.rs"), out).expect("write kb_cells.rs");
}
