"""pushtamp.spaces: the stand-ins for gymnasium's spaces and Env, checked against the semantics
Gymnasium documents (they are used when gymnasium is not importable, as on Debian)."""

import numpy as np
import pytest

from pushtamp import spaces


def test_box_shape_bounds_sample_and_contains():
    box = spaces.Box(0.0, 1.0, (1, 100, 100), np.float32, seed=3)
    assert box.shape == (1, 100, 100) and box.dtype == np.float32
    assert box.low.shape == box.shape and box.high.shape == box.shape
    assert box.is_bounded() and box.is_bounded("below") and box.is_bounded("above")
    x = box.sample()
    assert x.dtype == np.float32 and x.shape == box.shape and x.min() >= 0 and x.max() <= 1
    assert x in box and box.contains(x)
    assert np.zeros((1, 100, 100), np.float32) in box
    assert np.full((1, 100, 100), 2, np.float32) not in box           # above high
    assert np.zeros((100, 100), np.float32) not in box                # another shape
    assert np.zeros((1, 100, 100), np.float64) not in box             # float64 does not cast safely to float32
    assert np.zeros((1, 100, 100), np.uint8) in box                   # uint8 does
    assert box == spaces.Box(0.0, 1.0, (1, 100, 100), np.float32) and box != spaces.Box(0.0, 2.0, (1, 100, 100))
    assert repr(box) == "Box(0.0, 1.0, (1, 100, 100), float32)"
    image = spaces.Box(0, 255, (1, 4, 4), np.uint8, seed=1)
    s = image.sample()
    assert s.dtype == np.uint8 and s.max() <= 255 and s in image
    with pytest.raises(ValueError):
        spaces.Box(1.0, 0.0, (2,))


def test_seeding_makes_samples_reproducible():
    a = spaces.MultiDiscrete([21, 31, 21, 31])
    b = spaces.MultiDiscrete([21, 31, 21, 31])
    assert a.seed(123) == [123]
    b.seed(123)
    assert all(np.array_equal(a.sample(), b.sample()) for _ in range(20))
    b.seed(124)
    assert not all(np.array_equal(a.sample(), b.sample()) for _ in range(20))
    # unseeded spaces seed themselves from entropy on first use
    assert spaces.Box(0, 1, (3,)).np_random is not None


def test_multidiscrete_sample_and_contains():
    md = spaces.MultiDiscrete(np.array([21, 31, 21, 31]), seed=0)
    assert md.shape == (4,) and md.dtype == np.int64 and md.nvec.shape == md.shape and len(md) == 4
    samples = np.stack([md.sample() for _ in range(2000)])
    assert samples.dtype == np.int64
    assert samples.min(0).tolist() == [0, 0, 0, 0] and samples.max(0).tolist() == [20, 30, 20, 30]
    assert all(s in md for s in samples[:50])
    assert [3, 4, 5, 6] in md and (20, 30, 20, 30) in md
    assert [21, 0, 0, 0] not in md and [-1, 0, 0, 0] not in md and [0, 0, 0] not in md
    assert md == spaces.MultiDiscrete([21, 31, 21, 31]) and md != spaces.MultiDiscrete([21, 31, 21, 30])
    assert repr(md) == "MultiDiscrete([21 31 21 31])"
    with pytest.raises(ValueError):
        spaces.MultiDiscrete([3, 0])


def test_env_np_random_is_seeded_by_reset():
    class Tiny(spaces.Env):
        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            return int(self.np_random.integers(10**9)), {}

    e = Tiny()
    first, _ = e.reset(seed=5)
    again, _ = e.reset(seed=5)
    other, _ = e.reset(seed=6)
    assert first == again and other != first and e.np_random_seed == 6
    assert e.unwrapped is e
    with Tiny() as t:
        assert t.reset()[1] == {}
    with pytest.raises(ValueError):
        e.reset(seed=-1)
