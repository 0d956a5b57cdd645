//! MODEL.md section 10: the paper's claims, against the figures of the independent prototype.
mod common;
use common::params;
use geardyn::analysis::Summary;
use geardyn::design::{Design, DesignParams};
use geardyn::dynamics::SimOptions;
use geardyn::model::InitialCondition;
use geardyn::study::{self, Prepared};
use std::sync::atomic::AtomicBool;

fn summary(p: DesignParams, init: InitialCondition, duration_s: f64) -> Summary {
    let d = Design::from_params(p, "test").unwrap();
    let prepared = Prepared::new(
        &d,
        SimOptions {
            init,
            duration_s,
            ..SimOptions::default()
        },
    )
    .unwrap();
    study::run(&prepared, 1000, None, &AtomicBool::new(false))
        .unwrap()
        .summary
}

/// Peak-to-peak ratios of x1, x2, x4, x5, x6 between two designs (second half of the run).
fn ratios(a: &Summary, b: &Summary) -> Vec<f64> {
    (2..7)
        .map(|k| a.dof[k].peak_to_peak / b.dof[k].peak_to_peak)
        .collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol,
            "{what}[{i}]: {g:.3} vs {w} (all {got:.3?})"
        );
    }
}

/// Fig. 6, flexible joint, Ω_e1 = 0.30, `static` start: the composite gears lower every
/// amplitude (prototype: 0.58, 0.33, 0.53, 0.33, 0.30 for x1, x2, x4, x5, x6).
#[test]
fn composite_gears_lower_shaft_box_and_base_amplitudes() {
    let ord = summary(params("ordinary"), InitialCondition::Static, 0.05);
    let cg = summary(params("composite-gears"), InitialCondition::Static, 0.05);
    assert_close(
        &ratios(&cg, &ord),
        &[0.58, 0.33, 0.53, 0.33, 0.30],
        0.015,
        "composite/ordinary",
    );
}

/// From `rest` the start-up transient dominates the box in that window (x5 ratio about 0.93;
/// shafts 2 and 4 about 0.55-0.7).
#[test]
fn from_rest_the_startup_transient_dominates_the_box() {
    let ord = summary(params("ordinary"), InitialCondition::Rest, 0.05);
    let cg = summary(params("composite-gears"), InitialCondition::Rest, 0.05);
    let r = ratios(&cg, &ord);
    assert!((r[3] - 0.93).abs() < 0.03, "x5 {r:?}");
    assert!(
        (0.5..0.75).contains(&r[1]) && (0.5..0.75).contains(&r[2]),
        "{r:?}"
    );
}

/// Conclusion (1): a lighter box raises box and base vibration (lightweight / composite-gears
/// at Ω_e1 0.3: x5 3.0, x6 11.2) and lowers shaft 4 (0.95).
#[test]
fn a_lighter_box_raises_box_and_base_vibration() {
    let cg = summary(params("composite-gears"), InitialCondition::Static, 0.05);
    let lw = summary(params("lightweight"), InitialCondition::Static, 0.05);
    let r = ratios(&lw, &cg);
    assert!((r[3] - 3.0).abs() < 0.1, "x5 {r:?}");
    assert!((r[4] - 11.2).abs() < 0.3, "x6 {r:?}");
    assert!((r[2] - 0.95).abs() < 0.02, "x4 {r:?}");
}

/// Regimes: at the default speed every contact stays closed in steady state (DTE1 peak-to-peak
/// 0.42 µm ordinary, 0.74 µm lightweight); at 1.5 x speed the ordinary stage-1 mesh separates
/// 16 % of the time and shaft 1 sits inside its clearance 59 % (DTE1 12.9 µm), while the
/// lightweight design stays in contact. Second half of 0.02 s from rest.
#[test]
fn contact_regimes_at_default_and_high_speed() {
    for (name, dte) in [("ordinary", 0.42e-6), ("lightweight", 0.74e-6)] {
        let s = summary(params(name), InitialCondition::Rest, 0.02);
        assert!(
            s.separated_fraction.iter().all(|f| *f == 0.0),
            "{name}: {:?}",
            s.separated_fraction
        );
        assert!(
            (s.dof[0].peak_to_peak - dte).abs() < 0.02e-6,
            "{name}: {}",
            s.dof[0].peak_to_peak
        );
    }
    let fast = |name: &str| {
        let mut p = params(name);
        p.load.input_speed_rpm *= 1.5;
        summary(p, InitialCondition::Rest, 0.02)
    };
    let ord = fast("ordinary");
    assert!(
        (ord.separated_fraction[0] - 0.16).abs() < 0.02,
        "mesh1 {:?}",
        ord.separated_fraction
    );
    assert!(
        (ord.separated_fraction[2] - 0.59).abs() < 0.03,
        "bearing1 {:?}",
        ord.separated_fraction
    );
    assert!(
        (ord.dof[0].peak_to_peak - 12.9e-6).abs() < 0.3e-6,
        "DTE1 {}",
        ord.dof[0].peak_to_peak
    );
    let lw = fast("lightweight");
    assert_eq!(lw.separated_fraction[0], 0.0);
    assert_eq!(lw.separated_fraction[1], 0.0);
}
