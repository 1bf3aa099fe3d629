#!/usr/bin/env python3
"""gyroctl end to end: the real gyroctl against the shipped gyrod on the built-in
simulated gyro, over gyrod's real socket in a private directory.

Covers status, start/stop, watch --lines, results, annotate (notes appended, never
replaced), reading (refused outside tracking), export (read back by gyroctl north),
record, calibrate-scale on the recorded frame, and the error paths: gyrod not running
(exit 1, the socket path and the fix named), bad arguments (exit 2, a --help hint),
gyroctl north on a missing file (exit 2, the path named).

usage: gyroctl_cli_test.py GYROCTL GYROD
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

GYROCTL, GYROD = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def gyroctl(*args, timeout=60, env=None):
    p = subprocess.run([GYROCTL, *args], capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


tmp = tempfile.mkdtemp(prefix="gyroctl-test.")
sock = os.path.join(tmp, "run", "gyrod.sock")
state = os.path.join(tmp, "state")
daemon = None
try:
    # --- Without gyrod: exit 1, the path and the fix in the message.
    rc, out, err = gyroctl("status", "--socket", sock)
    check(rc == 1, f"status without gyrod: exit {rc}")
    check(sock in err and "is gyrod running" in err and "--socket" in err, f"status without gyrod: {err!r}")
    check(out == "", f"status without gyrod printed on stdout: {out!r}")
    env = dict(os.environ, GYROD_SOCKET=sock)
    rc, _, err = gyroctl("results", env=env)
    check(rc == 1 and sock in err, f"$GYROD_SOCKET not used: exit {rc}: {err!r}")
    # A path that exists but where nothing listens.
    os.makedirs(os.path.dirname(sock), mode=0o750)
    os.chmod(os.path.dirname(sock), 0o750)  # gyrod refuses a socket directory others can enter
    open(sock, "w").close()
    rc, _, err = gyroctl("status", "--socket", sock)
    check(rc == 1 and sock in err, f"status on a plain file: exit {rc}: {err!r}")
    os.remove(sock)

    # --- Bad arguments: exit 2 and the subcommand's --help named.
    for args, words in [
        (["status", "--bogus"], ["--bogus", "gyroctl status --help"]),
        (["start"], ["KIND", "gyroctl start --help"]),
        (["start", "spinning"], ["spinning", "gyroctl start --help"]),
        (["start", "gyro", "--alpha-s", "401"], ["alpha-s", "gyroctl start --help"]),
        (["stop", "--w1k", "0.013"], ["w1k-sigma", "gyroctl stop --help"]),
        (["watch", "--count", "0"], ["count", "gyroctl watch --help"]),
        ([], ["subcommand", "gyroctl --help"]),
        (["frobnicate"], ["frobnicate", "gyroctl --help"]),
    ]:
        rc, out, err = gyroctl(*args, "--socket", sock) if args else gyroctl()
        check(rc == 2, f"gyroctl {' '.join(args)}: exit {rc}, not 2")
        for w in words:
            check(w in err, f"gyroctl {' '.join(args)}: {w!r} not in {err!r}")

    # --- north on a missing file: exit 2, the path named.
    missing = os.path.join(tmp, "no-such-set.json")
    rc, out, err = gyroctl("north", missing)
    check(rc == 2 and missing in err and out == "", f"north missing file: exit {rc}: {err!r}")

    # --- Every subcommand's --help teaches: an example line for each.
    for sub in ["status", "watch", "start", "stop", "results", "export", "record", "calibrate-scale", "annotate",
                "reading", "evaluate"]:
        rc, out, _ = gyroctl(sub, "--help")
        check(rc == 0 and "Examples:" in out and f"gyroctl {sub}" in out, f"{sub} --help has no examples")

    # --- gyrod on the simulator, socket and journal in the private directory. No
    # measurement starts by itself: gyroctl starts and stops them.
    config = os.path.join(tmp, "gyrod.toml")
    with open(config, "w") as f:
        f.write(f'[socket]\npath = "{sock}"\n[journal]\ndirectory = "{state}"\nfsync_interval_s = 0.2\n'
                '[source]\nuri = "sim"\n[sim]\nspeed = 20\n[measurement]\nautostart = false\n'
                '[site]\nlatitude_deg = 50.92\n')
    daemon = subprocess.Popen([GYROD, "--config", config], stdout=subprocess.DEVNULL,
                              stderr=open(os.path.join(tmp, "gyrod.err"), "w"))
    deadline = time.monotonic() + 20
    while not os.path.exists(sock) and time.monotonic() < deadline and daemon.poll() is None:
        time.sleep(0.05)
    if not os.path.exists(sock):
        print(open(os.path.join(tmp, "gyrod.err")).read(), file=sys.stderr)
        raise SystemExit("gyrod did not create its socket")

    # --- status: the table and the record.
    rc, out, err = gyroctl("status", "--socket", sock)
    check(rc == 0, f"status: exit {rc}: {err}")
    check(sock in out and "sim" in out and "idle" in out, f"status text: {out!r}")
    rc, out, err = gyroctl("status", "--json", "--socket", sock)
    status = json.loads(out) if rc == 0 else {}
    check(status.get("class") == "STATUS" and status.get("state") == "idle" and "tag" not in status,
          f"status --json: {out!r}")

    # --- stop without a measurement: gyrod refuses, exit 1, its reason shown.
    rc, _, err = gyroctl("stop", "--socket", sock)
    check(rc == 1 and "gyroctl stop: gyrod:" in err, f"stop while idle: exit {rc}: {err!r}")

    # --- start: a gyro measurement with its reading; a second start is refused.
    rc, out, err = gyroctl("start", "gyro", "--alpha-s", "307.2", "--note", "setting 1", "--json", "--socket", sock)
    check(rc == 0, f"start: exit {rc}: {err}")
    started = json.loads(out) if rc == 0 else {}
    mid = started.get("id", "")
    check(started.get("class") == "MEASUREMENT" and started.get("kind") == "gyro" and mid,
          f"start --json: {out!r}")
    rc, _, err = gyroctl("start", "tape-zero", "--socket", sock)
    check(rc == 1 and mid in err, f"second start: exit {rc}: {err!r}")

    # --- watch --lines: one line per update, t growing, the position and state on each.
    rc, out, err = gyroctl("watch", "--lines", "--decimate", "25", "--count", "4", "--socket", sock, timeout=30)
    lines = [l for l in out.splitlines() if l.strip()]
    check(rc == 0, f"watch --lines: exit {rc}: {err}")
    check(len(lines) == 4, f"watch --lines --count 4: {len(lines)} lines: {out!r}")
    check("\x1b" not in out, "watch --lines wrote terminal escapes")
    ts = []
    for l in lines:
        check(l.startswith("t ") and "position" in l and "incr" in l, f"watch line: {l!r}")
        try:
            ts.append(float(l.split()[1]))
        except (IndexError, ValueError):
            check(False, f"watch line without t: {l!r}")
    check(ts == sorted(ts) and len(set(ts)) == len(ts), f"watch t not increasing: {ts}")

    # --- record: 10 frames of the running measurement, into gyrod's state directory.
    rc, out, err = gyroctl("record", "check", "--frames", "10", "--socket", sock, timeout=30)
    check(rc == 0, f"record: exit {rc}: {err}")
    recording = os.path.join(state, "recordings", "check.gyrodrec")
    check(recording in out and os.path.getsize(recording) > 10 * 640 * 480 if os.path.exists(recording) else False,
          f"record: no {recording}: {out!r}")
    rc, _, err = gyroctl("record", "check", "--frames", "10", "--socket", sock, timeout=30)
    check(rc != 0 and "check.gyrodrec" in err, f"record over an existing file: exit {rc}: {err!r}")

    # --- calibrate-scale on the recorded frame: the simulator's scale (320 px, 15.625 px/incr).
    if os.path.exists(recording):
        rc, out, err = gyroctl("calibrate-scale", recording, "--json")
        check(rc == 0, f"calibrate-scale: exit {rc}: {err}")
        proposal = json.loads(out) if rc == 0 else {}
        scale = proposal.get("scale", proposal)
        check(abs(scale.get("zero_px", 0) - 320.0) < 0.5, f"calibrate-scale zero_px: {out[:300]!r}")
        check(abs(scale.get("px_per_incr", 0) - 15.625) < 0.05, f"calibrate-scale px_per_incr: {out[:300]!r}")
        rc, out, err = gyroctl("calibrate-scale", recording)
        check(rc == 0 and "[scale]" in out and "zero_px" in out, f"calibrate-scale text: {out[:300]!r}")
    rc, _, err = gyroctl("calibrate-scale", os.path.join(tmp, "nothing.png"))
    check(rc == 2 and "nothing.png" in err, f"calibrate-scale on a missing image: exit {rc}: {err!r}")

    # --- Wait for a mean (the sim's pace depends on the machine's load), then stop.
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline:
        rc, out, _ = gyroctl("status", "--json", "--socket", sock)
        if rc == 0 and "mean" in json.loads(out):
            break
        time.sleep(0.5)
    check("mean" in json.loads(out or "{}"), f"no mean within 180 s: {out!r}")

    # --- stop: the SUMMARY, with the metadata added at the end.
    rc, out, err = gyroctl("stop", "--z", "42.3456", "--json", "--socket", sock)
    check(rc == 0, f"stop: exit {rc}: {err}")
    summary = json.loads(out) if rc == 0 else {}
    check(summary.get("class") == "SUMMARY" and summary.get("id") == mid, f"stop --json: {out!r}")
    check(summary.get("frames", 0) > 0, f"stop: no frames: {out!r}")

    # --- results: the measurement, in the table and as JSON.
    rc, out, err = gyroctl("results", "--socket", sock)
    check(rc == 0 and mid in out and "setting 1" in out, f"results: exit {rc}: {out!r} {err}")
    rc, out, err = gyroctl("results", "--json", "--socket", sock)
    results = json.loads(out) if rc == 0 else []
    results = results.get("results", []) if isinstance(results, dict) else results
    ours = [r for r in results if r.get("id") == mid]
    check(len(ours) == 1 and ours[0].get("alpha_s") == 307.2 and ours[0].get("z") == 42.3456,
          f"results --json: {out[:400]!r}")

    # --- annotate: a note is appended with gyrod's time; the start note stays.
    rc, out, err = gyroctl("annotate", mid, "--note", "checked", "--json", "--socket", sock)
    annotated = json.loads(out) if rc == 0 else {}
    check(rc == 0 and annotated.get("event") == "annotated", f"annotate: exit {rc}: {out!r} {err}")
    notes = annotated.get("notes", [])
    check([n.get("text") for n in notes] == ["setting 1", "checked"] and all(n.get("utc") for n in notes),
          f"annotate notes: {notes}")
    check(annotated.get("note") == "setting 1; checked", f"annotate note: {annotated.get('note')!r}")
    rc, _, err = gyroctl("annotate", mid, "--socket", sock)
    check(rc == 2 and "nothing to add" in err, f"annotate without metadata: exit {rc}: {err!r}")
    rc, _, err = gyroctl("annotate", "no-such-id", "--note", "x", "--socket", sock)
    check(rc == 1 and "no measurement with id no-such-id" in err, f"annotate unknown id: exit {rc}: {err!r}")
    # --- reading: circle readings belong to a tracking measurement.
    rc, _, err = gyroctl("reading", "307.1234", "--socket", sock)
    check(rc == 1 and "no measurement is running" in err, f"reading while idle: exit {rc}: {err!r}")
    rc, _, err = gyroctl("reading", "307.1234", "--id", mid, "--t", "12", "--socket", sock)
    check(rc == 1 and "tracking" in err, f"reading for a gyro result: exit {rc}: {err!r}")

    # --- export: a file gyroctl north reads. gyrod has one gyro result with z (the
    # azimuth role), named here, so it is used even if it has not converged (and then
    # marked); north computes what that allows and names what is missing, and never
    # fails on the file's form.
    exported = os.path.join(tmp, "set.json")
    rc, out, err = gyroctl("export", "--azimuth", mid, "-o", exported, "--socket", sock)
    check(rc == 0 and exported in out and "gyroctl north" in out, f"export: exit {rc}: {out!r} {err}")
    converged = summary.get("state") == "converged"
    check(converged == ("MARKED" not in out), f"export marks an unconverged azimuth: {summary.get('state')}: {out!r}")
    rc, _, err = gyroctl("export", "-o", exported, "--socket", sock)
    check(rc == 2 and "--force" in err, f"export over an existing file: exit {rc}: {err!r}")
    rc, _, err = gyroctl("export", "no-such-result", "--socket", sock)
    check(rc == 2 and "no-such-result" in err, f"export of an unknown id: exit {rc}: {err!r}")
    if os.path.exists(exported):
        data = json.load(open(exported))
        check(data.get("latitude_deg") == 50.92 and data.get("scale_sign") in (1, -1), f"export set: {data}")
        check(data.get("meta", {}).get("sources", {}).get("azimuth") == mid, f"export sources: {data}; results: {ours}")
        check(("azimuth" in data["meta"].get("marked", {})) != converged, f"export marked: {data['meta']}")
        if "u" in data:
            check(abs(data["u"]["value"] - ours[0]["mean"]) < 1e-12 and data["z"]["value"] == 42.3456,
                  f"export u/z: {data}")
        rc, out, err = gyroctl("north", exported)
        # The form is accepted: any complaint is about a quantity gyrod could not provide.
        check(rc in (0, 2) and "not valid JSON" not in err and "unknown key" not in err,
              f"north on the export: exit {rc}: {err!r}")
        if rc == 2:
            check("1 + kT/kK" in err or "missing" in err, f"north on a partial export: {err!r}")
        # With the calibration constants known, the exported set gives an azimuth.
        if "u" in data and "t_m" not in data:
            data["t_m"] = {"value": data["u"]["value"] - 0.5, "sigma": 0.001}
        data["one_plus_kt_kk"] = {"value": 1.0123, "sigma": 1e-4}
        data["c_gon_per_incr"] = {"value": 0.1791, "sigma": 1e-4}
        completed = os.path.join(tmp, "set-completed.json")
        json.dump(data, open(completed, "w"))
        rc, out, err = gyroctl("north", completed, "--json", "--mc-samples", "0")
        result = json.loads(out) if rc == 0 else {}
        check(rc == 0 and "w_gon" in result and "alpha_k_gon" in result,
              f"north on the completed export: exit {rc}: {err!r} {out[:300]!r}")
        # ... computed from the exported u: another u gives another gyro north.
        data["u"]["value"] += 1.0
        json.dump(data, open(completed, "w"))
        rc, out, err = gyroctl("north", completed, "--json", "--mc-samples", "0")
        moved = json.loads(out) if rc == 0 else {}
        check(rc == 0 and abs(moved.get("alpha_k_gon", 0) - result.get("alpha_k_gon", 0)) > 0.01,
              f"north ignores the exported u: {moved.get('alpha_k_gon')} vs {result.get('alpha_k_gon')}")

    # --- gyrod goes away mid-session: a clear exit 1.
    daemon.terminate()
    daemon.wait(timeout=20)
    daemon = None
    rc, _, err = gyroctl("status", "--socket", sock)
    check(rc == 1 and sock in err, f"status after gyrod stopped: exit {rc}: {err!r}")
finally:
    if daemon is not None:
        daemon.kill()
        daemon.wait()
    if failures:
        err_path = os.path.join(tmp, "gyrod.err")
        if os.path.exists(err_path):
            print("--- gyrod's stderr\n" + open(err_path).read()[-3000:], file=sys.stderr)
    shutil.rmtree(tmp, ignore_errors=True)

if failures:
    print(f"{len(failures)} check(s) failed", file=sys.stderr)
    sys.exit(1)
print("gyroctl end to end: all checks passed")
