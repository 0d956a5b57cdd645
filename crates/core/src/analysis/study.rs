//! Parameter studies (the paper's Figs. 6-7): one design key set to a list of values, each
//! variant re-validated as a design and simulated under the same load, and their amplitudes
//! tabulated.
//!
//! A key is edited in the design's TOML value, not in the Rust struct, so that every key of a
//! design file works (`ground.damping_n_s_per_m`, `mesh.half_backlash_m[1]`, `load.gravity`...)
//! and the design's own validation names the key when a value is out of range.

// The errors carry a `DesignError` by value, not boxed: the CLI finds it in the error chain by
// type to exit with 2, and a `Box<DesignError>` source would hide it. Errors are the cold path.
#![allow(clippy::result_large_err)]

use rayon::prelude::*;

use std::ops::ControlFlow;

use crate::design::{Design, DesignError, Joint};
use crate::engine::{
    Envelope, Observer, Output, RunError, RunningSummary, SignalPoints, SimOptions, Simulation,
    Start, StopFlag, Summary, batch_groups, run_batch,
};
use crate::error::{ErrorKind, Kinded, OptionField};
use crate::model::{Dof, MassError, MassResolver, Model};

/// Why a variation (`KEY=v1,v2,...`) or a varied design is not usable (bad input).
#[derive(Debug, thiserror::Error)]
pub enum VaryError {
    /// No such key in a design file.
    #[error("{}: no design key `{key}`; {hint}", OptionField::Vary)]
    UnknownKey {
        /// The key given.
        key: String,
        /// The keys that exist at that level.
        hint: String,
    },
    /// The key names a table or a text, not a number, a flag or a list of numbers.
    #[error("{}: design key `{key}` is {kind}, not a number", OptionField::Vary)]
    NotANumber {
        /// The key.
        key: String,
        /// What it is.
        kind: String,
    },
    /// The varied design does not validate (the message names the key and its range).
    #[error("{} {key}={value}", OptionField::Vary)]
    Design {
        /// The key.
        key: String,
        /// The value tried.
        value: f64,
        /// The design's own error.
        #[source]
        source: DesignError,
    },
}

impl Kinded for VaryError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::BadInput
    }
}

/// One key and its values (the command line writes them `--vary KEY=v1,v2,...`).
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// The dotted key as given (e.g. `ground.damping_n_s_per_m`, or `mesh.half_backlash_m[0]`).
    pub key: String,
    /// The values, in the order given.
    pub values: Vec<f64>,
}

/// One step of a key path: a table key, optionally indexed (`mass_kg[2]`).
fn split_index(part: &str) -> Result<(&str, Option<usize>), String> {
    match part.split_once('[') {
        None => Ok((part, None)),
        Some((name, rest)) => {
            let idx = rest
                .strip_suffix(']')
                .and_then(|i| i.parse::<usize>().ok())
                .ok_or_else(|| format!("`{part}`: an index is written `name[0]`"))?;
            Ok((name, Some(idx)))
        }
    }
}

fn table_keys(t: &toml::Table) -> String {
    t.keys().cloned().collect::<Vec<_>>().join(", ")
}

/// Resolves `ground_damping_n_s_per_m` (no dots) to `ground.damping_n_s_per_m` when exactly one
/// table and key spell it; a dotted key is returned as it is.
fn canonical_key(root: &toml::Table, key: &str) -> String {
    if key.contains('.') || root.contains_key(key) {
        return key.to_string();
    }
    let mut matches = Vec::new();
    for (table, v) in root {
        if let toml::Value::Table(t) = v
            && let Some(rest) = key
                .strip_prefix(table.as_str())
                .and_then(|r| r.strip_prefix('_'))
        {
            let (name, _) = split_index(rest).unwrap_or((rest, None));
            if t.contains_key(name) {
                matches.push(format!("{table}.{rest}"));
            }
        }
    }
    if matches.len() == 1 {
        matches.remove(0)
    } else {
        key.to_string()
    }
}

/// Writes `value` into `slot`, keeping the slot's kind (integer, float, flag; every element of
/// an unindexed array).
fn assign(slot: &mut toml::Value, value: f64, key: &str) -> Result<(), VaryError> {
    match slot {
        toml::Value::Float(f) => *f = value,
        toml::Value::Integer(i) => {
            if value.fract() != 0.0 || value.abs() > 9.0e15 {
                return Err(VaryError::NotANumber {
                    key: key.to_string(),
                    kind: format!("a whole number (got {value})"),
                });
            }
            *i = value as i64;
        }
        toml::Value::Boolean(b) => *b = value != 0.0,
        toml::Value::Array(items) => {
            for item in items.iter_mut() {
                assign(item, value, key)?;
            }
        }
        toml::Value::Table(_) => {
            return Err(VaryError::NotANumber {
                key: key.to_string(),
                kind: "a table".to_string(),
            });
        }
        other => {
            return Err(VaryError::NotANumber {
                key: key.to_string(),
                kind: format!("a {}", other.type_str()),
            });
        }
    }
    Ok(())
}

/// The design with `key` set to `value`, validated again. Its name gets a suffix so that the
/// variants of one study have distinct names, and its origin says what was changed.
pub fn vary_design(design: &Design, key: &str, value: f64) -> Result<Design, VaryError> {
    let unknown = |hint: String| VaryError::UnknownKey {
        key: key.to_string(),
        hint,
    };
    let mut root = match toml::Value::try_from(design.params()) {
        Ok(toml::Value::Table(t)) => t,
        // A design always serialises to a table; anything else is reported, not unwrapped.
        _ => return Err(unknown("the design cannot be edited as TOML".to_string())),
    };
    let canonical = canonical_key(&root, key);
    let parts: Vec<&str> = canonical.split('.').collect();
    let mut table = &mut root;
    for (depth, part) in parts.iter().enumerate() {
        let (name, index) =
            split_index(part).map_err(|e| unknown(format!("{e}; e.g. gears.mass_kg[1]")))?;
        let available = table_keys(table);
        let Some(slot) = table.get_mut(name) else {
            let at = if depth == 0 {
                "top-level keys and tables".to_string()
            } else {
                format!("keys of [{}]", parts[..depth].join("."))
            };
            return Err(unknown(format!("{at}: {available}")));
        };
        let last = depth + 1 == parts.len();
        if last {
            let slot = match index {
                None => slot,
                Some(i) => match slot {
                    toml::Value::Array(items) => {
                        let n = items.len();
                        items
                            .get_mut(i)
                            .ok_or_else(|| unknown(format!("`{name}` has {n} elements (0..{n})")))?
                    }
                    _ => return Err(unknown(format!("`{name}` is not a list"))),
                },
            };
            assign(slot, value, &canonical)?;
            break;
        }
        match slot {
            toml::Value::Table(t) => table = t,
            _ => {
                return Err(unknown(format!(
                    "`{}` is a value, not a table",
                    parts[..=depth].join(".")
                )));
            }
        }
    }
    // Design names allow letters, digits, `-` and `_` only, up to 64 characters.
    let mut varied_name = format!(
        "{}-{}-{}",
        design.name(),
        short_key(&canonical).replace('.', "_"),
        value_tag(value).replace('.', "p")
    );
    varied_name.retain(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    varied_name.truncate(64);
    root.insert("name".to_string(), toml::Value::String(varied_name));
    let text = toml::to_string(&toml::Value::Table(root))
        .map_err(|e| unknown(format!("the edited design does not serialise: {e}")))?;
    let origin = format!("{} with {canonical} = {value}", design.origin);
    Design::from_toml_str(&text, &origin).map_err(|source| VaryError::Design {
        key: canonical.clone(),
        value,
        source,
    })
}

/// The canonical (dotted) form of a key as [`vary_design`] resolves it for `design`.
pub fn canonical_design_key(design: &Design, key: &str) -> String {
    match toml::Value::try_from(design.params()) {
        Ok(toml::Value::Table(t)) => canonical_key(&t, key),
        _ => key.to_string(),
    }
}

/// A key shortened for names: `ground.damping_n_s_per_m` → `ground.damping`.
fn short_key(key: &str) -> String {
    key.split('.')
        .map(|p| {
            p.split('_')
                .next()
                .unwrap_or(p)
                .replace(['[', ']'], "")
                .to_string()
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// A value as a name part: letters, digits, `.` and `-` only (entity paths allow them unescaped).
pub fn value_tag(value: f64) -> String {
    format!("{value}").replace('+', "")
}

/// One simulated case of a study: a design (possibly varied), a joint and a value.
#[derive(Debug, Clone)]
pub struct StudyCase {
    /// The design as simulated (with its varied name).
    pub design: Design,
    /// The base design's name.
    pub base_name: String,
    /// The joint simulated.
    pub joint: Joint,
    /// The varied key and value, if any.
    pub varied: Option<(String, f64)>,
}

impl StudyCase {
    /// A short label: `ordinary rigid ground.damping_n_s_per_m=884`.
    pub fn label(&self) -> String {
        match &self.varied {
            Some((k, v)) => format!("{} {} {k}={v}", self.base_name, self.joint),
            None => format!("{} {}", self.base_name, self.joint),
        }
    }

    /// Each case's words of [`StudyCase::label`] that tell it from the others of `cases`
    /// (design, joint, the key's last part `=` the value; the whole label when nothing
    /// differs): a legend of eight cases then reads `damping_n_s_per_m=1000` rather than the
    /// design, joint and key eight times. Which words differ is found once for all cases.
    pub fn short_labels<'c>(cases: impl IntoIterator<Item = &'c StudyCase>) -> Vec<String> {
        let words = |c: &StudyCase| -> [String; 3] {
            [
                c.base_name.clone(),
                c.joint.as_str().to_string(),
                // The key's last part: the notes' tables name it whole.
                c.varied.as_ref().map_or(String::new(), |(k, v)| {
                    format!("{}={v}", k.rsplit('.').next().unwrap_or(k))
                }),
            ]
        };
        let cases: Vec<&StudyCase> = cases.into_iter().collect();
        let all: Vec<[String; 3]> = cases.iter().map(|c| words(c)).collect();
        let differs: Vec<usize> = (0..3)
            .filter(|&i| all.iter().any(|w| w[i] != all[0][i]))
            .collect();
        cases
            .iter()
            .zip(&all)
            .map(|(c, w)| {
                if differs.is_empty() {
                    c.label()
                } else {
                    differs
                        .iter()
                        .map(|&i| w[i].as_str())
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            })
            .collect()
    }

    /// Entity path parts: design, joint, then the key and the value's tag.
    pub fn path_parts(&self) -> Vec<String> {
        let mut parts = vec![self.base_name.clone(), self.joint.as_str().to_string()];
        if let Some((k, v)) = &self.varied {
            parts.push(k.clone());
            parts.push(value_tag(*v));
        }
        parts
    }
}

/// Every case of a study: each design × each joint × each value (or the design alone).
pub fn study_cases(
    designs: &[Design],
    joints: &[Joint],
    variation: Option<&Variation>,
) -> Result<Vec<StudyCase>, VaryError> {
    let mut cases = Vec::new();
    for d in designs {
        for &joint in joints {
            match variation {
                None => cases.push(StudyCase {
                    design: d.clone(),
                    base_name: d.name().to_string(),
                    joint,
                    varied: None,
                }),
                Some(v) => {
                    let key = canonical_design_key(d, &v.key);
                    for &value in &v.values {
                        cases.push(StudyCase {
                            design: vary_design(d, &v.key, value)?,
                            base_name: d.name().to_string(),
                            joint,
                            varied: Some((key.clone(), value)),
                        });
                    }
                }
            }
        }
    }
    Ok(cases)
}

/// Why a parameter study could not run.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A variant's masses could not be resolved.
    #[error(transparent)]
    Masses(#[from] MassError),
    /// A variant's simulation could not be set up or stopped early.
    #[error(transparent)]
    Simulation(#[from] RunError),
}

impl Kinded for StudyError {
    fn kind(&self) -> ErrorKind {
        match self {
            StudyError::Masses(e) => e.kind(),
            StudyError::Simulation(e) => e.kind(),
        }
    }
}

/// The buckets of a case's plotted envelope: at most this many, so that a study's recording
/// and memory stay the same size whatever its duration (8 192 points per coordinate and case
/// at most; an 8-case study of any length records about 10 MB).
pub const MAX_PLOT_BUCKETS: usize = 4096;

/// What a case's run computes: its amplitudes and the envelope of its displacements. The rest
/// of a [`StudyResult`] (the simulation) follows from the case again ([`StudyResult::new`]),
/// so a shard of a study keeps only this.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRun {
    /// Amplitudes over the second half, and the start-up peak |x| over the whole run.
    pub summary: Summary,
    /// Peak-to-peak of δ1, δ2, x1, x2, x4, x5, x6 over the first half (m).
    pub startup_peak_to_peak_m: [f64; 7],
    /// The min/max envelope of δ1, δ2, x1, x2, x4, x5, x6 (m), in [`Dof::ALL`] order
    /// ([`Envelope::of_displacements`]): every extremum of every output, at most
    /// [`MAX_PLOT_BUCKETS`] buckets.
    pub series: Vec<SignalPoints>,
}

/// A finished case: its amplitudes and the envelope to plot.
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// The case.
    pub case: StudyCase,
    /// The simulation run (it owns the model).
    pub simulation: Simulation,
    /// Amplitudes over the second half, and the start-up peak |x| over the whole run.
    pub summary: Summary,
    /// Peak-to-peak of δ1, δ2, x1, x2, x4, x5, x6 over the first half (m): the start-up
    /// transient's swing, which the static offsets do not enter (unlike the peak |x|).
    pub startup_peak_to_peak_m: [f64; 7],
    /// The min/max envelope of each displacement (m), in [`Dof::ALL`] order.
    pub series: Vec<SignalPoints>,
}

impl StudyResult {
    /// What the case's run computed (what a shard keeps).
    pub fn run(&self) -> CaseRun {
        CaseRun {
            summary: self.summary.clone(),
            startup_peak_to_peak_m: self.startup_peak_to_peak_m,
            series: self.series.clone(),
        }
    }

    /// The result of `case`, simulated as `simulation` ([`case_simulation`]), from what its run
    /// computed.
    pub fn new(case: StudyCase, simulation: Simulation, run: CaseRun) -> Self {
        Self {
            case,
            summary: run.summary,
            startup_peak_to_peak_m: run.startup_peak_to_peak_m,
            series: run.series,
            simulation,
        }
    }

    /// The plotted envelope of one coordinate.
    pub fn series_of(&self, dof: Dof) -> &SignalPoints {
        &self.series[dof.index()]
    }
}
/// The swing (max − min) of every coordinate before a time.
#[derive(Debug, Clone, Copy)]
struct SwingUntil {
    until_s: f64,
    lo: [f64; 7],
    hi: [f64; 7],
    /// Whether an output has reached `until_s`.
    done: bool,
}

impl Observer for SwingUntil {
    #[inline]
    fn observe(&mut self, o: &Output<'_>) -> ControlFlow<()> {
        // Times only grow in a run: past `until_s` nothing more counts (and no more divisions).
        if self.done {
            return ControlFlow::Continue(());
        }
        if o.t_s() < self.until_s {
            // Compare-selects: for numbers the values of `f64::min`/`max` (which zero of ±0 is
            // kept may differ; this keeps the first), and like them they keep the extreme when
            // a value is NaN.
            for (i, v) in o.displacements_m().into_iter().enumerate() {
                self.lo[i] = if v < self.lo[i] { v } else { self.lo[i] };
                self.hi[i] = if v > self.hi[i] { v } else { self.hi[i] };
            }
        } else {
            self.done = true;
        }
        ControlFlow::Continue(())
    }
}

/// The simulation of `case` under `options` (the joint is the case's), its masses from
/// `masses`.
pub fn case_simulation(
    case: &StudyCase,
    options: SimOptions,
    masses: &dyn MassResolver,
) -> Result<Simulation, StudyError> {
    let model = Model::new(
        case.design.params(),
        case.joint,
        Some(masses.resolve(&case.design)?),
    );
    Simulation::new(
        model,
        SimOptions {
            joint: Some(case.joint),
            ..options
        },
    )
    .map_err(|e| RunError::of(&case.design.origin)(e).into())
}

/// What watches a case's run: the summary, the start-up swing, the plotted envelope and the
/// stop flag.
type CaseObservers<'s> = (RunningSummary, SwingUntil, Envelope, StopFlag<'s>);

fn observers_of<'s>(
    sim: &Simulation,
    stop: &'s std::sync::atomic::AtomicBool,
) -> CaseObservers<'s> {
    (
        RunningSummary::of(sim),
        SwingUntil {
            until_s: 0.5 * sim.duration_s(),
            lo: [f64::INFINITY; 7],
            hi: [f64::NEG_INFINITY; 7],
            done: false,
        },
        Envelope::of_displacements(sim, MAX_PLOT_BUCKETS),
        StopFlag(stop),
    )
}

fn case_run(observers: CaseObservers<'_>) -> CaseRun {
    let (summary, swing, envelope, _) = observers;
    CaseRun {
        summary: summary.finish(),
        startup_peak_to_peak_m: std::array::from_fn(|i| (swing.hi[i] - swing.lo[i]).max(0.0)),
        series: envelope.finish(),
    }
}

/// Runs one case's simulation: its amplitudes, start-up swing and plotted envelope.
pub fn run_case(
    case: &StudyCase,
    sim: &Simulation,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<CaseRun, StudyError> {
    let mut observers = observers_of(sim, stop);
    sim.run(&mut observers)
        .map_err(RunError::of(&case.design.origin))?;
    Ok(case_run(observers))
}

/// Simulates every case with `options` (the joint is the case's), the masses of each variant
/// from `masses`, in parallel, cases of equal step count four at a time in the lanes of the
/// batched step ([`run_batch`]). Each case is an independent deterministic run whose numbers
/// are those it gives alone, so the results depend neither on the number of threads nor on
/// which cases share a batch.
pub fn run_study(
    cases: &[StudyCase],
    options: SimOptions,
    masses: &dyn MassResolver,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Vec<StudyResult>, StudyError> {
    let sims = cases
        .par_iter()
        .map(|case| case_simulation(case, options, masses))
        .collect::<Result<Vec<_>, _>>()?;
    let refs: Vec<&Simulation> = sims.iter().collect();
    let groups = batch_groups(&refs, rayon::current_num_threads());
    let mut runs: Vec<(usize, Result<CaseRun, StudyError>)> = groups
        .par_iter()
        .flat_map_iter(|group| {
            let mut batch: Vec<(&Simulation, Start, CaseObservers<'_>)> = group
                .iter()
                .map(|&i| (&sims[i], sims[i].initial(), observers_of(&sims[i], stop)))
                .collect();
            let reports = run_batch(&mut batch);
            let out: Vec<(usize, Result<CaseRun, StudyError>)> = group
                .iter()
                .zip(batch.into_iter().zip(reports))
                .map(|(&i, ((_, _, observers), report))| {
                    let run = report
                        .map_err(|e| RunError::of(&cases[i].design.origin)(e).into())
                        .map(|_| case_run(observers));
                    (i, run)
                })
                .collect();
            out
        })
        .collect();
    runs.sort_by_key(|(i, _)| *i);
    cases
        .iter()
        .zip(sims)
        .zip(runs)
        .map(|((case, sim), (_, run))| Ok(StudyResult::new(case.clone(), sim, run?)))
        .collect()
}
