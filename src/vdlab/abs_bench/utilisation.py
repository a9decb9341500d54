"""The adhesion-utilisation test of UNECE R13 Annex 13, Appendix 2 [7], on the rig.

A brake engineer's standard test of an anti-lock system: how much of the adhesion the
tyres offer does the ABS use? ``ε = z_AL / k_M``:

- ``k_M`` (``k_peak``), the adhesion coefficient: the highest braking rate a *constant*
  pressure achieves without locking a wheel, ECU off. R13 raises the pressure step by step
  from run to run until the wheels lock and keeps the best rate before the lock; here the
  lock pressure is bracketed by bisection (to :data:`PRESSURE_TOLERANCE`), which finds the
  same best rate in a dozen runs;
- ``z_AL`` (``z_abs``): the braking rate with the ABS cycling;
- each braking rate is measured as R13 does, over the speed range from 40 to 20 km/h of a
  50 km/h stop: on the rig from 0.8 v0 to 0.4 v0, ``z = (braking force) / (vertical load)
  = M (0.4 v0) / (t(0.4 v0) - t(0.8 v0)) / Σ F_z`` with the drums' equivalent mass M
  (R13's ``z = 0.566 / t`` for 40 → 20 km/h, in units of g).

R13 Annex 13 asks ε ≥ 0.75.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdlab.abs_bench.parameters import RigParameters
from vdlab.abs_bench.results import surface_label
from vdlab.errors import ParameterError

WINDOW_START = 0.8
"""Start of the measuring window as a fraction of v0 (R13: 40 of 50 km/h)."""

WINDOW_END = 0.4
"""End of the measuring window as a fraction of v0 (R13: 20 of 50 km/h)."""

PRESSURE_TOLERANCE = 500.0
"""Width to which the pressure sweep brackets the lock pressure [Pa] (5 mbar; the braking
rate changes by less than 0.1 % over it on every shipped surface)."""

R13_MINIMUM_EPSILON = 0.75
"""The utilisation R13 Annex 13 requires of a category-A anti-lock system [-]."""


@dataclass(frozen=True)
class UtilisationResult:
    """Adhesion utilisation of the ABS on the rig (UNECE R13 Annex 13, Appendix 2 [7]).

    Attributes
    ----------
    k_peak : float
        Adhesion coefficient k_M: the best braking rate without a locked wheel [-].
    z_abs : float
        Braking rate with the ABS cycling, z_AL [-].
    epsilon : float
        ``z_abs / k_peak`` [-].
    surface : str
        The friction curve's name (``left/right`` for split surfaces).
    lock_pressure : float or None
        The sweep's largest control pressure without a lock [Pa] (None if even the
        reservoir pressure locks no wheel: then ``k_peak`` is the rate at that pressure).
    runs : int
        Number of constant-pressure runs of the sweep.
    sweep : tuple of SweepSample
        The sweep's constant-pressure runs, in the order they were made.
    """

    k_peak: float
    z_abs: float
    epsilon: float
    surface: str
    lock_pressure: float | None
    runs: int
    sweep: tuple = ()

    def to_json_dict(self) -> dict:
        """``{"k_peak", "z_abs", "epsilon", "surface", "lock_pressure", "runs", "sweep"}``
        (``sweep``: ``{"pressure", "locks", "rate"}`` per run)."""
        return {
            "k_peak": self.k_peak,
            "z_abs": self.z_abs,
            "epsilon": self.epsilon,
            "surface": self.surface,
            "lock_pressure": self.lock_pressure,
            "runs": self.runs,
            "sweep": [
                {"pressure": s.pressure, "locks": s.locks, "rate": s.rate} for s in self.sweep
            ],
        }

    def __repr__(self) -> str:
        return (
            f"UtilisationResult(k_peak={self.k_peak:.4f}, z_abs={self.z_abs:.4f}, "
            f"epsilon={self.epsilon:.4f}, surface={self.surface!r})"
        )


def braking_rate(run) -> float | None:
    """z of one run over R13's speed window [-] (None if the drums never reach 0.4 v0).

    ``z = M (0.8 - 0.4) v0 / (t_0.4 - t_0.8) / Σ F_z`` with the crossing times
    interpolated in the recorded speed.
    """
    p = run.parameters
    v0 = p.initial_speed
    times = []
    for fraction in (WINDOW_START, WINDOW_END):
        level = fraction * v0
        below = np.nonzero(run.vehicle_speed <= level)[0]
        if below.size == 0:
            return None
        k = int(below[0])
        if k == 0:
            times.append(float(run.time[0]))
            continue
        v_a, v_b = run.vehicle_speed[k - 1], run.vehicle_speed[k]
        t_a, t_b = run.time[k - 1], run.time[k]
        times.append(float(t_a + (v_a - level) / (v_a - v_b) * (t_b - t_a)))
    span = times[1] - times[0]
    if span <= 0.0:
        return None
    load = sum(w.vertical_load for w in p.wheels)
    return p.equivalent_mass * (WINDOW_START - WINDOW_END) * v0 / span / load


def _locks_in_window(run) -> bool:
    p = run.parameters
    moving = run.vehicle_speed >= WINDOW_END * p.initial_speed
    return bool(np.any(run.slip[moving] >= p.lock_slip))


@dataclass(frozen=True)
class SweepSample:
    """One constant-pressure run of the pressure sweep, ECU off (or ECU on where it never
    acted: then the run is the same).

    Attributes
    ----------
    pressure : float
        Control pressure [Pa] (at or above the reservoir pressure: a full application).
    locks : bool
        Whether a wheel locks while the drums turn faster than 0.4 v0.
    rate : float or None
        The braking rate over R13's window [-] (None: the drums never reach 0.4 v0).
    """

    pressure: float
    locks: bool
    rate: float | None

    @classmethod
    def of_run(cls, run) -> SweepSample:
        """The sample of a finished run (its control pressure, lock and rate)."""
        return cls(run.parameters.pneumatics.control_pressure, _locks_in_window(run),
                   braking_rate(run))  # fmt: skip


def _window_run(rig: RigParameters, pressure: float, end_at_lock: bool = False):
    from vdlab.abs_bench.rig import run_parameters

    trial = rig.replace(ecu__enabled=False, pneumatics__control_pressure=pressure)
    # the run may end once the drums are below the window (or, if asked, at a lock: the
    # sweep keeps the rate of runs without one only)
    return run_parameters(trial, end_speed=0.999 * WINDOW_END * rig.initial_speed,
                          end_at="first-lock" if end_at_lock else None)  # fmt: skip


def adhesion_coefficient(
    rig: RigParameters,
    known=(),
    pressure_tolerance: float = PRESSURE_TOLERANCE,
    record: list | None = None,
    guess: float | None = None,
    end_at_lock: bool = False,
) -> tuple[float, float | None, int]:
    """``k_M`` of the rig by the pressure sweep: ``(k_peak, lock pressure [Pa] or None,
    runs)``; see the module docstring.

    Parameters
    ----------
    rig : RigParameters
        The rig; its control pressure and ECU do not matter.
    known : iterable of SweepSample
        Constant-pressure runs of the same rig already made (an envelope's ABS-off runs):
        they bracket the lock pressure, so that the bisection starts between the highest
        known pressure without a lock and the lowest with one. ``runs`` counts only the
        new runs.
    pressure_tolerance : float
        Width [Pa] to which the lock pressure is bracketed (default
        :data:`PRESSURE_TOLERANCE`).
    record : list, optional
        Receives a :class:`SweepSample` of each new run.
    guess : float, optional
        An estimate of the lock pressure [Pa] (:func:`lock_pressure_guess`): two runs
        ``2 pressure_tolerance`` either side of it narrow the bracket first when they
        confirm it (when they do not, they still narrow it). The result is bracketed by
        runs either way; a good guess only saves runs.
    end_at_lock : bool
        End each new run at its first lock (faster; the rate of a run that locks is then
        usually None, as the sweep never uses it).
    """
    top_pressure = rig.pneumatics.reservoir_pressure
    samples = list(known)
    runs = 0
    # the relay valve cannot deliver more than the reservoir holds: any pressure at or
    # above it is the same full application
    tops = [s for s in samples if s.pressure >= top_pressure]
    if not any(s.locks for s in samples):
        if tops:
            top = tops[0]
        else:
            top = SweepSample.of_run(_window_run(rig, top_pressure, end_at_lock))
            runs += 1
            if record is not None:
                record.append(top)
        if not top.locks:
            return (top.rate if top.rate is not None else 0.0), None, runs
        samples.append(SweepSample(top_pressure, True, top.rate))
    high = min(min(s.pressure for s in samples if s.locks), top_pressure)
    below = [s for s in samples if not s.locks and s.pressure < high]
    low = max((s.pressure for s in below), default=0.0)
    best = max((s.rate for s in below if s.rate is not None), default=0.0)
    probes = []
    if guess is not None and low < guess < high and high - low > 4 * pressure_tolerance:
        width = 2.0 * pressure_tolerance
        probes = [min(max(guess + width, low), high), max(min(guess - width, high), low)]
    while high - low > pressure_tolerance:
        middle = 0.5 * (low + high)
        while probes:
            candidate = probes.pop()
            if low < candidate < high:
                middle = candidate
                break
        run = _window_run(rig, middle, end_at_lock)
        runs += 1
        if record is not None:
            record.append(SweepSample.of_run(run))
        if _locks_in_window(run):
            high = middle
        else:
            low = middle
            rate = braking_rate(run)
            if rate is not None:
                best = max(best, rate)
    return best, low, runs


def lock_pressure_guess(rig: RigParameters) -> float | None:
    """The control pressure [Pa] at which a wheel of ``rig`` starts to lock, quasi-statically
    (None for a ``.tir`` tyre): the lowest over the wheels of
    ``p_push + (μ_peak F_z R + I a / R) / G``, the brake torque that holds the tyre at its
    friction peak while the wheel slows with the drums at ``a = Σ μ_peak F_z / M``.

    An estimate for :func:`adhesion_coefficient` to start from (within 0.5 % of the swept
    lock pressure on the paper rig at 1000-5000 N: 0.3 kPa at 1000 N, 3 kPa at 5000 N);
    never a result.
    """
    if rig.tyre is not None:
        return None
    from vdlab.abs_bench.layout import WHEEL_SIDES

    sides = {"left": rig.friction_left or rig.friction, "right": rig.friction_right or rig.friction}
    peaks = [sides[side].peak()[1] for side in WHEEL_SIDES]
    wheels = rig.wheels
    deceleration = sum(mu * w.vertical_load for mu, w in zip(peaks, wheels, strict=True)) / (
        rig.equivalent_mass
    )
    return min(
        w.pushout_pressure
        + (mu * w.vertical_load * w.radius + w.inertia * deceleration / w.radius) / w.brake_gain
        for mu, w in zip(peaks, wheels, strict=True)
    )


def adhesion_utilisation(rig: RigParameters, **changes) -> UtilisationResult:
    """The R13 adhesion-utilisation test of ``rig`` (module docstring).

    Parameters
    ----------
    rig : RigParameters
        The rig, its run and its ECU; ``z_abs`` is measured at its control pressure (R13:
        a full application — one that locks the wheels without ABS).
    **changes
        Field replacements, as :func:`~vdlab.abs_bench.rig.simulate` takes them.

    Raises
    ------
    ParameterError
        When the drums do not slow from 0.8 v0 to 0.4 v0 within ``end_time``, or the control
        pressure is below the lock pressure (the ECU would have nothing to regulate, and
        ``z_abs`` would be a constant-pressure rate, not the ABS's).
    """
    from vdlab.abs_bench.rig import run_parameters

    if changes:
        rig = rig.replace(**changes)
    sweep: list = []
    k_peak, lock_pressure, runs = adhesion_coefficient(rig, record=sweep)
    abs_run = run_parameters(
        rig.replace(ecu__enabled=True),
        end_speed=0.999 * WINDOW_END * rig.initial_speed,
    )
    z_abs = braking_rate(abs_run)
    pressure = rig.pneumatics.control_pressure
    if lock_pressure is not None and pressure < lock_pressure:
        # R13's z_AL is measured with a pressure that would lock the wheels without ABS
        raise ParameterError(
            f"control_pressure = {pressure / 1e5:g} bar is not allowed here: the test brakes "
            f"with a pressure above the lock pressure ({lock_pressure / 1e5:.3g} bar), so "
            "that the ECU regulates; raise it",
            "control_pressure",
            pressure,
        )
    if z_abs is None or not k_peak > 0.0:
        raise ParameterError(
            f"end_time = {rig.end_time:g} s is too short: the drums do not slow from "
            f"{WINDOW_START:g} v0 to {WINDOW_END:g} v0 within it, so no braking rate can be "
            "measured; raise end_time or the control pressure",
            "end_time",
            rig.end_time,
        )
    return UtilisationResult(
        k_peak=float(k_peak),
        z_abs=float(z_abs),
        epsilon=float(z_abs / k_peak),
        surface=surface_label(rig),
        lock_pressure=None if lock_pressure is None else float(lock_pressure),
        runs=runs + 1,
        sweep=tuple(sweep),
    )


__all__ = [
    "R13_MINIMUM_EPSILON",
    "SweepSample",
    "UtilisationResult",
    "adhesion_coefficient",
    "adhesion_utilisation",
    "braking_rate",
    "lock_pressure_guess",
    "surface_label",
]
