//! The reduced dimensionless equations of MODEL.md section 4: the solver's state.
//!
//! Flexible joint, 14 states: `[δ̄1, δ̄2, x̄1, x̄2, x̄4, x̄5, x̄6]` then their τ-derivatives.
//! Rigid joint, 12 states: the same without x̄6 (x6 ≡ x5).

use super::element::dead_zone;
use super::excitation::{Excitation, PhasorSweep, Stage};
use super::{Dimensionless, Physical};
use crate::solver::{MAX_SWITCHES, OdeSystem};

/// The reduced model with the flexible box-base joint (14 states).
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedFlexible {
    /// The coefficients.
    pub d: Dimensionless,
    exc: Excitation,
}

/// The reduced model with the rigid box-base joint (12 states).
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedRigid {
    /// The coefficients.
    pub d: Dimensionless,
    exc: Excitation,
}

/// Forces of the gap elements and the shaft accelerations shared by both joints.
struct Common {
    f_m1: f64,
    f_m2: f64,
    f_b: [f64; 3],
    a1: f64,
    a2: f64,
    a4: f64,
}

#[inline(always)]
fn common(d: &Dimensionless, s: &Stage, q: [f64; 6], v: [f64; 6]) -> Common {
    let [dl1, dl2, x1, x2, x4, x5] = q;
    let [v1, v2, u1, u2, u4, u5] = v;
    let f_m1 = s.k_mesh[0] * dead_zone(dl1, d.beta_mesh[0]) + d.two_zeta1 * v1;
    let f_m2 = s.k_mesh[1] * dead_zone(dl2, d.beta_mesh[1]) + d.d2 * v2;
    let f_b = [
        s.k_bearing[0] * dead_zone(x1 - x5, d.beta_b[0]) + d.d_b[0] * (u1 - u5),
        s.k_bearing[1] * dead_zone(x2 - x5, d.beta_b[1]) + d.d_b[1] * (u2 - u5),
        s.k_bearing[2] * dead_zone(x4 - x5, d.beta_b[2]) + d.d_b[2] * (u4 - u5),
    ];
    let a1 = d.mu1 * (-f_m1 - f_b[0]) - d.g_bar;
    let a2 = d.mu2 * (f_m1 - f_m2 - f_b[1]) - d.g_bar;
    let a4 = d.mu4 * (f_m2 - f_b[2]) - d.g_bar;
    Common {
        f_m1,
        f_m2,
        f_b,
        a1,
        a2,
        a4,
    }
}

#[inline(always)]
fn mesh_accels(d: &Dimensionless, s: &Stage, c: &Common) -> (f64, f64) {
    let dd1 = d.lambda1 * d.f_t1 - c.f_m1 + d.lambda_c * c.f_m2 + c.a1 - c.a2 + s.te_accel[0];
    let dd2 =
        d.lambda_c * c.f_m1 - d.lambda2 * c.f_m2 + d.lambda4 * d.f_t4 + c.a2 - c.a4 + s.te_accel[1];
    (dd1, dd2)
}

/// The contact switching functions u ∓ β of the five gap elements.
#[inline]
fn gap_switches(d: &Dimensionless, q: [f64; 6], out: &mut [f64; MAX_SWITCHES]) -> usize {
    let [dl1, dl2, x1, x2, x4, x5] = q;
    let u = [dl1, dl2, x1 - x5, x2 - x5, x4 - x5];
    let beta = [
        d.beta_mesh[0],
        d.beta_mesh[1],
        d.beta_b[0],
        d.beta_b[1],
        d.beta_b[2],
    ];
    for k in 0..5 {
        out[2 * k] = u[k] - beta[k];
        out[2 * k + 1] = u[k] + beta[k];
    }
    10
}

impl ReducedFlexible {
    /// The flexible-joint reduced model of a physical model.
    pub fn new(p: &Physical) -> Self {
        let d = Dimensionless::new(p);
        Self {
            exc: Excitation::new(&d),
            d,
        }
    }
}

impl ReducedRigid {
    /// The rigid-joint reduced model of a physical model.
    pub fn new(p: &Physical) -> Self {
        let d = Dimensionless::new(p);
        Self {
            exc: Excitation::new(&d),
            d,
        }
    }
}

impl OdeSystem<14> for ReducedFlexible {
    type Stage = Stage;
    type Sweep = PhasorSweep;

    fn stage(&self, tau: f64) -> Stage {
        self.exc.at(tau)
    }

    fn sweep(&self, tau0: f64, h: f64) -> PhasorSweep {
        self.exc.sweep(tau0, h)
    }

    #[inline(always)]
    fn rhs(&self, s: &Stage, y: &[f64; 14]) -> [f64; 14] {
        let d = &self.d;
        let q = [y[0], y[1], y[2], y[3], y[4], y[5]];
        let v = [y[7], y[8], y[9], y[10], y[11], y[12]];
        let c = common(d, s, q, v);
        let f56 = d.kappa56 * (y[5] - y[6]) + d.d56 * (y[12] - y[13]);
        let f_n = d.kappa_n * y[6] + d.d_n * y[13];
        let a5 = d.mu5 * (c.f_b[0] + c.f_b[1] + c.f_b[2] - f56 + s.f_interference) - d.g_bar;
        let a6 = d.mu6 * (f56 - f_n) - d.g_bar;
        let (dd1, dd2) = mesh_accels(d, s, &c);
        [
            y[7], y[8], y[9], y[10], y[11], y[12], y[13], dd1, dd2, c.a1, c.a2, c.a4, a5, a6,
        ]
    }

    fn switches(&self, y: &[f64; 14], out: &mut [f64; MAX_SWITCHES]) -> usize {
        gap_switches(&self.d, [y[0], y[1], y[2], y[3], y[4], y[5]], out)
    }
}

impl OdeSystem<12> for ReducedRigid {
    type Stage = Stage;
    type Sweep = PhasorSweep;

    fn stage(&self, tau: f64) -> Stage {
        self.exc.at(tau)
    }

    fn sweep(&self, tau0: f64, h: f64) -> PhasorSweep {
        self.exc.sweep(tau0, h)
    }

    #[inline(always)]
    fn rhs(&self, s: &Stage, y: &[f64; 12]) -> [f64; 12] {
        let d = &self.d;
        let q = [y[0], y[1], y[2], y[3], y[4], y[5]];
        let v = [y[6], y[7], y[8], y[9], y[10], y[11]];
        let c = common(d, s, q, v);
        let f_n = d.kappa_n * y[5] + d.d_n * y[11];
        let a5 = d.mu56 * (c.f_b[0] + c.f_b[1] + c.f_b[2] - f_n + s.f_interference) - d.g_bar;
        let (dd1, dd2) = mesh_accels(d, s, &c);
        [
            y[6], y[7], y[8], y[9], y[10], y[11], dd1, dd2, c.a1, c.a2, c.a4, a5,
        ]
    }

    fn switches(&self, y: &[f64; 12], out: &mut [f64; MAX_SWITCHES]) -> usize {
        gap_switches(&self.d, [y[0], y[1], y[2], y[3], y[4], y[5]], out)
    }
}
