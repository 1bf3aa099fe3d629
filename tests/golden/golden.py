#!/usr/bin/env python3
"""The golden replay corpus: run the built gyrod on each frozen input and compare its
NDJSON output with the reviewed expected output (tests/golden/README.md).

  golden.py check GYROD [CASE...]     the ctest test: exit 0 if every case matches
  golden.py show  GYROD CASE          print a case's filtered output (what regen writes)

A case is a folder of tests/golden holding case.json, its gyrod.toml, its input and
expected.ndjson. scripts/regen-golden writes the inputs and expected outputs.
"""

import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# Fields whose value is not a property of the input: wall-clock times (started, ended,
# utc, since, uptime), ids made from them (id, measurement), the build's release. They
# are removed wherever they occur (any record, any depth) before comparing. Paths of this
# checkout in strings (the "source" of MEASUREMENT and SUMMARY, messages) are rewritten
# relative to tests/golden as "$GOLDEN/...". Nothing else is filtered: a new or missing
# field is a difference.
VOLATILE_FIELDS = frozenset({"id", "measurement", "started", "ended", "utc", "since", "uptime", "release"})
GOLDEN_MARK = "$GOLDEN"
SHOWN = 20  # differences printed per case

# Numbers are compared at a tolerance, not to the last digit: gyrod prints doubles with
# full precision, and another compiler, optimisation level or CPU (arm64 fuses a*b+c into
# one rounding) changes the last bits of a least-squares result. |actual - expected| must
# be at most ABS_TOL + REL_TOL * |expected|. REL_TOL 1e-6 is far above such rounding
# noise (~1e-12 relative after the fits' iterations) and far below any change a readout
# or fitter change makes (a readout change of 0.001 px is 6e-5 incr on a 0.17 incr mean,
# 1e-4 relative of a typical position). Integers and strings compare exactly.
REL_TOL = 1e-6
ABS_TOL = 1e-9


def filtered(value):
    """`value` without the volatile fields, paths relative to tests/golden."""
    if isinstance(value, dict):
        return {k: filtered(v) for k, v in value.items() if k not in VOLATILE_FIELDS}
    if isinstance(value, list):
        return [filtered(v) for v in value]
    if isinstance(value, str):
        return value.replace(HERE, GOLDEN_MARK)
    return value


def load_case(name):
    folder = os.path.join(HERE, name)
    with open(os.path.join(folder, "case.json"), encoding="utf-8") as f:
        case = json.load(f)
    case["name"] = name
    case["folder"] = folder
    return case


def case_names():
    names = []
    for entry in sorted(os.listdir(HERE)):
        if os.path.isfile(os.path.join(HERE, entry, "case.json")):
            names.append(entry)
    return names


def input_present(case):
    return os.path.exists(os.path.join(case["folder"], case["replay"]))


def write_config(case, directory):
    """The case's config file: its own gyrod.toml, or (with "config_from") another case's
    with the lines of "config_add" put at the top of their tables (e.g. the same input
    read through another scale mode)."""
    if "config_from" not in case:
        return os.path.join(case["folder"], "gyrod.toml")
    with open(os.path.join(HERE, case["config_from"], "gyrod.toml"), encoding="utf-8") as f:
        text = f.read()
    for table, lines in case.get("config_add", {}).items():
        header = "[%s]\n" % table
        if header not in text:
            text += header
        at = text.index(header) + len(header)
        text = text[:at] + "".join(line + "\n" for line in lines) + text[at:]
    path = os.path.join(directory, "gyrod.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def run_gyrod(gyrod, case):
    """gyrod's filtered records for `case`, one dict per NDJSON line."""
    with tempfile.TemporaryDirectory(prefix="gyrod-golden-") as work:  # its working directory
        replay = os.path.normpath(os.path.join(case["folder"], case["replay"]))
        args = [gyrod, "--config", write_config(case, work), "--replay", replay, "--speed", "max", "--stdout"]
        args += case.get("args", [])
        proc = subprocess.run(args, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=600,
                              check=False)
    if proc.returncode != case.get("exit", 0):
        raise RuntimeError("%s: gyrod exited %d (expected %d)\n  %s\n%s" %
                           (case["name"], proc.returncode, case.get("exit", 0), " ".join(args),
                            proc.stderr.decode(errors="replace")))
    records = []
    for number, line in enumerate(proc.stdout.decode().splitlines(), 1):
        try:
            records.append(filtered(json.loads(line)))
        except ValueError as e:
            raise RuntimeError("%s: line %d of gyrod's output is not JSON (%s): %s" %
                               (case["name"], number, e, line[:200])) from e
    return records


def dump(records):
    """The expected file's text: one record a line, keys in gyrod's order."""
    return "".join(json.dumps(r, separators=(",", ":")) + "\n" for r in records)


def differences(actual, expected, where, out):
    """Appends to `out` a line per difference."""
    number = (int, float)
    if isinstance(expected, bool) or isinstance(actual, bool):
        if actual is not expected:
            out.append("%s: %r, expected %r" % (where, actual, expected))
    elif isinstance(expected, int) and isinstance(actual, int):
        if actual != expected:
            out.append("%s: %d, expected %d" % (where, actual, expected))
    elif isinstance(expected, number) and isinstance(actual, number):
        if not (math.isfinite(actual) and abs(actual - expected) <= ABS_TOL + REL_TOL * abs(expected)):
            out.append("%s: %.17g, expected %.17g (difference %.3g)" % (where, actual, expected, actual - expected))
    elif isinstance(expected, dict) and isinstance(actual, dict):
        for key in expected:
            if key not in actual:
                out.append("%s: field %s missing" % (where, key))
            else:
                differences(actual[key], expected[key], where + "." + key, out)
        for key in actual:
            if key not in expected:
                out.append("%s: new field %s = %s" % (where, key, json.dumps(actual[key])[:80]))
    elif isinstance(expected, list) and isinstance(actual, list):
        if len(actual) != len(expected):
            out.append("%s: %d items, expected %d" % (where, len(actual), len(expected)))
        for i, (a, e) in enumerate(zip(actual, expected)):
            differences(a, e, "%s[%d]" % (where, i), out)
    elif actual != expected:
        out.append("%s: %s, expected %s" % (where, json.dumps(actual)[:80], json.dumps(expected)[:80]))


def record_name(record, index):
    label = record.get("class", "?")
    if "seq" in record:
        label += " seq %s" % record["seq"]
    return "line %d (%s)" % (index + 1, label)


def check_case(gyrod, case):
    """A list of differences between gyrod's output and the expected file (empty: a match)."""
    with open(os.path.join(case["folder"], "expected.ndjson"), encoding="utf-8") as f:
        expected = [json.loads(line) for line in f if line.strip()]
    actual = run_gyrod(gyrod, case)
    out = []
    for i, (a, e) in enumerate(zip(actual, expected)):
        differences(a, e, record_name(e, i), out)
    if len(actual) != len(expected):
        out.append("%d records, expected %d" % (len(actual), len(expected)))
    return out


def main(argv):
    if len(argv) < 3 or argv[1] not in ("check", "show"):
        sys.stderr.write(__doc__)
        return 2
    gyrod = os.path.abspath(argv[2])
    if argv[1] == "show":
        sys.stdout.write(dump(run_gyrod(gyrod, load_case(argv[3]))))
        return 0
    names = argv[3:] or case_names()
    failed = 0
    checked = 0
    for name in names:
        case = load_case(name)
        if not input_present(case):
            print("golden %s: skipped (no input %s; see its README)" % (name, case["replay"]))
            continue
        checked += 1
        try:
            problems = check_case(gyrod, case)
        except RuntimeError as e:
            problems = [str(e)]
        if problems:
            failed += 1
            print("golden %s: FAILED, gyrod's output differs from %s/expected.ndjson:" % (name, name))
            for p in problems[:SHOWN]:
                print("  " + p)
            if len(problems) > SHOWN:
                print("  ... %d differences in all" % len(problems))
            print("  If the change is intended: scripts/regen-golden, then review the diff like code.")
        else:
            print("golden %s: matches (%s)" % (name, case.get("description", "")))
    if checked == 0:
        print("golden: no case has its input")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
