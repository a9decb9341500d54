"""The envelope's ABS-off runs, shortened where the physics allow it.

An envelope (:mod:`vdlab.abs_bench.envelope`) needs of each ABS-off run only its stop, its
first lock and its pressure-sweep sample. Two cases need less than a whole run:

- the ECU-on run of the same conditions never held or released a chamber
  (:func:`ecu_stayed_out`): it *is* the ABS-off run;
- every wheel locks: the run is simulated until every wheel stands still and the locked
  slide after it is solved in closed form (:func:`locked_slide`, :func:`abs_off_stop`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vdlab.abs_bench.parameters import RigParameters
from vdlab.abs_bench.pneumatics import BUILD
from vdlab.abs_bench.utilisation import SweepSample


def ecu_stayed_out(run) -> bool:
    """Whether the ECU of ``run`` never held or released a chamber.

    Then the run is the conventional brake's run too: the ECU acts on the rig only
    through the modulator valves, and with every valve passing the relay pressure all
    along the physics are those of ECU off. The recorded valve modes show every command
    when a command lasts at least one recorded step (a command lasts a whole ECU cycle,
    so when ``output_step <= ecu.cycle_time``).
    """
    p = run.parameters
    if p.output_step > p.ecu.cycle_time:
        return False
    return not bool(np.any(run.valve_mode != BUILD))


@dataclass(frozen=True)
class StopSummary:
    """What an envelope needs of an ABS-off run: its stop and its first lock.

    Attributes
    ----------
    stopping_time : float or None
        [s] (None: the drums still turn at ``end_time``).
    stopping_distance : float
        [m], to the stop or to ``end_time``.
    first_lock_time : float or None
        [s] (None: no wheel locks).
    slide_from : float or None
        The drum speed [m/s] from which the stop was taken from the locked slide's closed
        form (None: simulated to the end).
    """

    stopping_time: float | None
    stopping_distance: float
    first_lock_time: float | None
    slide_from: float | None = None


def locked_slide(run) -> StopSummary | None:
    """The rest of the stop of a run that ended (``end_speed``) with every wheel locked,
    in closed form; None if a wheel still turns (or the slip is regularised there).

    With every wheel at ω = 0, a constant (or rising) chamber pressure keeps it there: the
    brake holds any torque up to its capacity, which only grows, and each contact's force
    is the friction at slip 1, F_i, constant while the drums turn faster than
    ``slip_speed_floor``. The drums then obey ``M v̇ = -(ΣF_i + T_drag/R_d) - c v/R_d²``
    (:mod:`vdlab.abs_bench.wheel_kernels`), solved exactly; with ``c = 0`` the
    integrator's own steps are exact for it too. Below ``slip_speed_floor`` (0.05 m/s) the
    simulation's slip of a locked wheel is ``v / v_floor`` < 1 and its friction differs:
    the closed form keeps F_i there, which moves the stop by at most
    ``(v_floor - stop_speed) / a`` (0.04 s at a deceleration a = 1 m/s²).
    """
    p = run.parameters
    v_cut = float(run.vehicle_speed[-1])
    if np.any(run.wheel_speed[-1] != 0.0) or not v_cut > max(p.slip_speed_floor, p.stop_speed):
        return None
    t_cut, d_cut = float(run.time[-1]), float(run.distance[-1])
    a = (float(np.sum(run.longitudinal_force[-1])) + p.drag_torque / p.drum_radius) / (
        p.equivalent_mass
    )
    b = p.drag_damping / (p.drum_radius**2 * p.equivalent_mass)
    if not a > 0.0:
        return None
    if b > 0.0:
        offset = a / b
        span = math.log((v_cut + offset) / (p.stop_speed + offset)) / b

        def travelled(tau):
            return (v_cut + offset) * -math.expm1(-b * tau) / b - offset * tau
    else:
        span = (v_cut - p.stop_speed) / a

        def travelled(tau):
            return v_cut * tau - 0.5 * a * tau * tau

    # below slip_speed_floor the closed form may be off by up to this much [s]: a stop so
    # near the end of the run is left to the simulation (stopped within it or not)
    doubt = (max(p.slip_speed_floor, p.stop_speed) - p.stop_speed) / a + p.time_step
    if abs(t_cut + span - p.end_time) <= doubt:
        return None
    stopped = t_cut + span <= p.end_time
    tau = span if stopped else p.end_time - t_cut
    return StopSummary(
        stopping_time=t_cut + span if stopped else None,
        stopping_distance=d_cut + travelled(tau),
        first_lock_time=run.metrics.first_lock_time,
        slide_from=v_cut,
    )


def abs_off_stop(rig: RigParameters) -> tuple[StopSummary, SweepSample]:
    """The ABS-off run of ``rig`` as an envelope needs it, and its pressure-sweep sample.

    The run ends once every wheel stands still (``end_at="all-standing"``), and the rest
    of the stop is the locked slide's closed form (:func:`locked_slide`); where the closed
    form does not apply (the drums already below ``slip_speed_floor``, a stop too near
    ``end_time`` to tell) the run is made again to the end. The sample's lock is that of
    the part simulated, which holds every lock: once every wheel stands, none turns again.
    """
    from vdlab.abs_bench.rig import run_parameters

    off = rig.replace(ecu__enabled=False)
    cut = run_parameters(off, end_at="all-standing")
    if cut.metrics.stopping_time is not None or float(cut.time[-1]) >= rig.end_time - rig.time_step:
        # it ran to the stop or to end_time: that is the whole run
        return stop_summary(cut), SweepSample.of_run(cut)
    slide = locked_slide(cut)
    if slide is not None:
        return slide, SweepSample.of_run(cut)
    full = run_parameters(off)
    return stop_summary(full), SweepSample.of_run(full)


def stop_summary(run) -> StopSummary:
    """The :class:`StopSummary` of a run simulated to its end."""
    m = run.metrics
    return StopSummary(m.stopping_time, m.stopping_distance, m.first_lock_time)
