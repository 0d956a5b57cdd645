//! Why a recording could not be written.

use geardyn_core::error::{ErrorKind, Kinded};

/// Errors of the recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Rerun refused data or could not open its sink (for a viewer: is `rerun` on PATH?
    /// `pip install rerun-sdk==0.36.3`).
    #[error("rerun: {0}")]
    Rerun(#[from] rerun::RecordingStreamError),
    /// A component column could not be built: a bug.
    #[error("rerun serialisation: {0}")]
    Serialize(#[from] rerun::SerializationError),
    /// The viewer could not be started (is `rerun` on PATH and executable? `pip install
    /// rerun-sdk==0.36.3`, or save the recording with `--save FILE.rrd`).
    #[error("starting the Rerun viewer: {0}")]
    Spawn(#[from] rerun::SpawnError),
    /// The viewer did not start and there is no file to take the recording instead (the
    /// default file could not be reserved): save it with `--save FILE.rrd` in a writable folder.
    #[error(
        "{why}, and the default file could not be reserved here: save the recording with \
         --save FILE.rrd"
    )]
    NoViewer {
        /// Why the viewer did not take the recording.
        why: String,
    },
    /// Rerun's switch `RERUN` says off in this process's environment: the Rerun SDK (0.36.3)
    /// then builds empty blueprints and panics sending them. Unset `RERUN` (or set it on) in
    /// this process; the `geardyn` command line reads it as "start no viewer" and clears it.
    #[error(
        "RERUN={value} is set: the Rerun SDK writes no blueprint then; unset RERUN to write the \
         recording"
    )]
    RerunOff {
        /// The value found.
        value: String,
    },
    /// Flushing to the sink failed (disk full, viewer gone).
    #[error("rerun flush: {0}")]
    Flush(#[from] rerun::sink::SinkFlushError),
    /// A blueprint file could not be written (is the folder writable, the disk not full?).
    #[error("writing the layout {}: {message}", path.display())]
    Layout {
        /// The `.rbl` file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl Kinded for RecordError {
    fn kind(&self) -> ErrorKind {
        match self {
            RecordError::Rerun(_)
            | RecordError::Spawn(_)
            | RecordError::NoViewer { .. }
            | RecordError::RerunOff { .. }
            | RecordError::Flush(_)
            | RecordError::Layout { .. } => ErrorKind::Io,
            RecordError::Serialize(_) => ErrorKind::Internal,
        }
    }
}
