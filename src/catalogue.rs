//! A folder of recordings as one table: each recording's properties (what it is, which designs,
//! their load and key results), one row per recording and design.

use std::path::{Path, PathBuf};

use geardyn_core::table::{Cell, Column, Table};
use geardyn_record::{
    Properties, PropertyValue, RECORDING_PROPERTIES, ReadPropertiesError, read_properties,
};

/// Why a catalogue could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CatalogueError {
    /// A path given is neither a recording nor a folder: give `.rrd` files or folders.
    #[error("{}: not an .rrd file or a folder", path.display())]
    NotRecording {
        /// The path.
        path: PathBuf,
    },
    /// A folder could not be listed.
    #[error("{}: {source}", path.display())]
    List {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A recording could not be read.
    #[error(transparent)]
    Read(#[from] ReadPropertiesError),
}

impl geardyn_core::error::Kinded for CatalogueError {
    fn kind(&self) -> geardyn_core::error::ErrorKind {
        match self {
            CatalogueError::NotRecording { .. } => geardyn_core::error::ErrorKind::BadInput,
            CatalogueError::List { .. } => geardyn_core::error::ErrorKind::Io,
            CatalogueError::Read(e) => e.kind(),
        }
    }
}

/// The `.rrd` files among `paths`: files as given, folders searched through (hidden files, such
/// as outputs still being written, left out), each folder's in name order.
pub fn find_recordings(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CatalogueError> {
    let mut found = Vec::new();
    for path in paths {
        if path.is_dir() {
            search(path, &mut found)?;
        } else if path.is_file() && is_rrd(path) {
            found.push(path.clone());
        } else {
            return Err(CatalogueError::NotRecording { path: path.clone() });
        }
    }
    Ok(found)
}

fn is_rrd(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()) == Some("rrd")
}

fn search(dir: &Path, found: &mut Vec<PathBuf>) -> Result<(), CatalogueError> {
    let list = |source| CatalogueError::List {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(list)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .map_err(list)?;
    entries.sort();
    for path in entries {
        let hidden = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'));
        if hidden {
            continue;
        }
        if path.is_dir() {
            search(&path, found)?;
        } else if is_rrd(&path) {
            found.push(path);
        }
    }
    Ok(())
}

/// The columns: heading, CSV name, the property (of the design's entity, or of the recording's
/// with a `geardyn.` prefix) and how it is shown.
const COLUMNS: [(&str, &str, &str, Shown); 15] = [
    ("recording", "recording", "geardyn.recording", Shown::Text),
    ("design", "design", "name", Shown::Text),
    ("design hash", "design_hash", "design_hash", Shown::Text),
    ("gear train", "gear_train", "gear_train", Shown::Text),
    ("joint", "joint", "joint", Shown::Text),
    (
        "torque N m",
        "input_torque_n_m",
        "input_torque_n_m",
        Shown::Fixed(1),
    ),
    (
        "speed rpm",
        "input_speed_rpm",
        "input_speed_rpm",
        Shown::Fixed(0),
    ),
    ("duration s", "duration_s", "duration_s", Shown::Fixed(3)),
    (
        "x5 p-p um",
        "peak_to_peak_x5_m",
        "peak_to_peak_x5_m",
        Shown::Micro(3),
    ),
    (
        "x2 p-p um",
        "peak_to_peak_x2_m",
        "peak_to_peak_x2_m",
        Shown::Micro(3),
    ),
    (
        "δ1 p-p um",
        "peak_to_peak_delta1_m",
        "peak_to_peak_delta1_m",
        Shown::Micro(3),
    ),
    (
        "K_v1",
        "dynamic_factor_mesh1",
        "dynamic_factor_mesh1",
        Shown::Fixed(4),
    ),
    (
        "K_v2",
        "dynamic_factor_mesh2",
        "dynamic_factor_mesh2",
        Shown::Fixed(4),
    ),
    ("geardyn", "geardyn_version", "geardyn.version", Shown::Text),
    ("command", "command", "geardyn.command", Shown::CsvText),
];

#[derive(Debug, Clone, Copy)]
enum Shown {
    Text,
    CsvText,
    /// A number with this many decimals.
    Fixed(usize),
    /// Metres shown in µm with this many decimals.
    Micro(usize),
}

/// The catalogue of `files`: one row per recording and design (a recording without geardyn's
/// properties, from another program or an analysis, gets one row with its name only).
pub fn catalogue(files: &[PathBuf]) -> Result<Table, CatalogueError> {
    let mut columns = vec![Column::text("file", "file")];
    for (heading, csv, _, shown) in COLUMNS {
        columns.push(match shown {
            Shown::Text => Column::text(heading, csv),
            Shown::CsvText => Column::text(heading, csv).csv_only(),
            Shown::Fixed(decimals) => Column::fixed(heading, csv, decimals),
            Shown::Micro(decimals) => Column::micrometres(heading, csv, decimals),
        });
    }
    let mut table = Table::new(columns);
    for file in files {
        let properties = read_properties(file)?;
        for row in rows(file, &properties) {
            table.push(row);
        }
    }
    Ok(table)
}

fn rows(file: &Path, properties: &Properties) -> Vec<Vec<Cell>> {
    let empty = Default::default();
    let recording = properties.get(RECORDING_PROPERTIES).unwrap_or(&empty);
    let mut designs: Vec<_> = properties
        .iter()
        .filter(|(k, _)| k.starts_with("design_"))
        .map(|(_, v)| v)
        .collect();
    if designs.is_empty() {
        designs.push(&empty);
    }
    designs
        .into_iter()
        .map(|design| {
            let mut row: Vec<Cell> = vec![file.display().to_string().into()];
            for (_, _, key, shown) in COLUMNS {
                let value = match key.strip_prefix("geardyn.") {
                    Some(k) => recording.get(k),
                    None => design.get(key),
                };
                row.push(match (value, shown) {
                    (Some(PropertyValue::Number(x)), Shown::Fixed(_) | Shown::Micro(_)) => {
                        (*x).into()
                    }
                    (Some(v), _) => v.to_string().into(),
                    (None, _) => "".into(),
                });
            }
            row
        })
        .collect()
}
