//! What an integrator needs of a system of first-order ODEs y' = F(τ, y).

/// The most contact switching functions a system may report.
pub const MAX_SWITCHES: usize = 10;

/// A system y' = F(τ, y) of N first-order equations whose time dependence is split out into a
/// `Stage` (the time-varying coefficients at one instant), so that fixed-step integrators can
/// produce those cheaply once per stage time and share them.
pub trait OdeSystem<const N: usize> {
    /// The time-dependent terms at one instant.
    type Stage: Copy;
    /// A generator of the stage terms of fixed steps.
    type Sweep: StageSweep<Self::Stage>;

    /// The time-dependent terms at τ, evaluated exactly.
    fn stage(&self, tau: f64) -> Self::Stage;

    /// A generator of the stage terms at τ0 + n h, τ0 + (n + 1/2) h and τ0 + (n + 1) h.
    fn sweep(&self, tau0: f64, h: f64) -> Self::Sweep;

    /// The right-hand side F at the instant described by `stage`.
    fn rhs(&self, stage: &Self::Stage, y: &[f64; N]) -> [f64; N];

    /// Values whose sign changes mark a switch of the right-hand side (contact opening or
    /// closing): fills `out` and returns how many are used. Default: none (a smooth system).
    fn switches(&self, _y: &[f64; N], _out: &mut [f64; MAX_SWITCHES]) -> usize {
        0
    }
}

/// Produces the stage terms of consecutive fixed steps.
pub trait StageSweep<S> {
    /// The terms at the start, midpoint and end of the next step.
    fn next_step(&mut self) -> [S; 3];
}

/// A sweep for systems whose stage is just the time τ.
#[derive(Debug, Clone)]
pub struct TimeSweep {
    tau0: f64,
    h: f64,
    n: u64,
}

impl TimeSweep {
    /// Steps of h from τ0.
    pub fn new(tau0: f64, h: f64) -> Self {
        Self { tau0, h, n: 0 }
    }
}

impl StageSweep<f64> for TimeSweep {
    fn next_step(&mut self) -> [f64; 3] {
        let t = self.tau0 + self.n as f64 * self.h;
        self.n += 1;
        let t1 = self.tau0 + self.n as f64 * self.h;
        [t, t + 0.5 * self.h, t1]
    }
}

impl StageSweep<crate::model::Stage> for crate::model::PhasorSweep {
    #[inline(always)]
    fn next_step(&mut self) -> [crate::model::Stage; 3] {
        crate::model::PhasorSweep::next_step(self)
    }
}
