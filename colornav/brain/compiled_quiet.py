"""The brain's *quiet* iteration (no contact: innate == 0) in one compiled call.

A quiet iteration is most of a run (95-99 % of iterations): the input check, the column inputs,
the winners (2)/(4) with the AR/RR outputs (1), (5), D24's rr_inhibits, the actuator (6)-(7), the
activity update (3), the every-iteration map step (9) and the copy of the observation kept for
capture_input "previous". `Brain.step` does exactly this in NumPy; here it runs without Python in
between and writes into the brain's preallocated buffers (nothing is allocated per iteration).

Bit-identity with the NumPy reference: every piece is the twin already used (and tested) step by
step (`colornav.brain.compiled`: column inputs, the map step (9); `colornav.brain.equations`: the
winners (2)/(4), whose distances are summed in the reference's own order so that no near-tie
rule is needed, (3), (5)), or follows the reference's own fixed order: (6)-(7) in
`colornav.brain.actuator` sum in index order and take libm's tanh, which is what `actuator_turn`
does. On a NaN distance or a non-finite input `quiet_step` returns NaN *before changing any
state*, and the Brain runs the NumPy step for that iteration (which decides it, or raises).

Only options listed in QUIET_OPTIONS (with the values given there) may change a quiet
iteration; the Brain uses this kernel only when its parameters take those values
(`quiet_supported`), every other combination keeps the step-by-step code. LEARNING_ONLY lists
the fields that act only on contact iterations; tests/brain/test_compiled_quiet.py fails when a new
BrainParams field is in neither, so it has to be classified before the kernel can be trusted.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from colornav.brain import compiled
from colornav.brain import compiled_kept as ck
from colornav.brain import equations as eq
from colornav.brain.compiled_kept import NOT_KEPT, Kept
from colornav.brain.params import BrainParams
from colornav.jit import jit, jit_inline

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

JIT_DEPENDS = (
    "colornav.brain.equations",
    "colornav.brain.compiled",
    "colornav.brain.compiled_kept",
)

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
    # hue_blind: the hue arrives mapped (Brain.read_hue); the kernel never sees the option
    "ablation": (
        "none",
        "proximity_flat",
        "proximity_frozen",
        "proximity_ar",
        "colour",
        "hue_blind",
    ),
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
        "attract_pi_rate",
        "contact_width",
        "rr_budget",
        "consolidation_contacts",
        "consolidation_scope",
    }
)
"""BrainParams fields that act only on contact iterations (innate != 0)."""

# Layout of the packed parameters (one array for the floats, one for the switches).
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
    """(fpar, ipar) of `QuietWiring` for a brain with these parameters."""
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


class QuietWiring(NamedTuple):
    """What a brain fixes at construction: its wiring and packed parameters."""

    windows: IntArray  # (q, m) sensor indices of each column's window
    centres: IntArray  # (q,) each column's centre sensor
    directions: FloatArray  # (r,) the actuator neurons' direction values, eq. (7)
    h: FloatArray  # (l, l) neighbourhood h(i, j) of eq. (9)
    map_rate: FloatArray  # (q,) rate of the every-iteration map step (9)
    fpar: FloatArray  # packed float parameters (F_*)
    ipar: IntArray  # packed switches (I_*)


class QuietState(NamedTuple):
    """The brain's learned state (arrays updated in place)."""

    pi_w: FloatArray  # (q, l, m) PI prototypes
    pi_u: FloatArray  # (q, l) PI potentials u
    pi_e: FloatArray  # (q, l) PI degrees of activity e
    ci_w: FloatArray  # (q, l, m) CI prototypes
    ci_m: FloatArray  # (q, l) CI acceptance radii
    ar_w: FloatArray  # (q, l) AR weights from the CI neurons
    rr_w: FloatArray  # (q, l) RR weights from the CI neurons
    act_w: FloatArray  # (r, 2q) actuator weights
    prev_distance: FloatArray  # (n,) the observation kept for capture_input "previous"
    prev_hue: FloatArray  # (n,)


class QuietBuffers(NamedTuple):
    """Preallocated outputs of one iteration (the Brain reads its last reasoning here)."""

    x_d: FloatArray  # (q, m) PI input of each column
    x_h: FloatArray  # (q, m) CI input
    silent: NDArray[np.bool_]  # (q,) columns without colour input
    pi_win: IntArray  # (q,) PI winners (2)
    ci_win: IntArray  # (q,) CI winners (4), -1: none
    out: FloatArray  # (2q,) AR then RR outputs (5)
    y: FloatArray  # (r,) actuator activations (6)
    thresh: FloatArray  # (q, l) scratch: squared CI acceptance radii


@jit_inline
def quiet_groups(
    wiring: tuple[Any, ...], state: tuple[Any, ...], buf: tuple[Any, ...]
) -> tuple[QuietWiring, QuietState, QuietBuffers]:
    """The three plain tuples a Python caller passes, as the NamedTuples the kernels read."""
    return QuietWiring(*wiring), QuietState(*state), QuietBuffers(*buf)


@jit_inline
def reason_into(st: QuietState, fpar: FloatArray, use_accept: bool, b: QuietBuffers) -> bool:
    """`Brain._reason`'s (1)-(5) from b.x_d, b.x_h, b.silent: winners into b.pi_win / b.ci_win
    (-1: silent or none accepted), AR then RR outputs into b.out; False on a NaN distance."""
    return reason_kept(st, fpar, use_accept, b, ck.kept_empty(0, 0, False), False)


@jit_inline
def reason_kept(
    st: QuietState, fpar: FloatArray, use_accept: bool, b: QuietBuffers, kept: Kept, pi_kept: bool
) -> bool:
    """`reason_into`, reusing the winners in `kept` (and keeping the new ones) when it is not
    empty: the CI winner of an input seen last time, and, when `pi_kept` (no PI weight moves
    between the calls), the PI winner of an all-1.0 window or of an input close enough to the
    one last searched (`compiled_kept.reach_sq`). The searches skipped would return exactly
    the kept winners (tests/brain/test_compiled_kept.py, tests/brain/test_compiled_quiet.py,
    tests/run/test_eval_spans.py)."""
    # The arrays once, outside the column loop: each field read of a NamedTuple of arrays
    # costs numba a reference count increment and decrement, every time it is read.
    pi_w, ci_w, ci_m, pi_u, ar_w, rr_w = st.pi_w, st.ci_w, st.ci_m, st.pi_u, st.ar_w, st.rr_w
    x_d, x_h, silent, thresh, out = b.x_d, b.x_h, b.silent, b.thresh, b.out
    far_win, pi_x, pi_win, pi_reach, ci_x, ci_win = kept
    q = pi_w.shape[0]
    keep = ci_win.shape[0] > 0
    pi_kept = pi_kept and keep
    alpha, phi_ar, phi_rr = fpar[F_ALPHA], fpar[F_PHI_AR], fpar[F_PHI_RR]
    for c in range(q):
        if not pi_kept:
            pw = eq.eq2_eq4_winner_jit(pi_w, x_d, c, thresh, False)  # (2)
        elif far_win[c] != NOT_KEPT and ck.all_far(x_d, c):
            pw = far_win[c]
        elif pi_win[c] >= 0 and ck.moved_sq(x_d, pi_x, c) < pi_reach[c]:
            pw = pi_win[c]
        else:
            pw, best, second = ck.pi_search(pi_w, x_d, c)  # (2), as eq2_eq4_winner_jit
            if pw >= 0:  # kept: this search's input, winner and how far the input may move
                pi_x[c, :] = x_d[c, :]
                pi_win[c] = pw
                pi_reach[c] = ck.reach_sq(best, second)
                if ck.all_far(x_d, c):
                    far_win[c] = pw
        # A silent column has no CI winner whatever its distances, NaN included (the reference's
        # eq4_ci_winners overwrites them with -1): its CI search is skipped, the same bits.
        cw = -1
        if not silent[c]:
            cw = NOT_KEPT
            if keep and ci_win[c] != NOT_KEPT and ck.same_input(x_h, ci_x, c):
                cw = ci_win[c]
            if cw == NOT_KEPT:
                if use_accept:  # the squared acceptance radii of this column's search
                    for j in range(ci_w.shape[1]):
                        thresh[c, j] = ci_m[c, j] * ci_m[c, j]
                cw = eq.eq2_eq4_winner_jit(ci_w, x_h, c, thresh, use_accept)  # (4)
                if keep and cw != -2:
                    ci_x[c, :] = x_h[c, :]
                    ci_win[c] = cw
        if pw == -2 or cw == -2:
            return False
        b.pi_win[c] = pw
        b.ci_win[c] = cw
        u = pi_u[c, pw]  # (1): the winner's output
        s_ar = eq.eq5_association_sum_jit(u, ar_w, c, cw)
        s_rr = eq.eq5_association_sum_jit(u, rr_w, c, cw)
        out[c] = eq.eq5_association_output_jit(s_ar, alpha, phi_ar)
        out[q + c] = eq.eq5_association_output_jit(s_rr, alpha, phi_rr)
    return True


@jit
def _associate(
    state: tuple[Any, ...], fpar: FloatArray, use_accept: bool, buf: tuple[Any, ...]
) -> bool:
    return reason_into(QuietState(*state), fpar, use_accept, QuietBuffers(*buf))


def associate(
    state: QuietState,
    x_d: FloatArray,
    x_h: FloatArray,
    silent: NDArray[np.bool_],
    fpar: FloatArray,
    use_accept: bool,
) -> tuple[IntArray, IntArray, FloatArray, FloatArray, FloatArray] | None:
    """Reasoning (1)-(5) as `Brain._reason` computes it, in fresh arrays: (pi_win, ci_win, ar,
    rr, ar then rr), or None on a NaN distance. `use_accept`: the CI acceptance radii gate the
    CI winner (ci_reasoning = "accepted")."""
    q, n = state.pi_u.shape
    buf = QuietBuffers(
        x_d,
        x_h,
        silent,
        np.empty(q, dtype=np.int64),
        np.empty(q, dtype=np.int64),
        np.empty(2 * q),
        np.empty(0),
        np.empty((q, n)),
    )
    if not _associate(tuple(state), fpar, use_accept, tuple(buf)):
        return None
    return buf.pi_win, buf.ci_win, buf.out[:q], buf.out[q:], buf.out


@jit_inline
def actuator_turn(
    act_w: FloatArray,
    inputs: FloatArray,
    slope: float,
    directions: FloatArray,
    max_turn: float,
    y: FloatArray,
) -> float:
    """Eq. (6) into y and the turn of eq. (7)."""
    eq.eq6_actuator_activations_jit(act_w, inputs, slope, y)
    return eq.eq7_read_out_jit(y, directions, max_turn)


@jit_inline
def _flat_ar_into(st: QuietState, fpar: FloatArray, b: QuietBuffers) -> None:
    """Ablation proximity_ar (D28): AR from each column's mean u (`Brain._flat_ar`), the mean
    summed left to right as Brain._flat_ar's cumsum does."""
    q, n = st.pi_u.shape
    for c in range(q):
        s = 0.0
        for j in range(n):
            s += st.pi_u[c, j]
        s_ar = eq.eq5_association_sum_jit(s / n, st.ar_w, c, b.ci_win[c])
        b.out[c] = eq.eq5_association_output_jit(s_ar, fpar[F_ALPHA], fpar[F_PHI_AR])


@jit_inline
def quiet_core(
    distance: FloatArray,
    hue: FloatArray,
    contact: FloatArray,
    wr: QuietWiring,
    st: QuietState,
    b: QuietBuffers,
    kept: Kept,
) -> float:
    """`Brain.step` for innate == 0; the turn, or NaN (nothing changed) to let NumPy decide.
    `kept`: winners kept by the iterations before (`reason_kept`; `kept_empty`: none)."""
    if not compiled.all_finite(distance, hue, contact):
        return np.nan  # the reference step raises its error
    fpar, ipar = wr.fpar, wr.ipar
    compiled._column_inputs(
        distance,
        hue,
        wr.windows,
        wr.centres,
        fpar[F_NO_HUE],
        ipar[I_SILENT],
        b.x_d,
        b.x_h,
        b.silent,
    )
    # (1)-(5); no PI weight moves between two quiet iterations without the map step (9)
    if not reason_kept(st, fpar, ipar[I_ACCEPT] != 0, b, kept, ipar[I_MAP] == 0):
        return np.nan  # a NaN distance: the reference reasoning decides this iteration
    q = st.pi_w.shape[0]
    if ipar[I_AR_FLAT] != 0:
        _flat_ar_into(st, fpar, b)
    if ipar[I_RR_INHIBITS] != 0:
        for c in range(q):
            if b.out[q + c] > 0.0:
                b.out[c] = 0.0  # D24: what repels does not also attract
    turn = actuator_turn(
        st.act_w, b.out, fpar[F_SLOPE], wr.directions, fpar[F_MAX_TURN], b.y
    )  # (6)-(7)
    eq.eq3_activity_update_jit(st.pi_e, b.pi_win, fpar[F_GAIN], fpar[F_LOSS], fpar[F_E_MAX])
    if ipar[I_MAP] != 0:
        compiled.map_update(st.pi_w, b.x_d, wr.h, wr.map_rate, b.pi_win)  # (9) at pi_map_rate
    if ipar[I_KEEP_PREV] != 0:
        keep_previous(st, distance, hue)
    return turn


@jit_inline
def keep_previous(st: Any, distance: FloatArray, hue: FloatArray) -> None:
    """The observation kept for the next contact's lesson (capture_input: previous)."""
    for i in range(distance.size):
        st.prev_distance[i] = distance[i]
        st.prev_hue[i] = hue[i]


@jit
def quiet_step(
    distance: FloatArray,
    hue: FloatArray,
    contact: FloatArray,
    wiring: tuple[Any, ...],
    state: tuple[Any, ...],
    buf: tuple[Any, ...],
) -> float:
    """One quiet iteration (see `quiet_core`); `wiring`, `state` and `buf` are
    `Brain.quiet_args(learn)`: `QuietWiring`, `QuietState` and `QuietBuffers` as plain tuples."""
    wr, st, b = quiet_groups(wiring, state, buf)
    return quiet_core(distance, hue, contact, wr, st, b, ck.kept_empty(0, 0, False))
