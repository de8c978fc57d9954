"""The pushers and the hybrid planner stepped to a terminal status, and a small evaluate run."""

import json

import numpy as np
import pytest

import pushtamp


def test_the_three_pushers_propose_pushes_on_the_grid(world, interlock, learned):
    obs = world.observe(interlock)
    for p in (learned, pushtamp.Pusher("heuristic"), pushtamp.Pusher("random", seed=3)):
        kind = p.name
        assert p.name == kind
        proposals = p.propose(obs, 3)
        assert 1 <= len(proposals) <= 3
        for q in proposals:
            assert len(q.action) == 4
            assert all(0 <= c < n for c, n in zip(q.action, pushtamp.ACTION_NVEC))
        chosen = p.choose(obs)
        assert all(0 <= c < n for c, n in zip(chosen, pushtamp.ACTION_NVEC))
        # a push to avoid is avoided
        assert p.choose(obs, avoid=[chosen]) != chosen
    assert learned.policy.endswith("pusher-5cubes.pt")
    first = learned.propose(obs, 5)
    assert [q.probability for q in first] == sorted((q.probability for q in first), reverse=True)
    assert learned.choose(obs) == first[0].action
    assert not np.isnan(first[0].value)


def test_a_missing_policy_file_is_an_error_naming_it(tmp_path):
    with pytest.raises(pushtamp.Error, match="nope.pt"):
        pushtamp.Pusher("learned", policy=str(tmp_path / "nope.pt"))
    with pytest.raises(pushtamp.Error, match="heuristic"):
        pushtamp.Pusher("magic")


def test_the_hybrid_planner_steps_to_solved(world, interlock, learned):
    planner = pushtamp.HybridPlanner(world, learned, execution="kinematic", seed=1)
    status = planner.initialize(interlock)
    assert status == pushtamp.StepStatus.IN_PROGRESS and planner.stage == pushtamp.Stage.SOLVE
    stages = []
    steps = 0
    while status == pushtamp.StepStatus.IN_PROGRESS:
        stages.append(planner.stage)
        status = planner.step()
        steps += 1
        assert steps < 60
    assert status == planner.status == pushtamp.StepStatus.SOLVED, planner.outcome
    assert planner.stage == pushtamp.Stage.DONE
    # the interlock needs a push: solve, propose, push, solve again, ..., execute
    assert stages[:3] == [pushtamp.Stage.SOLVE, pushtamp.Stage.PROPOSE, pushtamp.Stage.PUSH]
    assert stages[-1] == pushtamp.Stage.EXECUTE
    assert len(planner.pushes) >= 1 and planner.blocks_on_plate == 5
    assert planner.execution.succeeded and planner.last_solve.solved
    report = planner.report("learned")
    assert report["success"] and report["pushes"] == len(planner.pushes)


def test_the_solver_alone_fails_on_the_interlock(world, interlock):
    planner = pushtamp.HybridPlanner(world, None, execute=False)
    assert planner.initialize(interlock) == pushtamp.StepStatus.IN_PROGRESS
    assert planner.search() == pushtamp.StepStatus.FAILED
    assert planner.pushes == [] and planner.outcome


def test_evaluate_a_small_run(tmp_path):
    out = tmp_path / "fig9"
    summary = pushtamp.evaluate(str(out), blocks=[2], scenes=1, methods=["solver", "heuristic"],
                                execution="kinematic")
    assert (out / "results.csv").exists() and (out / "summary.json").exists()
    assert json.loads((out / "summary.json").read_text()) == summary
    rows = (out / "results.csv").read_text().strip().splitlines()
    assert len(rows) == 3  # the header, one row per method
    with pytest.raises(pushtamp.Error, match="--scenes"):
        pushtamp.evaluate(str(out), scenes=0)
