//! The time of one RK4 step of the ordinary design, flexible and rigid joint, as the fastest of
//! many batches of steps: on a shared machine the other load only ever adds time, so the
//! minimum is the steadiest estimate of the undisturbed cost (criterion's estimate, in
//! `cargo bench --bench step`, is a mean and moves with the load).
//!
//! Run with `cargo run --release --example step_timing`.

use std::hint::black_box;
use std::time::Instant;

use geardyn::design::{Design, Joint};
use geardyn::model::{InitialCondition, Model};
use geardyn::solver::{Integrator, OdeSystem, Rk4};

const BATCHES: usize = 300;
const STEPS_PER_BATCH: usize = 20_000;

/// The fastest batch, in ns per step, of `BATCHES` batches of `STEPS_PER_BATCH` steps.
fn min_ns_per_step<const N: usize, S: OdeSystem<N>>(rk: &mut Rk4<'_, N, S>) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..BATCHES {
        let start = Instant::now();
        for _ in 0..STEPS_PER_BATCH {
            rk.step();
            black_box(rk.state());
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / STEPS_PER_BATCH as f64);
    }
    best
}

fn main() -> anyhow::Result<()> {
    let d = Design::builtin("ordinary")?;
    let flexible = Model::new(&d.params, Joint::Flexible, None);
    let rigid = Model::new(&d.params, Joint::Rigid, None);
    let (sys_f, sys_r) = (flexible.flexible(), rigid.rigid());
    let y0 = flexible.initial_state(InitialCondition::Rest);
    let mut rk_f = Rk4::new(&sys_f, 0.0, y0, 0.01);
    let mut rk_r = Rk4::new(&sys_r, 0.0, Model::narrow_rigid(&y0), 0.01);
    println!(
        "RK4 step, flexible: {:.1} ns (fastest of {BATCHES} batches of {STEPS_PER_BATCH})",
        min_ns_per_step(&mut rk_f)
    );
    println!(
        "RK4 step, rigid: {:.1} ns (fastest of {BATCHES} batches of {STEPS_PER_BATCH})",
        min_ns_per_step(&mut rk_r)
    );
    Ok(())
}
