"""``pushtamp.gym.PushEnv``: the pusher's MDP with Gymnasium's API (docs/python.md).

Observation: the binary object image over the bin, ``Box(0, 1, (1, 100, 100), float32)`` (or, with
``observation="uint8"``, the authors' 0 / 255 bytes, ``Box(0, 255, (1, 100, 100), uint8)``).
Action: ``MultiDiscrete([21, 31, 21, 31])``, the start and end cell of the push grid. Reward: the
engine's push env (engine/pusher/push_env.h, reused through the bindings): -2 for an invalid
push, +10 and ``terminated`` when the solver then solves the scene, else 0; ``truncated`` after
``max_pushes``. Resets draw an unsolvable start scene from the datasets (default: the shipped
training sets, assets/data/pusher) or from a generator, seeded through ``np_random``.

When ``import gymnasium`` succeeds (and PUSHTAMP_NO_GYMNASIUM is not set) the env subclasses
``gymnasium.Env``, uses ``gymnasium.spaces`` and is registered as ``pushtamp/Push-v0``;
otherwise it uses pushtamp.spaces, small classes of the same names and semantics.
"""

from __future__ import annotations

import os
from typing import Any, Optional

import numpy as np

from . import _core

_gymnasium = None
if not os.environ.get("PUSHTAMP_NO_GYMNASIUM"):
    try:
        import gymnasium as _gymnasium  # noqa: F811
    except ImportError:
        _gymnasium = None

if _gymnasium is not None:
    from gymnasium import spaces as _spaces
    _EnvBase = _gymnasium.Env
else:
    from . import spaces as _spaces
    _EnvBase = _spaces.Env

#: True when the env is a gymnasium.Env with gymnasium's spaces
USING_GYMNASIUM = _gymnasium is not None
ENV_ID = "pushtamp/Push-v0"

DEFAULT_DATASETS = ("data/pusher/train-interlock-5.jsonl", "data/pusher/train-uniform-5.jsonl")


class PushEnv(_EnvBase):
    """The pusher's environment: push cubes apart until the TAMP solver can pick them all."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(self, render_mode: Optional[str] = None, datasets: Optional[list[str]] = None,
                 generator: Optional[str] = None, blocks: int = 5, max_pushes: int = 10,
                 observation: str = "float", tau_work: Optional[float] = None,
                 tau_s: Optional[float] = None, skip_solvable_starts: bool = True,
                 configs: Optional[dict[str, str]] = None):
        """datasets: json-lines files of start scenes (pushtamp dataset); generator: instead, one of
        uniform, interlock, cluster, dropped with `blocks` cubes; configs: push_config,
        motion_config, camera_config, tamp_config paths (default assets/config)."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        if observation not in ("float", "uint8"):
            raise ValueError(f"observation must be 'float' (0 / 1) or 'uint8' (0 / 255), got {observation!r}")
        self.render_mode = render_mode
        self._bytes = observation == "uint8"
        config: dict[str, Any] = {"max_pushes": int(max_pushes), "skip_solvable_starts": bool(skip_solvable_starts)}
        if generator is not None:
            config["generator"] = generator
            config["blocks"] = int(blocks)
        else:
            paths = datasets if datasets is not None else [_core.asset_path(d) for d in DEFAULT_DATASETS]
            config["datasets"] = [os.fspath(p) for p in paths]
        if tau_work is not None:
            config["tau_work"] = float(tau_work)
        if tau_s is not None:
            config["tau_s"] = float(tau_s)
        config.update(configs or {})
        self._core: Optional[_core.CorePushEnv] = _core.CorePushEnv(config)
        shape = tuple(self._core.obs_shape)
        if self._bytes:
            self.observation_space = _spaces.Box(0, 255, shape, np.uint8)
        else:
            self.observation_space = _spaces.Box(0.0, 1.0, shape, np.float32)
        self.action_space = _spaces.MultiDiscrete(np.array(self._core.nvec, dtype=np.int64))

    # the engine's env, or an error once closed
    def _env(self) -> _core.CorePushEnv:
        if self._core is None:
            raise RuntimeError("PushEnv: the environment is closed")
        return self._core

    def _observation(self) -> np.ndarray:
        obs = self._env().observe()
        return (obs * 255).astype(np.uint8) if self._bytes else obs

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[np.ndarray, dict[str, Any]]:
        """options: {"scene": pushtamp.Scene} starts from that scene instead of drawing one."""
        super().reset(seed=seed)
        env = self._env()
        options = options or {}
        unknown = set(options) - {"scene"}
        if unknown:
            raise ValueError(f"PushEnv.reset: unknown options {sorted(unknown)} (known: scene)")
        skipped = env.skipped_starts
        if "scene" in options:
            env.reset_to(options["scene"])
        else:
            # the engine's generator is reseeded from np_random at every reset, so a seeded
            # reset and every reset after it are reproducible
            env.seed(int(self.np_random.integers(0, 2**63 - 1)))
        info = {
            "start_source": env.start_source,
            "generated_seed": env.generated_seed,
            "skipped_starts": env.skipped_starts - skipped,
            "blocks": env.scene.num_blocks,
        }
        return self._observation(), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        env = self._env()
        a = np.asarray(action)
        if a.dtype.kind not in "iu" or not self.action_space.contains(a.astype(np.int64)):
            raise ValueError(f"PushEnv.step: action {action!r} is not in {self.action_space}")
        reward, terminated, truncated, success = env.step(tuple(int(x) for x in a))
        outcome = env.last_outcome
        push = outcome.push
        reason = push.reason_i or push.reason_e or push.reason_c
        info = {
            "valid": push.valid,
            "valid_i": push.valid_i,
            "valid_e": push.valid_e,
            "valid_c": push.valid_c,
            "reason": reason,
            "scene_reset": push.scene_reset,
            "solver_called": outcome.solver_called,
            "solvable": outcome.solvable,
            "is_success": bool(success),
            "pushes": env.pushes,
            "transit_wall_capped": push.transit_wall_capped,
        }
        return self._observation(), float(reward), bool(terminated), bool(truncated), info

    def render(self) -> Optional[np.ndarray]:
        """rgb_array: the perspective overview of the bin and plate, (rows, cols, 3) uint8."""
        if self.render_mode is None:
            return None
        return self._env().view()

    def close(self) -> None:
        """Releases the engine's env (its gl context, solver and robot); calling it again does nothing."""
        self._core = None

    @property
    def scene(self) -> _core.Scene:
        """The scene the next push starts from."""
        return self._env().scene

    @property
    def core(self) -> _core.CorePushEnv:
        """The engine's env (pushtamp.CorePushEnv)."""
        return self._env()


if _gymnasium is not None and ENV_ID not in _gymnasium.registry:
    _gymnasium.register(id=ENV_ID, entry_point="pushtamp.gym:PushEnv", nondeterministic=False)
