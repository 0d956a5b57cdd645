//! The same numbers on every machine: trajectories pinned bit for bit.
//!
//! Every run is deterministic on one machine (and on any thread count, see `tests/cli.rs`). This
//! test pins the bits across machines too: the 20 000-step RK4 trajectories of every case of
//! `tests/step_reference.rs`, flexible and rigid, from rest and from the static equilibrium,
//! and a DOPRI5 run with contact events, each as a hash of every state's bits. The fused step
//! rounds each multiply-add once on every CPU (`StepPath`), and the sines, cosines and powers
//! come from the `libm` crate's software routines, not the platform's, which pick variants by
//! CPU. It passes natively and under `qemu-x86_64 -cpu Nehalem` (no AVX, no FMA: the portable
//! step with software `fma`), see BENCHMARKS.md.
//!
//! A change to the arithmetic on purpose (a new fold of the equations, another excitation)
//! changes these hashes: check it against `tests/step_reference.rs`, then update them.
mod common;
use common::*;
use geardyn::design::Joint;
use geardyn::model::{InitialCondition, Model};
use geardyn::solver::{Dopri5, Dopri5Options, Integrator, OdeSystem, Rk4};

/// FNV-1a over the bits of the states.
fn hash_states<'a>(states: impl IntoIterator<Item = &'a [f64]>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for y in states {
        for v in y {
            for b in v.to_bits().to_le_bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    h
}

fn rk4_hash<const N: usize, S: OdeSystem<N>>(sys: &S, y0: [f64; N]) -> u64 {
    let mut rk = Rk4::new(sys, 0.0, y0, 0.01);
    let mut run = vec![y0];
    for _ in 0..20_000 {
        rk.step();
        run.push(*rk.state());
    }
    hash_states(run.iter().map(|y| &y[..]))
}

/// The hashes, one line per run.
fn hashes() -> String {
    let mut lines = Vec::new();
    for (name, p) in cases() {
        for init in [InitialCondition::Rest, InitialCondition::Static] {
            let m = Model::new(&p, Joint::Flexible, None);
            let y0 = m.initial_state(init);
            lines.push(format!(
                "{name}, {init:?}, flexible: {:016x}",
                rk4_hash(&m.flexible(), y0)
            ));
            let m = Model::new(&p, Joint::Rigid, None);
            let y0 = Model::narrow_rigid(&m.initial_state(init));
            lines.push(format!(
                "{name}, {init:?}, rigid: {:016x}",
                rk4_hash(&m.rigid(), y0)
            ));
        }
    }
    // DOPRI5 from rest, through the start-up impacts: its step control takes powers.
    let m = model("ordinary");
    let sys = m.flexible();
    let mut dp = Dopri5::new(
        &sys,
        0.0,
        m.initial_state(InitialCondition::Rest),
        Dopri5Options::default(),
    );
    let mut run = Vec::new();
    for k in 1..=200 {
        run.push(dp.advance_to(k as f64).expect("bounded"));
    }
    lines.push(format!(
        "ordinary, Rest, flexible, DOPRI5: {:016x}",
        hash_states(run.iter().map(|y| &y[..]))
    ));
    lines.join("\n")
}

/// Measured natively (FMA path), under `qemu-x86_64 -cpu Nehalem` (portable path, software
/// `fma`) and under `qemu-x86_64 -cpu Haswell`: the same on all three.
const EXPECTED: &str = "\
ordinary, Rest, flexible: 707d2d4b717f0004\n\
ordinary, Rest, rigid: 28efe80639e06618\n\
ordinary, Static, flexible: 5193773078441736\n\
ordinary, Static, rigid: 7fc16cd073d7cc71\n\
composite-gears, Rest, flexible: 281eb1f6a3e7659b\n\
composite-gears, Rest, rigid: 8c16a616d79687b1\n\
composite-gears, Static, flexible: 5868c427e1bc8308\n\
composite-gears, Static, rigid: 606dee2562ed3154\n\
lightweight, Rest, flexible: 4688cb0dcdd20fbc\n\
lightweight, Rest, rigid: 22f6276d7c4deabc\n\
lightweight, Static, flexible: 396c596aed93f168\n\
lightweight, Static, rigid: 30fe7454cfcfe7e3\n\
ordinary with interference, Rest, flexible: 36bf7f2c4ec71a03\n\
ordinary with interference, Rest, rigid: 854f30357c919fbb\n\
ordinary with interference, Static, flexible: 2ccae37193e9a12a\n\
ordinary with interference, Static, rigid: 40e43b87f2757288\n\
ordinary, gaps closed, Rest, flexible: 841c167b94809966\n\
ordinary, gaps closed, Rest, rigid: 0f658f3e795eb193\n\
ordinary, gaps closed, Static, flexible: 19a807157b948d43\n\
ordinary, gaps closed, Static, rigid: 694d97f7310b540d\n\
ordinary, Rest, flexible, DOPRI5: 230b2fd28871da06";

#[test]
fn trajectories_have_the_same_bits_on_every_machine() {
    let got = hashes();
    assert_eq!(
        got, EXPECTED,
        "\nthe trajectories' bits changed (got the left side). If the arithmetic changed on \
         purpose, check tests/step_reference.rs and paste the new hashes into EXPECTED."
    );
}
