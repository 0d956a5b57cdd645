//! Elementary functions that give the same bits on every machine.
//!
//! The platform's `sin`, `cos`, `exp`, `pow` are not the same function everywhere: glibc picks
//! FMA variants of them by CPU, and other C libraries round differently again. A simulation
//! that calls them can end on other bits on another CPU, and a gear mesh with backlash carries a
//! last-bit difference into a visibly different trajectory within a few thousand steps. These
//! wrappers call the `libm` crate instead (a Rust port of musl's routines, plain IEEE
//! arithmetic, no CPU dispatch), so the physics (excitation, initial state, step control,
//! analyses) is reproducible bit for bit across machines; `tests/it/reproducible.rs` pins it.
//! (`sqrt` and the basic operations are correctly rounded by IEEE 754 and need no wrapper. The
//! spectra's FFT, from `realfft`, still takes its twiddle factors from the platform; it feeds no
//! simulation.)

/// sin x and cos x.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// sin x.
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// e^x.
#[inline]
pub(crate) fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// x^y.
#[inline]
pub(crate) fn pow(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// atan2(y, x).
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// tan x.
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// atan x.
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// acos x.
#[inline]
pub(crate) fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// ln x.
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// sqrt(x² + y²) without overflow.
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wrappers against std to a few ulps (std is the platform's libm: it may differ in the
    /// last bit, which is the point of the wrappers, but not by more).
    #[test]
    fn the_wrappers_agree_with_std_to_rounding() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0);
        for k in -2000..=2000 {
            let x = k as f64 * 0.0137;
            let (s, c) = sin_cos(x);
            assert!(close(s, x.sin()) && close(c, x.cos()), "{x}");
            assert!(close(sin(x), x.sin()) && close(cos(x), x.cos()), "{x}");
            assert!(close(exp(x / 10.0), (x / 10.0).exp()), "{x}");
            assert!(close(atan2(x, 1.5), x.atan2(1.5)), "{x}");
            assert!(close(hypot(x, 2.0), x.hypot(2.0)), "{x}");
            assert!(
                close(pow(1.0 + x.abs(), -0.2), (1.0 + x.abs()).powf(-0.2)),
                "{x}"
            );
        }
        // Large arguments, where the reduction modulo π/2 matters.
        for x in [1e6, 1.234_567e9, 3.0e15] {
            let (s, c) = sin_cos(x);
            assert!(close(s, x.sin()) && close(c, x.cos()), "{x}");
        }
    }
}
