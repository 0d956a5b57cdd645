//! Criterion benchmark of one vibrational-resonance (Q map) cell at the default `vr-map`
//! settings (rigid joint, F_L = 100 N, F_H = 1000 N, m = 8, K = 2 and at least 0.05 s discarded,
//! static start, the largest admissible step): at the cheapest, middle and dearest ω_L of the
//! default range (0.02, 0.011, 0.002 of the ordinary ω_n); and an ensemble of four runs of
//! one cell, scalar (one run after the other) and batched (four lanes of one step).
#![allow(missing_docs)] // criterion's macros define undocumented functions

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::analysis::vr::{Ensemble, QCurve, QOptions, VrSetup};
use geardyn::design::Design;
use geardyn::model::FileMasses;

/// ω_n of the ordinary design (rad/s).
const WN: f64 = 132_621.07;

fn q_cell(c: &mut Criterion) {
    let mut g = c.benchmark_group("vr");
    g.sample_size(20);
    for name in ["ordinary", "composite-gears"] {
        let d = Design::builtin(name).expect("built-in design");
        let r = VrSetup::new(&d, &FileMasses, QOptions::default()).expect("valid options");
        for wl in [0.02, 0.011, 0.002] {
            g.bench_function(format!("q_cell_{name}_omega_l_{wl}"), |b| {
                b.iter(|| black_box(r.q(0.11 * WN, wl * WN, 1000.0).expect("runs")))
            });
        }
    }
    g.finish();
}

/// Four runs of one cell, an ensemble from four starts: one after the other in the scalar loop
/// (`q_run`), and together in the lanes of the batched step (what `vr-map --ensemble` runs).
fn ensemble_of_four(c: &mut Criterion) {
    let mut g = c.benchmark_group("vr");
    g.sample_size(20);
    let d = Design::builtin("ordinary").expect("built-in design");
    let options = QOptions {
        ensemble: Ensemble {
            runs: 4,
            spread: 5e-7,
        },
        ..QOptions::default()
    };
    let r = VrSetup::new(&d, &FileMasses, options).expect("valid options");
    let (wh, wl) = (0.11 * WN, 0.011 * WN);
    let offsets = options.ensemble.offsets();
    g.bench_function("ensemble_4_scalar", |b| {
        b.iter(|| {
            for &o in &offsets {
                black_box(r.q_run(wh, wl, 1000.0, o).expect("runs"));
            }
        })
    });
    g.bench_function("ensemble_4_batched", |b| {
        b.iter(|| black_box(QCurve::compute(&r, wh, wl, &[1000.0], None).expect("runs")))
    });
    g.finish();
}

criterion_group!(benches, q_cell, ensemble_of_four);
criterion_main!(benches);
