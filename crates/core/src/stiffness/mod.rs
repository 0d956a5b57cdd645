//! Mesh stiffness from the teeth and the gear bodies (docs/MODEL.md 13): what the geometry of a
//! design says k_j(t) is, where MODEL.md's law k_m (1 + ε cos ω_e t) gives its first harmonic.
//!
//! - [`tooth`]: one tooth as a cantilever on its fillet foundation: bending, shear and axial
//!   compliances by the potential-energy method (Yang & Lin 1987; Tian 2004), the fillet
//!   foundation of Sainsot, Velex & Duverger (2004), the Hertzian contact;
//! - [`body`]: the web between hub and rim as a plane-stress annulus (torsion and translation),
//!   and what a thinner or softer web adds to a solid steel body;
//! - [`mesh`]: the pairs in contact in parallel along the line of action, the bodies in series,
//!   over one mesh period; its Fourier series and the static transmission error;
//! - [`series`]: a periodic stiffness as a Fourier series relative to its mean, which the model
//!   steps with by phasor recurrence;
//! - [`material`]: elastic constants.
//!
//! [`resolve`] is the one path from a design's parameters to the stiffness the model uses.

pub mod body;
pub mod material;
pub mod mesh;
mod quadrature;
pub mod series;
pub mod tooth;

pub use body::Web;
pub use material::Elastic;
pub use mesh::{Fourier, GearBody, MeshPoint, MeshStiffness, PairCompliance, StageStiffness};
pub use series::{MAX_HARMONICS, StiffnessSeries};
pub use tooth::{ToothBeam, ToothCompliance};

use crate::design::{DesignParams, StiffnessSource};

/// One stage's mesh stiffness as the model steps with it: its mean and its periodic shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageSeries {
    /// Mean mesh stiffness k_mj (N/m).
    pub mean_n_per_m: f64,
    /// k_j / k_mj over the mesh phase.
    pub series: StiffnessSeries,
}

/// Both stages' mesh stiffness as the design's `mesh.stiffness_source` says: the law's k_m and
/// 1 + ε cos ψ, or the computed stiffness's mean and its series of `mesh.stiffness_harmonics`
/// harmonics. It depends on the gears, their bodies and materials only (not on speed, load or
/// interference), so a sweep or a Q map resolves it once for all its runs.
pub fn resolve(params: &DesignParams) -> [StageSeries; 2] {
    let m = &params.mesh;
    match m.stiffness_source {
        StiffnessSource::Law => std::array::from_fn(|j| StageSeries {
            mean_n_per_m: m.stiffness_n_per_m[j],
            series: StiffnessSeries::law(m.stiffness_variation[j]),
        }),
        StiffnessSource::Geometry => {
            let harmonics = m.stiffness_harmonics as usize;
            MeshStiffness::of(params).stages.map(|stage| {
                let f = stage.fourier();
                StageSeries {
                    mean_n_per_m: f.mean_n_per_m,
                    series: f.series(harmonics),
                }
            })
        }
    }
}

#[cfg(test)]
mod tests;
