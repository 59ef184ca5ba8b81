"""Start-up of the command-line tool: wall time of fresh processes, from the shell's point of view.

Each command runs --runs times (default 21) in a new process, alternating with the others; the
median and the fastest are printed, beside /bin/true (the floor of a process start on the machine)
in the same run. `score -` scores one configuration from stdin (tests/data/spec_example1.json), as
a script calling the tool does; `plan --help` loads the commands module, `segment --help` the segment module. With
--cloud FILE, `segment FILE --up auto` of that cloud is timed too (a cold process: reading,
levelling, segmenting, writing the terrain map).

    python3 bench/startup.py [--tool build/release/slipnav] [--cloud ../shared/realdata/ouster128_campus_road/000002.pcd]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def time_once(argv, stdin_text, cwd):
    start = time.perf_counter()
    done = subprocess.run(argv, input=stdin_text, text=True, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, cwd=cwd)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)}: exit {done.returncode}: {done.stderr.strip()}")
    return elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", default=os.path.join(ROOT, "build", "release", "slipnav"))
    parser.add_argument("--runs", type=int, default=21)
    parser.add_argument("--cloud", help="also time `segment CLOUD --up auto` (5 runs)")
    args = parser.parse_args()
    with open(os.path.join(ROOT, "tests", "data", "spec_example1.json")) as f:
        config = f.read()
    cases = [
        ("/bin/true", ["/bin/true"], None),
        ("slipnav --help", [args.tool, "--help"], None),
        ("slipnav score --help", [args.tool, "score", "--help"], None),
        ("slipnav score - (one configuration)", [args.tool, "score", "-"], config),
        ("slipnav margin --help", [args.tool, "margin", "--help"], None),
        ("slipnav plan --help", [args.tool, "plan", "--help"], None),
        ("slipnav segment --help", [args.tool, "segment", "--help"], None),
    ]
    with tempfile.TemporaryDirectory() as work:
        if args.cloud:
            cases.append((f"slipnav segment {os.path.basename(args.cloud)} --up auto",
                          [args.tool, "segment", os.path.abspath(args.cloud), "--up", "auto", "-o",
                           os.path.join(work, "t.json")], None))
        times = {name: [] for name, _, _ in cases}
        for run in range(args.runs):
            for name, argv, stdin_text in cases:
                if name.startswith("slipnav segment ") and "--help" not in name and run >= 5:
                    continue
                times[name].append(time_once(argv, stdin_text, work))
    print(f"{'command':44s} {'median ms':>10s} {'fastest ms':>11s} {'runs':>5s}")
    for name, _, _ in cases:
        t = times[name]
        print(f"{name:44s} {1e3 * statistics.median(t):10.1f} {1e3 * min(t):11.1f} {len(t):5d}")


if __name__ == "__main__":
    main()
