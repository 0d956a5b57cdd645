//! The examples build (cargo builds them before the tests) and run, printing real numbers.
use std::path::PathBuf;
use std::process::Command;

/// `target/<profile>/examples/NAME`, next to this test's `deps` folder.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps");
    profile_dir.join("examples").join(name)
}

fn run(name: &str, args: &[&str]) -> String {
    let out = Command::new(example(name))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run example {name}: {e}"));
    assert!(
        out.status.success(),
        "{name} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The first number after `marker` on the line that contains it.
fn number_after(text: &str, marker: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.contains(marker))
        .unwrap_or_else(|| panic!("no `{marker}` in:\n{text}"));
    let rest = &line[line.find(marker).map_or(0, |i| i + marker.len())..];
    rest.split_whitespace()
        .find_map(|w| {
            w.trim_matches(|c: char| c == ',' || c == '[')
                .parse::<f64>()
                .ok()
        })
        .unwrap_or_else(|| panic!("no number after `{marker}` in `{line}`"))
}

/// Both integrators give the same box amplitude for the design built in code.
#[test]
fn custom_design_runs_and_its_integrators_agree() {
    let out = run("custom_design", &[]);
    let rk4 = number_after(&out, "Rk4: box x5 peak-to-peak");
    let dp = number_after(&out, "Dopri5: box x5 peak-to-peak");
    assert!(rk4 > 0.1 && rk4 < 100.0, "{out}");
    assert!((rk4 - dp).abs() < 1e-3 * rk4, "{rk4} vs {dp}");
}

/// The sweep prints one row per speed with a positive transmission error.
#[test]
fn speed_sweep_prints_a_row_per_speed() {
    let out = run("speed_sweep", &[]);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| {
            l.split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 8, "{out}");
    assert!(rows.iter().all(|r| r.len() == 4 && r[2] > 0.0), "{out}");
    // Ω_e1 grows in proportion to the speed.
    assert!((rows[7][1] / rows[0][1] - rows[7][0] / rows[0][0]).abs() < 1e-3);
}

/// The recording example writes a file and reports the lightweight box moving least.
#[test]
fn own_recording_writes_a_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("three.rrd");
    let out = run("own_recording", &[path.to_str().expect("utf-8")]);
    assert!(path.is_file(), "{out}");
    let ord = number_after(&out, "ordinary: box x5 peak-to-peak");
    let light = number_after(&out, "lightweight: box x5 peak-to-peak");
    assert!(light < ord, "{out}");
}

/// The recording library under Rerun's switch `RERUN=off` (in a program of its own, which
/// does not clear it as the command line does) refuses with an error that names the switch,
/// instead of the Rerun SDK's panic in its empty blueprint, and writes no file.
#[test]
fn own_recording_under_rerun_off_says_why_it_writes_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("three.rrd");
    let out = Command::new(example("own_recording"))
        .arg(path.to_str().expect("utf-8"))
        .env("RERUN", "off")
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("the example starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("RERUN=off is set") && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(!path.exists(), "no file");
}

/// The three built-in designs reproduce the paper's ordering (MODEL.md 10, in-line train):
/// composite-web gears cut shaft 2 to 0.40 and the box to about a quarter; the composite box
/// then moves about 2.5 times more than with the cast-iron one.
#[test]
fn compare_designs_reproduces_the_papers_ratios() {
    let out = run("compare_designs", &[]);
    let row = |dof: &str| -> Vec<f64> {
        let line = out
            .lines()
            .find(|l| l.starts_with(dof))
            .unwrap_or_else(|| panic!("no row {dof} in:\n{out}"));
        line.split(|c: char| c.is_whitespace() || c == '(' || c == ')')
            .filter_map(|w| w.parse::<f64>().ok())
            .collect()
    };
    // Each row: ordinary µm, ratio, composite µm, ratio, lightweight µm, ratio.
    let x2 = row("x2");
    assert_eq!(x2.len(), 6, "{out}");
    assert!(
        (x2[3] - 0.40).abs() < 0.03,
        "composite / ordinary x2: {}",
        x2[3]
    );
    let x5 = row("x5");
    let lightweight_over_composite = x5[4] / x5[2];
    assert!(
        (lightweight_over_composite - 2.53).abs() < 0.25,
        "lightweight / composite x5: {lightweight_over_composite}"
    );
}

/// The summaries-only example runs and prints the amplitudes of every degree of freedom.
#[test]
fn summary_only_prints_amplitudes() {
    let out = run("summary_only", &["ordinary", "0.01"]);
    assert!(number_after(&out, "steps in") > 0.0, "{out}");
    let x5 = number_after(&out, "x5: peak-to-peak");
    assert!(x5 > 0.0 && x5 < 1e-3, "{out}");
}
