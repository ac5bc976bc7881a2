"""The Brain: one iteration of reasoning (1)-(7), activity (3) and contact learning (8)-(14).

Order of one `step` (docs/model.md, 'Order of an iteration'):
1. reasoning: PI winners (2) and outputs (1); CI winners and outputs (4); AR and RR (5);
   actuator activations (6) and the learned turn (7);
2. degree of activity (3) of every PI neuron, from this iteration's winners;
3. on a contact (innate != 0): the innate reflex replaces the learned turn (repulsion with
   hysteresis); with learn=True, learning in the order PI (8)-(10), CI (11)-(12), AR or RR
   (13), actuator (14);
4. with learn=True and pi_map_rate > 0: the PI map update (9) at a small rate in every column
   that did not run PI learning this iteration.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colornav.brain import actuator as act
from colornav.brain import compiled
from colornav.brain import compiled_contact as cc
from colornav.brain import compiled_learn as cl
from colornav.brain import compiled_quiet as cq
from colornav.brain import equations as eq
from colornav.brain import innate as reflex
from colornav.brain import repertoires as rep
from colornav.brain.params import BrainParams
from colornav.brain.state import config_hash, validate_state
from colornav.brain.wiring import (
    actuator_directions,
    column_centres,
    column_windows,
    neighbourhood,
    sensor_angles_deg,
    sensor_to_column,
)
from colornav.conventions import NO_HUE
from colornav.jit import resolve_kernel

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_SINCE_MAX = np.iinfo(np.int64).max // 2

BLIND_HUE = 0.5
"""The one hue a hue-blind brain (ablation hue_blind, docs/model.md D37) reads for every object
it sees: any value in [0, 1] would do, since all objects then share it."""


@dataclass(frozen=True)
class StepTrace:
    """What the last `step` computed (copies; safe to keep)."""

    pi_winner: IntArray  # (q,) PI winner of each column, eq. (2)
    ci_winner: IntArray  # (q,) CI winner, -1 where the column is silent, eq. (4)
    ar: FloatArray  # (q,) AR outputs, eq. (5)
    rr: FloatArray  # (q,) RR outputs, eq. (5)
    actuator: FloatArray  # (r,) first-layer actuator activations, eq. (6)
    learned_turn: float  # eq. (7), before the reflex
    turn: float  # the turn returned (the reflex's on contact iterations)
    reflex: bool  # True when the innate reflex replaced the learned turn
    contact_column: int  # column of the contact sensor, -1 without contact
    learning_columns: IntArray  # columns that ran colour learning (11)-(13) this step


@dataclass
class _Reasoning:
    pi_win: IntArray
    ci_win: IntArray
    ar: FloatArray
    rr: FloatArray
    y: FloatArray
    turn: float


@dataclass(frozen=True)
class _Observed:
    """One observation and the column inputs made from it."""

    distance: FloatArray
    hue: FloatArray
    contact: FloatArray
    x_d: FloatArray
    x_h: FloatArray
    silent: NDArray[np.bool_]


@dataclass(frozen=True)
class _Touch:
    """The contact being learned from: its sensor, column and angle, the innate behaviour
    (+1 attraction, -1 repulsion), the reflex turn, the lesson's learning rate (eta, or less
    under surprise_turn) and PI learning's (8)-(10) rate (eta, or eta * attract_pi_rate for an
    attractive contact, D46), and the contact column's experience m (D49; 0 when off)."""

    sensor: int
    column: int
    angle: float
    behaviour: int
    turn: float
    eta: float
    pi_eta: float
    experience: float


class _Buffered:
    """The type of `_IN_BUFFERS`: one instance, kept by copy, deepcopy and pickle (a copied
    brain copies its buffers too)."""

    def __copy__(self) -> _Buffered:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> _Buffered:
        return self

    def __reduce__(self) -> str:
        return "_IN_BUFFERS"


_IN_BUFFERS = _Buffered()
"""`Brain._last` when the last step ran in the quiet kernel: its reasoning is in `_qbuf`."""


def _fill_unseen(x_h: FloatArray, hue_w: FloatArray) -> FloatArray:
    """CI input with each unseen sensor replaced by the mean hue its window does see (ci_fill)."""
    seen = hue_w >= 0.0
    n = seen.sum(axis=1)
    mean = np.where(seen, hue_w, 0.0).sum(axis=1) / np.maximum(n, 1)
    return np.where(seen | (n[:, None] == 0), x_h, mean[:, None])


class Brain:
    """The paper's modular network for `n_sensors` sensor positions spread over `fov` degrees."""

    def __init__(
        self,
        params: BrainParams,
        n_sensors: int,
        max_turn: float,
        rng: np.random.Generator,
        fov: float = 180.0,
    ) -> None:
        if not isinstance(n_sensors, int | np.integer) or n_sensors < 1:
            raise ValueError(f"brain: n_sensors must be a positive integer, got {n_sensors!r}")
        if not np.isfinite(max_turn) or max_turn <= 0:
            raise ValueError(f"brain: max_turn must be a positive number, got {max_turn!r}")
        if not np.isfinite(fov) or not 0 < fov <= 360:
            raise ValueError(f"brain: fov must be in (0, 360] degrees, got {fov!r}")
        self.params = params
        self.n_sensors = int(n_sensors)
        self.max_turn = float(max_turn)
        self.fov = float(fov)
        p = params
        q, n_neur, m, r = p.columns, p.neurons, p.window, p.actuators
        self._windows: IntArray = column_windows(self.n_sensors, q, m)
        self._centres = column_centres(self.n_sensors, q)
        self._sensor_column = sensor_to_column(self.n_sensors, q)
        # position of each column's centre sensor inside its window (ends shift inwards, D1)
        self._window_centre = np.argmax(self._windows == self._centres[:, None], axis=1)
        self._sensor_angles = sensor_angles_deg(self.n_sensors, self.fov)
        self.column_angles: FloatArray = self._sensor_angles[self._centres]
        self.directions: FloatArray = actuator_directions(r, self.max_turn, p.directions)
        self._h = neighbourhood(n_neur)
        self._hc = neighbourhood(n_neur, p.contact_width)  # contact lessons' h (D47)
        self._mag = p.reflex_turn * self.max_turn
        self._acceptance_in_reasoning = p.ci_reasoning == "accepted"
        self._rr_inhibits = p.ar_rr == "rr_inhibits"
        self._ar_flat = p.ablation == "proximity_ar"
        # hue_blind: the hue is mapped once (`read_hue`) before any kernel sees it, in
        # `_as_observation` and, for quiet spans that sense inside one compiled call, in the
        # world's hue table (colornav.run.fastloop); the kernels themselves are unchanged.
        self._hue_blind = p.ablation == "hue_blind"
        self._map_rate = np.full(q, p.pi_map_rate * p.eta)
        # Compiled twins of the hot steps (colornav/brain/compiled.py), same results as NumPy.
        self._compiled = resolve_kernel(None) == "numba"
        self._silent_mode = compiled.SILENT_MODES[p.ci_silent]
        # A non-contact iteration in one compiled call when every option that acts on it has a
        # value the kernel implements (compiled_quiet.QUIET_OPTIONS); the rest step in NumPy.
        self._quiet = self._compiled and cq.quiet_supported(p)
        self._qpar = {lrn: cq.packed_params(p, self.max_turn, lrn) for lrn in (False, True)}
        self._qwiring = {
            lrn: tuple(
                cq.QuietWiring(
                    self._windows, self._centres, self.directions, self._h, self._map_rate, *par
                )
            )
            for lrn, par in self._qpar.items()
        }
        self._qbuf = cq.QuietBuffers(
            x_d=np.empty((q, m)),
            x_h=np.empty((q, m)),
            silent=np.empty(q, dtype=np.bool_),
            pi_win=np.empty(q, dtype=np.int64),
            ci_win=np.empty(q, dtype=np.int64),
            out=np.empty(2 * q),
            y=np.empty(r),
            thresh=np.empty((q, n_neur)),
        )
        self._qbuf_args = tuple(self._qbuf)  # what quiet_step takes (see quiet_args)
        # A contact iteration in two compiled calls (compiled_contact) when the options allow.
        self._contact_fast = self._quiet and cc.contact_supported(p)
        # Contacts so far of each column while learning (D49): the one array of the contact
        # wiring that changes (in place, at contacts only; load_state_dict writes into it).
        self._experience: IntArray = np.zeros(q, dtype=np.int64)
        self._consolidate_map = p.consolidation_contacts > 0 and p.consolidation_scope == "all"
        self._cwiring = tuple(
            cc.ContactWiring(
                self._sensor_column,
                self._sensor_angles,
                self.column_angles,
                self._window_centre.astype(np.int64),
                *cc.packed(p, self.max_turn),
                self._hc,
                self._experience,
            )
        )
        self._cbuf = cc.buffers(q, n_neur, m, r)
        self._cbuf_args = tuple(self._cbuf)
        self._no_rows = np.empty((0, n_neur))  # (11)'s distances when no column learns colour

        # Learned state. PI and CI prototypes start anywhere in the input range [0, 1].
        self._pi_w: FloatArray = rng.uniform(0.0, 1.0, (q, n_neur, m))
        self._pi_u: FloatArray = np.full((q, n_neur), p.u0)
        self._pi_e: FloatArray = np.full((q, n_neur), p.e0)
        self._ci_w: FloatArray = rng.uniform(0.0, 1.0, (q, n_neur, m))
        self._ci_m: FloatArray = np.full((q, n_neur), p.m0)
        self._ar_w: FloatArray = rng.uniform(0.0, p.assoc_init_max, (q, n_neur))
        self._rr_w: FloatArray = rng.uniform(0.0, p.assoc_init_max, (q, n_neur))
        self._act_w: FloatArray = rng.uniform(0.0, p.actuator_init_max, (r, 2 * q))
        self._reflex_dir = 0.0
        self._since = _SINCE_MAX
        self._run = 0  # length of the current run of repulsive contacts (contact_run_lessons)
        self._steps = 0
        # capture_input = "previous": the last observation (nothing seen before the first step).
        self._keep_prev = p.capture_input == "previous"
        self._prev_distance = np.ones(self.n_sensors)
        self._prev_hue = np.full(self.n_sensors, NO_HUE)

        self._last: _Reasoning | _Buffered | None = None
        self._last_turn = 0.0
        self._learned_turn = 0.0  # eq. (7)'s turn of the last iteration (surprise_turn)
        self._last_reflex = False
        self._last_contact_col = -1
        self._last_learning_cols = np.zeros(0, dtype=np.int64)

    # ------------------------------------------------------------------ reasoning
    def _inputs(
        self, distance: FloatArray, hue: FloatArray
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        if self._compiled:
            return compiled.column_inputs(
                distance,
                hue,
                self._windows,
                self._centres,
                self.params.no_hue_value,
                self._silent_mode,
            )
        seen = hue >= 0.0  # NO_HUE (and any negative value) means nothing in range
        x_d = distance[self._windows]
        x_h = np.where(seen, hue, self.params.no_hue_value)[self._windows]
        mode = self.params.ci_silent
        if mode == "never":
            silent = np.zeros(self.params.columns, dtype=np.bool_)
        elif mode == "window_empty":
            silent = np.logical_not(seen[self._windows].any(axis=1))
        else:
            silent = np.logical_not(seen[self._centres])
        return x_d, x_h, silent

    def _reason(self, x_d: FloatArray, x_h: FloatArray, silent: NDArray[np.bool_]) -> _Reasoning:
        p = self.params
        if self._compiled:
            fast = cq.associate(
                self._quiet_state(),
                x_d,
                x_h,
                silent,
                self._qpar[False][0],
                self._acceptance_in_reasoning,
            )  # (1)-(5), the same bits as below; None on a NaN distance: then NumPy decides
            if fast is not None:
                pi_win, ci_win, ar, rr, ar_rr = fast
                if self._ar_flat:
                    ar[:] = self._flat_ar(ci_win)  # a view of ar_rr (D28)
                if self._rr_inhibits:
                    ar[rr > 0.0] = 0.0  # a view of ar_rr: the actuator sees it too (D24)
                y = np.empty(p.actuators)
                turn = cq.actuator_turn(
                    self._act_w, ar_rr, p.tanh_slope, self.directions, self.max_turn, y
                )  # (6)-(7), in actuator.actuator_activations / read_out's order
                return _Reasoning(pi_win, ci_win, ar, rr, y, turn)
        pi_win = eq.eq2_pi_winners(self._pi_w, x_d)  # (2)
        pi_out = self._pi_u[np.arange(p.columns), pi_win]  # (1): the winner's u, the rest 0
        accept = self._ci_m if self._acceptance_in_reasoning else None  # accepted only (D7)
        ci_win = eq.eq4_ci_winners(self._ci_w, x_h, silent, accept)  # (4)
        ar = eq.eq5_association_output(
            eq.eq5_association_sums(pi_out, self._ar_w, ci_win), p.alpha, p.phi_ar
        )  # (5)
        if self._ar_flat:
            ar = self._flat_ar(ci_win)
        rr = eq.eq5_association_output(
            eq.eq5_association_sums(pi_out, self._rr_w, ci_win), p.alpha, p.phi_rr
        )  # (5)
        if self._rr_inhibits:
            ar = np.where(rr > 0.0, 0.0, ar)  # D24: what repels does not also attract
        y = eq.eq6_actuator_activations(
            self._act_w, np.concatenate((ar, rr)), p.tanh_slope, np.empty(p.actuators)
        )  # (6)
        turn = eq.eq7_read_out(y, self.directions, self.max_turn)  # (7)
        return _Reasoning(pi_win, ci_win, ar, rr, y, turn)

    def _flat_ar(self, ci_win: IntArray) -> FloatArray:
        """Eq. (5) for AR with each column's mean u in place of its PI winner's (ablation
        proximity_ar, D28): attraction keeps its level but carries no distance."""
        p = self.params
        # The mean summed left to right (cumsum), an order the compiled step repeats.
        u_flat = np.cumsum(self._pi_u, axis=1)[:, -1] / self._pi_u.shape[1]
        s = eq.eq5_association_sums(u_flat, self._ar_w, ci_win)
        return eq.eq5_association_output(s, p.alpha, p.phi_ar)

    # ------------------------------------------------------------------ step
    def step(
        self,
        distance: FloatArray,
        hue: FloatArray,
        contact: FloatArray,
        innate: int,
        learn: bool = True,
    ) -> float:
        """One iteration; returns the turn in degrees (+ = left). See the module docstring."""
        distance, hue, contact = self._as_observation(distance, hue, contact)
        if self._quiet and innate == 0:
            turn = cq.quiet_step(distance, hue, contact, *self.quiet_args(learn))
            if turn == turn:
                self.quiet_done(1, turn)
                return turn
            # NaN: a near-tie or a non-finite input; the step below decides (or raises)
        elif self._contact_fast and (innate == 1 or innate == -1):
            fast = self._contact_step(distance, hue, contact, int(innate), bool(learn))
            if fast is not None:
                return fast
            # None: something the kernels do not decide exactly; the step below does
        self._check_finite(distance, hue, contact, innate)
        p = self.params
        x_d, x_h, silent = self._inputs(distance, hue)
        if p.ci_fill == "seen":
            x_h = _fill_unseen(x_h, hue[self._windows])
        res = self._reason(x_d, x_h, silent)
        learning_now = learn and innate != 0
        e_before = self._pi_e.copy() if learning_now else self._pi_e
        update = eq.eq3_activity_update_jit if self._compiled else eq.eq3_activity_update
        update(self._pi_e, res.pi_win, p.gain, p.loss, p.e_max)  # (3)
        self._since = min(self._since + 1, _SINCE_MAX)

        turn = res.turn
        contact_col = -1
        learning_cols = np.zeros(0, dtype=np.int64)
        pi_cols = learning_cols
        if innate != 0:
            obs = _Observed(distance, hue, contact, x_d, x_h, silent)
            turn, contact_col, learning_cols, pi_cols = self._contact(
                obs, innate, learn, e_before, res
            )
        if learn and p.pi_map_rate > 0.0:
            self._map_step(x_d, res.pi_win, pi_cols)

        if self._keep_prev:
            self._prev_distance = distance.copy()
            self._prev_hue = hue.copy()
        self._steps += 1
        self._last = res
        self._last_turn = turn
        self._learned_turn = res.turn
        self._last_reflex = innate != 0
        self._last_contact_col = contact_col
        self._last_learning_cols = learning_cols
        return turn

    def _contact_step(
        self, distance: FloatArray, hue: FloatArray, contact: FloatArray, innate: int, learn: bool
    ) -> float | None:
        """`step` for a contact iteration in the compiled kernels (`compiled_contact`): the
        turn, or None (nothing changed) when the NumPy step must run it."""
        quiet = self.quiet_args(learn)
        scalars = (self._reflex_dir, self._since, self._run, self._steps, self._learned_turn)
        obs = (distance, hue, contact)
        if cc.decide(obs, innate, learn, scalars, quiet, self._cwiring, self._cbuf_args) != cc.OK:
            return None
        cb = self._cbuf
        io, fo = cb.iout, cb.fout
        mode, n_colour = int(io[cc.O_MODE]), int(io[cc.O_N_COLOUR])
        d = self._no_rows
        if mode and n_colour and self.params.ablation != "colour":
            cols = cb.colour[:n_colour]  # (11): NumPy's distances, as compiled_learn.ci_learn
            d = np.sqrt(eq.squared_distances_einsum(self._ci_w[cols], cb.lx_h[cols]))
        if cc.apply((distance, hue), innate, learn, d, quiet, self._cwiring, self._cbuf_args):
            return None
        self._since = int(io[cc.O_SINCE])
        self._run = int(io[cc.O_RUN])
        self._reflex_dir = float(fo[cc.O_REFLEX_DIR])
        self._steps += 1
        self._last = _IN_BUFFERS
        turn = float(fo[cc.O_TURN])
        self._last_turn = turn
        self._learned_turn = float(fo[cc.O_LEARNED_TURN])
        self._last_reflex = True
        self._last_contact_col = int(io[cc.O_COLUMN])
        if mode:
            self._last_learning_cols = cb.colour[:n_colour].copy()
        else:
            self._last_learning_cols = np.zeros(0, dtype=np.int64)
        return turn

    def _as_observation(
        self, distance: FloatArray, hue: FloatArray, contact: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The three sensor arrays as float64, or ValueError when a shape is wrong."""
        n = self.n_sensors
        distance = np.asarray(distance, dtype=np.float64)
        hue = np.asarray(hue, dtype=np.float64)
        contact = np.asarray(contact, dtype=np.float64)
        if distance.shape != (n,) or hue.shape != (n,) or contact.shape != (n,):
            raise ValueError(
                f"brain.step: distance, hue and contact must have shape ({n},), got "
                f"{distance.shape}, {hue.shape}, {contact.shape}"
            )
        return distance, self.read_hue(hue), contact

    @property
    def hue_blind(self) -> bool:
        """True under the hue_blind ablation (D37): `read_hue` maps every seen hue to one."""
        return self._hue_blind

    def read_hue(self, hue: FloatArray) -> FloatArray:
        """Hues as this brain reads them: unchanged, or (hue_blind) BLIND_HUE for every seen
        object, NO_HUE and NaN kept. Applied to a sweep or to a world's hue table alike
        (`colornav.run.fastloop` maps the table its spans sense with): indexing commutes
        with it, so both give the same bits."""
        if not self._hue_blind:
            return hue
        return np.where(hue >= 0.0, BLIND_HUE, hue)

    def _check_finite(
        self, distance: FloatArray, hue: FloatArray, contact: FloatArray, innate: int
    ) -> None:
        if self._compiled:
            finite = compiled.all_finite(distance, hue, contact)
        else:
            finite = bool(
                np.isfinite(distance).all()
                and np.isfinite(hue).all()
                and np.isfinite(contact).all()
            )
        if not finite:
            # One NaN reaching eq. (9) or (12) would silently poison every weight it touches.
            raise ValueError("brain.step: distance, hue and contact must be finite (got NaN/inf)")
        if innate not in (-1, 0, 1):
            raise ValueError(f"brain.step: innate must be -1, 0 or +1, got {innate!r}")

    def _contact(
        self, obs: _Observed, innate: int, learn: bool, e_before: FloatArray, res: _Reasoning
    ) -> tuple[float, int, IntArray, IntArray]:
        """A contact iteration's reflex and learning: (turn, contact column, colour columns,
        PI columns)."""
        p = self.params
        sensor = int(np.argmax(obs.contact))
        if not obs.contact[sensor] > 0.0:
            raise ValueError(f"brain.step: innate = {innate} but no contact sensor is set")
        contact_col = int(self._sensor_column[sensor])
        angle = float(self._sensor_angles[sensor])
        past_lessons = False
        eta = p.eta
        consolidating = p.consolidation_contacts > 0
        m = 0.0
        if consolidating:  # D49: the contact column's experience, before this contact
            m = eq.d49_experience(int(self._experience[contact_col]), p.consolidation_contacts)
        if innate > 0:
            turn = reflex.attraction_turn(angle, self._mag)
        else:
            # contacts in this run of consecutive repulsive contacts, this one included
            self._run = self._run + 1 if self._since == 1 else 1
            past_lessons = 0 < p.contact_run_lessons < self._run
            self._reflex_dir = reflex.repulsion_direction(
                angle, obs.distance, self._reflex_dir, self._since, p.reflex_hold
            )
            self._since = 0
            turn = self._reflex_dir * self._mag
            if p.surprise_turn > 0.0:
                # Surprise gate: a contact the learned turn was already avoiding teaches little.
                away = self._learned_turn * self._reflex_dir / self.max_turn
                gate = min(max(1.0 - away / p.surprise_turn, 0.0), 1.0)
                if consolidating:
                    gate = eq.d49_consolidated(1.0, gate, m)
                eta *= gate
            if past_lessons and consolidating:
                # D49: a naive column learns every contact of a run, an experienced one the first
                eta *= eq.d49_consolidated(1.0, 0.0, m)
                past_lessons = False
        touch = _Touch(
            sensor, contact_col, angle, innate, turn, eta, self._pi_eta(innate, eta, m), m
        )
        none = np.zeros(0, dtype=np.int64)
        if learn and innate > 0 and self._keep_prev and self._steps > 0:
            # The world removed the captured target before this observation: learn from the
            # last one, in which the touched target was still seen (D22).
            l_d, l_h, l_s = self._inputs(self._prev_distance, self._prev_hue)
            if p.ci_fill == "seen":
                l_h = _fill_unseen(l_h, self._prev_hue[self._windows])
            cols = self._learn(l_d, l_h, l_s, self._prev_hue, e_before, touch, res)
        elif learn and not past_lessons and eta > 0.0:  # D30: a run teaches its first lessons
            cols = self._learn(obs.x_d, obs.x_h, obs.silent, obs.hue, e_before, touch, res)
        else:
            cols = none, none
        if learn and consolidating:
            self._experience[contact_col] += 1
        return turn, contact_col, cols[0], cols[1]

    def _pi_eta(self, behaviour: int, eta: float, m: float) -> float:
        """PI learning's (8)-(10) rate for a lesson of rate `eta` (D46): eta, or for an
        attractive contact eta_PI = eta * attract_pi_rate, so that captures teach CI, AR and
        the actuator (11)-(14) at eta but move the PI map (9) and u (10), which RR reads too,
        at the reduced rate (the same product `compiled_contact._learn` forms); under D49 the
        rate consolidated by the contact column's experience m."""
        rate = self.params.attract_pi_rate
        if self._consolidate_map:
            rate = eq.d49_consolidated(1.0, rate, m)
        return eta * rate if behaviour > 0 else eta

    def _map_step(self, x_d: FloatArray, pi_win: IntArray, pi_cols: IntArray) -> None:
        """(9) at a small rate: the map orders itself by distance. Columns that ran PI learning
        this iteration (`pi_cols`) already took their (9) step."""
        rate = self._map_rate
        if pi_cols.size:
            rate = rate.copy()
            rate[pi_cols] = 0.0
        if self._compiled:
            compiled.map_update(self._pi_w, x_d, self._h, rate, pi_win)
        else:
            rep.pi_map_update(self._pi_w, x_d, pi_win, rate, self._h)

    # ------------------------------------------------------------------ learning (III-D)
    def _learning_columns(
        self,
        x_d: FloatArray,
        silent: NDArray[np.bool_],
        hue: FloatArray,
        sensor: int,
        contact_cols: IntArray,
    ) -> tuple[IntArray, IntArray, IntArray]:
        """(colour, near, PI) columns that learn from a contact at `sensor` (column
        contact_cols[0]), by colour_learning, pi_learning and repel_credit."""
        p = self.params
        contact_col = int(contact_cols[0])
        # Colour-learning columns: the contact column, plus (colour_learning = "hue") every
        # column whose centre sensor sees the touched hue. A silent column has no colour input.
        touched = float(hue[sensor])
        if p.colour_learning == "hue" and touched >= 0.0:
            centre_hue = hue[self._centres]
            match = (centre_hue >= 0.0) & (np.abs(centre_hue - touched) <= p.hue_match_tol)
            match[contact_col] = True
            colour_cols = np.flatnonzero(match & ~silent)
        else:
            colour_cols = contact_cols[~silent[contact_cols]]
        near_cols = contact_cols
        if p.pi_learning == "near" or p.repel_credit == "near":
            # Columns that see the touched object close (frontal columns in a corner): the
            # contact column is seldom one of them, yet they must learn to fire before contact.
            close = x_d[colour_cols, self._window_centre[colour_cols]] <= p.near_distance
            near_cols = np.union1d(colour_cols[close], contact_cols).astype(np.int64)
        if p.pi_learning == "hue":
            pi_cols = np.union1d(colour_cols, contact_cols).astype(np.int64)
        elif p.pi_learning == "near":
            pi_cols = near_cols
        else:
            pi_cols = contact_cols
        return colour_cols, near_cols, pi_cols

    def _learn(
        self,
        x_d: FloatArray,
        x_h: FloatArray,
        silent: NDArray[np.bool_],
        hue: FloatArray,
        e_before: FloatArray,
        touch: _Touch,
        reasoning: _Reasoning,
    ) -> tuple[IntArray, IntArray]:
        """Contact learning PI, CI, AR or RR, actuator; returns (colour columns, PI columns)."""
        sensor, contact_col, contact_angle = touch.sensor, touch.column, touch.angle
        behaviour, reflex_turn = touch.behaviour, touch.turn
        p = self.params
        q = p.columns
        contact_cols = np.array([contact_col], dtype=np.int64)
        colour_cols, near_cols, pi_cols = self._learning_columns(
            x_d, silent, hue, sensor, contact_cols
        )

        u_before = self._pi_u[pi_cols].copy() if p.ablation != "none" else None
        hc, kappa = self._hc, p.u_depression
        if self._consolidate_map:  # D49: the map's options as consolidated by experience
            hc = eq.d49_consolidated(self._h, self._hc, touch.experience)
            kappa = eq.d49_consolidated(0.0, kappa, touch.experience)
        pi_win = (cl.pi_learn if self._compiled else rep.pi_learn)(
            self._pi_w, self._pi_u, self._pi_e, e_before, x_d, pi_cols, touch.pi_eta, hc
        )  # (8)-(10), at eta_PI (D46), with the contact lessons' neighbourhood (D47)
        if kappa > 0.0:
            # Heterosynaptic depression: u falls for neurons far from the winner in the map.
            far = 1.0 - hc[pi_win]
            self._pi_u[pi_cols] -= touch.pi_eta * kappa * far * self._pi_u[pi_cols]
        if u_before is not None and p.ablation == "proximity_frozen":
            self._pi_u[pi_cols] = u_before  # ablation: (10) off
        elif u_before is not None and p.ablation == "proximity_flat":
            rows = np.arange(pi_cols.size)
            gain = self._pi_u[pi_cols, pi_win] - u_before[rows, pi_win]
            self._pi_u[pi_cols] = u_before + gain[:, None]  # ablation: (10) without a gradient
        if p.ablation != "colour":  # the colour ablation skips (11)-(13) altogether
            ci_win = (cl.ci_learn if self._compiled else rep.ci_learn)(
                self._ci_w,
                self._ci_m,
                x_h,
                colour_cols,
                touch.eta,
                p.ci_acceptance_distance,
                p.ci_empty,
            )  # (11)-(12)
            assoc = self._ar_w if behaviour > 0 else self._rr_w
            assoc_learn = cl.association_learn if self._compiled else rep.association_learn
            assoc_learn(assoc, colour_cols, ci_win, touch.eta)  # (13)
            if behaviour < 0 and p.rr_budget > 0.0:
                # D48: a column's RR weights share one budget, so RR cannot saturate at 1.
                scale = eq.eq13_rr_budget_row_jit if self._compiled else eq.eq13_rr_budget_row
                for c in colour_cols[ci_win >= 0]:
                    scale(self._rr_w, int(c), p.rr_budget)

        # (14): the innate repertoire imposes the activation y_j of the actuator neurons.
        if p.actuator_inputs == "after_learning":
            res = self._reason(x_d, x_h, silent)
        else:
            res = reasoning
        outputs = np.concatenate((res.ar, res.rr))
        offset = 0 if behaviour > 0 else q
        credit = p.attract_credit if behaviour > 0 else p.repel_credit
        if credit == "all_active":
            inputs = np.arange(2 * q, dtype=np.int64)
            cols = inputs % q
        else:
            cols = {"contact": contact_cols, "near": near_cols}.get(credit, colour_cols)
            inputs = cols + offset
        targets = reflex.teaching_targets(
            behaviour,
            self.column_angles[cols],
            contact_angle,
            reflex_turn,
            self._mag,
            p.attract_target,
            p.repel_target,
        )
        y = act.teacher(self.directions, targets, p.teacher, p.bump_width)
        act_learn = cl.actuator_learn if self._compiled else act.actuator_learn
        act_learn(self._act_w, inputs, outputs[inputs], y, touch.eta)  # (14)
        if p.actuator_budget > 0.0:
            # D29: many columns taught the same direction otherwise saturate eq. (6) on both
            # sides at once, and eq. (7) averages the saturated extremes to no turn at all.
            act.scale_to_budget(self._act_w, q, p.actuator_budget)
        return colour_cols, pi_cols

    # ------------------------------------------------------------------ compiled quiet steps
    @property
    def quiet_kernel(self) -> bool:
        """True when non-contact steps run in one compiled call (`compiled_quiet.quiet_step`)."""
        return self._quiet

    def _quiet_state(self) -> cq.QuietState:
        """The current state arrays (built per call: checkpoints and capture_input replace them)."""
        return cq.QuietState(*self._quiet_state_args())

    def _quiet_state_args(self) -> tuple[FloatArray, ...]:
        # `QuietState`'s fields as a plain tuple, built directly: quiet_args runs every step.
        return (
            self._pi_w,
            self._pi_u,
            self._pi_e,
            self._ci_w,
            self._ci_m,
            self._ar_w,
            self._rr_w,
            self._act_w,
            self._prev_distance,
            self._prev_hue,
        )

    def quiet_args(self, learn: bool) -> tuple[tuple[Any, ...], tuple[Any, ...], tuple[Any, ...]]:
        """The arguments of `compiled_quiet.quiet_step` after (distance, hue, contact):
        `QuietWiring` (the packed parameters for `learn`), `QuietState` and `QuietBuffers`, each
        as a plain tuple (see `colornav.brain.compiled_quiet`)."""
        return self._qwiring[bool(learn)], self._quiet_state_args(), self._qbuf_args

    def quiet_done(self, count: int, turn: float) -> None:
        """Book `count` quiet iterations run by the compiled kernel, the last returning `turn`
        (its reasoning is in the buffers); the counters `step` keeps in Python."""
        self._since = min(self._since + count, _SINCE_MAX)
        self._steps += count
        self._last = _IN_BUFFERS
        self._last_turn = turn
        self._learned_turn = turn
        self._last_reflex = False
        self._last_contact_col = -1
        self._last_learning_cols = np.zeros(0, dtype=np.int64)

    @property
    def contact_kernel(self) -> bool:
        """True when contact iterations run in the compiled kernels (`compiled_contact`)."""
        return self._contact_fast

    def contact_args(self) -> tuple[tuple[float, int, int, int, float], tuple[Any, ...], Any]:
        """What a compiled span needs for contact iterations (`colornav.run.fastloop`): the
        scalars `compiled_contact.decide` takes (reflex direction, since, run, steps, learned
        turn), `ContactWiring` and `ContactBuffers` as plain tuples, and (11)'s empty rows."""
        scalars = (self._reflex_dir, self._since, self._run, self._steps, self._learned_turn)
        return scalars, (self._cwiring, self._cbuf_args), self._no_rows

    def span_done(self, count: int, scalars: tuple[float, int, int, float, float, int]) -> None:
        """Book `count` iterations a compiled span ran, quiet and contact ones (neither
        learning colour through NumPy: no learning columns kept); `scalars` = (reflex
        direction, since, run, last turn, its learned turn, contact column or -1 when the last
        iteration was quiet), as `step` would have left them."""
        held, since, run, turn, learned, column = scalars
        self._reflex_dir, self._since, self._run = float(held), int(since), int(run)
        self._steps += count
        self._last = _IN_BUFFERS
        self._last_turn = float(turn)
        self._learned_turn = float(learned)
        self._last_reflex = column >= 0
        self._last_contact_col = int(column)
        self._last_learning_cols = np.zeros(0, dtype=np.int64)

    def _last_reasoning(self) -> _Reasoning | None:
        if not isinstance(self._last, _Buffered):
            return self._last
        b = self._qbuf
        q = self.params.columns
        return _Reasoning(b.pi_win, b.ci_win, b.out[:q], b.out[q:], b.y, self._learned_turn)

    def last_ar(self) -> FloatArray | None:
        """The last step's AR outputs (q,) (a copy; `last.ar` without building the trace)."""
        res = self._last_reasoning()
        return None if res is None else res.ar.copy()

    # ------------------------------------------------------------------ diagnostics
    @property
    def last(self) -> StepTrace | None:
        """The last step's AR/RR outputs, actuator activations, turn and reflex (None before)."""
        res = self._last_reasoning()
        if res is None:
            return None
        return StepTrace(
            pi_winner=res.pi_win.copy(),
            ci_winner=res.ci_win.copy(),
            ar=res.ar.copy(),
            rr=res.rr.copy(),
            actuator=res.y.copy(),
            learned_turn=res.turn,
            turn=self._last_turn,
            reflex=self._last_reflex,
            contact_column=self._last_contact_col,
            learning_columns=self._last_learning_cols.copy(),
        )

    @property
    def steps(self) -> int:
        """Iterations run since construction (restored by load_state_dict)."""
        return self._steps

    # The copies below use np.copy: NumPy's stubs type ndarray.copy() as Any under Python 3.10.
    @property
    def pi_weights(self) -> FloatArray:
        """(q, n_neur, m) PI prototype vectors (copy)."""
        return np.copy(self._pi_w, order="C")

    @property
    def pi_u(self) -> FloatArray:
        """(q, l) activation potentials u of the PI neurons (copy)."""
        return np.copy(self._pi_u, order="C")

    @property
    def pi_e(self) -> FloatArray:
        """(q, l) degrees of activity e of the PI neurons (copy)."""
        return np.copy(self._pi_e, order="C")

    @property
    def ci_weights(self) -> FloatArray:
        """(q, n_neur, m) CI prototype vectors (copy)."""
        return np.copy(self._ci_w, order="C")

    @property
    def ci_acceptance(self) -> FloatArray:
        """(q, l) CI acceptance radii m (copy)."""
        return np.copy(self._ci_m, order="C")

    @property
    def ar_weights(self) -> FloatArray:
        """(q, l) adjustable AR weights from each column's CI neurons (copy)."""
        return np.copy(self._ar_w, order="C")

    @property
    def rr_weights(self) -> FloatArray:
        """(q, l) adjustable RR weights from each column's CI neurons (copy)."""
        return np.copy(self._rr_w, order="C")

    @property
    def actuator_weights(self) -> FloatArray:
        """(r, 2q) actuator first-layer weights; inputs 0..q-1 are AR, q..2q-1 RR (copy)."""
        return np.copy(self._act_w, order="C")

    @property
    def column_windows(self) -> IntArray:
        """(q, m) sensor indices seen by each column (copy)."""
        return np.copy(self._windows, order="C")

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict[str, NDArray[np.generic]]:
        """Every array needed for a bit-exact resume (copies)."""
        out: dict[str, NDArray[np.generic]] = {
            "pi_w": self._pi_w.copy(),
            "pi_u": self._pi_u.copy(),
            "pi_e": self._pi_e.copy(),
            "ci_w": self._ci_w.copy(),
            "ci_m": self._ci_m.copy(),
            "ar_w": self._ar_w.copy(),
            "rr_w": self._rr_w.copy(),
            "act_w": self._act_w.copy(),
            "reflex_dir": np.array(self._reflex_dir, dtype=np.float64),
            "reflex_since": np.array(self._since, dtype=np.int64),
            "steps": np.array(self._steps, dtype=np.int64),
        }
        if self._keep_prev:
            out["prev_distance"] = self._prev_distance.copy()
            out["prev_hue"] = self._prev_hue.copy()
        if self.params.contact_run_lessons > 0:
            out["run_length"] = np.array(self._run, dtype=np.int64)
        if self.params.surprise_turn > 0.0:
            out["learned_turn"] = np.array(self._learned_turn, dtype=np.float64)
        if self.params.consolidation_contacts > 0:
            out["experience"] = self._experience.copy()
        return out

    def load_state_dict(self, state: dict[str, NDArray[np.generic]]) -> None:
        """Replace the whole state; raises CheckpointError (and changes nothing) if invalid."""
        new = validate_state(state, self.params, self.n_sensors)
        f64 = np.float64  # validate_state guarantees the dtype; astype(copy=False) is free
        self._pi_w = new["pi_w"].astype(f64, copy=False)
        self._pi_u = new["pi_u"].astype(f64, copy=False)
        self._pi_e = new["pi_e"].astype(f64, copy=False)
        self._ci_w = new["ci_w"].astype(f64, copy=False)
        self._ci_m = new["ci_m"].astype(f64, copy=False)
        self._ar_w = new["ar_w"].astype(f64, copy=False)
        self._rr_w = new["rr_w"].astype(f64, copy=False)
        self._act_w = new["act_w"].astype(f64, copy=False)
        self._reflex_dir = float(new["reflex_dir"])
        self._since = int(new["reflex_since"])
        self._steps = int(new["steps"])
        if self._keep_prev:
            self._prev_distance = new["prev_distance"].astype(f64, copy=True)
            self._prev_hue = new["prev_hue"].astype(f64, copy=True)
        if self.params.contact_run_lessons > 0:
            self._run = int(new["run_length"])
        if self.params.surprise_turn > 0.0:
            self._learned_turn = float(new["learned_turn"])
        if self.params.consolidation_contacts > 0:
            self._experience[:] = new["experience"]  # in place: the contact wiring holds it
        self._last = None

    def config_hash(self) -> str:
        """sha256 (hex) of the canonical JSON of `config()`."""
        return config_hash(self.params, self.n_sensors, self.max_turn, self.fov)
