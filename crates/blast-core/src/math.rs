//! The only place that names `std` or `libm` float functions.
//!
//! Every float operation that is not plain arithmetic goes through here. With the `libm` feature
//! (with or without `std`) the pure-Rust `libm` crate is used, as glam does: its results are the
//! same bits on every platform, so a simulation is reproducible everywhere. With `std` alone the
//! platform's maths library is used (fast, but `exp`, `powf`, `sin`... may differ in the last
//! bit between platforms).
#![allow(dead_code)]

#[cfg(all(feature = "std", not(feature = "libm")))]
mod imp {
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline]
    pub fn cbrt(x: f64) -> f64 {
        x.cbrt()
    }
    #[inline]
    pub fn powf(x: f64, y: f64) -> f64 {
        x.powf(y)
    }
    #[inline]
    pub fn powi(x: f64, n: i32) -> f64 {
        x.powi(n)
    }
    #[inline]
    pub fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline]
    pub fn ln(x: f64) -> f64 {
        x.ln()
    }
    #[inline]
    pub fn log10(x: f64) -> f64 {
        x.log10()
    }
    #[inline]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline]
    pub fn tan(x: f64) -> f64 {
        x.tan()
    }
    #[inline]
    pub fn asin(x: f64) -> f64 {
        x.asin()
    }
    #[inline]
    pub fn acos(x: f64) -> f64 {
        x.acos()
    }
    #[inline]
    pub fn atan(x: f64) -> f64 {
        x.atan()
    }
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub fn floor(x: f64) -> f64 {
        x.floor()
    }
    #[inline]
    pub fn ceil(x: f64) -> f64 {
        x.ceil()
    }
    #[inline]
    pub fn round(x: f64) -> f64 {
        x.round()
    }
    #[inline]
    pub fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
}

#[cfg(feature = "libm")]
mod imp {
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    #[inline]
    pub fn cbrt(x: f64) -> f64 {
        libm::cbrt(x)
    }
    #[inline]
    pub fn powf(x: f64, y: f64) -> f64 {
        libm::pow(x, y)
    }
    #[inline]
    pub fn powi(x: f64, n: i32) -> f64 {
        libm::pow(x, n as f64)
    }
    #[inline]
    pub fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    #[inline]
    pub fn ln(x: f64) -> f64 {
        libm::log(x)
    }
    #[inline]
    pub fn log10(x: f64) -> f64 {
        libm::log10(x)
    }
    #[inline]
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    #[inline]
    pub fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
    #[inline]
    pub fn tan(x: f64) -> f64 {
        libm::tan(x)
    }
    #[inline]
    pub fn asin(x: f64) -> f64 {
        libm::asin(x)
    }
    #[inline]
    pub fn acos(x: f64) -> f64 {
        libm::acos(x)
    }
    #[inline]
    pub fn atan(x: f64) -> f64 {
        libm::atan(x)
    }
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    #[inline]
    pub fn floor(x: f64) -> f64 {
        libm::floor(x)
    }
    #[inline]
    pub fn ceil(x: f64) -> f64 {
        libm::ceil(x)
    }
    #[inline]
    pub fn round(x: f64) -> f64 {
        libm::round(x)
    }
    #[inline]
    pub fn hypot(x: f64, y: f64) -> f64 {
        libm::hypot(x, y)
    }
}

#[cfg(any(feature = "std", feature = "libm"))]
pub use imp::*;

// ---------------------------------------------------------------------------------------------
// Powers and logarithms of ten in plain arithmetic
// ---------------------------------------------------------------------------------------------
//
// The blast curves' out-of-range rules, their inverse and the fast shock-velocity path need
// powers and logarithms of ten (inside the fits' ranges the curves need neither: see
// `curves/eval.rs`). These are written here with `+ − ×` and bit operations only (no
// fused multiply-add, no platform library), so that they give the same bits on every platform
// and with either feature. Both are table-driven in the manner of fdlibm and musl: a table of
// 2^(j/256) or of log10(c_i), and a short Taylor polynomial on a tiny reduced argument. The
// tables are correctly rounded (generated with mpmath at 300 bits; the tests check them against
// the platform's functions).

/// 2^52 + 2^51: adding it to a double of magnitude below 2^51 rounds it to an integer (ties to
/// even), held in the low mantissa bits of the sum.
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// 256/log10(2) (rounded): 10^x = 2^(x·this/256).
const LOG2_10_TIMES_256: f64 = 850.413_592_291_164_7;

/// Bits of 2^(j/256) (correctly rounded), minus `j << 44`, so that adding `k << 44` for
/// k = 256·n + j gives the bits of 2^(k/256) = 2^n·2^(j/256).
#[rustfmt::skip]
const POW2_TABLE_BITS: [u64; 256] = [
    0x3ff0000000000000, 0x3feffb1afa5abcbf, 0x3feff63da9fb3335, 0x3feff168143b0281,
    0x3fefec9a3e778061, 0x3fefe7d42e11bbcc, 0x3fefe315e86e7f85, 0x3fefde5f72f654b1,
    0x3fefd9b0d3158574, 0x3fefd50a0e3c1f89, 0x3fefd06b29ddf6de, 0x3fefcbd42b72a836,
    0x3fefc74518759bc8, 0x3fefc2bdf66607e0, 0x3fefbe3ecac6f383, 0x3fefb9c79b1f3919,
    0x3fefb5586cf9890f, 0x3fefb0f145e46c85, 0x3fefac922b7247f7, 0x3fefa83b23395dec,
    0x3fefa3ec32d3d1a2, 0x3fef9fa55fdfa9c5, 0x3fef9b66affed31b, 0x3fef973028d7233e,
    0x3fef9301d0125b51, 0x3fef8edbab5e2ab6, 0x3fef8abdc06c31cc, 0x3fef86a814f204ab,
    0x3fef829aaea92de0, 0x3fef7e95934f312e, 0x3fef7a98c8a58e51, 0x3fef76a45471c3c2,
    0x3fef72b83c7d517b, 0x3fef6ed48695bbc0, 0x3fef6af9388c8dea, 0x3fef672658375d2f,
    0x3fef635beb6fcb75, 0x3fef5f99f8138a1c, 0x3fef5be084045cd4, 0x3fef582f95281c6b,
    0x3fef54873168b9aa, 0x3fef50e75eb44027, 0x3fef4d5022fcd91d, 0x3fef49c18438ce4d,
    0x3fef463b88628cd6, 0x3fef42be3578a819, 0x3fef3f49917ddc96, 0x3fef3bdda27912d1,
    0x3fef387a6e756238, 0x3fef351ffb82140a, 0x3fef31ce4fb2a63f, 0x3fef2e85711ece75,
    0x3fef2b4565e27cdd, 0x3fef280e341ddf29, 0x3fef24dfe1f56381, 0x3fef21ba7591bb70,
    0x3fef1e9df51fdee1, 0x3fef1b8a66d10f13, 0x3fef187fd0dad990, 0x3fef157e39771b2f,
    0x3fef1285a6e4030b, 0x3fef0f961f641589, 0x3fef0cafa93e2f56, 0x3fef09d24abd886b,
    0x3fef06fe0a31b715, 0x3fef0432edeeb2fd, 0x3fef0170fc4cd831, 0x3feefeb83ba8ea32,
    0x3feefc08b26416ff, 0x3feef96266e3fa2d, 0x3feef6c55f929ff1, 0x3feef431a2de883b,
    0x3feef1a7373aa9cb, 0x3feeef26231e754a, 0x3feeecae6d05d866, 0x3feeea401b7140ef,
    0x3feee7db34e59ff7, 0x3feee57fbfec6cf4, 0x3feee32dc313a8e5, 0x3feee0e544ede173,
    0x3feedea64c123422, 0x3feedc70df1c5175, 0x3feeda4504ac801c, 0x3feed822c367a024,
    0x3feed60a21f72e2a, 0x3feed3fb2709468a, 0x3feed1f5d950a897, 0x3feecffa3f84b9d4,
    0x3feece086061892d, 0x3feecc2042a7d232, 0x3feeca41ed1d0057, 0x3feec86d668b3237,
    0x3feec6a2b5c13cd0, 0x3feec4e1e192aed2, 0x3feec32af0d7d3de, 0x3feec17dea6db7d7,
    0x3feebfdad5362a27, 0x3feebe41b817c114, 0x3feebcb299fddd0d, 0x3feebb2d81d8abff,
    0x3feeb9b2769d2ca7, 0x3feeb8417f4531ee, 0x3feeb6daa2cf6642, 0x3feeb57de83f4eef,
    0x3feeb42b569d4f82, 0x3feeb2e2f4f6ad27, 0x3feeb1a4ca5d920f, 0x3feeb070dde910d2,
    0x3feeaf4736b527da, 0x3feeae27dbe2c4cf, 0x3feead12d497c7fd, 0x3feeac0827ff07cc,
    0x3feeab07dd485429, 0x3feeaa11fba87a03, 0x3feea9268a5946b7, 0x3feea84590998b93,
    0x3feea76f15ad2148, 0x3feea6a320dceb71, 0x3feea5e1b976dc09, 0x3feea52ae6cdf6f4,
    0x3feea47eb03a5585, 0x3feea3dd1d1929fd, 0x3feea34634ccc320, 0x3feea2b9febc8fb7,
    0x3feea23882552225, 0x3feea1c1c70833f6, 0x3feea155d44ca973, 0x3feea0f4b19e9538,
    0x3feea09e667f3bcd, 0x3feea052fa75173e, 0x3feea012750bdabf, 0x3fee9fdcddd47645,
    0x3fee9fb23c651a2f, 0x3fee9f9298593ae5, 0x3fee9f7df9519484, 0x3fee9f7466f42e87,
    0x3fee9f75e8ec5f74, 0x3fee9f8286ead08a, 0x3fee9f9a48a58174, 0x3fee9fbd35d7cbfd,
    0x3fee9feb564267c9, 0x3feea024b1ab6e09, 0x3feea0694fde5d3f, 0x3feea0b938ac1cf6,
    0x3feea11473eb0187, 0x3feea17b0976cfdb, 0x3feea1ed0130c132, 0x3feea26a62ff86f0,
    0x3feea2f336cf4e62, 0x3feea3878491c491, 0x3feea427543e1a12, 0x3feea4d2add106d9,
    0x3feea589994cce13, 0x3feea64c1eb941f7, 0x3feea71a4623c7ad, 0x3feea7f4179f5b21,
    0x3feea8d99b4492ed, 0x3feea9cad931a436, 0x3feeaac7d98a6699, 0x3feeabd0a478580f,
    0x3feeace5422aa0db, 0x3feeae05bad61778, 0x3feeaf3216b5448c, 0x3feeb06a5e0866d9,
    0x3feeb1ae99157736, 0x3feeb2fed0282c8a, 0x3feeb45b0b91ffc6, 0x3feeb5c353aa2fe2,
    0x3feeb737b0cdc5e5, 0x3feeb8b82b5f98e5, 0x3feeba44cbc8520f, 0x3feebbdd9a7670b3,
    0x3feebd829fde4e50, 0x3feebf33e47a22a2, 0x3feec0f170ca07ba, 0x3feec2bb4d53fe0d,
    0x3feec49182a3f090, 0x3feec674194bb8d5, 0x3feec86319e32323, 0x3feeca5e8d07f29e,
    0x3feecc667b5de565, 0x3feece7aed8eb8bb, 0x3feed09bec4a2d33, 0x3feed2c980460ad8,
    0x3feed503b23e255d, 0x3feed74a8af46052, 0x3feed99e1330b358, 0x3feedbfe53c12e59,
    0x3feede6b5579fdbf, 0x3feee0e521356eba, 0x3feee36bbfd3f37a, 0x3feee5ff3a3c2774,
    0x3feee89f995ad3ad, 0x3feeeb4ce622f2ff, 0x3feeee07298db666, 0x3feef0ce6c9a8952,
    0x3feef3a2b84f15fb, 0x3feef68415b749b1, 0x3feef9728de5593a, 0x3feefc6e29f1c52a,
    0x3feeff76f2fb5e47, 0x3fef028cf22749e4, 0x3fef05b030a1064a, 0x3fef08e0b79a6f1f,
    0x3fef0c1e904bc1d2, 0x3fef0f69c3f3a207, 0x3fef12c25bd71e09, 0x3fef16286141b33d,
    0x3fef199bdd85529c, 0x3fef1d1cd9fa652c, 0x3fef20ab5fffd07a, 0x3fef244778fafb22,
    0x3fef27f12e57d14b, 0x3fef2ba88988c933, 0x3fef2f6d9406e7b5, 0x3fef33405751c4db,
    0x3fef3720dcef9069, 0x3fef3b0f2e6d1675, 0x3fef3f0b555dc3fa, 0x3fef43155b5bab74,
    0x3fef472d4a07897c, 0x3fef4b532b08c968, 0x3fef4f87080d89f2, 0x3fef53c8eacaa1d6,
    0x3fef5818dcfba487, 0x3fef5c76e862e6d3, 0x3fef60e316c98398, 0x3fef655d71ff6075,
    0x3fef69e603db3285, 0x3fef6e7cd63a8315, 0x3fef7321f301b460, 0x3fef77d5641c0658,
    0x3fef7c97337b9b5f, 0x3fef81676b197d17, 0x3fef864614f5a129, 0x3fef8b333b16ee12,
    0x3fef902ee78b3ff6, 0x3fef953924676d76, 0x3fef9a51fbc74c83, 0x3fef9f7977cdb740,
    0x3fefa4afa2a490da, 0x3fefa9f4867cca6e, 0x3fefaf482d8e67f1, 0x3fefb4aaa2188510,
    0x3fefba1bee615a27, 0x3fefbf9c1cb6412a, 0x3fefc52b376bba97, 0x3fefcac948dd7274,
    0x3fefd0765b6e4540, 0x3fefd632798844f8, 0x3fefdbfdad9cbe14, 0x3fefe1d802243c89,
    0x3fefe7c1819e90d8, 0x3fefedba3692d514, 0x3feff3c22b8f71f1, 0x3feff9d96b2a23d9,
];

/// log10(2)/256, split: the high part has 32 significant bits, so that k·`EXP10_STEP_HI` is
/// exact for |k| < 2^21.
const EXP10_STEP_HI: f64 = 0.001_175_898_420_115_118;
const EXP10_STEP_LO: f64 = 4.473_086_288_289_780_6e-13;
/// ln(10)^k/k!, k = 1..4: 10^r − 1 ≈ A1·r + A2·r² + A3·r³ + A4·r⁴ for |r| ≤ log10(2)/512
/// (truncation error below 4e-17 relative).
const EXP10_A1: f64 = core::f64::consts::LN_10;
const EXP10_A2: f64 = 2.650_949_055_239_199;
const EXP10_A3: f64 = 2.034_678_592_293_476;
const EXP10_A4: f64 = 1.171_255_148_912_267;

/// The largest |x| for which [`exp10`] uses plain arithmetic (2^n stays a normal number).
const EXP10_FAST_LIMIT: f64 = 300.0;

/// 10^x within about 1 ulp: in plain arithmetic (the same bits everywhere) for |x| ≤ 300, and
/// `exp(x·ln 10)` beyond, where the result under- or overflows towards 0 or infinity.
#[cfg(any(feature = "std", feature = "libm"))]
#[inline]
pub(crate) fn exp10(x: f64) -> f64 {
    if x.is_nan() || x.abs() > EXP10_FAST_LIMIT {
        return exp(x * core::f64::consts::LN_10);
    }
    // k = x·256/log10(2) rounded; r = x − k·log10(2)/256, |r| ≤ log10(2)/512, its first
    // difference exact.
    let shifted = x * LOG2_10_TIMES_256 + ROUND_SHIFT;
    let ki = shifted.to_bits();
    let kd = shifted - ROUND_SHIFT;
    let r = (x - kd * EXP10_STEP_HI) - kd * EXP10_STEP_LO;
    let s = f64::from_bits(POW2_TABLE_BITS[(ki & 255) as usize].wrapping_add(ki << 44));
    let sr = s * r;
    let r2 = r * r;
    (s + sr * (EXP10_A1 + EXP10_A2 * r)) + (sr * r2) * (EXP10_A3 + EXP10_A4 * r)
}

/// log10(c_i) (correctly rounded) for c_i = 1 + i/256, i = 0..=256: m in [1, 2) is reduced by
/// the nearest c_i (so that log10 of 1, and of every c_i, is exact).
const LOG10_TABLE: [f64; 257] = {
    #[rustfmt::skip]
    let bits: [u64; 257] = [
        0x0000000000000000, 0x3f5bbd9e9482af09, 0x3f6bafd47221ed26, 0x3f74b99563d2a1bd,
        0x3f7b9476a4fcd10f, 0x3f81344daa2d7553, 0x3f849b0851443684, 0x3f87fe71ccc4e6b0,
        0x3f8b5e908eb13790, 0x3f8ebb6af653e2ee, 0x3f910a83a8446c78, 0x3f92b5b5ec0209d3,
        0x3f945f4f5acb8be0, 0x3f960753003a94ef, 0x3f97adc3df3b1ff8, 0x3f9952a4f22c5ae9,
        0x3f9af5f92b00e610, 0x3f9c97c3735e7c0a, 0x3f9e3806acbd058f, 0x3f9fd6c5b0851c4c,
        0x3fa0ba01a8170000, 0x3fa187e12aad8077, 0x3fa25502c0fc314c, 0x3fa32167c82bdcda,
        0x3fa3ed1199a5e425, 0x3fa4b8018b21ed4f, 0x3fa58238eeb353da, 0x3fa64bb912d65c07,
        0x3fa71483427d2a99, 0x3fa7dc98c51c8242, 0x3fa8a3fadeb847f4, 0x3fa96aaacfefcf3c,
        0x3faa30a9d609efea, 0x3faaf5f92b00e610, 0x3fabba9a058dfd84, 0x3fac7e8d993509f9,
        0x3fad41d5164facb4, 0x3fae0471aa1868f5, 0x3faec6647eb58808, 0x3faf87aebb43ce06,
        0x3fb02428c1f08016, 0x3fb08426fcdb1ee7, 0x3fb0e3d29d81165e, 0x3fb1432c31917d08,
        0x3fb1a23445501816, 0x3fb200eb639a3173, 0x3fb25f5215eb594a, 0x3fb2bd68e4621371,
        0x3fb31b3055c47118, 0x3fb378a8ef84971e, 0x3fb3d5d335c53179, 0x3fb432afab5dd3ff,
        0x3fb48f3ed1df48fb, 0x3fb4eb812997cde4, 0x3fb5477731973e85, 0x3fb5a32167b32f02,
        0x3fb5fe80488af4fd, 0x3fb659944f8ba02d, 0x3fb6b45df6f3e2c9, 0x3fb70eddb7d7ea07,
        0x3fb769140a2526fd, 0x3fb7c30164a60836, 0x3fb81ca63d05a44a, 0x3fb8760307d355ab,
        0x3fb8cf183886480d, 0x3fb927e64180f790, 0x3fb9806d9414a209, 0x3fb9d8aea084aa9c,
        0x3fba30a9d609efea, 0x3fba885fa2d6151e, 0x3fbadfd07416be07, 0x3fbb36fcb5f8be8a,
        0x3fbb8de4d3ab3d98, 0x3fbbe4893762cbf7, 0x3fbc3aea4a5c6eff, 0x3fbc910874e09f98,
        0x3fbce6e41e463da5, 0x3fbd3c7dacf5780b, 0x3fbd91d5866aa99c, 0x3fbde6ec0f392b05,
        0x3fbe3bc1ab0e19fe, 0x3fbe9056bcb315e8, 0x3fbee4aba610f204, 0x3fbf38c0c8325d86,
        0x3fbf8c9683468191, 0x3fbfe02d36a3956d, 0x3fc019c2a064b486, 0x3fc0434f7fb1f307,
        0x3fc06cbd67a6c3b6, 0x3fc0960c8648e406, 0x3fc0bf3d0937c41c, 0x3fc0e84f1dadb526,
        0x3fc11142f0811357, 0x3fc13a18ae256b99, 0x3fc162d082ac9d10, 0x3fc18b6a99c7f679,
        0x3fc1b3e71ec94f7b, 0x3fc1dc463ca41df8, 0x3fc204881dee8777, 0x3fc22cacece26ead,
        0x3fc254b4d35e7d3c, 0x3fc27c9ffae729c1, 0x3fc2a46e8ca7ba2a, 0x3fc2cc20b1734279,
        0x3fc2f3b691c5a001, 0x3fc31b3055c47118, 0x3fc3428e2540096d, 0x3fc369d027b462f4,
        0x3fc390f6844a0b83, 0x3fc3b80161d70f33, 0x3fc3def0e6dfdf85, 0x3fc405c539983762,
        0x3fc42c7e7fe3fc02, 0x3fc4531cdf581ac6, 0x3fc479a07d3b6411, 0x3fc4a0097e876329,
        0x3fc4c65807e93338, 0x3fc4ec8c3dc25169, 0x3fc512a644296c3d, 0x3fc538a63eeb3011,
        0x3fc55e8c518b10f8, 0x3fc584589f4411db, 0x3fc5aa0b4b0988fa, 0x3fc5cfa47787e1d7,
        0x3fc5f52447255c92, 0x3fc61a8adc02cabd, 0x3fc63fd857fc49bb, 0x3fc6650cdca9faad,
        0x3fc68a288b60b7fc, 0x3fc6af2b8532c884, 0x3fc6d415eaf0906b, 0x3fc6f8e7dd293fb1,
        0x3fc71da17c2b7e80, 0x3fc74242e8061741, 0x3fc766cc40889e85, 0x3fc78b3da54418c4,
        0x3fc7af97358b9e04, 0x3fc7d3d91074fb64, 0x3fc7f80354d952a0, 0x3fc81c162155b785,
        0x3fc84011944bcb75, 0x3fc863f5cbe256ed, 0x3fc887c2e605e119, 0x3fc8ab790069458b,
        0x3fc8cf183886480d, 0x3fc8f2a0ab9e2696, 0x3fc9161276ba2978, 0x3fc9396db6ac31bc,
        0x3fc95cb2880f45ba, 0x3fc97fe107481bfb, 0x3fc9a2f95085a45c, 0x3fc9c5fb7fc18f86,
        0x3fc9e8e7b0c0d4be, 0x3fca0bbdff14360e, 0x3fca2e7e8618c2d2, 0x3fca512960f858ae,
        0x3fca73beaaaa22f4, 0x3fca963e7df3187c, 0x3fcab8a8f56677fc, 0x3fcadafe2b6642d9,
        0x3fcafd3e3a23b680, 0x3fcb1f693b9fc44f, 0x3fcb417f49ab8807, 0x3fcb63807de8bcd7,
        0x3fcb856cf1ca3105, 0x3fcba744be943831, 0x3fcbc907fd5d1c40, 0x3fcbeab6c70d8cf3,
        0x3fcc0c5134610e26, 0x3fcc2dd75de664cf, 0x3fcc4f495c0002a2, 0x3fcc70a746e4708a,
        0x3fcc91f1369eb7ca, 0x3fccb327430ec9f9, 0x3fccd44983e9e7bd, 0x3fccf55810bb0654,
        0x3fcd165300e333f7, 0x3fcd373a6b99fb0d, 0x3fcd580e67edc43d, 0x3fcd78cf0cc4375d,
        0x3fcd997c70da9b47, 0x3fcdba16aac6348e, 0x3fcdda9dd0f4a329, 0x3fcdfb11f9ac3f03,
        0x3fce1b733b0c7381, 0x3fce3bc1ab0e19fe, 0x3fce5bfd5f83d342, 0x3fce7c266e1a5ff2,
        0x3fce9c3cec58f807, 0x3fcebc40efa1a142, 0x3fcedc328d3184af, 0x3fcefc11da21432b,
        0x3fcf1bdeeb654901, 0x3fcf3b99d5ce208f, 0x3fcf5b42ae08c407, 0x3fcf7ad9889eee47,
        0x3fcf9a5e79f76ac5, 0x3fcfb9d1965664a1, 0x3fcfd932f1ddb4d6, 0x3fcff882a08d2f89,
        0x3fd00be05b217844, 0x3fd01b76a35dd375, 0x3fd02b0432c96ff0, 0x3fd03a891321a85c,
        0x3fd04a054e139004, 0x3fd05978ed3c170b, 0x3fd068e3fa282e3d, 0x3fd078467e54ea75,
        0x3fd087a0832fa7ac, 0x3fd096f212162b9f, 0x3fd0a63b3456c819, 0x3fd0b57bf3307cde,
        0x3fd0c4b457d3193d, 0x3fd0d3e46b5f5d3e, 0x3fd0e30c36e71a7f, 0x3fd0f22bc36d54b0,
        0x3fd1014319e661bd, 0x3fd1105243380999, 0x3fd11f594839a5bd, 0x3fd12e5831b4404c,
        0x3fd13d4f0862b2e1, 0x3fd14c3dd4f1c510, 0x3fd15b24a0004a92, 0x3fd16a03721f4120,
        0x3fd178da53d1ee01, 0x3fd187a94d8dfb46, 0x3fd1967067bb94b8, 0x3fd1a52faab58480,
        0x3fd1b3e71ec94f7b, 0x3fd1c296cc375143, 0x3fd1d13ebb32d7f9, 0x3fd1dfdef3e23fb6,
        0x3fd1ee777e5f0dc3, 0x3fd1fd0862b60b80, 0x3fd20b91a8e76105, 0x3fd21a1358e6af85,
        0x3fd2288d7a9b2b64, 0x3fd2370015dfb60d, 0x3fd2456b3282f786, 0x3fd253ced84777be,
        0x3fd2622b0ee3b79d, 0x3fd2707fde0249d4, 0x3fd27ecd4d41eb67, 0x3fd28d1364359c03,
        0x3fd29b522a64b609, 0x3fd2a989a74b0665, 0x3fd2b7b9e258e422, 0x3fd2c5e2e2f347ca,
        0x3fd2d404b073e27e, 0x3fd2e21f522934e0, 0x3fd2f032cf56a5be, 0x3fd2fe3f2f34987f,
        0x3fd30c4478f0835f, 0x3fd31a42b3ad0570, 0x3fd32839e681fc62, 0x3fd3362a187c9a17,
        0x3fd34413509f79ff,
    ];
    let mut t = [0.0; 257];
    let mut i = 0;
    while i < 257 {
        t[i] = f64::from_bits(bits[i]);
        i += 1;
    }
    t
};

/// 1/c_i (rounded) for the c_i of [`LOG10_TABLE`].
const LOG10_INV_CENTRE: [f64; 257] = {
    let mut t = [0.0; 257];
    let mut i = 0;
    while i < 257 {
        t[i] = 1.0 / (1.0 + i as f64 / 256.0);
        i += 1;
    }
    t
};

/// log10(2), split: the high part has 32 significant bits, so that e·`LOG10_2_HI` is exact for
/// every binary exponent e.
const LOG10_2_HI: f64 = 0.301_029_995_549_470_2;
const LOG10_2_LO: f64 = 1.145_110_089_802_183_8e-10;
/// (−1)^(k+1)/(k·ln 10), k = 1..5: log10(1 + r) ≈ Σ L_k·r^k for |r| ≤ 1/512 (truncation error
/// below 4e-18).
const LOG10_L1: f64 = core::f64::consts::LOG10_E;
const LOG10_L2: f64 = -0.217_147_240_951_625_9;
const LOG10_L3: f64 = 0.144_764_827_301_083_95;
const LOG10_L4: f64 = -0.108_573_620_475_812_95;
const LOG10_L5: f64 = 0.086_858_896_380_650_36;

/// log10(x) within about 1 ulp (absolute error below 2e-16 for |log10 x| < 1): plain arithmetic
/// for every positive normal x; zero, subnormal, negative, infinite and NaN arguments go to the
/// platform [`log10`].
#[cfg(any(feature = "std", feature = "libm"))]
#[inline(always)]
pub(crate) fn log10_fast(x: f64) -> f64 {
    const MIN_NORMAL_BITS: u64 = 0x0010_0000_0000_0000;
    const INFINITY_BITS: u64 = 0x7ff0_0000_0000_0000;
    let ix = x.to_bits();
    if ix.wrapping_sub(MIN_NORMAL_BITS) >= INFINITY_BITS - MIN_NORMAL_BITS {
        return log10(x);
    }
    log10_normal(x)
}

/// [`log10_fast`] for a positive normal `x` (anything else gives a meaningless result, but never
/// a panic). Also usable at compile time.
#[inline(always)]
pub(crate) const fn log10_normal(x: f64) -> f64 {
    const MANTISSA: u64 = (1 << 52) - 1;
    const ONE: u64 = 0x3ff0_0000_0000_0000;
    let ix = x.to_bits();
    // x = 2^e·m, m in [1, 2); c_i = 1 + i/256 the nearest to m; r = m/c_i − 1, |r| ≤ 1/512.
    let e = ((ix >> 52) as i64 - 1023) as f64;
    let i = (((ix & MANTISSA) + (1 << 43)) >> 44) as usize;
    let m = f64::from_bits((ix & MANTISSA) | ONE);
    // m − c_i is exact (Sterbenz).
    let c = f64::from_bits(ONE + ((i as u64) << 44));
    let r = (m - c) * LOG10_INV_CENTRE[i];
    let r2 = r * r;
    let q = (LOG10_L1 * r + r2 * (LOG10_L2 + LOG10_L3 * r)) + (r2 * r2) * (LOG10_L4 + LOG10_L5 * r);
    ((e * LOG10_2_HI + LOG10_TABLE[i]) + e * LOG10_2_LO) + q
}

#[cfg(all(test, any(feature = "std", feature = "libm")))]
mod tests {
    use super::*;

    /// a·b as hi + lo, exactly (Dekker).
    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        fn split(a: f64) -> (f64, f64) {
            let c = 134_217_729.0 * a;
            let hi = c - (c - a);
            (hi, a - hi)
        }
        let p = a * b;
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    /// |a/b − 1| in units of 2^-52.
    fn ulps(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs() / f64::EPSILON
    }

    #[test]
    fn tables_match_the_platform_functions() {
        for (j, &bits) in POW2_TABLE_BITS.iter().enumerate() {
            let t = f64::from_bits(bits + ((j as u64) << 44));
            let e = powf(2.0, j as f64 / 256.0);
            assert!(ulps(t, e) <= 1.0, "2^({j}/256): {t} vs {e}");
        }
        assert_eq!(LOG10_TABLE[0], 0.0);
        for (i, &l) in LOG10_TABLE.iter().enumerate().skip(1) {
            let c = 1.0 + i as f64 / 256.0;
            assert!(ulps(l, log10(c)) <= 1.0, "log10({c}): {l}");
            assert_eq!(LOG10_INV_CENTRE[i], 1.0 / c);
        }
    }

    #[test]
    fn powers_of_ten_within_two_ulp() {
        let mut worst10: f64 = 0.0;
        for i in 0..200_001 {
            // t over ±250 (Y from 10^-75 to 10^75, beyond any fit), x over ±300.
            let x = (f64::from(i) - 100_000.0) * 3e-3 + 1e-9 * f64::from(i % 11);
            // 10^x = 10^n·e^((x − n)·ln 10) with an integer n (exact powers of ten up to 10^22)
            // and the product (x − n)·ln 10 carried to double-double (Dekker).
            let n = x.round();
            let f = x - n;
            let (hi, lo) = two_prod(f, core::f64::consts::LN_10);
            let lo = lo + f * -2.170_756_223_382_249_4e-16;
            let exact = powi(10.0, n as i32) * (exp(hi) * (1.0 + lo));
            if n.abs() <= 22.0 {
                worst10 = worst10.max(ulps(exp10(x), exact));
            }
        }
        // The platform's exp and powf are good to about 1 ulp themselves.
        assert!(worst10 <= 2.0, "exp10: {worst10} ulp");
        assert_eq!(exp10(0.0), 1.0);
        assert_eq!(exp10(-400.0), 0.0);
        assert_eq!(exp10(400.0), f64::INFINITY);
    }

    #[test]
    fn log10_within_an_ulp_or_two() {
        let mut worst: f64 = 0.0;
        for i in 0..200_001 {
            let x = powf(10.0, (f64::from(i) - 100_000.0) * 3e-3);
            let (a, e) = (log10_fast(x), log10(x));
            // The difference from the platform's (itself within 1 ulp), in units of 2^-52 times
            // max(|log10 x|, 1/2): about an ulp of the result.
            worst = worst.max((a - e).abs() / (f64::EPSILON * e.abs().max(0.5)));
        }
        assert!(worst <= 2.0, "log10: {worst}");
        assert_eq!(log10_fast(1.0), 0.0);
        assert!((log10_fast(1e3) - 3.0).abs() <= 4.0 * f64::EPSILON);
        assert!(log10_fast(0.0) == f64::NEG_INFINITY && log10_fast(-1.0).is_nan());
        assert!((log10_fast(5e-324) + 323.306_215_343_115_2).abs() < 1e-12);
    }
}
