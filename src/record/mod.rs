//! Rerun recordings of simulated runs: the moving 3D machine, the time series, notes and a
//! blueprint, written once per design under `/{design}/...`.
//!
//! Following Rerun's own examples, meshes are logged once as static data and only transforms
//! change over time, each entity's whole history sent in one `send_columns` call.

pub mod analyses;
mod blueprint;
pub mod demo;
mod error;
mod modes;
mod notes;
mod palette;
pub mod resonance;
mod scene;
mod series;

pub use error::RecordError;
pub use modes::{FRAMES_PER_MODE, dominant_coordinates, write_modes_recording};
pub use palette::design_color;
pub use series::signal_paths;

use std::path::PathBuf;

use crate::analysis::Summary;
use crate::design::Design;
use crate::dynamics::SimOptions;
use crate::geometry::Machine;
use crate::model::{Model, Response};
use crate::output::AtomicFile;
use crate::study::{Collected, Prepared};

/// The Rerun application id of every geardyn recording (blueprints are bound to it).
pub const APP_ID: &str = "geardyn";

/// One design's run, ready to record.
#[derive(Debug, Clone, Copy)]
pub struct RecordedRun<'a> {
    /// The design.
    pub design: &'a Design,
    /// The model simulated (with its joint).
    pub model: &'a Model,
    /// The 3D parts.
    pub machine: &'a Machine,
    /// Samples for the time series, in time order.
    pub samples: &'a [Response],
    /// Every how many series samples a transform is logged.
    pub motion_stride: usize,
    /// Amplitudes of the run.
    pub summary: &'a Summary,
    /// The simulation options.
    pub options: &'a SimOptions,
    /// The design's colour in plots.
    pub color: [u8; 3],
}

/// About this many transform rows per body: smooth playback at the blueprint's speed without
/// bloating the file (series keep every sample).
pub const MOTION_FRAMES: usize = 4000;

impl<'a> RecordedRun<'a> {
    /// The run of a prepared design, as recorded by `geardyn simulate` and `compare`;
    /// `index` picks the colour of a design that has none of its own.
    pub fn from_study(prepared: &'a Prepared, collected: &'a Collected, index: usize) -> Self {
        Self {
            design: &prepared.design,
            model: prepared.model(),
            machine: &prepared.machine,
            samples: &collected.samples,
            motion_stride: collected.samples.len().div_ceil(MOTION_FRAMES).max(1),
            summary: &collected.summary,
            options: prepared.simulation.options(),
            color: design_color(prepared.design.name(), index),
        }
    }
}

/// The runs of several prepared designs, in order.
pub fn recorded_runs<'a>(
    prepared: &'a [Prepared],
    collected: &'a [Collected],
) -> Vec<RecordedRun<'a>> {
    prepared
        .iter()
        .zip(collected)
        .enumerate()
        .map(|(i, (p, c))| RecordedRun::from_study(p, c, i))
        .collect()
}

/// Which layout the blueprint gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// One design: a 3D view beside stacked time series.
    Single,
    /// Several designs: 3D views side by side, overlaid time series.
    Compare,
}

/// Where the recording goes.
#[derive(Debug)]
pub enum Sink {
    /// A file, written under a temporary name and renamed when complete.
    File(AtomicFile),
    /// A viewer spawned from `rerun` on PATH.
    Viewer,
}

impl Sink {
    /// Reserves a file sink at `path` (fails now if the folder is not writable).
    pub fn file(path: &std::path::Path) -> Result<Self, RecordError> {
        let (file, _) = AtomicFile::create(path)?;
        Ok(Sink::File(file))
    }
}

/// The magnification that makes the largest displacement of the runs about 1.5 % of the
/// machine's length, rounded down to 1, 2 or 5 times a power of ten.
pub fn auto_magnification(runs: &[RecordedRun<'_>]) -> f64 {
    let mut peak = 0.0_f64;
    let mut length = 0.0_f64;
    for r in runs {
        for s in r.summary.startup_peak_m[2..].iter() {
            peak = peak.max(*s);
        }
        let (lo, hi) = r.machine.bounding_box_m();
        length = length.max(hi[0] - lo[0]);
    }
    if peak <= 0.0 || length <= 0.0 {
        return 1.0;
    }
    round_down_nicely(0.015 * length / peak).max(1.0)
}

/// `raw` rounded down to 1, 2 or 5 times a power of ten: a magnification people can read.
pub(crate) fn round_down_nicely(raw: f64) -> f64 {
    let decade = 10f64.powf(raw.log10().floor());
    let mant = raw / decade;
    let nice = if mant >= 5.0 {
        5.0
    } else if mant >= 2.0 {
        2.0
    } else {
        1.0
    };
    nice * decade
}

/// Writes a recording of `runs` to `sink`; returns the file written, if any.
pub fn write_recording(
    sink: Sink,
    layout: Layout,
    runs: &[RecordedRun<'_>],
    magnify: f64,
    title: &str,
) -> Result<Option<PathBuf>, RecordError> {
    let bp = blueprint::blueprint(layout, runs, magnify);
    let builder = rerun::RecordingStreamBuilder::new(APP_ID)
        .recording_name(title)
        .with_blueprint(bp);
    let (rec, file) = match sink {
        Sink::File(file) => (builder.save(file.temp_path())?, Some(file)),
        Sink::Viewer => (builder.spawn()?, None),
    };
    // No wall-clock `log_time` column: the data columns of two runs are identical (the
    // recording id and start time in the properties still differ).
    rec.set_log_time_enabled(false);
    scene::log_coordinates(&rec, runs)?;
    for run in runs {
        scene::log_machine(&rec, run)?;
        // The static meshes first in the file, before the transforms that move them.
        rec.flush_blocking()?;
        scene::log_motion(&rec, run, magnify)?;
        series::log_series(&rec, run, layout)?;
    }
    notes::log_notes(&rec, runs, magnify, title)?;
    notes::log_properties(&rec, runs, magnify)?;
    rec.flush_blocking()?;
    drop(rec);
    match file {
        Some(f) => Ok(Some(f.commit()?)),
        None => Ok(None),
    }
}
