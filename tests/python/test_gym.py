"""pushtamp.gym.PushEnv against Gymnasium's API.

Every check that gymnasium.utils.env_checker.check_env makes (Gymnasium 1.0's env_checker.py and
passive_env_checker.py, as documented there), each implemented below whether or not gymnasium is
installed:

  C1  the env is a gymnasium.Env (here: pushtamp.spaces.Env when gymnasium is absent)
  C2  env.unwrapped is the env itself
  C3  it has an action_space, a Space; a MultiDiscrete's shape equals its nvec's and every nvec
      entry is positive (check_action_space); check_space_limit checks only Box action spaces
  C4  it has an observation_space, a Space; a Box's low and high have its shape, low < high
      everywhere; the (1, 100, 100) shape is no image to gymnasium's heuristic (shape[0] == 1), so
      its uint8 / [0, 255] warnings do not apply (check_observation_space)
  C5  the observation Box's bounds are finite (check_space_limit: no -inf / inf)
  C6  the env has no callable `seed` method (check_seed_deprecation)
  C7  reset takes no `return_info` (check_reset_return_info_deprecation)
  C8  reset() returns a 2-tuple (obs, info), obs in observation_space, info a dict (check_reset_return_type)
  C9  reset seeding (check_reset_seed_determinism): reset has `seed`, defaulting to None;
      reset(seed=123) gives an obs in the space and sets np_random; reset() an obs in the space;
      reset(seed=123) again the first obs and the same np_random state; reset() after it the
      second obs; reset(seed=456) another np_random state
  C10 reset has `options` and reset(options={}) works (check_reset_options)
  C11 reset's obs is an np.ndarray of the space's dtype, in the space; info is a dict (env_reset_passive_checker)
  C12 step(action_space.sample()) returns a 5-tuple; terminated and truncated are bool / np.bool_;
      obs an np.ndarray of the space's dtype in the space; reward an int / float / np number, not
      nan or inf; info a dict (env_step_passive_checker)
  C13 step determinism (check_step_determinism): the same seed and action give the same obs,
      reward, terminated and info, the same np_random state after the step, and no truncation
      after one step
  C14 rendering (env_render_passive_checker): metadata["render_modes"] a list of strings,
      metadata["render_fps"] a number > 0, render_mode None or one of them; render() in
      "rgb_array" an np.ndarray of uint8 with 3 axes, the last of size 3; an env made for each
      declared mode resets and renders
  C15 close() may be called twice (check_env's close check)

When gymnasium is importable the real check_env runs as well (test_gymnasiums_own_checker),
and says so; without it that test prints that it compared against the list above only.
"""

import inspect
from copy import deepcopy

import numpy as np
import pytest

import pushtamp
from pushtamp import gym as pgym
from pushtamp import spaces as ours


def equivalent(a, b) -> bool:
    """gymnasium's data_equivalence: the same types and values (arrays by allclose 1e-5)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equivalent(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(equivalent(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and a.dtype == b.dtype and np.allclose(a, b, rtol=1e-5, atol=1e-5)
    return a == b


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """Six unsolvable 5-cube interlocks of the shipped training set (a small set resets quickly)."""
    lines = open(pushtamp.asset_path("data/pusher/train-interlock-5.jsonl")).read().splitlines()[:6]
    path = tmp_path_factory.mktemp("gym") / "starts.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.fixture(scope="module")
def env(dataset):
    e = pgym.PushEnv(render_mode="rgb_array", datasets=[dataset])
    yield e
    e.close()


def space_base():
    return pgym._spaces.Space


def env_base():
    return pgym._EnvBase


def test_which_gymnasium(capsys):
    with capsys.disabled():
        if pgym.USING_GYMNASIUM:
            print("\n[pushtamp.gym] gymnasium is importable: PushEnv is a gymnasium.Env with gymnasium's spaces")
        else:
            print("\n[pushtamp.gym] gymnasium is NOT importable (Debian ships none): PushEnv uses pushtamp.spaces; "
                  "the env_checker's checks run as listed in tests/python/test_gym.py, not gymnasium's own code")
    assert pgym.USING_GYMNASIUM == (env_base() is not ours.Env)


def test_c1_c2_an_env_that_is_its_own_unwrapped(env):
    assert isinstance(env, env_base())
    assert env.unwrapped is env


def test_c3_the_action_space(env):
    space = env.action_space
    assert isinstance(space, space_base()) and type(space).__name__ == "MultiDiscrete"
    assert space.shape == space.nvec.shape == (4,)
    assert np.all(0 < space.nvec) and space.nvec.tolist() == [21, 31, 21, 31]
    a = space.sample()
    assert a in space and a.dtype == np.int64


def test_c4_c5_the_observation_space(env):
    space = env.observation_space
    assert isinstance(space, space_base()) and type(space).__name__ == "Box"
    assert space.shape == (1, 100, 100) and space.dtype == np.float32
    assert space.low.shape == space.shape and space.high.shape == space.shape
    assert np.all(space.low < space.high) and np.all(space.low == 0) and np.all(space.high == 1)
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
    assert space.shape[0] == 1  # gymnasium's image heuristic (and its uint8 warnings) skips it


def test_c6_c7_no_deprecated_seed_or_return_info(env):
    assert not callable(getattr(env, "seed", None))
    assert "return_info" not in inspect.signature(env.reset).parameters


def test_c8_c11_reset_returns_obs_and_info(env):
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
    assert obs in env.observation_space and isinstance(info, dict)
    assert set(np.unique(obs)) == {0.0, 1.0}
    assert info["start_source"] == env.core.start_source and ".jsonl:" in info["start_source"]
    assert info["blocks"] == 5


def test_c9_seeded_resets_are_reproducible(env):
    params = inspect.signature(env.reset).parameters
    assert "seed" in params and params["seed"].default is None
    obs_1, _ = env.reset(seed=123)
    assert obs_1 in env.observation_space and env.unwrapped._np_random is not None
    rng_1 = deepcopy(env.unwrapped._np_random)
    obs_2, _ = env.reset()
    assert obs_2 in env.observation_space
    obs_3, _ = env.reset(seed=123)
    rng_3 = deepcopy(env.unwrapped._np_random)
    obs_4, _ = env.reset()
    assert equivalent(obs_1, obs_3) and np.array_equal(obs_1, obs_3)
    assert equivalent(obs_2, obs_4) and np.array_equal(obs_2, obs_4)
    assert rng_1.bit_generator.state == rng_3.bit_generator.state
    obs_5, _ = env.reset(seed=456)
    assert obs_5 in env.observation_space
    assert env.unwrapped._np_random.bit_generator.state != rng_1.bit_generator.state
    # different seeds draw different starts (six scenes: these two seeds are known to differ)
    assert not np.array_equal(obs_1, obs_5)


def test_c10_reset_with_options(env, interlock, world):
    assert "options" in inspect.signature(env.reset).parameters
    env.reset(options={})
    obs, info = env.reset(options={"scene": interlock})
    assert np.array_equal(obs, world.observe(interlock).astype(np.float32))
    assert info["start_source"] is None
    with pytest.raises(ValueError, match="unknown options"):
        env.reset(options={"level": 3})


def test_c12_step_returns_five_values_of_the_right_types(env):
    env.reset(seed=1)
    result = env.step(env.action_space.sample())
    assert isinstance(result, tuple) and len(result) == 5
    obs, reward, terminated, truncated, info = result
    assert isinstance(terminated, (bool, np.bool_)) and isinstance(truncated, (bool, np.bool_))
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype and obs in env.observation_space
    assert np.issubdtype(type(reward), np.floating) or np.issubdtype(type(reward), np.integer)
    assert not np.isnan(reward) and not np.isinf(reward)
    assert isinstance(info, dict)
    assert reward in (-2.0, 0.0, 10.0)
    assert (reward == -2.0) == (not info["valid"]) and terminated == info["solvable"]


def test_c13_steps_are_deterministic(env):
    env.action_space.seed(123)
    action = env.action_space.sample()
    env.reset(seed=123)
    obs_0, rew_0, term_0, trunc_0, info_0 = env.step(action)
    rng = deepcopy(env.unwrapped._np_random)
    env.reset(seed=123)
    obs_1, rew_1, term_1, trunc_1, info_1 = env.step(action)
    assert env.unwrapped._np_random.bit_generator.state == rng.bit_generator.state
    assert equivalent(obs_0, obs_1) and equivalent(rew_0, rew_1) and term_0 == term_1
    assert trunc_0 is False and trunc_1 is False
    assert equivalent(info_0, info_1)


def test_c14_rendering(env, dataset):
    modes = env.metadata["render_modes"]
    assert isinstance(modes, (list, tuple, set)) and all(isinstance(m, str) for m in modes)
    fps = env.metadata["render_fps"]
    assert (np.issubdtype(type(fps), np.integer) or np.issubdtype(type(fps), np.floating)) and fps > 0
    assert env.render_mode is None or env.render_mode in modes
    env.reset(seed=2)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 0
    for mode in modes:
        other = pgym.PushEnv(render_mode=mode, datasets=[dataset])
        other.reset()
        assert other.render().shape == frame.shape
        other.close()
    with pytest.raises(ValueError, match="render_mode"):
        pgym.PushEnv(render_mode="human", datasets=[dataset])


def test_c15_close_twice(dataset):
    e = pgym.PushEnv(datasets=[dataset])
    e.close()
    e.close()
    with pytest.raises(RuntimeError, match="closed"):
        e.reset()


def test_the_reward_is_the_engines(env, interlock, learned):
    # an invalid push (through empty floor): -2, no solver
    env.reset(options={"scene": interlock})
    _, reward, terminated, truncated, info = env.step(np.array([20, 0, 20, 6]))
    assert (reward, terminated, truncated) == (-2.0, False, False)
    assert not info["valid"] and not info["valid_e"] and not info["solver_called"] and info["reason"]
    # the learned pusher's push on the demo interlock makes it solvable: +10, terminated
    env.reset(options={"scene": interlock})
    obs = env.core.observe()
    push = learned.choose(obs.astype(np.uint8))
    _, reward, terminated, truncated, info = env.step(push)
    assert info["valid"] and info["solver_called"]
    assert (reward == 10.0) == terminated == info["solvable"] == info["is_success"]
    assert reward == env.core.last_outcome.reward


def test_truncated_after_max_pushes(dataset, interlock):
    e = pgym.PushEnv(datasets=[dataset], max_pushes=1, observation="uint8")
    assert e.observation_space.dtype == np.uint8 and e.observation_space.high.max() == 255
    obs, _ = e.reset(options={"scene": interlock})
    assert obs.dtype == np.uint8 and set(np.unique(obs)) == {0, 255} and obs in e.observation_space
    _, reward, terminated, truncated, _ = e.step([20, 0, 20, 6])
    assert reward == -2.0 and not terminated and truncated
    e.close()


def test_bad_actions_and_configs_are_errors(env, dataset):
    env.reset(seed=3)
    for bad in ([21, 0, 0, 0], [0, 0, 0], [0.5, 1, 2, 3], [-1, 0, 0, 0]):
        with pytest.raises(ValueError, match="MultiDiscrete"):
            env.step(bad)
    with pytest.raises(pushtamp.Error, match="env.max_pushes"):
        pgym.PushEnv(datasets=[dataset], max_pushes=0)
    with pytest.raises(pushtamp.Error, match="missing.jsonl"):
        pgym.PushEnv(datasets=["/nonexistent/missing.jsonl"])


def test_generated_starts(world):
    e = pgym.PushEnv(generator="interlock", blocks=5)
    obs, info = e.reset(seed=11)
    again, info_again = e.reset(seed=11)
    assert np.array_equal(obs, again) and info["generated_seed"] == info_again["generated_seed"] >= 0
    assert info["start_source"] is None
    start = pushtamp.generate("interlock", 5, info["generated_seed"])
    assert np.array_equal(obs, world.observe(start).astype(np.float32))
    assert not world.solve(start).solved  # solvable starts are skipped
    e.close()


def test_gymnasiums_own_checker(dataset, capsys):
    if not pgym.USING_GYMNASIUM:
        with capsys.disabled():
            print("\n[pushtamp.gym] gymnasium.utils.env_checker.check_env NOT run: gymnasium is not importable")
        return
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(pgym.ENV_ID, render_mode="rgb_array", datasets=[dataset]).unwrapped
    check_env(env)
    env.close()
    with capsys.disabled():
        print("\n[pushtamp.gym] gymnasium.utils.env_checker.check_env ran on PushEnv and passed")
