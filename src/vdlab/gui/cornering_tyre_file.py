"""The cornering page's tyre property file (``.tir``), with no Panel import.

A student uploads a ``.tir`` file; the page then runs the non-linear model with two such
tyres per axle at the static loads and the linear model (and the feedback field) with the
file's axle cornering stiffnesses at those loads, as ``vdlab cornering --tyre-file`` does
(:func:`vdlab.cornering.tyre_choice.axle_tyres`). :class:`TyreFile` holds the file as
uploaded (name and text: what the session store keeps) and its parsed tyre; a file that
cannot be read is one line next to the field, and the file loaded before stays in use.
"""

from __future__ import annotations

from dataclasses import dataclass

from vdlab.cornering.tyre_choice import TIR_NAME, axle_tyres
from vdlab.gui.fields import safe_file_name, upload_text
from vdlab.tyres.magic_formula import MagicFormulaTyre
from vdlab.tyres.tir import parse_tir_text

TYRE_FILE_CHOICE = TIR_NAME
"""Value of the tyre choice that runs the uploaded file's tyres."""

TYRE_FILE_OPTION = "tyre file (.tir)"
"""How the tyre choice shows :data:`TYRE_FILE_CHOICE`."""

NO_TYRE_FILE = (
    "Tyre file (.tir): no file loaded; upload one or choose another non-linear tyre model"
)


@dataclass(frozen=True)
class TyreFile:
    """An uploaded ``.tir`` file: its name, its text and the tyre it describes."""

    name: str
    text: str
    tyre: MagicFormulaTyre

    @classmethod
    def from_upload(cls, data: bytes | str, filename: str) -> TyreFile:
        """Read an upload (at most :data:`~vdlab.gui.fields.MAX_UPLOAD_BYTES`, UTF-8).

        Raises
        ------
        VdlabInputError
            Empty, too large, not text, or not a readable ``.tir`` file; the message
            names the file as the student called it (parameter ``tyre_file``).
        """
        name = safe_file_name(filename, "tyre.tir")
        text = upload_text(data, name, "tyre_file", "a tyre property file (.tir)")
        return cls(name, text, MagicFormulaTyre(parse_tir_text(text, source=name)))

    @property
    def label(self) -> str:
        """``"<name> (MF <version>)"``, as the run's summary names the tyres."""
        return f"{self.name} (MF {self.tyre.version})"

    def axle_tyres(self, vehicle):
        """The file's tyres resolved for ``vehicle`` (raises ``ParameterError`` naming
        ``tyre_file`` when its stiffness at a static load is outside the lab's range)."""
        return axle_tyres(vehicle, self.tyre)

    def status(self, vehicle) -> str:
        """One line for the page: the file and the axle cornering stiffnesses the linear
        model then uses (instead of fields C_αf and C_αr)."""
        if vehicle is None:
            return f"Loaded: {self.label}"
        try:
            figures = self.axle_tyres(vehicle).axle_figures()
        except ValueError:
            return f"Loaded: {self.label}"
        front = figures["front"]["cornering_stiffness"]
        rear = figures["rear"]["cornering_stiffness"]
        return (
            f"Loaded: {self.label}. With it the linear model and the feedback use "
            f"C_αf = {front:.5g} N/rad and C_αr = {rear:.5g} N/rad (two tyres per axle at "
            "the static loads), not the C_αf and C_αr of field A."
        )

    def to_saved(self) -> dict:
        """What the session store keeps: the name and the text (parsed again on restore)."""
        return {"name": self.name, "text": self.text}
