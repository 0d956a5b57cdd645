//! The recording of `geardyn demo`: six chapters laid end to end on one `story` timeline (seconds
//! of playback at 1x), so pressing play tells the story in order.
//!
//! Each chapter logs its 3D content under `/scene/chN/...` at its start and clears it at its end,
//! so the one 3D view shows only the current chapter; its markdown replaces `/chapter` at its
//! start; its plots live under `/plots/chN/...`, each in a plot of its own (a time series view
//! fits its x axis to the data it shows, so every plot spans just its chapter).

mod box_base;
mod closeup;
mod comparison;
mod machine;
mod mesh_cycle;
mod resonance;
mod startup;

use std::fmt::Write as _;
use std::path::PathBuf;

use rerun::blueprint::components::PlayState;
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, TimeColumn};

use super::blueprint::is_cut_away;
use super::{APP_ID, RecordError, Sink};
use crate::demo::Demo;
use crate::geometry::{Body, Machine};

/// The timeline every chapter is laid out on (seconds of playback at 1x).
pub const STORY_TIMELINE: &str = "story";

/// One chapter: its number, title, where it sits on the story timeline and its plots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chapter {
    /// 1..=6.
    pub number: usize,
    /// Short title.
    pub title: &'static str,
    /// Start on the story timeline (s).
    pub start_s: f64,
    /// Length on the story timeline (s).
    pub length_s: f64,
}

impl Chapter {
    /// End on the story timeline (s).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.length_s
    }

    /// The root of its 3D content.
    pub fn scene_root(&self) -> String {
        format!("/scene/ch{}", self.number)
    }

    /// The root of its plots.
    pub fn plot_root(&self) -> String {
        format!("/plots/ch{}", self.number)
    }

    /// The story time of fraction `f` (0..1) of the chapter.
    pub fn at(&self, f: f64) -> f64 {
        self.start_s + f * self.length_s
    }
}

/// The six chapters, in playing order.
pub const CHAPTERS: [Chapter; 6] = [
    Chapter {
        number: 1,
        title: "The machine: ordinary and lightweight",
        start_s: 0.0,
        length_s: 14.0,
    },
    Chapter {
        number: 2,
        title: "One mesh cycle in slow motion",
        start_s: 14.0,
        length_s: 18.0,
    },
    Chapter {
        number: 3,
        title: "Start-up from rest: backlash and bearing clearance",
        start_s: 32.0,
        length_s: 20.0,
    },
    Chapter {
        number: 4,
        title: "The box and base: simulation against the analytic solution",
        start_s: 52.0,
        length_s: 15.0,
    },
    Chapter {
        number: 5,
        title: "Resonance: a speed sweep through a natural frequency",
        start_s: 67.0,
        length_s: 20.0,
    },
    Chapter {
        number: 6,
        title: "Ordinary against lightweight, side by side",
        start_s: 87.0,
        length_s: 20.0,
    },
];

/// Entity path of each chapter's markdown (latest-at: the current chapter's text).
pub const CHAPTER_TEXT: &str = "/chapter";

/// The plots of the blueprint, top to bottom: (title, contents).
fn plots() -> Vec<(String, Vec<String>)> {
    vec![
        (
            "2 · stage-1 mesh stiffness k1/k̄1 and tooth pairs in contact".into(),
            vec!["+ /plots/ch2/**".into()],
        ),
        (
            "3 · stage-1 mesh deflection δ1 and the backlash ±b1 [µm]".into(),
            vec!["+ /plots/ch3/mesh/**".into()],
        ),
        (
            "3 · shaft 1 in its bearing: x1 − x5 and the clearance ±b15 [µm]".into(),
            vec!["+ /plots/ch3/bearing/**".into()],
        ),
        (
            "4 · box x5: simulated and analytic [µm]".into(),
            vec!["+ /plots/ch4/**".into()],
        ),
        (
            "5 · shaft 2 amplitude at the mesh frequency [µm], speed rising".into(),
            vec!["+ /plots/ch5/**".into()],
        ),
        (
            "6 · box x5, ordinary and lightweight [µm]".into(),
            vec!["+ /plots/ch6/**".into()],
        ),
    ]
}

/// The layout: the 3D scene over the chapter's text on the left, one plot per chapter on the
/// right; the time panel plays the story timeline at 1x.
fn blueprint(machines: &[(&str, &Machine)]) -> Blueprint {
    let mut contents = vec!["+ $origin/**".to_string()];
    // The box's cover and front wall are cut away in every chapter, as in `geardyn compare`.
    for (root, machine) in machines {
        contents.extend(
            machine
                .parts_of(Body::Housing)
                .filter(|p| is_cut_away(&p.name))
                .map(|p| format!("- {root}/housing/{}", p.name)),
        );
    }
    let scene: ContainerLike = Spatial3DView::new("geardyn demo (front wall and cover cut away)")
        .with_origin("/scene")
        .with_contents(contents)
        .into();
    let closeup: ContainerLike = rerun::blueprint::Spatial2DView::new(
        "stage-1 mesh close-up, true size (mm): chapters 2 and 3",
    )
    .with_origin("/closeup")
    .into();
    let text: ContainerLike = TextDocumentView::new("Chapter")
        .with_origin(CHAPTER_TEXT)
        .into();
    let plots: Vec<ContainerLike> = plots()
        .into_iter()
        .map(|(title, contents)| TimeSeriesView::new(title).with_contents(contents).into())
        .collect();
    super::blueprint::uncluttered(
        Horizontal::new([
            Vertical::new([
                scene,
                Horizontal::new([text, closeup])
                    .with_column_shares([1.6, 1.0])
                    .into(),
            ])
            .with_row_shares([3.0, 2.0])
            .into(),
            Vertical::new(plots).into(),
        ])
        .with_column_shares([1.5, 1.0]),
        TimePanel::new()
            .with_timeline(STORY_TIMELINE)
            .with_playback_speed(1.0)
            .with_play_state(PlayState::Playing),
    )
}

/// The story time column of `times` (s).
pub(crate) fn story_column(times: impl IntoIterator<Item = f64>) -> Vec<TimeColumn> {
    vec![TimeColumn::new_duration_secs(STORY_TIMELINE, times)]
}

/// Logs `markdown` as the chapter's text at its start, headed by its number, title and time
/// range, and followed by the list of chapters.
fn log_chapter_text(
    rec: &RecordingStream,
    chapter: &Chapter,
    markdown: &str,
) -> Result<(), RecordError> {
    let mut md = format!(
        "## {} · {}\n\n*Story time {:.0}–{:.0} s of {:.0} s.*\n\n{markdown}\n\n---\n",
        chapter.number,
        chapter.title,
        chapter.start_s,
        chapter.end_s(),
        CHAPTERS[CHAPTERS.len() - 1].end_s(),
    );
    for c in &CHAPTERS {
        let mark = if c.number == chapter.number {
            "▶"
        } else {
            "·"
        };
        let _ = writeln!(
            md,
            "{mark} {} {} ({:.0}–{:.0} s)  ",
            c.number,
            c.title,
            c.start_s,
            c.end_s()
        );
    }
    rec.set_duration_secs(STORY_TIMELINE, chapter.start_s);
    rec.log(CHAPTER_TEXT, &rerun::TextDocument::from_markdown(md))?;
    Ok(())
}

/// Clears the chapter's 3D content at its end, so the next chapter has the view to itself.
fn clear_scene(rec: &RecordingStream, chapter: &Chapter) -> Result<(), RecordError> {
    rec.set_duration_secs(STORY_TIMELINE, chapter.end_s());
    rec.log(chapter.scene_root(), &rerun::Clear::recursive())?;
    rec.log(closeup::root(chapter), &rerun::Clear::recursive())?;
    Ok(())
}

/// A plotted line's style, logged once.
pub(crate) fn log_line_style(
    rec: &RecordingStream,
    path: &str,
    name: &str,
    color: [u8; 3],
    width: f32,
    step: bool,
) -> Result<(), RecordError> {
    let [r, g, b] = color;
    let mut style = rerun::SeriesLines::new()
        .with_names([name])
        .with_colors([rerun::Color::from_rgb(r, g, b)])
        .with_widths([width]);
    if step {
        style = style.with_interpolation_mode(rerun::components::InterpolationMode::StepAfter);
    }
    rec.log_static(path, &style)?;
    Ok(())
}

/// A plotted line: its style and its values at story times.
pub(crate) fn log_line(
    rec: &RecordingStream,
    path: &str,
    (name, color, step): (&str, [u8; 3], bool),
    times: &[f64],
    values: impl IntoIterator<Item = f64>,
) -> Result<(), RecordError> {
    log_line_style(rec, path, name, color, 1.5, step)?;
    rec.send_columns(
        path,
        story_column(times.iter().copied()),
        rerun::Scalars::new(values).columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// Logs every part of `machine` under `root` at the chapter's start: not static, because the
/// chapter's end clears it (static data cannot be cleared per chapter).
pub(crate) fn show_machine(
    rec: &RecordingStream,
    chapter: &Chapter,
    root: &str,
    machine: &Machine,
) -> Result<(), RecordError> {
    rec.set_duration_secs(STORY_TIMELINE, chapter.start_s);
    super::scene::log_parts(rec, root, machine, false)
}

/// Moves every body of the machine under `root` through `poses` at story `times`.
pub(crate) fn move_machine(
    rec: &RecordingStream,
    root: &str,
    machine: &Machine,
    times: &[f64],
    poses: &[super::scene::Pose],
    magnify: f64,
) -> Result<(), RecordError> {
    super::scene::log_poses(
        rec,
        root,
        machine,
        || story_column(times.iter().copied()),
        poses,
        magnify,
    )
}

/// The vertex mean of a part (m, in its body's frame): where its label goes.
pub(crate) fn part_centre_m(part: &crate::geometry::Part) -> [f64; 3] {
    let p = part.positions();
    let n = p.len().max(1) as f64;
    let mut c = [0.0; 3];
    for v in &p {
        for k in 0..3 {
            c[k] += f64::from(v[k]) / n;
        }
    }
    c
}

/// Converts to the f32 triple Rerun takes.
pub(crate) fn f32x3(v: [f64; 3]) -> [f32; 3] {
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

/// Writes the demo recording of `demo` to `sink`; `only` restricts it to one chapter (1..=6).
pub fn write_demo(
    sink: Sink,
    demo: &Demo,
    only: Option<usize>,
) -> Result<Option<PathBuf>, RecordError> {
    let machines = [
        ("/scene/ch1/ordinary", &demo.ordinary.machine),
        ("/scene/ch1/lightweight", &demo.lightweight.machine),
        ("/scene/ch3/ordinary", &demo.ordinary.machine),
        ("/scene/ch4/ordinary", &demo.ordinary.machine),
        ("/scene/ch5/ordinary", &demo.ordinary.machine),
        ("/scene/ch6/ordinary", &demo.ordinary.machine),
        ("/scene/ch6/lightweight", &demo.lightweight.machine),
    ];
    let builder = rerun::RecordingStreamBuilder::new(APP_ID)
        .recording_name("geardyn demo")
        .with_blueprint(blueprint(&machines));
    let (rec, file) = match sink {
        Sink::File(file) => (builder.save(file.temp_path())?, Some(file)),
        Sink::Viewer => (builder.spawn()?, None),
    };
    rec.set_log_time_enabled(false);
    rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    rec.log_static("/scene", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    for chapter in CHAPTERS
        .iter()
        .filter(|c| only.is_none_or(|n| n == c.number))
    {
        let markdown = match chapter.number {
            1 => machine::log(&rec, chapter, demo)?,
            2 => mesh_cycle::log(&rec, chapter, demo)?,
            3 => startup::log(&rec, chapter, demo)?,
            4 => box_base::log(&rec, chapter, demo)?,
            5 => resonance::log(&rec, chapter, demo)?,
            _ => comparison::log(&rec, chapter, demo)?,
        };
        log_chapter_text(&rec, chapter, &markdown)?;
        // Logged rows (meshes, styles, the text) wait in the batcher while columns go straight
        // out; flushing here keeps the file in chapter order, so a viewer that plays while it
        // is still loading has each chapter complete when it gets there.
        rec.flush_blocking()?;
        // The last chapter stays on screen when the story ends.
        if chapter.number < CHAPTERS.len() {
            clear_scene(&rec, chapter)?;
        }
    }
    rec.flush_blocking()?;
    drop(rec);
    match file {
        Some(f) => Ok(Some(f.commit()?)),
        None => Ok(None),
    }
}
