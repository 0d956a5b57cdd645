//! `geardyn catalogue`: a folder of recordings as one table, from their properties.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::common::{self, CliResult, Doing};

/// `geardyn catalogue PATH... [--csv FILE] [--markdown]`
#[derive(Debug, Args)]
pub struct CatalogueArgs {
    /// Recordings (.rrd) and folders to search through for them.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Also write the table as CSV (every digit, and the command that made each recording).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print the table as markdown instead of aligned columns.
    #[arg(long)]
    pub markdown: bool,
}

/// `geardyn catalogue`.
pub fn run(a: CatalogueArgs) -> CliResult {
    let csv = common::csv_output(&a.csv)?;
    let files = geardyn::catalogue::find_recordings(&a.paths).doing("finding the recordings")?;
    let table = geardyn::catalogue::catalogue(&files).doing("reading the recordings")?;
    if a.markdown {
        print!("{}", table.to_markdown());
    } else {
        print!("{}", table.to_terminal());
    }
    println!("\n{} recordings, {} rows", files.len(), table.rows().len());
    common::write_table_csv(csv, &table)?;
    Ok(ExitCode::SUCCESS)
}
