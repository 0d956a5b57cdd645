//! Layouts for each audience, and blueprint files (`.rbl`) that switch a recording to one.
//!
//! A recording carries one layout (its blueprint, activated when it opens); a `.rbl` file beside
//! it carries another for the same application id, which a running viewer switches to when the
//! file is dropped on it. (Named together on the command line, `rerun run.rrd run.teacher.rbl`,
//! the two race in Rerun 0.36 and the recording's own usually wins; [`copy_without_layout`]
//! makes a copy that carries none, for a page that opens it with one layout file.) The layouts
//! differ in what they show, never in the data.

use std::path::Path;

use rerun::blueprint::{Blueprint, BlueprintActivation};

use crate::RecordError;
use crate::sink::APP_ID;

/// Who a layout is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Layout {
    /// The command's own layout: the machines, the main plots, the notes.
    Standard,
    /// For a class: the story and a large 3D view, playing.
    Teacher,
    /// For an engineer: every series, the tables and the contact state lanes.
    Engineer,
}

impl Layout {
    /// Every layout, in the order the help lists them.
    pub const ALL: [Layout; 3] = [Layout::Standard, Layout::Teacher, Layout::Engineer];

    /// The name on the command line and in file names (`run.teacher.rbl`).
    pub fn as_str(self) -> &'static str {
        match self {
            Layout::Standard => "standard",
            Layout::Teacher => "teacher",
            Layout::Engineer => "engineer",
        }
    }
}

impl std::fmt::Display for Layout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Layout {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Layout::ALL
            .into_iter()
            .find(|l| l.as_str() == s)
            .ok_or_else(|| format!("unknown layout `{s}`: use standard, teacher or engineer"))
    }
}

/// Writes `blueprint` as a blueprint file at `path` (the caller renames it into place): one
/// blueprint store of geardyn's application id, activated and made the default when opened.
pub(crate) fn write_blueprint_file(path: &Path, blueprint: &Blueprint) -> Result<(), RecordError> {
    let layout_error = |message: String| RecordError::Layout {
        path: path.to_path_buf(),
        message,
    };
    // The blueprint is built in memory through a blueprint stream, whose own (empty) store is
    // left out: the file holds only the layout's store, as one saved from Python does.
    crate::sink::rerun_on()?;
    let (stream, storage) = rerun::RecordingStreamBuilder::new(APP_ID)
        .enabled(true) // as in `sink::open`
        .blueprint()
        .memory()?;
    blueprint.send(
        &stream,
        BlueprintActivation {
            make_active: true,
            make_default: true,
        },
    )?;
    stream.flush_blocking()?;
    let own = stream.store_info().map(|info| info.store_id.clone());
    let messages = storage.take();
    drop(stream);
    let file = rerun::sink::FileSink::new(path).map_err(|e| layout_error(e.to_string()))?;
    for message in messages {
        if Some(message.store_id()) != own.as_ref() {
            file.send(message);
        }
    }
    file.flush_blocking(std::time::Duration::from_secs(60))
        .map_err(|e| layout_error(e.to_string()))?;
    // Dropping the sink writes the footer and joins its writer thread.
    drop(file);
    Ok(())
}

/// Copies the recording `source` to `target` without its blueprints (and their activation), so
/// that a layout file opened with it is the only layout: a viewer given a recording that
/// carries its own active layout and a `.rbl` beside it shows whichever arrives last. The data
/// are copied message by message, unchanged. Returns the bytes written.
pub fn copy_without_layout(source: &Path, target: &Path) -> Result<u64, RecordError> {
    use rerun::StoreKind;
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::LogMsg;

    let fail = |message: String| RecordError::Layout {
        path: target.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(source)
        .map_err(|e| fail(format!("reading {}: {e}", source.display())))?;
    let decoder = DecoderApp::decode_eager(std::io::BufReader::new(file))
        .map_err(|e| fail(format!("{} is not a recording: {e}", source.display())))?;
    let sink = rerun::sink::FileSink::new(target).map_err(|e| fail(e.to_string()))?;
    for message in decoder {
        let message = message.map_err(|e| fail(format!("{} is damaged: {e}", source.display())))?;
        let keep = match &message {
            LogMsg::SetStoreInfo(info) => info.info.store_id.kind() == StoreKind::Recording,
            LogMsg::ArrowMsg(store, _) => store.kind() == StoreKind::Recording,
            LogMsg::BlueprintActivationCommand(_) => false,
        };
        if keep {
            sink.send(message);
        }
    }
    sink.flush_blocking(std::time::Duration::from_secs(600))
        .map_err(|e| fail(e.to_string()))?;
    drop(sink);
    std::fs::metadata(target)
        .map(|m| m.len())
        .map_err(|e| fail(e.to_string()))
}
