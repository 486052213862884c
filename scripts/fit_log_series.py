#!/usr/bin/env python3
"""Fits the polynomial of src/surface/vecmath.rs's logarithm: with s = f / (2 + f) and z = s^2,
ln(1 + f) = 2 atanh(s) = 2 s + s R(z), R(z) = sum_k 2/(2k+1) z^k; the fit is the polynomial
z (c_1 + c_2 z + ... + c_n z^(n-1)) of least largest error |R - P| over 0 <= z <= z_max,
z_max = ((sqrt 2 - 1) / (sqrt 2 + 1))^2 (the mantissa in [sqrt(1/2), sqrt(2))), by Remez's
exchange in 50-digit arithmetic (mpmath). Prints the coefficients as Rust f64 literals, the
fit's error and the error of the coefficients rounded to double precision.
    python3 scripts/fit_log_series.py [N]    (N terms, default 7)
"""
import sys

import mpmath as mp

mp.mp.dps = 50
TERMS = int(sys.argv[1]) if len(sys.argv) > 1 else 7
Z_MAX = ((mp.sqrt(2) - 1) / (mp.sqrt(2) + 1)) ** 2


def r(z):
    """R(z) = (2 atanh(s) - 2 s) / s, s = sqrt(z)."""
    if z == 0:
        return mp.mpf(0)
    s = mp.sqrt(z)
    return (2 * mp.atanh(s) - 2 * s) / s


def p(c, z):
    return z * mp.polyval(list(reversed(c)), z)


def error(c, z):
    return r(z) - p(c, z)


def solve(points):
    """Coefficients and levelled error E with R(x_i) - P(x_i) = (-1)^i E."""
    n = len(points) - 1
    a = mp.matrix(n + 1, n + 1)
    b = mp.matrix(n + 1, 1)
    for i, x in enumerate(points):
        for k in range(n):
            a[i, k] = x ** (k + 1)
        a[i, n] = (-1) ** i
        b[i] = r(x)
    sol = mp.lu_solve(a, b)
    return [sol[k] for k in range(n)], sol[n]


def extrema(c, grid=4000):
    """The alternating extrema of the error: the grid's local maxima of |error|, each moved
    to the nearby root of the error's derivative."""
    zs = [Z_MAX * mp.mpf(i) / grid for i in range(1, grid + 1)]
    es = [error(c, z) for z in zs]
    found = []
    for i, (z, e) in enumerate(zip(zs, es)):
        left = es[i - 1] if i > 0 else mp.mpf(0)
        right = es[i + 1] if i + 1 < len(es) else None
        if abs(e) >= abs(left) and (right is None or abs(e) >= abs(right)):
            if right is not None:
                lo, hi = zs[i - 1] if i > 0 else z / 2, zs[i + 1]
                z = mp.findroot(lambda t: mp.diff(lambda u: error(c, u), t), z, solver="secant")
                z = min(max(z, lo), hi)
            found.append(z)
    # Keep one extremum per sign run, the largest.
    runs = []
    for z in found:
        e = error(c, z)
        if runs and mp.sign(e) == mp.sign(error(c, runs[-1])):
            if abs(e) > abs(error(c, runs[-1])):
                runs[-1] = z
        else:
            runs.append(z)
    return runs


def main():
    n = TERMS
    # Chebyshev extrema of (0, Z_MAX] as the first reference.
    points = [Z_MAX * (1 - mp.cos(mp.pi * (i + 1) / (n + 1))) / 2 for i in range(n + 1)]
    points[-1] = Z_MAX
    for _ in range(30):
        c, level = solve(points)
        ext = extrema(c)
        if len(ext) < n + 1:
            raise SystemExit(f"found {len(ext)} alternating extrema, need {n + 1}")
        ext = sorted(ext, key=lambda z: -abs(error(c, z)))[: n + 1] if len(ext) > n + 1 else ext
        points = sorted(ext)
        worst = max(abs(error(c, z)) for z in points)
        if worst - abs(level) < mp.mpf(10) ** -6 * abs(level):
            break
    rounded = [float(x) for x in c]
    zs = [Z_MAX * mp.mpf(i) / 20000 for i in range(20001)]
    fit = max(abs(error(c, z)) for z in zs)
    in_double = max(abs(error([mp.mpf(x) for x in rounded], z)) for z in zs)
    print(f"// {n} terms on 0 <= z <= {mp.nstr(Z_MAX, 8)}: |R - P| <= {mp.nstr(fit, 3)} "
          f"(coefficients rounded to f64: {mp.nstr(in_double, 3)})")
    for x in rounded:
        print(f"    {x!r},")


if __name__ == "__main__":
    main()
