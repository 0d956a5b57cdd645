//! Where a recording goes, and the one way a recording stream is opened and closed.

use std::path::Path;
use std::time::{Duration, Instant};

use rerun::RecordingStream;
use rerun::blueprint::Blueprint;

use crate::RecordError;

/// The Rerun application id of every geardyn recording (blueprints are bound to it).
pub const APP_ID: &str = "geardyn";

/// Where a recording goes.
#[derive(Debug, Clone, Copy)]
pub enum Sink<'p> {
    /// A file at this path. A program writes to a temporary name and renames the file into
    /// place once the writer has returned, so that a failed recording never leaves a torn one.
    File(&'p Path),
    /// A viewer started by [`Viewer::spawn`] (check [`Viewer::listening_within`] first: data
    /// sent to a port nobody listens on waits there for ever).
    Viewer(Viewer),
}

/// A Rerun viewer started for a recording, by the port it listens on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewer {
    port: u16,
}

impl Viewer {
    /// Starts `rerun` from PATH without waiting for it, or finds a process already listening
    /// on Rerun's port (taken for a viewer, as the Rerun SDK does).
    pub fn spawn() -> Result<Self, RecordError> {
        let info = rerun::spawn(&rerun::SpawnOptions::default())?;
        Ok(Self { port: info.port })
    }

    /// The local port the viewer listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// Whether the viewer accepts connections within `timeout`. A viewer that could not open
    /// its window (no GPU driver, no display) exits at once, and Rerun's gRPC client would
    /// then retry the connection for ever while the recording fills its queue: a caller asks
    /// this before sending, and saves the recording to a file when it says no.
    /// `give_up` is asked between attempts (Ctrl-C): when it says yes, the answer is no at once.
    pub fn listening_within(&self, timeout: Duration, give_up: &dyn Fn() -> bool) -> bool {
        let addr = std::net::SocketAddr::from(([127, 0, 0, 1], self.port));
        let start = Instant::now();
        loop {
            if std::net::TcpStream::connect_timeout(&addr, Duration::from_millis(500)).is_ok() {
                return true;
            }
            if start.elapsed() >= timeout || give_up() {
                return false;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

/// Refuses to record while Rerun's switch `RERUN` says off: the SDK's blueprints (built on
/// streams of their own, which read the switch) would be empty and sending one panics.
pub(crate) fn rerun_on() -> Result<(), RecordError> {
    if rerun::decide_logging_enabled(true) {
        Ok(())
    } else {
        Err(RecordError::RerunOff {
            value: std::env::var("RERUN").unwrap_or_default(),
        })
    }
}

/// Opens a recording called `title` with `blueprint`. No wall-clock `log_time` column: the data
/// columns of two runs are then identical (the recording id and start time in the properties
/// still differ).
pub(crate) fn open(
    sink: Sink<'_>,
    title: &str,
    blueprint: Blueprint,
) -> Result<RecordingStream, RecordError> {
    rerun_on()?;
    // Enabled explicitly: the stream itself would otherwise read `RERUN` again.
    let builder = rerun::RecordingStreamBuilder::new(APP_ID)
        .enabled(true)
        .recording_name(title)
        .with_blueprint(blueprint);
    let rec = match sink {
        Sink::File(path) => builder.save(path)?,
        Sink::Viewer(viewer) => {
            builder.connect_grpc_opts(format!("rerun+http://127.0.0.1:{}/proxy", viewer.port))?
        }
    };
    rec.set_log_time_enabled(false);
    Ok(rec)
}

/// Flushes everything to the sink and closes it.
pub(crate) fn close(rec: RecordingStream) -> Result<(), RecordError> {
    rec.flush_blocking()?;
    drop(rec);
    Ok(())
}
