#!/usr/bin/env bash
# gyrosim writes the image-sequence format exactly, refuses to overwrite,
# and names bad input.
set -euo pipefail
gyrosim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$gyrosim" --out "$work/seq" --duration 2 --seed 3 -q > "$work/stdout"
grep -q "wrote 51 frames" "$work/stdout" || fail "summary: $(cat "$work/stdout")"
[ "$(head -n1 "$work/seq/frames.csv")" = "file,t" ] || fail "frames.csv header"
[ "$(head -n1 "$work/seq/truth.csv")" = "file,t,u_incr,x_px" ] || fail "truth.csv header"
[ "$(wc -l < "$work/seq/frames.csv")" = 52 ] || fail "frames.csv rows"
[ "$(sed -n 2p "$work/seq/frames.csv")" = "000000.png,0.000000" ] || fail "first frame row"
[ -f "$work/seq/000050.png" ] || fail "last frame file"
python3 - "$work/seq" <<'PY'
import csv, json, sys, os
d = sys.argv[1]
frames = list(csv.DictReader(open(os.path.join(d, "frames.csv"))))
truth = list(csv.DictReader(open(os.path.join(d, "truth.csv"))))
assert [f["file"] for f in frames] == [t["file"] for t in truth]
assert all(abs(float(f["t"]) - float(t["t"])) < 1e-9 for f, t in zip(frames, truth))
params = json.load(open(os.path.join(d, "sim.json")))
assert params["seed"] == 3 and params["timing"]["duration_s"] == 2
s = params["scene"]["scale"]
for t in truth:
    x = s["zero_px"] + s["sign"] * s["px_per_incr"] * float(t["u_incr"])
    assert abs(x - float(t["x_px"])) < 1e-5, (x, t)
PY

# Same seed: byte-identical frames.
"$gyrosim" --out "$work/again" --duration 2 --seed 3 -q > /dev/null
cmp -s "$work/seq/000017.png" "$work/again/000017.png" || fail "same seed, different frame"

# Refuses to overwrite a recording.
if "$gyrosim" --out "$work/seq" --duration 1 -q 2> "$work/err"; then fail "overwrote"; fi
grep -q "already exists" "$work/err" || fail "overwrite message: $(cat "$work/err")"

# Bad input names the field.
if "$gyrosim" --out "$work/bad" --set scene.pointer_sigma=2 -q 2> "$work/err"; then fail "accepted bad key"; fi
grep -q "scene.pointer_sigma" "$work/err" || fail "bad key message: $(cat "$work/err")"

# A misspelt enum value or a negative seed is named, never silently replaced.
if "$gyrosim" --out "$work/bad2" --set scene.polarity=brite -q 2> "$work/err"; then fail "accepted polarity=brite"; fi
grep -q "scene.polarity" "$work/err" || fail "bad polarity message: $(cat "$work/err")"
if "$gyrosim" --out "$work/bad3" --set seed=-5 -q 2> "$work/err"; then fail "accepted seed=-5"; fi
grep -q "seed" "$work/err" || fail "bad seed message: $(cat "$work/err")"

# A stray truth.csv is not overwritten either.
mkdir -p "$work/stray" && echo keep > "$work/stray/truth.csv"
if "$gyrosim" --out "$work/stray" --duration 1 -q 2> "$work/err"; then fail "overwrote truth.csv"; fi
[ "$(cat "$work/stray/truth.csv")" = keep ] || fail "truth.csv changed"

# Timestamp error: frames.csv carries the reported times, truth.csv the true ones.
"$gyrosim" --out "$work/terr" --duration 2 --set timing.timestamp_error_s=0.003 -q > /dev/null
python3 - "$work/terr" <<'PY'
import csv, os, sys
d = sys.argv[1]
frames = list(csv.DictReader(open(os.path.join(d, "frames.csv"))))
truth = list(csv.DictReader(open(os.path.join(d, "truth.csv"))))
diffs = [float(f["t"]) - float(t["t"]) for f, t in zip(frames, truth)]
assert diffs[0] == 0.0
rms = (sum(x * x for x in diffs[1:]) / (len(diffs) - 1)) ** 0.5
assert 0.002 < rms < 0.004, rms
assert all(float(b["t"]) > float(a["t"]) for a, b in zip(frames, frames[1:]))
PY

# JPEG, other sizes, tape-zero preset.
"$gyrosim" --out "$work/jpg" --duration 0.2 --format jpg --size 1280x720 --signal tape-zero -q > /dev/null
[ "$(sed -n 2p "$work/jpg/frames.csv")" = "000000.jpg,0.000000" ] || fail "jpg names"
python3 -c "
import json,sys; p=json.load(open('$work/jpg/sim.json'))
assert p['scene']['width_px']==1280 and p['signal']['mean_incr']==0.16707" || fail "jpg params"
# Field scenes (docs/simulator.md): set by key, summarised, kept in sim.json, reproduced from it.
"$gyrosim" --out "$work/field" --duration 0.2 -q --set scene.distortion.k1=-0.05 \
  --set scene.distortion.centre_dx_px=20 --set scene.eyepiece.radius_px=255 \
  --set scene.pointer_shape.kind=bar --set scene.graduation.error_incr=0.02 > "$work/stdout"
grep -q "field effects: distortion k1 -0.050" "$work/stdout" || fail "field summary: $(cat "$work/stdout")"
python3 -c "
import json; p=json.load(open('$work/field/sim.json'))['scene']
assert p['distortion']['k1']==-0.05 and p['eyepiece']['radius_px']==255
assert p['pointer_shape']['kind']=='bar' and p['graduation']['error_incr']==0.02" || fail "field sim.json"
"$gyrosim" --out "$work/field2" --duration 0.2 -q --params "$work/field/sim.json" > /dev/null
cmp -s "$work/field/000003.png" "$work/field2/000003.png" || fail "sim.json does not reproduce the field scene"
"$gyrosim" --out "$work/clean" --duration 0.2 -q > /dev/null
cmp -s "$work/field/000003.png" "$work/clean/000003.png" && fail "the field scene rendered like the clean one"
if "$gyrosim" --out "$work/bad4" --set scene.pointer_shape.kind=needle -q 2> "$work/err"; then fail "accepted kind=needle"; fi
grep -q "scene.pointer_shape.kind" "$work/err" || fail "bad pointer kind message: $(cat "$work/err")"
echo "gyrosim CLI: ok"
