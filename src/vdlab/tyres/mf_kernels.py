"""Numba kernels of the Magic Formula 5.2 / 6.1 / 6.2 steady-state forces and moments.

Calling convention: every kernel takes ``(version, coefficients, ...)``, where
``version`` is 52, 61 or 62 (:data:`vdlab.tyres.mf_coefficients.VERSION_CODES`) and
``coefficients`` the float64 array laid out as
:data:`vdlab.tyres.mf_coefficients.COEFFICIENT_NAMES` (built by
:meth:`vdlab.tyres.magic_formula.MagicFormulaTyre.kernel_arguments`). Inputs and outputs
are vdlab's SAE tyre axes (``docs/conventions.md``): slip ratio ``kappa`` [-] (> 0 driving;
the ABS lab's braking slip is ``s = -kappa``), slip angle ``alpha`` [rad] and camber
``gamma`` [rad] with the signs of ``docs/tir.md``, load ``fz`` [N] > 0, pressure [Pa],
speed [m/s] > 0; forces [N] and moments [N m] in SAE axes.

The equations are evaluated in the file's ISO-W axes and converted once, by
:func:`iso_to_sae` (the sign table of ``docs/tir.md``). Sources: [2] 3rd ed. §4.3.2
eqs. (4.E1)-(4.E78) (MF 6.1), [73] (pressure terms, the trail and residual-moment forms
used by MF-Tyre 6.1), [72] (how MF 5.2 differs: the horizontal shift ``PHY3``, the
trail's lateral force ``Fy - SVyk``, the rolling moment); the slip quantities are
``alpha* = tan(alpha)`` and ``gamma* = sin(gamma)`` in every version ([2] eqs. (4.E3)-(4.E4),
as [72] evaluates all three versions), ``kappa`` as it is. A load ``fz <= 0`` (a wheel off
the ground) gives zero forces. Compiled lazily on first call (``cache=True``).
"""

import math

import numpy as np
from numba import njit

from vdlab.tyres.mf_coefficients import INDEX

MF52 = 52
EPSILON = 1e-9  # keeps B = K / (C D) finite at D = 0 (no load or no friction) [2] (4.E16)

# The coefficients' positions, as module constants numba freezes into the machine code.
_I = INDEX
FNOMIN, R0_, LONGVL, NOMPRES, INFLPRES = (
    _I[k] for k in ("FNOMIN", "UNLOADED_RADIUS", "LONGVL", "NOMPRES", "INFLPRES")
)
MIRROR, AXLE_MIRRORS_ONE = _I["MIRROR"], _I["AXLE_MIRRORS_ONE"]


def _index(names):
    return tuple(_I[name] for name in names.split())


LFZO, LCX, LMUX, LEX, LKX, LHX, LVX, LCY, LMUY, LEY, LKY, LHY, LVY = _index(
    "LFZO LCX LMUX LEX LKX LHX LVX LCY LMUY LEY LKY LHY LVY"
)
LTR, LRES, LXAL, LYKA, LVYKA, LS, LKYC, LKZC, LVMX, LMX, LMY, LMUV = _index(
    "LTR LRES LXAL LYKA LVYKA LS LKYC LKZC LVMX LMX LMY LMUV"
)
PCX1, PDX1, PDX2, PDX3, PEX1, PEX2, PEX3, PEX4, PKX1, PKX2, PKX3 = _index(
    "PCX1 PDX1 PDX2 PDX3 PEX1 PEX2 PEX3 PEX4 PKX1 PKX2 PKX3"
)
PHX1, PHX2, PVX1, PVX2, PPX1, PPX2, PPX3, PPX4 = _index("PHX1 PHX2 PVX1 PVX2 PPX1 PPX2 PPX3 PPX4")
RBX1, RBX2, RBX3, RCX1, REX1, REX2, RHX1 = _index("RBX1 RBX2 RBX3 RCX1 REX1 REX2 RHX1")
PCY1, PDY1, PDY2, PDY3, PEY1, PEY2, PEY3, PEY4, PEY5 = _index(
    "PCY1 PDY1 PDY2 PDY3 PEY1 PEY2 PEY3 PEY4 PEY5"
)
PKY1, PKY2, PKY3, PKY4, PKY5, PKY6, PKY7 = _index("PKY1 PKY2 PKY3 PKY4 PKY5 PKY6 PKY7")
PHY1, PHY2, PHY3, PVY1, PVY2, PVY3, PVY4 = _index("PHY1 PHY2 PHY3 PVY1 PVY2 PVY3 PVY4")
PPY1, PPY2, PPY3, PPY4, PPY5 = _index("PPY1 PPY2 PPY3 PPY4 PPY5")
RBY1, RBY2, RBY3, RBY4, RCY1, REY1, REY2, RHY1, RHY2 = _index(
    "RBY1 RBY2 RBY3 RBY4 RCY1 REY1 REY2 RHY1 RHY2"
)
RVY1, RVY2, RVY3, RVY4, RVY5, RVY6 = _index("RVY1 RVY2 RVY3 RVY4 RVY5 RVY6")
QSX1 = _I["QSX1"]  # QSX1 ... QSX14 are consecutive
PPMX1 = _I["PPMX1"]
QSY1 = _I["QSY1"]  # QSY1 ... QSY8 are consecutive
QBZ1, QBZ2, QBZ3, QBZ4, QBZ5, QBZ9, QBZ10, QCZ1 = _index("QBZ1 QBZ2 QBZ3 QBZ4 QBZ5 QBZ9 QBZ10 QCZ1")
QDZ1, QDZ2, QDZ3, QDZ4, QDZ6, QDZ7, QDZ8, QDZ9, QDZ10, QDZ11 = _index(
    "QDZ1 QDZ2 QDZ3 QDZ4 QDZ6 QDZ7 QDZ8 QDZ9 QDZ10 QDZ11"
)
QEZ1, QEZ2, QEZ3, QEZ4, QEZ5, QHZ1, QHZ2, QHZ3, QHZ4 = _index(
    "QEZ1 QEZ2 QEZ3 QEZ4 QEZ5 QHZ1 QHZ2 QHZ3 QHZ4"
)
PPZ1, PPZ2, SSZ1, SSZ2, SSZ3, SSZ4 = _index("PPZ1 PPZ2 SSZ1 SSZ2 SSZ3 SSZ4")


@njit(cache=True, inline="always")
def _sign(x):  # pragma: no cover - numba
    return 1.0 if x >= 0.0 else -1.0


@njit(cache=True, inline="always")
def _all_zero(x):  # pragma: no cover - numba
    """Whether ``x`` is zero (every element, in the numpy evaluation)."""
    return x == 0.0


@njit(cache=True, inline="always")
def _magic(b, c, e, x):  # pragma: no cover - numba
    """``sin(C atan(B x - E (B x - atan(B x))))`` without the peak factor."""
    bx = b * x
    return math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True, inline="always")
def _weight(b, c, e, x):  # pragma: no cover - numba
    """The combined-slip weighting ``cos(C atan(B x - E (B x - atan(B x))))``."""
    bx = b * x
    return math.cos(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True)
def load_terms(c, fz, pressure, version):  # pragma: no cover - numba
    """``(Fz0', dfz, dpi)``: the scaled nominal load, the load and the pressure increments
    ([2] eqs. (4.E1)-(4.E2b)); MF 5.2 has no pressure terms (``dpi = 0``)."""
    fz0 = c[LFZO] * c[FNOMIN]
    dfz = (fz - fz0) / fz0
    dpi = 0.0
    if version != MF52 and c[NOMPRES] > 0.0:
        dpi = (pressure - c[NOMPRES]) / c[NOMPRES]
    return fz0, dfz, dpi


@njit(cache=True)
def longitudinal_pure(c, kappa, gamma, fz, dfz, dpi, lmux):  # pragma: no cover - numba
    """``(Fx0, mu_x, Kxk)`` of pure longitudinal slip, ISO-W ([2] (4.E9)-(4.E18))."""
    cx = c[PCX1] * c[LCX]
    mux = (
        (c[PDX1] + c[PDX2] * dfz)
        * (1.0 + c[PPX3] * dpi + c[PPX4] * dpi * dpi)
        * (1.0 - c[PDX3] * gamma * gamma)
        * lmux
    )
    dx = mux * fz
    kxk = fz * (c[PKX1] + c[PKX2] * dfz) * math.exp(c[PKX3] * dfz)
    kxk *= (1.0 + c[PPX1] * dpi + c[PPX2] * dpi * dpi) * c[LKX]
    bx = kxk / (cx * dx + EPSILON * _sign(dx))
    kappa_x = kappa + (c[PHX1] + c[PHX2] * dfz) * c[LHX]
    svx = fz * (c[PVX1] + c[PVX2] * dfz) * c[LVX] * lmux
    ex = (c[PEX1] + c[PEX2] * dfz + c[PEX3] * dfz * dfz) * (1.0 - c[PEX4] * _sign(kappa_x))
    ex = min(ex * c[LEX], 1.0)
    return dx * _magic(bx, cx, ex, kappa_x) + svx, mux, kxk


@njit(cache=True)
def cornering_stiffness_iso(c, fz, fz0, dpi, gamma_star):  # pragma: no cover - numba
    """``Kya`` [N/rad], ISO-W sign ([2] (4.E25); MF 5.2 is the case PKY4 = 2, PKY5 = 0)."""
    denominator = (c[PKY2] + c[PKY5] * gamma_star * gamma_star) * (1.0 + c[PPY2] * dpi)
    return (
        c[PKY1]
        * fz0
        * (1.0 + c[PPY1] * dpi)
        * (1.0 - c[PKY3] * abs(gamma_star))
        * math.sin(c[PKY4] * math.atan(fz / fz0 / denominator))
        * c[LKY]
    )


@njit(cache=True)
def lateral_shape(c, version, gamma_star, fz, fz0, dfz, dpi, lmuy):  # pragma: no cover - numba
    """What pure side slip at one load, camber and pressure needs besides the slip angle:
    ``(Kya, SHy, SVy, By, Cy, Dy, mu_y, E_load, E_camber, E_odd)`` ([2] (4.E19)-(4.E30)).

    The curvature is ``E = min(E_load (E_camber - E_odd sgn(alpha_y)) LEY, 1)``
    (:func:`lateral_curvature`), the only term that depends on the side of the peak."""
    kya = cornering_stiffness_iso(c, fz, fz0, dpi, gamma_star)
    svyg = fz * (c[PVY3] + c[PVY4] * dfz) * gamma_star * c[LKYC] * lmuy
    shy = (c[PHY1] + c[PHY2] * dfz) * c[LHY]
    if version == MF52:
        shy += c[PHY3] * gamma_star * c[LKYC]
    else:
        kyg0 = fz * (c[PKY6] + c[PKY7] * dfz) * (1.0 + c[PPY5] * dpi) * c[LKYC]
        shy += (kyg0 * gamma_star - svyg) / (kya + EPSILON * _sign(kya))
    svy = fz * (c[PVY1] + c[PVY2] * dfz) * c[LVY] * lmuy + svyg
    cy = c[PCY1] * c[LCY]
    muy = (
        (c[PDY1] + c[PDY2] * dfz)
        * (1.0 + c[PPY3] * dpi + c[PPY4] * dpi * dpi)
        * (1.0 - c[PDY3] * gamma_star * gamma_star)
        * lmuy
    )
    dy = muy * fz
    e_load = c[PEY1] + c[PEY2] * dfz
    e_camber = 1.0 + c[PEY5] * gamma_star * gamma_star
    e_odd = c[PEY3] + c[PEY4] * gamma_star
    by = kya / (cy * dy + EPSILON * _sign(dy))
    return kya, shy, svy, by, cy, dy, muy, e_load, e_camber, e_odd


@njit(cache=True, inline="always")
def lateral_curvature(c, e_load, e_camber, e_odd, side_of_peak):  # pragma: no cover - numba
    """``E_y`` of [2] (4.E24) on the side ``sgn(alpha_y)`` (+1 or -1) of the curve."""
    return min(e_load * (e_camber - e_odd * side_of_peak) * c[LEY], 1.0)


@njit(cache=True)
def lateral_pure(c, version, alpha_star, gamma_star, fz, fz0, dfz, dpi, lmuy):  # pragma: no cover
    """``(Fy0, mu_y, Kya, SHy, SVy, By, Cy)`` of pure side slip, ISO-W ([2] (4.E19)-(4.E30))."""
    kya, shy, svy, by, cy, dy, muy, e_load, e_camber, e_odd = lateral_shape(
        c, version, gamma_star, fz, fz0, dfz, dpi, lmuy
    )
    alpha_y = alpha_star + shy
    ey = lateral_curvature(c, e_load, e_camber, e_odd, _sign(alpha_y))
    return dy * _magic(by, cy, ey, alpha_y) + svy, muy, kya, shy, svy, by, cy


@njit(cache=True)
def longitudinal_weight(c, kappa, alpha_star, gamma_star, dfz):  # pragma: no cover - numba
    """``G_xa``: the reduction of Fx by side slip ([2] (4.E50)-(4.E57))."""
    bxa = (c[RBX1] + c[RBX3] * gamma_star * gamma_star) * c[LXAL]
    bxa /= math.sqrt(1.0 + (c[RBX2] * kappa) ** 2)  # cos(atan(x)) = 1 / sqrt(1 + x^2)
    exa = min(c[REX1] + c[REX2] * dfz, 1.0)
    shxa = c[RHX1]
    return _weight(bxa, c[RCX1], exa, alpha_star + shxa) / _weight(bxa, c[RCX1], exa, shxa)


@njit(cache=True)
def lateral_weight(c, kappa, alpha_star, gamma_star, dfz):  # pragma: no cover - numba
    """``G_yk``: the reduction of Fy by longitudinal slip ([2] (4.E58)-(4.E65))."""
    byk = (c[RBY1] + c[RBY4] * gamma_star * gamma_star) * c[LYKA]
    byk /= math.sqrt(1.0 + (c[RBY2] * (alpha_star - c[RBY3])) ** 2)
    eyk = min(c[REY1] + c[REY2] * dfz, 1.0)
    shyk = c[RHY1] + c[RHY2] * dfz
    return _weight(byk, c[RCY1], eyk, kappa + shyk) / _weight(byk, c[RCY1], eyk, shyk)


@njit(cache=True)
def overturning_moment(c, gamma, fz, fy, dpi):  # pragma: no cover - numba
    """``Mx`` [N m], ISO-W, in MF-Tyre's form [72], [73] (PAC2002 files use QSX1-3 only)."""
    q = QSX1 - 1  # q + k is QSX<k>
    fz0, r0 = c[FNOMIN], c[R0_]
    body = c[q + 1] * c[LVMX] - c[q + 2] * gamma * (1.0 + c[PPMX1] * dpi) + c[q + 3] * fy / fz0
    if c[q + 4] != 0.0:  # the MF 6.1 terms, absent from PAC2002 files
        body += (
            c[q + 4]
            * math.cos(c[q + 5] * math.atan((c[q + 6] * fz / fz0) ** 2))
            * math.sin(c[q + 7] * gamma + c[q + 8] * math.atan(c[q + 9] * fy / fz0))
        )
    if c[q + 10] != 0.0:
        body += c[q + 10] * math.atan(c[q + 11] * fz / fz0) * gamma
    extra = fy * (c[q + 13] + c[q + 14] * abs(gamma)) - fz * c[q + 12] * gamma * abs(gamma)
    return r0 * c[LMX] * (fz * body + extra)


@njit(cache=True)
def rolling_moment(c, version, gamma, fz, fx, pressure, speed):  # pragma: no cover - numba
    """``My`` [N m], ISO-W (< 0 rolling forward): MF 5.2 [72]; MF 6.x [73] eq. (A48)."""
    q = QSY1 - 1  # q + k is QSY<k>
    fz0, r0 = c[FNOMIN], c[R0_]
    v = speed / c[LONGVL]
    body = c[q + 1] + c[q + 2] * fx / fz0 + c[q + 3] * abs(v) + c[q + 4] * v**4
    if version == MF52:
        return -r0 * fz * c[LMY] * body
    body += (c[q + 5] + c[q + 6] * fz / fz0) * gamma * gamma
    ratio = pressure / c[NOMPRES] if c[NOMPRES] > 0.0 else 1.0
    return -r0 * fz0 * c[LMY] * body * (fz / fz0) ** c[q + 7] * ratio ** c[q + 8]


@njit(cache=True)
def iso_forces(version, c, kappa, alpha, gamma, fz, pressure, speed, combined):  # pragma: no cover
    """``(Fx, Fy, Mx, My, Mz)`` in the file's ISO-W axes (one tyre as measured), for a
    load ``fz > 0`` (the callers return zeros for a wheel off the ground)."""
    tan_alpha = math.tan(alpha)
    alpha_star, gamma_star = tan_alpha, math.sin(gamma)
    cos_alpha = 1.0 / math.sqrt(1.0 + tan_alpha * tan_alpha)  # cos(alpha'), [2] (4.E6)
    fz0, dfz, dpi = load_terms(c, fz, pressure, version)
    lmux, lmuy = c[LMUX], c[LMUY]
    if c[LMUV] != 0.0:  # without speed decay (LMUV = 0) mu_x, mu_y depend on the load only
        slip_speed = abs(speed) * math.sqrt(kappa * kappa + tan_alpha * tan_alpha)
        decay = 1.0 + c[LMUV] * slip_speed / c[LONGVL]  # [2] (4.E7)
        lmux, lmuy = lmux / decay, lmuy / decay
    fx0, mux, kxk = longitudinal_pure(c, kappa, gamma, fz, dfz, dpi, lmux)
    fy0, muy, kya, shy, svy, by, cy = lateral_pure(
        c, version, alpha_star, gamma_star, fz, fz0, dfz, dpi, lmuy
    )
    if version == MF52 or _all_zero(gamma):
        fy0_trail = fy0  # MF 5.2 puts the cambered Fy0 in the trail term
    else:  # MF 6.x: the trail acts on the force without camber, [2] (4.E32)
        fy0_trail = lateral_pure(c, version, alpha_star, 0.0, fz, fz0, dfz, dpi, lmuy)[0]
    fx, fy, svyk = fx0, fy0, 0.0
    if combined:
        fx = longitudinal_weight(c, kappa, alpha_star, gamma_star, dfz) * fx0
        dvyk = muy * fz * (c[RVY1] + c[RVY2] * dfz + c[RVY3] * gamma_star)
        dvyk /= math.sqrt(1.0 + (c[RVY4] * alpha_star) ** 2)
        svyk = dvyk * math.sin(c[RVY5] * math.atan(c[RVY6] * kappa)) * c[LVYKA]  # (4.E66)
        gyk = lateral_weight(c, kappa, alpha_star, gamma_star, dfz)
        fy = gyk * fy0 + svyk
        if version != MF52:
            gyk0 = gyk if _all_zero(gamma) else lateral_weight(c, kappa, alpha_star, 0.0, dfz)
            fy0_trail = gyk0 * fy0_trail  # Fy' of [2] (4.E74), as MF-Tyre [72]
        else:
            fy0_trail = fy - svyk
    mz = aligning_moment(
        c, kappa if combined else 0.0, alpha, alpha_star, gamma, gamma_star, fz, fz0, dfz,
        dpi, lmuy, kya, kxk, shy, svy, by, cy, cos_alpha, fx if combined else 0.0,
        fy, fy0_trail, combined,
    )  # fmt: skip
    mx = overturning_moment(c, gamma, fz, fy, dpi)
    my = rolling_moment(c, version, gamma, fz, fx, pressure, speed)
    return fx, fy, mx, my, mz


@njit(cache=True)
def aligning_moment(
    c, kappa, alpha, alpha_star, gamma, gamma_star, fz, fz0, dfz, dpi, lmuy, kya, kxk, shy,
    svy, by, cy, cos_alpha, fx, fy, fy_trail, combined,
):  # pragma: no cover - numba  # fmt: skip
    """``Mz`` [N m], ISO-W: pneumatic trail times force plus residual moment, plus the
    moment arm of Fx when combined ([2] (4.E31)-(4.E49), (4.E71)-(4.E78); trail and
    camber forms of [73] eqs. (A54)-(A60))."""
    kya_prime = kya + EPSILON * _sign(kya)
    alpha_r = alpha_star + shy + svy / kya_prime
    alpha_t = alpha_star + c[QHZ1] + c[QHZ2] * dfz + (c[QHZ3] + c[QHZ4] * dfz) * gamma_star
    bt = (c[QBZ1] + c[QBZ2] * dfz + c[QBZ3] * dfz * dfz) * (
        1.0 + c[QBZ4] * gamma + c[QBZ5] * abs(gamma)
    )
    bt *= c[LKY] / lmuy
    ct = c[QCZ1]
    dt = fz * (c[R0_] / fz0) * (c[QDZ1] + c[QDZ2] * dfz) * (1.0 - c[PPZ1] * dpi) * c[LTR]
    dt *= 1.0 + c[QDZ3] * gamma + c[QDZ4] * gamma * gamma
    et = (c[QEZ1] + c[QEZ2] * dfz + c[QEZ3] * dfz * dfz) * (
        1.0 + (c[QEZ4] + c[QEZ5] * gamma_star) * (2.0 / math.pi) * math.atan(bt * ct * alpha_t)
    )
    et = min(et, 1.0)
    br = c[QBZ9] * c[LKY] / lmuy + c[QBZ10] * by * cy
    camber_residual = (c[QDZ8] + c[QDZ9] * dfz) * (1.0 + c[PPZ2] * dpi)
    camber_residual += (c[QDZ10] + c[QDZ11] * dfz) * abs(gamma_star)
    dr = fz * c[R0_] * lmuy * cos_alpha  # cos(alpha) of [2] (4.E47)
    dr *= (c[QDZ6] + c[QDZ7] * dfz) * c[LRES] + camber_residual * gamma_star * c[LKZC]
    if not combined:
        trail = dt * _weight(bt, ct, et, alpha_t) * cos_alpha
        residual = dr / math.sqrt(1.0 + (br * alpha_r) ** 2)  # cos(atan(x))
        return -trail * fy_trail + residual * cos_alpha
    ratio = (kxk / kya_prime) ** 2 * kappa * kappa
    alpha_r_eq = math.atan(math.sqrt(math.tan(alpha_r) ** 2 + ratio)) * _sign(alpha_r)
    alpha_t_eq = math.atan(math.sqrt(math.tan(alpha_t) ** 2 + ratio)) * _sign(alpha_t)
    trail = dt * _weight(bt, ct, et, alpha_t_eq) * cos_alpha
    residual = dr / math.sqrt(1.0 + (br * alpha_r_eq) ** 2)  # cos(atan(x))
    arm = c[R0_] * c[LS] * (c[SSZ1] + c[SSZ2] * fy / c[FNOMIN] + (c[SSZ3] + c[SSZ4] * dfz) * gamma)
    return -trail * fy_trail + residual + arm * fx


@njit(cache=True, inline="always")
def iso_to_sae(fx, fy, mx, my, mz):  # pragma: no cover - numba
    """ISO-W (x forward, y left, z up) to vdlab's SAE tyre axes (x forward, y right, z
    down): the y and z components change sign. The one place of the conversion; the
    slip angle, camber and slip ratio keep their values (``docs/tir.md``)."""
    return fx, -fy, mx, -my, -mz


@njit(cache=True)
def tyre_forces(version, c, kappa, alpha, gamma, fz, pressure, speed, combined):  # pragma: no cover
    """``(fx, fy, mx, my, mz)`` [N, N m] in SAE axes of one tyre mounted as
    ``c[MIRROR]`` says (-1: on the side opposite to the file's ``TYRESIDE``, its lateral
    characteristics mirrored: ``Fy, Mx, Mz`` odd in ``(alpha, gamma)``)."""
    side = c[MIRROR]
    if not fz > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    fx, fy, mx, my, mz = iso_forces(
        version, c, kappa, side * alpha, side * gamma, fz, pressure, speed, combined
    )
    return iso_to_sae(fx, side * fy, side * mx, my, side * mz)


@njit(cache=True)
def lateral_force(version, c, alpha, fz):  # pragma: no cover - numba
    """Pure side-slip lateral force ``fy`` [N] (SAE) at zero camber and the file's
    inflation pressure: the tyre law of a one-track model's axle."""
    side = c[MIRROR]
    if not fz > 0.0:
        return 0.0
    fz0, dfz, dpi = load_terms(c, fz, c[INFLPRES], version)
    fy = lateral_pure(c, version, math.tan(side * alpha), 0.0, fz, fz0, dfz, dpi, c[LMUY])[0]
    return -side * fy


@njit(cache=True)
def axle_lateral_force(version, c, alpha, axle_load):  # pragma: no cover - numba
    """Lateral force [N] (SAE) of an axle of two such tyres sharing ``axle_load`` [N]: one
    of them mirrored when the file names a side (``c[AXLE_MIRRORS_ONE]``)."""
    half = 0.5 * axle_load
    if not half > 0.0:
        return 0.0
    fz0, dfz, dpi = load_terms(c, half, c[INFLPRES], version)
    first = lateral_pure(c, version, math.tan(alpha), 0.0, half, fz0, dfz, dpi, c[LMUY])[0]
    if c[AXLE_MIRRORS_ONE] > 0.0:
        second = -lateral_pure(c, version, math.tan(-alpha), 0.0, half, fz0, dfz, dpi, c[LMUY])[0]
    else:
        second = first
    return -(first + second)


AXLE_CURVE_SIZE = 8
"""Length of an axle curve (:func:`axle_curve`): whether one tyre is mirrored, then
``D_y, B_y, C_y, E_y`` (above and below the peak's centre), ``S_Hy, S_Vy`` of the tyre."""


def axle_curve(version, c, axle_load) -> np.ndarray:
    """The pure side-slip curve of an axle of two such tyres sharing ``axle_load`` [N], at
    zero camber and the file's inflation pressure, with everything that depends on the load
    evaluated once: the array :func:`axle_curve_force` reads (:data:`AXLE_CURVE_SIZE`).

    A one-track model's axle has a fixed (static) load, so its tyre law needs only this:
    :func:`axle_curve_force` gives the same force as :func:`axle_lateral_force` (the same
    arithmetic in the same order) with 4 or 2 arctangents and 2 or 1 sines per
    evaluation instead of 6 or 3 and 4 or 2, and no tangent.
    """
    curve = np.zeros(AXLE_CURVE_SIZE)
    half = 0.5 * float(axle_load)
    if not half > 0.0:
        return curve  # D_y = 0: no force
    fz0, dfz, dpi = load_terms(c, half, c[INFLPRES], version)
    _, shy, svy, by, cy, dy, _, e_load, e_camber, e_odd = lateral_shape(
        c, version, 0.0, half, fz0, dfz, dpi, c[LMUY]
    )
    curve[:] = (
        1.0 if c[AXLE_MIRRORS_ONE] > 0.0 else 0.0,
        dy,
        by,
        cy,
        lateral_curvature(c, e_load, e_camber, e_odd, 1.0),
        lateral_curvature(c, e_load, e_camber, e_odd, -1.0),
        shy,
        svy,
    )
    return curve


@njit(cache=True, inline="always")
def _curve_force(curve, row, start, tan_alpha):  # pragma: no cover - numba
    """ISO-W ``Fy0`` of one tyre of an axle curve (row ``row`` of a 2-D array, from
    column ``start``) at ``alpha* = tan(alpha)``, as :func:`lateral_pure` computes it."""
    alpha_y = tan_alpha + curve[row, start + 6]
    ey = curve[row, start + 4] if alpha_y >= 0.0 else curve[row, start + 5]
    by, cy = curve[row, start + 2], curve[row, start + 3]
    return curve[row, start + 1] * _magic(by, cy, ey, alpha_y) + curve[row, start + 7]


@njit(cache=True, inline="always")
def axle_curve_force(curve, row, start, tan_alpha):  # pragma: no cover - numba
    """Lateral force [N] (SAE) of the axle whose :func:`axle_curve` is row ``row`` of the
    2-D array ``curve`` from column ``start``, at ``tan(alpha)`` [-]: the force
    :func:`axle_lateral_force` gives at that slip angle."""
    first = _curve_force(curve, row, start, tan_alpha)
    if curve[row, start] > 0.0:
        second = -_curve_force(curve, row, start, -tan_alpha)
    else:
        second = first
    return -(first + second)


def axle_curve_force_numpy(curve, tan_alpha):
    """:func:`axle_curve_force` of the 1-D axle ``curve`` over an array of ``tan(alpha)``:
    the same arithmetic in place in a few work arrays, with numpy's SIMD arctangent and
    the sine from the SIMD tangent of the half angle (:func:`_half_angle_sin`, within
    2.3e-16 of ``sin``; numpy's float64 ``sin`` is a scalar loop). The curvature above or
    below the peak's centre is picked by multiplying with 0 or 1 (exact) rather than by a
    mask, whose random pattern of signs costs more than the arithmetic."""
    mirrored, dy, by, cy, e_above, e_below, shy, svy = (float(v) for v in curve)
    tan_alpha = np.asarray(tan_alpha, dtype=float)
    total = np.empty_like(tan_alpha)
    work = np.empty_like(tan_alpha)
    curvature = np.empty_like(tan_alpha)
    phi = np.empty_like(tan_alpha)

    def add_tyre(sign, out):
        # out += sign * Fy0(sign * tan_alpha): dy sin(cy atan(bx - ey (bx - atan(bx)))) + svy
        np.multiply(tan_alpha, sign, out=work)
        np.add(work, shy, out=work)  # alpha_y
        if e_above == e_below:
            curvature.fill(e_above)
        else:  # e_above where alpha_y >= 0, else e_below: 1 * e + 0 * e' is exact
            np.greater_equal(work, 0.0, out=phi)  # 1.0 or 0.0
            np.multiply(phi, e_above, out=curvature)
            np.subtract(1.0, phi, out=phi)
            np.multiply(phi, e_below, out=phi)
            np.add(curvature, phi, out=curvature)
        np.multiply(work, by, out=work)  # B alpha_y
        np.arctan(work, out=phi)
        np.subtract(work, phi, out=phi)
        np.multiply(phi, curvature, out=phi)
        np.subtract(work, phi, out=work)  # B x - E (B x - atan(B x))
        np.arctan(work, out=work)
        np.multiply(work, cy, out=work)
        np.multiply(work, 0.5, out=work)  # sin(x) = 2 t / (1 + t^2), t = tan(x / 2)
        np.tan(work, out=work)
        np.multiply(work, work, out=phi)
        np.add(phi, 1.0, out=phi)
        np.multiply(work, 2.0, out=work)
        np.divide(work, phi, out=work)
        np.multiply(work, dy, out=work)
        np.add(work, svy, out=work)
        if sign > 0.0:
            np.copyto(out, work)
        else:
            np.subtract(out, work, out=out)

    add_tyre(1.0, total)
    if mirrored > 0.0:
        add_tyre(-1.0, total)
    else:
        total *= 2.0
    np.negative(total, out=total)
    return total


def axle_curve_stiffness(curve) -> float:
    """Slope ``dF/d(alpha)`` [N/rad] at zero slip of :func:`axle_curve_force` for the 1-D
    axle ``curve``: the axle's cornering stiffness as the one-track model feels it.

    Both tyres of the axle (the mirrored one too) have, at zero slip, the slope of one
    tyre's curve at ``alpha_y = S_Hy``: ``d/dx [D sin(C atan(phi))] = D C cos(C atan(phi))
    phi' / (1 + phi^2)`` with ``phi = B x - E (B x - atan(B x))``, ``phi' = B (1 - E + E /
    (1 + (B x)^2))``, and ``d tan(alpha) / d alpha = 1`` at zero slip. Without a shift
    (``S_Hy = 0``) this is ``B C D = -Kya`` per tyre ([2] (4.E26)).
    """
    _, dy, by, cy, e_above, e_below, shy, _ = (float(v) for v in curve)
    ey = e_above if shy >= 0.0 else e_below
    bx = by * shy
    phi = bx - ey * (bx - math.atan(bx))
    slope = by * (1.0 - ey + ey / (1.0 + bx * bx))
    return -2.0 * dy * cy * math.cos(cy * math.atan(phi)) * slope / (1.0 + phi * phi)


@njit(cache=True)
def longitudinal_force(version, c, kappa, fz):  # pragma: no cover - numba
    """Pure longitudinal force ``fx`` [N] (> 0 driving) at zero camber and the file's
    inflation pressure."""
    if not fz > 0.0:
        return 0.0
    fz0, dfz, dpi = load_terms(c, fz, c[INFLPRES], version)
    return longitudinal_pure(c, kappa, 0.0, fz, dfz, dpi, c[LMUX])[0]


@njit(cache=True)
def braking_force(version, c, braking_slip, fz):  # pragma: no cover - numba
    """Braking force [N] (> 0 opposing the motion) at the ABS lab's braking slip
    ``s = (v - omega R) / v = -kappa`` [-]."""
    return -longitudinal_force(version, c, -braking_slip, fz)


@njit(cache=True)
def stiffnesses(version, c, fz, pressure, gamma):  # pragma: no cover - numba
    """``(cornering stiffness [N/rad] (> 0, SAE), slip stiffness [N], mu_x, |mu_y|)``:
    the model's ``-Kya`` and ``Kxk`` ([2] (4.E25), (4.E15)) and peak friction coefficients
    ``D/Fz`` ([2] (4.E13), (4.E23)), at the file's reference speed (no speed decay)."""
    fz0, dfz, dpi = load_terms(c, fz, pressure, version)
    gamma_star = math.sin(gamma)
    kya = cornering_stiffness_iso(c, fz, fz0, dpi, gamma_star)
    _, mux, kxk = longitudinal_pure(c, 0.0, gamma, fz, dfz, dpi, c[LMUX])
    muy = lateral_pure(c, version, 0.0, gamma_star, fz, fz0, dfz, dpi, c[LMUY])[1]
    return -kya, kxk, mux, abs(muy)


@njit(cache=True)
def evaluate_points(
    version, c, kappa, alpha, gamma, fz, pressure, speed, combined, out
):  # pragma: no cover
    """Fill ``out[0:5, k]`` with ``(fx, fy, mx, my, mz)`` (SAE) of every point ``k`` of the
    equal-length input arrays: the loop behind the vectorised evaluator."""
    for k in range(kappa.shape[0]):
        fx, fy, mx, my, mz = tyre_forces(
            version, c, kappa[k], alpha[k], gamma[k], fz[k], pressure[k], speed[k], combined
        )
        out[0, k] = fx
        out[1, k] = fy
        out[2, k] = mx
        out[3, k] = my
        out[4, k] = mz


def empty_output(count: int) -> np.ndarray:
    """The ``(5, count)`` array :func:`evaluate_points` fills."""
    return np.empty((5, count))


# ------------------------------------------------------------------ numpy evaluation
# The vectorised evaluator runs the *same* functions as the kernels, their Python code
# re-bound to numpy: math.atan -> numpy.arctan and so on, min -> numpy.minimum. numpy's
# SIMD transcendental functions evaluate a large array several times faster than a loop
# of scalar calls, and one source of the equations serves both uses. Where to look for
# the time (10,000 combined-slip points): the sines and cosines (numpy's float64 sin/cos
# are scalar loops, so they are formed from the SIMD tangent of the half angle), the
# magic-formula chains (in place, in two work arrays), and the terms that depend only on
# the load, camber, pressure and speed (evaluated once when they are shared by all points,
# see tyre_forces_numpy). Against plain libm sin/cos the results differ by at most a few
# ulp: 2e-15 of the largest value of each force and moment (measured, random inputs).
def _half_angle_sin(x):
    """``sin(x)`` as ``2 t / (1 + t^2)``, ``t = tan(x / 2)``: numpy's float64 ``sin`` is a
    scalar loop, its ``tan`` SIMD (about 2 times faster with the arithmetic); the two
    differ by at most 2.3e-16 (1 ulp of 1) for |x| < pi, where the equations use it."""
    t = np.tan(0.5 * x)
    return 2.0 * t / (1.0 + t * t)


def _half_angle_cos(x):
    """``cos(x)`` as ``2 / (1 + t^2) - 1``, ``t = tan(x / 2)`` (see :func:`_half_angle_sin`;
    the same bound, absolute)."""
    t = np.tan(0.5 * x)
    return 2.0 / (1.0 + t * t) - 1.0


def _numpy_magic_core(b, c, e, x, cosine):
    """``sin`` or ``cos`` of ``C atan(B x - E (B x - atan(B x)))`` as :func:`_magic` and
    :func:`_weight` compute it, in place in two work arrays (the same operations)."""
    bx = b * x
    if np.ndim(bx) == 0:
        phi = c * np.arctan(bx - e * (bx - np.arctan(bx)))
        return _half_angle_cos(phi) if cosine else _half_angle_sin(phi)
    phi = np.arctan(bx)
    np.subtract(bx, phi, out=phi)
    phi = np.multiply(phi, e, out=phi) if np.ndim(e) == 0 or np.shape(e) == phi.shape else phi * e
    np.subtract(bx, phi, out=phi)
    np.arctan(phi, out=phi)
    np.multiply(phi, c, out=phi)
    np.multiply(phi, 0.5, out=phi)
    np.tan(phi, out=phi)  # t = tan(x / 2)
    np.multiply(phi, phi, out=bx)
    np.add(bx, 1.0, out=bx)  # 1 + t^2
    if cosine:
        np.divide(2.0, bx, out=bx)
        return np.subtract(bx, 1.0, out=bx)
    np.multiply(phi, 2.0, out=phi)
    return np.divide(phi, bx, out=phi)


def _numpy_magic(b, c, e, x):
    return _numpy_magic_core(b, c, e, x, False)


def _numpy_weight(b, c, e, x):
    return _numpy_magic_core(b, c, e, x, True)


class _NumpyMath:
    atan = staticmethod(np.arctan)
    sin = staticmethod(_half_angle_sin)
    cos = staticmethod(_half_angle_cos)
    tan = staticmethod(np.tan)
    exp = staticmethod(np.exp)
    sqrt = staticmethod(np.sqrt)
    pi = math.pi


def _numpy_sign(x):
    return (x >= 0.0) * 2.0 - 1.0  # 1.0 where x >= 0, else -1.0, as _sign


def _numpy_all_zero(x):
    return not np.any(x)


_REBOUND = (
    "load_terms longitudinal_pure cornering_stiffness_iso lateral_shape lateral_curvature "
    "lateral_pure longitudinal_weight "
    "lateral_weight overturning_moment rolling_moment iso_forces aligning_moment"
).split()


def _numpy_functions() -> dict:
    import types

    namespace = dict(globals())
    namespace.update(math=_NumpyMath, min=np.minimum, _sign=_numpy_sign, _all_zero=_numpy_all_zero)
    namespace.update(_magic=_numpy_magic, _weight=_numpy_weight)
    for name in _REBOUND:
        code = globals()[name].py_func.__code__
        namespace[name] = types.FunctionType(code, namespace, name)
    return namespace


_NUMPY = _numpy_functions()


def iso_forces_numpy(version, c, kappa, alpha, gamma, fz, pressure, speed, combined):
    """:func:`iso_forces` on numpy arrays (loads > 0), the same code re-bound to numpy."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _NUMPY["iso_forces"](version, c, kappa, alpha, gamma, fz, pressure, speed, combined)


def _uniform(values):
    """``values`` as one number when every element is the same (sign of zero included),
    so that what depends only on it is evaluated once; else the array itself."""
    values = np.asarray(values, dtype=float)
    if values.ndim == 0:
        return values[()]
    first = values.flat[0] if values.size else 0.0
    if values.size and np.all(values == first) and np.all(np.signbit(values) == np.signbit(first)):
        return np.float64(first)
    return values


def tyre_forces_numpy(version, c, kappa, alpha, gamma, fz, pressure, speed, combined):
    """:func:`tyre_forces` on equal-shape numpy arrays: ``(fx, fy, mx, my, mz)`` in SAE.

    A load, camber, pressure or speed that is the same at every point is passed on as one
    number, so that the terms depending on it alone (the load increments, stiffnesses,
    peak factors, moment factors) are evaluated once rather than per point: the same
    arithmetic on the same values."""
    side = c[MIRROR]
    kappa, alpha = np.asarray(kappa, dtype=float), np.asarray(alpha, dtype=float)
    shape = np.broadcast_shapes(kappa.shape, alpha.shape, np.shape(gamma), np.shape(fz))
    gamma, fz, pressure, speed = (_uniform(v) for v in (gamma, fz, pressure, speed))
    loaded = fz > 0.0
    if np.ndim(fz) == 0:
        if not loaded:
            return tuple(np.zeros(shape) for _ in range(5))
        safe_fz = fz
    else:
        safe_fz = np.where(loaded, fz, 1.0)
    forces = iso_forces_numpy(
        version, c, kappa, side * alpha, side * gamma, safe_fz, pressure, speed, combined
    )
    forces = [np.array(np.broadcast_to(f, shape), dtype=float) for f in forces]
    if np.ndim(fz) != 0 and not loaded.all():
        for f in forces:
            f[~loaded] = 0.0
    fx, fy, mx, my, mz = forces
    return iso_to_sae.py_func(fx, side * fy, side * mx, my, side * mz)
