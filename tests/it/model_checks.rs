//! MODEL.md 9.3-9.7 on the full model: static equilibrium, energy, transient decay, linear limit,
//! physical against reduced form, DOPRI5 against a fine RK4 reference, determinism.
use crate::common::*;
use geardyn::design::{Design, DesignParams, GearTrain, Joint};
use geardyn::engine::{IntegratorKind, SimOptions, Simulation};
use geardyn::model::{
    InitialCondition, Model, PhysicalForm, ReducedState, STANDARD_GRAVITY_M_PER_S2,
};
use geardyn::solver::{Integrator, OdeSystem, Rk4, StageMode};

fn reduced_accel_si(m: &Model, y: &[f64; 14]) -> Vec<f64> {
    let b = m.physical.length_scale_m();
    let wn = m.physical.omega_n_rad_s();
    let acc: Vec<f64> = match m.joint() {
        Joint::Flexible => {
            let s = m.flexible();
            s.rhs(&s.stage(0.0), y)[7..].to_vec()
        }
        Joint::Rigid => {
            let s = m.rigid();
            s.rhs(&s.stage(0.0), &ReducedState(*y).rigid())[6..].to_vec()
        }
    };
    acc.iter().map(|a| a * b * wn * wn).collect()
}

#[test]
fn static_equilibrium_has_no_acceleration() {
    for name in ["ordinary", "lightweight"] {
        for joint in [Joint::Flexible, Joint::Rigid] {
            for clearances in [true, false] {
                let mut p = params(name);
                excitations_off(&mut p);
                if !clearances {
                    gaps_closed(&mut p);
                }
                let m = model_with(&p, joint);
                let y = m.initial_state(InitialCondition::Static);
                let a = reduced_accel_si(&m, &y.0);
                let worst = a.iter().fold(0.0_f64, |w, x| w.max(x.abs()));
                assert!(
                    worst < 1e-6 * STANDARD_GRAVITY_M_PER_S2,
                    "{name} {joint} gaps {clearances}: {a:?}"
                );
                // The box sinks under the whole weight: x6 = -g M / K_n.
                let s = m.static_equilibrium();
                let x6 = -9.81 * m.physical.total_mass_kg() / p.ground.stiffness_n_per_m;
                assert!(rel(s.x_m[4], x6) < 1e-12);
            }
        }
    }
}

/// Total mechanical energy (J) of a conservative model (no damping, forcing, ε or gravity),
/// computed from the physical parameters independently of the solver's equations.
fn energy(m: &Model, y: &[f64; 14]) -> f64 {
    let p = &m.physical;
    let b = p.length_scale_m();
    let wn = p.omega_n_rad_s();
    let v = |i: usize| y[i] * b * wn;
    let x = |i: usize| y[i] * b;
    let [r1, r2, r3, r4] = p.pitch_radius_m;
    // The rotors' inertias I1, I2 + I3 and I4 and the masses on x1, x2, x4, from the design file.
    let i = p.masses.gear_inertia_kg_m2;
    let (i1, i23, i4) = (i[0], i[1] + i[2], i[3]);
    // Mesh coordinates p1 = r1θ1 - r2θ2 = δ1 - (x1 - x2) and p2 = r3θ2 - r4θ4 = δ2 - s (x2 - x4)
    // (no transmission error; s the stage-2 sign of the gear train); with the rigid-body
    // momentum zero, the rotational kinetic energy is ½ ṗᵀ A⁻¹ ṗ.
    let s = p.gear_train.stage2_sign();
    let pd1 = v(7) - (v(9) - v(10));
    let pd2 = v(8) - s * (v(10) - v(11));
    let a11 = r1 * r1 / i1 + r2 * r2 / i23;
    let a22 = r3 * r3 / i23 + r4 * r4 / i4;
    let a12 = -r2 * r3 / i23;
    let det = a11 * a22 - a12 * a12;
    let ke_rot = 0.5 * (a22 * pd1 * pd1 - 2.0 * a12 * pd1 * pd2 + a11 * pd2 * pd2) / det;
    let masses = [
        p.masses.gear_mass_kg[0],
        p.masses.gear_mass_kg[1] + p.masses.gear_mass_kg[2],
        p.masses.gear_mass_kg[3],
        p.box_mass_kg,
        p.base_mass_kg,
    ];
    let ke_lin: f64 = (0..5).map(|k| 0.5 * masses[k] * v(9 + k).powi(2)).sum();
    let gap = |u: f64, beta: f64, k: f64| 0.5 * k * (u.abs() - beta).max(0.0).powi(2);
    let pe = gap(x(0), p.half_backlash_m[0], p.mesh_stiffness_n_per_m[0])
        + gap(x(1), p.half_backlash_m[1], p.mesh_stiffness_n_per_m[1])
        + (0..3)
            .map(|i| {
                gap(
                    x(2 + i) - x(5),
                    p.bearing_half_clearance_m[i],
                    p.bearing_stiffness_n_per_m[i],
                )
            })
            .sum::<f64>()
        + 0.5 * p.joint_stiffness_n_per_m * (x(5) - x(6)).powi(2)
        + 0.5 * p.ground_stiffness_n_per_m * x(6).powi(2);
    ke_rot + ke_lin + pe
}

fn conservative(gaps: bool) -> DesignParams {
    let mut p = params("ordinary");
    excitations_off(&mut p);
    undamped(&mut p);
    if !gaps {
        gaps_closed(&mut p);
    }
    p.load.gravity = false;
    p.load.input_torque_n_m = 0.0;
    p
}

fn perturbed() -> [f64; 14] {
    let mut y = [0.0; 14];
    y[0] = 3.0;
    y[1] = -2.5;
    y[3] = 0.4;
    y[5] = 0.3;
    y[7] = 0.5;
    y[12] = -0.2;
    y
}

fn rk4_energy_drift(m: &Model, h: f64, tau_end: f64) -> f64 {
    let sys = m.flexible();
    let y0 = perturbed();
    let e0 = energy(m, &y0);
    let mut rk = Rk4::new(&sys, 0.0, y0, h);
    let y = rk.advance_to(tau_end).unwrap();
    (energy(m, &y) - e0).abs() / e0
}

/// MODEL.md 9.5 expects the drift to fall as dτ⁴ (16x). With every gap closed the model is
/// linear, and for a linear system RK4's amplification factor obeys |R(iωh)|² = 1 - (ωh)⁶/72 + ...,
/// so the energy lost per step is O(h⁶) and over a fixed time O(h⁵): halving dτ divides the drift
/// by 32, which is what is measured and asserted here.
#[test]
fn energy_drift_of_rk4_falls_as_the_fifth_power_of_the_step() {
    let m = model_with(&conservative(false), Joint::Flexible);
    let d1 = rk4_energy_drift(&m, 0.2, 400.0);
    let d2 = rk4_energy_drift(&m, 0.1, 400.0);
    let ratio = d1 / d2;
    assert!(d1 > 1e-9, "drift too small to measure: {d1}");
    assert!(
        (28.0..36.0).contains(&ratio),
        "drift {d1} -> {d2}: ratio {ratio}"
    );
    // And it is a loss, as RK4's |R| < 1 predicts, not a gain.
    let m2 = &m;
    let sys = m2.flexible();
    let mut rk = Rk4::new(&sys, 0.0, perturbed(), 0.2);
    let y = rk.advance_to(400.0).unwrap();
    assert!(energy(m2, &y) < energy(m2, &perturbed()));
}

/// MODEL.md 9.5: with gaps open the right-hand side has kinks, and the adaptive integrator with
/// located contact events holds the energy of the conservative model to its tolerance: the
/// drift over 400 τ (about 420 contact switches) falls with the tolerance, by more than 100
/// from 1e-9 to 1e-12, and stays below 1e-8 at 1e-11. (Without event location the error control
/// also converges here, by rejecting the steps that straddle a kink; the two drifts at one
/// tolerance differ by chance, so they are not compared.)
#[test]
fn dopri5_with_contact_events_conserves_energy_with_gaps_open() {
    let m = model_with(&conservative(true), Joint::Flexible);
    let sys = m.flexible();
    let y0 = perturbed();
    let e0 = energy(&m, &y0);
    let drift = |tol: f64| {
        let opts = geardyn::solver::Dopri5Options {
            rtol: tol,
            atol: tol,
            ..Default::default()
        };
        let mut dp = geardyn::solver::Dopri5::new(&sys, 0.0, y0, opts);
        let y = dp.advance_to(400.0).unwrap();
        assert!(
            dp.stats().events > 50,
            "the gaps must switch: {:?}",
            dp.stats()
        );
        (energy(&m, &y) - e0).abs() / e0
    };
    let (coarse, fine, finest) = (drift(1e-9), drift(1e-11), drift(1e-12));
    assert!(fine < 1e-8, "energy drift {fine} at 1e-11");
    assert!(
        finest < coarse / 100.0,
        "drift {coarse} at 1e-9, {finest} at 1e-12"
    );
}

/// Decay rate of the box envelope, from a log-linear fit to its successive peaks.
fn box_decay_rate(name: &str) -> (f64, f64) {
    let mut p = params(name);
    excitations_off(&mut p);
    let m = model_with(&p, Joint::Rigid);
    let x5s = m.static_equilibrium().x_m[3];
    let sim = Simulation::new(
        m.clone(),
        SimOptions {
            joint: Some(Joint::Rigid),
            horizon: geardyn::engine::Horizon::Seconds(0.06),
            dt_tau: 0.02,
            every: 5,
            ..SimOptions::default()
        },
    )
    .unwrap();
    let out = sim.run_collect().unwrap();
    let z: Vec<(f64, f64)> = out.iter().map(|r| (r.t_s, r.x_m[3] - x5s)).collect();
    let mut peaks = vec![];
    for w in z.windows(3) {
        if w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].0 > 0.004 && w[1].1 > 0.0 {
            peaks.push((w[1].0, w[1].1.ln()));
        }
    }
    assert!(peaks.len() >= 6, "{name}: too few peaks {}", peaks.len());
    let n = peaks.len() as f64;
    let (mt, ml) = (
        peaks.iter().map(|p| p.0).sum::<f64>() / n,
        peaks.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = peaks.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum::<f64>()
        / peaks.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    let expected = p.ground.damping_n_s_per_m / (2.0 * m.physical.total_mass_kg());
    (-slope, expected)
}

#[test]
fn box_transient_decays_at_the_ground_damping_rate() {
    let (ord, ord_expected) = box_decay_rate("ordinary");
    let (light, light_expected) = box_decay_rate("lightweight");
    assert!(
        rel(ord, ord_expected) < 0.05,
        "ordinary {ord} vs {ord_expected}"
    );
    assert!(
        rel(light, light_expected) < 0.05,
        "lightweight {light} vs {light_expected}"
    );
    assert!(
        light > ord,
        "the lighter design must decay faster: {light} vs {ord}"
    );
}

#[test]
fn linear_limit_matches_the_receptance() {
    use nalgebra::{Complex, DMatrix, DVector};
    let mut p = params("ordinary");
    excitations_off(&mut p);
    gaps_closed(&mut p);
    p.load.gravity = false;
    p.load.input_torque_n_m = 0.0;
    let (f_l, w_l) = (100.0, 3000.0);
    p.interference.low_amplitude_n = f_l;
    p.interference.low_frequency_rad_s = w_l;
    let m = model_with(&p, Joint::Flexible);
    let lin = geardyn::model::LinearSystem::new(&m.physical);
    let n = 8;
    let a = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(
            lin.stiffness[(i, j)] - w_l * w_l * lin.mass[(i, j)],
            w_l * lin.damping[(i, j)],
        )
    });
    let mut f = DVector::from_element(n, Complex::new(0.0, 0.0));
    f[6] = Complex::new(f_l, 0.0);
    let x = a.lu().solve(&f).unwrap();
    let period = std::f64::consts::TAU / w_l;
    let sim = Simulation::new(
        m,
        SimOptions {
            horizon: geardyn::engine::Horizon::Seconds(0.25),
            dt_tau: 0.05,
            ..SimOptions::default()
        },
    )
    .unwrap();
    // Project the last 20 periods onto cos and sin.
    let t0 = 0.25 - 20.0 * period;
    let (mut sums, mut count) = ([[0.0_f64; 2]; 5], 0.0);
    sim.run(&mut |o: &geardyn::engine::Output<'_>| {
        let r = o.response();
        if r.t_s >= t0 {
            for (sum, x) in sums.iter_mut().zip(r.x_m) {
                sum[0] += x * (w_l * r.t_s).cos();
                sum[1] += x * (w_l * r.t_s).sin();
            }
            count += 1.0;
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    for (k, dof) in [3usize, 4, 5, 6, 7].into_iter().enumerate() {
        let amp = 2.0 * sums[k][0].hypot(sums[k][1]) / count;
        let want = x[dof].norm();
        assert!(rel(amp, want) < 2e-3, "dof {dof}: {amp} vs {want}");
    }
}

/// The physical state (θ1, θ2, θ4, x1, x2, x4, x5, x6 and rates) of a reduced state at rest in
/// rotation (the static start has no angular rates).
fn physical_state(m: &Model, y: &[f64; 14]) -> [f64; 16] {
    let r = m.response(0.0, &ReducedState(*y));
    let mut s = [0.0; 16];
    let [th1, th2, _, th4] = r.vibratory_angle_rad;
    s[..3].copy_from_slice(&[th1, th2, th4]);
    s[3..8].copy_from_slice(&r.x_m);
    s[11..16].copy_from_slice(&r.v_m_per_s);
    s
}

/// The reduced form (MODEL.md 4) and the physical form (MODEL.md 3) integrate to the same
/// motion, for both gear-train layouts: the two forms are written independently, so a sign
/// wrong in one of them shows here.
#[test]
fn physical_and_reduced_forms_agree() {
    for train in [GearTrain::InLine, GearTrain::Reverted] {
        physical_and_reduced_forms_agree_for(train);
    }
}

fn physical_and_reduced_forms_agree_for(train: GearTrain) {
    let mut p = params("ordinary");
    p.gear_train = train;
    let m = model_with(&p, Joint::Flexible);
    let y0 = m.initial_state(InitialCondition::Static);
    let phys = PhysicalForm {
        p: m.physical.clone(),
    };
    let wn = m.physical.omega_n_rad_s();
    let dtau = 0.002;
    let sys = m.flexible();
    let mut red = Rk4::new(&sys, 0.0, y0.0, dtau);
    let mut phy = Rk4::new(&phys, 0.0, physical_state(&m, &y0.0), dtau / wn);
    let steps = (0.01 * wn / dtau).round() as u64;
    let mut worst = [0.0_f64; 5];
    let mut scale = [0.0_f64; 5];
    let stride = 50;
    for k in (stride..=steps).step_by(stride as usize) {
        let yr = red.advance_to(k as f64 * dtau).unwrap();
        let yp = phy.advance_to(k as f64 * dtau / wn).unwrap();
        let r = m.response(k as f64 * dtau, &ReducedState(yr));
        for i in 0..5 {
            let dev = r.x_m[i] - m.static_equilibrium().x_m[i];
            worst[i] = worst[i].max((r.x_m[i] - yp[3 + i]).abs());
            scale[i] = scale[i].max(dev.abs());
        }
    }
    for i in 0..5 {
        assert!(
            worst[i] / scale[i] < 1e-8,
            "{train}: x[{i}]: {} of {}",
            worst[i],
            scale[i]
        );
    }
}

fn run(p: &DesignParams, integrator: IntegratorKind, dt_tau: f64, every: usize) -> Vec<[f64; 7]> {
    let m = Model::new(p, p.joint, None);
    let sim = Simulation::new(
        m,
        SimOptions {
            horizon: geardyn::engine::Horizon::Seconds(0.002),
            dt_tau,
            integrator,
            every,
            tolerance: 1e-10,
            ..SimOptions::default()
        },
    )
    .unwrap();
    sim.run_collect()
        .unwrap()
        .iter()
        .map(|r| {
            [
                r.delta_m[0],
                r.delta_m[1],
                r.x_m[0],
                r.x_m[1],
                r.x_m[2],
                r.x_m[3],
                r.x_m[4],
            ]
        })
        .collect()
}

#[test]
fn dopri5_agrees_with_a_fine_rk4_reference_on_the_nonlinear_model() {
    // From rest every mesh starts inside its backlash: contacts open and close.
    let p = params("ordinary");
    let fine = run(&p, IntegratorKind::Rk4, 0.0005, 20);
    let dp = run(&p, IntegratorKind::Dopri5, 0.01, 1);
    assert_eq!(fine.len(), dp.len());
    for k in 0..7 {
        let scale = fine.iter().fold(0.0_f64, |s, r| s.max(r[k].abs()));
        let worst = fine
            .iter()
            .zip(&dp)
            .fold(0.0_f64, |w, (a, b)| w.max((a[k] - b[k]).abs()));
        assert!(worst / scale < 1e-6, "dof {k}: {worst:e} of {scale:e}");
    }
}

#[test]
fn runs_are_deterministic_and_the_phasor_path_matches_the_exact_path() {
    let p = params("lightweight");
    let a = run(&p, IntegratorKind::Rk4, 0.01, 7);
    let b = run(&p, IntegratorKind::Rk4, 0.01, 7);
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits()))
    );
    let m = Model::new(&p, Joint::Flexible, None);
    let sys = m.flexible();
    let y0 = m.initial_state(InitialCondition::Static);
    let mut fast = Rk4::with_mode(&sys, 0.0, y0.0, 0.01, StageMode::Sweep);
    let mut exact = Rk4::with_mode(&sys, 0.0, y0.0, 0.01, StageMode::Exact);
    let yf = fast.advance_to(2000.0).unwrap();
    let ye = exact.advance_to(2000.0).unwrap();
    for i in 0..14 {
        let scale = ye[i].abs().max(1e-3);
        assert!(
            (yf[i] - ye[i]).abs() / scale < 1e-12,
            "component {i}: {} vs {}",
            yf[i],
            ye[i]
        );
    }
}

/// The contact patterns that the summary tallies are the contact states, bit for bit: with
/// each element's deflection on its edges (u = ±β exactly, the next doubles either side, ±0,
/// ±f64::MAX, the smallest normal and subnormal) and at random over six decades, for the
/// ordinary design's half widths, for zero ones, +0 and -0 (where ±0 sits on both edges at
/// once), and for subnormal and huge ones.
#[test]
fn contact_patterns_are_the_contact_states() {
    use geardyn::model::Contact;
    let d = Design::builtin("ordinary").expect("built in");
    let m = Model::new(d.params(), Joint::Flexible, None);
    let mut zero = m.dimless;
    zero.beta_mesh = [0.0; 2];
    zero.beta_b = [0.0; 3];
    let mut negative_zero = m.dimless;
    negative_zero.beta_mesh = [-0.0; 2];
    negative_zero.beta_b = [-0.0; 3];
    // Half widths at the ends of the range: the smallest subnormal, a normal one, a huge one.
    let mut extreme = m.dimless;
    extreme.beta_mesh = [5e-324, f64::MIN_POSITIVE];
    extreme.beta_b = [1e300, f64::MAX, 3e-310];
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut random = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let unit = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let decade = ((seed >> 3) % 7) as i32 - 3;
        (2.0 * unit - 1.0) * 10f64.powi(decade)
    };
    let mut checked = 0;
    for dimless in [&m.dimless, &zero, &negative_zero, &extreme] {
        let beta = dimless.gap_half_widths();
        for case in 0..4000 {
            // Positions δ̄1, δ̄2, x̄1, x̄2, x̄4, x̄5: x̄5 = 0 in the edge cases, so that each
            // bearing's deflection is its x̄i exactly.
            let mut q: [f64; 6] = std::array::from_fn(|_| random());
            if case < 2000 {
                q[5] = if case % 2 == 0 { 0.0 } else { -0.0 };
                for k in 0..5 {
                    let b = beta[k];
                    let edges = [
                        b,
                        -b,
                        b.next_up(),
                        b.next_down(),
                        (-b).next_up(),
                        (-b).next_down(),
                        0.0,
                        -0.0,
                        f64::MAX,
                        -f64::MAX,
                        f64::MIN_POSITIVE,
                        -f64::MIN_POSITIVE,
                        5e-324,
                        -5e-324,
                    ];
                    let pick = (case / 2 + 3 * k) % (edges.len() + 1);
                    let u = edges.get(pick).copied().unwrap_or_else(&mut random);
                    q[k] = u;
                }
            }
            let mut y = [0.0; 14];
            y[..6].copy_from_slice(&q);
            y[6] = random();
            let s = ReducedState(y);
            let contacts = s.contacts(dimless);
            let [drive, back] = s.contact_patterns(dimless);
            for (k, c) in contacts.iter().enumerate() {
                let bits = [drive >> k & 1 == 1, back >> k & 1 == 1];
                let expected = [*c == Contact::Drive, *c == Contact::Back];
                assert_eq!(bits, expected, "element {k} of {y:?} (β {beta:?})");
            }
            assert_eq!((drive | back) >> 5, 0, "bits beyond the five elements");
            checked += 1;
        }
    }
    assert_eq!(checked, 16000);
}
