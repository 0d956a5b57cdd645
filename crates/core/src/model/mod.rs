//! The lumped model of the two-stage reducer in its box and base (MODEL.md sections 1-5).
//!
//! [`Physical`] holds the SI parameters, [`Dimensionless`] the coefficients of the reduced
//! form, [`Reduced`] (with the [`FlexibleJoint`] or the [`RigidJoint`]) is the solver's ODE system, and
//! [`PhysicalForm`] is the 8-DOF form used to cross-check them.

mod batch;
mod coefficients;
mod element;
mod excitation;
mod fma;
mod initial;
mod linear;
mod masses;
mod pair;
mod physical_form;
mod reduced;
mod response;
mod state;

pub use batch::Batch;
pub use coefficients::{
    Dimensionless, FALLBACK_LENGTH_SCALE_M, LumpedMasses, Physical, STANDARD_GRAVITY_M_PER_S2,
};
pub use element::{Contact, dead_zone};
pub use excitation::{Excitation, PhasorSweep, SpeedRamp, Stage};
pub use fma::StepPath;
pub use initial::{InitialCondition, StaticEquilibrium};
pub use linear::{COORDINATE_NAMES, LinearSystem, Mode, natural_frequencies_rad_s};
pub use masses::{FileMasses, MassError, MassResolver};
pub use physical_form::{PhysicalForces, PhysicalForm};
pub use reduced::{FlexibleJoint, Reduced, ReducedFlexible, ReducedRigid, RigidJoint};
pub use response::{ELEMENT_NAMES, Response};
pub use state::{Dof, ReducedState};

use crate::design::{Design, DesignParams, Joint};

/// One design's model with a chosen joint: physical parameters and reduced coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// SI parameters.
    pub physical: Physical,
    /// Dimensionless coefficients.
    pub dimless: Dimensionless,
    excitation: Excitation,
}

impl Model {
    /// The model of a checked design with `joint`, its masses from `masses` (the design file's
    /// or its parts', as its `mass_source` says): the one path from a design to a model.
    pub fn of(design: &Design, joint: Joint, masses: &dyn MassResolver) -> Result<Self, MassError> {
        Ok(Self::new(
            design.params(),
            joint,
            Some(masses.resolve(design)?),
        ))
    }

    /// The model of parameters built in code with the given joint and the bodies' `masses`;
    /// `None` takes the parameters' own ([`LumpedMasses::from_file`], whatever `mass_source`
    /// says). Programs that start from a design use [`Model::of`].
    pub fn new(params: &DesignParams, joint: Joint, masses: Option<LumpedMasses>) -> Self {
        Self::with_mesh_stiffness(params, joint, masses, crate::stiffness::resolve(params))
    }

    /// As [`Model::new`] with the mesh stiffness already resolved
    /// ([`crate::stiffness::resolve`] of parameters with the same gears): a sweep or a Q map
    /// computes it once for all its runs.
    pub fn with_mesh_stiffness(
        params: &DesignParams,
        joint: Joint,
        masses: Option<LumpedMasses>,
        mesh: [crate::stiffness::StageSeries; 2],
    ) -> Self {
        let masses = masses.unwrap_or_else(|| LumpedMasses::from_file(params));
        let physical = Physical::with_mesh_stiffness(params, joint, &masses, mesh);
        let dimless = Dimensionless::new(&physical);
        Self {
            excitation: Excitation::new(&dimless),
            physical,
            dimless,
        }
    }

    /// The joint in use.
    pub fn joint(&self) -> Joint {
        self.physical.joint
    }

    /// The time-varying terms.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// This model with its meshes' phases counted from `tau0` (see
    /// [`Excitation::with_mesh_phase_origin`]): how a speed sweep carries time on from speed to
    /// speed.
    pub fn with_mesh_phase_origin(mut self, tau0: f64) -> Self {
        self.excitation = self.excitation.with_mesh_phase_origin(tau0);
        self
    }

    /// This model with its speed following `ramp` (a run-up): see [`SpeedRamp`].
    pub fn with_speed_ramp(mut self, ramp: SpeedRamp) -> Self {
        self.excitation = self.excitation.with_speed_ramp(ramp);
        self
    }

    /// The flexible-joint ODE system.
    pub fn flexible(&self) -> ReducedFlexible {
        ReducedFlexible::new(&self.physical).with_excitation(self.excitation.clone())
    }

    /// The rigid-joint ODE system.
    pub fn rigid(&self) -> ReducedRigid {
        ReducedRigid::new(&self.physical).with_excitation(self.excitation.clone())
    }
}
