//! Options of one simulation and the errors that stop it.

use crate::design::Joint;
use crate::model::InitialCondition;
use crate::solver::{SolverStats, Stop};

/// The integrator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// Fixed-step classical RK4 in τ (the paper's).
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with contact events (the accurate reference).
    Dopri5,
}

impl std::str::FromStr for IntegratorKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rk4" => Ok(Self::Rk4),
            "dopri5" => Ok(Self::Dopri5),
            other => Err(format!(
                "unknown integrator `{other}`: use `rk4` or `dopri5`"
            )),
        }
    }
}

/// Options of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Box-base joint; `None` uses the design's.
    pub joint: Option<Joint>,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// RK4 step in τ; for DOPRI5, the output spacing.
    pub dt_tau: f64,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// The initial condition.
    pub init: InitialCondition,
    /// An output every this many steps (1 = every step).
    pub every: usize,
    /// DOPRI5 relative and absolute tolerance.
    pub tolerance: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            joint: None,
            duration_s: 0.05,
            dt_tau: 0.01,
            integrator: IntegratorKind::Rk4,
            init: InitialCondition::Rest,
            every: 1,
            tolerance: 1e-9,
        }
    }
}

/// Why a simulation could not be set up or could not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// An option is out of range: the message gives the allowed range.
    #[error("`{option}` = {value} is out of range: {rule}")]
    BadOption {
        /// The option (command-line name).
        option: &'static str,
        /// The value given.
        value: String,
        /// The allowed range.
        rule: String,
    },
    /// The RK4 step cannot resolve the fastest mode or the fastest excitation:
    /// use a `--dt-tau` at or below the limit given.
    #[error(
        "--dt-tau {dt_tau} is too large: {reason}; use --dt-tau {limit} or less (the default is 0.01)"
    )]
    StepTooLarge {
        /// The step requested.
        dt_tau: f64,
        /// The largest step allowed.
        limit: f64,
        /// Which limit it violates.
        reason: String,
    },
    /// The integration diverged or the adaptive step collapsed; see the message for what to change.
    #[error("simulation stopped at t = {t_s:.6e} s: {stop}")]
    Stopped {
        /// Physical time reached (s).
        t_s: f64,
        /// The solver's reason.
        stop: Stop,
        /// Work done before stopping.
        stats: SolverStats,
    },
}
