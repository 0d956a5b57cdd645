//! Writing a Rerun recording of your own analysis with the library's recorder: three designs
//! from rest, side by side, saved to `three_designs.rrd` (or the path given as argument).
//!
//! Run with `cargo run --release --example own_recording -- out.rrd`, then `rerun out.rrd`.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use geardyn::design::Design;
use geardyn::dynamics::SimOptions;
use geardyn::record::{self, Layout, Sink};
use geardyn::study::{self, Prepared};

fn main() -> anyhow::Result<()> {
    let path = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("three_designs.rrd"), PathBuf::from);
    let stop = AtomicBool::new(false);
    let mut prepared = Vec::new();
    for name in ["ordinary", "composite-gears", "lightweight"] {
        let options = SimOptions {
            duration_s: 0.01,
            ..SimOptions::default()
        };
        prepared.push(Prepared::new(&Design::builtin(name)?, options)?);
    }
    let collected = prepared
        .iter()
        .map(|p| study::run(p, p.series_stride(), None, &stop))
        .collect::<Result<Vec<_>, _>>()?;
    let runs = record::recorded_runs(&prepared, &collected);
    let magnify = record::auto_magnification(&runs);
    let written = record::write_recording(
        Sink::file(&path)?,
        Layout::Compare,
        &runs,
        magnify,
        "three designs from rest",
    )?;
    for (p, c) in prepared.iter().zip(&collected) {
        println!(
            "{}: box x5 peak-to-peak {:.4} um",
            p.design.name(),
            c.summary.dof[5].peak_to_peak * 1e6
        );
    }
    if let Some(path) = written {
        println!("wrote {} (displacements x{magnify})", path.display());
    }
    Ok(())
}
