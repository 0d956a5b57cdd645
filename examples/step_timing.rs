//! The time of one RK4 step of the ordinary design, flexible and rigid joint, as the fastest of
//! many batches of steps: on a shared machine the other load only ever adds time, so the
//! minimum is the steadiest estimate of the undisturbed cost (criterion's estimate, in
//! `cargo bench --bench step`, is a mean and moves with the load).
//!
//! It times every compiled copy of the fused step this CPU can run (`StepPath`: AVX-512,
//! FMA and portable; all give the same bits), batch by batch in turn so that they see the same
//! load. The first line per joint is the path a model takes by default. Then the flexible step of
//! `ordinary-geometric`, whose mesh stiffness is a Fourier series of 1 to 64 harmonics. Last,
//! a whole summaries-only run (`engine::collect`: the amplitude summary of every step, no
//! samples) and a whole run whose observer does nothing, against the bare step, in alternating
//! batches: the cost of the output path and of the run loop alone.
//!
//! Run with `cargo run --release --example step_timing` (`-- summary` for the last line alone).

use std::hint::black_box;
use std::ops::ControlFlow;
use std::time::Instant;

use geardyn::design::{Design, Joint};
use geardyn::engine::{Horizon, Output, SimOptions, Simulation, collect};
use geardyn::model::{Batch, FlexibleJoint, InitialCondition, Model, StepPath};
use geardyn::solver::{Integrator, OdeSystem, Rk4};

const BATCHES: usize = 300;
const STEPS_PER_BATCH: usize = 20_000;

/// The fastest batch, in ns per step, of `BATCHES` batches of `STEPS_PER_BATCH` steps of each
/// system, the systems taking turns batch by batch.
fn min_ns_per_step<const N: usize, S: OdeSystem<N>>(systems: &[S], y0: [f64; N]) -> Vec<f64> {
    let mut rks: Vec<Rk4<'_, N, S>> = systems.iter().map(|s| Rk4::new(s, 0.0, y0, 0.01)).collect();
    let mut best = vec![f64::INFINITY; rks.len()];
    for _ in 0..BATCHES {
        for (rk, best) in rks.iter_mut().zip(&mut best) {
            let start = Instant::now();
            for _ in 0..STEPS_PER_BATCH {
                rk.step();
                black_box(rk.state());
            }
            *best = best.min(start.elapsed().as_secs_f64() * 1e9 / STEPS_PER_BATCH as f64);
        }
    }
    best
}

/// As [`min_ns_per_step`], for batches of four runs: ns per batch step.
fn min_ns_per_batch_step(mut batches: Vec<Batch<FlexibleJoint>>, y0: [[f64; 4]; 14]) -> Vec<f64> {
    let mut ys = vec![y0; batches.len()];
    let mut best = vec![f64::INFINITY; batches.len()];
    for _ in 0..BATCHES {
        for ((b, y), best) in batches.iter_mut().zip(&mut ys).zip(&mut best) {
            let start = Instant::now();
            for _ in 0..STEPS_PER_BATCH {
                b.step(y);
                black_box(&*y);
            }
            *best = best.min(start.elapsed().as_secs_f64() * 1e9 / STEPS_PER_BATCH as f64);
        }
    }
    best
}

/// The fastest of `BATCHES` batches, in ns per step, of the bare default step, of a whole run
/// of `STEPS_PER_BATCH` steps of `sim` handing every output to an observer that does nothing
/// (the run loop's own cost: the divergence check, the output), and of a whole summaries-only
/// run (set-up included in both), taking turns.
fn min_ns_bare_loop_and_summary(sim: &Simulation) -> anyhow::Result<[f64; 3]> {
    let sys = sim.model().flexible();
    let y0 = sim.initial().state.0;
    let stop = std::sync::atomic::AtomicBool::new(false);
    let mut best = [f64::INFINITY; 3];
    let per_step = |start: Instant| start.elapsed().as_secs_f64() * 1e9 / STEPS_PER_BATCH as f64;
    for _ in 0..BATCHES {
        let mut rk = Rk4::new(&sys, 0.0, y0, sim.options().dt_tau);
        let start = Instant::now();
        for _ in 0..STEPS_PER_BATCH {
            rk.step();
            black_box(rk.state());
        }
        best[0] = best[0].min(per_step(start));
        let start = Instant::now();
        black_box(sim.run(&mut |o: &Output<'_>| {
            black_box(o.step);
            ControlFlow::Continue(())
        })?);
        best[1] = best[1].min(per_step(start));
        let start = Instant::now();
        black_box(collect(sim, None, None, &stop)?);
        best[2] = best[2].min(per_step(start));
    }
    Ok(best)
}

fn main() -> anyhow::Result<()> {
    let d = Design::builtin("ordinary")?;
    let flexible = Model::new(d.params(), Joint::Flexible, None);
    let rigid = Model::new(d.params(), Joint::Rigid, None);
    // `-- summary`: the last line alone (a quick comparison of two builds, run in turns).
    match std::env::args().nth(1).as_deref() {
        None => {}
        Some("summary") => return report_summary_run(&flexible, StepPath::detected()),
        Some(other) => anyhow::bail!("unknown argument `{other}`: give none, or `summary`"),
    }
    // The default path first, then the others this CPU has.
    let detected = StepPath::detected();
    let mut paths = vec![detected];
    paths.extend(
        StepPath::ALL
            .into_iter()
            .filter(|p| *p != detected && p.is_available()),
    );
    let y0 = flexible.initial_state(InitialCondition::Rest);
    let sys_f: Vec<_> = paths
        .iter()
        .filter_map(|&p| flexible.flexible().with_step_path(p))
        .collect();
    let sys_r: Vec<_> = paths
        .iter()
        .filter_map(|&p| rigid.rigid().with_step_path(p))
        .collect();
    let report = |joint: &str, ns: &[f64]| {
        println!(
            "RK4 step, {joint}: {:.1} ns (fastest of {BATCHES} batches of {STEPS_PER_BATCH}, path {})",
            ns[0],
            paths[0].name()
        );
        for (p, ns) in paths.iter().zip(ns).skip(1) {
            println!("  path {}: {ns:.1} ns", p.name());
        }
    };
    report("flexible", &min_ns_per_step(&sys_f, y0.0));
    report("rigid", &min_ns_per_step(&sys_r, y0.rigid()));
    // Four runs in the lanes of one batched step (`Batch`), per run-step: an ensemble (one
    // model, one shared sweep of the stage terms, four starts) and four Q-map cells (four
    // interference frequencies: one sweep of the gear terms, the interference side by side).
    let ensemble = [&sys_f[0]; 4];
    let cells: Vec<_> = (0..4)
        .map(|i| {
            let mut p = d.params().clone();
            p.interference.low_amplitude_n = 1000.0;
            p.interference.low_frequency_rad_s = 500.0 + 100.0 * i as f64;
            p.interference.high_amplitude_n = 1000.0;
            p.interference.high_frequency_rad_s = 8000.0 + 1000.0 * i as f64;
            Model::new(&p, Joint::Flexible, None).flexible()
        })
        .collect();
    let cells = [&cells[0], &cells[1], &cells[2], &cells[3]];
    for (what, group) in [("ensemble", ensemble), ("Q-map cells", cells)] {
        let batches: Vec<_> = paths
            .iter()
            .filter_map(|&p| Batch::new(group, [0.0; 4], [0.01; 4]).with_step_path(p))
            .collect();
        let ns = min_ns_per_batch_step(batches, y0.0.map(|x| [x; 4]));
        println!(
            "batched RK4 step, flexible, 4 runs ({what}): {:.1} ns per run-step ({:.1} ns per \
             batch step, path {})",
            ns[0] / 4.0,
            ns[0],
            paths[0].name()
        );
        for (p, ns) in paths.iter().zip(&ns).skip(1) {
            println!("  path {}: {:.1} ns per run-step", p.name(), ns / 4.0);
        }
    }
    // The computed mesh stiffness: its harmonics advance by the fundamental's phasor, so each
    // costs a complex multiply per stage time and mesh.
    let harmonics = [1u32, 4, 8, 16, 32, 64];
    let geometric: Vec<_> = harmonics
        .iter()
        .map(|&h| {
            let mut p = Design::builtin("ordinary-geometric")?.into_params();
            p.mesh.stiffness_harmonics = h;
            Ok(Model::new(&p, Joint::Flexible, None).flexible())
        })
        .collect::<anyhow::Result<_>>()?;
    let ns = min_ns_per_step(&geometric, y0.0);
    for (h, ns) in harmonics.iter().zip(ns) {
        println!(
            "RK4 step, flexible, computed stiffness with {h} harmonics: {ns:.1} ns (path {})",
            paths[0].name()
        );
    }
    report_summary_run(&flexible, paths[0])
}

/// The summaries-only run and the run with an observer that does nothing, against the bare step.
fn report_summary_run(flexible: &Model, path: StepPath) -> anyhow::Result<()> {
    let sim = Simulation::new(
        flexible.clone(),
        SimOptions {
            horizon: Horizon::Steps(STEPS_PER_BATCH as u64),
            ..SimOptions::default()
        },
    )?;
    let [bare, empty, summary] = min_ns_bare_loop_and_summary(&sim)?;
    println!(
        "summaries-only run, flexible: {summary:.1} ns per step against {bare:.1} ns for the \
         bare step in the same minutes ({:.2}x; path {}); the run loop with an observer that \
         does nothing: {empty:.1} ns ({:.2}x)",
        summary / bare,
        path.name(),
        empty / bare
    );
    Ok(())
}
