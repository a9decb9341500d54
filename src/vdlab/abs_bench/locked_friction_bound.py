"""Where locked wheels are nearly as good as the peak: the closed-form bound of "not later".

An ABS that meets the envelope's utilisation requirement only just brakes each contact
with ``ε_min μ_peak F_z`` on average (``ε = z_AL / k_M``, :data:`MINIMUM_EPSILON` = 0.80),
while a locked wheel brakes with ``μ_locked F_z``. From the drums' ``M v̇ = -ΣF - drag``
the two stops last about

    t_ABS = M v0 / (ε_min Σ μ_peak F_z + drag),   t_locked = M v0 / (Σ μ_locked F_z + drag),

so on a surface whose locked friction is above ``ε_min`` of its peak
(``μ_locked / μ_peak > 0.80``) the requirements themselves let a compliant ABS stop later
than locked wheels, by up to

    allowance = (Σ μ_locked F_z + drag) / (ε_min Σ μ_peak F_z + drag)   (at least 1).

Of the shipped surfaces with a friction peak only ``magic-formula-dry`` (μ_locked /
μ_peak = 0.915, allowance 1.14) is such a surface (``ice``, flat, has no peak to
regulate to: its allowance is the whole 1/ε_min); on every other one the allowance is 1
and ABS on must beat the locked wheels outright. The envelope (:mod:`vdlab.abs_bench.envelope`) compares ABS on with
ABS off times this allowance (times the select-low one,
:mod:`vdlab.abs_bench.select_low_bound`: a select-low ECU at 0.80 of its own bound against
locked wheels): there physics, not the ECU, favours locked wheels.
"""

from __future__ import annotations

from vdlab.abs_bench.parameters import RigParameters
from vdlab.abs_bench.select_low_bound import largest_drag_force

MINIMUM_EPSILON = 0.80
"""The adhesion utilisation the envelope requires wherever ABS off locks [-] (stricter
than R13's 0.75); :data:`vdlab.abs_bench.envelope.MINIMUM_EPSILON` is this value."""


def locked_friction_allowance(rig: RigParameters) -> float:
    """``(Σ μ_locked F_z + drag) / (ε_min Σ μ_peak F_z + drag)``, at least 1, for
    ``rig``'s loads and surfaces (module docstring) [-]. 1 for a ``.tir`` tyre (no
    closed-form curve)."""
    if rig.tyre is not None:
        return 1.0
    frictions = rig.wheel_frictions()
    peak = sum(c.peak()[1] * w.vertical_load for c, w in zip(frictions, rig.wheels, strict=True))
    locked = sum(c.locked() * w.vertical_load for c, w in zip(frictions, rig.wheels, strict=True))
    drag = largest_drag_force(rig)
    return max(1.0, (locked + drag) / (MINIMUM_EPSILON * peak + drag))


__all__ = ["MINIMUM_EPSILON", "locked_friction_allowance"]
