"""Brain parameters: the scenario's `brain:` block.

Every number and every choice the paper leaves open is a field here. Field defaults are the
`default` preset (the configuration that learns); `preset: literal` selects the paper's values and
the most literal reading of each open choice; `preset: lifelong` the lifelong study's options for
learning left on (issue 16). A preset fills only the fields the block does not
give, so `brain: {preset: literal, eta: 0.2}` is the literal model with eta 0.2.
See docs/model.md for the reason behind each default.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

PresetName = Literal["default", "literal", "lifelong"]

# Values a preset changes relative to the field defaults (which are the `default` preset).
PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    "literal": {
        "u0": 1.0,
        "directions": "paper",
        "no_hue_value": 0.0,
        "ci_silent": "never",
        "pi_map_rate": 0.0,
        "colour_learning": "contact",
        "repel_credit": "all_active",
        "attract_credit": "all_active",
        "actuator_init_max": 0.07,
        "ci_reasoning": "argmin",
        "attract_target": "contact",
        "repel_target": "reflex",
        "actuator_inputs": "reasoning",
        "phi_ar": 1.1,
        "phi_rr": 1.1,
        "capture_input": "current",
        "ar_rr": "independent",
        "contact_run_lessons": 0,
    },
    # Opt-in, for learning left on for long: the lifelong study's best brain on its tuning set
    # (issue 16, round 5's near miss "V5"), D30-D32 and D46-D47 together. Not the default: it
    # holds the lifelong targets on tuning seeds but lowers claims learnt within the
    # reproduction's short training (docs/notebook/lifelong-learning.md, rounds 6-7).
    "lifelong": {
        "contact_width": 0.15,
        "contact_run_lessons": 3,
        "surprise_turn": 0.5,
        "u_depression": 0.25,
        "attract_pi_rate": 0.0,
    },
}


class BrainParams(BaseModel):
    """Validated parameters of the network (paper section IV plus every open choice)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    preset: PresetName = Field(
        "default", description="base configuration; explicitly given fields override it"
    )

    # --- PI / CI repertoires (section III-B/C, values of section IV) ---
    columns: int = Field(25, ge=1, le=1000, description="q: columns in PI and CI")
    neurons: int = Field(12, ge=1, le=1000, description="l: neurons per column")
    window: int = Field(
        5, ge=1, le=1000, description="m: neighbouring sensors seen by every neuron of a column"
    )
    e0: float = Field(0.06, ge=0, le=100, description="e(0): initial degree of activity")
    e_max: float = Field(2.0, gt=0, le=100, description="upper bound of e (e in [0, e_max])")
    gain: float = Field(0.028, ge=0, le=10, description="varphi of eq. (3): winner's e gain")
    loss: float = Field(0.013, ge=0, le=1, description="sigma of eq. (3): loser's e loss")
    u0: float = Field(
        0.0, ge=0, le=1, description="u(0): initial activation potential (paper: 1, a no-op)"
    )
    m0: float = Field(50.0, gt=0, le=1e6, description="m(0): initial CI acceptance radius")

    # --- AR / RR repertoires (eq. 5) ---
    alpha: float = Field(1.3, gt=0, le=100, description="slope of eq. (5)")
    phi_ar: float = Field(0.75, ge=0, le=10, description="threshold phi of eq. (5) for AR")
    phi_rr: float = Field(1.05, ge=0, le=10, description="threshold phi of eq. (5) for RR")
    ar_rr: Literal["independent", "rr_inhibits"] = Field(
        "rr_inhibits",
        description="AR and RR of one column: independent (eq. 5 alone), or rr_inhibits: an "
        "active RR neuron silences its column's AR neuron (an object seen as repulsive does "
        "not also attract)",
    )

    # --- learning ---
    eta: float = Field(0.4, gt=0, le=1, description="learning rate of every rule")
    assoc_init_max: float = Field(
        0.07, ge=0, lt=1, description="AR/RR weights from CI start uniform in [0, this]"
    )
    actuator_init_max: float = Field(
        0.0,
        ge=0,
        lt=1,
        description="actuator first-layer weights start uniform in [0, this] (paper: 0.07)",
    )

    # --- actuator network (eqs. 6-7) ---
    tanh_slope: float = Field(2.5, gt=0, le=100, description="slope of the tanh of eq. (6)")
    actuators: int = Field(11, ge=1, le=1000, description="r: first-layer actuator neurons")
    directions: Literal["even", "paper"] = Field(
        "even",
        description="even: r values spread over [-max_turn, max_turn]; "
        "paper: max_turn*(2j - r)/r for j = 1..r (lopsided)",
    )

    # --- sensor encoding ---
    no_hue_value: float = Field(
        -1.0, ge=-10, le=10, description="CI input for a sensor that sees nothing"
    )
    ci_fill: Literal["none", "seen"] = Field(
        "none",
        description="CI input of a window's sensors that see nothing: none (no_hue_value), or "
        "seen: the mean hue of the window's sensors that see something (a partly filled "
        "window then looks like a filled one)",
    )
    capture_input: Literal["current", "previous"] = Field(
        "previous",
        description="sensor input of attractive-contact learning (8)-(14): current (the world "
        "has already removed the captured target, so the windows show what lies behind it) or "
        "previous (the last iteration's, in which the touched target was still seen)",
    )
    ci_silent: Literal["never", "window_empty", "centre_empty"] = Field(
        "window_empty",
        description="when a CI column has no winner (outputs all 0): never, when no sensor "
        "of its window sees a hue, or when its centre sensor sees none",
    )
    ci_reasoning: Literal["argmin", "accepted"] = Field(
        "accepted",
        description="CI winner in reasoning (eq. 4): plain argmin as eq. (2), or argmin "
        "among neurons whose acceptance m admits the input (none: column silent)",
    )
    ci_acceptance_distance: Literal["before", "after"] = Field(
        "before", description="eq. (12): m = distance to the winner before or after its update"
    )
    ci_empty: Literal["skip", "argmin"] = Field(
        "skip",
        description="eq. (11) with no neuron accepting the input: the column does not learn, "
        "or the plain argmin learns",
    )

    # --- where learning happens on a contact ---
    pi_map_rate: float = Field(
        0.0,
        ge=0,
        le=1,
        description="eq. (9) also applied every iteration in every column at rate "
        "pi_map_rate*eta (0: only at contacts, as in the paper)",
    )
    pi_learning: Literal["contact", "hue", "near"] = Field(
        "contact",
        description="columns running PI learning (8)-(10) on a contact: the contact column, "
        "every colour-learning column, or near: the contact column and every colour-learning "
        "column whose centre sensor sees the touched hue within near_distance",
    )
    near_distance: float = Field(
        0.3,
        ge=0,
        le=1,
        description="normalised distance within which a column's centre sensor sees the touched "
        "object close (pi_learning / repel_credit: near)",
    )
    colour_learning: Literal["contact", "hue"] = Field(
        "hue",
        description="columns running CI/AR/RR learning (11)-(13): the contact column, or also "
        "every column whose centre sensor sees the touched hue",
    )
    hue_match_tol: float = Field(
        0.02, ge=0, le=1, description="|hue - touched hue| below which a centre sees the hue"
    )
    repel_credit: Literal["all_active", "contact", "learning", "near"] = Field(
        "contact",
        description="AR/RR inputs credited by eq. (14) on a repulsive contact: all 2q inputs, "
        "the contact column's RR neuron, the RR neuron of every colour-learning column, or "
        "near: those of the columns of pi_learning: near",
    )
    attract_credit: Literal["all_active", "contact", "learning"] = Field(
        "learning",
        description="the same for an attractive contact (AR neurons)",
    )
    teacher: Literal["onehot", "bump"] = Field(
        "onehot",
        description="actuator activation y_j imposed by the innate repertoire in eq. (14): "
        "the direction neuron nearest the target, or a Gaussian bump around it",
    )
    bump_width: float = Field(
        4.0, gt=0, le=180, description="standard deviation (degrees) of the teacher bump"
    )
    attract_target: Literal["contact", "column"] = Field(
        "column",
        description="attractive teaching direction: towards the contact sensor, or towards "
        "each credited column's own direction",
    )
    repel_target: Literal["reflex", "away_from_contact", "away_from_column"] = Field(
        "away_from_contact",
        description="repulsive teaching direction: the executed reflex (with hysteresis), "
        "away from the contact column, or away from each credited column",
    )
    contact_run_lessons: int = Field(
        6,
        ge=0,
        le=1_000_000,
        description="learning (8)-(14) in a run of consecutive repulsive contacts (a robot "
        "pressed against a wall, turning on the spot): 0: every contact learns; N: only the "
        "first N contacts of the run learn (the reflex acts on every one) (D30)",
    )
    actuator_budget: float = Field(
        0.0,
        ge=0,
        le=1000,
        description="synaptic budget of eq. (14): after each update, every actuator neuron's "
        "weights from the AR inputs, and separately from the RR inputs, are scaled down to sum "
        "at most this (0: no bound, the paper's eq. 14 alone) (D29)",
    )
    surprise_turn: float = Field(
        0.0,
        ge=0,
        le=1,
        description="lifelong extension, surprise-gated learning: a repulsive contact teaches "
        "(8)-(14) at eta g, g = 1 - a / surprise_turn clipped to [0, 1], where a is the learned "
        "turn (eq. 7) of the iteration before, away from the contact side, as a fraction of "
        "max_turn: a contact the learned behaviour was already avoiding teaches little "
        "(0: off, every contact at eta)",
    )
    u_depression: float = Field(
        0.0,
        ge=0,
        le=1,
        description="lifelong extension, heterosynaptic depression of eq. (10): after the "
        "potentiation, every neuron j of a learning column loses eta kappa (1 - h(i, j)) u_j, "
        "so u falls for prototypes far (in the map) from the contact winner (0: off)",
    )
    attract_pi_rate: float = Field(
        1.0,
        ge=0,
        le=1,
        description="lifelong extension, attraction spares the proximity map: an attractive "
        "contact runs PI learning (8)-(10) at eta * attract_pi_rate (CI, AR and the actuator "
        "(11)-(14) at eta), so captures no longer pull the PI map and its u, which RR reads "
        "too, towards target patterns (1: off, the paper's rule; 0: attraction never moves "
        "the map or u) (D46)",
    )
    contact_width: float = Field(
        1.0,
        gt=0,
        le=1,
        description="lifelong extension, a narrow neighbourhood for contact lessons: PI "
        "learning (9)-(10) at a contact (and u_depression's 1 - h) uses h_c(i, j) = "
        "exp(-(i - j)^2 / (contact_width l)) instead of eq. (9)'s h, so the winner and its "
        "close neighbours move towards the contact pattern while far prototypes keep covering "
        "far views (1: off, the paper's h) (D47)",
    )
    rr_budget: float = Field(
        0.0,
        ge=0,
        le=1000,
        description="lifelong extension, heterosynaptic normalisation of eq. (13) for RR: after "
        "a repulsive contact potentiates a column's RR weight, the column's RR weights are "
        "scaled by one factor so that they sum to at most rr_budget (potentiating one "
        "depresses the others; a lone repulsive hue's weight tends to rr_budget, so RR fires "
        "only where u_winner > phi_rr - rr_budget) (0: off, the paper's eq. 13) (D48)",
    )
    consolidation_contacts: int = Field(
        0,
        ge=0,
        le=1_000_000,
        description="lifelong extension, metaplasticity: a column learns with the paper's rules "
        "while it is naive and with the protective options set here (surprise_turn, "
        "contact_run_lessons, u_depression, attract_pi_rate, contact_width) once it is "
        "experienced; each of them takes paper + m (set - paper) with the contact column's "
        "experience m = min(n / consolidation_contacts, 1), n its contacts learnt from so far "
        "(0: off, the options act at full strength from the first contact) (D49)",
    )
    consolidation_scope: Literal["all", "gates"] = Field(
        "all",
        description="what consolidation_contacts (D49) anneals: all (the gates surprise_turn "
        "and contact_run_lessons, and u_depression, attract_pi_rate, contact_width) or gates "
        "(surprise_turn and contact_run_lessons only: the map's options act from the first "
        "contact)",
    )
    actuator_inputs: Literal["after_learning", "reasoning"] = Field(
        "after_learning",
        description="AR/RR outputs x_i used in eq. (14): recomputed after PI/CI/AR/RR learned "
        "this iteration, or those of this iteration's reasoning",
    )

    # --- innate repertoire ---
    reflex_turn: float = Field(
        1.0, gt=0, le=1, description="innate turn magnitude as a fraction of max_turn"
    )
    # D13 dropped (docs/notebook/decisions.md#d13): 1 never changed a run, so the paper's 0
    reflex_hold: int = Field(
        0,
        ge=0,
        le=1_000_000,
        description="keep the first turn-away direction while the previous repulsive contact "
        "is at most this many iterations old (0: no hysteresis)",
    )

    # --- ablations (issue 5, claim 6): switch one learning mechanism off ---
    ablation: Literal[
        "none", "proximity_flat", "proximity_frozen", "proximity_ar", "colour", "hue_blind"
    ] = Field(
        "none",
        description="proximity_flat: eq. (10) gives every neuron of the column the winner's "
        "increment (u carries no distance); proximity_frozen: u stays u(0); proximity_ar: AR "
        "takes its column's mean u instead of the PI winner's (attraction carries no "
        "distance; RR and eq. 10 unchanged); colour: no CI/AR/RR learning (11)-(13); "
        "hue_blind: every sensor that sees an object reads the one hue BLIND_HUE, so the "
        "brain learns from contacts but cannot tell classes apart by hue (issue 15, D37)",
    )

    @model_validator(mode="before")
    @classmethod
    def _apply_preset(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        name = data.get("preset", "default")
        if not isinstance(name, str) or name not in PRESETS:
            return data  # the field validator reports the bad preset name
        return {**PRESETS[name], **data}

    @model_validator(mode="after")
    def _e0_within_bounds(self) -> BrainParams:
        if self.e0 > self.e_max:
            raise ValueError(f"e0 = {self.e0} exceeds e_max = {self.e_max}")
        if self.e_max < 1.0:
            # Eq. (10) sets e to 1 after learning: below 1 the state leaves [0, e_max] and its
            # checkpoints are refused on resume.
            raise ValueError(f"e_max = {self.e_max} is below 1, the value eq. (10) resets e to")
        if self.e_max > 3.0:
            # Eq. (10) moves u by eta h (1 - u) e / 3: with e > 3 (eta = h = 1) u overshoots 1.
            raise ValueError(f"e_max = {self.e_max} is above 3: eq. (10) would push u past 1")
        return self


def preset_params(name: str, **overrides: Any) -> BrainParams:
    """The preset `name` (one of PRESETS) with `overrides` applied, validated."""
    if name not in PRESETS:
        raise ValueError(f"unknown brain preset {name!r}; known: {', '.join(PRESETS)}")
    return BrainParams.model_validate({"preset": name, **overrides})


def switch_preset(params: BrainParams, name: str) -> BrainParams:
    """`params` moved onto preset `name`, keeping only the fields it changed from its own preset.

    A fully dumped block lists every field, so setting only its `preset` would change nothing
    else; scenario overrides of `brain.preset` should go through this function.
    """
    if name not in PRESETS:
        raise ValueError(f"unknown brain preset {name!r}; known: {', '.join(PRESETS)}")
    base = preset_params(params.preset)
    changed = {
        k: getattr(params, k)
        for k in BrainParams.model_fields
        if k != "preset" and getattr(params, k) != getattr(base, k)
    }
    return preset_params(name, **changed)
