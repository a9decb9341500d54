"""The cornering lab's section of the lab report (:mod:`vdlab.gui.report`): the saved
session restored, its current run re-run by the core, the feedback field, the whole
history and the core's figures."""

from __future__ import annotations

from vdlab.gui.cornering_feedback import feedback_from_json
from vdlab.gui.cornering_fields import INPUT_FIELDS, VEHICLE_FIELDS, field_title, format_number
from vdlab.gui.cornering_render import render_feedback, render_history
from vdlab.gui.cornering_state import CorneringSession
from vdlab.gui.cornering_tasks import report_for
from vdlab.gui.cornering_tyre_file import TYRE_FILE_CHOICE
from vdlab.gui.report import ReportSection, lab_figures, table_html

PLOTTED = ("lateral_velocity", "yaw_rate")


def cornering_section(saved: dict, outputs=PLOTTED) -> ReportSection:
    """The report section of a saved cornering session."""
    session = CorneringSession()
    session.restore(saved)
    section = ReportSection("Cornering lab (one-track model, W&P Figs 17-18)")
    inputs = session.validate()
    parameters = []
    for spec in VEHICLE_FIELDS:
        parameters.append((spec.label, _shown(session, spec.key), spec.unit))
    section.blocks.append(("Vehicle parameters (field A)" + _vehicle_name(session),
                           table_html(("parameter", "value", "unit"), parameters)))  # fmt: skip
    kind = session.values.get("steer_kind")
    rows = [("Steer input", {"step": "step (W&P eq. (1))", "sine": "sine (W&P eq. (2))"}
             .get(kind, f"file {session.steer_file_name}"), "")]  # fmt: skip
    for spec in INPUT_FIELDS:
        if (spec.key == "frequency_hz" and kind != "sine") or (
            spec.key == "steer_deg" and kind == "csv"
        ):
            continue
        unit = session.values["speed_unit"] if spec.key == "speed" else spec.unit
        rows.append((spec.label, _shown(session, spec.key), unit))
    tyre_file = session.tyre_file if session.values.get("tyre") == TYRE_FILE_CHOICE else None
    rows.append(("Non-linear tyre model", tyre_file.label if tyre_file else
                 session.values.get("tyre"), ""))  # fmt: skip
    if tyre_file is not None:
        rows.append(("Tyre file", session.tyre_file_status().removeprefix("Loaded: "), ""))
    section.blocks.append(("Steer input and speed (field B)",
                           table_html(("input", "value", "unit"), rows)))  # fmt: skip
    if inputs is None:
        problems = "; ".join(session.errors.values()) or "the inputs are not complete"
        section.note = f"The saved inputs cannot be run: {problems}"
    else:
        report = report_for(inputs)
        feedback_json = report.to_json_dict()
        section.blocks.append(("Feedback (field D)",
                               render_feedback(feedback_from_json(feedback_json))))  # fmt: skip
        section.figures.extend(lab_figures("cornering", {"report": report,
                                                          "variables": tuple(outputs)}))  # fmt: skip
    count = len(session.history.records)
    if count:
        section.blocks.append((f"Run history ({count} runs, newest first)",
                               render_history(session.history.records, limit=None)))  # fmt: skip
    return section


def _vehicle_name(session) -> str:
    name = session.values.get("vehicle_name") or session.preset
    return f": {name}" if name else ""


def _shown(session, key: str) -> str:
    try:
        return format_number(session.number(key), 6)
    except ValueError:
        return f"{session.values.get(key)!r} ({field_title(key)} is not valid)"
