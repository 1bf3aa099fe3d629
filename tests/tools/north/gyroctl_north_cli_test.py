#!/usr/bin/env python3
"""gyroctl north from the outside: the JSON contract and the paper's numbers
from docs/examples, partial input, and every bad input: non-zero exit, a message naming
the field on stderr, and never a number on stdout."""
import copy
import json
import os
import subprocess
import sys
import tempfile

GYROCTL, EXAMPLES = sys.argv[1], sys.argv[2]
TABLE3 = os.path.join(EXAMPLES, "north-table3.json")
AZIMUTH = os.path.join(EXAMPLES, "north-azimuth.json")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def run(*args):
    p = subprocess.run([GYROCTL, "north", *args], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def run_json(path, *args):
    rc, out, err = run(path, "--json", *args)
    check(rc == 0, f"{path}: exit {rc}: {err}")
    return json.loads(out) if rc == 0 else {}


def near(a, b, tol):
    return a is not None and abs(a - b) <= tol


work = tempfile.mkdtemp(prefix="gyroctl-north-")


def write(name, data):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(data if isinstance(data, str) else json.dumps(data))
    return path


# --- Table 3: the recomputed constants (errata 1) and s_W.
r = run_json(TABLE3)
for key in ("one_plus_kt_kk", "c_gon_per_incr", "c_star_gon_per_incr", "dwe0_gon_per_incr", "alpha_k_gon", "w_gon"):
    check(key in r and key + "_sigma" in r, f"--json has {key} and {key}_sigma")
    check(isinstance(r.get(key), float) and isinstance(r.get(key + "_sigma"), float), f"{key} is a number")
check(near(r.get("one_plus_kt_kk"), 1.082262, 5e-7), f"1 + kT/kK = 1.082262: {r.get('one_plus_kt_kk')}")
check(near(r.get("c_gon_per_incr"), 0.17909, 5e-6), f"C = 0.17909: {r.get('c_gon_per_incr')}")
check(near(r.get("c_star_gon_per_incr"), 0.19382, 5e-6), "C* = 0.19382")
check(near(r.get("one_plus_kt_kk_sigma"), 3e-5, 0.5e-5), "s_(kT/kK) ~ 3e-5")
check(near(r.get("c_gon_per_incr_sigma"), 1.3e-3, 0.05e-3), "s_C ~ 1.3e-3")
check(near(r.get("w_gon_sigma"), 1.42e-3, 0.005e-3), f"s_W ~ 1.42e-3: {r.get('w_gon_sigma')}")
check(0.0 <= r.get("w_gon", -1) < 400.0 and 0.0 <= r.get("alpha_k_gon", -1) < 400.0, "directions in [0, 400)")
budget = r.get("budget", {})
check(set(budget) >= {"z", "alpha_s", "u", "t_m", "w1", "w2", "w1k", "w2k", "alpha_s1", "alpha_s2", "u1", "u2"},
      f"budget names every input: {sorted(budget)}")
check(abs(sum(v * v for v in budget.values()) ** 0.5 - r.get("w_gon_sigma", 0)) < 1e-12, "budget adds up to s_W")
check(list(budget.values()) == sorted(budget.values(), reverse=True), "budget largest first")
mc = r.get("monte_carlo", {})
check(near(mc.get("w_gon_sigma"), r.get("w_gon_sigma", 0), 0.02 * r.get("w_gon_sigma", 1)), "Monte Carlo beside")
check(run_json(TABLE3) == r, "same seed, same output")
check(run_json(TABLE3, "--seed", "2").get("monte_carlo") != mc, "other seed, other Monte Carlo")
check("monte_carlo" not in run_json(TABLE3, "--mc-samples", "0"), "--mc-samples 0: no Monte Carlo")

# The paper's what-if: s_Z = s_aS = 1e-4 gon (with u's conservative 1e-3 incr) gives 2.4e-4.
conservative = json.load(open(TABLE3))
conservative["u"]["sigma"] = 1e-3
what_if = run_json(write("conservative.json", conservative), "--total-station-sigma", "1e-4", "--mc-samples", "0")
check(near(what_if.get("w_gon_sigma"), 2.4e-4, 0.05e-4), f"what-if 2.4e-4: {what_if.get('w_gon_sigma')}")

# The table a surveyor reads.
rc, table, err = run(TABLE3)
check(rc == 0 and err == "", f"table: exit {rc}: {err}")
for text in ("1.0822617", "0.17909", "0.19382", "1.42e-03", "Budget of s_W", "alpha_K"):
    check(text in table, f"table shows {text!r}")

# --- Known constants: the printed (48), (49) give s_W = 1.42e-3 (errata 2), and E, grid bearing.
a = run_json(AZIMUTH)
check(near(a.get("w_gon_sigma"), 1.42e-3, 0.005e-3), "printed constants: s_W = 1.42e-3")
check(near(a.get("azimuth_gon"), a.get("w_gon", 0) + a.get("e_gon", 0), 1e-9), "azimuth = W + E")
check(near(a.get("grid_bearing_gon"), a.get("azimuth_gon", 0) - 1.1023, 1e-9), "grid bearing = A - gamma")
for key in ("e_gon", "azimuth_gon", "grid_bearing_gon"):
    check(key + "_sigma" in a, f"{key}_sigma")

# --- Partial input: calibration only prints the constants and omits W.
base = json.load(open(TABLE3))
calibration = {k: v for k, v in base.items() if k not in ("t_m", "u", "alpha_s", "z")}
c = run_json(write("calibration.json", calibration))
check("w_gon" not in c and "alpha_k_gon" not in c and "budget" not in c, "calibration only: no W")
check(near(c.get("c_gon_per_incr"), 0.17909, 5e-6), "calibration only: C")
check(any("W omitted" in n for n in c.get("notes", [])), "calibration only: says W is omitted")

# --- Bad input: each a non-zero exit, the field named, nothing on stdout.
def mutated(change):
    data = copy.deepcopy(base)
    change(data)
    return data


def expect_rejected(name, data, *words):
    path = data if name is None else write(name, data)
    rc, out, err = run(path)
    check(rc != 0, f"{name}: accepted (exit 0)")
    check(out == "", f"{name}: printed on stdout: {out[:80]!r}")
    for w in words:
        check(w in err, f"{name}: {w!r} not in: {err.strip()}")
    rc, out, _ = run(path, "--json")
    check(rc != 0 and out == "", f"{name} --json: exit {rc}, stdout {out[:80]!r}")


expect_rejected("missing.json", mutated(lambda d: d.pop("w1k")), "w1k", "missing")
expect_rejected("missing-u2.json", mutated(lambda d: d.pop("u2")), "u2", "missing")
expect_rejected("negative-sigma.json", mutated(lambda d: d["t_m"].update(sigma=-4.2e-4)), "t_m", "negative")
expect_rejected("equal-u.json", mutated(lambda d: d["u2"].update(value=-0.44158)), "u1", "u2", "equal")
expect_rejected("nan.json", json.dumps(base).replace('"value": 0.58512', '"value": NaN'), "not valid JSON")
expect_rejected("nan-string.json", mutated(lambda d: d["u2"].update(value="NaN")), "u2.value", "number")
expect_rejected("inf.json", json.dumps(base).replace('"value": 0.58512', '"value": 1e999'), "1e999")
expect_rejected("swapped-frequencies.json",
                mutated(lambda d: d.update(w1=d["w1k"], w1k=d["w1"], w2=d["w2k"], w2k=d["w2"])),
                "kT/kK", "< 0", "w1k")
expect_rejected("unknown-key.json", mutated(lambda d: d.update(w1K={"value": 1, "sigma": 0})), "w1K", "w1k")
expect_rejected("wrong-type.json", mutated(lambda d: d.update(w2=9.63363625)), "w2", "object")
expect_rejected("wrong-scale-sign.json", mutated(lambda d: d.update(scale_sign="plus")), "scale_sign")
expect_rejected("no-scale-sign.json", mutated(lambda d: d.pop("scale_sign")), "scale_sign", "missing")
expect_rejected("ambiguous.json", mutated(lambda d: d.update(one_plus_kt_kk={"value": 1.08122, "sigma": 3e-5})),
                "ambiguous", "one_plus_kt_kk")
expect_rejected("empty.json", "", "not valid JSON")
expect_rejected(None, os.path.join(work, "does-not-exist.json"), "does-not-exist.json", "No such file")
expect_rejected(None, work, "directory")

rc, out, err = run()
check(rc != 0 and "FILE" in err, "no FILE: usage error")
p = subprocess.run([GYROCTL, "north", "-", "--json", "--mc-samples", "0"], input=open(TABLE3).read(),
                   capture_output=True, text=True, timeout=60)
check(p.returncode == 0 and near(json.loads(p.stdout or "{}").get("c_gon_per_incr"), 0.17909, 5e-6), "- reads stdin")
big = write("big.json", "{" + " " * (1 << 21) + "}")
rc, out, err = run(big)
check(rc != 0 and out == "" and "larger than 1 MiB" in err, f"a huge file is refused: {err}")
rc, out, err = run("--help")
check(rc == 0 and "north-table3.json" in out, "--help teaches with the example")

if failures:
    print(f"{len(failures)} failures", file=sys.stderr)
    sys.exit(1)
print("gyroctl north CLI: ok")
