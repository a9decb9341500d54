"""The Magic Formula evaluator of .tir files: hand-checked values, a second implementation,
ISO-W/SAE signs, symmetry, mirroring, axles, the friction bound, validity handling, kernels.

No independent evaluation of these files published as numbers was found (MFeval's and
TNO's validations publish agreement, not values). The second method is therefore the
numpy re-implementation below of MF 6.1's pure and combined Fx and Fy, written from
[2] 3rd ed. eqs. (4.E9)-(4.E30) and (4.E50)-(4.E67) without the package's code.
"""

import math
from importlib import resources

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from vdlab.errors import ParameterError, UnknownNameError
from vdlab.tyres import mf_kernels
from vdlab.tyres.magic_formula import MagicFormulaTyre, list_tir_presets, load_tir_preset
from vdlab.tyres.tir import parse_tir_text

EXAMPLE = "vdlab-example-mf61"
CHRONO = "chrono-mf-185-80r14"
EXAMPLE_TEXT = (
    resources.files("vdlab").joinpath("presets/tir/vdlab-example-mf61.tir").read_text("utf-8")
)
# The shifts and asymmetric terms of the example file, zeroed to make a symmetric tyre.
ASYMMETRIC = (
    "PHX1 PHX2 PVX1 PVX2 PEX4 RHX1 PHY1 PHY2 PVY1 PVY2 PEY3 RBY3 RHY1 RHY2 RVY1 RVY2 "
    "RVY3 QHZ1 QHZ2 QHZ3 QHZ4 QSX1 QDZ6 QDZ7 SSZ1 SSZ2 QEZ4 QEZ5"
).split()


def _with(text, **changes):
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        lines.append(f"{key} = {changes[key]}" if key in changes else line)
    return "\n".join(lines) + "\n"


SYMMETRIC_TEXT = _with(EXAMPLE_TEXT, TYRESIDE="'UNKNOWN'", **dict.fromkeys(ASYMMETRIC, 0))


@pytest.fixture(scope="module")
def example():
    return load_tir_preset(EXAMPLE)


@pytest.fixture(scope="module")
def chrono():
    return load_tir_preset(CHRONO)


@pytest.fixture(scope="module")
def symmetric():
    return MagicFormulaTyre(parse_tir_text(SYMMETRIC_TEXT, "symmetric.tir"))


def test_presets_are_listed():
    assert list_tir_presets() == [CHRONO, EXAMPLE]
    with pytest.raises(UnknownNameError, match="tyre_preset = 'nope' is not known"):
        load_tir_preset("nope")


def test_cornering_stiffness_at_nominal_load_by_hand(example, chrono):
    # MF 6.1 (4.E25) at Fz = FNOMIN, zero camber, nominal pressure, neutral scaling:
    # Kya = PKY1 FNOMIN sin(PKY4 atan(1 / PKY2)) = -18 * 4000 * sin(2 atan(1 / 2.2)),
    # 2 atan(0.454545) = 0.851966 rad, sin = 0.753425 -> -54246.6 N/rad; SAE sign: +.
    assert example.cornering_stiffness() == pytest.approx(54246.575, rel=1e-7)
    assert example.cornering_stiffness() == pytest.approx(
        18 * 4000 * math.sin(2 * math.atan(1 / 2.2)),
        rel=1e-14,  # rounding only
    )
    # MF 5.2 ([2] 2nd ed. (4.E25)): PKY1 FNOMIN sin(2 atan(Fz / (PKY2 FNOMIN))),
    # 12.536 * 3800 * sin(2 atan(1 / 1.3856)) = 47636.8 * 0.949074 = 45211.0 N/rad.
    assert chrono.cornering_stiffness() == pytest.approx(45211.02, rel=1e-6)
    # At twice the nominal load: 12.536 * 3800 * sin(2 atan(2 / 1.3856)) = 47211.0 * ...
    assert chrono.cornering_stiffness(7600.0) == pytest.approx(
        12.536 * 3800 * math.sin(2 * math.atan(2 / 1.3856)), rel=1e-14
    )


def test_pressure_and_camber_enter_the_cornering_stiffness_by_hand(example):
    # dpi = (250000 - 220000) / 220000 = 0.136364; (4.E25) with PPY1 = 0.4, PPY2 = 1:
    # Kya = 18 * 4000 * (1 + 0.4 dpi) sin(2 atan(1 / (2.2 (1 + dpi)))).
    dpi = 30000 / 220000
    expected = 18 * 4000 * (1 + 0.4 * dpi) * math.sin(2 * math.atan(1 / (2.2 * (1 + dpi))))
    assert example.cornering_stiffness(pressure=250000.0) == pytest.approx(expected, rel=1e-14)
    # Camber 0.05 rad: gamma* = sin(0.05); factor (1 - PKY3 |g*|) and PKY2 + PKY5 g*^2.
    g = math.sin(0.05)
    expected = 18 * 4000 * (1 - 0.3 * g) * math.sin(2 * math.atan(1 / (2.2 + 10 * g * g)))
    assert example.cornering_stiffness(camber=0.05) == pytest.approx(expected, rel=1e-14)


def test_slip_stiffness_and_peak_friction_by_hand(example, chrono):
    # (4.E15) at dfz = 0: Kxk = FNOMIN PKX1 = 4000 * 24 = 96000 N; (4.E13): mu_x = PDX1.
    assert example.slip_stiffness() == pytest.approx(96000.0, rel=1e-15)
    assert example.peak_friction() == pytest.approx((1.15, 1.05), rel=1e-15)
    # At 8000 N: dfz = 1, Kxk = 8000 (24 + 5) e^-0.1 = 209920.3 N; mu = PDX1 + PDX2.
    assert example.slip_stiffness(8000.0) == pytest.approx(8000 * 29 * math.exp(-0.1), rel=1e-14)
    assert example.peak_friction(8000.0) == pytest.approx((1.05, 0.90), rel=1e-14)
    assert chrono.slip_stiffness() == pytest.approx(3800 * 19.733, rel=1e-15)


def test_relaxation_lengths_by_hand(example, chrono):
    # MF 5.2: sigma_kappa = PTX1 R0 at FNOMIN = 1.9021 * 0.376 = 0.71519 m;
    # sigma_alpha = PTY1 sin(2 atan(1 / PTY2)) R0 = 1.8473 * 0.812833 * 0.376 = 0.564647 m.
    assert chrono.relaxation_lengths() == pytest.approx(
        (1.9021 * 0.376, 1.8473 * math.sin(2 * math.atan(1 / 1.9465)) * 0.376), rel=1e-14
    )
    # MF 6.1: Kxk / Cx = 96000 / 350000 and Kya / Cy = 54246.575 / 150000 at p = p0.
    assert example.relaxation_lengths() == pytest.approx(
        (96000 / 350000, 54246.57534246575 / 150000), rel=1e-12
    )


def _reference_mf61(p, kappa, alpha, gamma, fz, pressure, combined):
    """numpy MF 6.1 Fx, Fy in ISO-W, from [2] 3rd ed. (4.E9)-(4.E67), neutral scaling."""
    fz0 = p["FNOMIN"]
    dfz, dpi = (fz - fz0) / fz0, (pressure - p["NOMPRES"]) / p["NOMPRES"]
    a, g = np.tan(alpha), np.sin(gamma)
    # pure longitudinal
    kx = kappa + p["PHX1"] + p["PHX2"] * dfz
    mux = (p["PDX1"] + p["PDX2"] * dfz) * (1 + p["PPX3"] * dpi + p["PPX4"] * dpi**2)
    mux = mux * (1 - p["PDX3"] * gamma**2)
    kxk = fz * (p["PKX1"] + p["PKX2"] * dfz) * np.exp(p["PKX3"] * dfz)
    kxk = kxk * (1 + p["PPX1"] * dpi + p["PPX2"] * dpi**2)
    ex = (p["PEX1"] + p["PEX2"] * dfz + p["PEX3"] * dfz**2) * (1 - p["PEX4"] * np.sign(kx))
    ex = np.minimum(ex, 1)
    bx = kxk / (p["PCX1"] * mux * fz)
    fx0 = mux * fz * np.sin(p["PCX1"] * np.arctan(bx * kx - ex * (bx * kx - np.arctan(bx * kx))))
    fx0 = fx0 + fz * (p["PVX1"] + p["PVX2"] * dfz)
    # pure lateral
    kya = p["PKY1"] * fz0 * (1 + p["PPY1"] * dpi) * (1 - p["PKY3"] * abs(g))
    kya = kya * np.sin(
        p["PKY4"] * np.arctan(fz / fz0 / ((p["PKY2"] + p["PKY5"] * g**2) * (1 + p["PPY2"] * dpi)))
    )
    kyg = fz * (p["PKY6"] + p["PKY7"] * dfz) * (1 + p["PPY5"] * dpi)
    svyg = fz * (p["PVY3"] + p["PVY4"] * dfz) * g
    shy = p["PHY1"] + p["PHY2"] * dfz + (kyg * g - svyg) / kya
    svy = fz * (p["PVY1"] + p["PVY2"] * dfz) + svyg
    ay = a + shy
    muy = (p["PDY1"] + p["PDY2"] * dfz) * (1 + p["PPY3"] * dpi + p["PPY4"] * dpi**2)
    muy = muy * (1 - p["PDY3"] * g**2)
    ey = (p["PEY1"] + p["PEY2"] * dfz) * (
        1 + p["PEY5"] * g**2 - (p["PEY3"] + p["PEY4"] * g) * np.sign(ay)
    )
    ey = np.minimum(ey, 1)
    by = kya / (p["PCY1"] * muy * fz)
    fy0 = muy * fz * np.sin(p["PCY1"] * np.arctan(by * ay - ey * (by * ay - np.arctan(by * ay))))
    fy0 = fy0 + svy
    if not combined:
        return fx0, fy0

    def weight(b, c, e, x):
        return np.cos(c * np.arctan(b * x - e * (b * x - np.arctan(b * x))))

    bxa = (p["RBX1"] + p["RBX3"] * g**2) * np.cos(np.arctan(p["RBX2"] * kappa))
    exa = min(p["REX1"] + p["REX2"] * dfz, 1)
    gxa = weight(bxa, p["RCX1"], exa, a + p["RHX1"]) / weight(bxa, p["RCX1"], exa, p["RHX1"])
    byk = (p["RBY1"] + p["RBY4"] * g**2) * np.cos(np.arctan(p["RBY2"] * (a - p["RBY3"])))
    eyk, shyk = min(p["REY1"] + p["REY2"] * dfz, 1), p["RHY1"] + p["RHY2"] * dfz
    gyk = weight(byk, p["RCY1"], eyk, kappa + shyk) / weight(byk, p["RCY1"], eyk, shyk)
    dvyk = (
        muy * fz * (p["RVY1"] + p["RVY2"] * dfz + p["RVY3"] * g) * np.cos(np.arctan(p["RVY4"] * a))
    )
    svyk = dvyk * np.sin(p["RVY5"] * np.arctan(p["RVY6"] * kappa))
    return gxa * fx0, gyk * fy0 + svyk


@pytest.mark.parametrize("combined", [True, False])
@pytest.mark.parametrize(("load", "camber", "pressure"), [(4000, 0, 220e3), (6500, 0.06, 260e3)])
def test_forces_agree_with_a_second_implementation(example, combined, load, camber, pressure):
    kappa, alpha = np.meshgrid(np.linspace(-0.4, 0.4, 17), np.radians(np.linspace(-14, 14, 15)))
    got = example.forces(kappa, alpha, camber, load, pressure=pressure, combined=combined)
    fx_iso, fy_iso = _reference_mf61(
        example.tir.parameters, kappa, alpha, camber, load, pressure, combined
    )
    # Same formulas, different operation order: agreement to 1e-9 of the peak force bounds
    # the rounding (1e-16 relative) times the conditioning of the nested atan/sin chain.
    scale = 1.2 * load
    assert np.max(np.abs(got.fx - fx_iso)) < 1e-9 * scale
    assert np.max(np.abs(got.fy - (-fy_iso))) < 1e-9 * scale  # SAE fy = -ISO Fy


def test_sae_signs_on_both_sides_of_the_conversion(example, chrono):
    for tyre in (example, chrono):
        version, c = tyre.kernel_arguments()
        alpha = math.radians(3)
        iso = mf_kernels.iso_forces(
            version, c, 0.0, alpha, 0.0, tyre.nominal_load, 220e3, 16.7, True
        )
        sae = tyre.forces(slip_angle=alpha)
        # ISO-W (y left, z up): a positive slip angle gives Fy < 0 and an aligning Mz > 0;
        # SAE (y right, z down): Fy > 0 (force to the right), Mz < 0 (turns the nose back).
        assert iso[1] < 0 and iso[4] > 0
        assert sae.fy > 0 and sae.mz < 0
        assert (sae.fx, sae.fy, sae.mx, sae.my, sae.mz) == pytest.approx(
            (iso[0], -iso[1], iso[2], -iso[3], -iso[4]), rel=1e-15
        )
        rolling = tyre.forces()
        assert rolling.my > 0  # rolling resistance: iso My < 0, SAE My > 0
        assert tyre.forces(slip_ratio=0.1).fx > 0 > tyre.forces(slip_ratio=-0.1).fx
        # Positive camber (top to the right) pushes to the right: MF 6.1's Kyg0 < 0 in ISO.
    assert example.forces(camber=0.05).fy - example.forces().fy > 0


def test_a_symmetric_tyre_has_odd_lateral_and_even_longitudinal_curves(symmetric):
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 13), np.radians(np.linspace(-12, 12, 9)))
    plus = symmetric.forces(kappa, alpha)
    minus = symmetric.forces(kappa, -alpha)
    # Without shifts and sign-dependent terms: Fy, Mz, Mx odd in alpha; Fx, My even.
    # The tolerance is rounding: 1e-9 N of forces of 4 kN.
    for name in ("fy", "mz", "mx"):
        assert np.max(np.abs(plus.columns[name] + minus.columns[name])) < 1e-9
    for name in ("fx", "my"):
        assert np.max(np.abs(plus.columns[name] - minus.columns[name])) < 1e-9
    assert np.max(np.abs(symmetric.forces(slip_angle=0.0).fy)) < 1e-9


def test_mounting_on_the_other_side_mirrors_the_lateral_curves(example):
    alpha = np.radians(np.linspace(-10, 10, 11))
    left = example.forces(slip_angle=alpha, camber=0.02, slip_ratio=0.05, side="left")
    right = example.forces(slip_angle=-alpha, camber=-0.02, slip_ratio=0.05, side="right")
    assert np.allclose(left.fy, example.forces(slip_angle=alpha, camber=0.02, slip_ratio=0.05).fy)
    for name in ("fy", "mz", "mx"):
        assert np.allclose(right.columns[name], -left.columns[name], rtol=0, atol=1e-9)
    assert np.allclose(right.fx, left.fx, rtol=0, atol=1e-9)
    with pytest.raises(UnknownNameError, match="side = 'middle'"):
        example.forces(side="middle")


def test_an_axle_is_two_tyres_one_mirrored(example, symmetric):
    axle = example.axle(7000.0)
    assert axle.cornering_stiffness == pytest.approx(2 * example.cornering_stiffness(3500.0))
    alpha = np.radians([-4.0, 0.0, 2.5])
    left = example.forces(slip_angle=alpha, load=3500.0, combined=False, side="left").fy
    right = example.forces(slip_angle=alpha, load=3500.0, combined=False, side="right").fy
    assert axle.lateral_force(alpha) == pytest.approx(left + right, rel=1e-13)
    # one tyre mirrored: the axle curve is odd even though each tyre's is not
    assert axle.lateral_force(0.03) == pytest.approx(-axle.lateral_force(-0.03), rel=1e-13)
    # a file without a side: both tyres as measured
    plain = symmetric.axle(7000.0)
    single = symmetric.forces(slip_angle=0.04, load=3500.0, combined=False).fy
    assert plain.lateral_force(0.04) == pytest.approx(2 * single, rel=1e-13)
    version, c, load = axle.kernel_arguments()
    assert mf_kernels.axle_lateral_force(version, c, 0.03, load) == axle.lateral_force(0.03)


def test_kernels_match_the_vectorised_evaluator(example, chrono):
    for tyre in (example, chrono):
        version, c = tyre.kernel_arguments()
        fz = 0.8 * tyre.nominal_load
        pure = tyre.forces(slip_angle=0.07, slip_ratio=-0.2, load=fz, combined=False)
        assert mf_kernels.lateral_force(version, c, 0.07, fz) == pytest.approx(pure.fy, rel=1e-14)
        assert mf_kernels.longitudinal_force(version, c, -0.2, fz) == pytest.approx(
            pure.fx, rel=1e-14
        )
        # braking slip s = -kappa, braking force = -Fx > 0
        assert mf_kernels.braking_force(version, c, 0.2, fz) == pytest.approx(-pure.fx, rel=1e-14)
        assert mf_kernels.braking_force(version, c, 0.2, fz) > 0
        assert mf_kernels.lateral_force(version, c, 0.07, 0.0) == 0.0  # wheel off the ground


@pytest.mark.parametrize("name", [EXAMPLE, CHRONO])
def test_a_shared_load_evaluated_once_gives_the_per_point_values(name):
    # A load and camber the same at every point are evaluated once (as numbers); one
    # different last point makes them arrays evaluated per point. Both must agree: the
    # same operations on the same values, so only numpy's scalar and SIMD transcendental
    # loops may differ (a few ulp): 1e-13 of the largest force or moment bounds it.
    tyre = load_tir_preset(name)
    kappa, alpha = np.meshgrid(np.linspace(-0.6, 0.6, 25), np.radians(np.linspace(-20, 20, 25)))
    kappa, alpha = np.append(kappa.ravel(), 0.1), np.append(alpha.ravel(), 0.05)
    for camber in (0.0, 0.04):
        loads = np.full(kappa.size, 0.9 * tyre.nominal_load)
        cambers = np.full(kappa.size, camber)
        shared = tyre.forces(kappa, alpha, cambers, loads)
        loads[-1], cambers[-1] = 1.1 * tyre.nominal_load, camber + 0.01
        per_point = tyre.forces(kappa, alpha, cambers, loads)
        for column in ("fx", "fy", "mx", "my", "mz"):
            one, other = shared.columns[column][:-1], per_point.columns[column][:-1]
            assert np.max(np.abs(one - other)) <= 1e-13 * np.max(np.abs(other)), column
        assert shared.fy[-1] != per_point.fy[-1]  # the last point did change


def test_cornering_stiffness_is_the_slope_of_the_curve(symmetric):
    # Second method: central difference of Fy at alpha = 0 (no shifts), step 1e-5 rad:
    # truncation ~ Fy''' h^2 / 6, relative 1e-9; rounding 1e-16 * 4e3 / 1e-5 = 4e-8 N/rad.
    h = 1e-5
    slope = (symmetric.forces(slip_angle=h).fy - symmetric.forces(slip_angle=-h).fy) / (2 * h)
    assert slope == pytest.approx(symmetric.cornering_stiffness(), rel=1e-7)
    dk = 1e-6
    slope_x = (symmetric.forces(slip_ratio=dk).fx - symmetric.forces(slip_ratio=-dk).fx) / (2 * dk)
    assert slope_x == pytest.approx(symmetric.slip_stiffness(), rel=1e-7)


@pytest.mark.parametrize("name", [EXAMPLE, CHRONO])
def test_combined_forces_stay_inside_the_friction_circle(name):
    tyre = load_tir_preset(name)
    p = tyre.coefficient
    kappa, alpha, load = np.meshgrid(
        np.linspace(-1, 1, 81), np.radians(np.linspace(-25, 25, 51)), [0.5, 1.0, 1.5, 2.0]
    )
    load = load * tyre.nominal_load
    forces = tyre.forces(kappa, alpha, 0.0, load)
    mu = np.vectorize(lambda fz: max(tyre.peak_friction(fz)))(load)
    # The weighting functions G_xa, G_yk <= 1 scale the pure curves, whose peaks are
    # mu Fz; what they do not scale are the vertical shifts SVx, SVy (4.E18), (4.E29) and
    # the kappa-induced side force, at most |DVyk| = mu_y Fz |RVY1 + RVY2 dfz| (4.E67).
    # The resultant must stay inside mu Fz plus those shifts (measured: 1.015 mu Fz for
    # the example file, 1.035 mu Fz for the Chrono file at half load).
    dfz = (load - p("FNOMIN")) / p("FNOMIN")
    shifts = load * (
        abs(p("PVX1") + p("PVX2") * dfz)
        + abs(p("PVY1") + p("PVY2") * dfz)
        + mu * abs(p("RVY1") + p("RVY2") * dfz)
    )
    resultant = np.hypot(forces.fx, forces.fy)
    assert np.all(resultant <= mu * load + shifts)
    assert np.max(resultant / (mu * load)) > 0.95  # the grid reaches the friction limit
    assert np.max(resultant / (mu * load)) < 1.04


def test_validity_ranges_are_reported_not_clipped(example):
    alpha = np.array([0.4, 0.5, 0.55, 0.6])  # ALPMAX = 0.5
    forces = example.forces(slip_angle=alpha, load=[50.0, 4000.0, 4000.0, 12000.0])
    assert forces.out_of_range == {"slip_angle": 2, "load": 2}
    assert (
        "slip_angle: 2 point(s) outside the file's validity range [-0.5, 0.5] rad"
        in (forces.warnings()[1])
    )
    assert forces.fy[2] != pytest.approx(forces.fy[1], rel=1e-3)  # not the value at the edge
    assert example.forces(slip_angle=0.1).out_of_range == {}
    assert example.forces(pressure=320e3).out_of_range == {"pressure": 1}


def test_bad_inputs_are_one_line(example, chrono):
    with pytest.raises(ParameterError, match=r"^load = -1 N is not allowed"):
        example.forces(load=-1.0)
    with pytest.raises(ParameterError, match=r"^slip_angle = nan is not allowed"):
        example.forces(slip_angle=float("nan"))
    with pytest.raises(ParameterError, match=r"^slip_angle = 1.6 rad is not allowed"):
        example.forces(slip_angle=1.6)
    with pytest.raises(ParameterError, match=r"^pressure = 200000 Pa is not used: MF 5.2"):
        chrono.forces(pressure=2e5)
    with pytest.raises(ParameterError, match=r"^pressure = 0 Pa is not allowed"):
        example.forces(pressure=0.0)


@given(
    kappa=st.floats(-1, 1),
    alpha=st.floats(-0.5, 0.5),
    gamma=st.floats(-0.1, 0.1),
    load=st.floats(100, 10000),
    pressure=st.floats(180e3, 300e3),
    speed=st.floats(0.1, 60),
)
def test_finite_inputs_in_range_give_finite_outputs(kappa, alpha, gamma, load, pressure, speed):
    for tyre, p in ((EXAMPLE_TYRE, pressure), (CHRONO_TYRE, None)):
        forces = tyre.forces(kappa, alpha, gamma, load, pressure=p, speed=speed)
        for name in ("fx", "fy", "mx", "my", "mz"):
            assert np.isfinite(forces.columns[name]).all(), name


EXAMPLE_TYRE = load_tir_preset(EXAMPLE)
CHRONO_TYRE = load_tir_preset(CHRONO)
