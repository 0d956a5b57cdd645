//! Classical fixed-step fourth-order Runge-Kutta in τ (the paper's integrator).

use super::{Integrator, OdeSystem, SolverStats, Stop, check_finite, rk4_classical_step};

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

    /// One step of h, without the divergence check.
    #[inline]
    pub fn step(&mut self) {
        match self.mode {
            StageMode::Sweep => self.sys.rk4_step(&mut self.sweep, self.h, &mut self.y),
            StageMode::Exact => {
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
        self.n += 1;
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N> for Rk4<'_, N, S> {
    fn tau(&self) -> f64 {
        self.tau0 + self.n as f64 * self.h
    }

    fn state(&self) -> &[f64; N] {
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
            self.step();
            check_finite(self.tau(), &self.y)?;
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
