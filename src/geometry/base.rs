//! The base plate under the box (paper Fig. 3, composite base 1).

use super::error::GeometryError;
use super::extrude::cuboid;
use super::machine::{Body, Layout};
use super::params::GeometryParams;
use super::part::Part;

/// Builds the base: one plate under the seal ring, reaching `base_overhang_m` beyond the joint
/// flange on every side. World coordinates ([`Body::Base`]'s frame is the world origin).
pub fn build_base(params: &GeometryParams, layout: &Layout) -> Result<Vec<Part>, GeometryError> {
    let (lo, hi) = (layout.outer_min_m, layout.outer_max_m);
    let e = params.flange_width_m + params.base_overhang_m;
    let z_top = layout.joint_z_m() - params.seal_ring_thickness_m;
    let plate = cuboid(
        [lo[0] - e, lo[1] - e, z_top - params.base_thickness_m],
        [hi[0] + e, hi[1] + e, z_top],
    );
    Ok(vec![Part::new(
        "plate",
        Body::Base,
        params.base_material,
        params.base_density_kg_per_m3,
        plate,
    )?])
}
