"""The brain's checkpointable state: its layout, its validation, and the configuration hash."""

from __future__ import annotations

import hashlib
import json

import numpy as np
from numpy.typing import NDArray

from colornav.brain.params import BrainParams
from colornav.store.npz import CheckpointError

State = dict[str, NDArray[np.generic]]

_F64 = np.dtype(np.float64)
_I64 = np.dtype(np.int64)


def state_spec(
    params: BrainParams, n_sensors: int = 0
) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
    """Key -> (shape, dtype) of every array of `Brain.state_dict()` for `n_sensors` sensors."""
    q, n, m, r = params.columns, params.neurons, params.window, params.actuators
    spec: dict[str, tuple[tuple[int, ...], np.dtype]] = {
        "pi_w": ((q, n, m), _F64),  # PI prototypes, eq. (2)/(9)
        "pi_u": ((q, n), _F64),  # PI activation potentials, eq. (1)/(10)
        "pi_e": ((q, n), _F64),  # PI degrees of activity, eq. (3)/(10)
        "ci_w": ((q, n, m), _F64),  # CI prototypes, eq. (4)/(12)
        "ci_m": ((q, n), _F64),  # CI acceptance radii, eq. (11)/(12)
        "ar_w": ((q, n), _F64),  # AR weights from CI, eq. (5)/(13)
        "rr_w": ((q, n), _F64),  # RR weights from CI, eq. (5)/(13)
        "act_w": ((r, 2 * q), _F64),  # actuator first layer, eq. (6)/(14)
        "reflex_dir": ((), _F64),  # held turn-away side of the reflex (+1, -1, 0 none)
        "reflex_since": ((), _I64),  # iterations since the last repulsive contact
        "steps": ((), _I64),  # iterations run
    }
    if params.capture_input == "previous":
        # The last observation, learned from on an attractive contact (the target still seen).
        spec["prev_distance"] = ((n_sensors,), _F64)
        spec["prev_hue"] = ((n_sensors,), _F64)
    if params.contact_run_lessons > 0:
        # Contacts so far in the current run of consecutive repulsive contacts (D30).
        spec["run_length"] = ((), _I64)
    if params.surprise_turn > 0.0:
        # The learned turn (eq. 7) of the last iteration: what gates the next contact's lesson.
        spec["learned_turn"] = ((), _F64)
    if params.consolidation_contacts > 0:
        # Each column's contacts so far while learning: its experience (D49).
        spec["experience"] = ((params.columns,), _I64)
    return spec


# Value ranges the dynamics can never leave; a state outside them is damaged.
def _ranges(params: BrainParams) -> dict[str, tuple[float, float]]:
    return {
        "pi_u": (0.0, 1.0),
        "pi_e": (0.0, params.e_max),
        "ci_m": (0.0, np.inf),
        "ar_w": (0.0, 1.0),
        "rr_w": (0.0, 1.0),
        "act_w": (0.0, 1.0),
        "reflex_dir": (-1.0, 1.0),
        "reflex_since": (0.0, np.inf),
        "steps": (0.0, np.inf),
        "prev_distance": (0.0, 1.0),
        "run_length": (0.0, np.inf),
        "learned_turn": (-180.0, 180.0),
        "experience": (0.0, np.inf),
    }


def validate_state(state: State, params: BrainParams, n_sensors: int = 0) -> State:
    """Copies of `state`'s arrays after checking keys, dtypes, shapes, finiteness and ranges.

    Raises CheckpointError with a one-line message naming the first problem.
    """
    spec = state_spec(params, n_sensors)
    missing = sorted(set(spec) - set(state))
    unknown = sorted(set(state) - set(spec))
    if missing or unknown:
        parts = [f"missing keys {missing}"] if missing else []
        parts += [f"unknown keys {unknown}"] if unknown else []
        raise CheckpointError("brain state: " + ", ".join(parts))
    ranges = _ranges(params)
    new: State = {}
    for key, (shape, dtype) in spec.items():
        a = state[key]
        if not isinstance(a, np.ndarray):
            raise CheckpointError(f"brain state: {key} is {type(a).__name__}, not an array")
        if a.dtype != dtype:
            raise CheckpointError(f"brain state: {key} has dtype {a.dtype}, expected {dtype}")
        if a.shape != shape:
            raise CheckpointError(f"brain state: {key} has shape {a.shape}, expected {shape}")
        if dtype.kind == "f" and not np.all(np.isfinite(a)):
            raise CheckpointError(f"brain state: {key} contains NaN or infinite values")
        if key in ranges and a.size:
            lo, hi = ranges[key]
            if a.min() < lo or a.max() > hi:
                raise CheckpointError(f"brain state: {key} outside [{lo}, {hi}]")
        new[key] = a.copy()
    return new


def config_hash(params: BrainParams, n_sensors: int, max_turn: float, fov: float = 180.0) -> str:
    """sha256 (hex) of the canonical JSON of a brain configuration.

    Covers every parameter (including `preset`), n_sensors, max_turn and fov: a checkpoint is
    only resumable into a brain with the same hash.
    """
    text = json.dumps(
        {
            "params": params.model_dump(mode="json"),
            "n_sensors": int(n_sensors),
            "max_turn": float(max_turn),
            "fov": float(fov),
        },
        sort_keys=True,
        separators=(",", ":"),
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
