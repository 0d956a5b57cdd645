//! The physical equations of motion of MODEL.md section 3 in SI units and seconds, used to
//! cross-check the reduced form (tests) and for the linearised matrices.
//!
//! Flexible, 16 states: `[θ1, θ2, θ4, x1, x2, x4, x5, x6]` then their time derivatives.
//! Rigid, 14 states: the same without x6.

use super::Physical;
use super::element::dead_zone;
use crate::design::Joint;
use crate::solver::OdeSystem;

/// The physical model as an ODE system in seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalForm {
    /// The parameters.
    pub p: Physical,
}

/// The forces of every element at one instant (N), from the physical state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalForces {
    /// Mesh forces F_m1, F_m2.
    pub mesh_n: [f64; 2],
    /// Bearing forces F1, F2, F3 (shafts 1, 2, 4 on the box).
    pub bearing_n: [f64; 3],
    /// Box-base joint force F56 (0 for the rigid joint).
    pub joint_n: f64,
    /// Ground force F_n.
    pub ground_n: f64,
}

impl PhysicalForm {
    /// Positions and velocities (θ1, θ2, θ4, x1, x2, x4, x5, x6) from a state with either joint.
    fn unpack(&self, y: &[f64]) -> ([f64; 8], [f64; 8]) {
        match self.p.joint {
            Joint::Flexible => (
                std::array::from_fn(|i| y[i]),
                std::array::from_fn(|i| y[8 + i]),
            ),
            Joint::Rigid => {
                let q: [f64; 8] = std::array::from_fn(|i| y[i.min(6)]);
                let v: [f64; 8] = std::array::from_fn(|i| y[7 + i.min(6)]);
                (q, v)
            }
        }
    }

    /// The element forces at time t (s).
    pub fn forces(&self, t: f64, y: &[f64]) -> PhysicalForces {
        let p = &self.p;
        let (q, v) = self.unpack(y);
        let [th1, th2, th4, x1, x2, x4, x5, x6] = q;
        let [w1, w2, w4, u1, u2, u4, u5, u6] = v;
        let [r1, r2, r3, r4] = p.pitch_radius_m;
        let s = p.stage2_sign();
        let mesh = |j: usize, geo: f64, geo_rate: f64| {
            let w = p.mesh_frequency_rad_s[j];
            let ph = w * t + p.transmission_error_phase_rad[j];
            let e = p.transmission_error_m[j] * crate::math::cos(ph);
            let e_rate = -p.transmission_error_m[j] * w * crate::math::sin(ph);
            let k = p.mesh_stiffness_n_per_m[j] * p.mesh_stiffness_series[j].factor_at(w * t);
            k * dead_zone(geo - e, p.half_backlash_m[j])
                + p.mesh_damping_n_s_per_m[j] * (geo_rate - e_rate)
        };
        let fm1 = mesh(
            0,
            r1 * th1 - r2 * th2 + x1 - x2,
            r1 * w1 - r2 * w2 + u1 - u2,
        );
        let fm2 = mesh(
            1,
            r3 * th2 - r4 * th4 + s * (x2 - x4),
            r3 * w2 - r4 * w4 + s * (u2 - u4),
        );
        let bearing = |i: usize, rel: f64, rel_rate: f64| {
            let k = p.bearing_stiffness_n_per_m[i]
                * (1.0
                    + p.bearing_stiffness_variation[i]
                        * crate::math::cos(p.bearing_frequency_rad_s[i] * t));
            k * dead_zone(rel, p.bearing_half_clearance_m[i])
                + p.bearing_damping_n_s_per_m[i] * rel_rate
        };
        let fb = [
            bearing(0, x1 - x5, u1 - u5),
            bearing(1, x2 - x5, u2 - u5),
            bearing(2, x4 - x5, u4 - u5),
        ];
        let (joint_n, ground_n) = match p.joint {
            Joint::Flexible => (
                p.joint_stiffness_n_per_m * (x5 - x6) + p.joint_damping_n_s_per_m * (u5 - u6),
                p.ground_stiffness_n_per_m * x6 + p.ground_damping_n_s_per_m * u6,
            ),
            Joint::Rigid => (
                0.0,
                p.ground_stiffness_n_per_m * x5 + p.ground_damping_n_s_per_m * u5,
            ),
        };
        PhysicalForces {
            mesh_n: [fm1, fm2],
            bearing_n: fb,
            joint_n,
            ground_n,
        }
    }

    /// The accelerations (θ̈1, θ̈2, θ̈4, ẍ1, ẍ2, ẍ4, ẍ5, ẍ6) at time t.
    pub fn accelerations(&self, t: f64, y: &[f64]) -> [f64; 8] {
        let p = &self.p;
        let f = self.forces(t, y);
        let [r1, r2, r3, r4] = p.pitch_radius_m;
        let [i1, i23, i4] = p.rotor_inertia_kg_m2();
        let [m1, m23, m4] = p.body_mass_kg();
        let g = p.gravity_m_per_s2;
        let [fm1, fm2] = f.mesh_n;
        // Stage 2 pushes shaft 4 with s F_m2 and shaft 2 back with -s F_m2 (MODEL.md 3).
        let fm2_on_4 = p.stage2_sign() * fm2;
        let [f1, f2, f3] = f.bearing_n;
        let f_int = p.interference_n[0] * crate::math::cos(p.interference_rad_s[0] * t)
            + p.interference_n[1] * crate::math::cos(p.interference_rad_s[1] * t);
        let a_box = match p.joint {
            Joint::Flexible => (f1 + f2 + f3 - f.joint_n + f_int) / p.box_mass_kg - g,
            Joint::Rigid => {
                (f1 + f2 + f3 - f.ground_n + f_int) / (p.box_mass_kg + p.base_mass_kg) - g
            }
        };
        let a_base = match p.joint {
            Joint::Flexible => (f.joint_n - f.ground_n) / p.base_mass_kg - g,
            Joint::Rigid => a_box,
        };
        [
            (p.input_torque_n_m - r1 * fm1) / i1,
            (r2 * fm1 - r3 * fm2) / i23,
            (r4 * fm2 - p.output_torque_n_m) / i4,
            (-fm1 - f1) / m1 - g,
            (fm1 - fm2_on_4 - f2) / m23 - g,
            (fm2_on_4 - f3) / m4 - g,
            a_box,
            a_base,
        ]
    }

    fn rhs_into<const N: usize>(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        let a = self.accelerations(t, y);
        let half = N / 2;
        std::array::from_fn(|i| if i < half { y[half + i] } else { a[i - half] })
    }
}

impl OdeSystem<16> for PhysicalForm {
    crate::time_stages!();

    fn rhs(&self, t: &f64, y: &[f64; 16]) -> [f64; 16] {
        self.rhs_into(*t, y)
    }
}

impl OdeSystem<14> for PhysicalForm {
    crate::time_stages!();

    fn rhs(&self, t: &f64, y: &[f64; 14]) -> [f64; 14] {
        self.rhs_into(*t, y)
    }
}
