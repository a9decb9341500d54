"""ISO 7401 step metrics against the exact step response of W&P eqs. (11)-(12)."""

import json
import math

import numpy as np
import pytest
from handling_references import state_space
from scipy.linalg import expm
from scipy.optimize import brentq

from vdlab.errors import ParameterError, VdlabInputError
from vdlab.handling import step_response


def _exact_yaw_rate(vehicle, speed, steer):
    """r(t) of the linear model after an ideal step: x(t) = A^-1 (e^{At} - I) B delta."""
    a, b = state_space(vehicle, speed)
    inverse = np.linalg.inv(a)

    def state(t):
        return (inverse @ (expm(a * t) - np.eye(2)) @ b * steer).ravel()

    def rate(t):  # dx/dt = e^{At} B delta
        return (expm(a * t) @ b * steer).ravel()

    steady = float((-inverse @ b * steer).ravel()[1])
    return state, rate, steady


@pytest.mark.parametrize("speed", (20.0, 30.0))
def test_linear_metrics_match_the_exact_step_response(car, speed):
    steer = math.radians(1.0)
    metrics = step_response(car, speed, steer, model="linear", sample_time=0.001)
    state, rate, steady = _exact_yaw_rate(car, speed, steer)
    assert metrics.steady_state_yaw_rate == pytest.approx(steady, rel=1e-12)
    crossing = brentq(lambda t: state(t)[1] - 0.9 * steady, 1e-6, 3.0, xtol=1e-14)
    # Linear interpolation between 1 ms samples: error ~ h^2 |r''| / (8 |r'|) < 1e-6 s.
    assert metrics.yaw_rate_response_time == pytest.approx(crossing, abs=2e-6)
    peak = brentq(lambda t: rate(t)[1], crossing, 4.0, xtol=1e-14)
    # The parabola through three samples finds the peak to ~h^2 (1e-6 s); the peak
    # value to ~h^4 relative.
    assert metrics.yaw_rate_peak_time == pytest.approx(peak, abs=1e-5)
    overshoot = state(peak)[1] / steady - 1.0
    assert metrics.yaw_rate_overshoot == pytest.approx(overshoot, rel=1e-6, abs=1e-10)
    sideslip = math.atan(float((-np.linalg.inv(state_space(car, speed)[0])
                                @ state_space(car, speed)[1] * steer).ravel()[0]) / speed)  # fmt: skip
    # TB factor: peak time x |steady sideslip| [s deg] (the linear model's beta = V_y / V).
    assert metrics.tb_factor == pytest.approx(
        metrics.yaw_rate_peak_time * abs(math.degrees(sideslip)), rel=1e-6
    )


def test_ramp_steer_times_from_half_steer(car):
    # A 0.2 s ramp delays the response by about half the ramp: ISO 7401 measures from
    # the 50 % steer instant (0.1 s), so the response time changes by much less than
    # the ramp (measured: 0.4 ms).
    step = step_response(car, 20.0, math.radians(1.0), model="linear")
    ramp = step_response(car, 20.0, math.radians(1.0), model="linear", ramp_time=0.2)
    assert ramp.reference_time == 0.1
    assert ramp.yaw_rate_response_time == pytest.approx(step.yaw_rate_response_time, abs=0.01)
    assert ramp.steady_state_yaw_rate == step.steady_state_yaw_rate


def test_nonlinear_steady_state_and_small_steer_limit(car):
    # At 0.5 deg the Dugoff law is in its linear part (tan alpha): the non-linear metrics
    # are those of the linear model to the size of tan(alpha) - alpha, ~1e-4.
    steer = math.radians(0.5)
    linear = step_response(car, 20.0, steer, model="linear")
    nonlinear = step_response(car, 20.0, steer, model="nonlinear")
    for name in ("yaw_rate_response_time", "lateral_acceleration_response_time",
                 "yaw_rate_peak_time", "steady_state_yaw_rate"):  # fmt: skip
        assert getattr(nonlinear, name) == pytest.approx(getattr(linear, name), rel=5e-3)
    # The run's last sample has settled on the computed steady state (15 s, e^-60).
    long = step_response(car, 20.0, steer, model="nonlinear", end_time=15.0)
    assert long.run.final["yaw_rate"] == pytest.approx(long.steady_state_yaw_rate, rel=1e-9)


def test_json_and_missing_steady_state(car, oversteer_car):
    data = json.loads(json.dumps(step_response(car, 20.0, 0.02).to_json_dict(), allow_nan=False))
    for key in ("yaw_rate_response_time", "lateral_acceleration_response_time",
                "yaw_rate_peak_time", "lateral_acceleration_peak_time", "yaw_rate_overshoot",
                "lateral_acceleration_overshoot", "tb_factor", "steady_state_yaw_rate"):  # fmt: skip
        assert key in data
    # Above the critical speed the linear model has no steady state: null metrics.
    unstable = step_response(oversteer_car, 35.0, 0.001, model="linear", end_time=2.0)
    assert math.isnan(unstable.yaw_rate_response_time)
    assert unstable.to_json_dict()["yaw_rate_response_time"] is None
    assert unstable.warnings


@pytest.mark.parametrize(
    ("arguments", "parameter"),
    [
        ({"steer_amplitude": 0.0}, "steer_amplitude"),
        ({"steer_amplitude": -0.01}, "steer_amplitude"),
        ({"ramp_time": 2.0}, "ramp_time"),
        ({"end_time": 0.1}, "end_time"),
        ({"sample_time": 1.0}, "sample_time"),
        ({"model": "both"}, "model"),
    ],
)
def test_bad_input(car, arguments, parameter):
    values = {"speed": 20.0, "steer_amplitude": 0.01, **arguments}
    with pytest.raises(VdlabInputError) as raised:
        step_response(car, **values)
    assert raised.value.parameter == parameter


def test_a_ramp_shorter_than_a_steer_table_allows_is_refused_by_its_name(car):
    # the ramp is a two-instant steer table, whose instants are at least 1 µs apart
    with pytest.raises(ParameterError, match=r"^ramp_time = 1e-300 s is not allowed; give 0"):
        step_response(car, 20.0, math.radians(1.0), model="linear", ramp_time=1e-300)
    shortest = step_response(car, 20.0, math.radians(1.0), model="linear", ramp_time=1e-6)
    assert shortest.reference_time == pytest.approx(0.5e-6)
