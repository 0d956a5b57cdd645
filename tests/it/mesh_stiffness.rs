//! The computed mesh stiffness end to end: `geardyn mesh-stiffness` as a user runs it (table,
//! CSV, recording read back), its bad inputs, and what the composite web's real stiffness does
//! to the lightweight design's natural frequencies and run.

use geardyn::analysis::mesh_stiffness::MeshStiffnessReport;
use geardyn::design::{Design, Joint, StiffnessSource};
use geardyn::model::{Model, natural_frequencies_rad_s};

use crate::common::cli::{geardyn, geardyn_in, path_str};
use crate::common::rrd::RawFile;

fn params(name: &str) -> geardyn::design::DesignParams {
    Design::builtin(name).expect("built-in").into_params()
}

#[test]
fn the_command_writes_the_curve_as_csv_and_a_recording_that_reads_back() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("k.csv");
    let rrd = dir.path().join("k.rrd");
    let run = geardyn(&[
        "mesh-stiffness",
        "--design",
        "lightweight",
        "--points",
        "360",
        "--csv",
        path_str(&csv),
        "--save",
        path_str(&rrd),
    ]);
    assert!(run.success(), "{}", run.describe());
    assert!(run.stdout.contains("mean k N/m"), "{}", run.stdout);
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("stage,phase,pairs_in_contact,stiffness_n_per_m")
    );
    let rows: Vec<(usize, f64, usize, f64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().expect("stage"),
                f[1].parse().expect("phase"),
                f[2].parse().expect("pairs"),
                f[3].parse().expect("stiffness"),
            )
        })
        .collect();
    assert_eq!(rows.len(), 720, "360 phases per stage");
    let report = MeshStiffnessReport::of(&params("lightweight"), 360);
    for stage in [1, 2] {
        let of_stage: Vec<_> = rows.iter().filter(|r| r.0 == stage).collect();
        assert!(
            of_stage
                .iter()
                .all(|r| (0.0..std::f64::consts::TAU).contains(&r.1))
        );
        assert!(of_stage.iter().all(|r| r.2 == 1 || r.2 == 2));
        // The CSV's mean over evenly spaced phases is the computed mean (to the sampling of
        // two jumps per period).
        let mean = of_stage.iter().map(|r| r.3).sum::<f64>() / of_stage.len() as f64;
        let computed = report.stages[stage - 1].mean_n_per_m;
        assert!(
            (mean / computed - 1.0).abs() < 2e-3,
            "{mean} against {computed}"
        );
        // Two pairs are in contact for the fraction ε_α − 1 of the period.
        let double = of_stage.iter().filter(|r| r.2 == 2).count() as f64 / 360.0;
        let expected = report.stages[stage - 1].contact_ratio - 1.0;
        assert!(
            (double - expected).abs() < 1.5 / 360.0,
            "{double} against {expected}"
        );
    }
    let file = RawFile::read(&rrd);
    let store = file.recording();
    let rec = store.entities();
    for e in [
        "/stiffness/stage1/computed",
        "/stiffness/stage2/series",
        "/stiffness/stage1/law",
        "/stiffness/stage2/single_pair",
        "/pairs/stage1",
        "/transmission_error/stage2",
        "/notes",
    ] {
        assert!(rec.contains(e), "{e} missing from {rec:?}");
    }
    assert_eq!(store.temporal_rows("/stiffness/stage1/computed"), 360);
}

#[test]
fn bad_inputs_exit_2_and_say_what_to_change() {
    let dir = tempfile::tempdir().expect("temp dir");
    let same = dir.path().join("x.rrd");
    for (args, fragment) in [
        (
            vec!["mesh-stiffness", "--design", "ordinary", "--points", "3"],
            "`--points` 3 is out of range",
        ),
        (
            vec![
                "mesh-stiffness",
                "--design",
                "ordinary",
                "--csv",
                path_str(&same),
                "--save",
                path_str(&same),
            ],
            "give each output its own path",
        ),
    ] {
        let run = geardyn(&args);
        assert_eq!(run.code, Some(2), "{}", run.describe());
        assert!(run.stderr.contains(fragment), "{}", run.describe());
    }
    assert!(
        !same.exists(),
        "nothing is written when the input is refused"
    );

    // A composite design asking for the computed stiffness without the web's constants.
    let text = include_str!("../../assets/designs/lightweight.toml")
        .replace(
            "stiffness_source = \"law\"",
            "stiffness_source = \"geometry\"",
        )
        .lines()
        .filter(|l| !l.starts_with("composite_youngs_modulus_pa"))
        .collect::<Vec<_>>()
        .join("\n");
    let file = dir.path().join("no-modulus.toml");
    std::fs::write(&file, text).expect("write");
    let run = geardyn_in(dir.path(), &["mesh-stiffness", "--design", path_str(&file)]);
    assert_eq!(run.code, Some(2), "{}", run.describe());
    for fragment in [
        "no-modulus.toml",
        "`geometry.composite_youngs_modulus_pa` is missing",
        "add `composite_youngs_modulus_pa = 45.0e9`",
    ] {
        assert!(
            run.stderr.contains(fragment),
            "{fragment}: {}",
            run.describe()
        );
    }

    // The same file with the law loads (the law needs no moduli), but the stiffness it cannot
    // compute is refused by `mesh-stiffness`, and `designs show` says why it shows none.
    let law = std::fs::read_to_string(&file).expect("read").replace(
        "stiffness_source = \"geometry\"",
        "stiffness_source = \"law\"",
    );
    let law_file = dir.path().join("law-no-modulus.toml");
    std::fs::write(&law_file, law).expect("write");
    let run = geardyn_in(
        dir.path(),
        &["mesh-stiffness", "--design", path_str(&law_file)],
    );
    assert_eq!(run.code, Some(2), "{}", run.describe());
    assert!(
        run.stderr
            .contains("`geometry.composite_youngs_modulus_pa` is missing"),
        "{}",
        run.describe()
    );
    let show = geardyn(&["designs", "show", path_str(&law_file)]);
    assert!(show.success(), "{}", show.describe());
    assert!(
        show.stdout.contains("from the geometry     not computed") && !show.stdout.contains("NaN"),
        "{}",
        show.stdout
    );
}

#[test]
fn designs_show_prints_the_mean_and_eps_the_model_uses() {
    let run = geardyn(&["designs", "show", "lightweight-geometric"]);
    assert!(run.success(), "{}", run.describe());
    let computed = MeshStiffnessReport::of(&params("lightweight-geometric"), 64);
    let s = &computed.stages[0];
    let line = format!(
        "mean {:.4e} N/m, ε {:.4}",
        s.mean_n_per_m,
        s.series.first_harmonic_amplitude()
    );
    assert!(run.stdout.contains(&line), "{line} not in\n{}", run.stdout);
    assert!(
        run.stdout
            .contains("computed from the teeth and bodies, 32 harmonics")
    );
}

#[test]
fn the_composite_webs_lower_the_stiffness_and_the_mesh_modes_of_the_lightweight_design() {
    // The numbers the README gives, with their reasons: the ordinary design's solid steel
    // bodies add nothing, so its computed stiffness is the teeth's (1.04 of ISO 6336's value);
    // the lightweight design's composite webs (45 GPa, G = 17.3 GPa) add 7.8e-9 m/N to stage 1,
    // 90 % of it the wheel web's twist, and take its mean stiffness to 28 % of the ordinary's.
    let ord = params("ordinary-geometric");
    let light = params("lightweight-geometric");
    let k = |p: &geardyn::design::DesignParams| {
        Model::new(p, Joint::Flexible, None)
            .physical
            .mesh_stiffness_n_per_m
    };
    let (ko, kl) = (k(&ord), k(&light));
    let ratio = [kl[0] / ko[0], kl[1] / ko[1]];
    assert!((ratio[0] - 0.280).abs() < 0.005, "{ratio:?}");
    assert!((ratio[1] - 0.448).abs() < 0.005, "{ratio:?}");
    // With the file's law the lightweight design's lighter masses raise every mesh mode above
    // the ordinary's; with its real stiffness its two highest (the mesh modes) fall below them.
    let w = |name: &str| {
        let p = params(name);
        natural_frequencies_rad_s(&Model::new(&p, Joint::Flexible, None).physical)
    };
    let (wo, wl) = (w("ordinary"), w("lightweight"));
    let (wog, wlg) = (w("ordinary-geometric"), w("lightweight-geometric"));
    let top = |v: &[f64], k: usize| v[v.len() - 1 - k];
    for k in 0..2 {
        assert!(
            top(&wl, k) > 1.2 * top(&wo, k),
            "law: {wl:?} against {wo:?}"
        );
        assert!(
            top(&wlg, k) < 0.95 * top(&wog, k),
            "geometry: {wlg:?} against {wog:?}"
        );
        // The lightweight mesh modes fall by about a quarter with the real stiffness: less than
        // √(k ratio) = 0.55, because the bearings (5e8 N/m) share those modes.
        let fall = top(&wlg, k) / top(&wl, k);
        assert!((0.70..0.80).contains(&fall), "mode {k}: {fall}");
    }
    // The box and base modes do not depend on the meshes: the lowest flexible one is the same.
    assert!((wlg[1] / wl[1] - 1.0).abs() < 1e-6);
    assert_eq!(light.mesh.stiffness_source, StiffnessSource::Geometry);
}

#[test]
fn the_dynamic_factor_converges_with_the_harmonics_and_32_is_within_2_percent_of_64() {
    // The stiffness jumps twice a period; the peak mesh force follows the jump ever more
    // closely as harmonics are added, so K_v rises towards its limit as about 1/H, while the
    // amplitudes converge much sooner. The default (32) is chosen from this, not from the
    // curve's RMS error.
    use geardyn::engine::{Horizon, SimOptions, Simulation, collect};
    let run = |name: &str, harmonics: u32| {
        let mut p = params(name);
        p.mesh.stiffness_harmonics = harmonics;
        let sim = Simulation::new(
            Model::new(&p, Joint::Flexible, None),
            SimOptions {
                horizon: Horizon::Seconds(0.02),
                ..SimOptions::default()
            },
        )
        .expect("valid");
        collect(&sim, None, None, &std::sync::atomic::AtomicBool::new(false))
            .expect("runs")
            .summary
    };
    for name in ["ordinary-geometric", "lightweight-geometric"] {
        let s: Vec<_> = [8, 16, 32, 64].iter().map(|h| run(name, *h)).collect();
        let kv: Vec<f64> = s.iter().map(|s| s.dynamic_factor()[0]).collect();
        assert!(kv.windows(2).all(|w| w[1] > w[0]), "{name}: {kv:?}");
        // The steps shrink: the gap 32 → 64 is less than half the gap 8 → 16 ... roughly as 1/H.
        assert!(kv[3] - kv[2] < 0.5 * (kv[1] - kv[0]), "{name}: {kv:?}");
        assert!((kv[2] / kv[3] - 1.0).abs() < 0.02, "{name}: {kv:?}");
        // The amplitudes at 32 and 64 agree to 0.1 %.
        for k in 0..7 {
            let (a, b) = (s[2].dof[k].peak_to_peak, s[3].dof[k].peak_to_peak);
            assert!(
                (a / b - 1.0).abs() < 1e-3,
                "{name} dof {k}: {a} against {b}"
            );
        }
    }
}
