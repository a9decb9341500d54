"""Longitudinal (braking) friction–slip curves μ(s), vectorised and numba-compiled.

Braking slip is the paper's ``s = (v - ω R) / v`` (section 2.3): 0 when the wheel rolls
freely, 1 when it is locked. The friction coefficient ``μ(s) = F_x / F_z`` [-] is positive
for braking slip and the braking force opposes the motion of the road surface.

Three families, each one :class:`FrictionCurve`:

- ``burckhardt``: ``μ(s) = c1 (1 - exp(-c2 s)) - c3 s`` with its published surface table
  (:data:`BURCKHARDT_SURFACES`) and a ``drum`` surface calibrated for the paper's rig;
- ``magic-formula``: the simple Magic Formula ``D sin(C atan(B s - E (B s - atan(B s))))``;
- ``table``: a user table of (slip, μ) points, linearly interpolated.

The numerical core of the ABS lab evaluates the curves inside numba kernels; a curve is
handed to them as ``(kind code, coefficient array)`` by :meth:`FrictionCurve.packed`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from vdlab.errors import ParameterError, UnknownNameError
from vdlab.validation import ParameterRange, require_finite

FRICTION_MODELS = ("burckhardt", "magic-formula", "table")
"""Model families accepted by :class:`FrictionCurve`."""

KIND_BURCKHARDT = 0
KIND_MAGIC_FORMULA = 1
KIND_TABLE = 2
_KIND_CODES = {
    "burckhardt": KIND_BURCKHARDT,
    "magic-formula": KIND_MAGIC_FORMULA,
    "table": KIND_TABLE,
}

BURCKHARDT_SURFACES: dict[str, tuple[float, float, float]] = {
    # Burckhardt (1993), Fahrwerktechnik: Radschlupf-Regelsysteme, as reproduced in
    # Kiencke & Nielsen, Automotive Control Systems (table of c1, c2, c3).
    "asphalt-dry": (1.2801, 23.99, 0.52),
    "asphalt-wet": (0.857, 33.822, 0.347),
    "snow": (0.1946, 94.129, 0.0646),
    "ice": (0.05, 306.39, 0.0),
    # Same table, values not cross-checked against a second source.
    "concrete-dry": (1.1973, 25.168, 0.5373),
    "cobblestone-dry": (1.3713, 6.4565, 0.6691),
    "cobblestone-wet": (0.4004, 33.708, 0.1204),
    # Calibrated for the paper's rig (tyre on a steel drum made of a truck rim): a high
    # peak (μ_max = 0.871 at s = 0.119) and a very low locked-wheel friction (μ(1) = 0.150),
    # so that a locked stop takes about 12 s and an ABS stop about 2.5 s from the same speed
    # (paper section 2.3; the reasoning is in docs/abs.md and presets/abs/paper-rig.toml).
    "drum": (1.0, 30.0, 0.85),
}
"""Burckhardt coefficients ``(c1 [-], c2 [-], c3 [-])`` per surface name."""

MAGIC_FORMULA_DRY = (10.0, 1.9, 1.0, 0.97)
"""Longitudinal dry-tarmac Magic Formula ``(B, C, D, E)`` quoted from MathWorks'
"Tire-Road Interaction (Magic Formula)" page (peak 1.0 near s = 0.18)."""

MATHWORKS_ABS_TABLE = (
    tuple(round(0.05 * i, 2) for i in range(21)),
    (0, 0.4, 0.8, 0.97, 1.0, 0.98, 0.96, 0.94, 0.92, 0.9, 0.88)
    + (0.855, 0.83, 0.81, 0.79, 0.77, 0.75, 0.73, 0.72, 0.71, 0.7),
)
"""μ–slip table of MathWorks' single-wheel ABS example (``sldemo_absbrake``):
slip 0:0.05:1 and the friction coefficient at each."""

SURFACE_NAMES = tuple(BURCKHARDT_SURFACES) + ("magic-formula-dry", "mathworks-table")
"""Every name accepted by :func:`surface`."""

COEFFICIENT_RANGES = {
    r.name: r
    for r in (
        ParameterRange("c1", 0.0, 3.0, "", low_inclusive=False,
                       reason="Burckhardt's asymptote; the published surfaces have 0.05-1.4 "
                       "[5] [4], no tyre reaches 3"),
        ParameterRange("c2", 0.0, 1000.0, "", low_inclusive=False,
                       reason="Burckhardt's shape factor; the published set spans 6-306 [4]"),
        ParameterRange("c3", 0.0, 3.0, "",
                       reason="Burckhardt's fall-off; 0-0.67 in the published set [4]"),
        ParameterRange("B", 0.0, 100.0, "", low_inclusive=False,
                       reason="Magic Formula stiffness factor; about 10 for tyres [2] [14]"),
        ParameterRange("C", 0.0, 3.0, "", low_inclusive=False,
                       reason="Magic Formula shape factor; 1.3-1.9 for tyres [2]"),
        ParameterRange("D", 0.0, 3.0, "", low_inclusive=False,
                       reason="Magic Formula peak friction coefficient; no tyre reaches 3"),
        ParameterRange("E", -10.0, 1.0, "",
                       reason="Magic Formula curvature factor; E <= 1 keeps the curve "
                       "single-valued [2]"),
        ParameterRange("mu", 0.0, 3.0, "",
                       reason="a table's friction coefficients: non-negative, below 3"),
    )
}  # fmt: skip
"""Ranges of the friction curves' coefficients, each with its reason."""

MAX_TABLE_POINTS = 1000
"""Most (slip, μ) points a friction table may have (a measured curve needs tens)."""


@dataclass(frozen=True)
class FrictionCurve:
    """A friction–slip curve μ(s) for braking.

    Parameters
    ----------
    model : str
        One of :data:`FRICTION_MODELS`.
    coefficients : tuple of float
        ``(c1, c2, c3)`` [-] for ``burckhardt``; ``(B, C, D, E)`` [-] for
        ``magic-formula``; for ``table`` the slip points [-] followed by the μ values [-]
        (equal numbers, slip strictly increasing from 0 to 1, μ >= 0).
    name : str
        A label for plots and messages.

    Notes
    -----
    Slip outside [0, 1] (a wheel turning faster than the road, or backwards) is clipped to
    the nearest end for the table; the formula models are odd-extended for negative slip
    (a driving wheel gets a driving force) and held at their value at |s| = 1 beyond.
    """

    model: str
    coefficients: tuple
    name: str = ""

    def __post_init__(self):
        if self.model not in FRICTION_MODELS:
            raise UnknownNameError(
                f"friction model = {self.model!r} is not known; choose one of: "
                + ", ".join(FRICTION_MODELS),
                "model",
            )
        try:
            coefficients = tuple(self.coefficients)
        except TypeError:
            raise ParameterError(
                f"friction coefficients = {self.coefficients!r} must be a list of numbers",
                "coefficients",
            ) from None
        values = tuple(require_finite("friction coefficients", c) for c in coefficients)
        object.__setattr__(self, "coefficients", values)
        names = {"burckhardt": ("c1", "c2", "c3"), "magic-formula": ("B", "C", "D", "E")}
        if self.model in names:
            expected = names[self.model]
            if len(values) != len(expected):
                raise ParameterError(
                    f"{self.model} coefficients = {values} must be {len(expected)} numbers "
                    f"({', '.join(expected)})",
                    "coefficients",
                )
            for name, value in zip(expected, values, strict=True):
                COEFFICIENT_RANGES[name].check(value)
        else:
            _check_table(values)
        if self.model != "table":
            # the formulas are fitted on [0, 1]; a friction coefficient below zero there
            # would make a braked wheel push the road forward
            slips = np.linspace(0.0, 1.0, 201)
            if self.model == "burckhardt":
                curve = burckhardt_friction(slips, *values)
            else:
                curve = magic_formula_friction(slips, *values)
            lowest = float(np.min(curve))
            if lowest < 0.0:
                raise ParameterError(
                    f"{self.model} coefficients = {values} give a negative friction "
                    f"coefficient ({lowest:.3g}) for a slip in [0, 1]; mu(s) must stay >= 0",
                    "coefficients",
                )

    @classmethod
    def from_table(cls, slip, mu, name: str = "table") -> FrictionCurve:
        """A user table of slip points [-] and friction coefficients [-]."""
        slip = [float(x) for x in slip]
        mu = [float(x) for x in mu]
        if len(slip) != len(mu):
            raise ParameterError(
                f"friction table has {len(slip)} slip points but {len(mu)} mu values; "
                "they must match",
                "table",
            )
        return cls("table", tuple(slip) + tuple(mu), name)

    def packed(self) -> tuple[int, np.ndarray]:
        """``(kind code, float64 coefficient array)`` for :func:`friction_and_slope`."""
        return _KIND_CODES[self.model], np.asarray(self.coefficients, dtype=np.float64)

    def friction(self, slip):
        """Friction coefficient μ [-] at braking slip ``slip`` [-] (scalar or array)."""
        kind, coefficients = self.packed()
        slip = np.asarray(slip, dtype=float)
        # one numba loop: a Python loop of kernel calls took 0.1 s for peak()'s grid
        out = friction_values(kind, coefficients, np.ascontiguousarray(slip.ravel()))
        return out.reshape(slip.shape) if slip.ndim else float(out[0])

    def peak(self) -> tuple[float, float]:
        """``(slip at the peak [-], μ_max [-])`` found on a fine grid over [0, 1]."""
        return _peak(_KIND_CODES[self.model], self.coefficients)

    def locked(self) -> float:
        """Friction coefficient of a locked wheel, μ(1) [-]."""
        return float(self.friction(1.0))


# An envelope asks for the peaks of its surfaces at every point.
@functools.lru_cache(maxsize=256)
def _peak(kind: int, coefficients: tuple) -> tuple[float, float]:
    grid = np.linspace(0.0, 1.0, 20001)
    values = friction_values(kind, np.asarray(coefficients, dtype=np.float64), grid)
    index = int(np.argmax(values))
    return float(grid[index]), float(values[index])


def _check_table(values):
    if len(values) % 2 or len(values) < 4:
        raise ParameterError(
            "friction table needs at least two (slip, mu) points with as many slips as mu values",
            "table",
        )
    half = len(values) // 2
    if half > MAX_TABLE_POINTS:
        raise ParameterError(
            f"friction table has {half} points; at most {MAX_TABLE_POINTS} are allowed",
            "table",
        )
    slip, mu = np.asarray(values[:half]), np.asarray(values[half:])
    if slip[0] != 0.0 or slip[-1] != 1.0 or np.any(np.diff(slip) <= 0.0):
        raise ParameterError(
            f"friction table slip points {tuple(slip)} must rise strictly from 0 to 1", "table"
        )
    for value in mu:
        COEFFICIENT_RANGES["mu"].check(float(value))


def surface(name: str) -> FrictionCurve:
    """The named friction curve (one of :data:`SURFACE_NAMES`)."""
    if name in BURCKHARDT_SURFACES:
        return FrictionCurve("burckhardt", BURCKHARDT_SURFACES[name], name)
    if name == "magic-formula-dry":
        return FrictionCurve("magic-formula", MAGIC_FORMULA_DRY, name)
    if name == "mathworks-table":
        return FrictionCurve.from_table(*MATHWORKS_ABS_TABLE, name=name)
    raise UnknownNameError(
        f"surface = {name!r} is not known; choose one of: {', '.join(SURFACE_NAMES)}",
        "surface",
    )


def burckhardt_friction(slip, c1, c2, c3):
    """Burckhardt friction–slip curve ``μ(s) = c1 (1 - exp(-c2 s)) - c3 s``.

    Parameters
    ----------
    slip : float or array, braking slip [-]
    c1, c2, c3 : float, coefficients [-]

    Returns
    -------
    Friction coefficient μ [-].

    Notes
    -----
    The peak is at ``s_opt = ln(c1 c2 / c3) / c2`` (for ``c3 > 0``).

    References
    ----------
    Burckhardt, M. (1993), *Fahrwerktechnik: Radschlupf-Regelsysteme*, Vogel;
    Kiencke & Nielsen, *Automotive Control Systems*, Springer.
    """
    slip = np.asarray(slip, dtype=float)
    return c1 * (1.0 - np.exp(-c2 * slip)) - c3 * slip


def burckhardt_peak_slip(c1, c2, c3) -> float:
    """Slip of the Burckhardt peak, ``ln(c1 c2 / c3) / c2`` [-] (``inf`` if ``c3 = 0``)."""
    if c3 == 0.0:
        return math.inf
    return math.log(c1 * c2 / c3) / c2


def magic_formula_friction(slip, stiffness_factor, shape_factor, peak_value, curvature_factor):
    """Simple longitudinal Magic Formula ``D sin(C atan(B s - E (B s - atan(B s))))`` [-].

    Parameters
    ----------
    slip : float or array, braking slip [-]
    stiffness_factor, shape_factor, peak_value, curvature_factor : float
        B, C, D, E [-].

    References
    ----------
    Pacejka, *Tire and Vehicle Dynamics*, ch. 4.
    """
    bs = stiffness_factor * np.asarray(slip, dtype=float)
    return peak_value * np.sin(
        shape_factor * np.arctan(bs - curvature_factor * (bs - np.arctan(bs)))
    )


def braking_slip(vehicle_speed, wheel_peripheral_speed, speed_floor=0.05):
    """Braking slip ``s = (v - ω R) / max(|v|, v_floor)`` [-].

    Parameters
    ----------
    vehicle_speed : float or array, road (drum surface) speed v [m/s]
    wheel_peripheral_speed : float or array, ω R [m/s]
    speed_floor : float, v_floor [m/s]

    Notes
    -----
    The paper's definition divides by v, which vanishes as the drums stop. Below
    ``v_floor`` the denominator is held at ``v_floor``: the slip (and the friction) of a
    locked wheel then fall to zero with the road speed, like a very stiff viscous contact,
    instead of jumping. Above ``v_floor`` the definition is the paper's exactly.
    """
    v = np.asarray(vehicle_speed, dtype=float)
    return (v - np.asarray(wheel_peripheral_speed, dtype=float)) / np.maximum(
        np.abs(v), speed_floor
    )


@njit(cache=True)
def _formula(kind, table, row, s):
    """μ(s) and dμ/ds of a formula model at 0 <= s <= 1 (no sign, no clipping)."""
    if kind == KIND_BURCKHARDT:
        c1 = table[row, 0]
        c2 = table[row, 1]
        c3 = table[row, 2]
        e = math.exp(-c2 * s)
        return c1 * (1.0 - e) - c3 * s, c1 * c2 * e - c3
    b = table[row, 0]
    c = table[row, 1]
    d = table[row, 2]
    ee = table[row, 3]
    bs = b * s
    inner = bs - ee * (bs - math.atan(bs))
    d_inner = b - ee * (b - b / (1.0 + bs * bs))
    phi = c * math.atan(inner)
    return d * math.sin(phi), d * math.cos(phi) * c * d_inner / (1.0 + inner * inner)


@njit(cache=True)
def friction_and_slope_row(kind, table, row, size, slip):
    """μ(s) [-] and dμ/ds [-] of the curve packed in row ``row`` of ``table`` (``size``
    coefficients; see :meth:`FrictionCurve.packed`) — the form the rig's kernels use, one
    row per contact, without slicing an array per call.

    Negative slip (a wheel faster than the road) is odd-extended for the formula models
    and clipped to 0 for the table; slip magnitudes above 1 are clipped to 1.
    """
    if kind != KIND_TABLE:
        sign = 1.0
        s = slip
        if s < 0.0:
            sign = -1.0
            s = -s
        if s > 1.0:
            # beyond lock (or a wheel at more than twice the road speed): hold the end
            # value, where the formulas, fitted on [0, 1], would turn negative
            return sign * _formula(kind, table, row, 1.0)[0], 0.0
        mu, slope = _formula(kind, table, row, s)
        return sign * mu, slope
    half = size // 2
    s = slip
    if s <= 0.0:
        return table[row, half], (table[row, half + 1] - table[row, half]) / (
            table[row, 1] - table[row, 0]
        )
    if s >= 1.0:
        return table[row, 2 * half - 1], 0.0
    k = 1
    while table[row, k] < s:
        k += 1
    s0 = table[row, k - 1]
    s1 = table[row, k]
    m0 = table[row, half + k - 1]
    m1 = table[row, half + k]
    slope = (m1 - m0) / (s1 - s0)
    return m0 + slope * (s - s0), slope


@njit(cache=True)
def friction_and_slope(kind, coefficients, slip):
    """μ(s) [-] and dμ/ds [-] of a packed curve (see :meth:`FrictionCurve.packed`); as
    :func:`friction_and_slope_row` for one curve."""
    return friction_and_slope_row(
        kind, coefficients.reshape((1, coefficients.size)), 0, coefficients.size, slip
    )


@njit(cache=True)
def friction_values(kind, coefficients, slips):
    """μ [-] of a packed curve at each braking slip of the 1-D array ``slips`` [-] (as
    :func:`friction_and_slope`, without the slope)."""
    out = np.empty(slips.size)
    for i in range(slips.size):
        out[i] = friction_and_slope(kind, coefficients, slips[i])[0]
    return out
