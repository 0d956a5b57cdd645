//! Physical ranges of every parameter; the first violation is reported with its key.

use super::{DesignError, DesignParams};

struct Checker<'a> {
    origin: &'a str,
}

impl Checker<'_> {
    fn fail(&self, key: &str, value: f64, rule: &str) -> DesignError {
        DesignError::OutOfRange {
            origin: self.origin.to_string(),
            key: key.to_string(),
            value: format!("{value}"),
            rule: rule.to_string(),
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "must be a finite number > 0"))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "must be a finite number >= 0"))
        }
    }

    fn finite(&self, key: &str, v: f64) -> Result<(), DesignError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.fail(key, v, "must be a finite number"))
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
