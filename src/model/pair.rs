//! Two f64 lanes, for the fused RK4 steps of the reduced models.
//!
//! The reduced equations come in pairs that share their form (mesh 1 and 2, bearings 1 and 2,
//! the accelerations of the shafts), and the states pair up the same way. Writing those pairs
//! as one value lets LLVM keep each in one SSE register and use packed instructions, which halves
//! the instruction count of a step and, above all, the register spills (14 states and their
//! four stages do not fit 16 registers as scalars). Every operation is lane by lane IEEE
//! arithmetic, so a pair gives the same bits as the two scalar expressions it replaces.

use std::ops::{Add, Mul, Sub};

/// Two lanes `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(16))]
pub(crate) struct F2(pub [f64; 2]);

impl F2 {
    #[inline(always)]
    pub(crate) fn new(lo: f64, hi: f64) -> Self {
        Self([lo, hi])
    }

    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        Self([x, x])
    }

    #[inline(always)]
    pub(crate) fn lo(self) -> f64 {
        self.0[0]
    }

    #[inline(always)]
    pub(crate) fn hi(self) -> f64 {
        self.0[1]
    }

    /// The dead zone of [`super::dead_zone`], lane by lane, given both -β and β (so that the
    /// negation is done once, when the coefficients are built; it is exact).
    #[inline(always)]
    pub(crate) fn dead_zone(self, neg_beta: F2, beta: F2) -> F2 {
        let lane = |k: usize| {
            let u = self.0[k];
            let c = if u < neg_beta.0[k] { neg_beta.0[k] } else { u };
            let c = if c > beta.0[k] { beta.0[k] } else { c };
            u - c
        };
        F2([lane(0), lane(1)])
    }
}

impl Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, r: F2) -> F2 {
        F2([self.0[0] + r.0[0], self.0[1] + r.0[1]])
    }
}

impl Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, r: F2) -> F2 {
        F2([self.0[0] - r.0[0], self.0[1] - r.0[1]])
    }
}

impl Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, r: F2) -> F2 {
        F2([self.0[0] * r.0[0], self.0[1] * r.0[1]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dead_zone;

    #[test]
    fn the_pair_dead_zone_is_the_scalar_one_bit_for_bit() {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            1.0 + f64::EPSILON,
            -1.0 - f64::EPSILON,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE / 2.0,
            1e300,
        ];
        for beta in [0.0, -0.0, 1.0, 0.25, f64::INFINITY] {
            for &u in &specials {
                for &w in &specials {
                    let p = F2::new(u, w).dead_zone(F2::splat(-beta), F2::splat(beta));
                    assert_eq!(p.lo().to_bits(), dead_zone(u, beta).to_bits(), "{u} {beta}");
                    assert_eq!(p.hi().to_bits(), dead_zone(w, beta).to_bits(), "{w} {beta}");
                }
            }
        }
    }
}
