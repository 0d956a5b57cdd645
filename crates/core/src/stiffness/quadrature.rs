//! Gauss-Legendre quadrature on panels: the integrals of the tooth's compliances.

/// Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1], by Newton's iteration on
/// the Legendre polynomial from the Chebyshev guesses (converged to rounding in a few steps).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let nf = n as f64;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = crate::math::cos(std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5));
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pn1 = if n == 0 { 0.0 } else { p0 };
            dp = nf * (x * pn - pn1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// ∫ f over [a, b] with `panels` equal panels of the rule `rule`.
pub(crate) fn integrate(
    rule: &[(f64, f64)],
    a: f64,
    b: f64,
    panels: usize,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    let width = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * width;
        for &(x, w) in rule {
            sum += w * 0.5 * width * f(mid + 0.5 * width * x);
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_integrates_polynomials_of_degree_2n_minus_1_exactly() {
        let rule = gauss_legendre(8);
        let w: f64 = rule.iter().map(|(_, w)| w).sum();
        assert!((w - 2.0).abs() < 1e-14);
        // ∫_0^2 x^15 dx = 2^16 / 16.
        let v = integrate(&rule, 0.0, 2.0, 1, |x| x.powi(15));
        assert!((v / 4096.0 - 1.0).abs() < 1e-13, "{v}");
        // Not exact at degree 16: the rule is the one asked for.
        let v16 = integrate(&rule, 0.0, 2.0, 1, |x| x.powi(16));
        assert!((v16 / (2f64.powi(17) / 17.0) - 1.0).abs() > 1e-10);
    }
}
