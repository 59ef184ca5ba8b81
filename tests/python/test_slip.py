"""The slip index and the contact-set margin from Python, against closed forms and `slipnav score`."""

import json
import math

import numpy as np
import pytest

import slipnav
from conftest import run


def inclination(roll, pitch):
    return np.arccos(np.cos(roll) * np.cos(pitch))


def test_single_plane_closed_form():
    # I4 of docs/slip-model.md: four wheels on one plane, the robot on it: Isg = max(0, 1 - tan θ / μs).
    rng = np.random.default_rng(4)
    n = 2000
    roll = np.radians(rng.uniform(-25, 25, n))
    pitch = np.radians(rng.uniform(-25, 25, n))
    mu = rng.uniform(0.4, 1.0, n)
    theta = inclination(roll, pitch)
    config = {"s1_roll_rad": roll, "s1_pitch_rad": pitch, "s1_mu_s": mu, "s2_roll_rad": roll,
              "s2_pitch_rad": pitch, "s2_mu_s": mu, "robot_roll_rad": roll, "robot_pitch_rad": pitch}
    out = slipnav.score(config, combine="load")  # the load-weighted combination has no blind line (I12)
    keep = theta > np.radians(1.5)  # the level-plane rules are not the single-plane rule
    ok = out["status"] == slipnav.SLIP_STATUSES.index("ok")
    assert ok[keep].all()
    expected = np.maximum(0.0, 1.0 - np.tan(theta) / mu)
    np.testing.assert_allclose(out["Isg"][keep], expected[keep], atol=1e-9)
    np.testing.assert_allclose(out["Is1"][keep], expected[keep], atol=1e-9)
    assert out["beyond_limit"][keep].tolist() == (np.tan(theta) > mu)[keep].tolist()


def random_configs(rng, n):
    cases = ["front", "lateral", "rear", "left"]
    configs = []
    for i in range(n):
        configs.append({
            "case": cases[i % 4],
            "s1": {"roll_deg": rng.uniform(-15, 15), "pitch_deg": rng.uniform(-15, 15), "mu_s": rng.uniform(0.4, 1.0)},
            "s2": {"roll_deg": rng.uniform(-20, 20), "pitch_deg": rng.uniform(-20, 20), "mu_s": rng.uniform(0.4, 1.0)},
            "robot_pose": {"roll_deg": rng.uniform(-10, 10), "pitch_deg": rng.uniform(-10, 10)},
            "arm": {"theta1_deg": rng.uniform(-90, 90), "d2": rng.uniform(-300, -250)},
            "ee": {"Fs": rng.uniform(0, 20), "surface": 1 + i % 2},
        })
    return configs


def test_score_matches_the_command_line(cli, tmp_path):
    # The same configurations through the JSON exchange format (degrees, mm) and through arrays (SI).
    rng = np.random.default_rng(9)
    configs = random_configs(rng, 200)
    path = tmp_path / "configs.jsonl"
    path.write_text("".join(json.dumps(c) + "\n" for c in configs))
    done = run([cli, "score", "--batch", str(path)])
    assert done.returncode in (0, 1), done.stderr
    results = [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
    assert len(results) == len(configs)
    for case in ["front", "lateral", "rear", "left"]:
        idx = [i for i, c in enumerate(configs) if c["case"] == case]
        cols = {
            "s1_roll_rad": [math.radians(configs[i]["s1"]["roll_deg"]) for i in idx],
            "s1_pitch_rad": [math.radians(configs[i]["s1"]["pitch_deg"]) for i in idx],
            "s1_mu_s": [configs[i]["s1"]["mu_s"] for i in idx],
            "s2_roll_rad": [math.radians(configs[i]["s2"]["roll_deg"]) for i in idx],
            "s2_pitch_rad": [math.radians(configs[i]["s2"]["pitch_deg"]) for i in idx],
            "s2_mu_s": [configs[i]["s2"]["mu_s"] for i in idx],
            "robot_roll_rad": [math.radians(configs[i]["robot_pose"]["roll_deg"]) for i in idx],
            "robot_pitch_rad": [math.radians(configs[i]["robot_pose"]["pitch_deg"]) for i in idx],
            "arm_theta1_rad": [math.radians(configs[i]["arm"]["theta1_deg"]) for i in idx],
            "arm_d2_m": [configs[i]["arm"]["d2"] / 1000.0 for i in idx],
            "ee_force_N": [configs[i]["ee"]["Fs"] for i in idx],
            "ee_surface": [configs[i]["ee"]["surface"] for i in idx],
        }
        out = slipnav.score(cols, contact_case=case)
        for j, i in enumerate(idx):
            r = results[i]
            assert slipnav.SLIP_STATUSES[out["status"][j]] == r["status"], (case, i)
            for key in ("Is1", "Is2", "Isg"):
                if r[key] is None:
                    assert math.isnan(out[key][j])
                else:
                    # the JSON carries the degrees and millimetres of the exchange format
                    assert out[key][j] == pytest.approx(r[key], abs=1e-9), (case, i, key)


def test_batch_scores_are_the_same_on_any_number_of_threads(cli, tmp_path):
    """`slipnav score --batch` in blocks on threads, and score() over arrays on threads: the output
    of one thread, line for line and bit for bit, with the invalid lines reported in their order."""
    rng = np.random.default_rng(4)
    configs = random_configs(rng, 9000)  # more than two blocks of lines
    lines = [json.dumps(c) for c in configs]
    for k in (17, 4100, 8999):
        lines[k] = '{"case": "front", "s1": {"roll_deg": "steep"}}'  # invalid: named in stderr
    lines.insert(50, "")  # blank lines are skipped, and counted
    path = tmp_path / "configs.jsonl"
    path.write_text("\n".join(lines) + "\n")
    one = run([cli, "score", "--batch", "--threads", "1", str(path)])
    assert one.returncode == 2 and one.stdout.count("\n") == 9000
    assert ":18: invalid configuration" in one.stderr and ":4102: invalid configuration" in one.stderr
    for threads in ("2", "3", "0"):
        many = run([cli, "score", "--batch", "--threads", threads, str(path)])
        assert (many.returncode, many.stdout, many.stderr) == (one.returncode, one.stdout, one.stderr), threads
    cols = {"s1_roll_rad": rng.uniform(-0.6, 0.6, 5000), "s1_pitch_rad": rng.uniform(-0.6, 0.6, 5000),
            "s2_roll_rad": rng.uniform(-0.6, 0.6, 5000), "s2_pitch_rad": rng.uniform(-0.6, 0.6, 5000)}
    single = slipnav.score(cols, threads=1)
    for threads in (2, 0):
        multi = slipnav.score(cols, threads=threads)
        for key, value in single.items():
            assert value.tobytes() == multi[key].tobytes(), (threads, key)


def test_score_errors_name_the_key():
    with pytest.raises(ValueError, match="unknown key 's1_rol_rad'"):
        slipnav.score({"s1_rol_rad": 0.1})
    with pytest.raises(ValueError, match="s2_pitch_rad: length 3 differs from s1_roll_rad's 2"):
        slipnav.score({"s1_roll_rad": [0.1, 0.2], "s2_pitch_rad": [0.1, 0.2, 0.3]})
    with pytest.raises(ValueError, match="contact_case: unknown value 'diagonal'"):
        slipnav.score({}, contact_case="diagonal")
    # A configuration outside the model's limits is a status, not an exception.
    out = slipnav.score({"s1_mu_s": [-1.0, 0.5]})
    assert slipnav.SLIP_STATUSES[out["status"][0]] == "invalid_input"
    assert math.isnan(out["Isg"][0])


def test_contact_margin_single_plane():
    # Four contacts on one plane under the weight alone need tan θ / μs of every cone (G1).
    theta = math.radians(12.0)
    n = np.array([0.0, -math.sin(theta), math.cos(theta)])
    t1 = np.array([1.0, 0.0, 0.0])
    t2 = np.cross(n, t1)
    points = np.array([0.2 * a * t1 + 0.2 * b * t2 for a in (-1, 1) for b in (-1, 1)])
    out = slipnav.contact_margin(points, np.tile(n, (4, 1)), 0.6, force_N=[0.0, 0.0, -255.1])
    assert out["status"] == "ok"
    assert out["rho"] == pytest.approx(math.tan(theta) / 0.6, abs=1e-7)
    assert out["margin"] == pytest.approx(1.0 - math.tan(theta) / 0.6, abs=1e-7)
    # the forces balance the weight
    np.testing.assert_allclose(out["forces_N"].sum(axis=0), [0.0, 0.0, 255.1], atol=1e-6)
    with pytest.raises(ValueError, match="normals: one per point"):
        slipnav.contact_margin(points, np.tile(n, (3, 1)), 0.6, force_N=[0.0, 0.0, -1.0])


def test_robot_yaml_round_trip(tmp_path):
    r = slipnav.Robot()
    r.weight_N = 300.0
    p = tmp_path / "robot.yaml"
    p.write_text(r.to_yaml())
    back = slipnav.load_robot(str(p))
    assert back.weight_N == 300.0 and back.track_m == r.track_m
    with pytest.raises(slipnav.DataError, match="nope.yaml"):
        slipnav.load_robot(str(tmp_path / "nope.yaml"))
