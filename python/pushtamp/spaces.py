"""Small stand-ins for Gymnasium's ``Env``, ``Space``, ``Box`` and ``MultiDiscrete``.

Debian ships no Gymnasium, so ``pushtamp.gym.PushEnv`` uses these when ``import gymnasium``
fails. They follow Gymnasium's names and semantics (gymnasium.spaces, gymnasium.Env, version
0.29 / 1.0) for what the env needs: ``shape``, ``dtype``, ``np_random``, ``seed()``,
``sample()``, ``contains()`` / ``in``, equality; ``Env.reset(seed=...)`` seeding
``np_random``, ``unwrapped``, ``metadata``, ``render_mode``, ``spec``, context manager.
Written for this project from Gymnasium's documented behaviour.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, SupportsFloat

import numpy as np


def np_random(seed: Optional[int] = None) -> tuple[np.random.Generator, int]:
    """A numpy generator and the seed it was made from, as gymnasium.utils.seeding.np_random.

    With seed None the seed is drawn from the operating system's entropy.
    """
    if seed is not None and not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
    seq = np.random.SeedSequence(None if seed is None else int(seed))
    return np.random.Generator(np.random.PCG64(seq)), int(seq.entropy)


class Space:
    """A set of values an observation or action can take, with its own generator."""

    def __init__(self, shape: Optional[Sequence[int]] = None, dtype: Any = None,
                 seed: Optional[int] = None):
        self._shape = None if shape is None else tuple(int(s) for s in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random: Optional[np.random.Generator] = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self) -> np.random.Generator:
        """The generator sample() draws from; seeded from entropy on first use."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    @property
    def shape(self) -> Optional[tuple[int, ...]]:
        return self._shape

    def seed(self, seed: Optional[int] = None) -> list[int]:
        """Seeds the space's generator; returns [the seed used]."""
        self._np_random, used = np_random(seed)
        return [used]

    def sample(self, mask: Any = None) -> Any:
        raise NotImplementedError

    def contains(self, x: Any) -> bool:
        raise NotImplementedError

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


class Box(Space):
    """A (possibly bounded) box in R^n: Box(low, high, shape=None, dtype=np.float32, seed=None)."""

    def __init__(self, low: Any, high: Any, shape: Optional[Sequence[int]] = None,
                 dtype: Any = np.float32, seed: Optional[int] = None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        shape = tuple(int(s) for s in shape)
        self.low = np.full(shape, low, dtype=dtype) if np.isscalar(low) else np.asarray(low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype) if np.isscalar(high) else np.asarray(high, dtype=dtype)
        if self.low.shape != shape or self.high.shape != shape:
            raise ValueError(f"Box: low {self.low.shape} and high {self.high.shape} must have the shape {shape}")
        if np.any(self.high < self.low):
            raise ValueError("Box: some low value is greater than its high value")
        super().__init__(shape, dtype, seed)

    def is_bounded(self, manner: str = "both") -> bool:
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask: Any = None) -> np.ndarray:
        """Uniform in [low, high] (integers: inclusive of high), of the space's dtype."""
        if mask is not None:
            raise ValueError("Box.sample cannot be masked")
        if not self.is_bounded():
            raise ValueError("Box.sample: this project's Box samples bounded boxes only")
        if np.issubdtype(self.dtype, np.integer):
            return self.np_random.integers(self.low, self.high, size=self.shape, endpoint=True).astype(self.dtype)
        return self.np_random.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.allclose(self.low, other.low) and np.allclose(self.high, other.high))

    def __repr__(self) -> str:
        low = self.low.min() if np.all(self.low == self.low.flat[0]) else self.low
        high = self.high.max() if np.all(self.high == self.high.flat[0]) else self.high
        return f"Box({low}, {high}, {self.shape}, {self.dtype})"


class MultiDiscrete(Space):
    """Several discrete choices: entry i takes 0 .. nvec[i] - 1 (plus start[i])."""

    def __init__(self, nvec: Sequence[int], dtype: Any = np.int64, seed: Optional[int] = None,
                 start: Optional[Sequence[int]] = None):
        self.nvec = np.array(nvec, dtype=dtype, copy=True)
        self.start = (np.zeros(self.nvec.shape, dtype=dtype) if start is None
                      else np.array(start, dtype=dtype, copy=True))
        if self.start.shape != self.nvec.shape:
            raise ValueError("MultiDiscrete: start and nvec must have the same shape")
        if not np.all(self.nvec > 0):
            raise ValueError(f"MultiDiscrete: every nvec entry must be positive, got {self.nvec}")
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask: Any = None) -> np.ndarray:
        """Each entry uniform over its choices."""
        if mask is not None:
            raise ValueError("this project's MultiDiscrete does not take masks")
        return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype) + self.start

    def contains(self, x: Any) -> bool:
        if isinstance(x, Sequence):
            x = np.array(x)
        return bool(isinstance(x, np.ndarray) and x.shape == self.shape and x.dtype != object
                    and np.all(self.start <= x) and np.all(x - self.start < self.nvec))

    def __len__(self) -> int:
        return len(self.nvec)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, MultiDiscrete) and self.dtype == other.dtype
                and self.shape == other.shape and bool(np.all(self.nvec == other.nvec))
                and bool(np.all(self.start == other.start)))

    def __repr__(self) -> str:
        if np.any(self.start != 0):
            return f"MultiDiscrete({self.nvec}, start={self.start})"
        return f"MultiDiscrete({self.nvec})"


class Env:
    """The part of gymnasium.Env an environment builds on: np_random seeded by reset(seed=...)."""

    metadata: dict[str, Any] = {"render_modes": []}
    render_mode: Optional[str] = None
    spec: Any = None
    action_space: Space
    observation_space: Space
    _np_random: Optional[np.random.Generator] = None
    _np_random_seed: Optional[int] = None

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        raise NotImplementedError

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[Any, dict[str, Any]]:
        """Seeds np_random when a seed is given (gymnasium.Env.reset's own part)."""
        if seed is not None:
            self._np_random, self._np_random_seed = np_random(seed)
        return None, {}

    def render(self) -> Any:
        raise NotImplementedError

    def close(self) -> None:
        pass

    @property
    def unwrapped(self) -> "Env":
        return self

    @property
    def np_random(self) -> np.random.Generator:
        """The env's generator; seeded from entropy on first use."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        self._np_random = value
        self._np_random_seed = -1

    @property
    def np_random_seed(self) -> int:
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random_seed

    def __enter__(self) -> "Env":
        return self

    def __exit__(self, *args: Any) -> bool:
        self.close()
        return False

    def __str__(self) -> str:
        return f"<{type(self).__name__} instance>"
