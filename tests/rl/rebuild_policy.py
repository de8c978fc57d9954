#!/usr/bin/env python3
"""Rebuild a pushtamp policy in PyTorch from an exported policy.pt (docs/rl.md) and check it.

usage: rebuild_policy.py POLICY.pt EXPECTED.txt [POLICY.pt EXPECTED.txt ...]
EXPECTED.txt: line 1 the per-head probabilities (concatenated), line 2 the value, both for the
observation x[i] = 1 if i % 3 == 0 else 0 (flat, in C, H, W order). exits 1 on a mismatch.
"""
import json
import sys

import torch
from torch import nn


class ActorCritic(nn.Module):
    """The network of engine/rl/policy.cpp, parameter names included."""

    def __init__(self, arch):
        super().__init__()
        act = nn.ReLU if arch["activation"] == "relu" else nn.Tanh
        self.obs_shape = arch["obs_shape"]
        self.nvec = arch["nvec"]

        def trunk():
            layers = []
            if arch["type"] == "mlp":
                n = self.obs_shape[0]
                for h in arch["mlp_hidden"]:
                    layers += [nn.Linear(n, h), act()]
                    n = h
                return nn.Sequential(*layers), n
            c, h, w = self.obs_shape
            for conv in arch["convs"]:
                k, s = conv["kernel"], conv["stride"]
                layers += [nn.Conv2d(c, conv["out_channels"], k, s), act()]
                c, h, w = conv["out_channels"], (h - k) // s + 1, (w - k) // s + 1
            layers += [nn.Flatten(), nn.Linear(c * h * w, arch["cnn_hidden"]), act()]
            return nn.Sequential(*layers), arch["cnn_hidden"]

        self.trunk, features = trunk()
        self.shared = arch["type"] == "cnn" or arch.get("shared_trunk", False)
        if not self.shared:
            self.critic_trunk, _ = trunk()
        self.pi = nn.ModuleList([nn.Linear(features, n) for n in self.nvec])
        self.v = nn.Linear(features, 1)

    def forward(self, x):
        """x: [batch, *obs_shape] -> (list of per-dimension logits, value [batch])"""
        z = self.trunk(x)
        logits = [head(z) for head in self.pi]
        value = self.v(z if self.shared else self.critic_trunk(x)).squeeze(-1)
        return logits, value


def load(path):
    archive = torch.jit.load(path)
    net = ActorCritic(json.loads(archive.architecture))
    net.load_state_dict({name: t.detach() for name, t in archive.named_parameters()})
    return net.eval()


def check(policy_path, expected_path):
    net = load(policy_path)
    with open(expected_path) as f:
        expected_probs = [float(v) for v in f.readline().split()]
        expected_value = float(f.readline())
    n = 1
    for d in net.obs_shape:
        n *= d
    x = torch.tensor([1.0 if i % 3 == 0 else 0.0 for i in range(n)]).reshape(1, *net.obs_shape)
    with torch.no_grad():
        logits, value = net(x)
    probs = torch.cat([torch.softmax(l, dim=1) for l in logits], dim=1)[0].tolist()
    err = max(abs(a - b) for a, b in zip(probs, expected_probs))
    verr = abs(value.item() - expected_value)
    print(f"{policy_path}: {len(probs)} probabilities, max error {err:.2e}, value error {verr:.2e}")
    return len(probs) == len(expected_probs) and err < 1e-5 and verr < 1e-4 * max(1.0, abs(expected_value))


def main():
    args = sys.argv[1:]
    ok = len(args) >= 2 and len(args) % 2 == 0
    for i in range(0, len(args) - 1, 2):
        ok = check(args[i], args[i + 1]) and ok
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
