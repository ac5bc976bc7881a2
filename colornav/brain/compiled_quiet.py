"""The brain's *quiet* iteration (no contact: innate == 0) in one compiled call.

A quiet iteration is most of a run (95-99 % of iterations): the input check, the column inputs,
the winners (2)/(4) with the AR/RR outputs (1), (5), D24's rr_inhibits, the actuator (6)-(7), the
activity update (3), the every-iteration map step (9) and the copy of the observation kept for
capture_input "previous". `Brain.step` does exactly this in NumPy; here it runs without Python in
between and writes into the brain's preallocated buffers (nothing is allocated per iteration).

Bit-identity with the NumPy reference: every piece is the twin already used (and tested) step by
step (`colornav.brain.compiled`: column inputs, winners with their near-tie rule, (3), (9)), or
follows the reference's own fixed order: (6)-(7) in `colornav.brain.actuator` sum in index order
and take libm's tanh, which is what `actuator_turn` does. On a near-tie of distances or a
non-finite input `quiet_step` returns NaN *before changing any state*, and the Brain runs the
NumPy step for that iteration.

Only options listed in QUIET_OPTIONS (with the values given there) may change a quiet
iteration; the Brain uses this kernel only when its parameters take those values
(`quiet_supported`), every other combination keeps the step-by-step code. LEARNING_ONLY lists
the fields that act only on contact iterations; tests/test_fastpath_quiet.py fails when a new
BrainParams field is in neither, so it has to be classified before the kernel can be trusted.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.brain import compiled
from colornav.brain.params import BrainParams
from colornav.jit import jit, jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

JIT_DEPENDS = ("colornav.brain.compiled",)

QUIET_OPTIONS: dict[str, tuple[Any, ...] | None] = {
    # field -> the values the kernel implements (None: every value; numbers and sizes)
    "columns": None,
    "neurons": None,
    "window": None,
    "e0": None,
    "e_max": None,
    "gain": None,
    "loss": None,
    "u0": None,
    "m0": None,
    "alpha": None,
    "phi_ar": None,
    "phi_rr": None,
    "ar_rr": ("independent", "rr_inhibits"),
    "eta": None,
    "assoc_init_max": None,
    "actuator_init_max": None,
    "tanh_slope": None,
    "actuators": None,
    "directions": None,
    "no_hue_value": None,
    "ci_fill": ("none",),  # "seen" fills windows in NumPy: step by step
    "ci_silent": tuple(compiled.SILENT_MODES),
    "ci_reasoning": ("argmin", "accepted"),
    "pi_map_rate": None,
    "capture_input": ("current", "previous"),
    "ablation": ("none", "proximity_flat", "proximity_frozen", "proximity_ar", "colour"),
    "preset": None,
}
LEARNING_ONLY = frozenset(
    {
        "ci_acceptance_distance",
        "ci_empty",
        "pi_learning",
        "near_distance",
        "colour_learning",
        "hue_match_tol",
        "repel_credit",
        "attract_credit",
        "teacher",
        "bump_width",
        "attract_target",
        "repel_target",
        "actuator_inputs",
        "reflex_turn",
        "reflex_hold",
        "contact_run_lessons",
        "actuator_budget",
        "surprise_turn",
        "u_depression",
    }
)
"""BrainParams fields that act only on contact iterations (innate != 0)."""

# Layout of the packed parameters (one array each keeps the call's argument count down).
F_NO_HUE, F_ALPHA, F_PHI_AR, F_PHI_RR, F_SLOPE, F_MAX_TURN, F_GAIN, F_LOSS, F_E_MAX = range(9)
I_SILENT, I_ACCEPT, I_RR_INHIBITS, I_MAP, I_KEEP_PREV, I_AR_FLAT = range(6)


def quiet_supported(params: BrainParams) -> bool:
    """True when every field that can change a quiet iteration takes a value the kernel has."""
    for name in type(params).model_fields:
        if name in LEARNING_ONLY:
            continue
        if name not in QUIET_OPTIONS:
            return False  # a field nobody classified: do not guess
        allowed = QUIET_OPTIONS[name]
        if allowed is not None and getattr(params, name) not in allowed:
            return False
    return True


def packed_params(params: BrainParams, max_turn: float, learn: bool) -> tuple[FloatArray, IntArray]:
    """(fpar, ipar) of `quiet_step` for a brain with these parameters."""
    p = params
    fpar = np.array(
        [p.no_hue_value, p.alpha, p.phi_ar, p.phi_rr, p.tanh_slope, max_turn, p.gain, p.loss]
        + [p.e_max],
        dtype=np.float64,
    )
    ipar = np.array(
        [
            compiled.SILENT_MODES[p.ci_silent],
            int(p.ci_reasoning == "accepted"),
            int(p.ar_rr == "rr_inhibits"),
            int(learn and p.pi_map_rate > 0.0),
            int(p.capture_input == "previous"),
            int(p.ablation == "proximity_ar"),
        ],
        dtype=np.int64,
    )
    return fpar, ipar


@jit_inline
def _winner(w: FloatArray, x: FloatArray, c: int, thresh: FloatArray, use_thresh: bool) -> int:
    """Eq. (2)/(4) winner of column c: the first argmin of the squared distances summed left to
    right (`network.squared_distances`' order, so the same bits), among the neurons below
    thresh[c] when use_thresh; -1 when none is, -2 on a NaN (NumPy's argmin would pick it)."""
    best = -1
    bv = np.inf
    for j in range(w.shape[1]):
        acc = 0.0
        for k in range(x.shape[1]):
            d = w[c, j, k] - x[c, k]
            acc += d * d
        if acc != acc:
            return -2
        if use_thresh and not acc < thresh[c, j]:
            continue  # not accepted: out of the competition, as np.where(.., inf) does
        if acc < bv:
            bv = acc
            best = j
    return best


@jit_inline
def associate_into(
    pi_w: FloatArray,
    x_d: FloatArray,
    pi_u: FloatArray,
    ci_w: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    accept: FloatArray,
    use_accept: bool,
    ar_w: FloatArray,
    rr_w: FloatArray,
    alpha: float,
    phi_ar: float,
    phi_rr: float,
    pi_win: IntArray,
    ci_win: IntArray,
    out: FloatArray,
    thresh: FloatArray,
) -> bool:
    """`Brain._reason`'s (1)-(5): winners into pi_win / ci_win (-1: silent), AR then RR outputs
    into out (2q,); False on a NaN distance. `thresh` (q, l) is scratch."""
    q = pi_w.shape[0]
    if use_accept:
        for c in range(q):
            for j in range(ci_w.shape[1]):
                thresh[c, j] = accept[c, j] * accept[c, j]
    for c in range(q):
        pw = _winner(pi_w, x_d, c, thresh, False)  # (2)
        cw = _winner(ci_w, x_h, c, thresh, use_accept)  # (4)
        if pw == -2 or cw == -2:
            return False
        if silent[c]:
            cw = -1
        pi_win[c] = pw
        ci_win[c] = cw
        u = pi_u[c, pw]  # (1)
        ca = ar_w[c, cw] if cw >= 0 else 0.0
        cr = rr_w[c, cw] if cw >= 0 else 0.0
        out[c] = min(max(alpha * ((u + ca) - phi_ar), 0.0), 1.0)  # (5)
        out[q + c] = min(max(alpha * ((u + cr) - phi_rr), 0.0), 1.0)  # (5)
    return True


@jit
def _associate(
    pi_w: FloatArray,
    x_d: FloatArray,
    pi_u: FloatArray,
    ci_w: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    accept: FloatArray,
    use_accept: bool,
    ar_w: FloatArray,
    rr_w: FloatArray,
    alpha: float,
    phi_ar: float,
    phi_rr: float,
    pi_win: IntArray,
    ci_win: IntArray,
    out: FloatArray,
) -> bool:
    thresh = np.empty((pi_w.shape[0], ci_w.shape[1]))
    return associate_into(
        pi_w,
        x_d,
        pi_u,
        ci_w,
        x_h,
        silent,
        accept,
        use_accept,
        ar_w,
        rr_w,
        alpha,
        phi_ar,
        phi_rr,
        pi_win,
        ci_win,
        out,
        thresh,
    )


def associate(
    pi_w: FloatArray,
    x_d: FloatArray,
    pi_u: FloatArray,
    ci_w: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    accept: FloatArray | None,
    ar_w: FloatArray,
    rr_w: FloatArray,
    alpha: float,
    phi_ar: float,
    phi_rr: float,
) -> tuple[IntArray, IntArray, FloatArray, FloatArray, FloatArray] | None:
    """Reasoning (1)-(5) as `Brain._reason` computes it, in fresh arrays: (pi_win, ci_win, ar,
    rr, ar then rr), or None on a NaN distance. `accept`: the CI acceptance radii when they gate
    the CI winner (ci_reasoning = "accepted"), else None."""
    q = pi_w.shape[0]
    pi_win, ci_win, out = np.empty(q, dtype=np.int64), np.empty(q, dtype=np.int64), np.empty(2 * q)
    ok = _associate(
        pi_w,
        x_d,
        pi_u,
        ci_w,
        x_h,
        silent,
        pi_u if accept is None else accept,
        accept is not None,
        ar_w,
        rr_w,
        alpha,
        phi_ar,
        phi_rr,
        pi_win,
        ci_win,
        out,
    )
    if not ok:
        return None
    return pi_win, ci_win, out[:q], out[q:], out


@jit_inline
def actuator_turn(
    act_w: FloatArray,
    inputs: FloatArray,
    slope: float,
    directions: FloatArray,
    max_turn: float,
    y: FloatArray,
) -> float:
    """Eq. (6) into y and the turn of eq. (7), in `actuator.actuator_activations` / `read_out`'s
    order: sums in index order, zero inputs skipped, libm's tanh."""
    r, n_in = act_w.shape
    for j in range(r):
        y[j] = 0.0
    for i in range(n_in):
        x = inputs[i]
        if x != 0.0:
            for j in range(r):
                y[j] += act_w[j, i] * x
    total = 0.0
    weighted = 0.0
    for j in range(r):
        v = math.tanh(slope * y[j])  # (6)
        y[j] = v
        total += v
        weighted += directions[j] * v
    if not total > 0.0:
        return 0.0
    turn = weighted / total  # (7)
    return min(max(turn, -max_turn), max_turn)


@jit_inline
def quiet_core(
    distance: FloatArray,
    hue: FloatArray,
    contact: FloatArray,
    windows: IntArray,
    centres: IntArray,
    pi_w: FloatArray,
    pi_u: FloatArray,
    pi_e: FloatArray,
    ci_w: FloatArray,
    ci_m: FloatArray,
    ar_w: FloatArray,
    rr_w: FloatArray,
    act_w: FloatArray,
    directions: FloatArray,
    h: FloatArray,
    map_rate: FloatArray,
    prev_distance: FloatArray,
    prev_hue: FloatArray,
    fpar: FloatArray,
    ipar: IntArray,
    x_d: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    pi_win: IntArray,
    ci_win: IntArray,
    out: FloatArray,
    y: FloatArray,
    thresh: FloatArray,
) -> float:
    """`Brain.step` for innate == 0; the turn, or NaN (nothing changed) to let NumPy decide."""
    if not compiled.all_finite(distance, hue, contact):
        return np.nan  # the reference step raises its error
    compiled._column_inputs(
        distance, hue, windows, centres, fpar[F_NO_HUE], ipar[I_SILENT], x_d, x_h, silent
    )
    ok = associate_into(
        pi_w,
        x_d,
        pi_u,
        ci_w,
        x_h,
        silent,
        ci_m,
        ipar[I_ACCEPT] != 0,
        ar_w,
        rr_w,
        fpar[F_ALPHA],
        fpar[F_PHI_AR],
        fpar[F_PHI_RR],
        pi_win,
        ci_win,
        out,
        thresh,
    )  # (1)-(5)
    if not ok:
        return np.nan  # a NaN distance: the reference reasoning decides this iteration
    q = pi_w.shape[0]
    if ipar[I_AR_FLAT] != 0:
        # ablation proximity_ar (D28): AR from the column's mean u, summed left to right as
        # Brain._flat_ar does
        n = pi_u.shape[1]
        for c in range(q):
            s = 0.0
            for j in range(n):
                s += pi_u[c, j]
            cw = ci_win[c]
            ca = ar_w[c, cw] if cw >= 0 else 0.0
            out[c] = min(max(fpar[F_ALPHA] * ((s / n + ca) - fpar[F_PHI_AR]), 0.0), 1.0)  # (5)
    if ipar[I_RR_INHIBITS] != 0:
        for c in range(q):
            if out[q + c] > 0.0:
                out[c] = 0.0  # D24: what repels does not also attract
    turn = actuator_turn(act_w, out, fpar[F_SLOPE], directions, fpar[F_MAX_TURN], y)  # (6)-(7)
    compiled.activity_update(pi_e, pi_win, fpar[F_GAIN], fpar[F_LOSS], fpar[F_E_MAX])  # (3)
    if ipar[I_MAP] != 0:
        compiled.map_update(pi_w, x_d, h, map_rate, pi_win)  # (9) at pi_map_rate
    if ipar[I_KEEP_PREV] != 0:
        for i in range(distance.size):
            prev_distance[i] = distance[i]
            prev_hue[i] = hue[i]
    return turn


@jit
def quiet_step(
    distance: FloatArray,
    hue: FloatArray,
    contact: FloatArray,
    windows: IntArray,
    centres: IntArray,
    pi_w: FloatArray,
    pi_u: FloatArray,
    pi_e: FloatArray,
    ci_w: FloatArray,
    ci_m: FloatArray,
    ar_w: FloatArray,
    rr_w: FloatArray,
    act_w: FloatArray,
    directions: FloatArray,
    h: FloatArray,
    map_rate: FloatArray,
    prev_distance: FloatArray,
    prev_hue: FloatArray,
    fpar: FloatArray,
    ipar: IntArray,
    x_d: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    pi_win: IntArray,
    ci_win: IntArray,
    out: FloatArray,
    y: FloatArray,
    thresh: FloatArray,
) -> float:
    """One quiet iteration (see `quiet_core`); the arguments after `contact` are
    `Brain.quiet_args(learn)`."""
    return quiet_core(
        distance,
        hue,
        contact,
        windows,
        centres,
        pi_w,
        pi_u,
        pi_e,
        ci_w,
        ci_m,
        ar_w,
        rr_w,
        act_w,
        directions,
        h,
        map_rate,
        prev_distance,
        prev_hue,
        fpar,
        ipar,
        x_d,
        x_h,
        silent,
        pi_win,
        ci_win,
        out,
        y,
        thresh,
    )
