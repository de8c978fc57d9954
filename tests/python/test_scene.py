"""Scenes through the bindings: the generators, json round trips, the blocks' poses, and the
engine's errors as pushtamp.Error with the engine's messages."""

import json
import subprocess

import numpy as np
import pytest

import pushtamp
from conftest import cli, run_cli


def test_generate_gives_the_clis_scene(tmp_path):
    # the same generator, count and seed as `pushtamp scene --generate`: the same scene, exactly
    out = tmp_path / "cli.json"
    run_cli("scene", "--generate", "interlock", "--blocks", "5", "--seed", "3", "--out", str(out))
    mine = pushtamp.generate("interlock", 5, 3)
    assert mine == pushtamp.load_scene(str(out))
    assert json.loads(mine.to_json()) == json.loads(out.read_text())
    assert mine.num_blocks == 5 and mine.generator == "interlock" and mine.seed == 3


def test_save_load_round_trip_is_exact(tmp_path):
    for generator in ("uniform", "interlock", "cluster"):
        s = pushtamp.generate(generator, 4, 11)
        path = tmp_path / f"{generator}.json"
        s.save(str(path))
        back = pushtamp.load_scene(str(path))
        assert back == s
        assert np.array_equal(back.block_poses(), s.block_poses())
    assert set(pushtamp.generators) == {"uniform", "interlock", "cluster", "dropped", "authors"}


def test_the_authors_generator_gives_their_pressed_scenes():
    # seed 7 of 4 cubes: block_2 rests on block_0 (tests/sim/authors_scene_test.cpp pins it)
    s = pushtamp.generate("authors", 4, 7)
    assert s == pushtamp.generate("authors", 4, 7)
    heights = {b.name: b.p_m[2] for b in s.blocks}
    assert abs(heights["block_2"] - 0.075) < 0.002 and abs(heights["block_0"] - 0.025) < 0.001


def test_block_poses_and_moving_a_block():
    s = pushtamp.generate("uniform", 3, 2)
    poses = s.block_poses()
    assert poses.shape == (3, 7) and poses.dtype == np.float64
    for pose, block in zip(poses, s.blocks):
        assert np.array_equal(pose[:3], block.p_m) and np.array_equal(pose[3:], block.q_wxyz)
        assert abs(np.linalg.norm(pose[3:]) - 1) < 1e-12
        assert abs(pose[2] - block.size_m[2] / 2) < 1e-9  # on the bin floor
    # by name and by index; the lists are copies, so changing one changes nothing
    s.set_block_pose("block_1", [0.52, 0.01, 0.025])
    assert np.allclose(s.block("block_1").p_m, [0.52, 0.01, 0.025])
    s.set_block_pose(-1, [0.45, -0.05, 0.025], [0.0, 0.0, 0.0, 1.0])
    assert np.allclose(s.block_poses()[2], [0.45, -0.05, 0.025, 0, 0, 0, 1])
    copy = s.blocks
    copy[0].p_m = [0.6, 0.0, 0.025]
    assert not np.allclose(s.block(0).p_m, [0.6, 0.0, 0.025])
    with pytest.raises(KeyError):
        s.block("block_9")
    with pytest.raises(IndexError):
        s.block(3)
    with pytest.raises(pushtamp.Error, match="unit norm"):
        s.set_block_pose(0, [0.5, 0.0, 0.025], [1, 1, 0, 0])


def test_a_missing_scene_file_is_an_error_naming_it(tmp_path):
    missing = tmp_path / "no_such_scene.json"
    with pytest.raises(pushtamp.Error) as e:
        pushtamp.load_scene(str(missing))
    assert str(missing) in str(e.value)
    assert isinstance(e.value, RuntimeError)


def test_a_malformed_scene_file_names_the_file_and_the_field(tmp_path):
    s = json.loads(pushtamp.generate("interlock", 5, 3).to_json())
    s["blocks"][2]["pose"]["p_m"] = [0.5, 0.0]
    bad = tmp_path / "bad_scene.json"
    bad.write_text(json.dumps(s))
    with pytest.raises(pushtamp.Error) as e:
        pushtamp.load_scene(str(bad))
    message = str(e.value)
    assert "bad_scene.json" in message and "blocks[2].pose.p_m" in message, message
    # the same message the CLI prints
    p = subprocess.run([cli(), "scene", "--show", str(bad)], capture_output=True, text=True)
    assert p.returncode != 0 and message in p.stderr, p.stderr
    # not json at all
    (tmp_path / "garbage.json").write_text("{ not json")
    with pytest.raises(pushtamp.Error, match="garbage.json"):
        pushtamp.load_scene(str(tmp_path / "garbage.json"))
    with pytest.raises(pushtamp.Error, match="my_text"):
        pushtamp.Scene.from_json("[1, 2", source="my_text")


def test_an_unknown_generator_is_an_error_naming_the_choices():
    with pytest.raises(pushtamp.Error, match="uniform"):
        pushtamp.generate("spiral", 5, 1)


def test_a_dropped_scene_settles_in_bullet():
    s = pushtamp.generate("dropped", 2, 4)
    assert s.num_blocks == 2 and s.generator == "dropped"
    s.validate()
