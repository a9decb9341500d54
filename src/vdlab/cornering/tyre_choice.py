"""The tyres of a cornering run: a tyre-law name or the tyres of a ``.tir`` file.

``tyre=`` of :func:`~vdlab.cornering.simulate` and :func:`~vdlab.cornering.run_cornering`
takes

- a name of :data:`vdlab.tyres.lateral.LATERAL_TYRE_MODELS` (``"dugoff"``, the paper's
  W&P eq. (6), ``"linear"``, ``"fiala"``, ``"magic-formula"``): the law with the vehicle's
  axle cornering stiffnesses and friction coefficient; or
- a tyre property file: a :class:`~vdlab.tyres.magic_formula.MagicFormulaTyre`, or the
  path of a ``.tir`` file (a :class:`pathlib.Path`, or a string ending in ``.tir``).

With a file, each axle carries two such tyres sharing its static load (one of them mirrored
when the file names the side it was measured on, :class:`~vdlab.tyres.magic_formula.TirAxle`),
evaluated in pure side slip at zero camber and the file's inflation pressure. The axle's
cornering stiffness is then the slope at zero slip of that axle's force
(:func:`vdlab.tyres.mf_kernels.axle_curve_stiffness`; twice the file's ``-Kya`` of one tyre
at half the axle load when the file has no horizontal shift), and it replaces the vehicle's
stiffnesses in the linear model and in the feedback field (understeer gradient,
characteristic and critical speed, gains): the linear model stays the linearisation of the
non-linear one. The file's friction replaces the vehicle's ``friction_coefficient``.

:func:`axle_tyres` resolves a choice once, for a vehicle: the kernel code and table
(:mod:`vdlab.cornering.tyre_kernels`), the vehicle as the models use it, and what the
summaries say about the tyres (:class:`AxleTyres`). Any model built on the one-track
kernels (e.g. the handling tests) takes the same ``tyre=`` values through it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from vdlab.cornering.tyre_kernels import (
    FIRST_COEFFICIENT,
    FRICTION,
    FRONT,
    REAR,
    STIFFNESS,
    TIR_CODE,
    tyre_code,
    tyre_table,
)
from vdlab.errors import ParameterError, UnknownNameError
from vdlab.tyres.lateral import LATERAL_TYRE_MODELS

TIR_NAME = "tir"
""":attr:`AxleTyres.name` of the tyres of a ``.tir`` file."""

AXLE_NAMES = ("front", "rear")


@dataclass(frozen=True, eq=False)
class AxleTyres:
    """The tyres of a run, resolved for one vehicle.

    Attributes
    ----------
    name : str
        The tyre-law name, or ``"tir"`` for the tyres of a ``.tir`` file.
    label : str
        What summaries show: the law's name, or ``"<file name> (MF <version>)"``.
    code : int
        Kernel code (:mod:`vdlab.cornering.tyre_kernels`).
    table : (2, k) numpy.ndarray
        Front and rear parameter rows of the kernels.
    vehicle : VehicleParameters
        The vehicle as the models use it: with a file, its axle cornering stiffnesses are
        the file's at the static loads.
    given_vehicle : VehicleParameters
        The vehicle as it was given.
    tyre : MagicFormulaTyre or None
        The file's tyre.
    warnings : tuple of str
        Static loads outside the file's validity range (``FZMIN``/``FZMAX``).
    """

    name: str
    label: str
    code: int
    table: np.ndarray
    vehicle: object
    given_vehicle: object
    tyre: object = None
    warnings: tuple = field(default=())

    @property
    def from_file(self) -> bool:
        """Whether the tyres come from a ``.tir`` file."""
        return self.tyre is not None

    @property
    def stiffness_source(self) -> str:
        """Where the linear model's axle cornering stiffnesses come from, one line."""
        if not self.from_file:
            return "the vehicle's cornering_stiffness_front and cornering_stiffness_rear"
        return (
            f"the tyre file {self.tyre.tir.source}: slope at zero slip of each axle's two "
            "tyres at their static loads (the vehicle's values are not used)"
        )

    def axle_figures(self) -> dict:
        """``{"front": {...}, "rear": {...}}``: load, stiffness, friction of each axle."""
        loads = (self.vehicle.static_load_front, self.vehicle.static_load_rear)
        figures = {}
        for axle, row, load in zip(AXLE_NAMES, (FRONT, REAR), loads, strict=True):
            entry = {
                "axle_load": float(load),
                "cornering_stiffness": float(self.table[row, STIFFNESS]),
            }
            if self.from_file:
                entry["tyre_load"] = 0.5 * float(load)
                entry["mf_cornering_stiffness"] = 2.0 * self.tyre.cornering_stiffness(0.5 * load)
                entry["peak_friction"] = float(self.table[row, FRICTION])
                given = getattr(self.given_vehicle, f"cornering_stiffness_{axle}")
                entry["vehicle_cornering_stiffness"] = float(given)
            else:
                entry["friction_coefficient"] = float(self.table[row, FRICTION])
            figures[axle] = entry
        return figures

    def to_json_dict(self) -> dict:
        """What ``vdlab cornering --json`` reports under ``"tyre"``."""
        data = {"model": self.name, "label": self.label}
        if self.from_file:
            tir = self.tyre.tir
            data.update(
                file=tir.source,
                version=tir.version,
                tyre_side=tir.tyre_side,
                inflation_pressure=self.tyre.inflation_pressure or None,
            )
        data["stiffness_source"] = self.stiffness_source
        data["axles"] = self.axle_figures()
        data["warnings"] = list(self.warnings)
        return data

    def summary_lines(self) -> list:
        """The lines of the summary text that say which tyres and stiffnesses were used."""
        if not self.from_file:
            return []
        figures = self.axle_figures()
        lines = [
            f"  tyres                     {self.label}, two per axle at their static loads "
            f"({self.tyre.tir.tyre_side} side as measured, the other mirrored)"
            if self.tyre.tir.tyre_side != "unknown"
            else f"  tyres                     {self.label}, two per axle at their static loads"
        ]
        for axle in AXLE_NAMES:
            entry = figures[axle]
            lines.append(
                f"  C_{axle[0]} from the file        {entry['cornering_stiffness']:.6g} N/rad "
                f"(2 tyres at {entry['tyre_load']:.5g} N; 2 Kya = "
                f"{entry['mf_cornering_stiffness']:.6g} N/rad; mu_y {entry['peak_friction']:.3g})"
            )
        lines.append("  the linear model and the feedback use these stiffnesses, not the vehicle's")
        return lines

    def slip_warnings(self, model: str, slip_front, slip_rear) -> list:
        """Lines for slip angles of a run outside the file's ``ALPMIN``/``ALPMAX``."""
        if not self.from_file:
            return []
        limits = self.tyre.tir.validity_ranges().get("slip_angle")
        if limits is None:
            return []
        low, high, _ = limits
        lines = []
        for axle, slips in zip(AXLE_NAMES, (slip_front, slip_rear), strict=True):
            values = np.asarray(slips, dtype=float)
            values = values[np.isfinite(values)]
            if values.size == 0:
                continue
            # the mirrored tyre sees -alpha: both signs must lie in the range
            largest = float(np.max(np.abs(values)))
            outside = largest > high or -largest < low
            if outside:
                lines.append(
                    f"{model} run: the {axle} slip angle reaches {largest:.4g} rad, outside the "
                    f"validity range [{low:g}, {high:g}] rad of {self.tyre.tir.source} "
                    "(ALPMIN/ALPMAX); the Magic Formula is extrapolated there"
                )
        return lines


_READ_FILES: dict = {}
"""``{(path, text): MagicFormulaTyre}`` of the last few ``.tir`` files read by path."""
_READ_FILES_KEPT = 8


def read_tyre_file(path):
    """The :class:`~vdlab.tyres.magic_formula.MagicFormulaTyre` of the ``.tir`` file
    ``path`` (errors name ``tyre_file``).

    The file is read every time, but parsed only when its text differs from the last
    time it was read: parsing costs about twice a whole 10 s step-steer run, and runs of a
    sweep or a page name the same file again and again. The same tyre object is returned
    for the same text (it is not changed by the labs)."""
    from vdlab.errors import InputFileError
    from vdlab.io.paths import read_text
    from vdlab.tyres.magic_formula import MagicFormulaTyre
    from vdlab.tyres.tir import parse_tir_text

    key = (str(path), read_text("tyre_file", path))
    tyre = _READ_FILES.get(key)
    if tyre is None:
        try:  # as vdlab.tyres.tir.read_tir_file does
            tyre = MagicFormulaTyre(parse_tir_text(key[1], key[0]))
        except InputFileError as error:
            raise InputFileError(f"tyre_file: {error.message}", "tyre_file", key[0]) from None
        if len(_READ_FILES) >= _READ_FILES_KEPT:
            del _READ_FILES[next(iter(_READ_FILES))]  # the oldest
        _READ_FILES[key] = tyre
    return tyre


def _as_tyre_file(tyre):
    """The MagicFormulaTyre of ``tyre`` if it names a ``.tir`` file, else None."""
    from vdlab.tyres.magic_formula import MagicFormulaTyre

    if isinstance(tyre, MagicFormulaTyre):
        return tyre
    if isinstance(tyre, os.PathLike) or (
        isinstance(tyre, str) and tyre.strip().lower().endswith(".tir")
    ):
        return read_tyre_file(tyre)
    return None


def check_tyre(tyre):
    """``tyre`` as :func:`axle_tyres` takes it: a law name (``_`` read as ``-``) or a
    :class:`~vdlab.tyres.magic_formula.MagicFormulaTyre` (a ``.tir`` path is read).

    Raises
    ------
    UnknownNameError, InputFileError
        An unknown name, or a file that cannot be read (one line).
    """
    if isinstance(tyre, AxleTyres):
        return tyre.tyre if tyre.from_file else tyre.name
    tyre_file = _as_tyre_file(tyre)
    if tyre_file is not None:
        return tyre_file
    name = tyre.replace("_", "-") if isinstance(tyre, str) else tyre
    if name not in LATERAL_TYRE_MODELS:
        raise UnknownNameError(
            f"tyre = {tyre!r} is not known; choose one of: {', '.join(LATERAL_TYRE_MODELS)}, "
            "or a .tir file (a MagicFormulaTyre, or a path ending in .tir)",
            "tyre",
            tyre,
        )
    return name


def _label(tyre_file) -> str:
    return f"{os.path.basename(tyre_file.tir.source)} (MF {tyre_file.version})"


def axle_tyres(vehicle, tyre) -> AxleTyres:
    """Resolve ``tyre`` (see :func:`check_tyre`) for ``vehicle``.

    Parameters
    ----------
    vehicle : VehicleParameters
    tyre : str, MagicFormulaTyre, path or AxleTyres
        An :class:`AxleTyres` already resolved for this very vehicle object (as given or as used) is
        returned as it is.

    Returns
    -------
    AxleTyres

    Raises
    ------
    UnknownNameError, InputFileError
        An unknown name or an unreadable file.
    ParameterError
        A file whose axle cornering stiffness at a static load lies outside the cornering
        lab's range (naming ``tyre_file``).
    """
    if isinstance(tyre, AxleTyres) and (vehicle is tyre.given_vehicle or vehicle is tyre.vehicle):
        return tyre
    tyre = check_tyre(tyre)
    if isinstance(tyre, str):
        return AxleTyres(tyre, tyre, tyre_code(tyre), tyre_table(vehicle), vehicle, vehicle)
    from vdlab.tyres import mf_kernels

    version, coefficients = tyre.kernel_arguments()
    loads = (vehicle.static_load_front, vehicle.static_load_rear)
    curves = [mf_kernels.axle_curve(version, coefficients, load) for load in loads]
    stiffness = [mf_kernels.axle_curve_stiffness(curve) for curve in curves]
    used = _vehicle_with_file_stiffness(vehicle, tyre, stiffness)
    table = tyre_table(used, np.stack(curves))
    for row, load in zip((FRONT, REAR), loads, strict=True):
        table[row, FRICTION] = tyre.peak_friction(0.5 * load)[1]
    return AxleTyres(
        TIR_NAME, _label(tyre), TIR_CODE, table, used, vehicle, tyre, _load_warnings(tyre, loads)
    )


def _vehicle_with_file_stiffness(vehicle, tyre, stiffness):
    """``vehicle`` with the file's axle stiffnesses; a value outside the lab's ranges is one
    line naming the file."""
    try:
        return vehicle.replace(
            cornering_stiffness_front=stiffness[0], cornering_stiffness_rear=stiffness[1]
        )
    except ParameterError as error:
        raise ParameterError(
            f"tyre_file {tyre.tir.source} cannot be used on this vehicle: with its tyres, "
            f"{error.message}",
            "tyre_file",
            tyre.tir.source,
        ) from None


def _load_warnings(tyre, loads) -> tuple:
    limits = tyre.tir.validity_ranges().get("load")
    if limits is None:
        return ()
    low, high, _ = limits
    lines = []
    for axle, load in zip(AXLE_NAMES, loads, strict=True):
        tyre_load = 0.5 * load
        if not low <= tyre_load <= high:
            lines.append(
                f"tyre_file {tyre.tir.source}: the {axle} tyres' static load {tyre_load:.6g} N "
                f"lies outside the file's validity range [{low:g}, {high:g}] N (FZMIN/FZMAX); "
                "the Magic Formula is extrapolated there"
            )
    return tuple(lines)


__all__ = ["AxleTyres", "TIR_NAME", "axle_tyres", "check_tyre", "FIRST_COEFFICIENT"]
