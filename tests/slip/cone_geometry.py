"""Helpers shared by the CVXOPT reference scripts (plain Python lists, no NumPy)."""


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def tangents(n):
    """Two unit vectors spanning the plane normal to the unit vector n."""
    a = [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]
    t1 = cross(n, a)
    s = sum(x * x for x in t1) ** 0.5
    t1 = [x / s for x in t1]
    return t1, cross(n, t1)


def smallest_feasible(feasible, lo, hi, steps, width=0.0):
    """Bisection for the smallest rho in [lo, hi] with feasible(rho) (monotone; hi feasible)."""
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if feasible(mid):
            hi = mid
        else:
            lo = mid
        if hi - lo < width:
            break
    return hi
