//! The recording of `geardyn demo`: seven chapters laid end to end on one `story` timeline (seconds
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
mod real_stiffness;
mod resonance;
mod startup;
mod story;

pub use story::{CHAPTER_TEXT, CHAPTERS, Chapter, DemoMachines, STORY_TIMELINE};

use std::fmt::Write as _;

use rerun::RecordingStream;
use rerun::blueprint::components::PlayState;
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};

use crate::RecordError;
use crate::blueprint::is_cut_away;
use crate::sink::{self, Sink};
use geardyn_core::analysis::demo::Demo;
use geardyn_geometry::{Body, Machine};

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
        (
            "7 · stage-1 mesh stiffness over one period, computed and the law [N/m]".into(),
            vec!["+ /plots/ch7/**".into()],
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
        writeln!(
            md,
            "{mark} {} {} ({:.0}–{:.0} s)  ",
            c.number,
            c.title,
            c.start_s,
            c.end_s()
        )
        .ok();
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

/// Writes the demo recording of `demo`, drawn with `machines`, to `sink`; `only` restricts it to
/// one chapter (1..=7).
pub fn write_demo(
    sink: Sink<'_>,
    demo: &Demo,
    machines: &DemoMachines<'_>,
    only: Option<usize>,
) -> Result<(), RecordError> {
    let scenes = [
        ("/scene/ch1/ordinary", machines.ordinary),
        ("/scene/ch1/lightweight", machines.lightweight),
        ("/scene/ch3/ordinary", machines.ordinary),
        ("/scene/ch4/ordinary", machines.ordinary),
        ("/scene/ch5/ordinary", machines.ordinary),
        ("/scene/ch6/ordinary", machines.ordinary),
        ("/scene/ch6/lightweight", machines.lightweight),
    ];
    let rec = sink::open(sink, "geardyn demo", blueprint(&scenes))?;
    let story = story::Story {
        demo,
        machines: *machines,
    };
    rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    rec.log_static("/scene", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    for chapter in CHAPTERS
        .iter()
        .filter(|c| only.is_none_or(|n| n == c.number))
    {
        let markdown = match chapter.number {
            1 => machine::log(&rec, chapter, &story)?,
            2 => mesh_cycle::log(&rec, chapter, &story)?,
            3 => startup::log(&rec, chapter, &story)?,
            4 => box_base::log(&rec, chapter, &story)?,
            5 => resonance::log(&rec, chapter, &story)?,
            6 => comparison::log(&rec, chapter, &story)?,
            _ => real_stiffness::log(&rec, chapter, &story)?,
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
    sink::close(rec)
}
