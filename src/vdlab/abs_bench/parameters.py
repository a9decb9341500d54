"""Parameters of the ABS workbench: drums, wheels, pneumatics, ECU and the run.

All frozen dataclasses, validated on construction (one-line
:class:`~vdlab.errors.ParameterError` naming the field, its value and the allowed range).
SI units: m, s, kg, N, N m, Pa (gauge pressures), K.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

from vdlab.abs_bench.layout import REFERENCE_SOURCES, SELECT_MODES, WHEEL_LABELS, WHEEL_SIDES
from vdlab.abs_bench.ranges import (
    DRUM_RANGES,
    ECU_RANGES,
    PNEUMATIC_RANGES,
    RUN_RANGES,
    WHEEL_RANGES,
)
from vdlab.abs_bench.tir_contact import TirFrictionCurve
from vdlab.errors import ParameterError
from vdlab.tyres.longitudinal import FrictionCurve, surface
from vdlab.tyres.magic_formula import MagicFormulaTyre
from vdlab.validation import require_choice


def _check_ranges(obj, ranges):
    """Check every field of ``obj`` named in ``ranges`` (and store it as a float)."""
    for name, entry in ranges.items():
        object.__setattr__(obj, name, entry.check(getattr(obj, name)))


@dataclass(frozen=True)
class WheelParameters:
    """One wheel of the rig, pressed against its drum.

    Parameters
    ----------
    radius : float
        Rolling radius R [m].
    inertia : float
        Moment of inertia of wheel, toothed ring and brake disc about the axle [kg m²].
    vertical_load : float
        Load F_z pressing the tyre on the drum, set by the strut nuts [N]. Independent of
        the equivalent vehicle mass (the paper: similitude of both could not be kept).
    brake_gain : float
        Brake torque per unit chamber pressure above the push-out threshold [N m/Pa]
        (chamber area × lever ratio × caliper gain × pad friction × disc radius).
    pushout_pressure : float
        Chamber pressure needed to overcome the return spring and bring the pads into
        contact [Pa].
    """

    radius: float = 0.2
    inertia: float = 0.4
    vertical_load: float = 2500.0
    brake_gain: float = 1.6e-3
    pushout_pressure: float = 0.3e5

    def __post_init__(self):
        _check_ranges(self, WHEEL_RANGES)


@dataclass(frozen=True)
class PneumaticParameters:
    """Driver's valve, relay valve, lines, modulators and brake chambers.

    Parameters
    ----------
    control_pressure : float
        Final brake control pressure set at the driver's (foot) valve, gauge [Pa].
    control_rise_time : float
        Time constant of the control-pressure step at the driver's valve [s] (0: ideal step).
    reservoir_pressure : float
        Supply reservoir pressure, gauge [Pa]; the relay valve cannot deliver more.
    line_delay : float
        Dead time of the control line from the driver's valve to the relay valve [s].
    fill_time_constant : float
        First-order time constant of a chamber filled by the relay valve through an open
        modulator [s].
    relay_exhaust_time_constant : float
        Time constant of a chamber emptied back through the relay valve (control pressure
        below chamber pressure) [s].
    modulator_exhaust_time_constant : float
        Time constant of a chamber emptied through its ABS modulator's exhaust [s].
    modulator_delay : float
        Switching delay of a modulator solenoid after the ECU's command [s]; rounded up to
        whole ECU cycles.
    chamber_volume : float
        Brake chamber volume used for the air-consumption estimate [m³].
    air_temperature : float
        Air temperature for the air-consumption estimate [K].

    Notes
    -----
    Typical values (UNECE R13, Annex 6; EU 2015/68): after a 0.2 s actuation the slowest
    chamber must reach 75 % of its asymptotic pressure within 0.6 s. A first-order lag with
    0.15 s dead time meets it with τ ≈ 0.33 s; the defaults here (line 0.04 s, valve 0.04 s,
    chamber 0.12 s) reach 75 % in about 0.25 s, the fast response the paper reports.
    """

    control_pressure: float = 6.0e5
    control_rise_time: float = 0.04
    reservoir_pressure: float = 8.0e5
    line_delay: float = 0.04
    fill_time_constant: float = 0.12
    relay_exhaust_time_constant: float = 0.10
    modulator_exhaust_time_constant: float = 0.06
    modulator_delay: float = 0.01
    chamber_volume: float = 0.5e-3
    air_temperature: float = 293.15

    def __post_init__(self):
        _check_ranges(self, PNEUMATIC_RANGES)


@dataclass(frozen=True)
class EcuParameters:
    """The ABS electronic control unit: a reference-speed estimate and the threshold logic
    of the Bosch handbook's control cycle [6] (:mod:`vdlab.abs_bench.ecu_kernels`).

    Parameters
    ----------
    enabled : bool
        ``False``: the ECU is off and the brakes work as a conventional system.
    cycle_time : float
        Sampling and decision period of the ECU [s].
    deceleration_threshold : float
        The smallest ``-a`` threshold, as a positive wheel peripheral deceleration
        [m/s²]; see ``deceleration_margin``.
    acceleration_threshold : float
        The ``+a`` threshold of wheel peripheral acceleration [m/s²].
    strong_acceleration_threshold : float
        The ``+A`` threshold [m/s²], > ``+a``.
    slip_threshold : float
        Pseudo-slip λ1 that turns a hold into a pressure reduction [-].
    deep_slip_threshold : float
        Pseudo-slip λ2 > λ1 that forces a reduction whatever the deceleration [-].
    select : str
        ``low``, ``high`` or ``individual`` for MB and MC (see
        :data:`~vdlab.abs_bench.layout.SELECT_MODES`).
    rear_select : str
        The same for MA, the rear-axle modulator.
    reference_deceleration_limit : float
        Largest deceleration the reference-speed estimate may assume [m/s²] (2.5 g: beyond
        what the rig's tyres transmit).
    locked_reference_deceleration : float
        Smallest deceleration the reference assumes when it extrapolates [m/s²], also while
        every wheel is locked and tells nothing about the drums.
    cutout_speed : float
        Below this reference speed the ECU stops regulating and lets full pressure through
        (wheel-speed sensors are unreliable near standstill) [m/s].
    pulse_build_time, pulse_hold_time : float
        Pressure build-up "in small steps" after a cycle: open for ``pulse_build_time``,
        hold for ``pulse_hold_time`` [s] (rounded to whole ECU cycles, at least one).
    reference : str
        ``wheels``: the reference speed is estimated from the six wheel sensors;
        ``fifth-wheel``: the ECU reads the drum speed itself, a perfect reference
        (:data:`~vdlab.abs_bench.layout.REFERENCE_SOURCES`).
    plausibility_margin : float
        Relative margin on the pressure-dependent plausibility bound of the deceleration
        (the ECU's calibration of the brakes, known to this fraction) [-].
    deceleration_margin : float
        The ``-a`` threshold in force is the larger of ``deceleration_threshold`` and the
        estimated vehicle deceleration + ``deceleration_margin`` +
        ``slip_rate_threshold`` × v_ref [m/s²]: a wheel merely following a hard-braked
        drum does not cross it.
    slip_speed_difference : float
        Added to the slip thresholds as ``slip_speed_difference / v_ref`` [m/s]: at low
        speed a speed difference, not a ratio, tells slip from the estimate's error.
    rebuild_fraction : float
        After a wheel re-grips, the pressure returns at once to this fraction of the
        pressure at which it last became unstable, then builds in small steps [-].
    slip_rate_threshold : float
        Rate of slip growth [1/s] times the reference speed added to ``-a`` (the slip of a
        wheel still gripping grows at up to about 1/s while the pressure rises).
    pulse_pressure_step : float
        Largest pressure rise of one build pulse, as a fraction of the last trip pressure
        [-]: small steps whatever the supply pressure and the wheel's load.
    hold_speed : float
        Below this reference speed the ECU holds the pressure after a cycle instead of
        building further [m/s]: near standstill a wheel locks within milliseconds of its
        brake exceeding its grip, faster than any valve.
    select_low_slip_limit : float
        Modified select-low (``select``/``rear_select`` = ``low``): a pair's pressure
        follows its better-gripping wheel while the other's pseudo-slip stays below this
        limit (plus ``slip_speed_difference / v_ref``), and the wheel nearer to lock
        governs from the moment it passes it until it grips again [-]; 0: pure select-low
        (the wheel nearer to lock always governs).
    """

    enabled: bool = True
    cycle_time: float = 0.005
    deceleration_threshold: float = 5.0
    acceleration_threshold: float = 4.0
    strong_acceleration_threshold: float = 30.0
    slip_threshold: float = 0.10
    deep_slip_threshold: float = 0.35
    select: str = "low"
    rear_select: str = "low"
    reference_deceleration_limit: float = 25.0
    locked_reference_deceleration: float = 0.5
    cutout_speed: float = 0.3
    pulse_build_time: float = 0.005
    pulse_hold_time: float = 0.02
    reference: str = "wheels"
    plausibility_margin: float = 0.1
    deceleration_margin: float = 4.0
    slip_speed_difference: float = 0.3
    rebuild_fraction: float = 0.8
    slip_rate_threshold: float = 1.2
    pulse_pressure_step: float = 0.04
    hold_speed: float = 2.0
    select_low_slip_limit: float = 0.2

    def __post_init__(self):
        if not isinstance(self.enabled, bool):
            raise ParameterError(
                f"enabled = {self.enabled!r} is not allowed; it must be true or false", "enabled"
            )
        _check_ranges(self, ECU_RANGES)
        if self.strong_acceleration_threshold <= self.acceleration_threshold:
            raise ParameterError(
                f"strong_acceleration_threshold = {self.strong_acceleration_threshold:g} m/s² "
                f"is not allowed; it must exceed acceleration_threshold = "
                f"{self.acceleration_threshold:g} m/s²",
                "strong_acceleration_threshold",
            )
        if self.deep_slip_threshold <= self.slip_threshold:
            raise ParameterError(
                f"deep_slip_threshold = {self.deep_slip_threshold:g} is not allowed; it must "
                f"exceed slip_threshold = {self.slip_threshold:g}",
                "deep_slip_threshold",
                self.deep_slip_threshold,
            )
        if self.locked_reference_deceleration > self.reference_deceleration_limit:
            raise ParameterError(
                f"locked_reference_deceleration = {self.locked_reference_deceleration:g} m/s² "
                "is not allowed; it must not exceed reference_deceleration_limit = "
                f"{self.reference_deceleration_limit:g} m/s²",
                "locked_reference_deceleration",
                self.locked_reference_deceleration,
            )
        require_choice("select", self.select, SELECT_MODES)
        require_choice("rear_select", self.rear_select, SELECT_MODES)
        require_choice("reference", self.reference, REFERENCE_SOURCES)


MAX_INITIAL_SPEED = RUN_RANGES["initial_speed"].high
"""Largest initial speed accepted [m/s] (:data:`vdlab.abs_bench.ranges.RUN_RANGES`)."""


def _default_wheels():
    return tuple(WheelParameters() for _ in WHEEL_LABELS)


@dataclass(frozen=True)
class RigParameters:
    """The whole workbench and the run.

    Parameters
    ----------
    initial_speed : float
        Drum surface ("vehicle") speed when the brakes are applied [m/s]; above
        ``stop_speed`` and at most :data:`MAX_INITIAL_SPEED`.
    equivalent_mass : float
        Vehicle mass the drums represent [kg]: the drum set's moment of inertia is
        ``equivalent_mass * drum_radius**2`` so that its kinetic energy is the vehicle's.
    drum_radius : float
        Drum radius R_d [m]; vehicle speed is drum angular velocity × R_d.
    drag_torque : float
        Constant bearing and belt drag on the drum set while it turns [N m].
    drag_damping : float
        Speed-proportional drag on the drum set [N m s/rad].
    wheels : tuple of WheelParameters
        Six wheels in the order of :data:`~vdlab.abs_bench.layout.WHEEL_LABELS`.
    friction : FrictionCurve
        Tyre–drum friction–slip curve, the same for the six contacts.
    pneumatics : PneumaticParameters
    ecu : EcuParameters
    end_time : float
        Longest run [s]; the run ends earlier when the drums stop.
    time_step : float
        Integration step [s]; the ECU cycle must be a whole number of steps.
    output_step : float
        Sampling period of the recorded measurements [s], a whole number of steps.
    stop_speed : float
        Drum surface speed at which the drums count as stopped and the run ends [m/s].
    slip_speed_floor : float
        Speed below which the slip denominator is held constant (regularisation, see
        :func:`vdlab.tyres.longitudinal.braking_slip`) [m/s].
    lock_slip : float
        A wheel counts as locked while its true slip is at least this [-].
    friction_left, friction_right : FrictionCurve or None
        A surface for one side of the drums only (split μ); None: ``friction``.
    tyre : MagicFormulaTyre or None
        A ``.tir`` tyre on all six wheels, each at its own vertical load; it replaces the
        friction curves (``friction``, ``friction_left``, ``friction_right`` unused).
    """

    initial_speed: float = 14.0
    equivalent_mass: float = 2000.0
    drum_radius: float = 0.29
    drag_torque: float = 5.0
    drag_damping: float = 0.0
    wheels: tuple = field(default_factory=_default_wheels)
    friction: FrictionCurve = field(default_factory=lambda: surface("drum"))
    pneumatics: PneumaticParameters = field(default_factory=PneumaticParameters)
    ecu: EcuParameters = field(default_factory=EcuParameters)
    end_time: float = 20.0
    time_step: float = 2.5e-4
    output_step: float = 1.0e-3
    stop_speed: float = 0.01
    slip_speed_floor: float = 0.05
    lock_slip: float = 0.95
    friction_left: FrictionCurve | None = None
    friction_right: FrictionCurve | None = None
    tyre: MagicFormulaTyre | None = None

    def __post_init__(self):
        _check_ranges(self, RUN_RANGES)
        _check_ranges(self, DRUM_RANGES)
        if self.initial_speed <= self.stop_speed:
            raise ParameterError(
                f"initial_speed = {self.initial_speed:g} m/s is not allowed; it must exceed "
                f"stop_speed = {self.stop_speed:g} m/s",
                "initial_speed",
                self.initial_speed,
            )
        wheels = tuple(self.wheels)
        if len(wheels) != len(WHEEL_LABELS) or not all(
            isinstance(w, WheelParameters) for w in wheels
        ):
            raise ParameterError(
                f"wheels has {len(wheels)} entries; the rig needs 6 WheelParameters "
                f"({', '.join(WHEEL_LABELS)})",
                "wheels",
            )
        object.__setattr__(self, "wheels", wheels)
        parts = (
            ("friction", FrictionCurve),
            ("pneumatics", PneumaticParameters),
            ("ecu", EcuParameters),
        )
        for name, expected in parts:
            if not isinstance(getattr(self, name), expected):
                raise ParameterError(f"{name} must be a {expected.__name__}", name)
        for name in ("friction_left", "friction_right"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, FrictionCurve):
                raise ParameterError(f"{name} must be a FrictionCurve or None", name)
        if self.tyre is not None and not isinstance(self.tyre, MagicFormulaTyre):
            raise ParameterError(
                "tyre must be a MagicFormulaTyre (vdlab.tyres.magic_formula.read_tyre) or None",
                "tyre",
            )
        if self.tyre is not None:
            for label, wheel in zip(WHEEL_LABELS, wheels, strict=True):
                try:
                    TirFrictionCurve(self.tyre, wheel.vertical_load)
                except ParameterError as error:
                    given = f"vertical_load = {error.value:g} N"
                    message = error.message.replace(given, f"{given} (wheel {label})", 1)
                    raise ParameterError(message, "vertical_load", error.value) from None
        longest = max(
            ("time_step", self.time_step),
            ("output_step", self.output_step),
            ("ecu.cycle_time", self.ecu.cycle_time),
            key=lambda item: item[1],
        )
        if self.end_time < longest[1]:
            raise ParameterError(
                f"end_time = {self.end_time:g} s is not allowed; the run must last at least "
                f"one time step, one output step and one ECU cycle ({longest[0]} = "
                f"{longest[1]:g} s)",
                "end_time",
                self.end_time,
            )
        _require_multiple("output_step", self.output_step, self.time_step)
        _require_multiple("ecu.cycle_time", self.ecu.cycle_time, self.time_step)

    def wheel_frictions(self) -> tuple:
        """The friction curve of each contact, in :data:`WHEEL_LABELS` order: with a
        ``tyre``, its longitudinal force at each wheel's own vertical load
        (:class:`~vdlab.abs_bench.tir_contact.TirFrictionCurve`); else ``friction``, or the
        side's own (``friction_left``, ``friction_right``) where one is set."""
        if self.tyre is not None:
            return tuple(TirFrictionCurve(self.tyre, w.vertical_load) for w in self.wheels)
        sides = {"left": self.friction_left, "right": self.friction_right}
        return tuple(sides[side] or self.friction for side in WHEEL_SIDES)

    @property
    def drum_inertia(self) -> float:
        """Moment of inertia of the drum set, ``equivalent_mass * drum_radius**2`` [kg m²]."""
        return self.equivalent_mass * self.drum_radius**2

    def replace(self, **changes) -> RigParameters:
        """A copy with fields replaced; nested names as ``pneumatics__control_pressure``,
        ``ecu__enabled``, per wheel ``wheel_2r__vertical_load`` or ``wheels__vertical_load``
        (all six)."""
        top, pneumatic, ecu, wheels = {}, {}, {}, list(self.wheels)
        for key, value in changes.items():
            head, _, tail = key.partition("__")
            if head == "pneumatics" and tail:
                pneumatic[tail] = value
            elif head == "ecu" and tail:
                ecu[tail] = value
            elif head == "wheels" and tail:
                wheels = [_replace_field(w, tail, value) for w in wheels]
            elif head.startswith("wheel_") and head[6:] in WHEEL_LABELS and tail:
                index = WHEEL_LABELS.index(head[6:])
                try:
                    wheels[index] = _replace_field(wheels[index], tail, value)
                except ParameterError as error:
                    raise ParameterError(f"wheel {head[6:]}: {error}", error.parameter) from None
            else:
                top[key] = value
        if pneumatic:
            top["pneumatics"] = _replace_field(self.pneumatics, None, pneumatic)
        if ecu:
            top["ecu"] = _replace_field(self.ecu, None, ecu)
        top["wheels"] = tuple(wheels)
        _check_names(type(self), top)
        return replace(self, **top)

    def with_changes(self, **changes) -> RigParameters:
        """Deprecated spelling of :meth:`replace` (kept for one release)."""
        import warnings

        warnings.warn(
            "RigParameters.with_changes is deprecated; use replace", DeprecationWarning,
            stacklevel=2,
        )  # fmt: skip
        return self.replace(**changes)


def _check_names(cls, values):
    known = {f.name for f in fields(cls)}
    for key in values:
        if key not in known:
            raise ParameterError(
                f"{key!r} is not a parameter of {cls.__name__}; known: {', '.join(sorted(known))}",
                key,
            )


def _replace_field(obj, name, value):
    changes = value if name is None else {name: value}
    _check_names(type(obj), changes)
    return replace(obj, **changes)


def _require_multiple(name, value, step):
    ratio = value / step
    if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
        raise ParameterError(
            f"{name} = {value:g} s is not allowed; it must be a whole multiple of "
            f"time_step = {step:g} s",
            name,
            value,
        )
