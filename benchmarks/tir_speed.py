"""Speed of the Magic Formula evaluator: 10,000 (kappa, alpha) points of MF 6.1 combined slip.

Target: under 5 ms for the 10,000 points (Fx, Fy, Mx, My, Mz). Baseline run side by side
in the same process: the same combined Fx and Fy written in plain numpy (vectorised
array operations, no moments). Run: ``uv run python benchmarks/tir_speed.py``.

The API path is the numpy evaluation of the kernels' equations (``mf_kernels.
tyre_forces_numpy``); the numba loop over points (``evaluate_points``, libm's scalar
transcendental functions, one point at a time) is printed for comparison: simulation
loops call the kernels one point at a time, where numpy cannot help.
"""

from __future__ import annotations

import numpy as np

from _timing import best_of
from vdlab.tyres import mf_kernels
from vdlab.tyres.magic_formula import load_tir_preset


def numpy_combined(p, kappa, alpha, fz):
    """MF 6.1 combined Fx, Fy (ISO-W) at zero camber and nominal pressure, plain numpy."""
    fz0 = p["FNOMIN"]
    dfz = (fz - fz0) / fz0
    a = np.tan(alpha)
    kx = kappa + p["PHX1"] + p["PHX2"] * dfz
    mux = p["PDX1"] + p["PDX2"] * dfz
    kxk = fz * (p["PKX1"] + p["PKX2"] * dfz) * np.exp(p["PKX3"] * dfz)
    ex = np.minimum(
        (p["PEX1"] + p["PEX2"] * dfz + p["PEX3"] * dfz**2) * (1 - p["PEX4"] * np.sign(kx)), 1
    )
    bx = kxk / (p["PCX1"] * mux * fz)
    fx0 = mux * fz * np.sin(p["PCX1"] * np.arctan(bx * kx - ex * (bx * kx - np.arctan(bx * kx))))
    fx0 += fz * (p["PVX1"] + p["PVX2"] * dfz)
    kya = p["PKY1"] * fz0 * np.sin(p["PKY4"] * np.arctan(fz / fz0 / p["PKY2"]))
    ay = a + p["PHY1"] + p["PHY2"] * dfz
    muy = p["PDY1"] + p["PDY2"] * dfz
    ey = np.minimum((p["PEY1"] + p["PEY2"] * dfz) * (1 - p["PEY3"] * np.sign(ay)), 1)
    by = kya / (p["PCY1"] * muy * fz)
    fy0 = muy * fz * np.sin(p["PCY1"] * np.arctan(by * ay - ey * (by * ay - np.arctan(by * ay))))
    fy0 += fz * (p["PVY1"] + p["PVY2"] * dfz)

    def weight(b, c, e, x):
        return np.cos(c * np.arctan(b * x - e * (b * x - np.arctan(b * x))))

    bxa = p["RBX1"] * np.cos(np.arctan(p["RBX2"] * kappa))
    exa = np.minimum(p["REX1"] + p["REX2"] * dfz, 1)
    gxa = weight(bxa, p["RCX1"], exa, a + p["RHX1"]) / weight(bxa, p["RCX1"], exa, p["RHX1"])
    byk = p["RBY1"] * np.cos(np.arctan(p["RBY2"] * (a - p["RBY3"])))
    eyk, shyk = np.minimum(p["REY1"] + p["REY2"] * dfz, 1), p["RHY1"] + p["RHY2"] * dfz
    gyk = weight(byk, p["RCY1"], eyk, kappa + shyk) / weight(byk, p["RCY1"], eyk, shyk)
    dvyk = muy * fz * (p["RVY1"] + p["RVY2"] * dfz) * np.cos(np.arctan(p["RVY4"] * a))
    svyk = dvyk * np.sin(p["RVY5"] * np.arctan(p["RVY6"] * kappa))
    return gxa * fx0, gyk * fy0 + svyk


def main() -> None:
    tyre = load_tir_preset("vdlab-example-mf61")
    kappa, alpha = np.meshgrid(np.linspace(-0.5, 0.5, 100), np.radians(np.linspace(-15, 15, 100)))
    kappa, alpha = kappa.ravel(), alpha.ravel()
    load = tyre.nominal_load
    fz = np.full(kappa.size, load)
    version, coefficients = tyre.kernel_arguments()
    gamma, pressure, speed = (
        np.zeros(kappa.size),
        np.full(kappa.size, 220e3),
        np.full(kappa.size, 16.7),
    )
    out = mf_kernels.empty_output(kappa.size)

    def kernel_loop():
        mf_kernels.evaluate_points(
            version, coefficients, kappa, alpha, gamma, fz, pressure, speed, True, out
        )

    def api_call():
        tyre.forces(kappa, alpha, 0.0, load)

    parameters = tyre.tir.parameters

    def numpy_baseline():
        numpy_combined(parameters, kappa, alpha, fz)

    api_call()  # compile or load the kernels
    kernel_loop()
    numpy_baseline()
    fx, fy = numpy_combined(parameters, kappa, alpha, fz)
    assert np.allclose(out[0], fx, atol=1e-6) and np.allclose(out[1], -fy, atol=1e-6)
    repeats = 50
    kernel = best_of(kernel_loop, repeats)
    api = best_of(api_call, repeats)
    baseline = best_of(numpy_baseline, repeats)
    print(f"10,000 points of MF 6.1 combined slip (best of {repeats}):")
    print(f"  numba kernel loop, Fx Fy Mx My Mz:         {kernel * 1e3:7.3f} ms")
    print(f"  MagicFormulaTyre.forces (checks, ranges):  {api * 1e3:7.3f} ms   (target < 5 ms)")
    print(f"  plain numpy baseline, Fx and Fy only:      {baseline * 1e3:7.3f} ms")
    print(f"  kernel / numpy baseline: {kernel / baseline:.2f}; API / numpy: {api / baseline:.2f}")


if __name__ == "__main__":
    main()
