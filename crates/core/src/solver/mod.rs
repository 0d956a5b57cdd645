//! Integrators for the model's ODEs behind one small stepping API.
//!
//! [`Integrator::advance_to`] moves a solution to a requested time and returns the state there;
//! it stops with a [`Stop`] that says why when the solution diverges or the step size collapses.
//! [`Rk4`] is the paper's fixed-step classical Runge-Kutta; [`Dopri5`] is an adaptive
//! Dormand-Prince 5(4) with dense output that locates every contact switch as an event.

mod dopri5;
mod rk4;
mod stop;
mod system;

pub use dopri5::{Dopri5, Dopri5Options, SWITCH_SAMPLES_PER_STEP};
pub use rk4::{Rk4, StageMode, rk4_amplification, rk4_stable_step};
pub use stop::{SolverStats, Stop};
pub use system::{MAX_SWITCHES, OdeSystem, StageSweep, TimeSweep, rk4_classical_step};

/// A solution being stepped forward in τ.
pub trait Integrator<const N: usize> {
    /// The system's time-varying terms at one instant ([`OdeSystem::Stage`]).
    type Stage;
    /// The time-varying terms at [`Integrator::tau`] when the integrator has them at no cost
    /// (a fixed-step sweep's, within rounding of [`OdeSystem::stage`]); `None` otherwise.
    #[inline]
    fn stage_now(&self) -> Option<Self::Stage> {
        None
    }
    /// The time reached: a fixed-step integrator's last step, an adaptive one's last output
    /// (its solution may run ahead of it). After an advance, the time advanced to.
    fn tau(&self) -> f64;
    /// The solution's latest state: at [`Integrator::tau`] for a fixed-step integrator, at the
    /// end of its last step for an adaptive one (which may lie past the last output).
    fn state(&self) -> &[f64; N];
    /// The state at [`Integrator::tau`], in place: after an advance, the state there, which
    /// an observer reads where the step stored it, without a copy between.
    fn output(&self) -> &[f64; N];
    /// Advances to `tau_target` (≥ the current output time) and returns the state there.
    fn advance_to(&mut self, tau_target: f64) -> Result<[f64; N], Stop>;
    /// Advances to `tau_target`, which is `steps` fixed steps from the start of a fixed-step
    /// integrator's grid: the same as [`Integrator::advance_to`] (the default), without the
    /// division and rounding that find the step count from the time (per output, they cost
    /// a fixed-step run a tenth of its time).
    #[inline]
    fn advance_to_step(&mut self, tau_target: f64, steps: u64) -> Result<[f64; N], Stop> {
        let _ = steps;
        self.advance_to(tau_target)
    }
    /// Counts of work done so far.
    fn stats(&self) -> SolverStats;
}

/// Largest |y| still considered a bounded solution: a dimensionless displacement of 1e8 gaps.
pub const DIVERGENCE_LIMIT: f64 = 1.0e8;

/// Whether every component of `y` is below [`DIVERGENCE_LIMIT`] in magnitude (false for NaN).
/// A few packed compares: `<` is false for NaN and ±∞, so this accepts exactly the states that
/// the integrators' divergence report ([`Stop::Diverged`]) accepts.
#[inline(always)]
pub fn is_bounded<const N: usize>(y: &[f64; N]) -> bool {
    y.iter()
        .fold(true, |ok, v| ok & (v.abs() < DIVERGENCE_LIMIT))
}

/// Checks a state for divergence after a step that ended at τ.
#[inline]
pub(crate) fn check_finite<const N: usize>(tau: f64, y: &[f64; N]) -> Result<(), Stop> {
    // It runs after every step, so the search (kept for the report) stays out of line.
    if is_bounded(y) {
        return Ok(());
    }
    diverged(tau, y)
}

/// [`check_finite`] given the bound a step reported ([`OdeSystem::rk4_step`]): nothing to load
/// when the state is bounded, the report (out of line) when it is not.
#[inline]
pub(crate) fn check_reported<const N: usize>(
    tau: f64,
    bounded: bool,
    y: &[f64; N],
) -> Result<(), Stop> {
    if bounded { Ok(()) } else { diverged(tau, y) }
}

/// The report of a state that failed [`check_finite`]: its largest (or first NaN) component.
#[cold]
#[inline(never)]
fn diverged<const N: usize>(tau: f64, y: &[f64; N]) -> Result<(), Stop> {
    let mut max_abs = 0.0_f64;
    let mut worst = 0;
    for (i, v) in y.iter().enumerate() {
        let a = v.abs();
        if a.is_nan() || a > max_abs {
            max_abs = a;
            worst = i;
        }
    }
    if max_abs.is_finite() && max_abs < DIVERGENCE_LIMIT {
        Ok(())
    } else {
        Err(Stop::Diverged {
            tau,
            component: worst,
            value: y[worst],
            state: y.to_vec(),
        })
    }
}
