#!/usr/bin/env python3
"""A whole set-up end to end: gyrosim --set-up renders tape zero, two
settings, tracking (with its circle readings) and the azimuth from one instrument with a
known truth (short, low-resolution renders); then

  offline: gyroctl evaluate setup.toml -o set.json, gyroctl north set.json;
  live:    one gyrod per recording (replay at a multiple of real time, measurements
           started, read and annotated through the socket with gyroctl start / reading /
           annotate), then a gyrod on the same results store answers gyroctl export;

and in both every constant, alpha_K, the tracking north and W must lie within 3 sigma of
the truth. Prints the north table beside the truth.

usage: set_up_e2e_test.py GYROSIM GYROCTL GYROD [--keep DIR]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

GYROSIM, GYROCTL, GYROD = sys.argv[1:4]
KEEP = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
failures = []

# What north must find: every constant, the norths and W.
KEYS = ["one_plus_kt_kk", "kt_kk", "c_gon_per_incr", "c_star_gon_per_incr", "dwe0_gon_per_incr", "c1_per_s",
        "c2_per_s2", "c3_per_s", "c4_per_s2", "c4t_per_s2", "alpha_k_gon", "alpha_k_tracking_gon",
        "alpha_k_difference_gon", "w_gon"]


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def run(*args, timeout=300, env=None):
    p = subprocess.run(list(args), capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def compare(label, north, truth):
    """Every result within 3 sigma of the truth; a table of both."""
    print(f"\n{label}: north beside the truth")
    print(f"  {'result':24} {'north':>16} {'sigma':>10} {'truth':>16} {'z':>7}")
    for key in KEYS:
        if key not in north:
            check(False, f"{label}: north gave no {key}")
            continue
        value, sigma, true = north[key], north[key + "_sigma"], truth[key]
        d = value - true
        if key.endswith("_gon") and key != "alpha_k_difference_gon":
            d = (d + 200.0) % 400.0 - 200.0
        z = d / sigma if sigma > 0 else float("inf")
        print(f"  {key:24} {value:16.9g} {sigma:10.2e} {true:16.9g} {z:+7.2f}")
        check(abs(z) <= 3.0, f"{label}: {key} = {value} +- {sigma}, truth {true}: {z:+.2f} sigma")


tmp = KEEP or tempfile.mkdtemp(prefix="gyrod-setup-e2e.")
setup_dir = os.path.join(tmp, "station")
daemon = None
try:
    # --- The simulated set-up: 320x120 at 5 fps, gyro runs of 300 s (2/3 of a swing).
    t0 = time.monotonic()
    rc, out, err = run(GYROSIM, "--set-up", setup_dir, "--size", "320x120", "--fps", "5", "--duration", "300",
                       "--tape-duration", "120", "--tracking-duration", "60", "--seed", "3", "-q")
    check(rc == 0 and "setup.toml" in out, f"gyrosim --set-up: exit {rc}: {err}")
    truth = json.load(open(os.path.join(setup_dir, "truth.json")))
    setup = tomllib.load(open(os.path.join(setup_dir, "setup.toml"), "rb"))
    check([m["kind"] for m in setup["measurement"]] == ["tape-zero", "gyro", "gyro", "tracking", "gyro"],
          f"set file entries: {setup['measurement']}")
    rc, _, err = run(GYROSIM, "--set-up", setup_dir, "-q")
    check(rc == 2 and "already exists" in err, f"gyrosim --set-up over a set-up: exit {rc}: {err!r}")
    print(f"rendered in {time.monotonic() - t0:.1f} s")

    # --- Offline: evaluate the recordings, then north.
    t0 = time.monotonic()
    offline = os.path.join(tmp, "offline.json")
    rc, out, err = run(GYROCTL, "evaluate", os.path.join(setup_dir, "setup.toml"), "-o", offline, "--state-dir",
                       os.path.join(tmp, "offline-store"), "-q")
    check(rc == 0 and "wrote the measurement set" in out, f"evaluate: exit {rc}: {out[-2000:]} {err[-2000:]}")
    print(out)
    print(f"evaluated in {time.monotonic() - t0:.1f} s")
    if rc == 0:
        data = json.load(open(offline))
        check(all(k in data for k in ["w1", "w2", "w1k", "w2k", "w1t", "u1", "u2", "t_m", "u", "alpha_s", "z",
                                      "alpha_s_k", "u_k"]), f"evaluate's set lacks quantities: {sorted(data)}")
        check(data.get("latitude_deg") == 50.92 and data.get("scale_sign") == 1, f"set latitude/sign: {data}")
        check(len(data["meta"]["results"]) == 5 and not data["meta"].get("marked"), f"set meta: {data['meta']}")
        rc, out, err = run(GYROCTL, "north", offline, "--json", "--mc-samples", "0")
        check(rc == 0, f"north on the evaluated set: exit {rc}: {err}")
        if rc == 0:
            compare("offline (gyroctl evaluate)", json.loads(out), truth["results"])
        rc, out, _ = run(GYROCTL, "north", offline, "--mc-samples", "2000")
        print(out)

    # --- Live: one gyrod per recording, driven through its socket.
    t0 = time.monotonic()
    sock = os.path.join(tmp, "run", "gyrod.sock")
    os.makedirs(os.path.dirname(sock), mode=0o750, exist_ok=True)
    os.chmod(os.path.dirname(sock), 0o750)
    state = os.path.join(tmp, "live-store")
    env = dict(os.environ, GYROD_SOCKET=sock)
    scale, pointer = setup["scale"], setup["pointer"]

    def start_gyrod(source, speed, store=state, display=True):
        config = os.path.join(tmp, "gyrod.toml")
        with open(config, "w") as f:
            f.write(f'[socket]\npath = "{sock}"\n[journal]\ndirectory = "{store}"\nfsync_interval_s = 0.2\n'
                    f'[source]\nuri = "{source}"\nspeed = {speed}\n[sim]\nduration_s = 3600\nspeed = 20\n'
                    '[measurement]\nautostart = false\n'
                    f'[site]\nlatitude_deg = {setup["latitude_deg"]}\n')
            if display:
                f.write(f'[scale]\nzero_px = {scale["zero_px"]}\npx_per_incr = {scale["px_per_incr"]}\n'
                        f'sign = {scale["sign"]}\n[pointer]\nrows = {pointer["rows"]}\n')
        p = subprocess.Popen([GYROD, "--config", config], stdout=subprocess.DEVNULL,
                             stderr=open(os.path.join(tmp, "gyrod.err"), "a"))
        deadline = time.monotonic() + 20
        while not os.path.exists(sock) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.02)
        check(os.path.exists(sock), f"gyrod on {source} did not create its socket")
        return p

    live_ids = {}
    for m in setup["measurement"]:
        # The tracking run is short: slower, so that its readings arrive while it runs.
        speed = 10 if m["kind"] == "tracking" else 100
        daemon = start_gyrod("replay:" + os.path.join(setup_dir, m["source"]), speed)
        args = ["start", m["kind"], "--note", m["note"], "--json"]
        if "alpha_s" in m:
            args += ["--alpha-s", str(m["alpha_s"])]
        rc, out, err = run(GYROCTL, *args, env=env)
        check(rc == 0, f"live start {m['source']}: exit {rc}: {err}")
        mid = json.loads(out).get("id", "") if rc == 0 else ""
        live_ids[m["source"]] = mid
        if m["kind"] == "tracking":
            rc, out, err = run(GYROCTL, "reading", "--import", os.path.join(setup_dir, m["readings"]), env=env)
            check(rc == 0 and "16 circle readings: w1k" in out, f"live reading --import: exit {rc}: {out} {err}")
        if "z" in m:
            # The target reading, entered while the gyro swings.
            rc, out, err = run(GYROCTL, "annotate", mid, "--z", str(m["z"]), env=env)
            check(rc == 0 and "z 42.34560" in out, f"live annotate --z: exit {rc}: {out} {err}")
        daemon.wait(timeout=120)  # the replay ends: the measurement ends with it, gyrod exits
        check(daemon.returncode == 0, f"gyrod on {m['source']} exited {daemon.returncode}")
        daemon = None
        os.path.exists(sock) and os.remove(sock)

    # A gyrod on the simulator (it never ends within the test) answers for the store.
    daemon = start_gyrod("sim", 1, display=False)
    # A tracking run with too few readings, typed in: stamped by gyrod's clock, refused by the export.
    rc, out, err = run(GYROCTL, "start", "tracking", "--json", env=env)
    few = json.loads(out).get("id", "") if rc == 0 else ""
    stamps = []
    for hz in ["308.1000", "308.2000", "308.3000"]:
        rc, out, err = run(GYROCTL, "reading", hz, "--json", env=env)
        check(rc == 0, f"typed reading: exit {rc}: {err}")
        time.sleep(0.3)
    rc, out, err = run(GYROCTL, "stop", "--note", "three readings only", "--json", env=env)
    summary = json.loads(out) if rc == 0 else {}
    check(summary.get("readings") == 3 and "need at least 12" in summary.get("readings_reason", ""),
          f"typed readings: {summary}")
    check(summary.get("note") == "three readings only", f"stop note: {summary.get('note')!r}")
    rc, out, err = run(GYROCTL, "annotate", live_ids["gyro1"], "--note", "checked in the office", "--json", env=env)
    notes = json.loads(out).get("notes", []) if rc == 0 else []
    check([n["text"] for n in notes] == ["setting 1", "checked in the office"], f"annotate appends: {notes}")

    live = os.path.join(tmp, "live.json")
    rc, out, err = run(GYROCTL, "export", "-o", live, env=env)
    check(rc == 0, f"live export: exit {rc}: {err}")
    print(out)
    check(few in out and "not used" in out, f"the tracking run with three readings is passed over: {out}")
    if rc == 0:
        data = json.load(open(live))
        check(data["meta"]["sources"].get("tracking") == live_ids["tracking"], f"live export roles: {data['meta']}")
        check(data["meta"]["sources"].get("azimuth") == live_ids["azimuth"]
              and data["meta"]["sources"].get("gyro2") == live_ids["gyro2"], f"live export roles: {data['meta']}")
        rc, out, err = run(GYROCTL, "north", live, "--json", "--mc-samples", "0")
        check(rc == 0, f"north on the live set: exit {rc}: {err}")
        if rc == 0:
            compare("live (gyrod through its socket)", json.loads(out), truth["results"])
    daemon.terminate()
    daemon.wait(timeout=20)
    daemon = None
    os.path.exists(sock) and os.remove(sock)
    print(f"live in {time.monotonic() - t0:.1f} s")

    # --- The same frames live and evaluated: bit for bit. gyrod measures the tape zero's
    # frames as they come (at 20x) and records them, the measurement tied to the
    # recording; gyroctl evaluate then evaluates the recording.
    tied_store = os.path.join(tmp, "tied-store")
    daemon = start_gyrod("replay:" + os.path.join(setup_dir, "tape-zero"), 20, store=tied_store)
    rc, out, err = run(GYROCTL, "record", "tied", "--start", "tape-zero", "--frames", "450", "--note", "tied", env=env)
    check(rc == 0 and "recorded 450 frames" in out, f"record --start: exit {rc}: {out} {err}")
    daemon.terminate()
    daemon.wait(timeout=20)
    daemon = None
    tied_toml = os.path.join(tmp, "tied.toml")
    recording = os.path.join(tied_store, "recordings", "tied.gyrodrec")
    with open(tied_toml, "w") as f:
        f.write(f'[[measurement]]\nsource = "{recording}"\nkind = "tape-zero"\nnote = "tied"\n')
    evaluated_store = os.path.join(tmp, "evaluated-store")
    rc, out, err = run(GYROCTL, "evaluate", tied_toml, "--config", os.path.join(tmp, "gyrod.toml"), "--state-dir",
                       evaluated_store, "-o", os.path.join(tmp, "tied.json"), "-q")
    check(rc == 0, f"evaluate the tied recording: exit {rc}: {err}")

    def summary_of(store):
        journal = os.path.join(store, "journal")
        files = sorted(os.listdir(journal)) if os.path.isdir(journal) else []
        lines = [json.loads(l) for l in open(os.path.join(journal, files[-1]))] if files else []
        return next((l for l in lines if l.get("class") == "SUMMARY"), {})

    live_tied, evaluated = summary_of(tied_store), summary_of(evaluated_store)
    fit_fields = ["mean", "mean_sigma_stat", "mean_sigma_sys", "mean_sigma", "omega", "omega_sigma", "amplitude", "amplitude_sigma", "damping",
                  "damping_sigma", "drift", "residual_rms", "state", "frames", "t"]
    check(live_tied.get("frames") == 450 and "mean" in live_tied, f"the live tied measurement: {live_tied}")
    for key in fit_fields:
        check(live_tied.get(key) == evaluated.get(key),
              f"live and evaluated differ in {key}: {live_tied.get(key)!r} vs {evaluated.get(key)!r}")
    print(f"live and evaluated, the same 450 frames: mean {live_tied.get('mean')} / {evaluated.get('mean')}")
finally:
    if daemon is not None:
        daemon.terminate()
        try:
            daemon.wait(timeout=20)
        except subprocess.TimeoutExpired:
            daemon.kill()
    if failures and os.path.exists(os.path.join(tmp, "gyrod.err")):
        print("--- gyrod's stderr\n" + open(os.path.join(tmp, "gyrod.err")).read()[-3000:], file=sys.stderr)
    if not KEEP:
        shutil.rmtree(tmp, ignore_errors=True)
if failures:
    print(f"{len(failures)} failure(s)", file=sys.stderr)
    sys.exit(1)
print("set-up end to end: ok")
