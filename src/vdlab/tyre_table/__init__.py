"""The tyre lab: the paper's sliding table (section 3), simulated.

A brush tyre on a moving table top (steady state, transient build-up against travel, the
deformation picture), the strain-gauge post as a home-made six-component load cell (forward
model, least-squares inverse, calibration) and the fitting of tyre curves (brush, the
W&P eq. (6) [1] and the Magic Formula), whose cornering stiffness can feed the cornering lab.
SAE tyre axes at the contact centre; signs in ``docs/conventions.md``, models in
``docs/tyre.md``.

Example
-------
>>> from vdlab.tyre_table import load_preset, run_table
>>> run = run_table(load_preset(), slip_angle=0.05, load=4000.0)
>>> round(run.forces.fy) > 0
True
"""

from vdlab.tyre_table.brush import ContactPatchState, PatchForces, steady_state, steady_sweep
from vdlab.tyre_table.calibration import (
    Calibration,
    CalibrationError,
    calibrate,
    case_section_loads,
    read_calibration,
    simulate_calibration,
    standard_load_cases,
)
from vdlab.tyre_table.data_files import read_calibration_cases, read_readings, read_tyre_curve
from vdlab.tyre_table.fitting import (
    FIT_MODELS,
    FitReport,
    FitResult,
    TyreCurveData,
    fit_model,
    fit_tyre_curves,
)
from vdlab.tyre_table.gauges import (
    CONTACT_LOAD_NAMES,
    GAUGE_NAMES,
    SECTION_LOAD_NAMES,
    bridge_voltage,
    condition_number,
    contact_to_section,
    draw_misalignment,
    gauge_strains,
    section_to_contact,
    sensitivity_matrix,
    strain_from_bridge_voltage,
)
from vdlab.tyre_table.inverse import Reconstruction, reconstruct
from vdlab.tyre_table.measurement import GaugeReadings, measure, read_loads
from vdlab.tyre_table.post_section import PostSection
from vdlab.tyre_table.presets import (
    DEFAULT_RIG,
    DEFAULT_TYRE,
    TableFileWarning,
    list_presets,
    load_preset,
    load_rig_preset,
    load_tyre_preset,
    read_rig_file,
    read_tyre_file,
    rig_from_dict,
    tyre_from_dict,
)
from vdlab.tyre_table.rig import TableRigParameters
from vdlab.tyre_table.table import (
    COLUMN_UNITS,
    SWEEP_COLUMNS,
    TABLE_MODELS,
    TableRun,
    TyreSweep,
    run_table,
    sweep_table,
)
from vdlab.tyre_table.transient import TransientResult, transient_build_up
from vdlab.tyre_table.tyre import ContactPatchGeometry, TyreParameters, contact_patch_geometry
from vdlab.tyre_table.vehicle_export import (
    VehicleUpdate,
    save_axle_stiffness,
    update_vehicle_file,
    update_vehicle_text,
    vehicle_text_with_axle_stiffness,
)

__all__ = [
    "COLUMN_UNITS",
    "CONTACT_LOAD_NAMES",
    "DEFAULT_RIG",
    "DEFAULT_TYRE",
    "FIT_MODELS",
    "GAUGE_NAMES",
    "SECTION_LOAD_NAMES",
    "SWEEP_COLUMNS",
    "TABLE_MODELS",
    "Calibration",
    "CalibrationError",
    "ContactPatchGeometry",
    "ContactPatchState",
    "FitReport",
    "FitResult",
    "GaugeReadings",
    "PatchForces",
    "PostSection",
    "Reconstruction",
    "TableRigParameters",
    "TableRun",
    "TransientResult",
    "TyreCurveData",
    "TyreParameters",
    "TyreSweep",
    "bridge_voltage",
    "calibrate",
    "case_section_loads",
    "condition_number",
    "contact_patch_geometry",
    "contact_to_section",
    "draw_misalignment",
    "fit_model",
    "fit_tyre_curves",
    "gauge_strains",
    "list_presets",
    "load_preset",
    "load_rig_preset",
    "load_tyre_preset",
    "measure",
    "read_calibration",
    "read_loads",
    "read_calibration_cases",
    "read_readings",
    "TableFileWarning",
    "read_rig_file",
    "read_tyre_curve",
    "read_tyre_file",
    "reconstruct",
    "rig_from_dict",
    "tyre_from_dict",
    "run_table",
    "save_axle_stiffness",
    "section_to_contact",
    "sensitivity_matrix",
    "simulate_calibration",
    "standard_load_cases",
    "steady_state",
    "steady_sweep",
    "strain_from_bridge_voltage",
    "sweep_table",
    "transient_build_up",
    "update_vehicle_file",
    "update_vehicle_text",
    "vehicle_text_with_axle_stiffness",
    "VehicleUpdate",
]


def __getattr__(name):
    if name == "RigParameters":
        import warnings

        warnings.warn(
            "vdlab.tyre_table.RigParameters is deprecated; use TableRigParameters "
            "(vdlab.abs_bench has its own RigParameters)",
            DeprecationWarning,
            stacklevel=2,
        )
        return TableRigParameters
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
