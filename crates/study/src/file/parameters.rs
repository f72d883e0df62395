//! The names a design sweep may vary (`parameters[].name`): one list, read
//! by the validation of the grid and written into the schema as an `enum`.

use schemars::{json_schema, Schema, SchemaGenerator};

/// Parameters of the buoy, the wave and the optimiser a design grid may vary.
pub(crate) const SWEEPABLE: &[&str] = &[
    "buoy.radius_m",
    "buoy.submergence_m",
    "buoy.water_depth_m",
    "buoy.weight_to_buoyancy",
    "buoy.mass_ratio",
    "buoy.offset_radius_m",
    "buoy.offset_angle_deg",
    "buoy.drag_coefficient",
    "wave.amplitude_m",
    "optimiser.tether_min_m",
    "optimiser.tether_max_m",
];

/// The sweepable names of the `limits` section, as `limits.<field>`.
pub(crate) const SWEEPABLE_LIMITS: &[&str] = &[
    "limits.surface_margin_m",
    "limits.bed_margin_m",
    "limits.taut_margin_n",
    "limits.max_stroke_m",
    "limits.max_surge_m",
    "limits.max_heave_m",
    "limits.max_pitch_deg",
    "limits.max_pto_force_n",
];

/// Every name a design grid may vary, in the order the error message and
/// the schema list them.
pub(crate) fn sweepable() -> impl Iterator<Item = &'static str> {
    SWEEPABLE.iter().chain(SWEEPABLE_LIMITS).copied()
}

/// The schema of `parameters[].name`: a string, one of [`sweepable`].
pub(crate) fn name_schema(_: &mut SchemaGenerator) -> Schema {
    let names: Vec<&str> = sweepable().collect();
    json_schema!({
        "type": "string",
        "enum": names,
    })
}
