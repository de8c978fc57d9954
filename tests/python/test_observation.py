"""The observation through the bindings against the CLI's render of the same scene."""

import numpy as np

import pushtamp
from conftest import run_cli
from png import read_gray8


def test_observation_is_the_clis_objects_image(world, interlock, tmp_path):
    obs = world.observe(interlock)
    assert obs.shape == (1, 100, 100) and obs.dtype == np.uint8
    assert set(np.unique(obs)) == {0, 1}
    path = tmp_path / "s.json"
    interlock.save(str(path))
    r = run_cli("render", str(path), "--out", str(tmp_path / "render"))
    assert r["image_size"] == [100, 100]
    assert int(obs.sum()) == r["object_pixels"]
    cli = read_gray8(tmp_path / "render" / "objects.png")
    assert np.array_equal(cli // 255, obs[0])
    # five 5 cm cubes over a 0.26 x 0.38 m floor of 100 x 100 cells: about 5 * 0.0025 / 0.0988 of it
    assert 900 < obs.sum() < 1600
    # a copy: writing to it changes nothing the engine holds
    obs[:] = 0
    assert world.observe(interlock).sum() == r["object_pixels"]


def test_renders(world, interlock):
    view = world.view(interlock)
    assert view.ndim == 3 and view.shape[2] == 3 and view.dtype == np.uint8 and view.std() > 0
    frame = world.camera(interlock)
    assert frame["rgb"].shape[:2] == frame["depth_m"].shape and frame["depth_m"].dtype == np.float32
    bin_image = world.observe_bin(interlock)
    assert bin_image.ndim == 2 and 0 < bin_image.sum() < bin_image.size
    # an empty bin shows no object
    assert world.observe(pushtamp.empty_scene()).sum() == 0
