//! Helpers shared by the fuzz targets: numbers that reach both ordinary and extreme values.
#![allow(dead_code)]

use arbitrary::Arbitrary;

/// A number from the fuzzer: mostly values a user might type (centimetres to hundreds of
/// metres), sometimes any bit pattern, sometimes one of the edge cases (NaN, ±inf, ±0, the
/// largest and smallest finite numbers, subnormals).
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Num {
    /// `i / 100`: −327.68 to 327.67 in steps of 0.01.
    Centi(i16),
    /// `i / 10^6`: fine values around zero.
    Micro(i32),
    /// Any `f64` bit pattern.
    Raw(f64),
    /// One of [`SPECIAL`].
    Special(u8),
}

/// The edge cases of `f64`.
pub const SPECIAL: [f64; 14] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    1e-300,
    1e300,
    f64::EPSILON,
    1.0,
    -1.0,
];

impl Num {
    /// The value.
    pub fn get(self) -> f64 {
        match self {
            Self::Centi(i) => f64::from(i) / 100.0,
            Self::Micro(i) => f64::from(i) * 1e-6,
            Self::Raw(x) => x,
            Self::Special(k) => SPECIAL[usize::from(k) % SPECIAL.len()],
        }
    }
}

/// Three numbers.
pub fn vec3(v: [Num; 3]) -> [f64; 3] {
    v.map(Num::get)
}

/// Standard base64 with padding (for glTF `data:` URIs).
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k)) as usize & 63] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}
