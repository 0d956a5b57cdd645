//! Isotropic elastic constants of a part.

/// Young's modulus and Poisson ratio of an isotropic (or, for the braided web, in-plane
/// quasi-isotropic) material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Young's modulus E (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson ratio ν.
    pub poisson_ratio: f64,
}

impl Elastic {
    /// ISO 6336-1's reference steel: E = 206 GPa, ν = 0.3.
    pub const ISO_STEEL: Elastic = Elastic {
        youngs_modulus_pa: 206.0e9,
        poisson_ratio: 0.3,
    };

    /// The shear modulus G = E / (2 (1 + ν)) (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}
