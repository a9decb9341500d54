"""Step-steer metrics in the time domain (ISO 7401 [17]) for either model.

A step (W&P eq. (1) [1]) or a fast ramp to ``delta_0`` is simulated with the public
:func:`vdlab.cornering.simulate`. Times are measured from the instant the steer reaches
50 % of its final value (ISO 7401); the steady state is not read off the end of the run
but computed: the linear model's gains ([3] ch. 6) or the non-linear model's steady
state at ``delta_0`` (:mod:`vdlab.handling.steady_branch`).

* response time: to 90 % of the steady-state value (linear interpolation between samples);
* peak response time: to the first maximum (refined by the parabola through the
  largest sample and its neighbours); none when the response does not overshoot;
* overshoot: ``(peak - steady) / steady``;
* TB factor: yaw-rate peak response time times the magnitude of the steady-state
  sideslip angle [s deg].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdlab.cornering import StepSteer, TableSteer, simulate
from vdlab.cornering.ranges import TABLE_SPACING
from vdlab.errors import ParameterError
from vdlab.handling import ranges
from vdlab.handling.harmonics import settling_time
from vdlab.handling.linear_response import linear_model
from vdlab.handling.model import resolve_tyre, tyre_label
from vdlab.handling.results import TableResult, format_number, json_number
from vdlab.handling.steady_branch import SteadyBranch
from vdlab.units import rad_to_deg
from vdlab.validation import require_choice

STEP_MODELS = ("linear", "nonlinear")

RESPONSE_LEVEL = 0.9
"""ISO 7401's response time is to 90 % of the steady-state value [17]."""

METRIC_NAMES = (
    "yaw_rate_response_time",
    "lateral_acceleration_response_time",
    "yaw_rate_peak_time",
    "lateral_acceleration_peak_time",
    "yaw_rate_overshoot",
    "lateral_acceleration_overshoot",
    "tb_factor",
    "steady_state_yaw_rate",
    "steady_state_lateral_acceleration",
    "steady_state_sideslip_angle",
)
"""The scalar metrics, as attributes and JSON keys."""


@dataclass(frozen=True, eq=False, repr=False)
class StepMetrics(TableResult):
    """The ISO 7401 step metrics and the run they come from.

    Attributes
    ----------
    model, tyre : str
    speed : float
        ``V_x`` [m/s].
    steer_amplitude : float
        Final steer ``delta_0`` [rad].
    ramp_time : float
        Duration of the steer ramp [s] (0: W&P eq. (1)'s ideal step).
    run : CorneringResult
        The simulated response (all output columns).
    yaw_rate_response_time, lateral_acceleration_response_time : float
        To 90 % of the steady state, from 50 % steer [s]; NaN if never reached.
    yaw_rate_peak_time, lateral_acceleration_peak_time : float
        To the first peak [s]; NaN without overshoot.
    yaw_rate_overshoot, lateral_acceleration_overshoot : float
        ``(peak - steady) / steady`` [-]; 0 without overshoot.
    tb_factor : float
        Yaw-rate peak time times the steady sideslip angle's magnitude [s deg].
    steady_state_yaw_rate, steady_state_lateral_acceleration, steady_state_sideslip_angle
        [rad/s, m/s^2, rad]; NaN when there is no steady state.
    warnings : list of str
    """

    model: str
    tyre: str
    speed: float
    steer_amplitude: float
    ramp_time: float
    run: object
    yaw_rate_response_time: float
    lateral_acceleration_response_time: float
    yaw_rate_peak_time: float
    lateral_acceleration_peak_time: float
    yaw_rate_overshoot: float
    lateral_acceleration_overshoot: float
    tb_factor: float
    steady_state_yaw_rate: float
    steady_state_lateral_acceleration: float
    steady_state_sideslip_angle: float
    warnings: list = field(default_factory=list)

    units = {
        "time": "s",
        "steer_angle": "rad",
        "yaw_rate": "rad/s",
        "lateral_acceleration": "m/s^2",
        "sideslip_angle": "rad",
    }

    @property
    def title(self) -> str:
        tyre = "" if self.model == "linear" else f" ({self.tyre} tyre)"
        return (
            f"step steer {rad_to_deg(self.steer_amplitude):g} deg at {self.speed:g} m/s, "
            f"{self.model} model{tyre}"
        )

    @property
    def reference_time(self) -> float:
        """The instant the steer reaches 50 % of its final value [s]."""
        return 0.5 * self.ramp_time

    def table(self) -> dict:
        return {name: self.run.columns[name] for name in self.units}

    def summary_rows(self) -> list:
        return [
            ("yaw-rate response time", format_number(self.yaw_rate_response_time, unit="s")),
            ("yaw-rate peak time", format_number(self.yaw_rate_peak_time, unit="s")),
            ("yaw-rate overshoot", format_number(100 * self.yaw_rate_overshoot, unit="%")),
            ("a_y response time", format_number(self.lateral_acceleration_response_time,
                                                unit="s")),
            ("a_y peak time", format_number(self.lateral_acceleration_peak_time, unit="s")),
            ("a_y overshoot", format_number(100 * self.lateral_acceleration_overshoot,
                                            unit="%")),
            ("TB factor", format_number(self.tb_factor, unit="s deg")),
        ]  # fmt: skip

    def to_json_dict(self) -> dict:
        """The metrics (null where they do not exist) and the test's inputs."""
        data = {
            "model": self.model,
            "tyre": self.tyre,
            "speed": self.speed,
            "steer_deg": rad_to_deg(self.steer_amplitude),
            "ramp_time": self.ramp_time,
        }
        data.update({name: json_number(getattr(self, name)) for name in METRIC_NAMES})
        data["warnings"] = list(self.warnings)
        return data

    def plot(self, path=None):
        """Yaw rate and lateral acceleration against time with the metrics marked."""
        from vdlab.plotting.handling import plot_step

        return plot_step(self, path)


def _crossing_time(time, values, level):
    """First instant ``values`` reaches ``level`` (rising), linearly interpolated [s]."""
    above = np.flatnonzero(values >= level)
    if above.size == 0:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(time[0])
    fraction = (level - values[k - 1]) / (values[k] - values[k - 1])
    return float(time[k - 1] + fraction * (time[k] - time[k - 1]))


def _first_peak(time, values):
    """``(t, value)`` of the first local maximum after the start, refined by a parabola;
    NaN when the response only rises."""
    rising = np.diff(values) > 0.0
    falls = np.flatnonzero(rising[:-1] & ~rising[1:])
    if falls.size == 0:
        return math.nan, math.nan
    k = int(falls[0]) + 1
    h = time[k] - time[k - 1]
    left, middle, right = values[k - 1], values[k], values[k + 1]
    curvature = left - 2.0 * middle + right
    offset = 0.5 * (left - right) / curvature if curvature < 0 else 0.0
    peak = middle - 0.25 * (left - right) * offset
    return float(time[k] + offset * h), float(peak)


def _metrics(time, values, steady, start):
    """Response time, peak time, overshoot of one response (normalised by ``steady``)."""
    if not math.isfinite(steady) or steady == 0.0:
        return math.nan, math.nan, math.nan
    normalised = values / steady
    later = time >= start
    t, y = time[later], normalised[later]
    response = _crossing_time(t, y, RESPONSE_LEVEL) - start
    # The first peak after the response has reached 90 %: a lateral acceleration that
    # jumps with the step (C_f delta / m) and dips before it rises is not a peak.
    reached = np.flatnonzero(y >= RESPONSE_LEVEL)
    if reached.size == 0:
        return response, math.nan, 0.0
    first = max(int(reached[0]) - 1, 0)
    peak_time, peak = _first_peak(t[first:], y[first:])
    if math.isfinite(peak) and peak > 1.0:
        return response, peak_time - start, peak - 1.0
    return response, math.nan, 0.0


def step_response(
    vehicle,
    speed,
    steer_amplitude,
    model="nonlinear",
    tyre="dugoff",
    ramp_time=0.0,
    end_time=None,
    sample_time=0.001,
) -> StepMetrics:
    """ISO 7401 step-steer metrics [17] of the linear or the non-linear model.

    Parameters
    ----------
    vehicle : VehicleParameters
    speed : float
        Forward speed ``V_x`` [m/s], in [1, 150].
    steer_amplitude : float
        Final road-wheel steer ``delta_0`` [rad], in (0, 45 deg].
    model : str
        ``"linear"`` or ``"nonlinear"``.
    tyre : str
        Tyre law of the non-linear model.
    ramp_time : float
        Duration of the steer ramp from 0 to ``delta_0`` [s], in [0, 1]; 0 is the ideal
        step of W&P eq. (1).
    end_time : float or None
        Length of the run [s], in [0.5, 120]; default the ramp plus ten time constants of
        the linear model's slowest mode (at least 3 s, at most 120 s).
    sample_time : float
        Output spacing [s], in [1e-4, 0.05].

    Returns
    -------
    StepMetrics
    """
    ranges.check_vehicle(vehicle)
    speed = ranges.SPEED.check(speed)
    amplitude = ranges.STEER_AMPLITUDE.check(steer_amplitude, "steer_amplitude")
    require_choice("model", model, STEP_MODELS)
    vehicle, tyre = resolve_tyre(vehicle, tyre)
    ramp_time = ranges.STEP_RAMP_TIME.check(ramp_time)
    if 0.0 < ramp_time < TABLE_SPACING.low:  # the ramp is a steer table of two instants
        raise ParameterError(
            f"ramp_time = {ramp_time:g} s is not allowed; give 0 (an ideal step) or at "
            f"least {TABLE_SPACING.low:g} s",
            "ramp_time",
            ramp_time,
        )
    sample_time = ranges.STEP_SAMPLE_TIME.check(sample_time)
    linear = linear_model(vehicle, speed)
    warnings = []
    stable = linear.p0 > 0.0
    if end_time is None:
        decay = settling_time(linear) * 10.0 / math.log(1.0e8) if stable else 3.0
        end_time = min(ranges.STEP_END_TIME.high, ramp_time + max(3.0, decay))
    end_time = ranges.STEP_END_TIME.check(end_time)
    steer = (
        StepSteer(amplitude)
        if ramp_time == 0.0
        else TableSteer([0.0, ramp_time], [0.0, amplitude], source="ramp")
    )
    run = simulate(vehicle, steer, speed, end_time, sample_time, model=model, tyre=tyre)
    steady = _steady_state(vehicle, speed, amplitude, model, tyre, linear, warnings)
    start = 0.5 * ramp_time
    time = run.columns["time"]
    yaw = _metrics(time, run.columns["yaw_rate"], steady["yaw_rate"], start)
    lateral = _metrics(time, run.columns["lateral_acceleration"], steady["lateral"], start)
    if run.diverged_at is not None:
        warnings.append(f"the run diverged at {run.diverged_at:g} s")
    return StepMetrics(
        model=model,
        tyre=tyre_label(tyre) if model == "nonlinear" else "linear",
        speed=speed,
        steer_amplitude=amplitude,
        ramp_time=ramp_time,
        run=run,
        yaw_rate_response_time=yaw[0],
        lateral_acceleration_response_time=lateral[0],
        yaw_rate_peak_time=yaw[1],
        lateral_acceleration_peak_time=lateral[1],
        yaw_rate_overshoot=yaw[2],
        lateral_acceleration_overshoot=lateral[2],
        tb_factor=yaw[1] * abs(rad_to_deg(steady["sideslip"])),
        steady_state_yaw_rate=steady["yaw_rate"],
        steady_state_lateral_acceleration=steady["lateral"],
        steady_state_sideslip_angle=steady["sideslip"],
        warnings=warnings,
    )


def _steady_state(vehicle, speed, amplitude, model, tyre, linear, warnings) -> dict:
    if model == "linear":
        if linear.p0 <= 0.0:
            warnings.append(
                f"speed {speed:g} m/s is at or above the critical speed: the linear model has "
                "no stable steady state, so the metrics are null"
            )
            return {"yaw_rate": math.nan, "lateral": math.nan, "sideslip": math.nan}
        gains = linear.static_gains()
        return {
            "yaw_rate": float(gains["yaw_rate"]) * amplitude,
            "lateral": float(gains["lateral_acceleration"]) * amplitude,
            # atan(V_y / V), as the run's sideslip column.
            "sideslip": math.atan(float(gains["sideslip_angle"]) * amplitude),
        }
    found = SteadyBranch(vehicle, tyre, speed=speed).at_steer(amplitude)
    if not found.exists[0]:
        warnings.append(
            f"the non-linear model has no steady state at {rad_to_deg(amplitude):g} deg and "
            f"{speed:g} m/s (beyond its limit): the metrics are null"
        )
        return {"yaw_rate": math.nan, "lateral": math.nan, "sideslip": math.nan}
    lateral = float(found.lateral_acceleration[0])
    return {
        "yaw_rate": lateral / speed,
        "lateral": lateral,
        "sideslip": float(found.sideslip_angle[0]),
    }
