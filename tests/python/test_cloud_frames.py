"""Clouds in other frames and units than the map's: georeferenced coordinates (UTM: x ~ 5e5 m,
y ~ 5e6 m, where a float keeps 6 cm at best) and millimetres. A shipped scene moved there in double
precision must give the terrain map of the original: the reader's shift and scale, done in double
before the points become float, bring back the original floats (but for coordinates within a
nanometre of zero, which a double holds to 1e-9 m next to 5e6 m), and hence the same map to the
last digits."""

import json
import os

import numpy as np
import pytest

import slipnav
from conftest import SCENES_DIR, run

UTM = np.array([512000.0, 5403000.0, 0.0])  # a round kilometre: what --origin auto subtracts


def same_map(a, b, tol=1e-6):
    """Two terrain-map JSON documents with the same structure and numbers within `tol`."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same_map(a[k], b[k], tol) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same_map(x, y, tol) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return abs(a - b) <= tol
    return a == b


def write_text(path, points):
    np.savetxt(path, points, fmt="%.17g")  # every double exactly
    return str(path)


def segment(cli, cloud, out, *options):
    done = run([cli, "segment", cloud, "-o", str(out), *options])
    assert done.returncode == 0, done.stderr
    with open(out) as f:
        return json.load(f), done.stderr


def scene_points():
    return slipnav.read_cloud(os.path.join(SCENES_DIR, "two-ramp.pcd")).astype(np.float64)


def test_utm_cloud_gives_the_original_map(cli, tmp_path):
    p = scene_points()
    original, _ = segment(cli, write_text(tmp_path / "local.xyz", p), tmp_path / "local.json")
    utm = write_text(tmp_path / "utm.xyz", p + UTM)
    shifted, err = segment(cli, utm, tmp_path / "utm.json")
    assert "origin 512000.000,5403000.000,0.000 m subtracted" in err
    # The map keeps its frame's origin (format version 2); a map without one stays version 1.
    assert original["format"] == "slipnav-terrain/1" and "frame_origin_m" not in original
    assert shifted.pop("format") == "slipnav-terrain/2" and shifted.pop("frame_origin_m") == UTM.tolist()
    original.pop("format")
    assert same_map(shifted, original) and len(shifted["surfaces"]) == len(original["surfaces"]) >= 5
    # The OctoMap beside it says its frame in a header comment, which OctoMap's reader skips: its
    # cells are those of the unshifted cloud's.
    with open(tmp_path / "utm.bt", "rb") as f:
        header = f.read(400)
    assert header.startswith(b"# Octomap OcTree binary file\n# slipnav frame_origin_m 512000 5403000 0\n")
    with open(tmp_path / "local.bt", "rb") as f:
        assert b"frame_origin_m" not in f.read(400)
    cells_utm, res_utm = slipnav.read_occupancy_bt(str(tmp_path / "utm.bt"))
    cells_local, res_local = slipnav.read_occupancy_bt(str(tmp_path / "local.bt"))
    assert res_utm == res_local and len(cells_local) > 10
    np.testing.assert_array_equal(cells_utm, cells_local)
    # A given origin, with the height too.
    high = write_text(tmp_path / "high.xyz", p + UTM + [0.0, 0.0, 312.0])
    given, err = segment(cli, high, tmp_path / "high.json", "--origin", "512000,5403000,312")
    assert "origin 512000.000,5403000.000,312.000 m subtracted" in err
    assert given.pop("frame_origin_m") == [512000.0, 5403000.0, 312.0]
    given.pop("format")
    assert same_map(given, original)
    # Without the shift the reader refuses, and says what to do.
    done = run([cli, "segment", utm, "--origin", "none", "-o", str(tmp_path / "none.json")])
    assert done.returncode == 1
    assert "utm.xyz" in done.stderr and "absurd coordinate" in done.stderr and "--origin" in done.stderr


def test_utm_cloud_in_python(tmp_path):
    p = scene_points()
    utm = write_text(tmp_path / "utm.xyz", p + UTM)
    points, report = slipnav.read_cloud(utm, return_report=True)
    np.testing.assert_array_equal(report["origin_m"], UTM)
    np.testing.assert_allclose(points, p.astype(np.float32), rtol=0, atol=1e-9)
    kept, report = slipnav.read_cloud(utm, return_report=True, origin=(512000.0, 5403000.0, 0.0))
    np.testing.assert_array_equal(kept, points)


def test_millimetre_cloud_with_units(cli, tmp_path):
    p = scene_points()
    original, _ = segment(cli, write_text(tmp_path / "m.xyz", p), tmp_path / "m.json")
    mm = write_text(tmp_path / "mm.xyz", p * 1000.0)
    in_mm, _ = segment(cli, mm, tmp_path / "mm.json", "--units", "mm")
    assert same_map(in_mm, original)
    in_scale, _ = segment(cli, mm, tmp_path / "scale.json", "--scale", "0.001")
    assert same_map(in_scale, original)
    np.testing.assert_allclose(slipnav.read_cloud(mm, metres_per_unit=0.001), p.astype(np.float32), rtol=0, atol=1e-9)


def test_cloud_outside_the_crop_box_says_its_extent_and_units(cli, tmp_path):
    # The scene 20 m away, in millimetres: every coordinate beyond the default crop box (10 km).
    mm = write_text(tmp_path / "far_mm.xyz", (scene_points() + [20.0, 20.0, 0.0]) * 1000.0)
    done = run([cli, "segment", mm, "--origin", "none", "-o", str(tmp_path / "x.json")])
    assert done.returncode == 1
    err = done.stderr
    assert "far_mm.xyz" in err and "crop box x -10000 .. 10000" in err and "spans" in err
    assert "--units mm" in err


def test_no_surface_says_the_extent_and_spacing(cli, tmp_path):
    rng = np.random.default_rng(3)
    sparse = write_text(tmp_path / "sparse.xyz", rng.uniform(-5.0, 5.0, size=(40, 3)))
    done = run([cli, "segment", sparse, "-o", str(tmp_path / "s.json")])
    assert done.returncode == 1
    assert "sparse.xyz" in done.stderr and "no planar surface found" in done.stderr
    assert "40 points about" in done.stderr


def test_outputs_say_their_frame(cli, tmp_path):
    """The costmap's layers and map_server YAML, and the plan, of a georeferenced cloud carry the
    shift from the recording's frame; the map file reads back with it."""
    utm = write_text(tmp_path / "utm.xyz", scene_points() + UTM)
    done = run([cli, "costmap", "--cloud", utm, "--resolution", "0.2", "--headings", "4", "-o", str(tmp_path / "cm")])
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "cm" / "layers.json") as f:
        assert json.load(f)["frame_origin_m"] == UTM.tolist()
    with open(tmp_path / "cm" / "worst.yaml") as f:
        assert "frame_origin_m = [512000, 5403000, 0]" in f.read()
    done = run([cli, "plan", "--cloud", utm, "--start", "-2,-1.5,0", "--goal", "5.06,-1.5,0", "--seed", "1",
                "--time", "20", "-o", str(tmp_path / "plan")])
    assert done.returncode == 0, done.stdout + done.stderr
    with open(tmp_path / "plan.json") as f:
        assert json.load(f)["frame_origin_m"] == UTM.tolist()
    segment(cli, utm, tmp_path / "utm.json")
    back = slipnav.load_terrain_map(str(tmp_path / "utm.json"))
    np.testing.assert_array_equal(back.frame_origin_m, UTM)
    ev = slipnav.Evaluator(back)
    np.testing.assert_array_equal(ev.costmap(0.2, 4).frame_origin_m, UTM)
    # frame_origin_m belongs to version 2 only
    with open(tmp_path / "utm.json") as f:
        doc = json.load(f)
    doc["format"] = "slipnav-terrain/1"
    with open(tmp_path / "v1.json", "w") as f:
        json.dump(doc, f)
    with pytest.raises(slipnav.DataError, match="frame_origin_m: needs format slipnav-terrain/2"):
        slipnav.load_terrain_map(str(tmp_path / "v1.json"))


def test_a_bag_without_tf_placed_by_transform(cli, tmp_path):
    """The scene as a sensor mounted upside down and turned 90° sees it (x, y, z → y, x, -z: exact
    in float), in a ROS 2 bag without /tf: --transform with the sensor's pose gives the scene's map."""
    from test_ros2_bags import POINTCLOUD2, pointcloud2, write_db3
    p = scene_points()
    original, _ = segment(cli, write_text(tmp_path / "local.xyz", p), tmp_path / "local.json")
    in_sensor = np.stack([p[:, 1], p[:, 0], -p[:, 2]], axis=1).astype(np.float32)
    bag = write_db3(tmp_path / "mounted.db3", [("/points", POINTCLOUD2, 10**9, pointcloud2(in_sensor, 1.0))], 4)
    placed, _ = segment(cli, bag, tmp_path / "placed.json", "--topic", "/points", "--transform", "0,0,0,180,0,90")
    assert same_map(placed, original)
    as_recorded, _ = segment(cli, bag, tmp_path / "recorded.json", "--topic", "/points")
    assert not same_map(as_recorded, original, tol=0.01)
    done = run([cli, "segment", bag, "--topic", "/points", "--transform", "0,0,0,180", "-o", str(tmp_path / "x.json")])
    assert done.returncode == 1 and "--transform '0,0,0,180': expected x,y,z,roll_deg,pitch_deg,yaw_deg" in done.stderr
