"""The simulated world: arena, objects, rays, motion and contacts (no brain, no run folders).

`arena` is the `World` (sense, step, state); `sensors` the ray casting with its grid pre-filter
(NumPy reference); `kernels` its compiled twins (numba, bit-identical); `contact` the disc-versus-
edge motion and contact tests; `geometry` the shapely construction of objects and edges (and the
slow oracle the tests compare against). The world reads scenarios; it never imports the brain.
"""

from colornav.world.arena import Observation, StepResult, World

__all__ = ["Observation", "StepResult", "World"]
