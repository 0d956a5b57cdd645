//! A periodic mesh stiffness as a Fourier series relative to its mean: what the model steps with.

/// The most harmonics a series holds.
pub const MAX_HARMONICS: usize = crate::design::MAX_STIFFNESS_HARMONICS as usize;

/// k(ψ) / k_mean = 1 + Σ_{h=1..n} (a_h cos hψ + b_h sin hψ) over the mesh phase ψ (one mesh
/// period is 2π). The law of MODEL.md 2 is the series of one harmonic, a_1 = ε, b_1 = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSeries {
    count: usize,
    cos: [f64; MAX_HARMONICS],
    sin: [f64; MAX_HARMONICS],
}

impl StiffnessSeries {
    /// Appends the bits of this series (its harmonics' count and coefficients) to `bits`.
    pub(crate) fn extend_bits(&self, bits: &mut Vec<u64>) {
        bits.push(self.count as u64);
        bits.extend(self.cos.iter().chain(&self.sin).map(|x| x.to_bits()));
    }

    /// The one-harmonic law 1 + ε cos ψ.
    pub fn law(variation: f64) -> Self {
        let mut cos = [0.0; MAX_HARMONICS];
        cos[0] = variation;
        Self {
            count: 1,
            cos,
            sin: [0.0; MAX_HARMONICS],
        }
    }

    /// The series with coefficients `cos[h - 1] = a_h`, `sin[h - 1] = b_h` (at most
    /// [`MAX_HARMONICS`] of them; more are dropped).
    pub fn new(cos: &[f64], sin: &[f64]) -> Self {
        let count = cos.len().min(sin.len()).clamp(1, MAX_HARMONICS);
        let mut s = Self {
            count,
            cos: [0.0; MAX_HARMONICS],
            sin: [0.0; MAX_HARMONICS],
        };
        s.cos[..count].copy_from_slice(&cos[..count]);
        s.sin[..count].copy_from_slice(&sin[..count]);
        s
    }

    /// Number of harmonics.
    pub fn harmonics(&self) -> usize {
        self.count
    }

    /// (a_h, b_h) of harmonic `h` (1-based); (0, 0) beyond the series.
    pub fn coefficients(&self, h: usize) -> (f64, f64) {
        if (1..=self.count).contains(&h) {
            (self.cos[h - 1], self.sin[h - 1])
        } else {
            (0.0, 0.0)
        }
    }

    /// The relative amplitude of the first harmonic, √(a_1² + b_1²): the ε of the law that
    /// shares this series' first harmonic.
    pub fn first_harmonic_amplitude(&self) -> f64 {
        crate::math::hypot(self.cos[0], self.sin[0])
    }

    /// k / k_mean from the fundamental's phasor (cos ψ, sin ψ): the higher harmonics by the
    /// rotation recurrence cos (h+1)ψ = cos hψ cos ψ − sin hψ sin ψ (and its sine), so a step
    /// takes no more trigonometry than the law. For the law it is 1 + (ε cos ψ + 0 sin ψ),
    /// which rounds exactly as 1 + ε cos ψ.
    #[inline(always)]
    pub fn factor(&self, c: f64, s: f64) -> f64 {
        let first = self.cos[0] * c + self.sin[0] * s;
        // The law's single harmonic stays a few instructions inside the fused step; the loop
        // over higher harmonics is kept out of line, where it cannot make LLVM spill the step's
        // registers (inlined, it cost the law's step 40 %).
        if self.count == 1 {
            1.0 + first
        } else {
            1.0 + (first + self.higher(c, s))
        }
    }

    /// Σ_{h=2..n} (a_h cos hψ + b_h sin hψ) from the fundamental's phasor z = (cos ψ, sin ψ):
    /// the even harmonics from z² by steps of z², the odd ones from z³ by the same steps, two
    /// independent chains of rotations, so the recurrence's latency is half a single chain's.
    #[inline(never)]
    pub fn higher(&self, c: f64, s: f64) -> f64 {
        let rotate = |(x, y): (f64, f64), (u, v): (f64, f64)| (x * u - y * v, y * u + x * v);
        let z2 = rotate((c, s), (c, s));
        let (mut even, mut odd) = (z2, rotate(z2, (c, s)));
        let (mut acc_even, mut acc_odd) = (0.0, 0.0);
        // Index k holds harmonic k + 1: even harmonics at odd k, odd ones (from 3) at even k.
        let mut k = 1;
        while k < self.count {
            acc_even += self.cos[k] * even.0 + self.sin[k] * even.1;
            if k + 1 < self.count {
                acc_odd += self.cos[k + 1] * odd.0 + self.sin[k + 1] * odd.1;
            }
            even = rotate(even, z2);
            odd = rotate(odd, z2);
            k += 2;
        }
        acc_even + acc_odd
    }

    /// 1 + Σ_h (|a_h| + |b_h|): no phase gives |k / k_mean| above it (a bound, not the peak:
    /// [`StiffnessSeries::peak_factor`] is the peak).
    pub fn abs_bound(&self) -> f64 {
        1.0 + self.cos[..self.count]
            .iter()
            .zip(&self.sin[..self.count])
            .map(|(a, b)| a.abs() + b.abs())
            .sum::<f64>()
    }

    /// k / k_mean at mesh phase ψ (rad).
    pub fn factor_at(&self, phase_rad: f64) -> f64 {
        let (s, c) = crate::math::sin_cos(phase_rad);
        self.factor(c, s)
    }

    /// The largest k / k_mean over a period: 1 + ε exactly for the law, otherwise the maximum
    /// over 4096 phases refined by golden-section search (for the step limit, which keeps a
    /// margin of its own).
    pub fn peak_factor(&self) -> f64 {
        if self.count == 1 && self.sin[0] == 0.0 {
            return 1.0 + self.cos[0].abs();
        }
        let n = 4096;
        let step = std::f64::consts::TAU / n as f64;
        let (mut best, mut at) = (f64::NEG_INFINITY, 0.0);
        for i in 0..n {
            let v = self.factor_at(i as f64 * step);
            if v > best {
                (best, at) = (v, i as f64 * step);
            }
        }
        let (mut lo, mut hi) = (at - step, at + step);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if self.factor_at(m1) > self.factor_at(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        best.max(self.factor_at(0.5 * (lo + hi)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1 + Σ (a_h cos hψ + b_h sin hψ), every harmonic from its own sine and cosine.
    fn direct(a: &[f64], b: &[f64], psi: f64) -> f64 {
        1.0 + (1..=a.len())
            .map(|h| {
                let (sh, ch) = crate::math::sin_cos(h as f64 * psi);
                a[h - 1] * ch + b[h - 1] * sh
            })
            .sum::<f64>()
    }

    #[test]
    fn the_recurrence_gives_the_harmonics_the_cosines_give() {
        let a = [0.1, -0.05, 0.02, 0.01, -0.004, 0.003, 0.002, -0.001];
        let b = [0.03, 0.02, -0.01, 0.005, 0.0, -0.002, 0.001, 0.0005];
        let s = StiffnessSeries::new(&a, &b);
        for i in 0..100 {
            let psi = 0.37 * i as f64;
            assert!(
                (s.factor_at(psi) - direct(&a, &b, psi)).abs() < 1e-14,
                "{psi}"
            );
        }
    }

    #[test]
    fn sixty_four_harmonics_by_recurrence_stay_within_rounding_of_the_cosines() {
        let a: Vec<f64> = (1..=64).map(|h| 0.1 / h as f64).collect();
        let b: Vec<f64> = (1..=64).map(|h| -0.05 / (h * h) as f64).collect();
        let s = StiffnessSeries::new(&a, &b);
        for i in 0..200 {
            let psi = 0.0317 * i as f64;
            assert!(
                (s.factor_at(psi) - direct(&a, &b, psi)).abs() < 1e-13,
                "{psi}"
            );
        }
    }

    #[test]
    fn the_law_is_one_plus_eps_cos_to_the_bit() {
        let s = StiffnessSeries::law(0.2);
        for i in 0..1000 {
            let psi = 0.0123 * i as f64;
            let c = crate::math::sin_cos(psi).1;
            assert_eq!(s.factor_at(psi).to_bits(), (1.0 + 0.2 * c).to_bits());
        }
        assert_eq!(s.peak_factor(), 1.2);
        let shifted = StiffnessSeries::new(&[0.0, 0.1], &[0.2, 0.0]);
        // max of 1 + 0.2 sin ψ + 0.1 cos 2ψ: at sin ψ = 0.5, 1 + 0.1 + 0.1 · 0.5 = 1.15.
        assert!((shifted.peak_factor() - 1.15).abs() < 1e-12);
    }
}
