"""The exported policy is a real TorchScript module: python's torch.jit.load runs its forward and
gets the C++ policy's numbers (through the bindings) within 1e-5."""

import json

import numpy as np
import pytest
import torch

import pushtamp

SHIPPED = pushtamp.asset_path("models/pusher-5cubes.pt")


def observations(world) -> np.ndarray:
    """Rendered observations of scenes of three generators, and two random binary images."""
    scenes = [pushtamp.generate("interlock", 5, s) for s in (1, 2)]
    scenes += [pushtamp.generate("cluster", 6, 3), pushtamp.generate("uniform", 4, 5)]
    obs = [world.observe(s).astype(np.float32) for s in scenes]
    rng = np.random.default_rng(7)
    obs += [(rng.random((1, 100, 100)) < 0.2).astype(np.float32) for _ in range(2)]
    return np.stack(obs)


@pytest.fixture(scope="module")
def module():
    """The shipped policy as python's torch loads it."""
    return torch.jit.load(SHIPPED)


def test_torch_jit_load_runs_the_shipped_policys_forward(world, module, shipped_policy, learned):
    assert module.format == "pushtamp-policy-torchscript-1"
    architecture = json.loads(module.architecture)
    assert architecture["nvec"] == [21, 31, 21, 31] and architecture["obs_shape"] == [1, 100, 100]
    obs = observations(world)
    with torch.no_grad():
        out = module(torch.from_numpy(obs))
    assert isinstance(out, tuple) and len(out) == 5
    assert [tuple(t.shape) for t in out] == [(6, 21), (6, 31), (6, 21), (6, 31), (6,)]

    policy = shipped_policy
    assert policy.nvec == [21, 31, 21, 31] and policy.num_parameters == 2780425
    heads, values = policy.forward(obs)
    for d in range(4):
        np.testing.assert_allclose(out[d].numpy(), heads[d], rtol=0, atol=1e-5)
    np.testing.assert_allclose(out[4].numpy(), values, rtol=0, atol=1e-5)
    # not a comparison of constants: the observations get different logits and values
    assert np.ptp(values) > 1e-3 and np.abs(heads[0][0] - heads[0][1]).max() > 1e-3

    # the greedy actions: argmax of each head in python, the C++ policy's act, the learned pusher
    greedy = np.stack([out[d].argmax(1).numpy() for d in range(4)], axis=1)
    actions, logp, v = policy.act(obs, greedy=True)
    assert np.array_equal(actions, greedy)
    np.testing.assert_allclose(v, values, rtol=0, atol=0)
    for i in range(len(obs)):
        assert learned.choose(obs[i].astype(np.uint8)) == tuple(int(a) for a in greedy[i])

    # libtorch's own interpreter in C++ runs the file the same way
    c_heads, c_values = pushtamp.run_exported_forward(SHIPPED, obs)
    for d in range(4):
        np.testing.assert_allclose(c_heads[d], out[d].numpy(), rtol=0, atol=1e-5)
    np.testing.assert_allclose(c_values, values, rtol=0, atol=1e-5)


def test_the_parameters_keep_their_names(module):
    mine = dict(module.named_parameters())
    weights, architecture = pushtamp.load_exported_weights(SHIPPED)
    assert list(mine) == list(weights)
    assert list(mine)[:2] == ["trunk.0.weight", "trunk.0.bias"] and "pi.3.bias" in mine and "v.weight" in mine
    for name, value in weights.items():
        assert np.array_equal(mine[name].detach().numpy(), value), name
    assert architecture == json.loads(module.architecture)


def test_an_export_from_python_round_trips(tmp_path, world, shipped_policy):
    policy = shipped_policy
    out = tmp_path / "again.pt"
    policy.export(str(out))
    obs = observations(world)[:2]
    again = torch.jit.load(str(out))
    with torch.no_grad():
        a = again(torch.from_numpy(obs))
    heads, values = policy.forward(obs)
    np.testing.assert_allclose(a[0].numpy(), heads[0], rtol=0, atol=1e-5)
    np.testing.assert_allclose(a[4].numpy(), values, rtol=0, atol=1e-5)


def test_bad_observations_and_files_are_errors(shipped_policy):
    with pytest.raises(pushtamp.Error, match=r"\[n, 1, 100, 100\]"):
        shipped_policy.forward(np.zeros((2, 50, 50), dtype=np.float32))
    with pytest.raises(pushtamp.Error, match="no_policy.pt"):
        pushtamp.Policy("/nonexistent/no_policy.pt")
