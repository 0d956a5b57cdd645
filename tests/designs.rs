//! Design files at the library level: the built-in designs, the TOML round trip, parse errors,
//! the physical range rules, geometry errors at machine build time, and property tests of the
//! simulation under valid perturbations and of the dead zone.

use std::process::Command;

use geardyn::design::{Design, DesignError, DesignParams, builtin_names};
use geardyn::dynamics::{IntegratorKind, SimOptions};
use geardyn::geometry::GeometryError;
use geardyn::model::dead_zone;
use geardyn::study::{Prepared, StudyError};
use proptest::prelude::*;

const ORDINARY_TOML: &str = include_str!("../assets/designs/ordinary.toml");

/// The ordinary design's parameters.
fn ordinary() -> DesignParams {
    Design::builtin("ordinary").expect("ordinary loads").params
}

/// `text` with the one occurrence of `from` replaced by `to` (panics if `from` is not unique,
/// so that an edit of the design file can never silently do nothing).
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur exactly once in the design text"
    );
    text.replacen(from, to, 1)
}

/// The 1-based line of the one line of `text` that starts with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with(prefix))
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(lines.len(), 1, "`{prefix}` must start exactly one line");
    lines[0]
}

/// Parses `text`, expects a `Parse` error and returns its message (checking the origin).
fn parse_error(text: &str) -> String {
    match Design::from_toml_str(text, "my-design.toml") {
        Err(DesignError::Parse { origin, message }) => {
            assert_eq!(origin, "my-design.toml");
            message
        }
        other => panic!("expected DesignError::Parse, got {other:?}"),
    }
}

/// Expects an `OutOfRange` error naming exactly `key`, with a rule containing `rule`.
fn assert_out_of_range(result: Result<Design, DesignError>, key: &str, rule: &str) {
    match result {
        Err(DesignError::OutOfRange {
            origin,
            key: got_key,
            value: _,
            rule: got_rule,
        }) => {
            assert_eq!(origin, "my-design.toml", "origin for {key}");
            assert_eq!(got_key, key, "the error must name the exact dotted key");
            assert!(
                got_rule.contains(rule),
                "{key}: rule `{got_rule}` should contain `{rule}`"
            );
        }
        other => panic!("{key}: expected DesignError::OutOfRange, got {other:?}"),
    }
}

/// Short options: 1 ms with RK4 at dτ = 0.01.
fn short_options() -> SimOptions {
    SimOptions {
        duration_s: 0.001,
        dt_tau: 0.01,
        integrator: IntegratorKind::Rk4,
        ..SimOptions::default()
    }
}

/// The three built-in designs are listed in order, load, validate, build their machines and pass
/// the simulation's option checks; the embedded text equals the file in `assets/designs`.
#[test]
fn every_builtin_design_loads_and_validates() {
    assert_eq!(
        builtin_names(),
        ["ordinary", "composite-gears", "lightweight"]
    );
    for name in builtin_names() {
        let d = Design::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(d.name(), name, "the name key matches the built-in name");
        assert!(d.origin.contains(name), "origin `{}` names it", d.origin);
        let path = format!("{}/assets/designs/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let from_file = Design::from_file(std::path::Path::new(&path)).expect("file loads");
        assert_eq!(
            from_file.params, d.params,
            "{name}: file and built-in agree"
        );
        assert_eq!(Design::resolve(name).expect("resolves").params, d.params);
        Design::from_params(d.params.clone(), "again").expect("validated params revalidate");
        Prepared::new(&d, short_options()).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// `Design::to_toml` and the binary's `designs show NAME --toml` both give text that parses
/// back into exactly the same `DesignParams` (every float, every optional field).
#[test]
fn toml_output_round_trips_to_identical_params() {
    for name in builtin_names() {
        let d = Design::builtin(name).expect("loads");
        let back = Design::from_toml_str(&d.to_toml(), "round trip").expect("to_toml parses");
        assert_eq!(back.params, d.params, "{name}: Design::to_toml round trip");

        let out = Command::new(env!("CARGO_BIN_EXE_geardyn"))
            .args(["designs", "show", name, "--toml"])
            .output()
            .expect("runs geardyn");
        assert!(out.status.success(), "{name}: designs show --toml failed");
        let text = String::from_utf8(out.stdout).expect("utf-8");
        let back = Design::from_toml_str(&text, "cli round trip").expect("--toml output parses");
        assert_eq!(
            back.params, d.params,
            "{name}: `designs show --toml` round trip"
        );
    }
    // An explicit optional field survives the round trip too.
    let mut p = ordinary();
    p.gears.polar_inertia_kg_m2 = Some([1e-5, 1e-2, 6e-5, 6e-3]);
    let d = Design::from_params(p, "with inertia").expect("valid");
    let back = Design::from_toml_str(&d.to_toml(), "round trip").expect("parses");
    assert_eq!(back.params, d.params);
}

/// An unknown key gives a `Parse` error with the key's line and column, naming the key and the
/// keys allowed in its table.
#[test]
fn unknown_key_is_a_parse_error_with_line_and_key() {
    let text = edit(
        ORDINARY_TOML,
        "face_width_m = 0.015\n",
        "face_width_m = 0.015\ngear_count = 4\n",
    );
    let line = line_of(&text, "gear_count");
    let msg = parse_error(&text);
    assert!(msg.contains(&format!("line {line}, column 1")), "{msg}");
    assert!(msg.contains("unknown field `gear_count`"), "{msg}");
    assert!(
        msg.contains("`face_width_m`"),
        "lists the allowed keys: {msg}"
    );
}

/// A missing key gives a `Parse` error naming the key and pointing at its table's header line.
#[test]
fn missing_key_is_a_parse_error_with_line_and_key() {
    let text = edit(ORDINARY_TOML, "pressure_angle_deg = 20.0\n", "");
    let line = line_of(&text, "[gears]");
    let msg = parse_error(&text);
    assert!(msg.contains(&format!("line {line}, column 1")), "{msg}");
    assert!(msg.contains("missing field `pressure_angle_deg`"), "{msg}");
}

/// A value of the wrong type gives a `Parse` error at the value's line and column, saying what
/// was expected and echoing the line (so the key is named).
#[test]
fn wrong_type_is_a_parse_error_with_line_and_key() {
    let text = edit(ORDINARY_TOML, "module_m = 0.0025", "module_m = \"2.5 mm\"");
    let line = line_of(&text, "module_m");
    let msg = parse_error(&text);
    assert!(msg.contains(&format!("line {line}, column 12")), "{msg}");
    assert!(
        msg.contains("invalid type: string \"2.5 mm\", expected f64"),
        "{msg}"
    );
    assert!(msg.contains("module_m"), "names the key: {msg}");

    let text = edit(ORDINARY_TOML, "gravity = true", "gravity = 1");
    let msg = parse_error(&text);
    assert!(
        msg.contains(&format!("line {}, ", line_of(&text, "gravity"))),
        "{msg}"
    );
    assert!(
        msg.contains("expected a boolean") && msg.contains("gravity"),
        "{msg}"
    );
}

/// Each range rule rejects its bad value with `OutOfRange`, naming the exact dotted key (with the
/// array element) and the rule in words.
#[test]
fn range_rules_name_the_exact_key_and_rule() {
    type Mutation = fn(&mut DesignParams);
    const POSITIVE: &str = "must be a finite number > 0";
    const NON_NEGATIVE: &str = "must be a finite number >= 0";
    const FRACTION: &str = "must be in [0, 1)";
    let cases: &[(Mutation, &str, &str)] = &[
        (|p| p.gears.mass_kg[1] = 0.0, "gears.mass_kg[1]", POSITIVE),
        (|p| p.gears.mass_kg[3] = -0.97, "gears.mass_kg[3]", POSITIVE),
        (|p| p.housing.mass_kg = -15.0, "box.mass_kg", POSITIVE),
        (|p| p.base.mass_kg = 0.0, "base.mass_kg", POSITIVE),
        (
            |p| p.mesh.stiffness_n_per_m[0] = 0.0,
            "mesh.stiffness_n_per_m[0]",
            POSITIVE,
        ),
        (
            |p| p.bearings.stiffness_n_per_m[2] = -5e8,
            "bearings.stiffness_n_per_m[2]",
            POSITIVE,
        ),
        (
            |p| p.box_base_joint.stiffness_n_per_m = 0.0,
            "box_base_joint.stiffness_n_per_m",
            POSITIVE,
        ),
        (
            |p| p.ground.stiffness_n_per_m = -1.0,
            "ground.stiffness_n_per_m",
            POSITIVE,
        ),
        (
            |p| p.mesh.half_backlash_m[1] = -1e-6,
            "mesh.half_backlash_m[1]",
            NON_NEGATIVE,
        ),
        (
            |p| p.bearings.half_clearance_m[0] = -1e-6,
            "bearings.half_clearance_m[0]",
            NON_NEGATIVE,
        ),
        (
            |p| p.mesh.damping_n_s_per_m[0] = -1.0,
            "mesh.damping_n_s_per_m[0]",
            NON_NEGATIVE,
        ),
        (
            |p| p.bearings.damping_n_s_per_m[1] = -1.0,
            "bearings.damping_n_s_per_m[1]",
            NON_NEGATIVE,
        ),
        (
            |p| p.ground.damping_n_s_per_m = -1.0,
            "ground.damping_n_s_per_m",
            NON_NEGATIVE,
        ),
        (
            |p| p.box_base_joint.damping_n_s_per_m = -1.0,
            "box_base_joint.damping_n_s_per_m",
            NON_NEGATIVE,
        ),
        (
            |p| p.mesh.stiffness_variation[1] = 1.0,
            "mesh.stiffness_variation[1]",
            FRACTION,
        ),
        (
            |p| p.mesh.stiffness_variation[0] = 1.5,
            "mesh.stiffness_variation[0]",
            FRACTION,
        ),
        (
            |p| p.mesh.stiffness_variation[0] = -0.1,
            "mesh.stiffness_variation[0]",
            FRACTION,
        ),
        (
            |p| p.bearings.stiffness_variation[2] = 1.0,
            "bearings.stiffness_variation[2]",
            FRACTION,
        ),
        (
            |p| p.gears.mass_kg[0] = f64::INFINITY,
            "gears.mass_kg[0]",
            POSITIVE,
        ),
        (
            |p| p.gears.teeth[2] = 4,
            "gears.teeth[2]",
            "a tooth count from 5 to 1000",
        ),
        (|p| p.name = "my design".into(), "name", "ASCII letters"),
    ];
    for (mutate, key, rule) in cases {
        let mut p = ordinary();
        mutate(&mut p);
        assert_out_of_range(Design::from_params(p, "my-design.toml"), key, rule);
    }
}

/// TOML `nan` (and `inf`) is read as a float and then rejected by the range check, naming the key
/// and the value `NaN`.
#[test]
fn nan_in_the_file_is_out_of_range() {
    let cases = [
        (
            "mass_kg = [0.035, 1.34, 0.096, 0.97]",
            "mass_kg = [0.035, nan, 0.096, 0.97]",
            "gears.mass_kg[1]",
            "must be a finite number > 0",
        ),
        (
            "half_backlash_m = [1.0e-4, 1.0e-4]",
            "half_backlash_m = [nan, 1.0e-4]",
            "mesh.half_backlash_m[0]",
            "must be a finite number >= 0",
        ),
        (
            "stiffness_variation = [0.2, 0.2]",
            "stiffness_variation = [0.2, nan]",
            "mesh.stiffness_variation[1]",
            "must be in [0, 1)",
        ),
        (
            "damping_n_s_per_m = [226.21, 1176.48]",
            "damping_n_s_per_m = [226.21, -nan]",
            "mesh.damping_n_s_per_m[1]",
            "must be a finite number >= 0",
        ),
        (
            "input_torque_n_m = 20.0",
            "input_torque_n_m = inf",
            "load.input_torque_n_m",
            "must be a finite number",
        ),
    ];
    for (from, to, key, rule) in cases {
        let text = edit(ORDINARY_TOML, from, to);
        let result = Design::from_toml_str(&text, "my-design.toml");
        if key != "load.input_torque_n_m" {
            match &result {
                Err(DesignError::OutOfRange { value, .. }) => assert_eq!(value, "NaN", "{key}"),
                other => panic!("{key}: expected OutOfRange, got {other:?}"),
            }
        }
        assert_out_of_range(result, key, rule);
    }
}

/// The range rules are not stricter than their words: zero gaps, zero damping, ε just below 1 and
/// zero transmission error are all accepted.
#[test]
fn range_boundaries_that_are_allowed_are_accepted() {
    let mut p = ordinary();
    p.mesh.half_backlash_m = [0.0; 2];
    p.bearings.half_clearance_m = [0.0; 3];
    p.mesh.damping_n_s_per_m = [0.0; 2];
    p.bearings.damping_n_s_per_m = [0.0; 3];
    p.ground.damping_n_s_per_m = 0.0;
    p.box_base_joint.damping_n_s_per_m = 0.0;
    p.mesh.stiffness_variation = [0.999, 0.0];
    p.bearings.stiffness_variation = [0.0, 0.999, 0.5];
    p.mesh.transmission_error_m = [0.0; 2];
    Design::from_params(p, "my-design.toml").expect("boundary values are valid");
}

/// The design's geometry-table and tooth-count problems pass the design checks but are reported
/// when the machine is built (`Prepared::new`), as bad input, naming the field.
#[test]
fn geometry_errors_surface_when_the_machine_is_built() {
    type Mutation = fn(&mut DesignParams);
    let cases: &[(Mutation, &str)] = &[
        (|p| p.gears.teeth[0] = 13, "gears.teeth[0]"),
        (|p| p.gears.teeth[2] = 12, "gears.teeth[2]"),
        (
            |p| p.geometry.seat_diameters_m[0] = 0.040,
            "geometry.seat_diameters_m[0]",
        ),
        (
            |p| p.geometry.web_outer_diameter_gear1_m = 0.037,
            "geometry.web_outer_diameter_gear1_m",
        ),
        (
            |p| p.geometry.steel_density_kg_per_m3 = 0.0,
            "geometry.steel_density_kg_per_m3",
        ),
        (
            |p| p.geometry.box_density_kg_per_m3 = -7200.0,
            "geometry.box_density_kg_per_m3",
        ),
    ];
    for (i, (mutate, field)) in cases.iter().enumerate() {
        let mut p = ordinary();
        mutate(&mut p);
        let d = Design::from_params(p, "my-design.toml").expect("passes the design checks");
        let err = Prepared::new(&d, short_options()).expect_err(field);
        assert!(err.is_bad_input(), "{field}: geometry errors are bad input");
        let StudyError::Geometry { origin, source } = &err else {
            panic!("{field}: expected StudyError::Geometry, got {err:?}");
        };
        assert_eq!(origin, "my-design.toml");
        assert!(source.to_string().contains(field), "{field}: {source}");
        match (i, source) {
            (
                0,
                GeometryError::TooFewTeeth {
                    gear_index: 0,
                    teeth: 13,
                    min: 14,
                },
            ) => {}
            (
                1,
                GeometryError::TooFewTeeth {
                    gear_index: 2,
                    teeth: 12,
                    min: 14,
                },
            ) => {}
            (
                2,
                GeometryError::BoreTooLarge {
                    shaft_index: 0,
                    gear_number: 1,
                    value_m,
                    max_m,
                },
            ) => {
                assert_eq!(*value_m, 0.040);
                assert!(
                    *max_m < 0.03625,
                    "the bore limit lies inside the root circle"
                );
            }
            (3, GeometryError::WebTooWide { value_m, max_m }) => {
                assert_eq!(*value_m, 0.037);
                // Root diameter of gear 1: m (Z - 2.5) = 2.5 mm × 14.5.
                assert!((max_m - 0.03625).abs() < 1e-12, "{max_m}");
            }
            (4 | 5, GeometryError::NonPositive { field: f, .. }) => assert_eq!(f, field),
            _ => panic!("{field}: unexpected variant {source:?}"),
        }
    }
    // The smallest accepted tooth count (14 at 20°) builds, once the pinion's web and bore are
    // made to fit its smaller root circle (28.75 mm).
    let mut p = ordinary();
    p.gears.teeth[0] = 14;
    p.geometry.web_outer_diameter_gear1_m = 0.026;
    p.geometry.seat_diameters_m[0] = 0.015;
    let d = Design::from_params(p, "my-design.toml").expect("valid");
    Prepared::new(&d, short_options()).expect("a 14-tooth pinion builds");
}

/// Multiplies every element of `values` by the next factor.
fn scale<const N: usize>(values: &mut [f64; N], factors: &mut impl Iterator<Item = f64>) {
    for v in values {
        *v *= factors.next().expect("enough factors");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Random valid perturbations of the ordinary design (masses and stiffnesses ×[0.5, 2],
    /// damping ×[0, 2], gaps ×[0, 2]) validate, build and simulate 1 ms with RK4 at dτ = 0.01
    /// without a non-finite output.
    #[test]
    fn perturbed_designs_simulate_finitely(
        masses in prop::collection::vec(0.5f64..2.0, 6),
        stiffnesses in prop::collection::vec(0.5f64..2.0, 7),
        dampings in prop::collection::vec(0.0f64..2.0, 7),
        gaps in prop::collection::vec(0.0f64..2.0, 5),
    ) {
        let mut p = ordinary();
        let mut m = masses.into_iter();
        scale(&mut p.gears.mass_kg, &mut m);
        p.housing.mass_kg *= m.next().unwrap();
        p.base.mass_kg *= m.next().unwrap();
        let mut k = stiffnesses.into_iter();
        scale(&mut p.mesh.stiffness_n_per_m, &mut k);
        scale(&mut p.bearings.stiffness_n_per_m, &mut k);
        p.box_base_joint.stiffness_n_per_m *= k.next().unwrap();
        p.ground.stiffness_n_per_m *= k.next().unwrap();
        let mut c = dampings.into_iter();
        scale(&mut p.mesh.damping_n_s_per_m, &mut c);
        scale(&mut p.bearings.damping_n_s_per_m, &mut c);
        p.box_base_joint.damping_n_s_per_m *= c.next().unwrap();
        p.ground.damping_n_s_per_m *= c.next().unwrap();
        let mut b = gaps.into_iter();
        scale(&mut p.mesh.half_backlash_m, &mut b);
        scale(&mut p.bearings.half_clearance_m, &mut b);

        let d = Design::from_params(p, "perturbed").expect("perturbation stays valid");
        let prepared = Prepared::new(&d, short_options()).expect("options accepted");
        let out = prepared.simulation.run_collect().expect("run completes");
        prop_assert_eq!(out.len(), prepared.simulation.output_count());
        for r in &out {
            let all = r.delta_m.iter().chain(&r.x_m).chain(&r.v_m_per_s)
                .chain(&r.mesh_force_n).chain(&r.bearing_force_n);
            for v in all {
                prop_assert!(v.is_finite(), "non-finite output at t = {} s", r.t_s);
            }
        }
    }

    /// The dead zone is odd, zero inside the gap, of slope 1 outside, 1-Lipschitz, and
    /// continuous at ±β.
    #[test]
    fn dead_zone_properties(u in -1e-3f64..1e-3, w in -1e-3f64..1e-3, beta in 0.0f64..5e-4) {
        let f = |x| dead_zone(x, beta);
        prop_assert_eq!(f(-u), -f(u), "odd");
        if u.abs() <= beta {
            prop_assert_eq!(f(u), 0.0, "zero inside the gap");
        } else {
            let expected = u - beta * u.signum();
            prop_assert!((f(u) - expected).abs() <= 1e-18, "slope 1 outside: {} vs {}", f(u), expected);
            prop_assert_eq!(f(u).signum(), u.signum(), "same sign as u outside the gap");
        }
        prop_assert!((f(u) - f(w)).abs() <= (u - w).abs() * (1.0 + 1e-12) + 1e-18, "1-Lipschitz");
        for edge in [beta, -beta] {
            prop_assert_eq!(f(edge), 0.0);
            let h = 1e-12;
            prop_assert!(f(edge + h).abs() <= 2.0 * h && f(edge - h).abs() <= 2.0 * h, "continuous at {}", edge);
        }
    }
}
