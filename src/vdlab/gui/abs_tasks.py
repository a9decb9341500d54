"""The ABS page's work, run in a worker process (:mod:`vdlab.gui.worker`): the chosen
conditions braked with the ECU on and with it off. No Panel import."""

from __future__ import annotations

import io

from vdlab import abs_bench as core


def run(rig) -> dict:
    """``{True: result with the ECU on, False: result with it off}`` of the rig."""
    return {on: core.simulate(rig, ecu__enabled=on) for on in (True, False)}


def csv_text(rig, abs_on: bool) -> str:
    """The measurements of one run as CSV text (the CLI's ``--csv`` columns)."""
    buffer = io.StringIO()
    core.simulate(rig, ecu__enabled=abs_on).to_dataframe().to_csv(
        buffer, index=False, float_format="%.9g"
    )
    return buffer.getvalue()


def warm_up() -> None:
    """Brake the paper rig briefly once, so that its kernels are loaded."""
    rig = core.load_preset("paper-rig")
    core.simulate(rig, ecu__enabled=True, end_time=0.05)


def envelope_group(rigs) -> list:
    """The fields of the heat map's points that share a pressure sweep
    (:func:`vdlab.abs_bench.envelope.evaluate_group`): one unit of the page's work."""
    from vdlab.abs_bench.envelope import evaluate_group

    return evaluate_group(rigs)


def utilisation(rig):
    """The R13 adhesion-utilisation experiment of the rig
    (:func:`vdlab.abs_bench.adhesion_utilisation`, with its pressure sweep)."""
    return core.adhesion_utilisation(rig)
