//! The line of action of a meshing pair: where the drive-side tooth contacts lie, how many pairs
//! share the load, and the back-side line across which the backlash opens.
//!
//! Involute teeth touch only on the common tangent of the two base circles. As the pinion turns
//! by dψ, every contact moves by r_b1 dψ along it, from the point where the wheel's tip circle
//! cuts the line (start of approach) to where the pinion's tip circle cuts it (end of recess).
//! Contacts are one base pitch apart, so one or two pairs carry the load in turn: the
//! time-varying mesh stiffness that MODEL.md writes as its first harmonic k_m (1 + ε cos ω_e t).

use std::f64::consts::PI;

use super::involute::SpurGearProfile;
use super::train::GearTrainDims;

/// The drive-side line of action of one stage, in the plane of the gears.
///
/// Coordinates are (x, z) in the plane of the stage, pinion centre at the origin, wheel centre
/// at (±a, 0) as the layout places it ([`GearTrainDims::wheel_side`]), z up as in
/// the machine of the geometry crate. The pinion turns so that its pitch point moves
/// the way the model's mesh force pushes the wheel ([`GearTrainDims::pitch_point_rise`]), and
/// the line leans accordingly: the contacts travel along it with that vertical sense.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfAction {
    /// Centre distance a (m).
    pub center_distance_m: f64,
    /// Pressure angle α (rad).
    pub pressure_angle_rad: f64,
    /// Base radii of pinion and wheel (m).
    pub base_radius_m: [f64; 2],
    /// Pitch radii of pinion and wheel (m).
    pub pitch_radius_m: [f64; 2],
    /// Pinion tooth count.
    pub pinion_teeth: u32,
    /// Length of approach: pitch point back to the start of contact (m).
    pub approach_m: f64,
    /// Length of recess: pitch point on to the end of contact (m).
    pub recess_m: f64,
    /// Base pitch p_b = π m cos α (m): the spacing of successive contacts.
    pub base_pitch_m: f64,
    /// +1 when the wheel stands along +X from the pinion, -1 along -X.
    pub wheel_side: f64,
    /// +1 when the pinion's pitch point moves up (+z), -1 down.
    pub pitch_point_rise: f64,
}

impl LineOfAction {
    /// The line of action of stage `stage` (0: gears 1-2, 1: gears 3-4).
    pub fn of_stage(dims: &GearTrainDims, stage: usize) -> Self {
        let pinion = SpurGearProfile::from_dims(dims, 2 * stage);
        let wheel = SpurGearProfile::from_dims(dims, 2 * stage + 1);
        let alpha = dims.pressure_angle_deg.to_radians();
        let r = [pinion.pitch_radius_m(), wheel.pitch_radius_m()];
        let rb = [pinion.base_radius_m(), wheel.base_radius_m()];
        let ra = [pinion.tip_radius_m(), wheel.tip_radius_m()];
        let along =
            |i: usize| (ra[i] * ra[i] - rb[i] * rb[i]).sqrt() - r[i] * crate::math::sin(alpha);
        Self {
            center_distance_m: r[0] + r[1],
            pressure_angle_rad: alpha,
            base_radius_m: rb,
            pitch_radius_m: r,
            pinion_teeth: dims.teeth[2 * stage],
            approach_m: along(1),
            recess_m: along(0),
            base_pitch_m: PI * dims.module_m * crate::math::cos(alpha),
            wheel_side: dims.wheel_side(stage),
            pitch_point_rise: dims.pitch_point_rise(stage),
        }
    }

    /// A point given in the canonical frame (wheel along +x, pitch point moving down) in this
    /// stage's plane: the canonical drawing mirrored as the layout and the drive sense ask.
    fn placed(&self, p: [f64; 2]) -> [f64; 2] {
        [self.wheel_side * p[0], -self.pitch_point_rise * p[1]]
    }

    /// Transverse contact ratio ε_α = (approach + recess) / p_b: the mean number of pairs in
    /// contact.
    pub fn contact_ratio(&self) -> f64 {
        (self.approach_m + self.recess_m) / self.base_pitch_m
    }

    /// Unit vector along the line, in the direction contacts travel: (sin α, -cos α) in the
    /// canonical frame, so its vertical part has the sense of the pitch point's motion.
    pub fn direction(&self) -> [f64; 2] {
        self.placed([
            crate::math::sin(self.pressure_angle_rad),
            -crate::math::cos(self.pressure_angle_rad),
        ])
    }

    /// The pitch point (±r1, 0).
    pub fn pitch_point_m(&self) -> [f64; 2] {
        self.placed([self.pitch_radius_m[0], 0.0])
    }

    /// The point at signed distance `s_m` from the pitch point along [`Self::direction`].
    pub fn point_m(&self, s_m: f64) -> [f64; 2] {
        let [ux, uz] = self.direction();
        let [px, pz] = self.pitch_point_m();
        [px + s_m * ux, pz + s_m * uz]
    }

    /// Where the line touches the pinion's and the wheel's base circles: its ends.
    pub fn tangent_points_m(&self) -> [[f64; 2]; 2] {
        let a = self.pressure_angle_rad;
        let (c, s) = (crate::math::cos(a), crate::math::sin(a));
        let [rb1, rb2] = self.base_radius_m;
        [
            self.placed([rb1 * c, rb1 * s]),
            self.placed([self.center_distance_m - rb2 * c, -rb2 * s]),
        ]
    }

    /// The mirrored line through the pitch point on which the back flanks would touch: its two
    /// tangent points. The backlash is the gap measured along it.
    pub fn back_tangent_points_m(&self) -> [[f64; 2]; 2] {
        let a = self.pressure_angle_rad;
        let (c, s) = (crate::math::cos(a), crate::math::sin(a));
        let [rb1, rb2] = self.base_radius_m;
        [
            self.placed([rb1 * c, -rb1 * s]),
            self.placed([self.center_distance_m - rb2 * c, rb2 * s]),
        ]
    }

    /// Signed positions (m from the pitch point) of the drive-side contacts when the pinion has
    /// turned by `pinion_angle_rad` from the drawn position (tooth 0 centred on +X).
    ///
    /// A drive flank passes the pitch point when its pitch-circle point does; tooth 0's leading
    /// flank is π/(2 Z1) ahead of its centre line, and flank k is k pitches behind it.
    pub fn contacts_m(&self, pinion_angle_rad: f64) -> Vec<f64> {
        let rb1 = self.base_radius_m[0];
        let pitch_angle = 2.0 * PI / f64::from(self.pinion_teeth);
        let lead = pinion_angle_rad + PI / (2.0 * f64::from(self.pinion_teeth));
        // The flank nearest ahead of the end of recess, then every base pitch behind it.
        let s_lead = rb1 * lead;
        let p = self.base_pitch_m; // = rb1 * pitch_angle
        debug_assert!((p - rb1 * pitch_angle).abs() < 1e-12);
        let k_first = ((s_lead - self.recess_m) / p).ceil();
        let mut s = s_lead - k_first * p;
        let mut out = Vec::with_capacity(3);
        while s >= -self.approach_m {
            out.push(s);
            s -= p;
        }
        out
    }

    /// The pinion angle (rad) at which the double-contact interval is centred, modulo one pitch:
    /// the leading contact is then (ε - 1) p_b / 2 short of the end of recess.
    pub fn double_contact_centre_angle_rad(&self) -> f64 {
        let s = self.recess_m - 0.5 * (self.contact_ratio() - 1.0) * self.base_pitch_m;
        s / self.base_radius_m[0] - PI / (2.0 * f64::from(self.pinion_teeth))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's gear train, as the built-in designs give it.
    fn paper() -> GearTrainDims {
        crate::design::Design::builtin("ordinary")
            .expect("the built-in designs load")
            .gear_train_dims()
    }

    #[test]
    fn stage_one_contact_ratio_matches_the_hand_calculation() {
        // Z = 17/105, m = 2.5 mm, 20°: approach = sqrt(133.75² - 123.334²) - 131.25 sin 20°
        // = 6.8556 mm, recess = sqrt(23.75² - 19.969²) - 21.25 sin 20° = 5.5899 mm,
        // p_b = π 2.5 cos 20° = 7.3803 mm, ε = 1.6863.
        let l = LineOfAction::of_stage(&paper(), 0);
        assert!((l.approach_m - 6.8556e-3).abs() < 2e-7, "{}", l.approach_m);
        assert!((l.recess_m - 5.5899e-3).abs() < 2e-7, "{}", l.recess_m);
        assert!((l.base_pitch_m - 7.3803e-3).abs() < 2e-7);
        assert!((l.contact_ratio() - 1.6863).abs() < 1e-4);
    }

    #[test]
    fn the_pitch_point_lies_on_the_line_between_the_tangent_points() {
        let l = LineOfAction::of_stage(&paper(), 1);
        let [t1, t2] = l.tangent_points_m();
        let u = l.direction();
        let along = (t2[0] - t1[0]) * u[0] + (t2[1] - t1[1]) * u[1];
        let len = ((t2[0] - t1[0]).powi(2) + (t2[1] - t1[1]).powi(2)).sqrt();
        assert!(
            (along - len).abs() < 1e-12,
            "T1 -> T2 runs along the direction"
        );
        let p = l.pitch_point_m();
        let cross = (p[0] - t1[0]) * u[1] - (p[1] - t1[1]) * u[0];
        assert!(cross.abs() < 1e-12);
        // The tangent points are one base radius from each centre.
        assert!(((t1[0].powi(2) + t1[1].powi(2)).sqrt() - l.base_radius_m[0]).abs() < 1e-12);
    }

    #[test]
    fn one_or_two_pairs_share_the_load_for_fractions_set_by_the_contact_ratio() {
        let l = LineOfAction::of_stage(&paper(), 0);
        let pitch = 2.0 * PI / f64::from(l.pinion_teeth);
        let n = 10_000;
        let mut double = 0;
        for i in 0..n {
            let c = l.contacts_m(pitch * (i as f64 + 0.5) / n as f64);
            assert!(c.len() == 1 || c.len() == 2, "{c:?}");
            assert!(c.iter().all(|s| *s <= l.recess_m && *s >= -l.approach_m));
            double += usize::from(c.len() == 2);
        }
        let fraction = double as f64 / n as f64;
        assert!(
            (fraction - (l.contact_ratio() - 1.0)).abs() < 1e-3,
            "{fraction}"
        );
        // At the centre angle, two pairs are in contact, half an interval from either edge.
        let c = l.contacts_m(l.double_contact_centre_angle_rad());
        assert_eq!(c.len(), 2);
        let margin = 0.5 * (l.contact_ratio() - 1.0) * l.base_pitch_m;
        assert!((c[0] - (l.recess_m - margin)).abs() < 1e-12);
    }
}
