//! A design built in code: the ordinary design with a stiffer, better-damped ground support,
//! simulated with both integrators, printing the box amplitude and the natural frequencies.
//!
//! Run with `cargo run --release --example custom_design`.

use std::sync::atomic::AtomicBool;

use geardyn::analysis::natural_frequencies_rad_s;
use geardyn::design::Design;
use geardyn::dynamics::{IntegratorKind, SimOptions};
use geardyn::study::{self, Prepared};

fn main() -> anyhow::Result<()> {
    let mut params = Design::builtin("ordinary")?.params;
    params.name = "stiff-ground".into();
    params.description = "Ordinary design on a twice as stiff, better damped ground".into();
    params.ground.stiffness_n_per_m *= 2.0;
    params.ground.damping_n_s_per_m *= 1.5;
    // Validation applies to designs built in code as to files.
    let design = Design::from_params(params, "examples/custom_design.rs")?;
    let stop = AtomicBool::new(false);
    for integrator in [IntegratorKind::Rk4, IntegratorKind::Dopri5] {
        let prepared = Prepared::new(
            &design,
            SimOptions {
                integrator,
                duration_s: 0.02,
                ..SimOptions::default()
            },
        )?;
        let run = study::run(&prepared, 100, None, &stop)?;
        let x5 = &run.summary.dof[5];
        println!(
            "{integrator:?}: box x5 peak-to-peak {:.4} um, mean {:.4} um ({} solver steps)",
            x5.peak_to_peak * 1e6,
            x5.mean * 1e6,
            run.report.stats.steps
        );
        if integrator == IntegratorKind::Rk4 {
            let f = natural_frequencies_rad_s(&prepared.model().physical);
            println!("natural frequencies (rad/s): {f:.1?}");
        }
    }
    Ok(())
}
