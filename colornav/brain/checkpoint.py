"""Brain checkpoints: a brain's configuration and state in an atomic .npz (colornav.store.npz).

A brain checkpoint holds `format_version`, `config_hash` (the hex digest as uint8 ASCII codes),
`params_json` (utf-8 bytes as uint8), `brain/n_sensors`, `brain/max_turn`, `brain/fov` and the
brain's state under `brain/<key>`. Callers may add their own arrays (e.g. `run/...`) through
`extra`; those keys must not collide with the brain's.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from colornav.brain.network import Brain
from colornav.brain.params import BrainParams
from colornav.brain.state import config_hash
from colornav.store.npz import Arrays, CheckpointError, load_npz, save_npz

FORMAT_VERSION = 1
BRAIN_PREFIX = "brain/"
_META_KEYS = ("format_version", "config_hash", "params_json")


def _text_array(text: str) -> NDArray[np.uint8]:
    out: NDArray[np.uint8] = np.frombuffer(text.encode("utf-8"), dtype=np.uint8).copy()
    return out


def _array_text(path: Path, key: str, a: NDArray[np.generic]) -> str:
    if a.dtype != np.uint8 or a.ndim != 1:
        raise CheckpointError(f"{path}: {key} must be a 1-D uint8 array, got {a.dtype} {a.shape}")
    try:
        return a.tobytes().decode("utf-8")
    except UnicodeDecodeError:
        raise CheckpointError(f"{path}: {key} is not valid utf-8") from None


def save_brain(path: str | os.PathLike[str], brain: Brain, extra: Arrays | None = None) -> None:
    """Write `brain` (state, params, format version, config hash) and `extra` arrays to `path`."""
    arrays: Arrays = {
        "format_version": np.array(FORMAT_VERSION, dtype=np.int64),
        "config_hash": _text_array(brain.config_hash()),
        "params_json": _text_array(
            json.dumps(brain.params.model_dump(mode="json"), sort_keys=True)
        ),
        "brain/n_sensors": np.array(brain.n_sensors, dtype=np.int64),
        "brain/max_turn": np.array(brain.max_turn, dtype=np.float64),
        "brain/fov": np.array(brain.fov, dtype=np.float64),
    }
    for key, a in brain.state_dict().items():
        arrays[BRAIN_PREFIX + key] = a
    for key, a in (extra or {}).items():
        if key in arrays or key.startswith(BRAIN_PREFIX):
            raise CheckpointError(f"{path}: extra array {key!r} collides with the brain's keys")
        arrays[key] = a
    save_npz(path, arrays)


def _check_header(path: Path, data: Arrays) -> None:
    """CheckpointError unless `data` has a brain checkpoint's keys and this format version."""
    for key in (*_META_KEYS, "brain/n_sensors", "brain/max_turn", "brain/fov"):
        if key not in data:
            raise CheckpointError(f"{path}: not a brain checkpoint (no {key!r})")
    version = data["format_version"]
    if version.shape != () or version.dtype.kind not in "iu":
        raise CheckpointError(f"{path}: format_version must be an integer scalar")
    if int(version) != FORMAT_VERSION:
        raise CheckpointError(
            f"{path}: checkpoint format version {int(version)}, this colornav reads "
            f"{FORMAT_VERSION}"
        )


def load_checkpoint(
    path: str | os.PathLike[str],
    params: BrainParams | None = None,
    n_sensors: int | None = None,
    max_turn: float | None = None,
    rng: np.random.Generator | None = None,
    fov: float | None = None,
) -> tuple[Brain, Arrays]:
    """(brain, extra arrays) from a brain checkpoint.

    Whatever of params / n_sensors / max_turn / fov is given must match the checkpoint's
    configuration (compared through the config hash); the rest is taken from the file. Any
    mismatch or damage raises CheckpointError before a brain is returned.
    """
    path = Path(path)
    data = load_npz(path)
    _check_header(path, data)
    stored_hash = _array_text(path, "config_hash", data["config_hash"])
    try:
        stored_params = BrainParams.model_validate(
            json.loads(_array_text(path, "params_json", data["params_json"]))
        )
        stored_n = int(data["brain/n_sensors"])
        stored_turn = float(data["brain/max_turn"])
        stored_fov = float(data["brain/fov"])
    except RecursionError:  # `[[[[...` 100,000 deep: json gives up, no traceback
        raise CheckpointError(
            f"{path}: bad brain configuration: params_json nested too deeply"
        ) from None
    except (ValueError, TypeError) as exc:
        first = str(exc).splitlines()[0][:120]
        raise CheckpointError(f"{path}: bad brain configuration: {first}") from None
    if config_hash(stored_params, stored_n, stored_turn, stored_fov) != stored_hash:
        raise CheckpointError(f"{path}: config_hash does not match the stored parameters")
    want_params = params if params is not None else stored_params
    want_n = n_sensors if n_sensors is not None else stored_n
    want_turn = max_turn if max_turn is not None else stored_turn
    want_fov = fov if fov is not None else stored_fov
    want_hash = config_hash(want_params, want_n, want_turn, want_fov)
    if want_hash != stored_hash:
        raise CheckpointError(
            f"{path}: brain configuration mismatch: checkpoint {stored_hash[:12]}, "
            f"requested {want_hash[:12]} (params, n_sensors, max_turn or fov differ)"
        )
    try:
        brain = Brain(want_params, want_n, want_turn, rng or np.random.default_rng(0), fov=want_fov)
    except ValueError as exc:
        raise CheckpointError(f"{path}: {str(exc).splitlines()[0]}") from None
    state = {k[len(BRAIN_PREFIX) :]: a for k, a in data.items() if k.startswith(BRAIN_PREFIX)}
    for key in ("n_sensors", "max_turn", "fov"):
        del state[key]
    try:
        brain.load_state_dict(state)
    except CheckpointError as exc:
        raise CheckpointError(f"{path}: {exc}") from None
    extra = {
        k: a for k, a in data.items() if not k.startswith(BRAIN_PREFIX) and k not in _META_KEYS
    }
    return brain, extra
