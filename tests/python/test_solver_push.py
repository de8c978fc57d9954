"""The solver's verdict and plan, and a push's validity flags, through the bindings against the
CLI on the same scenes."""

import numpy as np
import pytest

import pushtamp
from conftest import run_cli


def test_the_solver_solves_one_cube_with_a_pick_and_a_place(world, one_cube, tmp_path):
    r = world.solver.solve(one_cube)
    assert r.status == pushtamp.StepStatus.SOLVED and r.solved
    assert [s["action"] for s in r.steps] == ["pick", "place"]
    assert r.steps[0]["block"] == "block_0" and r.steps[0]["X_WB"].shape == (4, 4)
    assert len(r.plan) >= 2 and r.plan_text.count("\n") == len(r.plan)
    assert r.stats["searches"] >= 1 and r.stats["stream_calls"] >= 1
    path = tmp_path / "one.json"
    one_cube.save(str(path))
    cli = run_cli("solve", str(path))
    assert cli["status"] == "SOLVED" and cli["pddl_plan"] == r.plan


def test_the_demo_interlock_is_unsolvable_for_the_solver(world, interlock, tmp_path):
    r = world.solve(interlock)
    assert r.status == pushtamp.StepStatus.FAILED and not r.solved and r.plan == []
    path = tmp_path / "interlock.json"
    interlock.save(str(path))
    assert run_cli("solve", str(path), ok_codes=(1,))["status"] == "FAILED"


def cli_push(scene, action, tmp_path):
    path = tmp_path / "scene.json"
    scene.save(str(path))
    return run_cli("push", str(path), *map(str, action))


def test_a_push_into_the_cubes_is_valid_and_gives_the_clis_flags(world, interlock, tmp_path):
    action = (3, 23, 10, 26)  # the heuristic pusher's first proposal: the fifth cube away from the four
    r = world.execute_push(interlock, action)
    assert r.action == action
    assert r.valid_i and r.valid_e and r.valid_c and r.valid and not r.scene_reset
    assert r.objects_before.shape == (1, 100, 100) and r.objects_before.dtype == np.uint8
    assert not np.array_equal(r.objects_before, r.objects_after)
    assert r.objects_l2 > r.epsilon and r.bin_l2 <= r.epsilon
    assert np.array_equal(r.objects_before, world.observe(interlock))
    assert np.array_equal(r.objects_after, world.observe(r.scene_after))
    assert not np.array_equal(r.scene_after.block_poses(), interlock.block_poses())
    cli = cli_push(interlock, action, tmp_path)
    for flag in ("valid", "valid_i", "valid_e", "valid_c", "scene_reset"):
        assert cli[flag] == r.to_dict()[flag], flag
    assert cli["objects_l2"] == pytest.approx(r.objects_l2, abs=1e-9)


def test_a_push_that_shoves_a_wall_is_invalid_and_undone(world, interlock, tmp_path):
    action = (10, 2, 10, 19)  # along +y through the four cubes into the far wall
    r = world.execute_push(interlock, action)
    assert r.valid_i and not r.valid_c and not r.valid and r.reason_c
    assert r.bin_l2 > r.epsilon and r.scene_reset
    assert r.scene_after == interlock  # put back as it was
    cli = cli_push(interlock, action, tmp_path)
    for flag in ("valid", "valid_i", "valid_e", "valid_c", "scene_reset"):
        assert cli[flag] == r.to_dict()[flag], flag


def test_a_push_through_empty_floor_changes_nothing_and_is_invalid(world, interlock):
    # along the far edge of the grid (x 0.60 m), clear of the five cubes near the bin centre
    r = world.execute_push(interlock, (20, 0, 20, 6))
    assert not r.valid and not r.valid_e and r.reason_e
    assert np.array_equal(r.objects_before, r.objects_after)


def test_a_push_outside_the_grid_is_an_error_naming_the_index(world, interlock):
    with pytest.raises(pushtamp.Error, match="21"):
        world.execute_push(interlock, (21, 0, 0, 0))
    with pytest.raises(pushtamp.Error, match="four|4 numbers"):
        world.execute_push(interlock, (1, 2, 3))


def test_the_reward_of_a_push_is_the_solvers_verdict(world, interlock):
    outcome = world.push(interlock, (20, 0, 20, 6))
    assert outcome.reward == -2.0 and not outcome.solver_called
