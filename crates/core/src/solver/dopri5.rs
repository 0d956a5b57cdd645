//! Adaptive Dormand-Prince 5(4) with dense output and contact-switch events.
//!
//! The model's right-hand side is only C⁰ where a contact opens or closes. Each accepted step
//! is checked for a sign change of the system's switching functions, at its ends and at points
//! of its dense output inside it (a contact can open and close again within one step); the
//! earliest switch is located on the dense output by bisection and the step is cut there, so
//! that no step straddles a kink and the method keeps its order.

use super::{Integrator, MAX_SWITCHES, OdeSystem, SolverStats, Stop, check_finite};

/// How many equal parts of each accepted step the switching functions are checked at: a contact
/// that opens and closes within one part (less than a quarter of a step) can still pass unseen.
pub const SWITCH_SAMPLES_PER_STEP: usize = 4;

/// Tolerances and step limits of [`Dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component (dimensionless units: gaps).
    pub atol: f64,
    /// First step tried.
    pub h_initial: f64,
    /// Largest step allowed.
    pub h_max: f64,
    /// Smallest step allowed before giving up with [`Stop::StepTooSmall`].
    pub h_min: f64,
    /// Whether contact switches are located as events.
    pub locate_events: bool,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-9,
            h_initial: 1e-3,
            h_max: 0.5,
            h_min: 1e-12,
            locate_events: true,
        }
    }
}

// Dormand-Prince 5(4) tableau (Hairer, Nørsett & Wanner, Solving ODEs I, Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The dense-output polynomial of one accepted step on [t0, t0 + h].
#[derive(Debug, Clone, Copy)]
struct Dense<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    fn eval(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        std::array::from_fn(|i| {
            let r = &self.r;
            r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])))
        })
    }
}

/// Adaptive Dormand-Prince 5(4) with dense output and event location.
#[derive(Debug, Clone)]
pub struct Dopri5<'a, const N: usize, S: OdeSystem<N>> {
    sys: &'a S,
    opts: Dopri5Options,
    /// The time the solution (not the output) has reached.
    t_sol: f64,
    y: [f64; N],
    k1: [f64; N],
    k1_valid: bool,
    h: f64,
    dense: Option<Dense<N>>,
    /// The end of the interval on which `dense` is valid (an event may cut the step).
    dense_end: f64,
    out_tau: f64,
    /// The state at `out_tau`.
    out_y: [f64; N],
    stats: SolverStats,
}

impl<'a, const N: usize, S: OdeSystem<N>> Dopri5<'a, N, S> {
    /// A solution of `sys` from y(τ0) = y0.
    pub fn new(sys: &'a S, tau0: f64, y0: [f64; N], opts: Dopri5Options) -> Self {
        Self {
            sys,
            opts,
            t_sol: tau0,
            y: y0,
            k1: [0.0; N],
            k1_valid: false,
            h: opts.h_initial.min(opts.h_max),
            dense: None,
            dense_end: tau0,
            out_tau: tau0,
            out_y: y0,
            stats: SolverStats::default(),
        }
    }

    fn f(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.stats.rhs_evals += 1;
        self.sys.rhs(&self.sys.stage(t), y)
    }

    /// One accepted step (possibly cut at a contact switch).
    fn step(&mut self) -> Result<(), Stop> {
        if !self.k1_valid {
            let y = self.y;
            self.k1 = self.f(self.t_sol, &y);
            self.k1_valid = true;
        }
        loop {
            let h = self.h;
            if h < self.opts.h_min {
                return Err(Stop::StepTooSmall {
                    tau: self.t_sol,
                    h,
                    h_min: self.opts.h_min,
                });
            }
            let (t, y, k1) = (self.t_sol, self.y, self.k1);
            let comb = |ks: &[(&[f64; N], f64)]| -> [f64; N] {
                std::array::from_fn(|i| y[i] + h * ks.iter().map(|(k, a)| a * k[i]).sum::<f64>())
            };
            let k2 = self.f(t + C2 * h, &comb(&[(&k1, A21)]));
            let k3 = self.f(t + C3 * h, &comb(&[(&k1, A31), (&k2, A32)]));
            let k4 = self.f(t + C4 * h, &comb(&[(&k1, A41), (&k2, A42), (&k3, A43)]));
            let k5 = self.f(
                t + C5 * h,
                &comb(&[(&k1, A51), (&k2, A52), (&k3, A53), (&k4, A54)]),
            );
            let k6 = self.f(
                t + h,
                &comb(&[(&k1, A61), (&k2, A62), (&k3, A63), (&k4, A64), (&k5, A65)]),
            );
            let y1 = comb(&[(&k1, A71), (&k3, A73), (&k4, A74), (&k5, A75), (&k6, A76)]);
            let k7 = self.f(t + h, &y1);
            let mut err2 = 0.0;
            for i in 0..N {
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sc = self.opts.atol + self.opts.rtol * y[i].abs().max(y1[i].abs());
                err2 += (e / sc) * (e / sc);
            }
            let err = (err2 / N as f64).sqrt();
            if !err.is_finite() {
                self.stats.rejected += 1;
                self.h *= 0.2;
                continue;
            }
            let fac = (0.9 * crate::math::pow(err, -0.2)).clamp(0.2, 5.0);
            if err > 1.0 {
                self.stats.rejected += 1;
                self.h = h * fac.min(1.0);
                continue;
            }
            // Accepted.
            let mut r = [[0.0; N]; 5];
            for i in 0..N {
                let dy = y1[i] - y[i];
                let bspl = h * k1[i] - dy;
                r[0][i] = y[i];
                r[1][i] = dy;
                r[2][i] = bspl;
                r[3][i] = dy - h * k7[i] - bspl;
                r[4][i] = h
                    * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
            let dense = Dense { t0: t, h, r };
            self.stats.steps += 1;
            self.h = (h * fac).min(self.opts.h_max);
            let t_end = match self.opts.locate_events {
                true => self.first_switch(&dense, &y, &y1),
                false => None,
            };
            match t_end {
                Some(te) => {
                    self.stats.events += 1;
                    self.y = dense.eval(te);
                    self.t_sol = te;
                    self.k1_valid = false;
                }
                None => {
                    self.y = y1;
                    self.t_sol = t + h;
                    self.k1 = k7;
                }
            }
            self.dense = Some(dense);
            self.dense_end = self.t_sol;
            return check_finite(self.t_sol, &self.y);
        }
    }

    /// The earliest switch inside the step, as the first time just past it.
    ///
    /// The switching functions are sampled at the ends of the step and at
    /// [`SWITCH_SAMPLES_PER_STEP`] − 1 points of its dense output between them, so that a contact
    /// that opens and closes again inside one step (the ends on the same side) is found too; the
    /// first sign change is then bisected on the dense output.
    fn first_switch(&self, dense: &Dense<N>, y0: &[f64; N], y1: &[f64; N]) -> Option<f64> {
        let mut g = [[0.0; MAX_SWITCHES]; SWITCH_SAMPLES_PER_STEP + 1];
        let n = self.sys.switches(y0, &mut g[0]);
        if n == 0 {
            return None;
        }
        let t0 = dense.t0;
        let times: [f64; SWITCH_SAMPLES_PER_STEP + 1] = std::array::from_fn(|j| {
            if j == SWITCH_SAMPLES_PER_STEP {
                t0 + dense.h
            } else {
                t0 + dense.h * j as f64 / SWITCH_SAMPLES_PER_STEP as f64
            }
        });
        for j in 1..SWITCH_SAMPLES_PER_STEP {
            self.sys.switches(&dense.eval(times[j]), &mut g[j]);
        }
        self.sys.switches(y1, &mut g[SWITCH_SAMPLES_PER_STEP]);
        // The first sample interval in which any function changes sign; within it, the earliest.
        let interval = (1..=SWITCH_SAMPLES_PER_STEP)
            .find(|&j| (0..n).any(|k| (g[j - 1][k] > 0.0) != (g[j][k] > 0.0)))?;
        let tol = 1e-13 * (1.0 + t0.abs());
        let mut best: Option<f64> = None;
        for k in 0..n {
            let side0 = g[interval - 1][k] > 0.0;
            if (g[interval][k] > 0.0) == side0 {
                continue;
            }
            let (mut a, mut b) = (times[interval - 1], best.unwrap_or(times[interval]));
            // The switch must lie before the best one found so far.
            let mut gb = [0.0; MAX_SWITCHES];
            self.sys.switches(&dense.eval(b), &mut gb);
            if (gb[k] > 0.0) == side0 {
                continue;
            }
            while b - a > tol {
                let m = 0.5 * (a + b);
                let mut gm = [0.0; MAX_SWITCHES];
                self.sys.switches(&dense.eval(m), &mut gm);
                if (gm[k] > 0.0) == side0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            best = Some(b);
        }
        // A switch at the very end of the step needs no cut.
        best.filter(|&b| b < t0 + dense.h)
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N> for Dopri5<'_, N, S> {
    type Stage = S::Stage;

    fn tau(&self) -> f64 {
        self.out_tau
    }

    fn state(&self) -> &[f64; N] {
        &self.y
    }

    fn output(&self) -> &[f64; N] {
        &self.out_y
    }

    fn advance_to(&mut self, tau_target: f64) -> Result<[f64; N], Stop> {
        if tau_target < self.out_tau {
            return Err(Stop::Backwards {
                requested: tau_target,
                reached: self.out_tau,
            });
        }
        while self.t_sol < tau_target {
            self.step()?;
        }
        self.out_tau = tau_target;
        self.out_y = match &self.dense {
            Some(d)
                if self.t_sol != tau_target
                    && tau_target >= d.t0
                    && tau_target <= self.dense_end =>
            {
                d.eval(tau_target)
            }
            _ => self.y,
        };
        Ok(self.out_y)
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }
}
