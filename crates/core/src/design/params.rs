//! The parameters of one design, exactly as a design file writes them (SI units in every key).

use serde::{Deserialize, Serialize};

pub use crate::gear_geometry::GearTrain;

/// The box-base joint of MODEL.md section 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Joint {
    /// Spring k56 and damper c56 between box and base (14 states).
    Flexible,
    /// Box and base move as one body of mass m5 + m6 (12 states).
    Rigid,
}

impl Joint {
    /// The name used in design files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Joint::Flexible => "flexible",
            Joint::Rigid => "rigid",
        }
    }
}

impl std::fmt::Display for Joint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Joint {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "flexible" => Ok(Joint::Flexible),
            "rigid" => Ok(Joint::Rigid),
            other => Err(format!(
                "unknown joint `{other}`: use `flexible` or `rigid`"
            )),
        }
    }
}

/// Where the model takes the gear masses and inertias from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum MassSource {
    /// The `mass_kg` (and optional `polar_inertia_kg_m2`) of the design file.
    #[default]
    File,
    /// The mass properties of the 3D meshes (`geometry` table) and their densities.
    Geometry,
}

/// Where the model takes the periodic mesh stiffness of both stages from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessSource {
    /// The one-harmonic law k_m (1 + ε cos ω_e t) with `mesh.stiffness_n_per_m` and
    /// `mesh.stiffness_variation` (MODEL.md 2).
    #[default]
    Law,
    /// The stiffness the teeth and gear bodies of the `geometry` table have (potential-energy
    /// method, fillet foundation and web; docs/MODEL.md 13), as a Fourier series of
    /// `mesh.stiffness_harmonics` harmonics. `stiffness_n_per_m` and `stiffness_variation` then
    /// only describe the law it is compared with.
    Geometry,
}

impl StiffnessSource {
    /// The name used in design files.
    pub fn as_str(self) -> &'static str {
        match self {
            StiffnessSource::Law => "law",
            StiffnessSource::Geometry => "geometry",
        }
    }
}

/// The default number of harmonics of a computed mesh stiffness (docs/MODEL.md 13): the
/// stiffness jumps twice a period, and the peak mesh force converges as about 1/H with the
/// harmonics; at 32 the dynamic factor of the built-in designs is within 2 % of its value at 64,
/// the amplitudes within 0.1 %.
pub const DEFAULT_STIFFNESS_HARMONICS: u32 = 32;

/// The most harmonics a computed mesh stiffness may use.
pub const MAX_STIFFNESS_HARMONICS: u32 = 64;

fn default_stiffness_harmonics() -> u32 {
    DEFAULT_STIFFNESS_HARMONICS
}

/// One design: a complete parameter set of MODEL.md section 7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignParams {
    /// Short name, used as the entity root in recordings (letters, digits, `-`, `_`).
    pub name: String,
    /// One line saying what the design is.
    pub description: String,
    /// The default box-base joint of this design.
    pub joint: Joint,
    /// The layout of the gear train (in-line or reverted), which sets stage 2's signs.
    pub gear_train: GearTrain,
    /// Where the gear masses come from (default `file`).
    #[serde(default)]
    pub mass_source: MassSource,
    /// The four gears.
    pub gears: Gears,
    /// The two gear meshes (stage 1: gears 1-2, stage 2: gears 3-4).
    pub mesh: Meshes,
    /// The bearings of shafts 1, 2 and 4 in the box.
    pub bearings: Bearings,
    /// The box (housing).
    #[serde(rename = "box")]
    pub housing: PointMass,
    /// The base under the box.
    pub base: PointMass,
    /// The box-base joint (used when `joint = "flexible"`).
    pub box_base_joint: SpringDamper,
    /// The base's support on the ground.
    pub ground: SpringDamper,
    /// Input torque, speed and gravity.
    pub load: Load,
    /// Interference forces on the box (off by default).
    pub interference: Interference,
    /// Shapes and materials of the 3D parts.
    pub geometry: super::GeometryParams,
}

impl DesignParams {
    /// The dimensions and layout of the gear train these parameters give: the one place they
    /// are read from a design.
    pub fn gear_train_dims(&self) -> crate::gear_geometry::GearTrainDims {
        let g = &self.gears;
        crate::gear_geometry::GearTrainDims {
            teeth: g.teeth,
            module_m: g.module_m,
            face_width_m: g.face_width_m,
            pressure_angle_deg: g.pressure_angle_deg,
            gear_train: self.gear_train,
        }
    }
}

/// The four gears: arrays are ordered gear 1, 2, 3, 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gears {
    /// Tooth counts Z1..Z4.
    pub teeth: [u32; 4],
    /// Normal module (m).
    pub module_m: f64,
    /// Face width (m).
    pub face_width_m: f64,
    /// Pressure angle (degrees).
    pub pressure_angle_deg: f64,
    /// Masses m1..m4 (kg).
    pub mass_kg: [f64; 4],
    /// Polar moments of inertia I1..I4 (kg m²); when absent, I = m r² / 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polar_inertia_kg_m2: Option<[f64; 4]>,
}

/// The two meshes: arrays are ordered stage 1, stage 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meshes {
    /// Where the periodic mesh stiffness comes from: `law` (default) or `geometry`.
    #[serde(default)]
    pub stiffness_source: StiffnessSource,
    /// Harmonics of the computed stiffness used by the model with `stiffness_source =
    /// "geometry"` (1 ..= 64, default 32).
    #[serde(default = "default_stiffness_harmonics")]
    pub stiffness_harmonics: u32,
    /// Mean mesh stiffness k_m1, k_m2 (N/m).
    pub stiffness_n_per_m: [f64; 2],
    /// Relative stiffness variation ε1, ε2 (k = k_m (1 + ε cos ω_e t)).
    pub stiffness_variation: [f64; 2],
    /// Mesh damping c1, c2 (N s/m).
    pub damping_n_s_per_m: [f64; 2],
    /// Half backlash b1, b2 (m).
    pub half_backlash_m: [f64; 2],
    /// Transmission-error amplitude e_a1, e_a2 (m).
    pub transmission_error_m: [f64; 2],
    /// Transmission-error phase φ1, φ2 (rad).
    pub transmission_error_phase_rad: [f64; 2],
}

/// The bearing-box contacts: arrays are ordered shaft 1, shaft 2, shaft 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearings {
    /// Mean contact stiffness k_i5m (N/m).
    pub stiffness_n_per_m: [f64; 3],
    /// Relative stiffness variation ε_i5.
    pub stiffness_variation: [f64; 3],
    /// Angular frequency of the stiffness variation ω_i5 (rad/s).
    pub stiffness_frequency_rad_s: [f64; 3],
    /// Contact damping c_i5 (N s/m).
    pub damping_n_s_per_m: [f64; 3],
    /// Half radial clearance b_i5 (m).
    pub half_clearance_m: [f64; 3],
}

/// A lumped (translational) mass: the box or the base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    /// Mass (kg).
    pub mass_kg: f64,
}

/// A linear spring and damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDamper {
    /// Stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// Damping (N s/m).
    pub damping_n_s_per_m: f64,
}

/// The operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Input torque T1 on gear 1 (N m); the output torque balances it.
    pub input_torque_n_m: f64,
    /// Input shaft speed (rpm); sets the mesh frequencies.
    pub input_speed_rpm: f64,
    /// Whether gravity (9.81 m/s² along -x) acts.
    pub gravity: bool,
}

/// Interference on the box: F_L cos(ω_L t) + F_H cos(ω_H t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interference {
    /// Low-frequency amplitude F_L (N).
    pub low_amplitude_n: f64,
    /// Low frequency ω_L (rad/s).
    pub low_frequency_rad_s: f64,
    /// High-frequency amplitude F_H (N).
    pub high_amplitude_n: f64,
    /// High frequency ω_H (rad/s).
    pub high_frequency_rad_s: f64,
}
