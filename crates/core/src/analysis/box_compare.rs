//! The analytic box response (MODEL.md 8, the paper's Formulas 4-12) set against the simulated
//! rigid-joint box x5, with the amplitude and phase of every interference component from both.
//!
//! The analytic model is one mass on K_n, C_n, forced by F0 and the interference
//! F_L cos ω_L t + F_H cos ω_H t. F0 is the whole machine's weight −M_tot g: the shafts hang in
//! the box, so the ground carries their weight too and the simulated box settles at
//! −M_tot g / K_n. The mass is the whole machine's M_tot by default ([`BoxMass::Total`],
//! MODEL.md 9.6): far below the shaft and gear modes the shafts follow the box, and then the
//! analytic response agrees with the simulated rigid joint within 0.5 % below 3000 rad/s. The
//! paper's formulas use the box and base alone, m56 ([`BoxMass::BoxAndBase`]); that leaves out
//! the shafts riding on the box, (M_tot − m56) ω² against K_n − m56 ω² (2.8 % at 663 rad/s), and
//! its lower mass puts the free oscillation at another frequency, so from rest the overlay
//! drifts out of phase.

use std::ops::ControlFlow;

use super::BoxResponse;
use super::spectrum::FourierProjection;
use crate::design::Joint;
use crate::engine::{Output, Simulation, SimulationError};
use crate::error::OptionField;
use crate::model::{Dof, Model};

/// One harmonic component of the box forcing, analytic and simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxComponent {
    /// `low` or `high`.
    pub label: &'static str,
    /// Force amplitude F_i (N).
    pub force_n: f64,
    /// Angular frequency ω_i (rad/s).
    pub omega_rad_s: f64,
    /// Analytic steady amplitude X_i (m).
    pub analytic_amplitude_m: f64,
    /// Analytic phase lag ψ_i (rad) in X_i cos(ω_i t − ψ_i).
    pub analytic_phase_rad: f64,
    /// Simulated amplitude (m): Fourier projection of x5 over whole periods of the steady window.
    pub simulated_amplitude_m: f64,
    /// Simulated phase lag (rad), same convention.
    pub simulated_phase_rad: f64,
    /// Whole periods the projection used.
    pub periods: usize,
}

impl BoxComponent {
    /// Simulated / analytic amplitude.
    pub fn amplitude_ratio(&self) -> f64 {
        self.simulated_amplitude_m / self.analytic_amplitude_m
    }
}

/// The mass of the analytic one-mass model of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BoxMass {
    /// The whole machine, M_tot: the one that matches the simulated rigid joint (MODEL.md 9.6).
    #[default]
    Total,
    /// Box and base alone, m56 = m5 + m6: the paper's Formulas 4-12.
    BoxAndBase,
}

impl BoxMass {
    /// The name used on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            BoxMass::Total => "total",
            BoxMass::BoxAndBase => "box-base",
        }
    }

    /// How the notes describe it.
    pub fn describe(self) -> &'static str {
        match self {
            BoxMass::Total => "M_tot, the whole machine (the shafts riding on the box)",
            BoxMass::BoxAndBase => "m56 = m5 + m6, box and base alone (the paper's formulas)",
        }
    }
}

impl std::str::FromStr for BoxMass {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "total" => Ok(Self::Total),
            "box-base" => Ok(Self::BoxAndBase),
            other => Err(format!(
                "unknown box mass `{other}`: use `total` (M_tot, default) or `box-base` (m56)"
            )),
        }
    }
}

/// The analytic and the simulated box response of one rigid-joint run.
#[derive(Debug, Clone)]
pub struct BoxComparison {
    /// The analytic oscillator (its mass, K_n, C_n, F0, the interference, x5(0), ẋ5(0)).
    pub analytic: BoxResponse,
    /// Which mass the analytic oscillator has.
    pub mass: BoxMass,
    /// Sample times (s), every `stride`-th output.
    pub t_s: Vec<f64>,
    /// Simulated box displacement x5 (m) at `t_s`.
    pub simulated_m: Vec<f64>,
    /// Analytic transient + steady response (m) at `t_s`.
    pub analytic_m: Vec<f64>,
    /// Analytic steady part alone (m) at `t_s`.
    pub analytic_steady_m: Vec<f64>,
    /// The start of the steady window (s): the second half of the run.
    pub window_start_s: f64,
    /// The interference components (only those with a non-zero force).
    pub components: Vec<BoxComponent>,
}

/// The analytic oscillator of a rigid-joint model's box with mass `mass`, from x5(0) and ẋ5(0).
pub fn analytic_box(model: &Model, mass: BoxMass, x0_m: f64, v0_m_per_s: f64) -> BoxResponse {
    let p = &model.physical;
    BoxResponse {
        mass_kg: match mass {
            BoxMass::Total => p.total_mass_kg(),
            BoxMass::BoxAndBase => p.box_mass_kg + p.base_mass_kg,
        },
        stiffness_n_per_m: p.ground_stiffness_n_per_m,
        damping_n_s_per_m: p.ground_damping_n_s_per_m,
        constant_force_n: -p.gravity_m_per_s2 * p.total_mass_kg(),
        harmonics: p
            .interference_n
            .iter()
            .zip(p.interference_rad_s)
            .filter(|(f, _)| **f != 0.0)
            .map(|(f, w)| (*f, w))
            .collect(),
        x0_m,
        v0_m_per_s,
    }
}

/// Runs `sim` (which must use the rigid joint) and compares its box with the analytic
/// response of mass `mass`; keeps every `stride`-th output for plotting.
pub fn compare_box_response(
    sim: &Simulation,
    mass: BoxMass,
    stride: usize,
) -> Result<BoxComparison, SimulationError> {
    if sim.joint() != Joint::Rigid {
        return Err(SimulationError::BadOption {
            option: OptionField::Joint,
            value: sim.joint().to_string(),
            rule: "the analytic box response is for the rigid joint".to_string(),
        });
    }
    let model = sim.model();
    let b = model.physical.length_scale_m();
    let wn = model.physical.omega_n_rad_s();
    let dt_s = sim.options().dt_tau * sim.options().every as f64 / wn;
    let outputs = sim.output_count();
    let t_end = (outputs.saturating_sub(1)) as f64 * dt_s;
    let window_start_s = 0.5 * t_end;
    // Each component is projected over the largest whole number of its periods in the steady
    // window, ending at the end: known before the run, so the outputs stream through the
    // projections and a run of any length keeps only the plotted samples.
    let harmonics = analytic_box(model, mass, 0.0, 0.0).harmonics;
    let windows: Vec<(usize, usize)> = harmonics
        .iter()
        .map(|&(_, w)| {
            let period = std::f64::consts::TAU / w;
            let periods = ((t_end - window_start_s) / period).floor() as usize;
            let n = ((periods as f64 * period) / dt_s).round() as usize;
            (outputs.saturating_sub(n), periods)
        })
        .collect();
    let mut projections: Vec<FourierProjection> = harmonics
        .iter()
        .zip(&windows)
        .map(|(&(_, w), &(first, _))| FourierProjection::new(first as f64 * dt_s, dt_s, w))
        .collect();
    let stride = stride.max(1);
    let mut simulated_m = Vec::with_capacity(outputs.div_ceil(stride));
    let (mut x0, mut v0, mut k) = (0.0, 0.0, 0);
    sim.run(&mut |o: &Output<'_>| {
        let x5 = o.state.position(Dof::X5) * b;
        if k == 0 {
            (x0, v0) = (x5, o.state.rate(Dof::X5) * b * wn);
        }
        if k % stride == 0 {
            simulated_m.push(x5);
        }
        for (p, &(first, _)) in projections.iter_mut().zip(&windows) {
            if k >= first {
                // Less the first value: the sums stay of the oscillation's size.
                p.push(x5 - x0);
            }
        }
        k += 1;
        ControlFlow::Continue(())
    })?;
    let analytic = analytic_box(model, mass, x0, v0);
    let components = analytic
        .harmonics
        .iter()
        .zip(analytic.amplitude_phase())
        .zip(projections.iter().zip(&windows))
        .enumerate()
        .map(|(i, ((&(f, w), (amp, psi)), (p, &(_, periods))))| {
            let label = if model.physical.interference_n[0] != 0.0 && i == 0 {
                "low"
            } else {
                "high"
            };
            let (sim_amp, sim_psi) = p.amplitude_phase_about_mean();
            BoxComponent {
                label,
                force_n: f,
                omega_rad_s: w,
                analytic_amplitude_m: amp,
                analytic_phase_rad: psi,
                simulated_amplitude_m: sim_amp,
                simulated_phase_rad: sim_psi,
                periods,
            }
        })
        .collect();
    let t_s: Vec<f64> = (0..simulated_m.len())
        .map(|i| (i * stride) as f64 * dt_s)
        .collect();
    Ok(BoxComparison {
        analytic_m: t_s.iter().map(|&t| analytic.displacement(t)).collect(),
        analytic_steady_m: t_s.iter().map(|&t| analytic.steady(t).0).collect(),
        simulated_m,
        t_s,
        analytic,
        mass,
        window_start_s,
        components,
    })
}
