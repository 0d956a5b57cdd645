//! The gear body behind the teeth: the web between the hub and the rim as a plane-stress
//! annulus, and what it adds to the mesh compliance when it is thinner or softer than a solid
//! steel body.
//!
//! The mesh force F acts along the line of action, at r_b from the gear's axis: on the rim it is
//! a torque F r_b and a force F through the axis. With the hub held (it sits on the shaft, whose
//! motion is the model's) and the rim moving as a rigid ring on the web's outer edge, the web
//! answers with two modes of a plane-stress annulus a ≤ r ≤ b of thickness t:
//!
//! - torsion (n = 0): the rim turns by F r_b (1/a² − 1/b²) / (4 π G t), exact;
//! - translation (n = 1): the rim displaced rigidly by U, the hub fixed; the Navier equations
//!   with u_r = U(r) cos θ, u_θ = V(r) sin θ have the four-constant general solution used below
//!   (dilatation c1 r + c2 / r, rotation γ (c1 r − c2 / r), γ = 1/(1 − ν), and the irrotational
//!   translation and r⁻² terms), fitted to u = 0 at r = a and u = U e_x at r = b; the force is
//!   F_x = π r t (S(r) − T(r)), the same at every r (equilibrium, tested).
//!
//! Along the line of action the web adds c_web = r_b² (1/a² − 1/b²)/(4 π G t) + 1/k_n1.
//!
//! What a web adds is counted against a solid steel web of the full face width between the same
//! radii: its compliance less that one's. That is a convention, ISO 6336-1's: the mesh stiffness
//! of solid gears (c', c_γα, the paper's k_m) leaves out the twist and shift of the gear body
//! between hub and rim (for the ordinary wheel 2.09e-9 m/N along the line of action, which would
//! take 41 % off stage 1), and the tooth-only stiffness here follows it (the fillet foundation
//! at h_f = 1.4 holds the rim, not the body: see [`super::tooth::FOUNDATION_BORE_RATIO`]). A
//! thinner or softer web adds what it yields beyond the solid body, as ISO's C_R scales c' for a
//! webbed blank; a web stiffer than solid steel would subtract. The solid body's own flexibility
//! belongs to the gear as a rotor, which the lumped model takes as rigid. The rim's own bending
//! is not modelled: with a web as wide as the face (every built-in design) ISO 6336-1's C_R is 1
//! whatever the rim, and for narrower webs the annulus gives C_R's trend (a thinner rim leaves a
//! wider, so more compliant, web; see the tests).
//!
//! The series connection puts the web between the mesh and the whole gear's inertia: the rim's
//! own inertia, outboard of the web, is lumped with the hub's (the model has one rotation per
//! gear). docs/MODEL.md 13 says what that means for the composite wheel.

use super::material::Elastic;

/// The web of one gear: an annulus from the hub's outer radius to the rim's inner radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Web {
    /// Hub outer radius a, where the web is held (m).
    pub inner_radius_m: f64,
    /// Rim inner radius b, where the mesh load enters (m).
    pub outer_radius_m: f64,
    /// Axial thickness t (m).
    pub thickness_m: f64,
    /// The web's material (in-plane constants).
    pub material: Elastic,
}

impl Web {
    /// Torsional compliance along the line of action at base radius r_b (m/N):
    /// r_b² (1/a² − 1/b²) / (4 π G t).
    pub fn torsion_m_per_n(&self, base_radius_m: f64) -> f64 {
        let (a, b) = (self.inner_radius_m, self.outer_radius_m);
        base_radius_m * base_radius_m * (1.0 / (a * a) - 1.0 / (b * b))
            / (4.0 * std::f64::consts::PI * self.material.shear_modulus_pa() * self.thickness_m)
    }

    /// Translational stiffness of the rim on the web, hub held (N/m).
    pub fn translation_stiffness_n_per_m(&self) -> f64 {
        self.translation_force_at(self.outer_radius_m)
    }

    /// Compliance along the line of action (m/N): torsion plus translation.
    pub fn compliance_m_per_n(&self, base_radius_m: f64) -> f64 {
        self.torsion_m_per_n(base_radius_m) + 1.0 / self.translation_stiffness_n_per_m()
    }

    /// The n = 1 solution for a unit rim displacement: the constants (c1, c2, t, d).
    fn translation_constants(&self) -> [f64; 4] {
        let (a, b) = (self.inner_radius_m, self.outer_radius_m);
        let rows = [
            basis(self.gamma(), a, false),
            basis(self.gamma(), a, true),
            basis(self.gamma(), b, false),
            basis(self.gamma(), b, true),
        ];
        solve4(rows, [0.0, 0.0, 1.0, -1.0])
    }

    fn gamma(&self) -> f64 {
        1.0 / (1.0 - self.material.poisson_ratio)
    }

    /// The x force (N) the web carries across the circle of radius `r` for a unit rim
    /// displacement: π r t (S(r) − T(r)), with σ_rr = S cos θ, σ_rθ = T sin θ.
    pub(crate) fn translation_force_at(&self, r: f64) -> f64 {
        let k = self.translation_constants();
        let e = self.material.youngs_modulus_pa;
        let nu = self.material.poisson_ratio;
        let mu = e / (2.0 * (1.0 + nu));
        let lam = e * nu / (1.0 - nu * nu); // plane stress λ*
        let g = self.gamma();
        let dot = |row: [f64; 4]| row.iter().zip(k).map(|(a, b)| a * b).sum::<f64>();
        let (u, v) = (dot(basis(g, r, false)), dot(basis(g, r, true)));
        let (du, dv) = (dot(basis_rate(g, r, false)), dot(basis_rate(g, r, true)));
        let s = (lam + 2.0 * mu) * du + lam * (u + v) / r;
        let t = mu * (dv - (u + v) / r);
        std::f64::consts::PI * r * self.thickness_m * (s - t)
    }
}

/// U(r) (or V(r) with `tangential`) of the four n = 1 solutions, constants (c1, c2, t, d):
/// U = c1 (3 − 2γ)/8 r² + c2 (1 + 2γ)/2 ln r + t − d/r²,
/// V = c1 (6γ − 1)/8 r² − c2 (1 + 2γ)/2 ln r + c2 (1 − 2γ)/2 − t − d/r².
fn basis(g: f64, r: f64, tangential: bool) -> [f64; 4] {
    let ln = crate::math::ln(r);
    if tangential {
        [
            (6.0 * g - 1.0) / 8.0 * r * r,
            -(1.0 + 2.0 * g) / 2.0 * ln + (1.0 - 2.0 * g) / 2.0,
            -1.0,
            -1.0 / (r * r),
        ]
    } else {
        [
            (3.0 - 2.0 * g) / 8.0 * r * r,
            (1.0 + 2.0 * g) / 2.0 * ln,
            1.0,
            -1.0 / (r * r),
        ]
    }
}

/// d/dr of [`basis`].
fn basis_rate(g: f64, r: f64, tangential: bool) -> [f64; 4] {
    if tangential {
        [
            (6.0 * g - 1.0) / 4.0 * r,
            -(1.0 + 2.0 * g) / (2.0 * r),
            0.0,
            2.0 / (r * r * r),
        ]
    } else {
        [
            (3.0 - 2.0 * g) / 4.0 * r,
            (1.0 + 2.0 * g) / (2.0 * r),
            0.0,
            2.0 / (r * r * r),
        ]
    }
}

/// Solves the 4×4 system of the boundary conditions (LU with partial pivoting); NaN for a
/// degenerate annulus (a = b), which a checked design cannot have.
fn solve4(a: [[f64; 4]; 4], b: [f64; 4]) -> [f64; 4] {
    let m = nalgebra::Matrix4::from_fn(|r, c| a[r][c]);
    m.lu()
        .solve(&nalgebra::Vector4::from(b))
        .map_or([f64::NAN; 4], |x| [x[0], x[1], x[2], x[3]])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel_web(a: f64, b: f64, t: f64) -> Web {
        Web {
            inner_radius_m: a,
            outer_radius_m: b,
            thickness_m: t,
            material: Elastic::ISO_STEEL,
        }
    }

    #[test]
    fn the_translation_solution_satisfies_its_boundary_conditions_and_equilibrium() {
        let w = steel_web(0.0128, 0.0175, 0.015);
        let k = w.translation_constants();
        let g = w.gamma();
        let at = |r: f64, t: bool| {
            basis(g, r, t)
                .iter()
                .zip(k)
                .map(|(a, b)| a * b)
                .sum::<f64>()
        };
        assert!(at(0.0128, false).abs() < 1e-12 && at(0.0128, true).abs() < 1e-12);
        assert!((at(0.0175, false) - 1.0).abs() < 1e-12);
        assert!((at(0.0175, true) + 1.0).abs() < 1e-12);
        // The web carries the same force across every circle: nothing is lost between hub and
        // rim, which a wrong particular solution would break.
        let f_b = w.translation_force_at(0.0175);
        for r in [0.0128, 0.014, 0.016] {
            let f = w.translation_force_at(r);
            assert!((f / f_b - 1.0).abs() < 1e-9, "{f} at {r} against {f_b}");
        }
    }

    #[test]
    fn a_thin_web_translates_as_a_ring_stretched_radially_and_sheared_tangentially() {
        // Width w << radius: at angle θ the ring is stretched by U cos θ over w (stiffness
        // E t / ((1 − ν²) w) per length, no hoop strain) and sheared by U sin θ (G t / w), so
        // k = π a t (E / (1 − ν²) + G) / w.
        let (a, w, t) = (0.1, 0.0005, 0.01);
        let web = steel_web(a, a + w, t);
        let m = Elastic::ISO_STEEL;
        let e_prime = m.youngs_modulus_pa / (1.0 - m.poisson_ratio.powi(2));
        let expected =
            std::f64::consts::PI * (a + w / 2.0) * t * (e_prime + m.shear_modulus_pa()) / w;
        let k = web.translation_stiffness_n_per_m();
        assert!((k / expected - 1.0).abs() < 2e-3, "{k} against {expected}");
    }

    #[test]
    fn torsion_and_translation_scale_as_one_over_g_t() {
        let w = steel_web(0.0128, 0.0175, 0.015);
        let half = Web {
            thickness_m: 0.0075,
            ..w
        };
        let soft = Web {
            material: Elastic {
                youngs_modulus_pa: 45e9,
                poisson_ratio: 0.3,
            },
            ..w
        };
        let rb = 0.02;
        assert!((half.compliance_m_per_n(rb) / w.compliance_m_per_n(rb) - 2.0).abs() < 1e-12);
        assert!(
            (soft.compliance_m_per_n(rb) / w.compliance_m_per_n(rb) - 206.0 / 45.0).abs() < 1e-9
        );
    }
}
