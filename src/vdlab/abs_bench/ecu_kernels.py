"""The ABS electronic control unit: reference speed, pseudo-slip and threshold logic (numba).

Every ECU cycle (period T, 5 ms in the preset) the ECU reads the six wheel sensors —
peripheral speeds ``u_i = ω_i R_i`` — and the chamber pressures of its modulators, and:

1. **estimates the vehicle (drum) speed**, the *reference speed* ``v_ref``, from the wheels
   alone (the default; with ``reference = "fifth-wheel"`` it reads the drum speed itself,
   the perfect reference a student can compare with). A braked wheel is never faster than
   the drum, so the fastest wheel is a lower bound of the drum speed: while a wheel
   reaches it, ``v_ref`` follows the fastest wheel and the ECU measures the vehicle's
   deceleration from it (low-pass filtered). When every wheel falls below it (all in
   slip), ``v_ref`` is *extrapolated* with that deceleration, the slope adapted from the
   last stable phase as production ECUs do [6] [4]; when a wheel comes back, the slope is
   re-measured between the two points (the anchor where extrapolation began and the
   wheel that met it). A wheel that re-grips (its recovery ends, the Bosch cycle's
   phase 7) far below the reference proves the reference too high: it is brought down to
   that wheel and the slope re-measured. The slope is bounded by plausible decelerations:
   at least ``locked_reference_deceleration`` and at most both
   ``reference_deceleration_limit`` and a **pressure-dependent plausibility bound**,
   ``(1 + margin) Σ (T_i + I_i α_i) / (R_i M) + drag/M + a_min``: the deceleration the
   brakes (chamber pressures × the ECU's calibration of each brake) and the wheels'
   measured accelerations can produce. A wheel decelerating faster than that is slipping,
   not following the drum, and the reference does not follow it down;
2. computes each wheel's pseudo-slip ``λ_i = (v_ref - u_i) / max(v_ref, v_floor)`` and its
   peripheral acceleration ``a_i = (u_i - u_i,prev) / T``;
3. runs, per wheel, the threshold logic of the Bosch Automotive Handbook's high-μ cycle
   [6], with the thresholds made to hold from walking pace to 25 m/s and on every surface:

   - the deceleration threshold ``-a`` is ``deceleration_threshold`` or, when the rig
     decelerates harder, the estimated vehicle deceleration plus ``deceleration_margin``:
     a wheel that merely follows a hard-braked drum never crosses it, one past the
     friction peak does at once;
   - the slip thresholds λ1, λ2 add ``slip_speed_difference / v_ref``: at low speed a
     speed difference, not a ratio, tells a slipping wheel from the estimate's error;

   ======================  =============================================  ===========
   phase                   leaves when                                    valve
   ======================  =============================================  ===========
   ``BUILD`` (initial)     ``a < -a`` → ``HOLD_DECEL``, or ``RELEASE``     build
                           if the wheel diverges (below)
   ``HOLD_DECEL``          ``λ > λ1`` → ``RELEASE``;                       hold
                           ``a > -a`` → ``BUILD_PULSED``
   ``RELEASE``             ``a > -a`` and (``λ < λ1`` or ``a > +a``)       release
                           → ``HOLD_RECOVER``
   ``HOLD_RECOVER``        ``a > +A`` → ``BUILD_STRONG``; after ``+a`` was  hold
                           exceeded, ``a < +a`` → ``BUILD_PULSED`` (the
                           wheel re-grips); before, ``a < -a`` or
                           ``λ > λ1`` → ``RELEASE``, ``λ < λ1/2`` →
                           ``BUILD_PULSED``
   ``BUILD_STRONG``        ``a < +A`` → ``HOLD_RECOVER`` (``+a`` seen)      build
   ``BUILD_PULSED``        ``a < -a`` → ``RELEASE`` at once                 pulsed
   ======================  =============================================  ===========

   and in any phase but ``RELEASE``, ``λ > λ2`` → ``RELEASE`` (a safety net against
   lock). A wheel *diverges* when, crossing ``-a``, its deceleration grows by more than
   ``DIVERGING_JERK_FRACTION`` of what the brake's torque rise would give a wheel without
   grip (and at least by ``DIVERGING_JERK``): past the friction peak the tyre force no longer
   grows with the brake torque, the rise goes into the wheel's inertia, and a hold at the
   pressure the first build-up has reached (above the lock pressure, the chamber still
   filling) would let it lock — on a surface whose locked friction is far below its peak
   (the drum), a locked wheel turns again only after a deep vent. On the rising branch
   the tyre takes the torque rise and the wheel's deceleration grows slowly (the hold
   stands). "Pulsed" builds for ``n_on`` cycles and holds for ``n_off``, the handbook's
   re-application "in small steps". The extra exits of ``RELEASE`` and ``HOLD_RECOVER``
   (slip conditions) keep a wheel that locked during the pneumatic delay from being held
   locked (its acceleration is then zero, above ``-a``). While no wheel crosses ``-a`` or
   λ2, every wheel stays in ``BUILD``: the ECU does not intervene;
4. combines the two requests of each modulator (valve codes build 0 < hold 1 < release 2):
   select-low takes the larger code, select-high the smaller, individual keeps both;
5. below the cut-out reference speed, lets full pressure through (build) on every wheel.
"""

from numba import njit

from vdlab.abs_bench.layout import MODULATOR_WHEEL_INDICES, REFERENCE_FIFTH_WHEEL
from vdlab.abs_bench.packing import (
    ECU_ACCELERATION_THRESHOLD,
    ECU_BRAKE_DECELERATION_ROW,
    ECU_CODE_DELAY_CYCLES,
    ECU_CODE_ENABLED,
    ECU_CODE_PULSE_BUILD_CYCLES,
    ECU_CODE_PULSE_HOLD_CYCLES,
    ECU_CODE_REFERENCE,
    ECU_CODE_SELECT_MA,
    ECU_CUTOUT_SPEED,
    ECU_CYCLE_TIME,
    ECU_DECELERATION_MARGIN,
    ECU_DECELERATION_THRESHOLD,
    ECU_DEEP_SLIP_THRESHOLD,
    ECU_DRAG_DECELERATION,
    ECU_HOLD_SPEED,
    ECU_INERTIA_DECELERATION_ROW,
    ECU_MINIMUM_REFERENCE_DECELERATION,
    ECU_PLAUSIBILITY_MARGIN,
    ECU_PULSE_PRESSURE_STEP,
    ECU_REBUILD_FRACTION,
    ECU_REFERENCE_DECELERATION_LIMIT,
    ECU_SELECT_LOW_SLIP_LIMIT,
    ECU_SLIP_RATE_THRESHOLD,
    ECU_SLIP_SPEED_DIFFERENCE,
    ECU_SLIP_SPEED_FLOOR,
    ECU_SLIP_THRESHOLD,
    ECU_STRONG_ACCELERATION_THRESHOLD,
)
from vdlab.abs_bench.pneumatics import BUILD, HOLD, RELEASE

PHASE_BUILD = 0
PHASE_HOLD_DECEL = 1
PHASE_RELEASE = 2
PHASE_HOLD_RECOVER = 3
PHASE_BUILD_STRONG = 4
PHASE_BUILD_PULSED = 5

# per-wheel integer state: rows of ``wheel_codes``
STATE_PHASE_ROW = 0
STATE_SEEN_PLUS_ROW = 1  # +a exceeded since the release (0/1)
STATE_PULSE_COUNT_ROW = 2
STATE_REQUEST_ROW = 3  # the valve request after the modulator's selection
STATE_RECOVERING_ROW = 4  # 1 from an acceleration above +a until the wheel re-grips
STATE_BEYOND_LIMIT_ROW = 5  # 1 from a slip beyond the select-low limit until the wheel re-grips
N_STATE_CODE_ROWS = 6

# per-wheel float state: rows of ``wheel_values``
STATE_PREVIOUS_SPEED_ROW = 0
STATE_PSEUDO_SLIP_ROW = 1
STATE_ACCELERATION_ROW = 2
STATE_TRIP_PRESSURE_ROW = 3  # chamber pressure when the wheel last became unstable [Pa]
STATE_PULSE_TARGET_ROW = 4  # the pressure the current build pulse may reach [Pa]
STATE_PREVIOUS_PRESSURE_ROW = 5  # chamber pressure at the previous cycle [Pa]
STATE_PREDICTED_PRESSURE_ROW = 6  # the pressure when a command given now takes effect [Pa]
STATE_PREVIOUS_ACCELERATION_ROW = 7  # the wheel's peripheral acceleration a cycle ago [m/s²]
N_STATE_VALUE_ROWS = 8

# a wheel's request before its modulator combines the two of its pair, in the order of
# how much they reduce the pressure (select-low takes the larger, select-high the smaller)
REQUEST_BUILD = 0
REQUEST_PULSED = 1  # build in small steps (the modulator times the steps)
REQUEST_HOLD = 2
REQUEST_RELEASE = 3

# the reference-speed estimator's state: entries of ``reference``
REFERENCE_SPEED = 0
REFERENCE_SLOPE = 1  # the deceleration it extrapolates with [m/s²]
REFERENCE_ANCHOR_TIME = 2  # where the current extrapolation began [s]
REFERENCE_ANCHOR_SPEED = 3  # [m/s]
REFERENCE_EXTRAPOLATING = 4  # 1 while every wheel is below the extrapolation
REFERENCE_TIME = 5  # time of the last cycle [s]
N_REFERENCE = 6

REGRIP = 1
"""Event of :func:`wheel_logic`: the wheel's recovery ended, it grips again."""

DIVERGING_JERK_FRACTION = 0.25
"""The fraction of a gripless wheel's jerk — the chamber pressure's rise × brake gain × R / I
— above which a wheel's growing deceleration tells the ECU that the tyre no longer takes
the brake's torque rise (past the peak, observed 0.5-0.9 on the drum at 5000 N; before it,
below 0.1 on cobblestone, whose slip grows far before its peak at 0.4) [-]."""

DIVERGING_JERK = 200.0
"""The least jerk of a diverging wheel [m/s³], for a chamber pressure that has stopped
rising (a gripless wheel's jerk is then zero): 1 m/s² per 5 ms cycle, several times what a
wheel on the rising branch shows while the drums' deceleration settles (below 0.5 m/s² per
cycle on cobblestone), a fifth of a wheel just past the drum's peak at 6 bar (3.5)."""

SLOPE_FILTER_TIME = 0.02
"""Time constant of the low-pass filter on the followed wheel's deceleration [s]: a few
ECU cycles, enough to smooth the pulsed re-application, short against a stop."""


@njit(cache=True)
def plausible_deceleration(chamber_pressure, pushout, accelerations, ecu, ecu_wheels):
    """The pressure-dependent upper bound of the vehicle deceleration [m/s²].

    ``(1 + margin) Σ_i (c_b,i max(p_i - p0_i, 0) + c_I,i a_i) + drag/M + a_min``, with
    ``c_b = k_b / (R M)`` and ``c_I = I / (R² M)`` the ECU's calibration of each brake and
    wheel: the force a contact can pass is the brake's force plus what the wheel's own
    angular acceleration takes (``F R = T + I α``).
    """
    total = 0.0
    for i in range(chamber_pressure.size):
        pressure = max(chamber_pressure[i] - pushout[i], 0.0)
        total += ecu_wheels[ECU_BRAKE_DECELERATION_ROW, i] * pressure
        total += ecu_wheels[ECU_INERTIA_DECELERATION_ROW, i] * accelerations[i]
    return (
        (1.0 + ecu[ECU_PLAUSIBILITY_MARGIN]) * max(total, 0.0)
        + ecu[ECU_DRAG_DECELERATION]
        + ecu[ECU_MINIMUM_REFERENCE_DECELERATION]
    )


@njit(cache=True)
def deceleration_threshold(slope, v_ref, ecu):
    """The ``-a`` threshold in force, as a positive deceleration [m/s²]: the larger of
    ``deceleration_threshold`` and the estimated vehicle deceleration ``slope`` +
    ``deceleration_margin`` + ``slip_rate_threshold`` × ``v_ref``."""
    return max(
        ecu[ECU_DECELERATION_THRESHOLD],
        slope + ecu[ECU_DECELERATION_MARGIN] + ecu[ECU_SLIP_RATE_THRESHOLD] * v_ref,
    )


@njit(cache=True)
def _clamp(value, low, high):
    return min(max(value, low), high)


@njit(cache=True)
def update_reference(time, wheel_speeds, accelerations, phases, plausible, reference, ecu):
    """Advance the reference-speed estimate by one cycle from the wheel speeds.

    Updates ``reference`` (``REFERENCE_*`` entries) in place; see the module docstring.
    ``phases`` are the wheels' phases of the previous cycle: a wheel building pressure
    (``BUILD``, ``BUILD_PULSED``) and decelerating no faster than the last stable
    deceleration plus ``deceleration_margin`` (and than the plausible bound) follows the
    drum, and the reference follows it down, at most at that rate.
    """
    cycle = ecu[ECU_CYCLE_TIME]
    low = ecu[ECU_MINIMUM_REFERENCE_DECELERATION]
    high = max(min(ecu[ECU_REFERENCE_DECELERATION_LIMIT], plausible), low)
    memory = reference[REFERENCE_SLOPE]
    slope = _clamp(memory, low, high)
    # while the pressure builds (the first build-up and every quick re-application after a
    # re-grip) a following wheel decelerates faster than the drums by its growing slip,
    # v ds/dt: the same allowance as in -a
    initial_limit = high + ecu[ECU_SLIP_RATE_THRESHOLD] * reference[REFERENCE_SPEED]
    # ... and never faster than the -a threshold: a wheel decelerating harder is unstable
    # by the ECU's own rule (on low μ the brakes' plausible bound is far above the grip, and
    # a wheel running into lock within a cycle would drag the reference down with it)
    initial_limit = min(
        initial_limit, deceleration_threshold(max(memory, 0.0), reference[REFERENCE_SPEED], ecu)
    )
    u_max = 0.0
    stable = -1
    for i in range(wheel_speeds.size):
        u_max = max(u_max, wheel_speeds[i])
        steady = phases[i] == PHASE_BUILD or phases[i] == PHASE_BUILD_PULSED
        limit = initial_limit
        if steady and -accelerations[i] <= limit:
            if stable < 0 or wheel_speeds[i] > wheel_speeds[stable]:
                stable = i
    v_ref = reference[REFERENCE_SPEED]
    extrapolated = max(v_ref - slope * cycle, 0.0)
    supported = u_max >= extrapolated
    new = u_max
    if not supported and stable >= 0:
        # a wheel building pressure and decelerating plausibly follows the drum: so does
        # the reference, no faster than the follow limit
        limit = initial_limit
        new = max(wheel_speeds[stable], v_ref - limit * cycle, u_max)
        supported = True
    if supported:
        if reference[REFERENCE_EXTRAPOLATING] > 0.0:
            span = time - reference[REFERENCE_ANCHOR_TIME]
            if span > 2.0 * cycle:
                memory = _clamp((reference[REFERENCE_ANCHOR_SPEED] - new) / span, low, high)
            reference[REFERENCE_EXTRAPOLATING] = 0.0
        else:
            measured = _clamp((v_ref - new) / cycle, 0.0, high)
            memory += (measured - memory) * min(cycle / SLOPE_FILTER_TIME, 1.0)
        v_ref = new
        reference[REFERENCE_ANCHOR_TIME] = time
        reference[REFERENCE_ANCHOR_SPEED] = new
    else:
        v_ref = extrapolated
        reference[REFERENCE_EXTRAPOLATING] = 1.0
    reference[REFERENCE_SPEED] = v_ref
    reference[REFERENCE_SLOPE] = memory
    reference[REFERENCE_TIME] = time


@njit(cache=True)
def correct_reference(time, regrip_speed, reference, ecu, plausible):
    """A wheel re-gripped at ``regrip_speed`` [m/s]: if that is well below the reference
    (pseudo-slip above λ1 / 2), the reference was too high; it comes down half way to the
    wheel (a wheel that did not fully recover cannot drag it far) and the slope since the
    anchor is re-measured."""
    v_ref = reference[REFERENCE_SPEED]
    if regrip_speed >= v_ref * (1.0 - 0.5 * ecu[ECU_SLIP_THRESHOLD]):
        return
    low = ecu[ECU_MINIMUM_REFERENCE_DECELERATION]
    high = max(min(ecu[ECU_REFERENCE_DECELERATION_LIMIT], plausible), low)
    new = 0.5 * (v_ref + regrip_speed)
    span = time - reference[REFERENCE_ANCHOR_TIME]
    if span > 0.0:
        slope = (reference[REFERENCE_ANCHOR_SPEED] - new) / span
        reference[REFERENCE_SLOPE] = _clamp(slope, low, high)
    reference[REFERENCE_SPEED] = new
    reference[REFERENCE_ANCHOR_TIME] = time
    reference[REFERENCE_ANCHOR_SPEED] = new


@njit(cache=True)
def wheel_logic(
    phase, seen_plus, pulse_count, accel, slip, dec, acc, strong, lam1, lam2, diverging
):
    """One ECU decision for one wheel (the table of the module docstring).

    ``dec`` is the (negative) ``-a`` threshold, ``acc`` and ``strong`` ``+a`` and ``+A``
    [m/s²]; ``lam1``, ``lam2`` the slip thresholds in force [-]; ``diverging`` whether
    the wheel's deceleration grows as a wheel past its friction peak does (the module
    docstring): the first build-up then releases at ``-a`` instead of holding.
    Returns (phase, seen_plus, pulse_count, request, event); the request is one of the
    ``REQUEST_*`` codes (a pulsed build is timed per modulator, :func:`pulsed_valve`).
    """
    event = 0
    if phase != PHASE_RELEASE and slip > lam2:
        phase = PHASE_RELEASE
    elif phase == PHASE_BUILD:
        if accel < dec:
            phase = PHASE_RELEASE if diverging else PHASE_HOLD_DECEL
    elif phase == PHASE_HOLD_DECEL:
        if slip > lam1:
            phase = PHASE_RELEASE
        elif accel > dec:
            phase = PHASE_BUILD_PULSED
            pulse_count = 0
    elif phase == PHASE_RELEASE:
        if accel > dec and (slip < lam1 or accel > acc):
            phase = PHASE_HOLD_RECOVER
            seen_plus = 1 if accel > acc else 0
    elif phase == PHASE_HOLD_RECOVER:
        if accel > strong:
            phase = PHASE_BUILD_STRONG
        elif accel > acc:
            seen_plus = 1
        elif seen_plus == 1:
            phase = PHASE_BUILD_PULSED
            pulse_count = 0
            event = REGRIP
        elif accel < dec or slip > lam1:
            phase = PHASE_RELEASE
        elif slip < 0.5 * lam1:
            phase = PHASE_BUILD_PULSED
            pulse_count = 0
        elif accel <= 0.0:
            # the held pressure does not let the wheel recover (low μ, a flat falling
            # branch): reduce further, in pulses, as the handbook's low-μ cycle does
            phase = PHASE_RELEASE
    elif phase == PHASE_BUILD_STRONG:
        if accel < strong:
            phase = PHASE_HOLD_RECOVER
            seen_plus = 1
    elif phase == PHASE_BUILD_PULSED:
        if accel < dec:
            phase = PHASE_RELEASE
    if phase == PHASE_BUILD or phase == PHASE_BUILD_STRONG:
        request = REQUEST_BUILD
    elif phase == PHASE_RELEASE:
        request = REQUEST_RELEASE
    elif phase == PHASE_BUILD_PULSED:
        request = REQUEST_PULSED
    else:
        request = REQUEST_HOLD
    return phase, seen_plus, pulse_count, request, event


SELECT_LOW = 0  # the codes of layout.SELECT_CODES
SELECT_HIGH = 1
SELECT_INDIVIDUAL = 2


@njit(cache=True)
def _valve(request, i, chamber_pressure, wheel_codes, wheel_values, v_ref, ecu, ecu_codes):
    """The valve code (build, hold, release) of a channel whose request (``REQUEST_*``) is
    governed by wheel ``i``; a pulsed build is timed with that wheel's pulse count.

    Pulsed build: while the predicted chamber pressure is below ``rebuild_fraction`` of
    the pressure at which the wheel last became unstable, build at once; above it, build
    ``n_on`` cycles and hold ``n_off``, each step raising the pressure by at most
    ``pulse_pressure_step`` of that pressure (small steps whatever the supply pressure and
    the wheel's load); below ``hold_speed``, hold.
    """
    if request == REQUEST_BUILD:
        return BUILD
    if request == REQUEST_HOLD:
        return HOLD
    if request == REQUEST_RELEASE:
        return RELEASE
    trip = wheel_values[STATE_TRIP_PRESSURE_ROW, i]
    predicted = wheel_values[STATE_PREDICTED_PRESSURE_ROW, i]
    if predicted < ecu[ECU_REBUILD_FRACTION] * trip:
        return BUILD
    period = ecu_codes[ECU_CODE_PULSE_BUILD_CYCLES] + ecu_codes[ECU_CODE_PULSE_HOLD_CYCLES]
    count = wheel_codes[STATE_PULSE_COUNT_ROW, i]
    if count % period == 0:
        wheel_values[STATE_PULSE_TARGET_ROW, i] = (
            chamber_pressure[i] + ecu[ECU_PULSE_PRESSURE_STEP] * trip
        )
    valve = BUILD if count % period < ecu_codes[ECU_CODE_PULSE_BUILD_CYCLES] else HOLD
    wheel_codes[STATE_PULSE_COUNT_ROW, i] = count + 1
    if trip > 0.0 and predicted >= wheel_values[STATE_PULSE_TARGET_ROW, i]:
        valve = HOLD
    if v_ref < ecu[ECU_HOLD_SPEED]:
        # near standstill the slip mode is faster than any valve: a wheel locks within
        # milliseconds of its brake exceeding its grip; hold the pressure below the one
        # that last tripped the ECU instead of probing upwards
        valve = HOLD
    return valve


@njit(cache=True)
def _modified_select_low(a, b, requests, wheel_codes, wheel_values, limit):
    """The request of a select-low pair ``a``, ``b`` under modified select-low [40] [41].

    The pair's pressure follows the better-gripping wheel (the smaller request) while the
    other wheel's pseudo-slip stays below ``limit``: the wheel nearer to lock may run at a
    deeper slip than its own cycle allows, so that the pressure stays above its limit and
    the heavier or better-gripping wheel keeps its braking force. Once its slip passes the
    limit, that wheel governs (pure select-low: the larger request) until it grips again
    (its cycle returns to a build-up): it keeps turning, its slip bounded.
    """
    for i in (a, b):
        if wheel_values[STATE_PSEUDO_SLIP_ROW, i] > limit:
            wheel_codes[STATE_BEYOND_LIMIT_ROW, i] = 1
        elif requests[i] <= REQUEST_PULSED:
            wheel_codes[STATE_BEYOND_LIMIT_ROW, i] = 0
    low = max(requests[a], requests[b])
    if wheel_codes[STATE_BEYOND_LIMIT_ROW, a] == 1 or wheel_codes[STATE_BEYOND_LIMIT_ROW, b] == 1:
        return low
    # within the limit the unstable wheel's reduction becomes a hold: the pressure stays
    # where it was, above that wheel's limit
    return max(min(requests[a], requests[b]), min(low, REQUEST_HOLD))


@njit(cache=True)
def ecu_cycle(
    time,
    wheel_speeds,
    drum_speed,
    chamber_pressure,
    pushout,
    ecu,
    ecu_wheels,
    ecu_codes,
    reference,
    wheel_codes,
    wheel_values,
):
    """One ECU cycle at ``time`` [s]; updates the state arrays in place.

    Parameters
    ----------
    wheel_speeds : (6,) wheel peripheral speeds [m/s]
    drum_speed : the drum surface speed [m/s], read only with the fifth-wheel reference
    chamber_pressure, pushout : (6,) chamber pressures and push-out thresholds [Pa]
    ecu, ecu_wheels, ecu_codes : the packed ECU (:mod:`vdlab.abs_bench.packing`)
    reference : the estimator's state (``REFERENCE_*``)
    wheel_codes, wheel_values : per-wheel state (``STATE_*_ROW``); the valve request of
        each wheel's chamber after the modulator's selection is left in
        ``wheel_codes[STATE_REQUEST_ROW]``
    """
    n = wheel_speeds.size
    cycle = ecu[ECU_CYCLE_TIME]
    accelerations = wheel_values[STATE_ACCELERATION_ROW]
    for i in range(n):
        accelerations[i] = (wheel_speeds[i] - wheel_values[STATE_PREVIOUS_SPEED_ROW, i]) / cycle
        wheel_values[STATE_PREVIOUS_SPEED_ROW, i] = wheel_speeds[i]
    plausible = plausible_deceleration(chamber_pressure, pushout, accelerations, ecu, ecu_wheels)
    if ecu_codes[ECU_CODE_REFERENCE] == REFERENCE_FIFTH_WHEEL:
        previous = reference[REFERENCE_SPEED]
        measured = (previous - drum_speed) / cycle
        reference[REFERENCE_SLOPE] += (measured - reference[REFERENCE_SLOPE]) * min(
            cycle / SLOPE_FILTER_TIME, 1.0
        )
        reference[REFERENCE_SPEED] = drum_speed
        reference[REFERENCE_TIME] = time
    else:
        update_reference(
            time,
            wheel_speeds,
            accelerations,
            wheel_codes[STATE_PHASE_ROW],
            plausible,
            reference,
            ecu,
        )
        # a wheel that accelerated past +a and no longer does has re-gripped: it runs
        # near the drum speed, a support point for the reference
        for i in range(n):
            if accelerations[i] > ecu[ECU_ACCELERATION_THRESHOLD]:
                wheel_codes[STATE_RECOVERING_ROW, i] = 1
            elif wheel_codes[STATE_RECOVERING_ROW, i] == 1:
                wheel_codes[STATE_RECOVERING_ROW, i] = 0
                # below the hold speed a wheel spins up and locks again within a cycle or
                # two: the end of its re-acceleration says nothing about the drums
                if reference[REFERENCE_SPEED] > ecu[ECU_HOLD_SPEED]:
                    correct_reference(time, wheel_speeds[i], reference, ecu, plausible)
        # a wheel without brake torque whose acceleration has died out rolls freely: it
        # runs at the drum speed, as a fifth wheel would
        for i in range(n):
            free = chamber_pressure[i] <= pushout[i]
            settled = abs(accelerations[i]) < ecu[ECU_ACCELERATION_THRESHOLD]
            if free and settled and wheel_codes[STATE_RECOVERING_ROW, i] == 0:
                if wheel_speeds[i] < reference[REFERENCE_SPEED]:
                    reference[REFERENCE_SPEED] = wheel_speeds[i]
                    reference[REFERENCE_ANCHOR_TIME] = time
                    reference[REFERENCE_ANCHOR_SPEED] = wheel_speeds[i]
    v_ref = reference[REFERENCE_SPEED]
    den = max(v_ref, ecu[ECU_SLIP_SPEED_FLOOR])
    for i in range(n):
        wheel_values[STATE_PSEUDO_SLIP_ROW, i] = (v_ref - wheel_speeds[i]) / den
    requests = wheel_codes[STATE_REQUEST_ROW]
    # an extrapolated reference (every wheel below it, locked or slipping) does not prove
    # the drums slow: the ECU cuts out once a wheel confirms the low speed (an
    # extrapolation reaching zero is confirmed by any wheel)
    confirmed = reference[REFERENCE_EXTRAPOLATING] == 0.0
    if ecu_codes[ECU_CODE_ENABLED] == 0 or (v_ref < ecu[ECU_CUTOUT_SPEED] and confirmed):
        for i in range(n):
            wheel_codes[STATE_PHASE_ROW, i] = PHASE_BUILD
            requests[i] = BUILD
        return
    dec = -deceleration_threshold(max(reference[REFERENCE_SLOPE], 0.0), v_ref, ecu)
    slip_offset = ecu[ECU_SLIP_SPEED_DIFFERENCE] / den
    # the speed difference keeps the estimate's error from reading as slip at walking
    # pace, but never lifts a threshold past half way to lock: below about 1 m/s it would
    # otherwise exceed 1, and a stopped wheel would read as gripping
    lam1 = min(ecu[ECU_SLIP_THRESHOLD] + slip_offset, 0.5 * (1.0 + ecu[ECU_SLIP_THRESHOLD]))
    lam2 = min(
        ecu[ECU_DEEP_SLIP_THRESHOLD] + slip_offset, 0.5 * (1.0 + ecu[ECU_DEEP_SLIP_THRESHOLD])
    )
    select_limit = ecu[ECU_SELECT_LOW_SLIP_LIMIT]
    delay = ecu_codes[ECU_CODE_DELAY_CYCLES]
    for i in range(n):
        before = wheel_codes[STATE_PHASE_ROW, i]
        # the chamber pressure when a command given now reaches the valve: the commands
        # already on their way keep changing it at the last cycle's rate
        rise = max(chamber_pressure[i] - wheel_values[STATE_PREVIOUS_PRESSURE_ROW, i], 0.0)
        wheel_values[STATE_PREVIOUS_PRESSURE_ROW, i] = chamber_pressure[i]
        wheel_values[STATE_PREDICTED_PRESSURE_ROW, i] = chamber_pressure[i] + rise * delay
        jerk = wheel_values[STATE_PREVIOUS_ACCELERATION_ROW, i] - accelerations[i]
        wheel_values[STATE_PREVIOUS_ACCELERATION_ROW, i] = accelerations[i]
        free_jerk = (
            rise
            * ecu_wheels[ECU_BRAKE_DECELERATION_ROW, i]
            / ecu_wheels[ECU_INERTIA_DECELERATION_ROW, i]
        )
        diverging = jerk > max(DIVERGING_JERK_FRACTION * free_jerk, DIVERGING_JERK * cycle)
        phase, seen, count, request, event = wheel_logic(
            before,
            wheel_codes[STATE_SEEN_PLUS_ROW, i],
            wheel_codes[STATE_PULSE_COUNT_ROW, i],
            accelerations[i],
            wheel_values[STATE_PSEUDO_SLIP_ROW, i],
            dec,
            ecu[ECU_ACCELERATION_THRESHOLD],
            ecu[ECU_STRONG_ACCELERATION_THRESHOLD],
            lam1,
            lam2,
            diverging,
        )
        building = before == PHASE_BUILD or before == PHASE_BUILD_PULSED
        if building and (phase == PHASE_HOLD_DECEL or phase == PHASE_RELEASE):
            # the wheel became unstable at this pressure: the next re-application
            # returns quickly to a fraction of it before building in small steps
            wheel_values[STATE_TRIP_PRESSURE_ROW, i] = chamber_pressure[i]
        wheel_codes[STATE_PHASE_ROW, i] = phase
        wheel_codes[STATE_SEEN_PLUS_ROW, i] = seen
        wheel_codes[STATE_PULSE_COUNT_ROW, i] = count
        requests[i] = request
    for m in range(len(MODULATOR_WHEEL_INDICES)):
        a = MODULATOR_WHEEL_INDICES[m][0]
        b = MODULATOR_WHEEL_INDICES[m][1]
        select = ecu_codes[ECU_CODE_SELECT_MA + m]
        if select == SELECT_INDIVIDUAL:
            for i in (a, b):
                requests[i] = _valve(requests[i], i, chamber_pressure, wheel_codes, wheel_values,
                                     v_ref, ecu, ecu_codes)  # fmt: skip
            continue
        if select == SELECT_LOW:
            common = max(requests[a], requests[b])
            if select_limit > 0.0:
                # capped as lam1 and lam2 are: near the cut-out speed the speed difference
                # would lift the limit past 1, and a locked wheel would never govern
                limit = min(select_limit + slip_offset, 0.5 * (1.0 + select_limit))
                common = _modified_select_low(a, b, requests, wheel_codes, wheel_values,
                                              limit)  # fmt: skip
        else:
            common = min(requests[a], requests[b])
        # the wheel whose request the modulator follows times the pair's pulses (when both
        # build in steps: the one that became unstable at the lower pressure under
        # select-low, the higher under select-high); the other keeps in step with it
        governing = a if requests[a] == common else b
        if requests[a] == common and requests[b] == common:
            lower = (
                wheel_values[STATE_TRIP_PRESSURE_ROW, b] < wheel_values[STATE_TRIP_PRESSURE_ROW, a]
            )
            if lower == (select == SELECT_LOW):
                governing = b
        other = b if governing == a else a
        valve = _valve(common, governing, chamber_pressure, wheel_codes, wheel_values, v_ref, ecu,
                       ecu_codes)  # fmt: skip
        wheel_codes[STATE_PULSE_COUNT_ROW, other] = wheel_codes[STATE_PULSE_COUNT_ROW, governing]
        wheel_values[STATE_PULSE_TARGET_ROW, other] = wheel_values[
            STATE_PULSE_TARGET_ROW, governing
        ]
        requests[a] = valve
        requests[b] = valve
