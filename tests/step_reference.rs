//! The fused RK4 steps of the reduced models against plain references, over whole runs:
//! bit for bit against the classical step over `OdeSystem::rhs` (the same arithmetic), and
//! within 1e-12 against a textbook RK4 over a closure `rhs(τ, y)` with the exact excitation
//! (which differs from the phasor sweep by rounding only).
mod common;
use common::*;
use geardyn::design::{DesignParams, Joint, builtin_names};
use geardyn::model::{InitialCondition, Model};
use geardyn::solver::{Integrator, OdeSystem, Rk4, StageSweep, rk4_classical_step};

/// Steps compared bit for bit: several reseeds of the phasors (every 64 steps) and, from rest,
/// the start-up impacts (contacts opening and closing).
const STEPS: usize = 20_000;

/// The designs checked: every built-in one, and the ordinary one with the interference on (the
/// Q-map runs) and with all gaps closed.
fn cases() -> Vec<(String, DesignParams)> {
    let mut cases: Vec<(String, DesignParams)> = builtin_names()
        .into_iter()
        .map(|n| (n.to_string(), params(n)))
        .collect();
    let mut p = params("ordinary");
    p.interference.low_amplitude_n = 100.0;
    p.interference.low_frequency_rad_s = 1500.0;
    p.interference.high_amplitude_n = 1000.0;
    p.interference.high_frequency_rad_s = 15000.0;
    cases.push(("ordinary with interference".into(), p));
    let mut p = params("ordinary");
    gaps_closed(&mut p);
    cases.push(("ordinary, gaps closed".into(), p));
    cases
}

/// Steps the fused path (`Rk4` with its default sweep mode) and the classical step over `rhs`
/// with the same sweep side by side, and asserts every state of the run is the same bits.
fn assert_fused_is_classical<const N: usize, S: OdeSystem<N>>(name: &str, sys: &S, y0: [f64; N]) {
    let h = 0.01;
    let mut fused = Rk4::new(sys, 0.0, y0, h);
    let mut sweep = sys.sweep(0.0, h);
    let mut y = y0;
    for n in 0..STEPS {
        fused.step();
        rk4_classical_step(sys, &sweep.next_step(), h, &mut y);
        for (i, (a, b)) in fused.state().iter().zip(&y).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{name}: step {n}, component {i}: fused {a} vs classical {b}"
            );
        }
    }
}

#[test]
fn the_fused_steps_are_the_classical_step_bit_for_bit() {
    for (name, p) in cases() {
        for init in [InitialCondition::Rest, InitialCondition::Static] {
            let m = Model::new(&p, Joint::Flexible, None);
            let y0 = m.initial_state(init);
            assert_fused_is_classical(&format!("{name} flexible"), &m.flexible(), y0);
            let m = Model::new(&p, Joint::Rigid, None);
            let y0 = Model::narrow_rigid(&m.initial_state(init));
            assert_fused_is_classical(&format!("{name} rigid"), &m.rigid(), y0);
        }
    }
}

/// The textbook RK4 over y' = f(τ, y), written for clarity only.
fn textbook_rk4<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    y0: [f64; N],
    h: f64,
    steps: usize,
) -> Vec<[f64; N]> {
    let add = |y: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        std::array::from_fn(|i| y[i] + c * k[i])
    };
    let mut out = vec![y0];
    let mut y = y0;
    for n in 0..steps {
        let t = n as f64 * h;
        let k1 = f(t, &y);
        let k2 = f(t + h / 2.0, &add(&y, &k1, h / 2.0));
        let k3 = f(t + h / 2.0, &add(&y, &k2, h / 2.0));
        let k4 = f(t + h, &add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        out.push(y);
    }
    out
}

/// The whole trajectory of the fused path against the textbook RK4 with the exact excitation:
/// every component of every state within 1e-12 of the component's largest magnitude.
fn assert_close_to_textbook<const N: usize, S: OdeSystem<N>>(name: &str, sys: &S, y0: [f64; N]) {
    let h = 0.01;
    let reference = textbook_rk4(|t, y| sys.rhs(&sys.stage(t), y), y0, h, STEPS);
    let mut fused = Rk4::new(sys, 0.0, y0, h);
    let mut run = vec![y0];
    for _ in 0..STEPS {
        fused.step();
        run.push(*fused.state());
    }
    for i in 0..N {
        let scale = reference.iter().fold(0.0_f64, |s, y| s.max(y[i].abs()));
        let worst = run
            .iter()
            .zip(&reference)
            .fold(0.0_f64, |w, (a, b)| w.max((a[i] - b[i]).abs()));
        assert!(
            worst <= 1e-12 * scale,
            "{name}: component {i} differs by {worst:e} of {scale:e}"
        );
    }
}

#[test]
fn the_fused_steps_follow_a_textbook_rk4_over_the_exact_excitation() {
    for (name, p) in cases() {
        let m = Model::new(&p, Joint::Flexible, None);
        let y0 = m.initial_state(InitialCondition::Rest);
        assert_close_to_textbook(&format!("{name} flexible"), &m.flexible(), y0);
        let m = Model::new(&p, Joint::Rigid, None);
        let y0 = Model::narrow_rigid(&m.initial_state(InitialCondition::Rest));
        assert_close_to_textbook(&format!("{name} rigid"), &m.rigid(), y0);
    }
}

/// `Simulation` runs take the fused path: the state after a whole default run equals the
/// classical step's, bit for bit (the end of a 0.05 s run of the ordinary design).
#[test]
fn advance_to_uses_the_fused_step_and_stays_bit_identical() {
    let m = model("ordinary");
    let sys = m.flexible();
    let y0 = m.initial_state(InitialCondition::Rest);
    let steps = 50_000u64;
    let mut fused = Rk4::new(&sys, 0.0, y0, 0.01);
    let end = fused.advance_to(steps as f64 * 0.01).expect("bounded");
    let mut sweep = sys.sweep(0.0, 0.01);
    let mut y = y0;
    for _ in 0..steps {
        rk4_classical_step(&sys, &sweep.next_step(), 0.01, &mut y);
    }
    assert_eq!(end.map(f64::to_bits), y.map(f64::to_bits));
}
