#!/usr/bin/env python3
"""Independent reference for gyrod's oscillation fitter.

Runs the C++ helper `fit_scipy_export`, which simulates reference series and fits them
with the C++ batch fit and the incremental fitter, then fits the same series with SciPy's
least_squares (Debian's python3-scipy) from the simulation's true parameters, minimising
the same objective: model (40) with drift and overtone as the C++ fit chose, Huber's
loss with the C++ fit's threshold over the samples it did not reject, and the priors as
pseudo-observations. Prints parameter by parameter the difference in units of the C++
sigma and fails if any exceeds the tolerance (0.01 sigma).

  validate-fit-scipy.py --helper build/release/tests/core/fit/fit_scipy_export [--tolerance 0.01]

Exit status: 0 agreement, 1 disagreement, 2 usage or helper failure, 77 SciPy missing.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from scipy.optimize import least_squares
except ImportError as exc:  # pragma: no cover - depends on the machine
    print(f"validate-fit-scipy: {exc}: install python3-numpy and python3-scipy (scripts/install-deps)")
    sys.exit(77)


def model_and_jacobian(names, x, t):
    """u(t) = b + d t + e^{lam t}(a1 cos wt + a2 sin wt) + e^{lam2 t}(c1 cos w2 t + c2 sin w2 t)."""
    p = dict(zip(names, x))
    u = np.full_like(t, p["b"])
    jac = np.zeros((t.size, len(names)))
    col = {n: i for i, n in enumerate(names)}
    jac[:, col["b"]] = 1.0
    if "d" in p:
        u += p["d"] * t
        jac[:, col["d"]] = t
    for c, s, lam, w in (("a1", "a2", "lam", "w"), ("c1", "c2", "lam2", "w2")):
        if c not in p:
            continue
        e = np.exp(p[lam] * t)
        cw = np.cos(p[w] * t)
        sw = np.sin(p[w] * t)
        term = e * (p[c] * cw + p[s] * sw)
        u += term
        jac[:, col[c]] = e * cw
        jac[:, col[s]] = e * sw
        jac[:, col[lam]] = t * term
        jac[:, col[w]] = t * e * (p[s] * cw - p[c] * sw)
    return u, jac


def amplitude_phase(names, x, cov):
    """A, phi of the main term (a1 = A cos phi, a2 = -A sin phi) with propagated sigma."""
    i, j = names.index("a1"), names.index("a2")
    a1, a2 = x[i], x[j]
    amp = math.hypot(a1, a2)
    phi = math.atan2(-a2, a1) % (2 * math.pi)
    ga = np.zeros(len(names))
    gp = np.zeros(len(names))
    ga[i], ga[j] = a1 / amp, a2 / amp
    gp[i], gp[j] = a2 / amp**2, -a1 / amp**2
    return (amp, math.sqrt(ga @ cov @ ga)), (phi, math.sqrt(gp @ cov @ gp))


def scipy_fit(case):
    names = case["names"]
    used = np.array(case["used"], dtype=bool)
    t = np.array(case["t"])[used]
    u = np.array(case["u"])[used]
    s_prior = case["prior_noise_sigma"]
    priors = [(names.index(p["name"]), p["mean"], p["sigma"]) for p in case["priors"]]

    def residuals(x):
        f, _ = model_and_jacobian(names, x, t)
        r = list(f - u)
        r += [s_prior * (x[k] - mean) / sigma for k, mean, sigma in priors]
        return np.array(r)

    def jacobian(x):
        _, j = model_and_jacobian(names, x, t)
        rows = [j]
        for k, _, sigma in priors:
            row = np.zeros((1, len(names)))
            row[0, k] = s_prior / sigma
            rows.append(row)
        return np.vstack(rows)

    threshold = case["huber_threshold"]
    loss = "huber" if threshold > 0 else "linear"
    fit = least_squares(residuals, np.array(case["truth"]), jac=jacobian, method="trf", loss=loss,
                        f_scale=threshold if threshold > 0 else 1.0, x_scale="jac",
                        ftol=1e-15, xtol=1e-15, gtol=1e-15, max_nfev=500)
    x = fit.x
    # Covariance as documented for the C++ fit: (J^T W J / s^2 + P)^-1, W the Huber
    # weights, s^2 = sum w r^2 / (n - p).
    f, j = model_and_jacobian(names, x, t)
    r = u - f
    w = np.ones_like(r) if threshold <= 0 else np.minimum(1.0, threshold / np.maximum(np.abs(r), 1e-300))
    s2 = np.sum(w * r * r) / (r.size - len(names))
    info = (j.T * w) @ j / s2
    for k, _, sigma in priors:
        info[k, k] += 1.0 / sigma**2
    return x, np.linalg.inv(info), fit


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--helper", required=True, help="path of the fit_scipy_export executable")
    ap.add_argument("--tolerance", type=float, default=0.01, help="largest |C++ - SciPy| in C++ sigmas")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "fit.json")
        done = subprocess.run([args.helper, path], check=False)
        if done.returncode != 0:
            print(f"validate-fit-scipy: {args.helper} failed with status {done.returncode}")
            return 2
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)

    worst = 0.0
    print(f"SciPy {__import__('scipy').__version__} least_squares (trf) vs gyrod; differences in units of the "
          f"C++ batch sigma; tolerance {args.tolerance} sigma")
    for case in doc["cases"]:
        names = case["names"]
        x_cpp = np.array(case["x"])
        cov_cpp = np.array(case["covariance"])
        x_py, cov_py, fit = scipy_fit(case)
        sig_cpp = np.sqrt(np.diag(cov_cpp))
        sig_py = np.sqrt(np.diag(cov_py))
        print(f"\n== {case['name']} ({int(np.sum(case['used']))} samples used, SciPy: {fit.nfev} evaluations, "
              f"status {fit.status}) ==")
        print(f"  {'param':6} {'C++ batch':>18} {'SciPy':>18} {'diff/sigma':>11} {'sigma C++':>11} "
              f"{'sigma ratio':>11}")
        for k, n in enumerate(names):
            d = (x_cpp[k] - x_py[k]) / sig_cpp[k]
            worst = max(worst, abs(d))
            print(f"  {n:6} {x_cpp[k]:18.10g} {x_py[k]:18.10g} {d:11.2e} {sig_cpp[k]:11.3e} "
                  f"{sig_cpp[k] / sig_py[k]:11.6f}")
        (amp, s_amp), (phi, s_phi) = amplitude_phase(names, x_py, cov_py)
        batch = case["batch"]
        for label, value, sigma in (("A", amp, s_amp), ("phi", phi, s_phi)):
            d = (batch[label]["value"] - value) / batch[label]["sigma"]
            worst = max(worst, abs(d))
            print(f"  {label:6} {batch[label]['value']:18.10g} {value:18.10g} {d:11.2e} {batch[label]['sigma']:11.3e} "
                  f"{batch[label]['sigma'] / sigma:11.6f}")
        inc = case["incremental"]
        for label in ("b", "w"):
            k = names.index(label)
            d = (inc[label]["value"] - x_py[k]) / sig_cpp[k]
            worst = max(worst, abs(d))
            print(f"  {label + ' (incremental summary)':30} {inc[label]['value']:18.10g} vs SciPy: {d:.2e} sigma")
    ok = worst <= args.tolerance
    print(f"\nlargest difference {worst:.2e} sigma: {'agree' if ok else 'DISAGREE'} (tolerance {args.tolerance})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
