//! Why a design could not be loaded or used.

use std::path::PathBuf;

/// Errors in reading or checking a design. Each message names the source, the key and the fix.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The file could not be read: check the path and its permissions.
    #[error("cannot read design file {path}")]
    Read {
        /// The path given.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed, a key is missing or unknown, or a value has the wrong type:
    /// compare with `geardyn designs show ordinary --toml`.
    #[error("{origin}: {message}")]
    Parse {
        /// The file (or built-in design) that was parsed.
        origin: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value is outside its physical range: set it inside the range given.
    #[error("{origin}: `{key}` = {value} is out of range: {rule}")]
    OutOfRange {
        /// The file (or built-in design).
        origin: String,
        /// The dotted key, with the element (e.g. `gears.mass_kg[2]`).
        key: String,
        /// The value found.
        value: String,
        /// The allowed range, in words.
        rule: String,
    },
    /// No built-in design has this name and no file exists at this path:
    /// run `geardyn designs list`, or give a path to a `.toml` file.
    #[error("no design `{0}`: not a built-in design ({1}) and no such file")]
    Unknown(String, String),
}
