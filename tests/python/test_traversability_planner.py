"""Poses, costmaps and planning from Python, against closed forms and the CLI's files."""

import json
import math
import os

import numpy as np
import pytest

import slipnav
from conftest import run, same_files


def test_pose_on_a_ramp_is_the_single_plane_index():
    slope = math.radians(12.0)
    ramp = slipnav.scenes.ramp(slope, 4.0, 0.6)
    ev = slipnav.Evaluator(ramp)
    # On the ramp's face, heading up it, all four wheels on one plane: I4 of docs/slip-model.md.
    xs = np.linspace(0.8, 3.2, 7)
    out = ev.evaluate_many(xs, 0.0, 0.0)
    assert all(slipnav.REJECTIONS[r] == "valid" for r in out["rejection"])
    np.testing.assert_allclose(out["isg"], 1.0 - math.tan(slope) / 0.6, atol=1e-9)
    np.testing.assert_allclose(np.abs(out["pitch_rad"]), slope, atol=1e-9)
    for x, isg in zip(xs, out["isg"]):
        v = ev.evaluate(x, 0.0, 0.0)
        assert v.valid and v.isg == isg and v.single_surface
    far = ev.evaluate(100.0, 0.0, 0.0)
    assert not far.valid and far.rejection == "off_map" and far.isg == 0.0




def test_every_model_on_a_ramp_and_the_tip_over_margin():
    # One plane: the paper's, the mechanics and the contact-set margin all give I4, and the
    # tip-over margin is the force angle over its level value (front axle critical on the level,
    # the rear axle heading up: (atan(x_r'/z_g) − φ) / atan(x_f'/z_g), x' from the CoG of eq 4).
    slope = math.radians(12.0)
    ramp = slipnav.scenes.ramp(slope, 4.0, 0.6)
    zg = 0.1 * -0.2825 + 0.180
    xg = 0.005 + 0.035
    level = math.atan((0.209 - xg) / zg)
    expected_tip = min(math.atan((0.191 + xg) / zg) - slope, math.atan((0.209 - xg) / zg) + slope) / level
    for model in ["paper", "mechanics", "contact-set"]:
        ev = slipnav.Evaluator(ramp, model=model)
        out = ev.evaluate_many(np.linspace(1.0, 3.0, 5), 0.0, 0.0)
        assert all(slipnav.REJECTIONS[r] == "valid" for r in out["rejection"]), model
        np.testing.assert_allclose(out["isg"], 1.0 - math.tan(slope) / 0.6, atol=1e-7, err_msg=model)
        np.testing.assert_allclose(out["tip_margin"], expected_tip, atol=1e-9, err_msg=model)
        assert (out["bound"] == 0).all()  # slip is nearer its threshold than tipping
        v = ev.evaluate(2.0, 0.0, 0.0)
        assert (v.contact_set_margin is not None) == (model == "contact-set")
        assert v.bound == "slip" and abs(v.tip_margin - expected_tip) < 1e-9
    with pytest.raises(ValueError, match="model 'rules': use paper, mechanics or contact-set"):
        slipnav.Evaluator(ramp, model="rules")


def test_costmap_files_equal_the_cli(cli, tmp_path, segmented):
    map_path, bt = segmented
    out_cli = tmp_path / "cli"
    done = run([cli, "costmap", "--map", map_path, "--octomap", bt, "--resolution", "0.1", "--headings", "4",
                "--threads", "3", "-o", str(out_cli)])
    assert done.returncode == 0, done.stderr
    occ, res = slipnav.read_occupancy_bt(bt)
    ev = slipnav.Evaluator(slipnav.load_terrain_map(map_path), occupancy=occ, occupancy_resolution_m=res)
    cm = ev.costmap(0.1, 4, threads=1)  # the files of 3 threads (the CLI's) and of one: the same bytes
    assert cm.isg.shape == (4, cm.height, cm.width) and cm.worst.shape == (cm.height, cm.width)
    np.testing.assert_array_equal(np.nanmin(cm.isg, axis=0), cm.worst)
    out_py = tmp_path / "py"
    slipnav.write_costmap_files(cm, 0.2, str(out_py))
    names, differ = same_files(out_cli, out_py)
    assert "layers.f32" in names and "worst.pgm" in names and not differ
    # the CLI's count of accepted states
    assert f"accepted {cm.verdicts['valid']};" in done.stdout
    assert cm.verdicts["collision"] > 0  # the occupied space is used


def test_windows_and_tiles_give_the_whole_costmap(segmented):
    map_path, bt = segmented
    whole_map = slipnav.load_terrain_map(map_path)
    occ, res = slipnav.read_occupancy_bt(bt)
    ev = slipnav.Evaluator(whole_map, occupancy=occ, occupancy_resolution_m=res)
    whole = ev.costmap(0.1, 4)
    grid = slipnav.costmap_grid(whole_map, 0.1)
    assert (grid.width, grid.height) == (whole.width, whole.height)
    reach = ev.reach_xy_m
    assert reach > math.hypot(0.209, 0.199)  # at least the wheels
    total = dict.fromkeys(slipnav.REJECTIONS, 0)
    for row0 in range(0, grid.height, 17):
        for col0 in range(0, grid.width, 23):
            rows, cols = min(17, grid.height - row0), min(23, grid.width - col0)
            lo = np.array([grid.origin_xy[0] + col0 * 0.1, grid.origin_xy[1] + row0 * 0.1]) - reach - 0.1
            hi = np.array([grid.origin_xy[0] + (col0 + cols) * 0.1, grid.origin_xy[1] + (row0 + rows) * 0.1]) + reach + 0.1
            tile = whole_map.crop(lo, hi)
            assert len(tile.surfaces) <= len(whole_map.surfaces)
            keep = np.all((occ[:, :2] >= lo - 2 * res) & (occ[:, :2] <= hi + 2 * res), axis=1)
            tev = slipnav.Evaluator(tile, occupancy=occ[keep], occupancy_resolution_m=res,
                                    map_bounds=(whole_map.min_xy, whole_map.max_xy))
            part = tev.costmap_window(4, grid, row0, col0, rows, cols)
            np.testing.assert_array_equal(part.isg, whole.isg[:, row0:row0 + rows, col0:col0 + cols])
            np.testing.assert_array_equal(part.worst, whole.worst[row0:row0 + rows, col0:col0 + cols])
            for k, v in part.verdicts.items():
                total[k] += v
    assert total == whole.verdicts
    with pytest.raises(ValueError, match="window outside the grid"):
        ev.costmap_window(4, grid, 0, 0, grid.height + 1, 1)


def test_a_costmap_updated_where_the_map_changed_is_the_new_maps(tmp_path):
    """The two-ramp scene's costmap, then its smallest ramp's friction drops to 0.25: updating the
    cells within the robot's reach of that ramp gives the new map's costmap, bit for bit."""
    before = slipnav.scenes.two_ramp()
    doc = json.loads(before.to_json())
    ramps = [k for k, s in enumerate(doc["surfaces"]) if s["traversable"] and s["normal"][2] < math.cos(0.05)]
    extent = lambda k: np.ptp(np.array(doc["surfaces"][k]["boundary_m"])[:, :2], axis=0).prod()
    k = min(ramps, key=extent)
    doc["surfaces"][k]["mu_s"] = 0.25
    (tmp_path / "wet.json").write_text(json.dumps(doc))
    after = slipnav.load_terrain_map(str(tmp_path / "wet.json"))
    cm = slipnav.Evaluator(before).costmap(0.1, 8)
    full = slipnav.Evaluator(after).costmap(0.1, 8)
    assert cm.verdicts != full.verdicts
    xy = np.array(doc["surfaces"][k]["boundary_m"])[:, :2]
    row0, col0, rows, cols = slipnav.Evaluator(after).update_costmap(cm, xy.min(axis=0), xy.max(axis=0), threads=2)
    assert 0 < rows * cols < cm.width * cm.height
    np.testing.assert_array_equal(cm.isg, full.isg)
    np.testing.assert_array_equal(cm.worst, full.worst)
    np.testing.assert_array_equal(cm.rejection, full.rejection)
    assert cm.verdicts == full.verdicts
    assert slipnav.REJECTIONS[int(cm.rejection[0][cm.rejection[0] < 255][0])] in cm.verdicts
    made = slipnav.Costmap(full.origin_xy, full.resolution_m, full.isg, full.worst)
    assert made.rejection is None
    with pytest.raises(ValueError, match="no per-state rejections"):
        slipnav.Evaluator(after).update_costmap(made, xy.min(axis=0), xy.max(axis=0))


def test_plan_over_the_two_ramp_scene(cli, tmp_path):
    scene = slipnav.scenes.two_ramp()
    ev = slipnav.Evaluator(scene)
    start, goal = (-2.0, -1.5, 0.0), (5.0, -1.5, 0.0)
    r = slipnav.plan(ev, start, goal, planner="RRTConnect", time_s=2.0, seed=3)
    assert r["status"] == "found", r["message"]
    # on the analytic scene, whose edges are exact, the simplified path passes the re-check
    assert r["simplified"] is True
    path = r["path"]
    assert path.shape[1] == 3 and len(path) == len(r["isg"]) > 2
    np.testing.assert_allclose(path[0], start, atol=1e-9)
    assert math.hypot(path[-1][0] - goal[0], path[-1][1] - goal[1]) <= 0.05 + 1e-9
    # every state of the path is valid when evaluated again, with the Isg reported
    again = ev.evaluate_many(path[:, 0], path[:, 1], path[:, 2])
    assert (again["rejection"] == 0).all()
    np.testing.assert_array_equal(again["isg"], r["isg"])
    assert r["min_isg"] == pytest.approx(r["isg"].min()) and r["min_isg"] >= 0.2
    steps = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))
    assert r["length_m"] == pytest.approx(steps.sum(), rel=1e-6)
    raw = slipnav.plan(ev, start, goal, time_s=2.0, seed=3, simplify=False)
    assert raw["status"] == "found" and raw["simplified"] is False
    bad = slipnav.plan(ev, (100.0, 0.0, 0.0), goal, time_s=0.1)
    assert bad["status"] == "start_invalid"
    unknown = slipnav.plan(ev, start, goal, planner="Nope", time_s=0.1)
    assert unknown["status"] == "bad_request" and "Nope" in unknown["message"]
