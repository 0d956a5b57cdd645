//! Linearised mass, damping and stiffness matrices (all gaps closed, ε = 0) and the natural
//! frequencies and mode shapes of the physical model (MODEL.md 8 and 9.2).

use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

use crate::design::Joint;
use crate::model::Physical;

/// Names of the physical coordinates, in matrix order (x6 is absent for the rigid joint).
pub const COORDINATE_NAMES: [&str; 8] =
    ["theta1", "theta2", "theta4", "x1", "x2", "x4", "x5", "x6"];

/// A spring-damper element: its deflection as (coordinate, coefficient) pairs, k, c.
type Element = (Vec<(usize, f64)>, f64, f64);

/// The linearised system M q̈ + C q̇ + K q = F of the physical coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// Mass matrix (diagonal: I1, I2 + I3, I4, m1, m2 + m3, m4, m5, m6 or m5 + m6).
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
}

/// One undamped mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Natural frequency (rad/s); 0 for the rigid-body rotation.
    pub omega_rad_s: f64,
    /// Mode shape in physical coordinates, mass-normalised (φᵀ M φ = 1).
    pub shape: DVector<f64>,
}

impl LinearSystem {
    /// The linearisation of a physical model with its joint, at the mean stiffnesses.
    pub fn new(p: &Physical) -> Self {
        Self::with_stiffness_factors(p, [1.0; 2], [1.0; 3])
    }

    /// The linearisation with every time-varying stiffness at its peak, k_m (1 + ε) for the
    /// meshes' law (the series' maximum for a computed stiffness) and k_i5m (1 + ε_i5) for the
    /// bearings: the stiffest the system gets, which sets
    /// RK4's stability limit (MODEL.md 6: a limit taken at the mean admits unstable steps for
    /// ε ≥ 0.5).
    pub fn at_peak_stiffness(p: &Physical) -> Self {
        Self::with_stiffness_factors(
            p,
            p.mesh_stiffness_series.map(|s| s.peak_factor()),
            p.bearing_stiffness_variation.map(|e| 1.0 + e),
        )
    }

    /// The eigenvalues λ (1/s) of the damped first-order system ż = A z with
    /// A = [[0, I], [−M⁻¹K, −M⁻¹C]]: ±iω for an undamped mode, −ζω ± iω√(1 − ζ²) for a damped
    /// one, real and negative for an overdamped one; two zeros for the rigid-body rotation.
    pub fn damped_eigenvalues(&self) -> Vec<Complex<f64>> {
        let n = self.mass.nrows();
        let a = DMatrix::from_fn(2 * n, 2 * n, |r, c| match (r < n, c < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(c - n == r)),
            (false, true) => -self.stiffness[(r - n, c)] / self.mass[(r - n, r - n)],
            (false, false) => -self.damping[(r - n, c - n)] / self.mass[(r - n, r - n)],
        });
        a.complex_eigenvalues().iter().copied().collect()
    }

    fn with_stiffness_factors(p: &Physical, mesh: [f64; 2], bearing: [f64; 3]) -> Self {
        let n = match p.joint {
            Joint::Flexible => 8,
            Joint::Rigid => 7,
        };
        let (x5, x6) = (6, if n == 8 { Some(7) } else { None });
        let deflection = p.mesh_deflection_coefficients();
        let mut elements: Vec<Element> = (0..2)
            .map(|j| {
                (
                    deflection[j].to_vec(),
                    p.mesh_stiffness_n_per_m[j] * mesh[j],
                    p.mesh_damping_n_s_per_m[j],
                )
            })
            .collect();
        for (i, shaft) in [3usize, 4, 5].into_iter().enumerate() {
            elements.push((
                vec![(shaft, 1.0), (x5, -1.0)],
                p.bearing_stiffness_n_per_m[i] * bearing[i],
                p.bearing_damping_n_s_per_m[i],
            ));
        }
        let ground_dof = match x6 {
            Some(x6) => {
                elements.push((
                    vec![(x5, 1.0), (x6, -1.0)],
                    p.joint_stiffness_n_per_m,
                    p.joint_damping_n_s_per_m,
                ));
                x6
            }
            None => x5,
        };
        elements.push((
            vec![(ground_dof, 1.0)],
            p.ground_stiffness_n_per_m,
            p.ground_damping_n_s_per_m,
        ));
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        for (v, k, c) in &elements {
            for &(i, a) in v {
                for &(j, b) in v {
                    stiffness[(i, j)] += k * a * b;
                    damping[(i, j)] += c * a * b;
                }
            }
        }
        let [i1, i23, i4] = p.rotor_inertia_kg_m2();
        let [m1, m23, m4] = p.body_mass_kg();
        let mut diag = vec![i1, i23, i4, m1, m23, m4];
        match p.joint {
            Joint::Flexible => diag.extend([p.box_mass_kg, p.base_mass_kg]),
            Joint::Rigid => diag.push(p.box_mass_kg + p.base_mass_kg),
        }
        Self {
            mass: DMatrix::from_diagonal(&DVector::from_vec(diag)),
            damping,
            stiffness,
        }
    }

    /// The undamped modes, sorted by frequency (the first is the rigid-body rotation).
    pub fn modes(&self) -> Vec<Mode> {
        let n = self.mass.nrows();
        let inv_sqrt_m: Vec<f64> = (0..n).map(|i| 1.0 / self.mass[(i, i)].sqrt()).collect();
        let a = DMatrix::from_fn(n, n, |i, j| {
            inv_sqrt_m[i] * self.stiffness[(i, j)] * inv_sqrt_m[j]
        });
        let eig = SymmetricEigen::new(a);
        let mut modes: Vec<Mode> = (0..n)
            .map(|k| {
                let lambda = eig.eigenvalues[k].max(0.0);
                let shape = DVector::from_fn(n, |i, _| eig.eigenvectors[(i, k)] * inv_sqrt_m[i]);
                Mode {
                    omega_rad_s: lambda.sqrt(),
                    shape,
                }
            })
            .collect();
        modes.sort_by(|a, b| a.omega_rad_s.total_cmp(&b.omega_rad_s));
        modes
    }
}

/// The natural frequencies (rad/s) of a physical model, ascending.
pub fn natural_frequencies_rad_s(p: &Physical) -> Vec<f64> {
    LinearSystem::new(p)
        .modes()
        .into_iter()
        .map(|m| m.omega_rad_s)
        .collect()
}
