//! The three built-in designs under the same load: the paper's comparison (MODEL.md 10) in a
//! few lines of library code. Each design runs 0.05 s from its static equilibrium in
//! parallel; the table gives peak-to-peak amplitudes over the second half and their ratios to
//! the ordinary design.
//!
//! Run with `cargo run --release --example compare_designs`.

use std::sync::atomic::AtomicBool;

use geardyn::analysis::SUMMARY_DOF_NAMES;
use geardyn::design::Design;
use geardyn::dynamics::SimOptions;
use geardyn::model::InitialCondition;
use geardyn::study::{self, Prepared};
use rayon::prelude::*;

fn main() -> anyhow::Result<()> {
    let names = ["ordinary", "composite-gears", "lightweight"];
    let options = SimOptions {
        duration_s: 0.05,
        init: InitialCondition::Static,
        ..SimOptions::default()
    };
    let stop = AtomicBool::new(false);
    // Each run is independent and deterministic: the same numbers on any thread count.
    let summaries = names
        .par_iter()
        .map(|name| -> anyhow::Result<_> {
            let prepared = Prepared::new(&Design::builtin(name)?, options)?;
            Ok(study::run_summary(&prepared, &stop)?.summary)
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    print!("{:<8}", "DOF");
    for n in &names {
        print!(" {n:>16}");
    }
    println!("  (peak-to-peak µm; ratio to ordinary)");
    for (k, dof) in SUMMARY_DOF_NAMES.iter().enumerate() {
        let base = summaries[0].dof[k].peak_to_peak;
        print!("{dof:<8}");
        for s in &summaries {
            let a = s.dof[k].peak_to_peak;
            print!(" {:>9.4} ({:>4.2})", a * 1e6, a / base);
        }
        println!();
    }
    Ok(())
}
