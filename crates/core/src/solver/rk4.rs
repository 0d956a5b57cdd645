//! Classical fixed-step fourth-order Runge-Kutta in τ (the paper's integrator).

use super::{
    Integrator, OdeSystem, SolverStats, StageSweep, Stop, check_reported, is_bounded,
    rk4_classical_step,
};

/// How the RK4 stepper obtains the time-varying terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StageMode {
    /// From the system's fixed-step sweep (phasor rotation: fast).
    #[default]
    Sweep,
    /// From [`OdeSystem::stage`] at every stage time, and the classical step over
    /// [`OdeSystem::rhs`] rather than the system's fused [`OdeSystem::rk4_step`]: the plain
    /// reference path.
    Exact,
}

/// Fixed-step RK4. Times are τ0 + n h exactly (no accumulated rounding).
#[derive(Debug, Clone)]
pub struct Rk4<'a, const N: usize, S: OdeSystem<N>> {
    sys: &'a S,
    sweep: S::Sweep,
    mode: StageMode,
    tau0: f64,
    h: f64,
    n: u64,
    y: [f64; N],
}

impl<'a, const N: usize, S: OdeSystem<N>> Rk4<'a, N, S> {
    /// A solution of `sys` from y(τ0) = y0 with step h > 0.
    pub fn new(sys: &'a S, tau0: f64, y0: [f64; N], h: f64) -> Self {
        Self::with_mode(sys, tau0, y0, h, StageMode::Sweep)
    }

    /// As [`Rk4::new`], choosing how the time-varying terms are evaluated.
    pub fn with_mode(sys: &'a S, tau0: f64, y0: [f64; N], h: f64, mode: StageMode) -> Self {
        Self {
            sys,
            sweep: sys.sweep(tau0, h),
            mode,
            tau0,
            h,
            n: 0,
            y: y0,
        }
    }

    /// The step size h.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.n
    }

    /// One step of h; returns whether the new state is bounded ([`is_bounded`]).
    #[inline]
    pub fn step(&mut self) -> bool {
        let bounded = match self.mode {
            StageMode::Sweep => self.sys.rk4_step(&mut self.sweep, self.h, &mut self.y),
            StageMode::Exact => {
                self.exact_step();
                is_bounded(&self.y)
            }
        };
        self.n += 1;
        bounded
    }

    /// The reference path's step, out of line: inlined, it made the stepping loop of every
    /// run too large to inline where outputs are taken.
    #[inline(never)]
    fn exact_step(&mut self) {
        let t = self.tau0 + self.n as f64 * self.h;
        let t1 = self.tau0 + (self.n + 1) as f64 * self.h;
        let stages = [
            self.sys.stage(t),
            self.sys.stage(t + 0.5 * self.h),
            self.sys.stage(t1),
        ];
        rk4_classical_step(self.sys, &stages, self.h, &mut self.y);
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N> for Rk4<'_, N, S> {
    type Stage = S::Stage;

    /// The sweep's terms at the current step (none on the exact path, which keeps no sweep
    /// in step).
    #[inline]
    fn stage_now(&self) -> Option<S::Stage> {
        match self.mode {
            StageMode::Sweep => Some(self.sweep.now()),
            StageMode::Exact => None,
        }
    }

    fn tau(&self) -> f64 {
        self.tau0 + self.n as f64 * self.h
    }

    fn state(&self) -> &[f64; N] {
        &self.y
    }

    #[inline(always)]
    fn output(&self) -> &[f64; N] {
        &self.y
    }

    /// Steps to the grid point nearest `tau_target` (callers choose targets on the grid).
    fn advance_to(&mut self, tau_target: f64) -> Result<[f64; N], Stop> {
        let target = ((tau_target - self.tau0) / self.h).round();
        if target < self.n as f64 {
            return Err(Stop::Backwards {
                requested: tau_target,
                reached: self.tau(),
            });
        }
        let target = target as u64;
        while self.n < target {
            let bounded = self.step();
            check_reported(self.tau(), bounded, &self.y)?;
        }
        Ok(self.y)
    }

    /// Steps until `steps` steps are taken (`tau_target` is τ0 + steps h).
    #[inline(always)]
    fn advance_to_step(&mut self, tau_target: f64, steps: u64) -> Result<[f64; N], Stop> {
        if steps < self.n {
            return Err(Stop::Backwards {
                requested: tau_target,
                reached: self.tau(),
            });
        }
        while self.n < steps {
            let bounded = self.step();
            check_reported(self.tau(), bounded, &self.y)?;
        }
        Ok(self.y)
    }

    fn stats(&self) -> SolverStats {
        SolverStats {
            steps: self.n,
            rejected: 0,
            rhs_evals: 4 * self.n,
            events: 0,
        }
    }
}

/// The classical RK4 step's amplification factor R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 for
/// y' = λ y and z = λ h: |R(z)| ≤ 1 is RK4's region of absolute stability.
pub fn rk4_amplification(z: nalgebra::Complex<f64>) -> nalgebra::Complex<f64> {
    let one = nalgebra::Complex::new(1.0, 0.0);
    one + z * (one + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))
}

/// The largest step h ≥ 0 for which every step of 0..=h keeps `lambda h` in RK4's region of
/// absolute stability (|R| ≤ 1): 2√2/|λ| on the imaginary axis, 2.785/|λ| on the negative real
/// axis, in between for damped modes. `f64::INFINITY` for λ = 0, and 0 when no positive step is
/// stable (Re λ > 0, a growing mode, which no step makes stable).
pub fn rk4_stable_step(lambda: nalgebra::Complex<f64>) -> f64 {
    let norm = lambda.norm();
    if norm == 0.0 {
        return f64::INFINITY;
    }
    if lambda.re > 0.0 {
        return 0.0;
    }
    let unstable = |h: f64| rk4_amplification(lambda * h).norm() > 1.0 + 1e-12;
    // The region reaches at most 2.83 along any ray from the origin: scan to 3/|λ|, then bisect
    // the first exit.
    let n = 3000;
    let top = 3.0 / norm;
    let mut lo = 0.0;
    for i in 1..=n {
        let h = top * i as f64 / n as f64;
        if unstable(h) {
            let mut hi = h;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if unstable(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        lo = h;
    }
    top
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn the_stability_limits_are_the_textbook_ones() {
        // Imaginary axis: |R(iy)|² = 1 - y⁶/72 + y⁸/576 = 1 at y = 2√2.
        let h = rk4_stable_step(Complex::new(0.0, 1.0));
        assert!((h - 8f64.sqrt()).abs() < 1e-9, "{h}");
        // Negative real axis: 1 - x + x²/2 - x³/6 + x⁴/24 = -1 at x = 2.785 293.
        let h = rk4_stable_step(Complex::new(-1.0, 0.0));
        assert!((h - 2.785_293_563_405_282).abs() < 1e-9, "{h}");
        // Scales as 1/|λ|; a growing mode has no stable step.
        let h = rk4_stable_step(Complex::new(0.0, 10.0));
        assert!((h - 8f64.sqrt() / 10.0).abs() < 1e-10, "{h}");
        assert_eq!(rk4_stable_step(Complex::new(0.1, 1.0)), 0.0);
        assert_eq!(rk4_stable_step(Complex::new(0.0, 0.0)), f64::INFINITY);
        // Light damping widens the limit a little (2.91 at ζ = 0.05, MODEL.md 6), heavy damping
        // narrows it (2.62 at ζ = 0.5).
        let damped = |zeta: f64| {
            let lambda = Complex::new(-zeta, (1.0 - zeta * zeta).sqrt());
            rk4_stable_step(lambda)
        };
        assert!((damped(0.05) - 2.91).abs() < 0.01, "{}", damped(0.05));
        assert!((damped(0.5) - 2.62).abs() < 0.02, "{}", damped(0.5));
    }
}
