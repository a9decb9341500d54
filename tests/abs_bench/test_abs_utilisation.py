"""The UNECE R13 Annex 13 adhesion-utilisation test on the rig [7]."""

import numpy as np
import pytest

from vdlab.abs_bench import adhesion_utilisation, simulate
from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.utilisation import R13_MINIMUM_EPSILON, adhesion_coefficient, braking_rate
from vdlab.errors import ParameterError


class _Run:
    """A synthetic run: a constant deceleration from v0 (only what braking_rate reads)."""

    def __init__(self, rig, deceleration, dt=1e-3):
        self.parameters = rig
        self.time = np.arange(0.0, rig.initial_speed / deceleration + 0.1, dt)
        self.vehicle_speed = np.maximum(rig.initial_speed - deceleration * self.time, 0.0)


def test_braking_rate_of_a_constant_deceleration(paper_rig):
    # z = M a / sum(Fz) = 2000 kg * 6 m/s^2 / 15000 N = 0.8, whatever the window; R13's
    # 0.566 / t: from 40 to 20 km/h at 6 m/s^2, t = 5.556 / 6 = 0.926 s, z = 0.611 in g
    # units, times M g / sum(Fz) = 1.308 gives 0.8 too
    assert braking_rate(_Run(paper_rig, 6.0)) == pytest.approx(0.8, rel=1e-9)


@pytest.mark.parametrize("name", ["drum", "asphalt-dry", "snow", "mathworks-table"])
def test_k_peak_is_the_friction_peak_for_equal_wheels(paper_rig, name):
    rig = apply_conditions(paper_rig, surface=name, end_time=60.0)
    k_peak, lock_pressure, runs = adhesion_coefficient(rig)
    mu_peak = rig.friction.peak()[1]
    drag = rig.drag_torque / rig.drum_radius / (6 * 2500.0)
    # equal wheels at the best constant pressure pass at most mu_peak each, plus the drag;
    # the sweep stops within 5 mbar of the lock pressure and the wheels' inertia takes
    # I a / R^2 (0.2 % here): 2 % below the peak at most
    assert 0.98 * mu_peak <= k_peak <= mu_peak + drag + 1e-9
    assert lock_pressure is not None and runs < 20


def test_uneven_loads_lower_k(paper_rig):
    # the light wheel locks first: R13's k is limited by it
    even = adhesion_coefficient(paper_rig)[0]
    uneven = adhesion_coefficient(apply_conditions(paper_rig, wheel_loads={"1l": 1500.0}))[0]
    assert uneven < even


def test_the_paper_rig_meets_r13_with_margin(paper_rig):
    result = adhesion_utilisation(paper_rig)
    assert result.epsilon == pytest.approx(result.z_abs / result.k_peak, rel=1e-12)
    assert result.epsilon >= R13_MINIMUM_EPSILON
    assert result.epsilon >= 0.80
    assert result.surface == "drum"
    assert set(result.to_json_dict()) >= {"k_peak", "z_abs", "epsilon", "surface"}


def test_abs_rate_is_what_the_run_shows(paper_rig):
    # z_abs from the ABS run's own window, the same function as for a constant pressure
    result = adhesion_utilisation(paper_rig)
    run = simulate(paper_rig)
    assert result.z_abs == pytest.approx(braking_rate(run), rel=1e-9)


def test_a_run_that_does_not_reach_the_window_is_refused(paper_rig):
    with pytest.raises(ParameterError, match="end_time"):
        adhesion_utilisation(paper_rig, end_time=0.2)


def test_a_pressure_below_the_lock_pressure_is_refused(paper_rig):
    # R13 measures z_AL with a full application; below the lock pressure the ECU has
    # nothing to regulate and "z_abs" would be the constant-pressure rate (about 0.6 k)
    lock_pressure = adhesion_coefficient(paper_rig)[1]
    with pytest.raises(ParameterError, match=r"^control_pressure = 2 bar .* lock pressure"):
        adhesion_utilisation(paper_rig, pneumatics__control_pressure=2.0e5)
    assert lock_pressure > 2.0e5
