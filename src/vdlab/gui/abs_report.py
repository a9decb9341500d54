"""The ABS lab's section of the lab report (:mod:`vdlab.gui.report`): the saved session
restored, its conditions braked again with the ECU on and off, the results side by side,
the whole history and the core's figures."""

from __future__ import annotations

from vdlab.gui import abs_tasks as tasks
from vdlab.gui.abs_experiments import utilisation_rows
from vdlab.gui.abs_state import (
    CHOICE_LABELS,
    FIELDS,
    HISTORY_COLUMNS,
    WHEEL_FIELDS,
    AbsSession,
    history_row,
)
from vdlab.gui.fields import number_text
from vdlab.gui.history import history_table_html
from vdlab.gui.report import ReportSection, lab_figures, table_html


def abs_section(saved: dict) -> ReportSection:
    """The report section of a saved ABS session."""
    session = AbsSession()
    session.restore(saved)
    section = ReportSection("ABS lab (tri-axle rig on drums, W&P Figs 7-10)")
    rows = [("Preset", session.preset or "custom", "")]
    for spec in FIELDS + WHEEL_FIELDS:
        rows.append((spec.label, number_text(session.values.get(spec.key)), spec.unit))
    rows += [("Tyre–drum surface", session.values.get("surface"), ""),
             ("Two-wheel modulators MB, MC", f"select-{session.values.get('select')}", "")]  # fmt: skip
    rows += [(CHOICE_LABELS[key], str(session.values.get(key)), "")
             for key in ("surface_left", "surface_right", "reference")]  # fmt: skip
    section.blocks.append(("Rig and conditions", table_html(("input", "value", "unit"), rows)))
    rig = session.validate()
    if rig is None:
        section.note = "The saved conditions cannot be run: " + "; ".join(session.errors.values())
    else:
        runs = tasks.run(rig)
        session.runs = runs
        section.blocks.append(("Results: ABS off and on", table_html(
            ("quantity", "unit", "ABS off", "ABS on"), session.results_rows())))  # fmt: skip
        section.note = session.summary()
        section.figures.extend(lab_figures("abs", {"on": runs[True], "off": runs[False]}))
    heat_map = session.heat_map
    if heat_map is not None and heat_map.done_points:
        state = "complete" if heat_map.finished else (
            f"{heat_map.done_points} of {len(heat_map.points)} points")  # fmt: skip
        columns = (heat_map.axis_title("x"), heat_map.axis_title("y"), "ABS off [m]",
                   "ABS on [m]", "gain off − on [m]", "ε [-]")  # fmt: skip
        section.blocks.append((f"Heat map ({state}): stopping distance and ε",
                               table_html(columns, heat_map.table_rows())))  # fmt: skip
    if session.utilisation:
        section.blocks.append(("Adhesion utilisation (UNECE R13 Annex 13)", table_html(
            ("quantity", "value", "unit"), utilisation_rows(session.utilisation))))  # fmt: skip
    count = len(session.history.records)
    if count:
        section.blocks.append((f"Run history ({count} runs, newest first)", history_table_html(
            session.history.records, HISTORY_COLUMNS, history_row, "vdlab-abs-history-table",
            None)))  # fmt: skip
    return section
