"""What select-low costs: the closed-form bound of a select-low pair's braking force.

The two wheels of a modulator share one chamber pressure. With equal brakes (gain,
push-out) and equal wheels (radius, inertia) their brake torques are equal at every
instant while both turn; a locked wheel's brake passes only the torque that holds it,
less than its pressure's. Over a stop, from both wheels at v0/R to both at rest,
``I ω̇ = F R - T`` gives for each wheel ``∫F R dt = ∫T dt - I v0 / R``, so while the pair's
lighter wheel (the lower peak force μ_peak F_z) keeps turning, the heavier one's contact
passes no more impulse than the lighter one's:

    ∫F_heavy dt <= ∫F_light dt <= μ_peak,light F_light T_stop.

A select-low pair that keeps its wheels turning therefore brakes the drums with at most
``2 min(μ_peak F_z)`` on average, whatever the ECU does with the pressure, while an ideal
brake (every contact at its own peak) brakes with ``Σ μ_peak F_z``. From the drums'
``M v̇ = -ΣF - drag`` the stop then lasts at least ``M v0 / (F_select + drag)``
(:attr:`SelectLowBound.shortest_time`).

The envelope (:mod:`vdlab.abs_bench.envelope`) allows a select-low ECU the lateness that
its layout costs an ideal controller, ``allowance = (F_ideal + drag) / (F_select + drag)``
(1 for equal pairs, select-high and individual control): ABS on must use its select-low
bound at least as well as ABS off uses the adhesion.
"""

from __future__ import annotations

from dataclasses import dataclass

from vdlab.abs_bench.layout import MODULATOR_WHEEL_INDICES
from vdlab.abs_bench.parameters import RigParameters


@dataclass(frozen=True)
class SelectLowBound:
    """The braking-force bounds of a rig's layout (module docstring).

    Attributes
    ----------
    ideal_force : float
        Every contact at its friction peak, plus the largest drag [N].
    select_force : float
        The same with each select-low pair at twice its lighter wheel's peak force [N].
    shortest_time : float
        ``M v0 / select_force``: no select-low ECU that keeps its wheels turning stops the
        drums sooner [s].
    """

    ideal_force: float
    select_force: float
    shortest_time: float

    @property
    def allowance(self) -> float:
        """``ideal_force / select_force`` (>= 1): how much longer a stop at the
        select-low bound lasts than one at the ideal bound [-]."""
        return self.ideal_force / self.select_force


def _equal_wheels(first, second) -> bool:
    return (first.brake_gain, first.pushout_pressure, first.radius, first.inertia) == (
        second.brake_gain, second.pushout_pressure, second.radius, second.inertia
    )  # fmt: skip


def largest_drag_force(rig: RigParameters) -> float:
    """The drums' largest drag over a stop, as a force at the drum surface [N]: the
    viscous part is largest at the initial speed."""
    return (rig.drag_torque + rig.drag_damping * rig.initial_speed / rig.drum_radius) / (
        rig.drum_radius
    )


def select_low_bound(rig: RigParameters) -> SelectLowBound:
    """The bounds of :class:`SelectLowBound` for ``rig``'s loads, surfaces and select
    modes (MA by ``ecu.rear_select``, MB and MC by ``ecu.select``).

    A pair whose wheels differ in brake or wheel (gain, push-out, radius, inertia) has no
    such bound: it counts at its ideal force.
    """
    peaks = [curve.peak()[1] * w.vertical_load
             for curve, w in zip(rig.wheel_frictions(), rig.wheels, strict=True)]  # fmt: skip
    drag = largest_drag_force(rig)
    selects = (rig.ecu.rear_select, rig.ecu.select, rig.ecu.select)  # MA, MB, MC
    ideal = drag + sum(peaks)
    select = drag
    for mode, (a, b) in zip(selects, MODULATOR_WHEEL_INDICES, strict=True):
        if mode == "low" and _equal_wheels(rig.wheels[a], rig.wheels[b]):
            select += 2.0 * min(peaks[a], peaks[b])
        else:
            select += peaks[a] + peaks[b]
    return SelectLowBound(
        ideal_force=ideal,
        select_force=select,
        shortest_time=rig.equivalent_mass * rig.initial_speed / select,
    )


__all__ = ["SelectLowBound", "largest_drag_force", "select_low_bound"]
