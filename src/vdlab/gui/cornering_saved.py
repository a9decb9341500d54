"""The cornering page's saved session and address-bar query, with no Panel import.

:func:`saved_state` is what the session store keeps for a browser (the fields as typed,
the preset, the uploaded steer and tyre files, the run history, the faded overlays);
:func:`restore_state` takes it back. :func:`query_of` is the query string of the page's
inputs, so that the address reproduces the experiment; :func:`apply_query` fills the
fields from one. A value in the query is treated as if the student had typed it: a bad
one is shown next to its field.
"""

from __future__ import annotations

from vdlab.gui.cornering_fields import FIELD_SPECS, NONLINEAR_TYRES, SPEED_UNITS, VEHICLE_KEYS
from vdlab.gui.fields import number_text

SAVED_VERSION = 1

_CHOICES = {
    "steer_kind": ("step", "sine"),  # a steer file cannot travel in an address
    "speed_unit": SPEED_UNITS,
    "tyre": NONLINEAR_TYRES,
}


def saved_state(session) -> dict:
    """Everything a reload needs to show this page again (plain data and arrays)."""
    return {
        "version": SAVED_VERSION,
        "values": {
            key: session.values.get(key) for key in (*FIELD_SPECS, *_CHOICES, "vehicle_name")
        },  # fmt: skip
        "preset": session.preset,
        "steer_file": {"name": session.steer_file_name, "text": session.steer_file_text}
        if session.steer_file_text
        else None,
        "tyre_file": session.tyre_file.to_saved() if session.tyre_file is not None else None,
        "keep_overlays": session.keep_overlays,
        "history": session.history.to_saved(),
        "overlays": [
            {"number": overlay.number, "settings": overlay.settings, "columns": overlay.columns}
            for overlay in session.overlays
        ],
    }


def restore_state(session, data: dict) -> None:
    """Take back a :func:`saved_state` (unknown or malformed parts are skipped)."""
    from vdlab.gui.cornering_state import OverlayRun

    if not isinstance(data, dict) or data.get("version") != SAVED_VERSION:
        return
    preset = data.get("preset")
    if preset:
        session.apply_preset(str(preset))
    values = data.get("values") or {}
    for key in (*FIELD_SPECS, *_CHOICES, "vehicle_name"):
        if key in values and values[key] is not None:
            session.values[key] = values[key]
    steer_file = data.get("steer_file")
    if isinstance(steer_file, dict) and steer_file.get("text"):
        kind = session.values.get("steer_kind")
        session.load_steer_csv(str(steer_file["text"]), str(steer_file.get("name") or "steer.csv"))
        session.values["steer_kind"] = kind
    tyre_file = data.get("tyre_file")
    if isinstance(tyre_file, dict) and tyre_file.get("text"):
        tyre = session.values.get("tyre")
        session.load_tyre_file(str(tyre_file["text"]), str(tyre_file.get("name") or "tyre.tir"))
        session.values["tyre"] = tyre
    session.keep_overlays = bool(data.get("keep_overlays", True))
    session.history.restore(data.get("history") or {})
    overlays = []
    for item in data.get("overlays") or ():
        try:
            overlays.append(OverlayRun(int(item["number"]), dict(item["settings"]),
                                       dict(item["columns"])))  # fmt: skip
        except (KeyError, TypeError, ValueError):
            continue
    session.overlays = overlays[: session.overlay_limit]
    session.changed_since_run = []
    session.validate()


def query_of(session) -> dict:
    """``{key: text}`` of the page's inputs for the address bar's query string."""
    query = {}
    if session.preset:
        query["preset"] = session.preset
    for key in VEHICLE_KEYS:
        query[key] = number_text(session.values.get(key))
    kind = session.values.get("steer_kind")
    query["steer_kind"] = kind
    for key in ("steer_deg", "frequency_hz", "speed"):
        query[key] = number_text(session.values.get(key))
    query["speed_unit"] = session.values.get("speed_unit")
    for key in ("end_time", "sample_time"):
        query[key] = number_text(session.values.get(key))
    if session.values.get("tyre") in NONLINEAR_TYRES:  # a tyre file cannot travel in an address
        query["tyre"] = session.values.get("tyre")
    return {key: str(value) for key, value in query.items() if value is not None}


def apply_query(session, query: dict) -> None:
    """Fill the fields from an address's query (unknown keys are ignored; a bad value is
    shown next to its field, as if typed)."""
    if not query:
        return
    if query.get("preset"):
        session.apply_preset(query["preset"])
    for key, choices in _CHOICES.items():
        if key in query and query[key] in choices:
            session.values[key] = query[key]
    for key in FIELD_SPECS:
        if key in query:
            session.values[key] = query[key]
            session.changed_since_run.append(key)
    session.validate()
