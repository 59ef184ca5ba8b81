#!/usr/bin/python3
"""Independent check of the general contact-set margin with CVXOPT (Debian's python3-cvxopt).

For each case of contact_margin_export: the smallest common fraction rho of the contacts' friction
cones for which contact forces f_i exist with
    sum f_i = -F,   sum p_i x f_i = -M,   |f_i - (n_i.f_i) n_i| <= rho mu_i n_i.f_i,   n_i.f_i <= cap,
(frictionless contacts: f_i = a_i n_i, 0 <= a_i <= cap), found by bisection on rho, each step a
second-order-cone feasibility problem written here from the physics and solved by CVXOPT; or no
such forces at rho_max. Compares with the library. Usage: contact_margin_reference.py cases.json
"""
import json
import sys

from cvxopt import matrix, solvers

from cone_geometry import cross, smallest_feasible, tangents

solvers.options["show_progress"] = False
solvers.options["abstol"] = 1e-9
solvers.options["reltol"] = 1e-9
solvers.options["feastol"] = 1e-9


def slack(case, rho, cap):
    """min t over forces with every cone and bound relaxed by t (t >= -1); rho is feasible iff t <= 0."""
    cs = case["contacts"]
    offs, nx = [], 0
    for c in cs:
        offs.append(nx)
        nx += 3 if c["mu"] > 0 else 1
    nv = nx + 1  # the slack t is the last variable
    A = [[0.0] * nv for _ in range(6)]
    b = [-x for x in case["F"]] + [-x for x in case["M"]]
    for c, o in zip(cs, offs):
        p, n = c["p"], c["n"]
        if c["mu"] > 0:
            for k in range(3):
                e = [0.0, 0.0, 0.0]
                e[k] = 1.0
                A[k][o + k] = 1.0
                m = cross(p, e)
                for r in range(3):
                    A[3 + r][o + k] = m[r]
        else:
            m = cross(p, n)
            for r in range(3):
                A[r][o] = n[r]
                A[3 + r][o] = m[r]
    Gl, hl, Gq, hq = [], [], [], []
    for c, o in zip(cs, offs):
        n = c["n"]
        if c["mu"] > 0:
            t1, t2 = tangents(n)
            G = [[0.0] * nv for _ in range(3)]
            for k in range(3):  # (mu (n.f + t), T f / rho) in the second-order cone
                G[0][o + k] = -c["mu"] * n[k]
                G[1][o + k] = -t1[k] / rho
                G[2][o + k] = -t2[k] / rho
            G[0][nx] = -c["mu"]
            Gq.append(matrix(G).T)
            hq.append(matrix([0.0, 0.0, 0.0]))
            row = [0.0] * nv  # n.f - t <= cap
            for k in range(3):
                row[o + k] = n[k]
            row[nx] = -1.0
            Gl.append(row)
            hl.append(cap)
        else:
            row = [0.0] * nv  # -(a + t) <= 0
            row[o], row[nx] = -1.0, -1.0
            Gl.append(row)
            hl.append(0.0)
            row = [0.0] * nv  # a - t <= cap
            row[o], row[nx] = 1.0, -1.0
            Gl.append(row)
            hl.append(cap)
    row = [0.0] * nv  # t >= -1
    row[nx] = -1.0
    Gl.append(row)
    hl.append(1.0)
    c = matrix([0.0] * nx + [1.0])
    kw = dict(Gl=matrix(Gl).T, hl=matrix(hl), A=matrix(A).T, b=matrix(b))
    if Gq:
        kw.update(Gq=Gq, hq=hq)
    try:
        sol = solvers.socp(c, **kw)
    except ValueError:  # rank-deficient equalities: the load cannot be balanced by these contacts
        return None
    if sol["status"] == "primal infeasible":
        return None
    if sol["status"] not in ("optimal", "unknown") or sol["x"] is None:
        raise RuntimeError(f"CVXOPT: {sol['status']} at rho = {rho}")
    return sol["x"][nx]


def main():
    data = json.load(open(sys.argv[1]))
    cap_factor, rho_max = data["normal_cap"], data["rho_max"]
    worst, counts, warm_polished = 0.0, {"ok": 0, "no_equilibrium": 0}, 0
    for i, case in enumerate(data["cases"]):
        # Units of the load (conditioning), moments about the contacts' centroid, lengths over their spread.
        cs = case["contacts"]
        cen = [sum(c["p"][k] for c in cs) / len(cs) for k in range(3)]
        L = max(sum((c["p"][k] - cen[k]) ** 2 for k in range(3)) ** 0.5 for c in cs) or 1.0
        if L < 1e-9:
            L = 1.0
        F = case["F"]
        Mc = [case["M"][k] - cross(cen, F)[k] for k in range(3)]
        Fn = sum(x * x for x in F) ** 0.5
        Mn = sum(x * x for x in Mc) ** 0.5
        scale = Fn + Mn / L
        case["F"] = [x / scale for x in F]
        case["M"] = [x / (scale * L) for x in Mc]
        for c in cs:
            c["p"] = [(c["p"][k] - cen[k]) / L for k in range(3)]
        cap = cap_factor * max(Fn, Mn / L) / scale

        def feasible(rho):
            t = slack(case, rho, cap)
            return t is not None and t <= 0.0

        counts[case["status"]] = counts.get(case["status"], 0) + 1
        if not feasible(rho_max):
            if case["status"] != "no_equilibrium":
                print(f"case {i}: CVXOPT finds no equilibrium, the library says {case['status']} rho = {case['rho']}")
                return 1
            continue
        if case["status"] != "ok":
            t = slack(case, rho_max, cap)
            if t is not None and t > -1e-7:  # at the edge of feasibility: either verdict
                continue
            print(f"case {i}: CVXOPT finds forces at rho_max (slack {t}), the library says {case['status']}")
            return 1
        hi = smallest_feasible(feasible, 0.0, rho_max, 60, 1e-9)
        # the cold solve and the one started from a neighbour's optimum
        for key in ("rho", "rho_warm"):
            if key == "rho_warm" and case["status_warm"] != case["status"]:
                print(f"case {i}: started from a neighbour, the library says {case['status_warm']}")
                return 1
            err = abs(hi - case[key]) / max(case[key], 1e-3)
            worst = max(worst, err)
            if err > 1e-5:
                print(f"case {i}: CVXOPT rho = {hi:.9f}, the library's {key} {case[key]:.9f}")
                return 1
        warm_polished += case["polished_warm"]
    print(f"{counts}: worst |rho_CVXOPT - rho_slipnav| / max(rho, 1e-3) = {worst:.2e} (cold and from a "
          f"neighbour; {warm_polished} of {counts['ok']} from a neighbour by the polish alone)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
