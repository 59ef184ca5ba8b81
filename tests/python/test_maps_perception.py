"""Clouds, segmentation and the terrain map from Python, against ground truth and the CLI."""

import math
import os
import pickle

import numpy as np
import pytest

import slipnav
from conftest import SCENES_DIR, run


def square(z=0.0, size=2.0, mu=0.6):
    s = slipnav.Surface()
    s.normal = [0.0, 0.0, 1.0]
    s.offset_m = -z
    s.boundary = [[0, 0, z], [size, 0, z], [size, size, z], [0, size, z]]
    s.area_m2 = size * size
    s.mu_s = mu
    return s


def test_cloud_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(3)
    pts = rng.uniform(-50, 50, (1000, 3)).astype(np.float32)
    for enc in ("binary_compressed", "binary", "ascii"):
        p = str(tmp_path / f"c_{enc}.pcd")
        slipnav.write_pcd(p, pts, enc)
        back, report = slipnav.read_cloud(p, return_report=True)
        assert back.dtype == np.float32 and back.shape == (1000, 3)
        if enc != "ascii":
            assert np.array_equal(back, pts)
        else:
            np.testing.assert_allclose(back, pts, rtol=1e-6)
        assert report["format"] == "pcd" and report["points_in_file"] == 1000


def test_read_errors_carry_the_cli_message(cli, tmp_path):
    bad = tmp_path / "truncated.pcd"
    bad.write_text("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                   "WIDTH 10\nHEIGHT 1\nPOINTS 10\nDATA ascii\n1 2 3\n")
    for path in (str(tmp_path / "missing.pcd"), str(bad)):
        with pytest.raises(slipnav.DataError) as err:
            slipnav.read_cloud(path)
        done = run([cli, "segment", path, "-o", str(tmp_path / "m.json")])
        assert done.returncode != 0
        # the CLI prints "slipnav segment: <the library's message>"
        assert str(err.value) in done.stderr, (str(err.value), done.stderr)
        assert path in str(err.value)


def test_segmentation_of_a_generated_scene_meets_the_truth():
    pts, truth_label = slipnav.scenes.sample_lidar("ridge", seed=1)
    truth = slipnav.scenes.generated("ridge")["truth"]
    seg = slipnav.segment(pts, up="none")
    assert seg.point_surface.shape == (len(pts),)
    assert seg.points_world.shape == pts.shape
    found = seg.map.surfaces
    assert len(found) >= 2
    # Every large traversable truth surface has a segmented surface whose normal is within 1°.
    checked = 0
    for s in truth.surfaces:
        if not s.traversable or s.area_m2 < 2.0:
            continue
        best = min(math.degrees(math.acos(min(1.0, float(np.dot(s.normal, f.normal))))) for f in found)
        assert best < 1.0, best
        checked += 1
    assert checked >= 2
    # Points labelled with a surface lie on its plane.
    labels = seg.point_surface
    for sid, f in enumerate(found[:5]):
        on = seg.points_world[labels == sid].astype(float)
        dist = np.abs(on @ f.normal + f.offset_m)
        assert np.sqrt(np.mean(dist ** 2)) < 0.03


def test_segment_matches_the_cli(cli, tmp_path):
    cloud = os.path.join(SCENES_DIR, "two-ramp.pcd")
    out = tmp_path / "cli.json"
    done = run([cli, "segment", cloud, "-o", str(out)])
    assert done.returncode == 0, done.stderr
    cli_map = slipnav.load_terrain_map(str(out))
    seg = slipnav.segment(slipnav.read_cloud(cloud))
    assert seg.map.to_json() == cli_map.to_json()


def test_terrain_map_queries_and_files(tmp_path):
    low, high = square(0.0), square(0.5)
    high.boundary = [[1, 1, 0.5], [3, 1, 0.5], [3, 3, 0.5], [1, 3, 0.5]]
    m = slipnav.TerrainMap([low, high])
    assert m.surface_at(0.5, 0.5) == 0
    assert m.surface_at(2.0, 2.0) == 1  # the higher surface where both cover the point
    assert m.surface_at(2.5, 0.5) == -1
    assert m.height_at(2.0, 2.0) == pytest.approx(0.5)
    assert m.height_at(5.0, 5.0) is None
    ids = m.surfaces_at(np.array([[0.5, 0.5], [2.0, 2.0], [2.5, 0.5]]))
    assert ids.tolist() == [0, 1, -1]
    np.testing.assert_allclose(m.min_xy, [0, 0]) and np.testing.assert_allclose(m.max_xy, [3, 3])
    p = str(tmp_path / "m.json")
    m.save(p)
    back = slipnav.load_terrain_map(p)
    assert back.to_json() == m.to_json()
    assert pickle.loads(pickle.dumps(m)).to_json() == m.to_json()
    tile = m.crop([0.0, 0.0], [0.5, 0.5])
    assert len(tile.surfaces) == 1 and tile.surface_at(0.25, 0.25) == 0
    assert m.crop_json([0.0, 0.0], [0.5, 0.5]) == tile.to_json()  # the text a distributed tile carries
    with pytest.raises(ValueError, match="surface 0: normal must be a unit vector"):
        bad = square()
        bad.normal = [0, 0, 2]
        slipnav.TerrainMap([bad])
    with pytest.raises(slipnav.DataError):
        slipnav.load_terrain_map(str(tmp_path / "missing.json"))


def test_occupancy_file_round_trip(tmp_path):
    pts = np.array([[0.025, 0.025, 0.125], [1.025, 0.525, 0.275]])
    p = str(tmp_path / "o.bt")
    slipnav.write_occupancy_bt(p, pts, 0.05)
    back, res = slipnav.read_occupancy_bt(p)
    assert res == pytest.approx(0.05)
    assert back.shape == (2, 3)
    # cell centres of the cells holding the points
    np.testing.assert_allclose(np.sort(back, axis=0), np.sort(pts, axis=0), atol=1e-6)
