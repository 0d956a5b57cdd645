//! `geardyn demo`: the teaching demonstration, six chapters in one recording.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;

use geardyn::demo::Demo;
use geardyn::record::demo::{CHAPTERS, write_demo};

use super::args::BadArgument;

/// `geardyn demo ...`
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Save the recording here (.rrd); without it a viewer is spawned if `rerun` is on PATH.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Record only this chapter (1-6), e.g. to show one in class.
    #[arg(long)]
    pub chapter: Option<usize>,
}

/// Runs `geardyn demo`.
pub fn run(a: DemoArgs) -> anyhow::Result<ExitCode> {
    if let Some(n) = a.chapter
        && !(1..=CHAPTERS.len()).contains(&n)
    {
        return Err(BadArgument(format!(
            "--chapter {n}: the demo has chapters 1 to {}",
            CHAPTERS.len()
        ))
        .into());
    }
    let sink = super::run::sink(&a.save, "geardyn-demo.rrd")?;
    let start = std::time::Instant::now();
    let demo = Demo::compute().context("computing the demo")?;
    let computed_s = start.elapsed().as_secs_f64();
    let written = write_demo(sink, &demo, a.chapter).context("writing the recording")?;
    println!(
        "geardyn demo: computed in {computed_s:.1} s, recorded in {:.1} s",
        start.elapsed().as_secs_f64() - computed_s
    );
    for c in CHAPTERS
        .iter()
        .filter(|c| a.chapter.is_none_or(|n| n == c.number))
    {
        println!(
            "  {} {:<58} story {:>3.0}-{:>3.0} s",
            c.number,
            c.title,
            c.start_s,
            c.end_s()
        );
    }
    super::analyses::report_written(written);
    Ok(ExitCode::SUCCESS)
}
