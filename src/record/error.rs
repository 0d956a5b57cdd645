//! Why a recording could not be written.

/// Errors of the recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Rerun refused data or could not open its sink (for `Viewer`: is `rerun` on PATH?
    /// `pip install rerun-sdk==0.36.3`).
    #[error("rerun: {0}")]
    Rerun(#[from] rerun::RecordingStreamError),
    /// A component column could not be built.
    #[error("rerun serialisation: {0}")]
    Serialize(#[from] rerun::SerializationError),
    /// Flushing to the sink failed.
    #[error("rerun flush: {0}")]
    Flush(#[from] rerun::sink::SinkFlushError),
    /// The output file could not be created or renamed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}
