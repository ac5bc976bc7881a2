"""The brain's *contact* iteration (innate != 0: reflex and learning (8)-(14)) in compiled calls.

Early in a lifelong run contacts are frequent (a few percent of iterations), and the Python
`Brain.step` of a contact iteration costs some 30 quiet iterations. Here it runs in two numba
calls around one NumPy call, each piece the twin that the step-by-step path already calls and
tests (`compiled`, `compiled_quiet`, `compiled_learn`'s rules, `equations`' `_jit` forms):

1. `decide` (changes no state): the input check, column inputs, reasoning (1)-(7) into the
   quiet buffers, the contact sensor, the reflex (`innate`), which inputs teach (the current
   observation, or the previous one for a capture under capture_input "previous"), the learning
   columns (`Brain._learning_columns`) and the PI learning winners (8) with their near-tie rule;
2. the CI distances (11) by NumPy's `einsum` on the same rows as `repertoires.ci_learn`: the
   acceptance radii store them, and einsum's summation order is the CPU's (`equations`);
3. `apply`: the CI winners (11), then every change, in `Brain.step`'s order: activity (3), PI
   learning (9)-(10) in the contact neighbourhood (contact_width) with u_depression and the
   proximity ablations, CI (12), AR or RR (13) with RR's budget (rr_budget), the teacher and
   the actuator (14), the map step (9) at pi_map_rate, the kept observation, and the contact
   column's count of contacts (consolidation_contacts, D49: `ContactWiring.experience`, the
   one wiring array that changes; `decide` reads the experience m before this contact).

Whatever the kernels cannot decide exactly makes them return FALLBACK *before any state
changes*, and the Brain runs the NumPy step for that iteration: a non-finite input, a contact
flag missing, a near-tie of (8), a NaN of (11), a head-on repulsive contact of a robot with
more than 2 * PAIRWISE_BLOCK + 1 sensors (`innate.clearance_side`'s NumPy means, which
`clearance_side_jit` repeats in NumPy's summation order up to that size). Options:
`contact_supported` (every quiet option, and CONTACT_OPTIONS for the fields that act only on
contacts, including surprise_turn, u_depression, attract_pi_rate and consolidation_contacts);
teacher "bump", actuator_budget > 0 and ci_acceptance_distance "after" keep the NumPy step
(np.exp, np.sum: CPU-dependent rounding).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from colornav.brain import compiled
from colornav.brain import compiled_quiet as cq
from colornav.brain import equations as eq
from colornav.brain.params import BrainParams
from colornav.jit import jit, jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

JIT_DEPENDS = (
    "colornav.brain.equations",
    "colornav.brain.compiled",
    "colornav.brain.compiled_quiet",
)

OK, FALLBACK = 0, 1
"""Status of `decide` / `apply`: done, or nothing changed and the NumPy step must run."""
SINCE_MAX = np.iinfo(np.int64).max // 2
"""`network._SINCE_MAX`: the cap of the iterations since the last repulsive contact."""

CONTACT_OPTIONS: dict[str, tuple[Any, ...] | None] = {
    # a field acting only on contacts -> the values the kernels implement (None: every value)
    "ci_acceptance_distance": ("before",),
    "ci_empty": ("skip", "argmin"),
    "pi_learning": ("contact", "hue", "near"),
    "near_distance": None,
    "colour_learning": ("contact", "hue"),
    "hue_match_tol": None,
    "repel_credit": ("all_active", "contact", "learning", "near"),
    "attract_credit": ("all_active", "contact", "learning"),
    "teacher": ("onehot",),
    "bump_width": None,
    "attract_target": ("contact", "column"),
    "repel_target": ("reflex", "away_from_contact", "away_from_column"),
    "actuator_inputs": ("after_learning", "reasoning"),
    "reflex_turn": None,
    "reflex_hold": None,
    "contact_run_lessons": None,
    "actuator_budget": (0.0,),
    "surprise_turn": None,
    "u_depression": None,
    "attract_pi_rate": None,
    "contact_width": None,
    "rr_budget": None,
    "consolidation_contacts": None,
    "consolidation_scope": None,
}
CREDIT = {"all_active": 0, "contact": 1, "learning": 2, "near": 3}
PI_MODES = {"contact": 0, "hue": 1, "near": 2}
REPEL_TARGETS = {"reflex": 0, "away_from_contact": 1, "away_from_column": 2}
# hue_blind learns as "none": its hue is mapped before any kernel sees it (Brain.read_hue, D37)
ABLATIONS = {
    "none": 0,
    "proximity_flat": 1,
    "proximity_frozen": 2,
    "proximity_ar": 3,
    "colour": 4,
    "hue_blind": 0,
}

# Packed parameters (floats, switches) and the scalar outputs of `decide`.
(
    F_MAG,
    F_ETA,
    F_HUE_TOL,
    F_NEAR,
    F_SURPRISE,
    F_U_DEP,
    F_MAX_TURN,
    F_ATTRACT_PI,
    F_RR_BUDGET,
    F_CONSOLIDATION,
) = range(10)
(
    I_RUN_LESSONS,
    I_HOLD,
    I_COLOUR_HUE,
    I_PI_MODE,
    I_ATTRACT_CREDIT,
    I_REPEL_CREDIT,
    I_ATTRACT_COLUMN,
    I_REPEL_TARGET,
    I_AFTER,
    I_ABLATION,
    I_CI_ARGMIN,
    I_KEEP_PREV,
    I_MAP,
    I_CONSOLIDATE_MAP,
) = range(14)
O_SENSOR, O_COLUMN, O_MODE, O_N_COLOUR, O_N_NEAR, O_N_PI, O_SINCE, O_RUN = range(8)
O_TURN, O_LEARNED_TURN, O_REFLEX_DIR, O_ETA, O_ANGLE, O_EXPERIENCE = range(6)


def contact_supported(params: BrainParams) -> bool:
    """True when the quiet kernel takes `params` and every contact-only field has a value the
    contact kernels implement (a field that CONTACT_OPTIONS does not list: not supported)."""
    if not cq.quiet_supported(params):
        return False
    for name in cq.LEARNING_ONLY:
        if name not in CONTACT_OPTIONS:
            return False
        allowed = CONTACT_OPTIONS[name]
        if allowed is not None and getattr(params, name) not in allowed:
            return False
    return True


class ContactWiring(NamedTuple):
    """What a brain fixes at construction for its contact iterations."""

    sensor_column: IntArray  # (n,) column of each sensor
    sensor_angles: FloatArray  # (n,) direction of each sensor, degrees
    column_angles: FloatArray  # (q,) direction of each column's centre sensor
    window_centre: IntArray  # (q,) position of the centre sensor in each window
    cfpar: FloatArray  # packed floats (F_*)
    cipar: IntArray  # packed switches (I_*)
    h_contact: FloatArray  # (l, l) the contact lessons' neighbourhood (contact_width, D47)
    experience: IntArray  # (q,) contacts so far per column (D49): changed by `apply`, in place


class ContactBuffers(NamedTuple):
    """Scratch and outputs of one contact iteration (preallocated, reused)."""

    lx_d: FloatArray  # (q, m) the inputs learning uses
    lx_h: FloatArray  # (q, m)
    lsilent: BoolArray  # (q,)
    pi_win2: IntArray  # (q,) reasoning after learning (actuator_inputs "after_learning")
    ci_win2: IntArray  # (q,)
    out2: FloatArray  # (2q,)
    y2: FloatArray  # (r,)
    e_before: FloatArray  # (q, l) e before this iteration's eq. (3)
    u_before: FloatArray  # (q, l) u of the PI columns before learning (ablations)
    colour: IntArray  # (q,) colour-learning columns, ascending (first O_N_COLOUR)
    near: IntArray  # (q,) near columns (first O_N_NEAR)
    pi: IntArray  # (q,) PI-learning columns (first O_N_PI)
    pi_lwin: IntArray  # (q,) their learning winners (8)
    ci_lwin: IntArray  # (q,) the colour columns' CI winners (11)
    contact: IntArray  # (1,) the contact column
    mask: BoolArray  # (q,) scratch
    d2: FloatArray  # (l,) scratch of `compiled.learning_winner`
    memo: IntArray  # (l,)
    rate: FloatArray  # (q,) the map step's rates
    iout: IntArray  # (8,) O_SENSOR .. O_RUN
    fout: FloatArray  # (6,) O_TURN .. O_EXPERIENCE


def packed(params: BrainParams, max_turn: float) -> tuple[FloatArray, IntArray]:
    """(cfpar, cipar) of `ContactWiring` for a brain with these parameters."""
    p = params
    cfpar = np.array(
        [p.reflex_turn * max_turn, p.eta, p.hue_match_tol, p.near_distance, p.surprise_turn]
        + [p.u_depression, max_turn, p.attract_pi_rate, p.rr_budget]
        + [float(p.consolidation_contacts)],
        dtype=np.float64,
    )
    cipar = np.array(
        [
            p.contact_run_lessons,
            p.reflex_hold,
            int(p.colour_learning == "hue"),
            PI_MODES[p.pi_learning],
            CREDIT[p.attract_credit],
            CREDIT[p.repel_credit],
            int(p.attract_target == "column"),
            REPEL_TARGETS[p.repel_target],
            int(p.actuator_inputs == "after_learning"),
            ABLATIONS[p.ablation],
            int(p.ci_empty == "argmin"),
            int(p.capture_input == "previous"),
            int(p.pi_map_rate > 0.0),
            int(p.consolidation_contacts > 0 and p.consolidation_scope == "all"),
        ],
        dtype=np.int64,
    )
    return cfpar, cipar


def buffers(q: int, neurons: int, window: int, actuators: int) -> ContactBuffers:
    """Fresh `ContactBuffers` for a brain of these sizes."""
    i64 = np.int64
    return ContactBuffers(
        lx_d=np.empty((q, window)),
        lx_h=np.empty((q, window)),
        lsilent=np.empty(q, dtype=np.bool_),
        pi_win2=np.empty(q, dtype=i64),
        ci_win2=np.empty(q, dtype=i64),
        out2=np.empty(2 * q),
        y2=np.empty(actuators),
        e_before=np.empty((q, neurons)),
        u_before=np.empty((q, neurons)),
        colour=np.empty(q, dtype=i64),
        near=np.empty(q, dtype=i64),
        pi=np.empty(q, dtype=i64),
        pi_lwin=np.empty(q, dtype=i64),
        ci_lwin=np.empty(q, dtype=i64),
        contact=np.empty(1, dtype=i64),
        mask=np.empty(q, dtype=np.bool_),
        d2=np.empty(neurons),
        memo=np.empty(neurons, dtype=i64),
        rate=np.empty(q),
        iout=np.zeros(8, dtype=i64),
        fout=np.zeros(6),
    )


@jit_inline
def _outputs_after(st: cq.QuietState, fpar: FloatArray, ipar: IntArray, b: cq.QuietBuffers) -> bool:
    """`Brain._reason`'s AR and RR outputs into b.out (flat AR, rr_inhibits applied)."""
    if not cq.reason_into(st, fpar, ipar[cq.I_ACCEPT] != 0, b):
        return False
    if ipar[cq.I_AR_FLAT] != 0:
        cq._flat_ar_into(st, fpar, b)
    q = st.pi_w.shape[0]
    if ipar[cq.I_RR_INHIBITS] != 0:
        for c in range(q):
            if b.out[q + c] > 0.0:
                b.out[c] = 0.0  # D24
    return True


@jit_inline
def _compact(mask: BoolArray, out: IntArray) -> int:
    """The indices where mask is True, ascending, into out; their count (np.flatnonzero)."""
    n = 0
    for c in range(mask.size):
        if mask[c]:
            out[n] = c
            n += 1
    return n


@jit_inline
def _learning_columns(
    lhue: FloatArray,
    sensor: int,
    ccol: int,
    centres: IntArray,
    cw: ContactWiring,
    cb: ContactBuffers,
) -> tuple[int, int, int]:
    """`Brain._learning_columns` from cb.lx_d / cb.lsilent: (colour, near, PI) columns into
    cb.colour / cb.near / cb.pi, ascending as np.flatnonzero and np.union1d give them."""
    cf, ci = cw.cfpar, cw.cipar
    q = cb.lsilent.size
    touched = lhue[sensor]
    mask = cb.mask
    if ci[I_COLOUR_HUE] != 0 and touched >= 0.0:
        tol = cf[F_HUE_TOL]
        for c in range(q):
            h = lhue[centres[c]]
            mask[c] = h >= 0.0 and abs(h - touched) <= tol
        mask[ccol] = True
        for c in range(q):
            mask[c] = mask[c] and not cb.lsilent[c]
    else:
        for c in range(q):
            mask[c] = c == ccol and not cb.lsilent[c]
    n_colour = _compact(mask, cb.colour)
    pi_mode = ci[I_PI_MODE]
    n_near = 1
    cb.near[0] = ccol
    if pi_mode == 2 or ci[I_REPEL_CREDIT] == 3:
        for c in range(q):
            mask[c] = c == ccol
        for i in range(n_colour):
            c = cb.colour[i]
            if cb.lx_d[c, cw.window_centre[c]] <= cf[F_NEAR]:
                mask[c] = True
        n_near = _compact(mask, cb.near)
    if pi_mode == 1:
        for c in range(q):
            mask[c] = c == ccol
        for i in range(n_colour):
            mask[cb.colour[i]] = True
        n_pi = _compact(mask, cb.pi)
    elif pi_mode == 2:
        n_pi = n_near
        for i in range(n_near):
            cb.pi[i] = cb.near[i]
    else:
        n_pi = 1
        cb.pi[0] = ccol
    return n_colour, n_near, n_pi


PAIRWISE_BLOCK = 128
"""NumPy's PW_BLOCKSIZE: up to this many terms its float sum (`np.add.reduce`, hence `mean`)
adds 8 interleaved partial sums, then the rest in order; longer ones it splits in halves."""


@jit_inline
def _pairwise_mean(a: FloatArray, lo: int, hi: int) -> float:
    """`a[lo:hi].mean()` for 1 <= hi - lo <= PAIRWISE_BLOCK in NumPy's own order (numpy's
    loops_utils pairwise_sum: 8 accumulators, combined ((0+1)+(2+3))+((4+5)+(6+7)), then the
    tail), so the same bits (tests/brain/test_compiled_contact.py)."""
    n = hi - lo
    if n < 8:
        res = 0.0
        for i in range(lo, hi):
            res += a[i]
        return res / n
    r = np.empty(8)
    for j in range(8):
        r[j] = a[lo + j]
    i = 8
    while i < n - n % 8:
        for j in range(8):
            r[j] += a[lo + i + j]
        i += 8
    res = float(((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7])))
    while i < n:
        res += a[lo + i]
        i += 1
    return res / n


@jit_inline
def clearance_side_jit(distance: FloatArray) -> float:
    """`innate.clearance_side` compiled: +1 (left) if the left half of the sensors sees at
    least as much free space, else -1; 0.0 (undecided: the NumPy step decides) for halves
    longer than PAIRWISE_BLOCK, whose NumPy sums split recursively."""
    n = distance.size
    if n <= 1:
        return 1.0
    half = n // 2
    if half > PAIRWISE_BLOCK:
        return 0.0
    right = _pairwise_mean(distance, 0, half)
    left = _pairwise_mean(distance, (n + 1) // 2, n)
    return 1.0 if left >= right else -1.0


@jit_inline
def _reflex(
    innate: int,
    angle: float,
    distance: FloatArray,
    held: float,
    since: int,
    run: int,
    learned_turn: float,
    m: float,
    cf: FloatArray,
    ci: IntArray,
) -> tuple[int, float, float, int, int, float, bool]:
    """`Brain._contact`'s reflex: (status, turn, reflex direction, since, run length, the
    lesson's eta, whether the run is past its lessons); FALLBACK for a head-on repulsion
    `clearance_side_jit` cannot decide. `m`: the contact column's experience (D49)."""
    since = min(since + 1, SINCE_MAX)
    mag, eta = cf[F_MAG], cf[F_ETA]
    if innate > 0:
        return OK, min(max(angle, -mag), mag), held, since, run, eta, False
    run = run + 1 if since == 1 else 1
    past = 0 < ci[I_RUN_LESSONS] < run
    if not (held != 0.0 and since <= ci[I_HOLD]):  # innate.repulsion_direction
        if angle > 0.0:
            held = -1.0
        elif angle < 0.0:
            held = 1.0
        else:
            side = clearance_side_jit(distance)  # head-on: towards the clearer side
            if side == 0.0:
                return FALLBACK, 0.0, held, since, run, eta, past
            held = side
    consolidating = cf[F_CONSOLIDATION] > 0.0
    if cf[F_SURPRISE] > 0.0:  # the surprise gate
        away = learned_turn * held / cf[F_MAX_TURN]
        gate = min(max(1.0 - away / cf[F_SURPRISE], 0.0), 1.0)
        if consolidating:
            gate = eq.d49_consolidated_jit(1.0, gate, m)
        eta *= gate
    if past and consolidating:  # D49: a naive column learns every contact of a run
        eta *= eq.d49_consolidated_jit(1.0, 0.0, m)
        past = False
    return OK, held * mag, held, 0, run, eta, past


@jit_inline
def contact_groups(
    cwiring: tuple[Any, ...], cbuf: tuple[Any, ...]
) -> tuple[ContactWiring, ContactBuffers]:
    """The plain tuples a Python caller passes, as the NamedTuples the kernels read."""
    return ContactWiring(*cwiring), ContactBuffers(*cbuf)


@jit
def decide(
    obs: tuple[FloatArray, FloatArray, FloatArray],
    innate: int,
    learn: bool,
    scalars: tuple[float, int, int, int, float],
    quiet: tuple[tuple[Any, ...], tuple[Any, ...], tuple[Any, ...]],
    cwiring: tuple[Any, ...],
    cbuf: tuple[Any, ...],
) -> int:
    """Step 1 of a contact iteration (no state changes): reasoning into the quiet buffers, the
    reflex, the learning inputs, columns and PI winners into the contact buffers, the scalars
    into cb.iout / cb.fout. `scalars` = the brain's (reflex_dir, since, run, steps,
    learned_turn); `quiet` = `Brain.quiet_args(learn)`. OK, or FALLBACK."""
    distance, hue, contact = obs
    held, since, run, steps, learned_turn = scalars
    wr, st, b = cq.quiet_groups(quiet[0], quiet[1], quiet[2])
    cw, cb = contact_groups(cwiring, cbuf)
    fpar, ipar, cf, ci = wr.fpar, wr.ipar, cw.cfpar, cw.cipar
    if not compiled.all_finite(distance, hue, contact):
        return FALLBACK  # the reference step raises its error
    compiled._column_inputs(
        distance, hue, wr.windows, wr.centres, fpar[cq.F_NO_HUE], ipar[cq.I_SILENT],
        b.x_d, b.x_h, b.silent,
    )  # fmt: skip
    if not _outputs_after(st, fpar, ipar, b):  # (1)-(5)
        return FALLBACK
    res_turn = cq.actuator_turn(
        st.act_w, b.out, fpar[cq.F_SLOPE], wr.directions, fpar[cq.F_MAX_TURN], b.y
    )  # (6)-(7)
    # Brain._contact: the sensor (np.argmax: the first maximum), the reflex.
    sensor = 0
    for i in range(contact.size):
        if contact[i] > contact[sensor]:
            sensor = i
    if not contact[sensor] > 0.0:
        return FALLBACK  # the reference raises: innate set but no contact sensor
    ccol = cw.sensor_column[sensor]
    angle = cw.sensor_angles[sensor]
    m = 0.0
    if cf[F_CONSOLIDATION] > 0.0:  # D49: the contact column's experience, before this contact
        m = eq.d49_experience_jit(cw.experience[ccol], int(cf[F_CONSOLIDATION]))
    status, turn, held, since, run, eta, past = _reflex(
        innate, angle, distance, held, since, run, learned_turn, m, cf, ci
    )
    if status != OK:
        return status
    mode = 0
    lhue = hue
    if learn and innate > 0 and ipar[cq.I_KEEP_PREV] != 0 and steps > 0:
        mode = 2  # D22: learn from the last observation, the captured target still in it
        lhue = st.prev_hue
        compiled._column_inputs(
            st.prev_distance, st.prev_hue, wr.windows, wr.centres, fpar[cq.F_NO_HUE],
            ipar[cq.I_SILENT], cb.lx_d, cb.lx_h, cb.lsilent,
        )  # fmt: skip
    elif learn and not past and eta > 0.0:
        mode = 1
        cb.lx_d[:] = b.x_d
        cb.lx_h[:] = b.x_h
        cb.lsilent[:] = b.silent
    n_colour, n_near, n_pi = 0, 0, 0
    if mode != 0:
        n_colour, n_near, n_pi = _learning_columns(lhue, sensor, ccol, wr.centres, cw, cb)
        for i in range(n_pi):  # (8), decided before anything changes
            w = compiled.learning_winner(st.pi_w, cb.lx_d, cb.pi[i], cb.d2, cb.memo)
            if w < 0:
                return FALLBACK  # a near-tie: NumPy's einsum decides
            cb.pi_lwin[i] = w
    io, fo = cb.iout, cb.fout
    io[O_SENSOR], io[O_COLUMN], io[O_MODE] = sensor, ccol, mode
    io[O_N_COLOUR], io[O_N_NEAR], io[O_N_PI] = n_colour, n_near, n_pi
    io[O_SINCE], io[O_RUN] = since, run
    cb.contact[0] = ccol
    fo[O_TURN], fo[O_LEARNED_TURN], fo[O_REFLEX_DIR] = turn, res_turn, held
    fo[O_ETA], fo[O_ANGLE], fo[O_EXPERIENCE] = eta, angle, m
    return OK


@jit_inline
def _teach(
    innate: int,
    credited: IntArray,
    n: int,
    offset: int,
    outputs: FloatArray,
    st: cq.QuietState,
    directions: FloatArray,
    cw: ContactWiring,
    cb: ContactBuffers,
) -> None:
    """(14) for the credited columns (inputs credited[i] + offset, or every input when n < 0):
    `innate.teaching_targets`, the one-hot `actuator.teacher`, `actuator.actuator_learn`."""
    cf, ci = cw.cfpar, cw.cipar
    q = cw.column_angles.size
    mag, eta = cf[F_MAG], cb.fout[O_ETA]
    turn, angle = cb.fout[O_TURN], cb.fout[O_ANGLE]
    count = 2 * q if n < 0 else n
    for i in range(count):
        col = i if n < 0 else credited[i] + offset  # ascending: NumPy's writes, one each
        c = col % q
        a = cw.column_angles[c]
        if innate > 0:
            target = min(max(a, -mag), mag) if ci[I_ATTRACT_COLUMN] != 0 else turn
        else:
            kind = ci[I_REPEL_TARGET]
            fallback = np.sign(turn) * mag
            if kind == 0:
                target = turn
            elif kind == 1:
                target = -np.sign(angle) * mag if angle != 0.0 else fallback
            else:
                target = fallback if a == 0.0 else -np.sign(a) * mag
        best = 0  # the direction nearest the target, the first of equals (np.argmin)
        for j in range(directions.size):
            if abs(directions[j] - target) < abs(directions[best] - target):
                best = j
        x = outputs[col]
        for j in range(directions.size):
            y = 1.0 if j == best else 0.0
            st.act_w[j, col] = eq.eq14_actuator_step_jit(st.act_w[j, col], eta, y, x)


@jit
def apply(
    obs: tuple[FloatArray, FloatArray],
    innate: int,
    learn: bool,
    d: FloatArray,
    quiet: tuple[tuple[Any, ...], tuple[Any, ...], tuple[Any, ...]],
    cwiring: tuple[Any, ...],
    cbuf: tuple[Any, ...],
) -> int:
    """Step 3 of a contact iteration, after `decide` returned OK: `d` holds the CI distances
    (11) of the colour columns (row i: column cb.colour[i]); every change of `Brain.step`.
    FALLBACK (nothing changed) on a NaN of (11)."""
    distance, hue = obs
    wr, st, b = cq.quiet_groups(quiet[0], quiet[1], quiet[2])
    cw, cb = contact_groups(cwiring, cbuf)
    fpar, ipar, ci = wr.fpar, wr.ipar, cw.cipar
    io = cb.iout
    mode, n_colour, n_pi = io[O_MODE], io[O_N_COLOUR], io[O_N_PI]
    eta = cb.fout[O_ETA]
    ablation = ci[I_ABLATION]
    if mode != 0 and ablation != 4:
        for i in range(n_colour):  # (11), decided before anything changes
            cb.ci_lwin[i] = eq.eq11_ci_learning_winner_jit(
                d, i, st.ci_m, cb.colour[i], ci[I_CI_ARGMIN] != 0
            )
            if cb.ci_lwin[i] == -2:
                return FALLBACK
    q, n = st.pi_u.shape
    if mode != 0:
        cb.e_before[:] = st.pi_e
    eq.eq3_activity_update_jit(
        st.pi_e, b.pi_win, fpar[cq.F_GAIN], fpar[cq.F_LOSS], fpar[cq.F_E_MAX]
    )
    if mode != 0:
        _learn(innate, eta, d, ablation, wr, st, b, cw, cb)
    if learn and ipar[cq.I_MAP] != 0:
        for c in range(q):
            cb.rate[c] = wr.map_rate[c]
        for i in range(n_pi if mode != 0 else 0):
            cb.rate[cb.pi[i]] = 0.0  # these columns took their (9) step in PI learning
        compiled.map_update(st.pi_w, b.x_d, wr.h, cb.rate, b.pi_win)
    if ipar[cq.I_KEEP_PREV] != 0:
        cq.keep_previous(st, distance, hue)
    if learn and cw.cfpar[F_CONSOLIDATION] > 0.0:
        cw.experience[io[O_COLUMN]] += 1  # D49: one more contact of the contact column
    return OK


@jit_inline
def _learn(
    innate: int,
    eta: float,
    d: FloatArray,
    ablation: int,
    wr: cq.QuietWiring,
    st: cq.QuietState,
    b: cq.QuietBuffers,
    cw: ContactWiring,
    cb: ContactBuffers,
) -> None:
    """`Brain._learn` once the winners are decided: (9)-(10), u_depression, the proximity
    ablations, (12), (13), (14). PI learning runs at Brain._pi_eta's rate (D46); under D49
    attract_pi_rate, u_depression and the neighbourhood consolidated by the experience m
    (consolidation_scope "all")."""
    cf = cw.cfpar
    rate, u_dep = cf[F_ATTRACT_PI], cf[F_U_DEP]
    m = cb.fout[O_EXPERIENCE]
    consolidating = cw.cipar[I_CONSOLIDATE_MAP] != 0  # D49 on, scope "all"
    if consolidating:
        rate = eq.d49_consolidated_jit(1.0, rate, m)
        u_dep = eq.d49_consolidated_jit(0.0, u_dep, m)
    pi_eta = eta * rate if innate > 0 else eta
    _pi_step(pi_eta, ablation, u_dep, (wr.h, cw.h_contact), m, consolidating, st, cb)
    if ablation != 4:
        _ci_step(innate, eta, d, cw.cfpar[F_RR_BUDGET], st, cb)
    # (14): the innate repertoire imposes the actuator's activation
    ci = cw.cipar
    outputs = b.out
    if ci[I_AFTER] != 0:
        after = cq.QuietBuffers(
            cb.lx_d, cb.lx_h, cb.lsilent, cb.pi_win2, cb.ci_win2, cb.out2, cb.y2, b.thresh
        )
        _outputs_after(st, wr.fpar, wr.ipar, after)  # finite inputs and weights: no NaN
        outputs = cb.out2
    credit = ci[I_ATTRACT_CREDIT] if innate > 0 else ci[I_REPEL_CREDIT]
    offset = 0 if innate > 0 else st.pi_u.shape[0]
    if credit == 0:
        _teach(innate, cb.colour, -1, 0, outputs, st, wr.directions, cw, cb)
    elif credit == 1:
        _teach(innate, cb.contact, 1, offset, outputs, st, wr.directions, cw, cb)
    elif credit == 3:
        _teach(innate, cb.near, cb.iout[O_N_NEAR], offset, outputs, st, wr.directions, cw, cb)
    else:
        _teach(innate, cb.colour, cb.iout[O_N_COLOUR], offset, outputs, st, wr.directions, cw, cb)


@jit_inline
def _pi_step(
    eta: float,
    ablation: int,
    u_dep: float,
    hs: tuple[FloatArray, FloatArray],
    m: float,
    consolidating: bool,
    st: cq.QuietState,
    cb: ContactBuffers,
) -> None:
    """(9)-(10) in the PI columns (compiled_learn._pi_learn's loop), then u_depression and the
    proximity ablations as Brain._learn applies them (columns are independent rows). `hs` =
    (eq. 9's h, the contact lessons' h_c); the neighbourhood is h_c, or under D49 h + m (h_c - h)
    element by element, as NumPy forms the matrix."""
    h_paper, h = hs
    n = st.pi_u.shape[1]
    n_pi = cb.iout[O_N_PI]
    if ablation != 0:
        for i in range(n_pi):
            for j in range(n):
                cb.u_before[i, j] = st.pi_u[cb.pi[i], j]
    for i in range(n_pi):
        c, win = cb.pi[i], cb.pi_lwin[i]
        for j in range(n):
            hj = h[win, j]
            if consolidating:
                hj = eq.d49_consolidated_jit(h_paper[win, j], hj, m)
            g = eta * hj
            for k in range(st.pi_w.shape[2]):
                st.pi_w[c, j, k] = eq.eq9_prototype_step_jit(st.pi_w[c, j, k], cb.lx_d[c, k], g)
            st.pi_u[c, j] = eq.eq10_potential_step_jit(st.pi_u[c, j], g, cb.e_before[c, j])
            st.pi_e[c, j] = 1.0
        if u_dep > 0.0:  # heterosynaptic depression: eta * u_depression * far * u, left to right
            for j in range(n):
                hj = h[win, j]
                if consolidating:
                    hj = eq.d49_consolidated_jit(h_paper[win, j], hj, m)
                far = 1.0 - hj
                st.pi_u[c, j] -= eta * u_dep * far * st.pi_u[c, j]
        if ablation == 2:  # proximity_frozen: (10) off
            for j in range(n):
                st.pi_u[c, j] = cb.u_before[i, j]
        elif ablation == 1:  # proximity_flat: (10) without a gradient
            gain = st.pi_u[c, win] - cb.u_before[i, win]
            for j in range(n):
                st.pi_u[c, j] = cb.u_before[i, j] + gain


@jit_inline
def _ci_step(
    innate: int, eta: float, d: FloatArray, budget: float, st: cq.QuietState, cb: ContactBuffers
) -> None:
    """(12) with the radius before the update, and (13) to AR (attraction) or RR, then RR's
    budget (D48) in each column that learnt RR (columns are independent rows)."""
    assoc = st.ar_w if innate > 0 else st.rr_w
    for i in range(cb.iout[O_N_COLOUR]):
        c, bw = cb.colour[i], cb.ci_lwin[i]
        if bw < 0:
            continue
        for k in range(st.ci_w.shape[2]):
            st.ci_w[c, bw, k] = eq.eq12_ci_prototype_step_jit(st.ci_w[c, bw, k], cb.lx_h[c, k], eta)
        st.ci_m[c, bw] = d[i, bw]
        assoc[c, bw] = eq.eq13_association_step_jit(assoc[c, bw], eta)
        if innate < 0 and budget > 0.0:
            eq.eq13_rr_budget_row_jit(assoc, c, budget)
