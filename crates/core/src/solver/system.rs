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

    /// One classical RK4 step of `h` from `y` (in place), taking the stage terms at the start,
    /// the midpoint and the end of the step from `sweep`. The default is the textbook formula
    /// over [`OdeSystem::rhs`] ([`rk4_classical_step`]); a system may override it with a faster
    /// form of the same equations, which must agree with the default to rounding (the reduced
    /// models' fused steps stay within ~4e-14 of it over whole runs). The sweep is part of the
    /// step so that an override can compile both together, for the CPU at hand.
    ///
    /// Returns whether the new state is bounded ([`super::is_bounded`]). An override computes
    /// it from the values it has just computed, before they leave the registers: read back
    /// right after the step's stores, in pairs that straddle two of them, the state would wait
    /// for those stores to reach the cache (a failed store-to-load forward, some ten cycles a
    /// load).
    #[inline(always)]
    fn rk4_step(&self, sweep: &mut Self::Sweep, h: f64, y: &mut [f64; N]) -> bool
    where
        Self: Sized,
    {
        rk4_classical_step(self, &sweep.next_step(), h, y);
        super::is_bounded(y)
    }

    /// Values whose sign changes mark a switch of the right-hand side (contact opening or
    /// closing): fills `out` and returns how many are used. Default: none (a smooth system).
    fn switches(&self, _y: &[f64; N], _out: &mut [f64; MAX_SWITCHES]) -> usize {
        0
    }
}

/// The classical RK4 step y += h/6 (k1 + 2 k2 + 2 k3 + k4) over [`OdeSystem::rhs`]: the plain
/// reference that fused steps are checked against.
#[inline(always)]
pub fn rk4_classical_step<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    stages: &[S::Stage; 3],
    h: f64,
    y: &mut [f64; N],
) {
    let [s0, s1, s2] = stages;
    let k1 = sys.rhs(s0, y);
    let mut tmp = [0.0; N];
    for i in 0..N {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    let k2 = sys.rhs(s1, &tmp);
    for i in 0..N {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    let k3 = sys.rhs(s1, &tmp);
    // Fold k1, k2, k3 into k1 + 2 (k2 + k3) before the last stage, in the same order as the
    // classical formula (bit-identical): only one array stays live across the fourth
    // right-hand side instead of three, which saves register spills.
    let mut acc = [0.0; N];
    for i in 0..N {
        tmp[i] = y[i] + h * k3[i];
        acc[i] = k1[i] + 2.0 * (k2[i] + k3[i]);
    }
    let k4 = sys.rhs(s2, &tmp);
    let h6 = h / 6.0;
    for i in 0..N {
        y[i] += h6 * (acc[i] + k4[i]);
    }
}

/// Produces the stage terms of consecutive fixed steps.
pub trait StageSweep<S> {
    /// The terms at the start, midpoint and end of the next step.
    fn next_step(&mut self) -> [S; 3];

    /// The terms at the start of the next step: where the steps so far have reached.
    fn now(&self) -> S;
}

/// The stage items of an [`OdeSystem`] whose right-hand side needs only the time: `Stage = f64`
/// (the time itself) and `Sweep = TimeSweep`. Write `time_stages!();` in the impl.
#[macro_export]
macro_rules! time_stages {
    () => {
        type Stage = f64;
        type Sweep = $crate::solver::TimeSweep;

        fn stage(&self, t: f64) -> f64 {
            t
        }

        fn sweep(&self, t0: f64, h: f64) -> $crate::solver::TimeSweep {
            $crate::solver::TimeSweep::new(t0, h)
        }
    };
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

    fn now(&self) -> f64 {
        self.tau0 + self.n as f64 * self.h
    }
}
