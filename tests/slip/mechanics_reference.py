#!/usr/bin/python3
"""Independent check of the mechanics model's optimum with CVXOPT (Debian's python3-cvxopt).

For each case of mechanics_export: the smallest common fraction rho of the two surfaces' friction
cones for which pair resultants F1, F2 exist with
    F1 + F2 = -E,   d . (c1 x F1 + c2 x F2 + M) = 0,   |F_s - (n_s.F_s) n_s| <= rho mu_s n_s.F_s,
found by bisection on rho, each step a second-order-cone feasibility problem solved by CVXOPT.
Compares with the library's rho. Usage: mechanics_reference.py cases.json
"""
import json
import sys

from cvxopt import matrix, solvers

from cone_geometry import cross, smallest_feasible, tangents

solvers.options["show_progress"] = False


def feasible(case, rho):
    """rho is feasible iff min t subject to the equalities and |T F_s| <= rho mu_s n_s.F_s + t is <= 0.

    The slack t keeps the problem strictly feasible, so that the interior-point method is well posed
    right at the optimum (where the cones' feasible set shrinks to a point)."""
    # x = (F1, F2, t). Equalities: 3 force rows, 1 moment row.
    A = [[0.0] * 7 for _ in range(4)]
    b = [-case["E"][0], -case["E"][1], -case["E"][2], 0.0]
    for k in range(3):
        A[k][k] = 1.0
        A[k][3 + k] = 1.0
    d = case["d"]
    for s, off in ((case["c1"], 0), (case["c2"], 3)):  # d . (c x F) = F . (d x c)
        w = cross(d, s)
        for k in range(3):
            A[3][off + k] = w[k]
    b[3] = -sum(d[k] * case["M"][k] for k in range(3))
    Gq, hq = [], []
    for n, mu, off in ((case["n1"], case["mu1"], 0), (case["n2"], case["mu2"], 3)):
        t1, t2 = tangents(n)
        G = [[0.0] * 7 for _ in range(3)]
        for k in range(3):
            G[0][off + k] = -rho * mu * n[k]
            G[1][off + k] = -t1[k]
            G[2][off + k] = -t2[k]
        G[0][6] = -1.0
        Gq.append(matrix(G).T)
        hq.append(matrix([0.0, 0.0, 0.0]))
    c = matrix([0.0] * 6 + [1.0])
    Gl, hl = matrix([0.0] * 6 + [-1.0], (1, 7)), matrix([1.0])  # t >= -1: bounded below
    sol = solvers.socp(c, Gl=Gl, hl=hl, Gq=Gq, hq=hq, A=matrix(A).T, b=matrix(b))
    if sol["status"] != "optimal":
        raise RuntimeError(f"CVXOPT: {sol['status']} at rho = {rho}")
    return sol["x"][6] <= 0.0


def main():
    cases = json.load(open(sys.argv[1]))
    for case in cases:  # forces in units of the load (conditioning); rho is scale-free
        scale = sum(x * x for x in case["E"]) ** 0.5
        case["E"] = [x / scale for x in case["E"]]
        case["M"] = [x / scale for x in case["M"]]
    worst = 0.0
    for i, case in enumerate(cases):
        lo, hi = 0.0, max(4.0 * case["rho"], 1e-6)
        if not feasible(case, hi):
            print(f"case {i}: infeasible at rho = {hi} (the library says {case['rho']})")
            return 1
        hi = smallest_feasible(lambda rho: feasible(case, rho), lo, hi, 36)
        err = abs(hi - case["rho"]) / max(case["rho"], 1e-9)
        worst = max(worst, err)
        if err > 1e-5:  # CVXOPT's default tolerances: about 1e-7 on the slack
            print(f"case {i}: CVXOPT rho = {hi:.9f}, the library {case['rho']:.9f}")
            return 1
    print(f"{len(cases)} cases: worst |rho_CVXOPT - rho_slipnav| / rho = {worst:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
