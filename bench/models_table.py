"""The three slip models side by side, from one run: the paper's index, the mechanics model and the
contact-set margin (`--model paper|mechanics|contact-set`), with the tip-over margin of every state.

- Validation against MuJoCo: `slip_validation` (46 runs); its summary's onset-within-1° and
  missed-warning counts for the paper (sum, δ rules), the mechanics model and the contact-set margin.
- Planning on the shipped scenes: `slipnav benchmark --model M` (RRTConnect, --runs runs of 1 s on
  each of its three embedded scenes, seed 1), read back with OMPL's ompl_benchmark_statistics:
  success (solved and the dense re-check passed), mean simplified length, mean time, the smallest
  Isg and tip-over margin along the paths.
- Costmap states/s: the two-ramp scene at 0.05 m × 16 headings on one thread (Python's Evaluator).
- Evaluations/s: slip_bench's four-wheel front case (hoisted for the paper's and the mechanics
  model; the contact-set margin solved cold, as the planner solves it), when the bench preset is built.

    cmake --workflow --preset release && python3 bench/models_table.py [--runs 5] [--out models-out]

Takes about 10 minutes on the 2-core VM (the validation 2–3, the contact-set benchmark and
costmap most of the rest).
"""

import argparse
import json
import os
import re
import sqlite3
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BUILD = os.path.join(ROOT, "build", "release")
sys.path.insert(0, os.path.join(BUILD, "python"))

import slipnav  # noqa: E402

MODELS = [("paper", "sum_rules"), ("mechanics", "mechanics"), ("contact-set", "contact_set")]


def run(cmd, **kw):
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {done.returncode}\n{done.stderr[-2000:]}")
    return done.stdout


def validation(out):
    run([os.path.join(BUILD, "slip_validation"), "--out", out])
    text = open(os.path.join(out, "summary.md")).read()
    rows = {}
    # The targets table: | variant | onset within 1 deg | missed warnings | runs missed |
    for line in text.splitlines():
        m = re.match(r"\|\s*(\w+)\s*\|\s*(\d+) of (\d+)[^|]*\|\s*(\d+)\s*\|", line)
        if m and m.group(1) not in rows:
            rows[m.group(1)] = (int(m.group(2)), int(m.group(3)), int(m.group(4)))
    return rows


def planning(model, runs, out):
    logs = os.path.join(out, "bench-" + model)
    # In the output folder: OMPL's benchmark leaves its console logs in the working directory.
    run([os.path.join(BUILD, "slipnav"), "benchmark", "--model", model, "--planners", "RRTConnect", "--runs",
         str(runs), "--time", "1", "--seed", "1", "-o", os.path.abspath(logs)], cwd=out)
    db = os.path.join(out, "bench-" + model + ".db")
    if os.path.exists(db):
        os.remove(db)
    files = sorted(os.path.join(logs, f) for f in os.listdir(logs) if f.endswith(".log"))
    run(["ompl_benchmark_statistics", *files, "-d", db])
    con = sqlite3.connect(db)
    rows = con.execute(
        "SELECT experiments.name, AVG(solved * `recheck_passed`), "
        "AVG(CASE WHEN solved THEN `simplified_solution_length` END), AVG(time), "
        "MIN(CASE WHEN `min_isg` >= 0 THEN `min_isg` END), MIN(CASE WHEN `min_tip_margin` >= 0 THEN `min_tip_margin` END) "
        "FROM runs JOIN experiments ON runs.experimentid = experiments.id GROUP BY experiments.name").fetchall()
    return {name.replace("slipnav ", ""): r for name, *r in rows}


def costmap_rate(model):
    scene = os.path.join(ROOT, "maps", "data", "scenes", "two-ramp.pcd")
    seg = slipnav.segment(slipnav.read_cloud(scene))
    ev = slipnav.Evaluator(seg.map, model=model, occupancy=seg.occupancy,
                           occupancy_resolution_m=seg.occupancy_resolution_m)
    t = time.perf_counter()
    cm = ev.costmap(0.05, 16, threads=1)
    dt = time.perf_counter() - t
    return sum(cm.verdicts.values()) / dt


def evaluations():
    bench = os.path.join(ROOT, "build", "bench", "bench", "slip_bench")
    if not os.path.exists(bench):
        return {}
    names = {"paper": "BM_Hoisted/front", "mechanics": "BM_HoistedMechanics/front",
             "contact-set": "BM_ContactMargin/front"}
    out = json.loads(run([bench, "--benchmark_filter=^(" + "|".join(names.values()) + ")$",
                          "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"]))
    rate = {}
    for b in out["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        for model, name in names.items():
            if b["run_name"] == name:
                ns = b["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
                rate[model] = 1e9 / ns
    return rate


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--out", default="models-out")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    val = validation(os.path.join(args.out, "validation"))
    rates = evaluations()
    print("| model | validation: onset within 1° | missed warnings | scene: success, length, time, "
          "smallest Isg, smallest tip-over margin | costmap states/s | evaluations/s |")
    print("|---|---|---|---|---|---|")
    for model, variant in MODELS:
        v = val.get(variant)
        plans = planning(model, args.runs, args.out)
        cells = "; ".join(
            f"{scene}: {100 * ok:.0f} %, {length:.2f} m, {t:.3f} s, {isg:.3f}, {tip:.3f}"
            if length is not None else f"{scene}: {100 * ok:.0f} %"
            for scene, (ok, length, t, isg, tip) in sorted(plans.items()))
        rate = rates.get(model)
        print(f"| {model} | {v[0]} of {v[1]} | {v[2]} | {cells} | {costmap_rate(model):,.0f} | "
              f"{'' if rate is None else f'{rate:,.0f}'} |" if v else f"| {model} | ? | ? | {cells} | | |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
