//! Recording properties: what a recording is, so that a folder of recordings is a catalogue.
//!
//! Properties live under `/__properties/...` (Rerun's recording properties: the viewer shows
//! them when the recording is selected, `rerun rrd print -vvv` prints them). geardyn writes
//! one entity `geardyn` for the recording and one `design_<name>` per design; every value is a
//! text or a number (`f64`, the run's own bits). [`read_properties`] reads them back.
//!
//! | entity | key | value |
//! |---|---|---|
//! | `geardyn` | `version`, `title`, `command`, `recording`, `layout`, `designs` | text |
//! | `geardyn` | `magnification` | number (runs only) |
//! | `design_<name>` | `name`, `design_hash`, `origin`, `gear_train`, `joint` | text |
//! | `design_<name>` | `input_torque_n_m`, `input_speed_rpm`, masses, `omega_n_rad_s`, … | number |
//! | `design_<name>` | `peak_to_peak_<dof>_m`, `rms_<dof>_m` (δ1 δ2 x1 x2 x4 x5 x6) | number |
//! | `design_<name>` | `dynamic_factor_mesh1`, `dynamic_factor_mesh2`, `window_start_s` | number |
//! | `design_<name>` | `series_bucket_outputs`, `series_bucket_s`, `motion_frame_s` (the rates kept) | number |

use std::collections::BTreeMap;
use std::path::Path;

use rerun::RecordingStream;
use rerun::components::{Scalar, Text};

use crate::RecordError;
use crate::layout::Layout;
use crate::run::RecordedRun;
use geardyn_core::design::Design;
use geardyn_core::model::Dof;

/// The entity (under `/__properties`) of the recording's own properties.
pub const RECORDING_PROPERTIES: &str = "geardyn";

/// The entity (under `/__properties`) of a design's properties.
pub fn design_properties(design: &str) -> String {
    format!("design_{design}")
}

/// What a recording is, beyond its data: written into its properties.
#[derive(Debug, Clone, Copy)]
pub struct About<'a> {
    /// The recording's title (its name in the viewer).
    pub title: &'a str,
    /// The command line that made it.
    pub command: &'a str,
    /// Which geardyn recording: `simulate`, `compare`, `demo`.
    pub recording: &'a str,
    /// The layout the recording opens in.
    pub layout: Layout,
}

/// One property value.
#[derive(Debug, Clone, PartialEq)]
pub enum PropertyValue {
    /// A text.
    Text(String),
    /// A number.
    Number(f64),
}

impl std::fmt::Display for PropertyValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PropertyValue::Text(t) => f.write_str(t),
            PropertyValue::Number(x) => write!(f, "{x}"),
        }
    }
}

/// The properties of one recording: entity (under `/__properties`, e.g. `geardyn`,
/// `design_ordinary`) → key → value. Rerun's own (`RecordingInfo:name`, `start_time`) are left
/// out.
pub type Properties = BTreeMap<String, BTreeMap<String, PropertyValue>>;

/// Sends the recording's properties.
pub(crate) fn log_recording(
    rec: &RecordingStream,
    about: &About<'_>,
    designs: &[&Design],
    magnify: Option<f64>,
) -> Result<(), RecordError> {
    let names: Vec<&str> = designs.iter().map(|d| d.name()).collect();
    let mut values = rerun::AnyValues::default();
    for (k, v) in [
        ("version", env!("CARGO_PKG_VERSION")),
        ("title", about.title),
        ("command", about.command),
        ("recording", about.recording),
        ("layout", about.layout.as_str()),
        ("designs", &names.join(",")),
    ] {
        values = values.with_component::<Text>(k, [v]);
    }
    if let Some(m) = magnify {
        values = values.with_component::<Scalar>("magnification", [m]);
    }
    rec.send_property(RECORDING_PROPERTIES, &values)?;
    Ok(())
}

/// The texts that identify a design: name, hash, origin, gear train, joint.
fn design_texts(design: &Design) -> [(&'static str, String); 5] {
    let p = design.params();
    [
        ("name", design.name().to_string()),
        ("design_hash", design.content_hash()),
        ("origin", design.origin.clone()),
        ("gear_train", p.gear_train.as_str().to_string()),
        ("joint", p.joint.as_str().to_string()),
    ]
}

/// Sends a design's properties without results (a recording that is not one run, the demo).
pub(crate) fn log_design(rec: &RecordingStream, design: &Design) -> Result<(), RecordError> {
    let p = design.params();
    let mut values = rerun::AnyValues::default();
    for (k, v) in design_texts(design) {
        values = values.with_component::<Text>(k, [v]);
    }
    for (k, v) in [
        ("input_torque_n_m", p.load.input_torque_n_m),
        ("input_speed_rpm", p.load.input_speed_rpm),
    ] {
        values = values.with_component::<Scalar>(k, [v]);
    }
    rec.send_property(design_properties(design.name()), &values)?;
    Ok(())
}

/// Sends each run's design, parameters and key results.
pub(crate) fn log_runs(rec: &RecordingStream, runs: &[RecordedRun<'_>]) -> Result<(), RecordError> {
    for r in runs {
        let p = &r.model().physical;
        let mut values = rerun::AnyValues::default();
        for (k, v) in design_texts(r.design) {
            values = values.with_component::<Text>(k, [v]);
        }
        let [body1, body2, body4] = p.body_mass_kg();
        let s = r.summary;
        let kv = s.dynamic_factor();
        let o = r.simulation.options();
        let output_spacing_s = o.dt_tau * o.every as f64 / p.omega_n_rad_s();
        let motion_frame_s = match r.samples {
            [a, b, ..] => (b.t_s - a.t_s) * r.motion_stride as f64,
            _ => 0.0,
        };
        let mut numbers: Vec<(String, f64)> = [
            ("input_torque_n_m", p.input_torque_n_m),
            ("input_speed_rpm", r.design.params().load.input_speed_rpm),
            ("input_speed_rad_s", p.input_speed_rad_s),
            ("dynamic_factor_mesh1", kv[0]),
            ("dynamic_factor_mesh2", kv[1]),
            ("window_start_s", s.window_start_s),
            ("m1_kg", p.masses.gear_mass_kg[0]),
            ("m2_kg", p.masses.gear_mass_kg[1]),
            ("m3_kg", p.masses.gear_mass_kg[2]),
            ("m4_kg", p.masses.gear_mass_kg[3]),
            ("x1_body_kg", body1),
            ("x2_body_kg", body2),
            ("x4_body_kg", body4),
            ("m5_kg", p.box_mass_kg),
            ("m6_kg", p.base_mass_kg),
            ("omega_n_rad_s", p.omega_n_rad_s()),
            ("mesh_stiffness_n_per_m", p.mesh_stiffness_n_per_m[0]),
            ("mesh2_stiffness_n_per_m", p.mesh_stiffness_n_per_m[1]),
            ("dt_tau", r.simulation.options().dt_tau),
            ("duration_s", r.simulation.duration_s()),
            // The rates the recording keeps: outputs per bucket of the series' min/max
            // envelope (1: every output), and the spacing of the 3D motion's frames.
            ("series_bucket_outputs", r.series_bucket_outputs as f64),
            (
                "series_bucket_s",
                r.series_bucket_outputs as f64 * output_spacing_s,
            ),
            ("motion_frame_s", motion_frame_s),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        for dof in Dof::ALL {
            let a = s.of(dof);
            numbers.push((format!("peak_to_peak_{}_m", dof.name()), a.peak_to_peak));
            numbers.push((format!("rms_{}_m", dof.name()), a.rms));
        }
        for (k, v) in numbers {
            // Never empty, so always an identifier.
            if let Ok(id) = rerun::ComponentIdentifier::try_new(&k) {
                values = values.with_component::<Scalar>(id, [v]);
            }
        }
        rec.send_property(design_properties(r.design.name()), &values)?;
    }
    Ok(())
}

/// Why the properties of a file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadPropertiesError {
    /// The file could not be opened.
    #[error("{}: {source}", path.display())]
    Open {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a Rerun recording (or is damaged): check that it is an `.rrd` written by
    /// Rerun 0.36.
    #[error("{}: not a readable Rerun recording: {message}", path.display())]
    Decode {
        /// The file.
        path: std::path::PathBuf,
        /// The decoder's message.
        message: String,
    },
}

impl geardyn_core::error::Kinded for ReadPropertiesError {
    fn kind(&self) -> geardyn_core::error::ErrorKind {
        match self {
            ReadPropertiesError::Open { .. } => geardyn_core::error::ErrorKind::Io,
            ReadPropertiesError::Decode { .. } => geardyn_core::error::ErrorKind::BadInput,
        }
    }
}

/// Reads the properties of the recording in `path` (every recording store's, merged; the
/// blueprints' are not properties). A value logged twice keeps the last.
pub fn read_properties(path: &Path) -> Result<Properties, ReadPropertiesError> {
    use rerun::StoreKind;
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};

    let decode = |message: String| ReadPropertiesError::Decode {
        path: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|source| ReadPropertiesError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    let decoder = DecoderApp::decode_eager(std::io::BufReader::new(file))
        .map_err(|e| decode(e.to_string()))?;
    let mut properties = Properties::new();
    for msg in decoder {
        let LogMsg::ArrowMsg(store, arrow) = msg.map_err(|e| decode(e.to_string()))? else {
            continue;
        };
        if store.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| decode(e.to_string()))?;
        let entity = chunk.entity_path().to_string();
        let Some(name) = entity.strip_prefix("/__properties/") else {
            continue;
        };
        let values = properties.entry(name.to_string()).or_default();
        for (key, value) in chunk_values(&chunk) {
            values.insert(key, value);
        }
    }
    Ok(properties)
}

/// The last value of each text or number component of a chunk, by component name.
fn chunk_values(chunk: &rerun::log::Chunk) -> Vec<(String, PropertyValue)> {
    use rerun::external::arrow::array::{Array, AsArray};
    use rerun::external::arrow::datatypes::{DataType, Float64Type};

    let mut out = Vec::new();
    for (list, id) in chunk
        .components()
        .list_arrays()
        .zip(chunk.components_identifiers())
    {
        let Some(row) = (0..list.len()).rev().find(|&i| list.is_valid(i)) else {
            continue;
        };
        let cell = list.value(row);
        if cell.is_empty() {
            continue;
        }
        let value = match cell.data_type() {
            DataType::Utf8 => PropertyValue::Text(cell.as_string::<i32>().value(0).to_string()),
            DataType::Float64 => PropertyValue::Number(cell.as_primitive::<Float64Type>().value(0)),
            _ => continue,
        };
        out.push((id.as_str().to_string(), value));
    }
    out
}
