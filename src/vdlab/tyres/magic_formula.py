"""The Magic Formula 5.2 / 6.1 / 6.2 tyre of a ``.tir`` file: forces, stiffnesses, axles.

:class:`MagicFormulaTyre` wraps a :class:`~vdlab.tyres.tir.TirFile` and evaluates its
steady-state forces and moments, vectorised over numpy arrays, in vdlab's SAE tyre axes
(``docs/conventions.md``, sign table in ``docs/tir.md``): :meth:`~MagicFormulaTyre.forces`
for pure or combined slip; :meth:`~MagicFormulaTyre.cornering_stiffness`,
:meth:`~MagicFormulaTyre.slip_stiffness`, :meth:`~MagicFormulaTyre.peak_friction` and
:meth:`~MagicFormulaTyre.relaxation_lengths` at a load; :meth:`~MagicFormulaTyre.axle` for
two such tyres at a static axle load; :meth:`~MagicFormulaTyre.kernel_arguments` for the
numba kernels of :mod:`vdlab.tyres.mf_kernels` that simulation loops call.

Inputs outside the file's validity ranges are evaluated as they are (the formulas are
smooth there) and reported: each result lists, per input, how many points left the range,
and :meth:`TyreForces.warnings` words it. Clipping would silently return the force at the
range's edge instead of the one asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from vdlab.errors import ParameterError, UnknownNameError
from vdlab.tyres import mf_kernels as kernels
from vdlab.tyres.mf_coefficients import COEFFICIENT_NAMES, FILE_COEFFICIENTS, INDEX, VERSION_CODES
from vdlab.tyres.tir import TirFile, parse_tir_text, read_tir_file

FORCE_NAMES = ("fx", "fy", "mx", "my", "mz")
CURVE_COLUMNS = ("slip_angle", "slip_ratio", "camber", "load") + (
    "fx", "fy", "fz", "mx", "my", "mz"
)  # fmt: skip
"""Columns of :class:`TyreForces` tables (the tyre lab's names), SI units."""
COLUMN_UNITS = {
    "slip_angle": "rad", "slip_ratio": "-", "camber": "rad", "load": "N", "fx": "N",
    "fy": "N", "fz": "N", "mx": "N m", "my": "N m", "mz": "N m",
}  # fmt: skip


@dataclass(frozen=True)
class TyreForces:
    """Steady-state forces and moments at a set of points (SAE tyre axes, SI).

    Attributes
    ----------
    columns : dict of numpy.ndarray
        :data:`CURVE_COLUMNS`, each one value per point; ``fz`` equals ``load``.
    pressure, speed : float
        [Pa], [m/s] of the evaluation.
    combined : bool
        Combined slip (True) or pure slip (each force from its own slip only).
    out_of_range : dict
        ``{input: number of points outside the file's validity range}`` (only inputs
        with at least one).
    ranges : dict
        ``{input: (low, high, unit)}`` stated by the file.
    source, version : str
    """

    columns: dict
    pressure: float
    speed: float
    combined: bool
    out_of_range: dict = field(default_factory=dict)
    ranges: dict = field(default_factory=dict)
    source: str = ""
    version: str = ""

    def __getattr__(self, name):
        columns = self.__dict__.get("columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError(name)

    def warnings(self) -> list:
        """One line per input that left the file's validity range."""
        lines = []
        for name, count in self.out_of_range.items():
            low, high, unit = self.ranges[name]
            lines.append(
                f"{name}: {count} point(s) outside the file's validity range "
                f"[{low:g}, {high:g}] {unit}; the Magic Formula is extrapolated there"
            )
        return lines

    def to_dataframe(self):
        """A pandas DataFrame of :data:`CURVE_COLUMNS`."""
        import pandas as pd

        return pd.DataFrame({name: self.columns[name] for name in CURVE_COLUMNS})

    def to_csv(self, path_or_file) -> None:
        """Write the table as CSV (units: :data:`COLUMN_UNITS`)."""
        self.to_dataframe().to_csv(path_or_file, index=False, float_format="%.10g")

    def to_json_dict(self) -> dict:
        """Columns as lists, units, conditions and validity warnings (JSON-ready)."""
        return {
            "file": self.source,
            "version": self.version,
            "combined": self.combined,
            "pressure": self.pressure,
            "speed": self.speed,
            "units": dict(COLUMN_UNITS),
            "columns": {name: self.columns[name].tolist() for name in CURVE_COLUMNS},
            "out_of_range": dict(self.out_of_range),
            "warnings": self.warnings(),
        }

    def plot(self, path=None):
        """The force and moment curves (:func:`vdlab.plotting.tir.plot_tyre_forces`)."""
        from vdlab.plotting.tir import plot_tyre_forces

        return plot_tyre_forces(self, path)


@dataclass(frozen=True)
class TirAxle:
    """An axle of two tyres of one ``.tir`` file sharing a static load.

    The tyre on the side the file was measured for is evaluated as it is, the other one
    mirrored (when the file names no side, both as they are), so the axle's lateral force
    is the sum a one-track model needs.
    """

    tyre: MagicFormulaTyre
    axle_load: float

    @property
    def tyre_load(self) -> float:
        """Load of each tyre [N]."""
        return 0.5 * self.axle_load

    @property
    def cornering_stiffness(self) -> float:
        """Cornering stiffness of the axle [N/rad]: twice the tyre's at half the load."""
        return 2.0 * self.tyre.cornering_stiffness(self.tyre_load)

    def lateral_force(self, slip_angle):
        """Axle lateral force [N] (SAE) at slip angles [rad] (pure side slip, no camber)."""
        version, coefficients = self.tyre.kernel_arguments()
        angles = np.asarray(slip_angle, dtype=float)
        flat = np.array(
            [
                kernels.axle_lateral_force(version, coefficients, a, self.axle_load)
                for a in angles.ravel()
            ]
        )
        return flat.reshape(angles.shape) if angles.shape else float(flat[0])

    def kernel_arguments(self):
        """``(version, coefficients, axle_load)`` for
        :func:`vdlab.tyres.mf_kernels.axle_lateral_force`."""
        version, coefficients = self.tyre.kernel_arguments()
        return version, coefficients, self.axle_load


class MagicFormulaTyre:
    """The Magic Formula tyre of a ``.tir`` file.

    Parameters
    ----------
    tir : TirFile
        As read by :func:`vdlab.tyres.tir.read_tir_file`.
    """

    def __init__(self, tir: TirFile):
        self.tir = tir
        self.version = tir.version
        values = [tir.coefficient(name) for name in FILE_COEFFICIENTS]
        coefficients = np.array(values + [1.0, 0.0])
        nominal = tir.coefficient("NOMPRES") or tir.coefficient("INFLPRES")
        inflation = tir.coefficient("INFLPRES") or nominal
        coefficients[INDEX["NOMPRES"]] = nominal
        coefficients[INDEX["INFLPRES"]] = inflation
        coefficients[INDEX["AXLE_MIRRORS_ONE"]] = 1.0 if tir.tyre_side != "unknown" else 0.0
        coefficients.setflags(write=False)
        self._coefficients = coefficients

    @classmethod
    def from_file(cls, path, parameter: str = "tyre_file") -> MagicFormulaTyre:
        """Read ``path`` (a ``.tir`` file) and build its tyre."""
        return cls(read_tir_file(path, parameter))

    def __repr__(self) -> str:
        return f"MagicFormulaTyre({self.tir.source!r}, MF {self.version})"

    @property
    def nominal_load(self) -> float:
        """``FNOMIN`` [N]."""
        return self.tir.nominal_load

    @property
    def inflation_pressure(self) -> float:
        """The file's inflation pressure [Pa] (``INFLPRES``, else ``NOMPRES``; 0 if none)."""
        return float(self._coefficients[INDEX["INFLPRES"]])

    @property
    def reference_speed(self) -> float:
        """``LONGVL`` [m/s]."""
        return float(self._coefficients[INDEX["LONGVL"]])

    def coefficient(self, name: str) -> float:
        """The value the evaluator uses for coefficient ``name``."""
        return float(self._coefficients[INDEX[name]])

    def kernel_arguments(self, side: str | None = None):
        """``(version code, coefficient array)`` for the kernels of
        :mod:`vdlab.tyres.mf_kernels`; ``side`` ``"left"``/``"right"`` mounts the tyre there
        (mirrored when opposite to the file's ``TYRESIDE``), None as measured."""
        coefficients = self._coefficients
        if self._mirror(side) < 0:
            coefficients = coefficients.copy()
            coefficients[INDEX["MIRROR"]] = -1.0
            coefficients.setflags(write=False)
        return VERSION_CODES[self.version], coefficients

    def _mirror(self, side) -> float:
        if side is None:
            return 1.0
        if side not in ("left", "right"):
            raise UnknownNameError(
                f"side = {side!r} is not known; choose one of: left, right", "side", side
            )
        file_side = self.tir.tyre_side
        return -1.0 if file_side != "unknown" and file_side != side else 1.0

    def _pressure(self, pressure) -> float:
        if pressure is None:
            return self.inflation_pressure
        from vdlab.validation import require_positive

        value = require_positive("pressure", pressure, "Pa")
        if self.version == "5.2":
            raise ParameterError(
                f"pressure = {value:g} Pa is not used: MF 5.2 ({self.tir.source}) has no "
                "pressure terms; leave the pressure out",
                "pressure",
                value,
            )
        if self.coefficient("NOMPRES") <= 0:
            raise ParameterError(
                f"pressure = {value:g} Pa is not used: {self.tir.source} has no NOMPRES "
                "(nominal pressure); leave the pressure out",
                "pressure",
                value,
            )
        return value

    def forces(
        self,
        slip_ratio=0.0,
        slip_angle=0.0,
        camber=0.0,
        load=None,
        pressure=None,
        speed=None,
        combined: bool = True,
        side: str | None = None,
    ) -> TyreForces:
        """Steady-state forces and moments (SAE tyre axes) at broadcast inputs.

        Parameters
        ----------
        slip_ratio : array_like
            Longitudinal slip ``kappa`` [-] (> 0 driving, -1 locked).
        slip_angle, camber : array_like
            [rad], signs of ``docs/tir.md`` (positive slip angle: force to the right).
        load : array_like, optional
            Normal load [N] >= 0 (default ``FNOMIN``).
        pressure : float, optional
            Inflation pressure [Pa] (MF 6.x; default the file's).
        speed : float, optional
            Forward speed [m/s] > 0 (rolling moment, speed decay; default ``LONGVL``).
        combined : bool
            Combined slip (default) or pure slip.
        side : {"left", "right"}, optional
            Mount the tyre on that side (mirrored if opposite to ``TYRESIDE``).
        """
        from vdlab.validation import require_positive

        load = self.nominal_load if load is None else load
        inputs = {
            "slip_ratio": slip_ratio,
            "slip_angle": slip_angle,
            "camber": camber,
            "load": load,
        }
        arrays = {}
        for name, value in inputs.items():
            array = np.asarray(value, dtype=float)
            bad = ~np.isfinite(array)
            if bad.any():
                raise ParameterError(
                    f"{name} = {array[bad].ravel()[0]:g} is not allowed; finite values are "
                    "required",
                    name,
                    float(array[bad].ravel()[0]),
                )
            arrays[name] = array
        if np.any(arrays["load"] < 0):
            raise ParameterError(
                f"load = {arrays['load'].min():g} N is not allowed; loads must be >= 0",
                "load",
                float(arrays["load"].min()),
            )
        for name in ("slip_angle", "camber"):
            if np.any(np.abs(arrays[name]) >= 0.5 * math.pi):
                raise ParameterError(
                    f"{name} = {float(np.abs(arrays[name]).max()):g} rad is not allowed; it "
                    "must lie in (-pi/2, pi/2)",
                    name,
                )
        pressure = self._pressure(pressure)
        speed = self.reference_speed if speed is None else require_positive("speed", speed)
        shaped = np.broadcast_arrays(*arrays.values())
        shape = shaped[0].shape
        flat = [np.ascontiguousarray(a, dtype=float).ravel() for a in shaped]
        count = flat[0].size
        version, coefficients = self.kernel_arguments(side)
        forces = kernels.tyre_forces_numpy(
            version, coefficients, flat[0], flat[1], flat[2], flat[3],
            np.float64(pressure), np.float64(speed), bool(combined),
        )  # fmt: skip
        columns = dict(zip(("slip_ratio", "slip_angle", "camber", "load"), shaped, strict=True))
        columns = {name: np.array(value) for name, value in columns.items()}
        for name, values in zip(FORCE_NAMES, forces, strict=True):
            columns[name] = np.broadcast_to(values, (count,)).reshape(shape).copy()
        columns["fz"] = columns["load"].copy()
        checked = dict(inputs, pressure=pressure)
        return TyreForces(
            columns=columns,
            pressure=pressure,
            speed=speed,
            combined=bool(combined),
            out_of_range=self._out_of_range({k: columns.get(k, v) for k, v in checked.items()}),
            ranges=self.tir.validity_ranges(),
            source=self.tir.source,
            version=self.version,
        )

    def _out_of_range(self, values: dict) -> dict:
        counts = {}
        for name, (low, high, _unit) in self.tir.validity_ranges().items():
            if name == "pressure" and self.version == "5.2":
                continue
            array = np.asarray(values[name], dtype=float)
            outside = int(np.count_nonzero((array < low) | (array > high)))
            if outside:
                counts[name] = outside
        return counts

    def _stiffnesses(self, load, pressure, camber, checked_pressure=None):
        from vdlab.validation import require_finite, require_positive

        load = require_positive("load", load, "N")
        camber = require_finite("camber", camber, "rad")
        if checked_pressure is None:
            checked_pressure = self._pressure(pressure)
        version, coefficients = self.kernel_arguments()
        return kernels.stiffnesses(version, coefficients, load, checked_pressure, camber)

    def cornering_stiffness(self, load=None, pressure=None, camber=0.0) -> float:
        """The model's cornering stiffness ``-Kya`` [N/rad] (> 0 in SAE) at ``load`` [N]
        (default ``FNOMIN``), [2] 3rd ed. eq. (4.E25)."""
        return float(self._stiffnesses(load or self.nominal_load, pressure, camber)[0])

    def slip_stiffness(self, load=None, pressure=None) -> float:
        """The model's longitudinal slip stiffness ``Kxk`` [N] (per unit slip) at ``load``
        [N], [2] 3rd ed. eq. (4.E15)."""
        return float(self._stiffnesses(load or self.nominal_load, pressure, 0.0)[1])

    def peak_friction(self, load=None, pressure=None) -> tuple:
        """``(mu_x, mu_y)``: the peak factors ``D/Fz`` [-] of pure slip at ``load`` [N],
        zero camber ([2] 3rd ed. eqs. (4.E13), (4.E23))."""
        _, _, mux, muy = self._stiffnesses(load or self.nominal_load, pressure, 0.0)
        return float(mux), float(muy)

    def relaxation_lengths(self, load=None, pressure=None) -> tuple:
        """``(sigma_kappa, sigma_alpha)`` [m] at ``load`` [N], or None where the file has no
        data: MF 6.x from the carcass stiffnesses (``Kxk / Cx``, ``Kya / Cy``, [73]); else
        MF 5.2's ``PTX``/``PTY`` formulas (PAC2002, as [72] evaluates them)."""
        load = float(load or self.nominal_load)
        pressure = self._pressure(pressure)
        c = self.coefficient
        fz0 = c("LFZO") * c("FNOMIN")
        dfz = (load - fz0) / fz0
        nominal = c("NOMPRES")
        dpi = (pressure - nominal) / nominal if self.version != "5.2" and nominal > 0 else 0.0
        kya, kxk, _, _ = self._stiffnesses(load, None, 0.0, checked_pressure=pressure)
        r0 = c("UNLOADED_RADIUS")
        sigma_kappa = sigma_alpha = None
        if c("LONGITUDINAL_STIFFNESS") > 0:
            cx = c("LONGITUDINAL_STIFFNESS") * (1 + c("PCFX1") * dfz + c("PCFX2") * dfz**2)
            sigma_kappa = kxk / (cx * (1 + c("PCFX3") * dpi))
        elif self.tir.get("PTX1") is not None:
            sigma_kappa = load * (c("PTX1") + c("PTX2") * dfz) * math.exp(-c("PTX3") * dfz)
            sigma_kappa *= r0 / c("FNOMIN") * c("LSGKP")
        if c("LATERAL_STIFFNESS") > 0:
            cy = c("LATERAL_STIFFNESS") * (1 + c("PCFY1") * dfz + c("PCFY2") * dfz**2)
            sigma_alpha = kya / (cy * (1 + c("PCFY3") * dpi))
        elif self.tir.get("PTY1") is not None and c("PTY2") != 0:
            sigma_alpha = c("PTY1") * math.sin(2 * math.atan(load / (c("PTY2") * fz0)))
            sigma_alpha *= r0 * c("LFZO") * c("LSGAL")
        as_float = [None if s is None else abs(float(s)) for s in (sigma_kappa, sigma_alpha)]
        return tuple(as_float)

    def axle(self, axle_load) -> TirAxle:
        """Two such tyres sharing ``axle_load`` [N] (> 0), one on each side."""
        from vdlab.validation import require_positive

        return TirAxle(self, require_positive("axle_load", axle_load, "N"))


def read_tyre(path, parameter: str = "tyre_file") -> MagicFormulaTyre:
    """The :class:`MagicFormulaTyre` of the ``.tir`` file ``path``."""
    return MagicFormulaTyre.from_file(path, parameter)


TIR_PRESET_FOLDER = "presets/tir"


def list_tir_presets() -> list:
    """Names of the ``.tir`` files shipped with vdlab (``vdlab/presets/tir``)."""
    root = resources.files("vdlab").joinpath(TIR_PRESET_FOLDER)
    return sorted(p.name[:-4] for p in root.iterdir() if p.name.lower().endswith(".tir"))


def load_tir_preset(name: str) -> MagicFormulaTyre:
    """A shipped ``.tir`` file by name (``_`` read as ``-``), see ``docs/tir.md``."""
    from vdlab.validation import require_choice

    wanted = str(name).replace("_", "-")
    names = list_tir_presets()
    matches = {n.replace("_", "-"): n for n in names}
    require_choice("tyre_preset", wanted, matches)
    path = resources.files("vdlab").joinpath(TIR_PRESET_FOLDER, matches[wanted] + ".tir")
    return MagicFormulaTyre(parse_tir_text(path.read_text(encoding="utf-8"), str(path)))


__all__ = [
    "COEFFICIENT_NAMES",
    "COLUMN_UNITS",
    "CURVE_COLUMNS",
    "MagicFormulaTyre",
    "TirAxle",
    "TyreForces",
    "list_tir_presets",
    "load_tir_preset",
    "read_tyre",
]
