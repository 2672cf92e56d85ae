//! The same floating-point maths on every platform, for the parts of the bake the core crates
//! do not do themselves.
//!
//! The core crates compute through the pure-Rust `libm` crate, and rapier with
//! `enhanced-determinism` does too for most of its maths, but a few calls in the rigid-body
//! crates (and anything else linked in) go to the platform's C maths library: `sin`, `cos`,
//! `acos`, `exp`, `pow`, `hypot`, `log2`… On Linux that is glibc's, whose results differ from
//! `libm`'s in the last bit now and then, while the browser's build (`wasm32`, whose standard
//! library has no C library and computes with a port of `libm`) gets `libm`'s. A last bit, in
//! a contact, grows into a visible difference over a second of simulation.
//!
//! So on Linux the bake defines these C functions itself, as `libm`'s: the linker takes an
//! executable's own definition over the shared library's, and the whole process (the bake,
//! the viewer, their tests) computes them as the browser does. Tested: the default window
//! bakes to the same bytes natively and in WebAssembly. (On other desktop platforms the
//! platform's maths library stays in use.)

#![allow(unsafe_code, clippy::missing_safety_doc)]

macro_rules! unary {
    ($($name:ident),*) => {$(
        #[unsafe(no_mangle)]
        #[doc = concat!("`", stringify!($name), "` as the `libm` crate computes it.")]
        pub extern "C" fn $name(x: f64) -> f64 {
            libm::$name(x)
        }
    )*};
}

macro_rules! binary {
    ($($name:ident),*) => {$(
        #[unsafe(no_mangle)]
        #[doc = concat!("`", stringify!($name), "` as the `libm` crate computes it.")]
        pub extern "C" fn $name(x: f64, y: f64) -> f64 {
            libm::$name(x, y)
        }
    )*};
}

unary!(
    sin, cos, tan, asin, acos, atan, exp, exp2, expm1, log, log2, log10, log1p, cbrt, sinh, cosh,
    tanh
);
binary!(atan2, pow, hypot);

/// `powf` (single precision) as the `libm` crate computes it.
#[unsafe(no_mangle)]
pub extern "C" fn powf(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}

/// `sincos` as the `libm` crate computes it (the compiler joins a `sin` and a `cos` of one
/// angle into it).
///
/// # Safety
/// `s` and `c` point to writable `f64`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sincos(x: f64, s: *mut f64, c: *mut f64) {
    let (sin, cos) = libm::sincos(x);
    // SAFETY: the caller (the compiler's own lowering of sin and cos) passes valid pointers.
    unsafe {
        *s = sin;
        *c = cos;
    }
}

/// Keeps this module's object in every binary that runs a bake: referenced from the
/// simulation, so the linker has the definitions before it looks in the C library.
#[inline(never)]
pub fn linked() -> usize {
    sin as extern "C" fn(f64) -> f64 as usize
}
