//! A speed sweep written against the library: the stage-1 dynamic transmission error and the
//! time the stage-1 mesh spends separated, over input speed, for the ordinary design.
//! The runs are independent, so they go to both cores with scoped threads.
//!
//! Run with `cargo run --release --example speed_sweep`.

use std::sync::atomic::AtomicBool;

use geardyn::design::Design;
use geardyn::dynamics::SimOptions;
use geardyn::model::InitialCondition;
use geardyn::study::{self, Prepared};

fn main() -> anyhow::Result<()> {
    let base = Design::builtin("ordinary")?.params;
    let speeds_rpm: Vec<f64> = (0..8).map(|k| 15000.0 + 2500.0 * k as f64).collect();
    let stop = AtomicBool::new(false);
    let results = std::thread::scope(|s| {
        let handles: Vec<_> = speeds_rpm
            .iter()
            .map(|&rpm| {
                let mut p = base.clone();
                p.load.input_speed_rpm = rpm;
                let stop = &stop;
                s.spawn(move || -> anyhow::Result<(f64, f64, f64)> {
                    let d = Design::from_params(p, "examples/speed_sweep.rs")?;
                    let prepared = Prepared::new(
                        &d,
                        SimOptions {
                            duration_s: 0.02,
                            init: InitialCondition::Static,
                            ..SimOptions::default()
                        },
                    )?;
                    let omega_e1 = prepared.model().dimless.omega_mesh[0];
                    let run = study::run(&prepared, 1000, None, stop)?;
                    Ok((
                        omega_e1,
                        run.summary.dof[0].peak_to_peak,
                        run.summary.separated_fraction[0],
                    ))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("a run panicked")))
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    println!(
        "{:>10} {:>10} {:>14} {:>12}",
        "rpm", "Omega_e1", "DTE1 p-p um", "separated"
    );
    for (rpm, (w, dte, sep)) in speeds_rpm.iter().zip(results) {
        println!("{rpm:>10.0} {w:>10.4} {:>14.4} {sep:>12.4}", dte * 1e6);
    }
    Ok(())
}
