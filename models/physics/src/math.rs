//! The transcendental functions of the models, from one implementation on every platform.
//!
//! `f64::sin`, `exp`, `powf`, ... call the platform's C maths library (glibc on Linux,
//! the CRT on Windows), whose results differ in the last bit; the arm's error-controlled
//! solver turns such a bit into another step sequence, so an FMU built for Windows would
//! not compute what the Linux one does. These are the pure-Rust `libm` crate's (the port
//! of musl's libm that Rust's own compiler-builtins carry), the same bits everywhere.
//! `models/clippy.toml` forbids the `f64` methods in the models layer, so every call
//! comes here. `sqrt` is not among them: IEEE 754 rounds it correctly and it compiles to
//! one instruction.

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x), sharing one argument reduction; each equal to [`sin`] and [`cos`].
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// eˣ − 1, accurate for x near 0.
#[inline]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

/// The natural logarithm of x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// xʸ.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// asin x.
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// The cube root of x.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

#[cfg(test)]
mod tests;
