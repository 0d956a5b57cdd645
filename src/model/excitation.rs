//! The time-varying terms of the reduced form: mesh and bearing stiffness, transmission error,
//! interference. Evaluated either exactly at any τ, or for fixed steps by rotating phasors,
//! which avoids 21 cosines per RK4 step (the dominant cost of a naive step).

use super::Dimensionless;

/// Number of excitation frequencies: Ω_e1, Ω_e2, Ω_15, Ω_25, Ω_45, Ω_L, Ω_H.
const N_FREQ: usize = 7;

/// Steps between exact re-evaluations of the phasors; keeps the rotation's rounding below 1e-13.
const RESEED_STEPS: u64 = 64;

/// The time-dependent coefficients of the reduced equations at one instant τ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stage {
    /// Mesh stiffness factors [1 + ε1 cos Ω_e1 τ, κ2 (1 + ε2 cos Ω_e2 τ)].
    pub k_mesh: [f64; 2],
    /// Bearing stiffness factors κ_i5 (1 + ε_i5 cos Ω_i5 τ).
    pub k_bearing: [f64; 3],
    /// Transmission-error accelerations ē_j Ω_ej² cos(Ω_ej τ + φ_j).
    pub te_accel: [f64; 2],
    /// Interference force on the box f_L cos Ω_L τ + f_H cos Ω_H τ.
    pub f_interference: f64,
}

/// Evaluates the time-varying terms of one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    omega: [f64; N_FREQ],
    eps_mesh: [f64; 2],
    kappa_mesh: [f64; 2],
    kappa_b: [f64; 3],
    eps_b: [f64; 3],
    te_amp: [f64; 2],
    te_cos_phi: [f64; 2],
    te_sin_phi: [f64; 2],
    f_int: [f64; 2],
}

type Phasors = [(f64, f64); N_FREQ];

impl Excitation {
    /// The excitation of a set of dimensionless coefficients.
    pub fn new(d: &Dimensionless) -> Self {
        Self {
            omega: [
                d.omega_mesh[0],
                d.omega_mesh[1],
                d.omega_b[0],
                d.omega_b[1],
                d.omega_b[2],
                d.omega_int[0],
                d.omega_int[1],
            ],
            eps_mesh: d.eps_mesh,
            kappa_mesh: [1.0, d.kappa2],
            kappa_b: d.kappa_b,
            eps_b: d.eps_b,
            te_amp: [
                d.e_bar[0] * d.omega_mesh[0] * d.omega_mesh[0],
                d.e_bar[1] * d.omega_mesh[1] * d.omega_mesh[1],
            ],
            te_cos_phi: d.phi.map(f64::cos),
            te_sin_phi: d.phi.map(f64::sin),
            f_int: d.f_int,
        }
    }

    fn phasors_at(&self, tau: f64) -> Phasors {
        self.omega.map(|w| {
            let (s, c) = (w * tau).sin_cos();
            (c, s)
        })
    }

    #[inline(always)]
    fn stage_from(&self, p: &Phasors) -> Stage {
        let te = |j: usize, (c, s): (f64, f64)| {
            self.te_amp[j] * (c * self.te_cos_phi[j] - s * self.te_sin_phi[j])
        };
        Stage {
            k_mesh: [
                self.kappa_mesh[0] * (1.0 + self.eps_mesh[0] * p[0].0),
                self.kappa_mesh[1] * (1.0 + self.eps_mesh[1] * p[1].0),
            ],
            k_bearing: [
                self.kappa_b[0] * (1.0 + self.eps_b[0] * p[2].0),
                self.kappa_b[1] * (1.0 + self.eps_b[1] * p[3].0),
                self.kappa_b[2] * (1.0 + self.eps_b[2] * p[4].0),
            ],
            te_accel: [te(0, p[0]), te(1, p[1])],
            f_interference: self.f_int[0] * p[5].0 + self.f_int[1] * p[6].0,
        }
    }

    /// The terms at τ, evaluated exactly.
    pub fn at(&self, tau: f64) -> Stage {
        self.stage_from(&self.phasors_at(tau))
    }

    /// A generator of the three RK4 stage times of fixed steps h from τ0.
    pub fn sweep(&self, tau0: f64, h: f64) -> PhasorSweep {
        let rot_half = self.omega.map(|w| {
            let (s, c) = (w * h / 2.0).sin_cos();
            (c, s)
        });
        let ph = self.phasors_at(tau0);
        PhasorSweep {
            exc: self.clone(),
            tau0,
            h,
            step: 0,
            rot_half,
            start_stage: self.stage_from(&ph),
            ph,
        }
    }
}

/// Produces the stage terms at τ_n, τ_n + h/2 and τ_n + h for n = 0, 1, ... by rotating phasors;
/// every 64 steps they are evaluated exactly again, so the result stays within 1e-13 of [`Excitation::at`].
#[derive(Debug, Clone)]
pub struct PhasorSweep {
    exc: Excitation,
    tau0: f64,
    h: f64,
    step: u64,
    rot_half: Phasors,
    ph: Phasors,
    start_stage: Stage,
}

#[inline(always)]
fn rotate(p: &Phasors, r: &Phasors) -> Phasors {
    std::array::from_fn(|k| {
        let (c, s) = p[k];
        let (rc, rs) = r[k];
        (c * rc - s * rs, s * rc + c * rs)
    })
}

impl PhasorSweep {
    /// The stages of the next step: at its start, its midpoint and its end.
    #[inline]
    pub fn next_step(&mut self) -> [Stage; 3] {
        let mid = rotate(&self.ph, &self.rot_half);
        self.step += 1;
        let end = if self.step.is_multiple_of(RESEED_STEPS) {
            self.exc.phasors_at(self.tau0 + self.step as f64 * self.h)
        } else {
            rotate(&mid, &self.rot_half)
        };
        let s0 = self.start_stage;
        let s1 = self.exc.stage_from(&mid);
        let s2 = self.exc.stage_from(&end);
        self.ph = end;
        self.start_stage = s2;
        [s0, s1, s2]
    }
}
