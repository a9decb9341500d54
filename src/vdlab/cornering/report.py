"""Both models side by side with the feedback field of W&P section 6.1 (Fig. 18)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdlab.cornering.metrics import HandlingMetrics, handling_metrics
from vdlab.cornering.outcome import DIVERGED
from vdlab.cornering.ranges import check_run_inputs
from vdlab.cornering.result import html_table, write_columns_csv
from vdlab.cornering.simulation import CORNERING_MODELS, require_output_budget, simulate
from vdlab.cornering.tyre_choice import AxleTyres, axle_tyres
from vdlab.errors import ParameterError
from vdlab.integrate import checked_sample_count
from vdlab.units import STANDARD_GRAVITY, deg_to_rad, mps_to_kph, rad_to_deg
from vdlab.validation import require_choice, require_in_range

VALIDITY_LIMIT_G = 0.4
"""Lateral acceleration [g] above which the one-track model is not valid (Segel, W&P
section 4)."""

NEAR_CRITICAL_GAIN_RATIO = 10.0
"""Below the critical speed, a yaw-rate gain above this many times the neutral-steer gain
``V/L`` draws a warning: the gains grow without bound as the speed approaches it (at 10
times, the speed is 95 % of the critical speed) [-]."""


def _json_number(value):
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


@dataclass(frozen=True, eq=False, repr=False)
class CorneringReport:
    """The runs of one experiment and their feedback.

    Attributes
    ----------
    runs : dict
        Model name -> :class:`CorneringResult`.
    metrics : HandlingMetrics
        Linear-model figures at the run's speed.
    warnings : list of str
        Validity alerts (above ``validity_limit_g``), instability (at or above the
        critical speed), gains growing without bound (just below it), divergence of a run.
    end_time, sample_time : float [s]
    validity_limit_g : float [g]
        The limit the validity alerts use (default 0.4 g).
    steady_state_yaw_rate : float or None
        Linear steady-state yaw rate at this speed and steer [rad/s] (None if unstable).
    tyres : AxleTyres or None
        The tyres and where the stiffnesses of the linear model and the metrics came from.
    """

    runs: dict
    metrics: HandlingMetrics
    warnings: list
    end_time: float
    sample_time: float
    validity_limit_g: float = VALIDITY_LIMIT_G
    steady_state_yaw_rate: float | None = None
    tyres: AxleTyres | None = None

    def run_summary(self, model: str) -> dict:
        """The feedback of one run, as in ``to_json_dict()["runs"][model]``."""
        run = self.runs[model]
        peak = run.max_lateral_acceleration
        peak_g = peak / STANDARD_GRAVITY
        return {
            "tyre": run.tyre,
            "max_lateral_acceleration": _json_number(peak),
            "max_lateral_acceleration_g": _json_number(peak_g),
            "valid": bool(peak_g <= self.validity_limit_g),
            "steady_state_yaw_rate": _json_number(self.steady_state_yaw_rate),
            "diverged_at": run.diverged_at,
            "final": {name: _json_number(value) for name, value in run.final.items()},
            "status": run.status,
            "message": run.message,
            "n_steps": run.n_steps,
            "n_rejected_steps": run.n_rejected_steps,
            "n_evaluations": run.n_evaluations,
        }

    def to_json_dict(self) -> dict:
        """Everything ``vdlab cornering --json`` prints (non-finite numbers become null)."""
        first = next(iter(self.runs.values()))
        metrics = {
            key: (_json_number(value) if isinstance(value, float) else value)
            for key, value in self.metrics.to_json_dict().items()
        }
        return {
            "vehicle": first.vehicle.as_dict(),
            "steer": first.steer.describe(),
            "speed": first.speed,
            "end_time": self.end_time,
            "sample_time": self.sample_time,
            **metrics,
            "validity_limit_g": self.validity_limit_g,
            "tyre": self.tyres.to_json_dict() if self.tyres is not None else None,
            "runs": {model: self.run_summary(model) for model in self.runs},
            "warnings": list(self.warnings),
        }

    def to_csv(self, path) -> None:
        """Tidy CSV of all runs: first column ``model``, then the output columns (SI)."""
        write_columns_csv(path, list(self.runs.items()))

    def feedback_rows(self) -> list:
        """``[(quantity, value, unit), ...]``: the feedback field, as the tables show it."""
        m = self.metrics
        rows = [
            ("understeer gradient K", f"{m.understeer_gradient:.6g} = "
             f"{m.understeer_gradient_deg_per_g:.4g} deg/g", "rad/(m/s^2)"),
            ("verdict", m.steer_characteristic, ""),
        ]  # fmt: skip
        if m.critical_speed is not None:
            rows.append(("critical speed", f"{m.critical_speed:.4g}", "m/s"))
        if m.characteristic_speed is not None:
            rows.append(("characteristic speed", f"{m.characteristic_speed:.4g}", "m/s"))
        if not m.unstable:
            rows += [
                ("yaw-rate gain r/delta", f"{m.yaw_rate_gain:.4g}", "1/s"),
                ("lateral acc. gain", f"{m.lateral_acceleration_gain:.4g}", "m/s^2/rad"),
                ("sideslip gain beta/delta", f"{m.sideslip_gain:.4g}", ""),
            ]
        if self.steady_state_yaw_rate is not None:
            rows.append(("steady-state yaw rate", f"{self.steady_state_yaw_rate:.6g}", "rad/s"))
        for model in self.runs:
            summary = self.run_summary(model)
            peak_g = summary["max_lateral_acceleration_g"]
            shown = "unbounded (diverged)" if peak_g is None else f"{peak_g:.3g} g"
            verdict = "valid" if summary["valid"] else f"NOT VALID (> {self.validity_limit_g:g} g)"
            rows.append((f"{model} max |a_y|", f"{shown} -> {verdict}", "g"))
        return rows

    def summary_text(self) -> str:
        """The readable feedback field (what ``vdlab cornering`` prints)."""
        first = next(iter(self.runs.values()))
        m = self.metrics
        vehicle = first.vehicle
        label = f" ({vehicle.name})" if vehicle.name else ""
        lines = [
            f"vdlab cornering: one-track model{label}, {first.steer.describe()}, "
            f"V_x = {first.speed:g} m/s ({mps_to_kph(first.speed):.4g} km/h), "
            f"{self.end_time:g} s at {self.sample_time:g} s",
            "",
            *(self.tyres.summary_lines() if self.tyres is not None else []),
            f"  understeer gradient K     {m.understeer_gradient:.6g} rad/(m/s^2) = "
            f"{m.understeer_gradient_deg_per_g:.4g} deg/g -> {m.steer_characteristic}",
        ]
        if m.critical_speed is not None:
            lines.append(
                f"  critical speed            {m.critical_speed:.4g} m/s "
                f"({mps_to_kph(m.critical_speed):.4g} km/h)"
            )
        if m.characteristic_speed is not None:
            lines.append(
                f"  characteristic speed      {m.characteristic_speed:.4g} m/s "
                f"({mps_to_kph(m.characteristic_speed):.4g} km/h)"
            )
        if not m.unstable:
            lines += [
                f"  yaw-rate gain r/delta     {m.yaw_rate_gain:.4g} 1/s",
                f"  lateral acc. gain         {m.lateral_acceleration_gain:.4g} m/s^2/rad "
                f"({deg_to_rad(m.lateral_acceleration_gain / STANDARD_GRAVITY):.4g} g/deg)",
                f"  sideslip gain beta/delta  {m.sideslip_gain:.4g}",
            ]
        steady = self.steady_state_yaw_rate
        if steady is not None:
            lines.append(
                f"  steady-state yaw rate     {steady:.6g} rad/s ({rad_to_deg(steady):.4g} deg/s)"
            )
        eigen = ", ".join(_format_complex(value) for value in m.eigenvalues)
        lines.append(f"  eigenvalues               {eigen} 1/s")
        if m.natural_frequency is not None:
            lines.append(
                f"  natural frequency         {m.natural_frequency:.4g} rad/s "
                f"({m.natural_frequency / (2 * math.pi):.4g} Hz), damping ratio "
                f"{m.damping_ratio:.4g}"
            )
        lines.append("")
        for model, run in self.runs.items():
            summary = self.run_summary(model)
            tyre = f", tyre {run.tyre}" if model == "nonlinear" else ""
            peak = summary["max_lateral_acceleration"]
            if peak is None:
                shown = "unbounded (diverged)"
            else:
                shown = f"{peak:.4g} m/s^2 = {summary['max_lateral_acceleration_g']:.3g} g"
            verdict = "valid" if summary["valid"] else f"NOT VALID (> {self.validity_limit_g} g)"
            final = run.final
            lines.append(
                f"  {model:<9}{tyre}: max |a_y| {shown} -> {verdict}; final r = "
                f"{final['yaw_rate']:.6g} rad/s, V_y = {final['lateral_velocity']:.6g} m/s, "
                f"X = {final['x']:.6g} m, Y = {final['y']:.6g} m"
            )
        if self.warnings:
            lines.append("")
            lines.extend(f"  warning: {text}" for text in self.warnings)
        return "\n".join(lines)

    def __repr__(self) -> str:
        first = next(iter(self.runs.values()))
        m = self.metrics
        return (
            f"<CorneringReport {', '.join(self.runs)}; {first.steer.describe()}, V_x = "
            f"{first.speed:g} m/s, {self.end_time:g} s; K = {m.understeer_gradient_deg_per_g:.4g}"
            f" deg/g ({m.steer_characteristic}); {len(self.warnings)} warning(s)>"
        )

    def _repr_html_(self) -> str:
        first = next(iter(self.runs.values()))
        title = (
            f"vdlab cornering: {first.vehicle.name or 'vehicle'}, {first.steer.describe()}, "
            f"V_x = {first.speed:g} m/s"
        )
        return html_table(self.feedback_rows(), title=title, warnings=self.warnings)

    def plot(self, variables=("lateral_velocity", "yaw_rate")):
        """Two outputs against time (every model overlaid) and the X-Y trajectory, as a
        matplotlib ``Figure`` (:func:`vdlab.plotting.cornering.plot_report`)."""
        from vdlab.plotting.cornering import plot_report

        return plot_report(self, variables)


def _format_complex(value: complex) -> str:
    if value.imag == 0.0:
        return f"{value.real:.4g}"
    sign = "+" if value.imag > 0 else "-"
    return f"{value.real:.4g} {sign} {abs(value.imag):.4g}j"


def stability_warnings(metrics: HandlingMetrics, speed: float, wheelbase: float) -> list:
    """The warnings of the linear model's stability at ``speed``: at or above the critical
    speed (unstable), or close below it (gains growing without bound)."""
    if metrics.critical_speed is None:
        return []
    if metrics.unstable:
        return [
            f"speed {speed:g} m/s is at or above the critical speed {metrics.critical_speed:.4g} "
            "m/s: the linear model is unstable and its response grows without bound"
        ]
    ratio = metrics.yaw_rate_gain / (speed / wheelbase)
    if ratio < NEAR_CRITICAL_GAIN_RATIO:
        return []
    return [
        f"speed {speed:g} m/s is {100 * (1 - speed / metrics.critical_speed):.2g} % below the "
        f"critical speed {metrics.critical_speed:.4g} m/s, where the steady-state gains grow "
        f"without bound: the yaw-rate gain is {ratio:.3g} times the neutral-steer value V/L, so "
        "the linear steady state is far from what the tyres can give"
    ]


def run_cornering(
    vehicle,
    steer,
    speed,
    end_time,
    sample_time=0.001,
    models=CORNERING_MODELS,
    tyre="dugoff",
    validity_limit_g=VALIDITY_LIMIT_G,
    progress=None,
    runs=None,
) -> CorneringReport:
    """Run the chosen models on the same experiment and compute the feedback field.

    Parameters
    ----------
    vehicle : VehicleParameters
    steer : SteerInput
    speed : float
        Forward speed [m/s].
    end_time, sample_time : float
        Last output instant and output spacing [s] (see :func:`simulate`).
    models : sequence of str
        Any of ``("linear", "nonlinear")``, each at most once.
    tyre : str, MagicFormulaTyre or path
        Tyre of the non-linear model (see :func:`simulate`); with a ``.tir`` file its axle
        cornering stiffnesses are used by the linear model and the metrics too.
    validity_limit_g : float
        Lateral acceleration [g] above which a run is marked not valid (Segel's 0.4 g).
    progress : callable, optional
        ``progress(model, t)`` during long runs (``t`` the instant reached [s]).
    runs : dict, optional
        ``{model: CorneringResult}`` already computed for this experiment (a batch's
        batched kernel, :mod:`vdlab.cornering.batch_run`); the other models are simulated.

    Returns
    -------
    CorneringReport

    Raises
    ------
    VdlabInputError
        Bad values (ParameterError), names (UnknownNameError), a run too large
        (WorkBudgetError), a failed or non-finite run (NonFiniteResultError).
    """
    speed = check_run_inputs(vehicle, steer, speed, end_time, sample_time)
    models = tuple(models)
    if not models:
        raise ParameterError("models = () is empty; choose linear, nonlinear or both", "models")
    for model in models:
        require_choice("model", model, CORNERING_MODELS)
    if len(set(models)) != len(models):
        raise ParameterError(f"models = {models!r} repeats a model", "models")
    validity_limit_g = require_in_range("validity_limit_g", validity_limit_g, 0.0, 10.0, "g")
    # Validated and budgeted before any work: both runs' memory at once.
    require_output_budget(checked_sample_count(end_time, sample_time), len(models))
    tyres = axle_tyres(vehicle, tyre)
    vehicle = tyres.vehicle  # the stiffnesses both models and the metrics use
    metrics = handling_metrics(vehicle, speed)
    computed = dict(runs or {})
    runs = {}
    for model in models:
        if model in computed:
            runs[model] = computed[model]
            continue
        report_progress = None if progress is None else (lambda t, m=model: progress(m, t))
        runs[model] = simulate(
            vehicle, steer, speed, end_time, sample_time, model=model, tyre=tyres,
            progress=report_progress,
        )  # fmt: skip
    warnings = list(tyres.warnings) + stability_warnings(metrics, speed, vehicle.wheelbase)
    for model, run in runs.items():
        if model == "nonlinear":
            warnings += tyres.slip_warnings(model, run.slip_angle_front, run.slip_angle_rear)
        if run.status == DIVERGED:
            warnings.append(f"{model} run {run.message}")
        peak_g = run.max_lateral_acceleration / STANDARD_GRAVITY
        if run.diverged_at is None and peak_g > validity_limit_g:
            warnings.append(
                f"{model} run: max |a_y| = {peak_g:.3g} g exceeds the {validity_limit_g:g} g "
                "validity limit of the one-track model (Segel): results are not valid"
            )
    steady = None
    if not metrics.unstable:
        steady = metrics.yaw_rate_gain * steer.reference_steer(float(end_time))
    return CorneringReport(
        runs=runs,
        metrics=metrics,
        warnings=warnings,
        end_time=float(end_time),
        sample_time=float(sample_time),
        validity_limit_g=validity_limit_g,
        steady_state_yaw_rate=steady,
        tyres=tyres,
    )
