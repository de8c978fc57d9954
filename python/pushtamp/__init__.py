"""pushtamp: task-and-motion planning with a learned pusher for cluttered bin picking.

The C++ engine through pybind11 (docs/python.md). From the build tree:

    PYTHONPATH=build/python python3 -c 'import pushtamp'

Every array handed out is a new numpy copy. Errors of the engine (they name the file, line or
field at fault) arrive as ``pushtamp.Error`` (a ``RuntimeError``) with the same message. Long
calls (solve, push, step, evaluate) release the GIL; an object is for one thread at a time.
"""

from ._core import *  # noqa: F401,F403
from ._core import Error  # noqa: F401

#: the push action's shape: start cell (sx, sy) and end cell (ex, ey) of the 21 x 31 grid
ACTION_NVEC = (21, 31, 21, 31)
#: the pusher's observation: the binary object image over the bin interior
OBSERVATION_SHAPE = (1, 100, 100)
