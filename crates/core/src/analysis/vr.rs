//! Vibrational resonance (MODEL.md 8, the paper's Formula 13): the response gain Q of one output
//! coordinate at the low interference frequency, with the high-frequency interference on.
//!
//! For one run with F_int = F_L cos(ω_L t) + F_H cos(ω_H t) on the box,
//! B_s = (2/mT) ∫ x̄ sin(Ω_L τ) dτ and B_c = (2/mT) ∫ x̄ cos(Ω_L τ) dτ over m whole periods
//! T = 2π/Ω_L after a discarded transient, and Q = sqrt(B_s² + B_c²) / f_L with
//! f_L = F_L / (k_m1 b): the same normalisation for every design (b the model's length scale, so
//! Q = X k_m1 / F_L in SI, whatever b is).
//!
//! Each run's step divides T exactly (N steps per period), so the samples of every period fall at
//! the same phases; the integrals are the trapezoid rule over those samples, which for whole
//! periods equals the rectangle rule and rejects a constant offset (gravity, load) exactly.
//! The step is the largest that [`Simulation::new`] admits for that run (or a chosen cap).
//!
//! [`QMap`] evaluates a grid of (ω_H, ω_L) and [`QCurve`] a list of F_H in parallel with rayon;
//! every cell is an independent run, so the results do not depend on the thread count, nor on
//! which cells are computed together: a shard ([`super::shard::Shard`]) computes its cells
//! alone and the merged shards equal the whole map bit for bit.

use std::f64::consts::TAU;

use rayon::prelude::*;

use crate::design::{Design, DesignParams, Joint};
use crate::engine::{
    Horizon, Observer, Output, RunReport, SimOptions, Simulation, SimulationError, Start,
    StepLimit, batch_groups, rk4_stability_limit, run_batch, step_limit_given,
};
use crate::error::{ErrorKind, Kinded, OptionField};
use crate::model::{Dof, InitialCondition, LumpedMasses, MassError, MassResolver, Model};

/// Why a resonance run could not be set up or finished.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VrError {
    /// An option is out of range: the message names it and the allowed range.
    #[error("{option} = {value} is out of range: {rule}")]
    BadOption {
        /// The option.
        option: OptionField,
        /// The value given.
        value: String,
        /// The allowed range.
        rule: String,
    },
    /// The design's masses could not be resolved.
    #[error(transparent)]
    Masses(#[from] MassError),
    /// One cell's simulation failed (bad step, divergence).
    #[error("Q at ω_H = {omega_h_rad_s} rad/s, ω_L = {omega_l_rad_s} rad/s, F_H = {f_high_n} N")]
    Simulation {
        /// High interference frequency (rad/s).
        omega_h_rad_s: f64,
        /// Low interference frequency (rad/s).
        omega_l_rad_s: f64,
        /// High interference amplitude (N).
        f_high_n: f64,
        /// The simulation's error.
        #[source]
        source: SimulationError,
    },
}

impl Kinded for VrError {
    fn kind(&self) -> ErrorKind {
        match self {
            VrError::BadOption { .. } => ErrorKind::BadInput,
            VrError::Simulation { source, .. } => source.kind(),
            VrError::Masses(e) => e.kind(),
        }
    }
}

fn bad(option: OptionField, value: impl std::fmt::Display, rule: &str) -> VrError {
    VrError::BadOption {
        option,
        value: value.to_string(),
        rule: rule.to_string(),
    }
}

/// How many runs measure each Q, from starts perturbed by a stated, reproducible amount.
///
/// Where the contacts rattle the response is chaotic (MODEL.md 10): one run's Q changes by a
/// factor of 2-5 with a 1e-11 m change of its start. An ensemble of N runs starts run k from
/// the options' initial state with δ̄1(0) moved by `spread · (2k/(N-1) - 1)` (k = 0..N-1, evenly
/// from -spread to +spread; one run is not perturbed), and reports the mean and the standard
/// deviation of its Q.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ensemble {
    /// Runs per Q, ≥ 1.
    pub runs: usize,
    /// The largest change of δ̄1(0), in units of the length scale b (the stage-1 half backlash):
    /// 5e-7 by default, 5e-11 m for the built-in designs.
    pub spread: f64,
}

impl Default for Ensemble {
    fn default() -> Self {
        Self {
            runs: 1,
            spread: DEFAULT_ENSEMBLE_SPREAD,
        }
    }
}

/// The default largest perturbation of δ̄1(0) of an ensemble (units of b), as in MODEL.md 10.
pub const DEFAULT_ENSEMBLE_SPREAD: f64 = 5e-7;

impl Ensemble {
    /// The change of δ̄1(0) of each run, in order.
    pub fn offsets(&self) -> Vec<f64> {
        match self.runs {
            0 | 1 => vec![0.0],
            n => (0..n)
                .map(|k| self.spread * (2.0 * k as f64 / (n - 1) as f64 - 1.0))
                .collect(),
        }
    }
}

/// How each Q is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QOptions {
    /// Box-base joint (the maps of MODEL.md 10 use `Rigid`).
    pub joint: Joint,
    /// Low-frequency amplitude F_L (N), > 0.
    pub f_low_n: f64,
    /// Whole low-frequency periods m that are integrated, ≥ 1.
    pub periods: usize,
    /// Whole low-frequency periods discarded first, ≥ 0 ...
    pub transient_periods: usize,
    /// ... and at least this much physical time (s), rounded up to whole periods: the box mode
    /// decays over about 1/(ζ ω) ≈ 15 ms, which is many short periods at a high ω_L.
    pub min_transient_s: f64,
    /// The initial condition of every run.
    pub init: InitialCondition,
    /// The largest step in τ to use; `f64::INFINITY` = the largest the simulation admits.
    pub max_dt_tau: f64,
    /// The coordinate measured (x̄2 by default, the paper's choice).
    pub output: Dof,
    /// Runs per Q (one by default).
    pub ensemble: Ensemble,
}

impl Default for QOptions {
    fn default() -> Self {
        Self {
            joint: Joint::Rigid,
            f_low_n: 100.0,
            periods: 4,
            transient_periods: 2,
            min_transient_s: 0.05,
            init: InitialCondition::Static,
            max_dt_tau: f64::INFINITY,
            output: Dof::X2,
            ensemble: Ensemble::default(),
        }
    }
}

impl QOptions {
    /// Checks the ranges.
    pub fn check(&self) -> Result<(), VrError> {
        if !(self.f_low_n.is_finite() && self.f_low_n > 0.0) {
            return Err(bad(
                OptionField::FLow,
                self.f_low_n,
                "a force in N > 0 (default 100)",
            ));
        }
        if self.periods == 0 || self.periods > 10_000 {
            return Err(bad(
                OptionField::Periods,
                self.periods,
                "a whole number 1..=10000",
            ));
        }
        if self.transient_periods > 100_000 {
            return Err(bad(
                OptionField::TransientPeriods,
                self.transient_periods,
                "a whole number 0..=100000",
            ));
        }
        if !(self.min_transient_s.is_finite() && (0.0..=100.0).contains(&self.min_transient_s)) {
            return Err(bad(
                OptionField::MinTransient,
                self.min_transient_s,
                "a time in s, 0..=100",
            ));
        }
        if self.max_dt_tau.is_nan() || self.max_dt_tau <= 0.0 {
            return Err(bad(OptionField::MaxDtTau, self.max_dt_tau, "a step > 0"));
        }
        if !(1..=10_000).contains(&self.ensemble.runs) {
            return Err(bad(
                OptionField::Ensemble,
                self.ensemble.runs,
                "a whole number of runs 1..=10000",
            ));
        }
        if !(self.ensemble.spread.is_finite() && (0.0..=1.0).contains(&self.ensemble.spread)) {
            return Err(bad(
                OptionField::EnsembleSpread,
                self.ensemble.spread,
                "a perturbation of δ̄1(0) in units of the half backlash, 0..=1 (default 5e-7)",
            ));
        }
        Ok(())
    }
}

/// The low-frequency Fourier coefficients of a signal sampled N times per period over m whole
/// periods (the trapezoid rule over the m N + 1 samples from the first period's start to the
/// last one's end).
#[derive(Debug, Clone)]
pub struct Projector {
    sin: Vec<f64>,
    cos: Vec<f64>,
    total: usize,
    pushed: usize,
    /// `pushed` modulo the samples per period, kept by counting: a division per sample cost a
    /// batched Q map about a fifth of its time.
    phase: usize,
    s: f64,
    c: f64,
}

impl Projector {
    /// A projector for `steps_per_period` ≥ 1 samples per period over `periods` ≥ 1 periods.
    pub fn new(steps_per_period: usize, periods: usize) -> Self {
        let n = steps_per_period.max(1);
        let (sin, cos) = (0..n)
            .map(|k| crate::math::sin_cos(TAU * k as f64 / n as f64))
            .unzip();
        Self {
            sin,
            cos,
            total: n * periods.max(1),
            pushed: 0,
            phase: 0,
            s: 0.0,
            c: 0.0,
        }
    }

    /// The number of samples expected, m N + 1.
    pub fn samples_expected(&self) -> usize {
        self.total + 1
    }

    /// Adds the next sample (phase k / N of a period); samples beyond the last are ignored.
    #[inline]
    pub fn push(&mut self, x: f64) {
        let k = self.pushed;
        if k > self.total {
            return;
        }
        let w = if k == 0 || k == self.total { 0.5 } else { 1.0 };
        let j = self.phase;
        self.s += w * x * self.sin[j];
        self.c += w * x * self.cos[j];
        self.pushed += 1;
        self.phase = if j + 1 == self.sin.len() { 0 } else { j + 1 };
    }

    /// Whether every sample has been pushed.
    pub fn is_complete(&self) -> bool {
        self.pushed > self.total
    }

    /// (B_s, B_c) = (2/mT) ∫ x (sin, cos)(Ω τ) dτ.
    pub fn coefficients(&self) -> (f64, f64) {
        let scale = 2.0 / self.total as f64;
        (scale * self.s, scale * self.c)
    }
}

/// One measured Q and how it was measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QPoint {
    /// High interference frequency (rad/s).
    pub omega_h_rad_s: f64,
    /// Low interference frequency (rad/s).
    pub omega_l_rad_s: f64,
    /// High interference amplitude (N).
    pub f_high_n: f64,
    /// The gain Q = sqrt(B_s² + B_c²) / f_L.
    pub q: f64,
    /// B_s (dimensionless, x̄ units).
    pub b_s: f64,
    /// B_c (dimensionless, x̄ units).
    pub b_c: f64,
    /// The step used (τ).
    pub dt_tau: f64,
    /// Steps per low-frequency period N.
    pub steps_per_period: usize,
    /// Whole periods discarded.
    pub transient_periods: usize,
    /// The change of δ̄1(0) this run started from (units of b).
    pub start_offset: f64,
}

/// The runs of one case (a map cell, an F_H of a curve): one, or an ensemble from perturbed
/// starts ([`Ensemble`]), in the ensemble's order.
#[derive(Debug, Clone, PartialEq)]
pub struct QCase {
    /// The runs, at least one.
    pub runs: Vec<QPoint>,
}

impl QCase {
    fn first(&self) -> &QPoint {
        &self.runs[0]
    }

    /// High interference frequency (rad/s).
    pub fn omega_h_rad_s(&self) -> f64 {
        self.first().omega_h_rad_s
    }

    /// Low interference frequency (rad/s).
    pub fn omega_l_rad_s(&self) -> f64 {
        self.first().omega_l_rad_s
    }

    /// High interference amplitude (N).
    pub fn f_high_n(&self) -> f64 {
        self.first().f_high_n
    }

    /// The mean Q of the runs (the Q of the one run without an ensemble).
    pub fn q(&self) -> f64 {
        self.runs.iter().map(|p| p.q).sum::<f64>() / self.runs.len() as f64
    }

    /// The sample standard deviation of the runs' Q (n - 1 in the denominator); 0 for one run.
    pub fn q_std(&self) -> f64 {
        let n = self.runs.len();
        if n < 2 {
            return 0.0;
        }
        let mean = self.q();
        let ss: f64 = self.runs.iter().map(|p| (p.q - mean).powi(2)).sum();
        (ss / (n - 1) as f64).sqrt()
    }

    /// The standard error of the mean, std / √n.
    pub fn q_standard_error(&self) -> f64 {
        self.q_std() / (self.runs.len() as f64).sqrt()
    }

    /// The smallest and the largest Q of the runs.
    pub fn q_range(&self) -> (f64, f64) {
        self.runs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.q), hi.max(p.q))
            })
    }
}

/// One design set up for Q measurements: its parameters, joint and gear masses.
#[derive(Debug, Clone)]
pub struct VrSetup {
    params: DesignParams,
    masses: Option<LumpedMasses>,
    /// The mesh stiffness, resolved once for every cell (it does not depend on interference).
    mesh: [crate::stiffness::StageSeries; 2],
    options: QOptions,
    /// ω_n of the design (rad/s), from a model without interference.
    omega_n_rad_s: f64,
    /// f_L = F_L / (k_m1 b).
    f_low: f64,
    /// RK4's stability limit of the design's linear system, which no cell's interference
    /// changes: computed once ([`step_limit_given`]).
    stability: Option<StepLimit>,
}

impl VrSetup {
    /// Sets up `design` (its interference section is replaced cell by cell), its masses
    /// resolved by `masses`.
    pub fn new(
        design: &Design,
        masses: &dyn MassResolver,
        options: QOptions,
    ) -> Result<Self, VrError> {
        options.check()?;
        let model = Model::of(design, options.joint, masses)?;
        let params = design.params();
        let masses = Some(model.physical.masses);
        let p = &model.physical;
        let f_low = options.f_low_n / (p.mesh_stiffness_n_per_m[0] * p.length_scale_m());
        let stability = rk4_stability_limit(&model);
        Ok(Self {
            stability,
            omega_n_rad_s: p.omega_n_rad_s(),
            params: params.clone(),
            masses,
            mesh: std::array::from_fn(|j| crate::stiffness::StageSeries {
                mean_n_per_m: p.mesh_stiffness_n_per_m[j],
                series: p.mesh_stiffness_series[j],
            }),
            options,
            f_low,
        })
    }

    /// The options.
    pub fn options(&self) -> &QOptions {
        &self.options
    }

    /// The design's ω_n (rad/s), the time scale of τ.
    pub fn omega_n_rad_s(&self) -> f64 {
        self.omega_n_rad_s
    }

    /// The normalising force f_L = F_L / (k_m1 b).
    pub fn f_low(&self) -> f64 {
        self.f_low
    }

    /// The design's parameters (without interference).
    pub fn params(&self) -> &DesignParams {
        &self.params
    }

    fn model(&self, omega_h_rad_s: f64, omega_l_rad_s: f64, f_high_n: f64) -> Model {
        let mut p = self.params().clone();
        p.interference.low_amplitude_n = self.options.f_low_n;
        p.interference.low_frequency_rad_s = omega_l_rad_s;
        p.interference.high_amplitude_n = f_high_n;
        p.interference.high_frequency_rad_s = omega_h_rad_s;
        Model::with_mesh_stiffness(&p, self.options.joint, self.masses, self.mesh)
    }

    /// Q with interference at ω_H, ω_L (rad/s) and F_H (N): the options' ensemble of runs.
    pub fn q_case(
        &self,
        omega_h_rad_s: f64,
        omega_l_rad_s: f64,
        f_high_n: f64,
    ) -> Result<QCase, VrError> {
        let runs = self
            .options
            .ensemble
            .offsets()
            .into_iter()
            .map(|offset| self.q_run(omega_h_rad_s, omega_l_rad_s, f_high_n, offset))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(QCase { runs })
    }

    /// Q of one run with interference at ω_H, ω_L (rad/s) and F_H (N), unperturbed.
    pub fn q(
        &self,
        omega_h_rad_s: f64,
        omega_l_rad_s: f64,
        f_high_n: f64,
    ) -> Result<QPoint, VrError> {
        self.q_run(omega_h_rad_s, omega_l_rad_s, f_high_n, 0.0)
    }

    /// Q of one run from the options' initial state with δ̄1(0) moved by `start_offset`.
    pub fn q_run(
        &self,
        omega_h_rad_s: f64,
        omega_l_rad_s: f64,
        f_high_n: f64,
        start_offset: f64,
    ) -> Result<QPoint, VrError> {
        let plan = self.plan(omega_h_rad_s, omega_l_rad_s, f_high_n, start_offset)?;
        let mut watch = plan.watch();
        let report = plan.sim.run_from(plan.start, &mut watch);
        plan.finish(report, &watch)
    }

    /// The simulation of one run, its start and what watches it, not yet run.
    fn plan(
        &self,
        omega_h_rad_s: f64,
        omega_l_rad_s: f64,
        f_high_n: f64,
        start_offset: f64,
    ) -> Result<QRun, VrError> {
        if !(omega_l_rad_s.is_finite() && omega_l_rad_s > 0.0) {
            return Err(bad(
                OptionField::OmegaL,
                omega_l_rad_s,
                "a frequency in rad/s > 0",
            ));
        }
        if !(omega_h_rad_s.is_finite() && omega_h_rad_s >= 0.0) {
            return Err(bad(
                OptionField::OmegaH,
                omega_h_rad_s,
                "a frequency in rad/s >= 0",
            ));
        }
        if !(f_high_n.is_finite() && f_high_n >= 0.0) {
            return Err(bad(OptionField::FHigh, f_high_n, "a force in N >= 0"));
        }
        let fail = |source| VrError::Simulation {
            omega_h_rad_s,
            omega_l_rad_s,
            f_high_n,
            source,
        };
        let o = &self.options;
        let wn = self.omega_n_rad_s;
        let period_tau = TAU * wn / omega_l_rad_s;
        if period_tau / o.max_dt_tau.min(period_tau) > 1e8 {
            return Err(bad(
                OptionField::OmegaL,
                omega_l_rad_s,
                "at most 1e8 steps per low-frequency period",
            ));
        }
        let min_transient_tau = o.min_transient_s * wn;
        let model = self.model(omega_h_rad_s, omega_l_rad_s, f_high_n);
        // The largest step the simulation admits, capped by the options, that divides T.
        let limit = step_limit_given(&model, self.stability.clone());
        let admitted = limit.as_ref().map_or(f64::INFINITY, |l| l.dt_tau);
        let n = (period_tau / o.max_dt_tau.min(admitted)).ceil().max(1.0) as usize;
        let dt_tau = period_tau / n as f64;
        let k = o
            .transient_periods
            .max((min_transient_tau / period_tau).ceil() as usize);
        let steps = (k + o.periods) * n;
        let sim = Simulation::with_step_limit(
            model,
            SimOptions {
                joint: Some(o.joint),
                horizon: Horizon::Steps(steps as u64),
                dt_tau,
                init: o.init,
                every: 1,
                ..SimOptions::default()
            },
            limit,
        )
        .map_err(fail)?;
        let mut start = sim.initial();
        start.state.0[Dof::Delta1.index()] += start_offset;
        Ok(QRun {
            sim,
            start,
            first: (k * n) as u64,
            dof: o.output,
            periods: o.periods,
            point: QPoint {
                omega_h_rad_s,
                omega_l_rad_s,
                f_high_n,
                q: f64::NAN,
                b_s: f64::NAN,
                b_c: f64::NAN,
                dt_tau,
                steps_per_period: n,
                transient_periods: k,
                start_offset,
            },
            f_low: self.f_low,
        })
    }
}

/// What watches a Q run: the output coordinate projected after the transient.
#[derive(Debug, Clone)]
struct Watch {
    first: u64,
    dof: Dof,
    proj: Projector,
}

impl Observer for Watch {
    #[inline]
    fn observe(&mut self, out: &Output<'_>) -> std::ops::ControlFlow<()> {
        if out.step >= self.first {
            self.proj.push(out.state.position(self.dof));
        }
        std::ops::ControlFlow::Continue(())
    }
}

/// One Q run set up: its simulation, start and what it measures, and the point it will
/// measure. Its observer (whose projection tables grow with the steps per period) is made only
/// when it runs, so that many runs set up at once stay small.
struct QRun {
    sim: Simulation,
    start: Start,
    first: u64,
    dof: Dof,
    periods: usize,
    point: QPoint,
    f_low: f64,
}

impl QRun {
    /// The run's observer.
    fn watch(&self) -> Watch {
        Watch {
            first: self.first,
            dof: self.dof,
            proj: Projector::new(self.point.steps_per_period, self.periods),
        }
    }

    /// The measured point, from the run's report and observer.
    fn finish(
        self,
        report: Result<RunReport, SimulationError>,
        watch: &Watch,
    ) -> Result<QPoint, VrError> {
        let p = self.point;
        report.map_err(|source| VrError::Simulation {
            omega_h_rad_s: p.omega_h_rad_s,
            omega_l_rad_s: p.omega_l_rad_s,
            f_high_n: p.f_high_n,
            source,
        })?;
        let (b_s, b_c) = watch.proj.coefficients();
        Ok(QPoint {
            q: crate::math::hypot(b_s, b_c) / self.f_low,
            b_s,
            b_c,
            ..p
        })
    }
}

/// Runs set up at a time by [`compute_cases`], per thread: enough batches for every thread,
/// few enough that their simulations (about 5.6 kB each) stay small.
const PLAN_CHUNK_RUNS_PER_THREAD: usize = 64;

/// Runs `plans` (any number) in batches of up to four runs of the same step count
/// ([`batch_groups`]),
/// in parallel, and returns their points in the plans' order. Each run's point is bit for bit
/// what it gives alone ([`run_batch`]), so how runs are grouped changes only the speed.
fn run_plans(plans: Vec<QRun>, done: impl Fn(usize) + Sync) -> Vec<Result<QPoint, VrError>> {
    let sims: Vec<&Simulation> = plans.iter().map(|p| &p.sim).collect();
    let groups = batch_groups(&sims, rayon::current_num_threads());
    let mut slots: Vec<Option<QRun>> = plans.into_iter().map(Some).collect();
    let batches: Vec<Vec<(usize, QRun)>> = groups
        .iter()
        .map(|g| {
            g.iter()
                .filter_map(|&i| slots[i].take().map(|p| (i, p)))
                .collect()
        })
        .collect();
    let mut points: Vec<(usize, Result<QPoint, VrError>)> = batches
        .into_par_iter()
        .flat_map_iter(|batch| {
            let (index, plans): (Vec<usize>, Vec<QRun>) = batch.into_iter().unzip();
            let mut runs: Vec<(&Simulation, Start, Watch)> =
                plans.iter().map(|p| (&p.sim, p.start, p.watch())).collect();
            let reports = run_batch(&mut runs);
            let watches: Vec<Watch> = runs.into_iter().map(|r| r.2).collect();
            let out: Vec<(usize, Result<QPoint, VrError>)> = index
                .into_iter()
                .zip(plans)
                .zip(watches.into_iter().zip(reports))
                .map(|((i, plan), (watch, report))| {
                    done(i);
                    (i, plan.finish(report, &watch))
                })
                .collect();
            out
        })
        .collect();
    points.sort_by_key(|(i, _)| *i);
    points.into_iter().map(|(_, p)| p).collect()
}

/// An evenly spaced list of values from `min` to `max` inclusive (`count` ≥ 1; one value = min).
pub fn linspace(min: f64, max: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![min],
        _ => (0..count)
            .map(|i| min + (max - min) * i as f64 / (count - 1) as f64)
            .collect(),
    }
}

/// A grid of (ω_H, ω_L) in rad/s; cells are numbered ω_L-major: cell i has ω_L index
/// i / n_h and ω_H index i % n_h (image rows are ω_L, columns ω_H).
#[derive(Debug, Clone, PartialEq)]
pub struct QGrid {
    /// High frequencies ω_H (rad/s), ascending.
    pub omega_h_rad_s: Vec<f64>,
    /// Low frequencies ω_L (rad/s), ascending.
    pub omega_l_rad_s: Vec<f64>,
    /// The high-frequency amplitude F_H of every cell (N).
    pub f_high_n: f64,
}

impl QGrid {
    /// `n_h` × `n_l` cells spanning [ω_H min, max] × [ω_L min, max] evenly.
    pub fn new(
        omega_h_rad_s: (f64, f64),
        omega_l_rad_s: (f64, f64),
        n_h: usize,
        n_l: usize,
        f_high_n: f64,
    ) -> Result<Self, VrError> {
        if n_h == 0 || n_l == 0 || n_h * n_l > 1 << 20 {
            return Err(bad(
                OptionField::Grid,
                format!("{n_h} × {n_l}"),
                "at least one cell of ω_H and of ω_L, at most 2^20 cells",
            ));
        }
        for (option, (lo, hi), zero_ok) in [
            (OptionField::OmegaH, omega_h_rad_s, true),
            (OptionField::OmegaL, omega_l_rad_s, false),
        ] {
            let ok_lo = lo.is_finite() && (lo > 0.0 || (zero_ok && lo == 0.0));
            if !(ok_lo && hi.is_finite() && hi >= lo) {
                return Err(bad(
                    option,
                    format!("{lo}..{hi}"),
                    "a range of rad/s with 0 < min <= max",
                ));
            }
        }
        if !(f_high_n.is_finite() && f_high_n >= 0.0) {
            return Err(bad(OptionField::FHigh, f_high_n, "a force in N >= 0"));
        }
        Ok(Self {
            omega_h_rad_s: linspace(omega_h_rad_s.0, omega_h_rad_s.1, n_h),
            omega_l_rad_s: linspace(omega_l_rad_s.0, omega_l_rad_s.1, n_l),
            f_high_n,
        })
    }

    /// The number of cells.
    pub fn cells(&self) -> usize {
        self.omega_h_rad_s.len() * self.omega_l_rad_s.len()
    }

    /// (ω_H, ω_L) of cell `i`.
    pub fn cell(&self, i: usize) -> (f64, f64) {
        let n_h = self.omega_h_rad_s.len();
        (self.omega_h_rad_s[i % n_h], self.omega_l_rad_s[i / n_h])
    }
}

/// Computes the cases (ω_H, ω_L, F_H) of `cases` with every run of the ensemble in parallel,
/// calling `progress` once per case; every run is independent and deterministic, so the results
/// do not depend on the thread count, and they come back in the cases' order.
fn compute_cases(
    res: &VrSetup,
    cases: &[(f64, f64, f64)],
    progress: Option<&(dyn Fn() + Sync)>,
) -> Result<Vec<QCase>, VrError> {
    let offsets = res.options.ensemble.offsets();
    let runs = offsets.len();
    // A case is done when its last run is.
    let left: Vec<std::sync::atomic::AtomicUsize> = (0..cases.len())
        .map(|_| std::sync::atomic::AtomicUsize::new(runs))
        .collect();
    let done = |i: usize| {
        if left[i / runs].fetch_sub(1, std::sync::atomic::Ordering::Relaxed) == 1
            && let Some(f) = progress
        {
            f();
        }
    };
    // Set up and run in chunks, so that a big map holds a chunk's simulations at a time.
    let total = cases.len() * runs;
    let mut points = Vec::with_capacity(total);
    let chunk_runs = PLAN_CHUNK_RUNS_PER_THREAD * rayon::current_num_threads().max(1);
    for chunk in (0..total).collect::<Vec<_>>().chunks(chunk_runs) {
        let plans = chunk
            .par_iter()
            .map(|&i| {
                let (wh, wl, fh) = cases[i / runs];
                res.plan(wh, wl, fh, offsets[i % runs])
            })
            .collect::<Result<Vec<_>, _>>()?;
        let first = chunk[0];
        for p in run_plans(plans, |j| done(first + j)) {
            points.push(p?);
        }
    }
    Ok(points
        .chunks(runs)
        .map(|c| QCase { runs: c.to_vec() })
        .collect())
}

/// Q over a (ω_H, ω_L) grid for one design, or over some of its cells.
#[derive(Debug, Clone, PartialEq)]
pub struct QMap {
    /// The grid.
    pub grid: QGrid,
    /// The cells computed, in increasing order (all of them unless sharded).
    pub cells: Vec<usize>,
    /// The measurements of those cells, in the same order.
    pub cases: Vec<QCase>,
}

impl QMap {
    /// Computes the cells `cells` of `grid` (those beyond it left out) in parallel (in the
    /// current rayon pool), calling `progress` once after each cell.
    pub fn compute(
        res: &VrSetup,
        grid: &QGrid,
        cells: impl IntoIterator<Item = usize>,
        progress: Option<&(dyn Fn() + Sync)>,
    ) -> Result<Self, VrError> {
        let mut cells: Vec<usize> = cells.into_iter().filter(|&i| i < grid.cells()).collect();
        cells.sort_unstable();
        cells.dedup();
        let list: Vec<(f64, f64, f64)> = cells
            .iter()
            .map(|&i| {
                let (wh, wl) = grid.cell(i);
                (wh, wl, grid.f_high_n)
            })
            .collect();
        Ok(Self {
            grid: grid.clone(),
            cells,
            cases: compute_cases(res, &list, progress)?,
        })
    }

    /// Q (the ensemble mean) of every cell of the grid, ω_L-major; NaN where not computed
    /// (other shards).
    pub fn q_grid(&self) -> Vec<f64> {
        self.grid_of(QCase::q)
    }

    /// The standard deviation of Q over each cell's ensemble, as [`QMap::q_grid`].
    pub fn q_std_grid(&self) -> Vec<f64> {
        self.grid_of(QCase::q_std)
    }

    fn grid_of(&self, f: impl Fn(&QCase) -> f64) -> Vec<f64> {
        let mut q = vec![f64::NAN; self.grid.cells()];
        for (&i, c) in self.cells.iter().zip(&self.cases) {
            q[i] = f(c);
        }
        q
    }

    /// The cell with the largest (mean) Q computed, if any.
    pub fn peak(&self) -> Option<&QCase> {
        self.cases
            .iter()
            .filter(|c| c.q().is_finite())
            .max_by(|a, b| a.q().total_cmp(&b.q()))
    }
}

/// Q over a list of F_H at fixed ω_H, ω_L: the resonance signature.
#[derive(Debug, Clone, PartialEq)]
pub struct QCurve {
    /// High interference frequency (rad/s).
    pub omega_h_rad_s: f64,
    /// Low interference frequency (rad/s).
    pub omega_l_rad_s: f64,
    /// One case per F_H, in the order given.
    pub cases: Vec<QCase>,
}

impl QCurve {
    /// Computes Q at every F_H (N) in parallel, calling `progress` after each.
    pub fn compute(
        res: &VrSetup,
        omega_h_rad_s: f64,
        omega_l_rad_s: f64,
        f_high_n: &[f64],
        progress: Option<&(dyn Fn() + Sync)>,
    ) -> Result<Self, VrError> {
        let list: Vec<(f64, f64, f64)> = f_high_n
            .iter()
            .map(|&fh| (omega_h_rad_s, omega_l_rad_s, fh))
            .collect();
        Ok(Self {
            omega_h_rad_s,
            omega_l_rad_s,
            cases: compute_cases(res, &list, progress)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{IntegratorKind, step_limit};
    use crate::model::FileMasses;

    /// The stability limit computed once per design is the one each cell's model has: the
    /// step limits of a cell with and without the shortcut are equal, on both joints.
    #[test]
    fn the_shared_stability_limit_is_each_cells_own() {
        for name in ["ordinary", "lightweight", "ordinary-geometric"] {
            for joint in [Joint::Flexible, Joint::Rigid] {
                let d = Design::builtin(name).expect("built-in");
                let res = VrSetup::new(
                    &d,
                    &FileMasses,
                    QOptions {
                        joint,
                        ..QOptions::default()
                    },
                )
                .expect("valid");
                for (wh, wl, fh) in [
                    (0.0, 300.0, 0.0),
                    (26_000.0, 2600.0, 1000.0),
                    (1.5e5, 900.0, 5e4),
                ] {
                    let model = res.model(wh, wl, fh);
                    assert_eq!(
                        step_limit_given(&model, res.stability.clone()),
                        step_limit(&model, IntegratorKind::Rk4),
                        "{name} {joint} {wh} {wl} {fh}"
                    );
                }
            }
        }
    }
}
