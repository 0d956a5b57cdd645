//! A recording as a self-contained web page: the Rerun web viewer's files for this exact Rerun
//! version (from the `re_web_viewer_server` crate, embedded in the binary, never downloaded at
//! run time), the recording, and an `index.html` that opens it by an absolute URL built from
//! the page's own location, so the folder works from any static host and from a local server.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use geardyn_record::{Layout, Properties, PropertyValue, RECORDING_PROPERTIES, read_properties};

/// The folder's marker: a folder holding it may be replaced by a new share.
pub const MARKER: &str = "geardyn-share.txt";
/// The recording's name in the folder.
pub const RECORDING: &str = "recording.rrd";
/// The viewer page (Rerun's own, with its handle exposed as `window.geardyn_handle`).
pub const VIEWER_PAGE: &str = "viewer.html";

/// The layout file of `layout` beside the recording `rrd`: `X.rrd` → `X.teacher.rbl`.
pub fn layout_file(rrd: &Path, layout: Layout) -> PathBuf {
    rrd.with_extension(format!("{layout}.rbl"))
}

/// The name of the layout file of `layout` in a share folder (`teacher.rbl`).
pub fn shared_layout(layout: Layout) -> String {
    format!("{layout}.rbl")
}

/// Why a folder could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ShareError {
    /// The input is not a readable `.rrd` file.
    #[error("{path}: not a Rerun recording (give the .rrd a geardyn command saved)")]
    NotRecording {
        /// The path given.
        path: PathBuf,
    },
    /// The output exists and is not a share folder.
    #[error(
        "--out {path}: exists and is not a folder geardyn shared (no {MARKER}); choose a new \
         folder or remove it"
    )]
    OutExists {
        /// The folder.
        path: PathBuf,
    },
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// The recording could not be copied (it is damaged, or the disk is full).
    #[error(transparent)]
    Copy(#[from] geardyn_record::RecordError),
    /// The embedded viewer's files could not be read (a build without them).
    #[error("the embedded Rerun web viewer: {0}")]
    Viewer(String),
}

impl geardyn_core::error::Kinded for ShareError {
    fn kind(&self) -> geardyn_core::error::ErrorKind {
        use geardyn_core::error::ErrorKind;
        match self {
            ShareError::NotRecording { .. } | ShareError::OutExists { .. } => ErrorKind::BadInput,
            ShareError::Io { .. } | ShareError::Copy(_) => ErrorKind::Io,
            ShareError::Viewer(_) => ErrorKind::Internal,
        }
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Shared {
    /// The folder.
    pub dir: PathBuf,
    /// Its size in bytes (viewer, recording and layouts).
    pub bytes: u64,
    /// The layouts it offers (the `.rbl` files found beside the recording).
    pub layouts: Vec<Layout>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> ShareError + '_ {
    move |source| ShareError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks, before any work, that `out` can take a share folder: absent, an empty folder, or a
/// folder geardyn shared before.
pub fn check_out(out: &Path) -> Result<(), ShareError> {
    if out.exists() && !out.join(MARKER).is_file() {
        let empty = out.is_dir() && fs::read_dir(out).map_err(io(out))?.next().is_none();
        if !empty {
            return Err(ShareError::OutExists {
                path: out.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// The title a recording gives itself (its `title` property), if it has one.
pub fn recorded_title(rrd: &Path) -> Option<String> {
    match read_properties(rrd)
        .ok()?
        .get(RECORDING_PROPERTIES)?
        .get("title")?
    {
        PropertyValue::Text(t) => Some(t.clone()),
        PropertyValue::Number(_) => None,
    }
}

/// Writes the folder `out` for the recording `rrd`, titled `title`, with the layout files found
/// beside it ([`layout_file`]). The folder is assembled beside `out` and renamed into place; an
/// existing share folder there is replaced, any other existing path refused.
pub fn share(rrd: &Path, out: &Path, title: &str) -> Result<Shared, ShareError> {
    let is_rrd = rrd.extension().and_then(|e| e.to_str()) == Some("rrd") && rrd.is_file();
    let mut magic = [0u8; 4];
    let readable = fs::File::open(rrd)
        .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut magic))
        .is_ok();
    if !(is_rrd && readable && magic.starts_with(b"RRF")) {
        return Err(ShareError::NotRecording {
            path: rrd.to_path_buf(),
        });
    }
    check_out(out)?;
    let viewer = re_web_viewer_server::WebViewerData::load(None)
        .map_err(|e| ShareError::Viewer(e.to_string()))?;
    let name = out
        .file_name()
        .map_or_else(|| "share".into(), |n| n.to_string_lossy().into_owned());
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let partial = parent.join(format!(".{name}.partial-{}", std::process::id()));
    if partial.exists() {
        fs::remove_dir_all(&partial).map_err(io(&partial))?;
    }
    fs::create_dir_all(&partial).map_err(io(&partial))?;
    let viewer_page = String::from_utf8_lossy(viewer.index_html()).replace(
        "let handle = new wasm_bindgen.WebHandle(options);",
        "let handle = new wasm_bindgen.WebHandle(options);\n        window.geardyn_handle = handle;",
    );
    if !viewer_page.contains("window.geardyn_handle") {
        return Err(ShareError::Viewer(
            "its index.html has no WebHandle line to expose".into(),
        ));
    }
    let layouts: Vec<Layout> = Layout::ALL
        .into_iter()
        .filter(|l| layout_file(rrd, *l).is_file())
        .collect();
    // A recording whose properties cannot be read is still shared, without its catalogue row.
    let properties = read_properties(rrd).unwrap_or_default();
    let (index, mark) = (index_html(title, &layouts, &properties), marker(title));
    let files: [(&str, &[u8]); 8] = [
        (VIEWER_PAGE, viewer_page.as_bytes()),
        ("re_viewer.js", viewer.viewer_js()),
        ("re_viewer_bg.wasm", viewer.viewer_wasm()),
        ("favicon.ico", viewer.favicon()),
        ("apple-touch-icon.png", viewer.apple_touch_icon()),
        ("sw.js", viewer.sw_js()),
        ("index.html", index.as_bytes()),
        (MARKER, mark.as_bytes()),
    ];
    let mut bytes = 0;
    for (file, data) in files {
        let path = partial.join(file);
        fs::write(&path, data).map_err(io(&path))?;
        bytes += data.len() as u64;
    }
    let copy = partial.join(RECORDING);
    // With layout files the page opens the recording with one of them, so the copy carries no
    // layout of its own to compete with it.
    bytes += if layouts.is_empty() {
        fs::copy(rrd, &copy).map_err(io(&copy))?
    } else {
        geardyn_record::copy_without_layout(rrd, &copy)?
    };
    for l in &layouts {
        let copy = partial.join(shared_layout(*l));
        bytes += fs::copy(layout_file(rrd, *l), &copy).map_err(io(&copy))?;
    }
    if out.exists() {
        let old = parent.join(format!(".{name}.old-{}", std::process::id()));
        fs::rename(out, &old).map_err(io(out))?;
        fs::rename(&partial, out).map_err(io(out))?;
        fs::remove_dir_all(&old).map_err(io(&old))?;
    } else {
        fs::rename(&partial, out).map_err(io(out))?;
    }
    Ok(Shared {
        dir: out.to_path_buf(),
        bytes,
        layouts,
    })
}

fn marker(title: &str) -> String {
    format!(
        "A web page of a geardyn recording ({title}), written by geardyn {}.\n\
         geardyn share replaces this folder when asked to write it again.\n",
        env!("CARGO_PKG_VERSION")
    )
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The rows "About this run" shows for each design, from the recording's properties: label,
/// key, unit scale, decimals.
const ABOUT_ROWS: [(&str, &str, f64, usize); 8] = [
    ("input torque (N m)", "input_torque_n_m", 1.0, 0),
    ("speed (rpm)", "input_speed_rpm", 1.0, 0),
    ("box x5 peak-to-peak (µm)", "peak_to_peak_x5_m", 1e6, 3),
    ("shaft x2 peak-to-peak (µm)", "peak_to_peak_x2_m", 1e6, 3),
    (
        "mesh deflection δ1 peak-to-peak (µm)",
        "peak_to_peak_delta1_m",
        1e6,
        3,
    ),
    ("dynamic factor K_v1", "dynamic_factor_mesh1", 1.0, 4),
    ("dynamic factor K_v2", "dynamic_factor_mesh2", 1.0, 4),
    ("simulated (s)", "duration_s", 1.0, 3),
];

/// "About this run": a table of each design's identity and key results, from the properties.
fn about_html(properties: &Properties) -> String {
    let designs: Vec<&std::collections::BTreeMap<String, PropertyValue>> = properties
        .iter()
        .filter(|(k, _)| k.starts_with("design_"))
        .map(|(_, v)| v)
        .collect();
    if designs.is_empty() {
        return String::new();
    }
    let text = |d: &std::collections::BTreeMap<String, PropertyValue>, k: &str| {
        d.get(k).map(|v| escape(&v.to_string())).unwrap_or_default()
    };
    let mut html = String::from("<details><summary>About this run</summary><table><tr><th></th>");
    for d in &designs {
        write!(html, "<th>{}</th>", text(d, "name")).ok();
    }
    html.push_str("</tr>");
    let mut row = |label: &str, cells: Vec<String>| {
        if cells.iter().any(|c| !c.is_empty()) {
            write!(html, "<tr><td>{label}</td>").ok();
            for c in cells {
                write!(html, "<td>{c}</td>").ok();
            }
            html.push_str("</tr>");
        }
    };
    for (label, key) in [
        ("design hash", "design_hash"),
        ("gear train", "gear_train"),
        ("joint", "joint"),
    ] {
        row(label, designs.iter().map(|d| text(d, key)).collect());
    }
    for (label, key, scale, decimals) in ABOUT_ROWS {
        row(
            label,
            designs
                .iter()
                .map(|d| match d.get(key) {
                    Some(PropertyValue::Number(x)) => format!("{:.*}", decimals, x * scale),
                    _ => String::new(),
                })
                .collect(),
        );
    }
    html.push_str("</table>");
    if let Some(c) = properties
        .get(RECORDING_PROPERTIES)
        .and_then(|g| g.get("command"))
    {
        write!(
            html,
            "<p>Made with <code>{}</code>.</p>",
            escape(&c.to_string())
        )
        .ok();
    }
    html.push_str("</details>");
    html
}

/// The layout buttons, one per layout file; the recording's own is pressed.
fn layout_buttons(layouts: &[Layout], recorded: Option<&str>) -> String {
    if layouts.is_empty() {
        return String::new();
    }
    let mut html = String::from("<nav>Layout:");
    for l in layouts {
        write!(
            html,
            " <button data-layout=\"{l}\" aria-pressed=\"{}\">{l}</button>",
            recorded == Some(l.as_str())
        )
        .ok();
    }
    html.push_str("</nav>");
    html
}

/// The page: a short header and the viewer below it, opened on the recording by an absolute
/// URL derived from the page's own location (the viewer does not take a relative one).
fn index_html(title: &str, layouts: &[Layout], properties: &Properties) -> String {
    let title = escape(title);
    let version = env!("CARGO_PKG_VERSION");
    let recorded = match properties
        .get(RECORDING_PROPERTIES)
        .and_then(|g| g.get("layout"))
    {
        Some(PropertyValue::Text(l)) if layouts.iter().any(|k| k.as_str() == l) => l.as_str(),
        // Layout files without a recorded layout (a recording from before layouts): the first.
        _ => layouts.first().map_or("", |l| l.as_str()),
    };
    let buttons = layout_buttons(layouts, Some(recorded));
    let about = about_html(properties);
    let known: Vec<String> = layouts.iter().map(|l| format!("\"{l}\"")).collect();
    let known = known.join(", ");
    let local = if recorded.is_empty() {
        String::new()
    } else {
        format!("{recorded}.rbl")
    };
    format!(
        r#"<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
  html, body {{ margin: 0; height: 100%; background: #0d1011; color: #cad8de;
    font: 14px/1.4 system-ui, sans-serif; }}
  body {{ display: flex; flex-direction: column; }}
  header {{ padding: 6px 12px; border-bottom: 1px solid #2a3236; }}
  header b {{ color: #fff; }}
  header code {{ color: #9fd; }}
  iframe {{ flex: 1; border: 0; width: 100%; }}
  nav {{ display: inline; margin-left: 1em; }}
  nav button {{ background: #1c2428; color: #cad8de; border: 1px solid #3a4a50;
    border-radius: 4px; padding: 1px 8px; cursor: pointer; }}
  nav button[aria-pressed="true"] {{ background: #2f6f8f; color: #fff; }}
  details {{ display: inline-block; margin-left: 1em; vertical-align: top; }}
  details table {{ border-collapse: collapse; margin: 4px 0; }}
  details td, details th {{ padding: 1px 8px; border-bottom: 1px solid #2a3236; text-align: right; }}
  details td:first-child {{ text-align: left; }}
</style>
</head>
<body>
<header><b>{title}</b> · a recording of <b>geardyn {version}</b> (the two-stage reducer's
vibration, after Zhang 2024), in the Rerun 0.36.3 web viewer (WebGL2). To open it locally:
<code>pip install rerun-sdk==0.36.3</code>, then <code>rerun {RECORDING} {local}</code> in this folder;
or serve the folder (<code>python3 -m http.server</code>, <code>geardyn serve</code>).{buttons}{about}</header>
<iframe id="viewer" title="Rerun viewer" allow="fullscreen"></iframe>
<script>
  // The viewer needs absolute URLs: build them from this page's location. With layout files
  // the recording (which then carries none of its own) opens with exactly one of them: the one
  // asked for (`index.html?layout=teacher`), else the one it was recorded in.
  const here = window.location.href;
  const known = [{known}];
  const recorded = "{recorded}";
  function open_viewer(layout) {{
    const viewer = new URL("{VIEWER_PAGE}", here);
    viewer.searchParams.append("url", new URL("{RECORDING}", here).href);
    if (known.includes(layout)) {{
      viewer.searchParams.append("url", new URL(layout + ".rbl", here).href);
    }}
    viewer.searchParams.set("renderer", "webgl");
    viewer.searchParams.set("hide_welcome_screen", "");
    viewer.searchParams.set("persist", "0");
    document.getElementById("viewer").src = viewer.href;
    for (const b of document.querySelectorAll("nav button")) {{
      b.setAttribute("aria-pressed", String(b.dataset.layout === layout));
    }}
  }}
  for (const b of document.querySelectorAll("nav button")) {{
    b.addEventListener("click", () => {{
      const page = new URL(window.location.href);
      page.searchParams.set("layout", b.dataset.layout);
      history.replaceState(null, "", page.href);
      open_viewer(b.dataset.layout);
    }});
  }}
  const asked = new URLSearchParams(window.location.search).get("layout");
  open_viewer(known.includes(asked) ? asked : recorded);
</script>
</body>
</html>
"#
    )
}
