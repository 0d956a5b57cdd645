//! Physical ranges of every parameter; the first violation is reported with its key.

use super::{DesignError, DesignParams};

/// The largest magnitude of any SI value, and the smallest of a value that must be positive:
/// far outside every real gearbox (stiffnesses are about 1e8, gaps 1e-5), and narrow enough that
/// no product the model forms (forces k b, time scales sqrt(k / m), inertias m r²) overflows or
/// underflows a float, so that every result is finite or the run reports why it is not.
const MAX_MAGNITUDE: f64 = 1e12;
/// See [`MAX_MAGNITUDE`].
const MIN_POSITIVE: f64 = 1e-12;
/// The smallest non-zero stage-1 half backlash (m), the model's length scale: motions of up to
/// 0.1 m then stay below the solver's divergence limit of 1e8 length scales.
const MIN_LENGTH_SCALE_M: f64 = 1e-9;

/// A value as the message shows it: plainly, or in exponent form when very large or small (so
/// that 1e300 is not written with 301 digits).
fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

struct Checker<'a> {
    origin: &'a str,
}

impl Checker<'_> {
    fn fail(&self, key: &str, value: f64, rule: &str) -> DesignError {
        DesignError::OutOfRange {
            origin: self.origin.to_string(),
            location: None,
            key: key.to_string(),
            value: number(value),
            rule: rule.to_string(),
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && (MIN_POSITIVE..=MAX_MAGNITUDE).contains(&v) {
            Ok(())
        } else {
            Err(self.fail(
                key,
                v,
                "must be a finite number > 0, from 1e-12 to 1e12 (SI units)",
            ))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && (0.0..=MAX_MAGNITUDE).contains(&v) {
            Ok(())
        } else {
            Err(self.fail(
                key,
                v,
                "must be a finite number >= 0, at most 1e12 (SI units)",
            ))
        }
    }

    fn finite(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
            Ok(())
        } else {
            Err(self.fail(
                key,
                v,
                "must be a finite number, from -1e12 to 1e12 (SI units)",
            ))
        }
    }

    fn fraction(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && (0.0..1.0).contains(&v) {
            Ok(())
        } else {
            Err(self.fail(
                key,
                v,
                "must be in [0, 1): the stiffness k (1 + ε cos ωt) must stay positive",
            ))
        }
    }

    fn each<const N: usize>(
        &self,
        key: &str,
        values: &[f64; N],
        check: fn(&Self, &str, f64) -> Result<(), DesignError>,
    ) -> Result<(), DesignError> {
        for (i, v) in values.iter().enumerate() {
            check(self, &format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }
}

/// Checks every parameter against its physical range.
pub(super) fn validate(p: &DesignParams, origin: &str) -> Result<(), DesignError> {
    let c = Checker { origin };
    let name_ok = !p.name.is_empty()
        && p.name.len() <= 64
        && p.name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_');
    if !name_ok {
        return Err(DesignError::OutOfRange {
            origin: origin.to_string(),
            location: None,
            key: "name".into(),
            value: format!("{:?}", p.name),
            rule: "1 to 64 ASCII letters, digits, `-` or `_` (it names the recording's entities)"
                .into(),
        });
    }
    let g = &p.gears;
    for (i, z) in g.teeth.iter().enumerate() {
        if !(5..=1000).contains(z) {
            return Err(DesignError::OutOfRange {
                origin: origin.to_string(),
                location: None,
                key: format!("gears.teeth[{i}]"),
                value: z.to_string(),
                rule: "a tooth count from 5 to 1000".into(),
            });
        }
    }
    c.positive("gears.module_m", g.module_m)?;
    c.positive("gears.face_width_m", g.face_width_m)?;
    if !(g.pressure_angle_deg.is_finite()
        && g.pressure_angle_deg > 5.0
        && g.pressure_angle_deg < 45.0)
    {
        return Err(c.fail(
            "gears.pressure_angle_deg",
            g.pressure_angle_deg,
            "must be between 5 and 45 degrees (20 is standard)",
        ));
    }
    c.each("gears.mass_kg", &g.mass_kg, Checker::positive)?;
    if let Some(inertia) = &g.polar_inertia_kg_m2 {
        c.each("gears.polar_inertia_kg_m2", inertia, Checker::positive)?;
    }
    let m = &p.mesh;
    c.each(
        "mesh.stiffness_n_per_m",
        &m.stiffness_n_per_m,
        Checker::positive,
    )?;
    c.each(
        "mesh.stiffness_variation",
        &m.stiffness_variation,
        Checker::fraction,
    )?;
    if !(1..=super::params::MAX_STIFFNESS_HARMONICS).contains(&m.stiffness_harmonics) {
        return Err(c.fail(
            "mesh.stiffness_harmonics",
            f64::from(m.stiffness_harmonics),
            "must be a whole number from 1 to 64 (32, the default, gives the dynamic \
             factor within 2 % of its value at 64)",
        ));
    }
    c.each(
        "mesh.damping_n_s_per_m",
        &m.damping_n_s_per_m,
        Checker::non_negative,
    )?;
    c.each(
        "mesh.half_backlash_m",
        &m.half_backlash_m,
        Checker::non_negative,
    )?;
    // b1 is the model's length scale (MODEL.md 4): the divergence limit and every
    // dimensionless value are relative to it, so a tiny one makes any motion look divergent.
    let b1 = m.half_backlash_m[0];
    if b1 != 0.0 && b1 < MIN_LENGTH_SCALE_M {
        return Err(c.fail(
            "mesh.half_backlash_m[0]",
            b1,
            "must be 0 (no backlash) or at least 1e-9 m: the stage-1 half backlash is the \
             model's length scale",
        ));
    }
    c.each(
        "mesh.transmission_error_m",
        &m.transmission_error_m,
        Checker::non_negative,
    )?;
    c.each(
        "mesh.transmission_error_phase_rad",
        &m.transmission_error_phase_rad,
        Checker::finite,
    )?;
    let b = &p.bearings;
    c.each(
        "bearings.stiffness_n_per_m",
        &b.stiffness_n_per_m,
        Checker::positive,
    )?;
    c.each(
        "bearings.stiffness_variation",
        &b.stiffness_variation,
        Checker::fraction,
    )?;
    c.each(
        "bearings.stiffness_frequency_rad_s",
        &b.stiffness_frequency_rad_s,
        Checker::non_negative,
    )?;
    c.each(
        "bearings.damping_n_s_per_m",
        &b.damping_n_s_per_m,
        Checker::non_negative,
    )?;
    c.each(
        "bearings.half_clearance_m",
        &b.half_clearance_m,
        Checker::non_negative,
    )?;
    c.positive("box.mass_kg", p.housing.mass_kg)?;
    c.positive("base.mass_kg", p.base.mass_kg)?;
    c.positive(
        "box_base_joint.stiffness_n_per_m",
        p.box_base_joint.stiffness_n_per_m,
    )?;
    c.non_negative(
        "box_base_joint.damping_n_s_per_m",
        p.box_base_joint.damping_n_s_per_m,
    )?;
    c.positive("ground.stiffness_n_per_m", p.ground.stiffness_n_per_m)?;
    c.non_negative("ground.damping_n_s_per_m", p.ground.damping_n_s_per_m)?;
    c.finite("load.input_torque_n_m", p.load.input_torque_n_m)?;
    c.non_negative("load.input_speed_rpm", p.load.input_speed_rpm)?;
    let i = &p.interference;
    c.non_negative("interference.low_amplitude_n", i.low_amplitude_n)?;
    c.non_negative("interference.low_frequency_rad_s", i.low_frequency_rad_s)?;
    c.non_negative("interference.high_amplitude_n", i.high_amplitude_n)?;
    c.non_negative("interference.high_frequency_rad_s", i.high_frequency_rad_s)?;
    Ok(())
}
