#!/usr/bin/env bash
# The systemd files are valid for this machine's systemd (252 on Debian 12):
# `systemd-analyze verify` passes without a single warning on the unit as installed.
# verify insists that ExecStart's binary exists, so the unit is checked with the
# build's gyrod in place of /usr/local/bin/gyrod, after checking that that path is
# the only difference and that the install step puts gyrod exactly there.
# Exit 77 (skip) only if systemd-analyze is missing.
set -euo pipefail
gyrod=$1
source_dir=$2
media_module=$3
command -v systemd-analyze > /dev/null || { echo "systemd-analyze missing: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

unit=$source_dir/systemd/gyrod.service
[ "$(grep -c '^ExecStart=/usr/local/bin/gyrod ' "$unit")" = 1 ] || fail "ExecStart must run /usr/local/bin/gyrod"

# The install step, staged: it puts the binary where ExecStart looks, and the unit as is.
mkdir -p "$work/build/daemon"
cp "$gyrod" "$work/build/daemon/gyrod"
mkdir -p "$work/build/lib/gyrod"
cp "$media_module" "$work/build/lib/gyrod/"
DESTDIR=$work/root "$source_dir/scripts/install-systemd" "$work/build" > "$work/install.log"
[ -x "$work/root/usr/local/bin/gyrod" ] || fail "install-systemd did not install /usr/local/bin/gyrod"
cmp -s "$media_module" "$work/root/usr/local/lib/gyrod/gyrod-opencv-media.so" ||
  fail "install-systemd did not install the media module where gyrod looks (/usr/local/lib/gyrod)"
cmp -s "$unit" "$work/root/etc/systemd/system/gyrod.service" || fail "the installed unit differs from systemd/gyrod.service"
[ -f "$work/root/etc/sysusers.d/gyrod.conf" ] || fail "no sysusers file installed"
[ -f "$work/root/etc/udev/rules.d/60-gyrod-gpio.rules" ] || fail "no udev rule installed"
cmp -s "$source_dir/config/gyrod.toml" "$work/root/etc/gyrod/gyrod.toml" || fail "example config not installed"
# A second run keeps (and checks) the existing config.
echo "# local edit" >> "$work/root/etc/gyrod/gyrod.toml"
DESTDIR=$work/root "$source_dir/scripts/install-systemd" "$work/build" > "$work/install2.log"
grep -q "local edit" "$work/root/etc/gyrod/gyrod.toml" || fail "install-systemd overwrote an existing config"
grep -q ": ok" "$work/install2.log" || fail "install-systemd did not check the kept config: $(cat "$work/install2.log")"

# verify: no output at all (warnings included) and exit 0.
verify() {
  local out rc=0
  out=$(cd "$work" && systemd-analyze verify "$1" 2>&1) || rc=$?
  [ "$rc" = 0 ] && [ -z "$out" ] && return 0
  echo "$out"
  return 1
}
sed "s|^ExecStart=/usr/local/bin/gyrod |ExecStart=$work/root/usr/local/bin/gyrod |" "$unit" > "$work/gyrod.service"
verify "$work/gyrod.service" || fail "systemd-analyze verify found problems in gyrod.service"

# The optional real-time drop-in, applied on top of the unit, verifies as well.
cat "$work/gyrod.service" "$source_dir/systemd/gyrod-realtime.conf" > "$work/gyrod-realtime.service"
verify "$work/gyrod-realtime.service" || fail "systemd-analyze verify found problems with systemd/gyrod-realtime.conf"
grep -q "^CPUSchedulingPolicy=fifo" "$source_dir/systemd/gyrod-realtime.conf" || fail "the drop-in sets no real-time policy"

# The check can fail: a misspelt key and a missing binary are both caught.
sed 's/^ProtectHome=yes/ProtectHom=yes/' "$work/gyrod.service" > "$work/typo.service"
if verify "$work/typo.service" > /dev/null; then fail "verify missed a misspelt key"; fi
cp "$unit" "$work/missing.service"
if [ ! -e /usr/local/bin/gyrod ] && verify "$work/missing.service" > /dev/null; then
  fail "verify accepted a missing ExecStart binary"
fi

# Required pieces of the service unit.
for key in "Type=notify" "WatchdogSec=" "Restart=on-failure" "User=gyrod" "SupplementaryGroups=video gpio" \
           "RuntimeDirectory=gyrod" "StateDirectory=gyrod" "ProtectSystem=strict" "PrivateTmp=yes" \
           "NoNewPrivileges=yes" "DevicePolicy=closed" "DeviceAllow=char-video4linux rw" "DeviceAllow=char-gpiochip rw" \
           "RestrictAddressFamilies=AF_UNIX"; do
  grep -q "^$key" "$unit" || fail "gyrod.service lacks $key"
done

# systemd-udev-settle is deprecated (and slows every boot); gyrod waits for its devices itself.
if grep -q "^\(After\|Wants\|Requires\)=.*systemd-udev-settle" "$unit"; then fail "gyrod.service still orders itself after systemd-udev-settle"; fi

# How exposed the service is, as systemd rates it (0 safe .. 10 unsafe).
exposure=$(cd "$work" && systemd-analyze security --offline=yes "$work/gyrod.service" 2>/dev/null |
           sed -n 's/.*Overall exposure level for gyrod.service: \([0-9.]*\).*/\1/p')
echo "systemd-analyze security: exposure $exposure"
[ -n "$exposure" ] || fail "no exposure level"
awk -v e="$exposure" 'BEGIN { exit !(e <= 2.0) }' || fail "exposure $exposure > 2.0"

# sysusers: the user and its groups, into an empty root.
mkdir -p "$work/sysroot"
systemd-sysusers --root="$work/sysroot" --dry-run "$source_dir/systemd/gyrod.sysusers" > "$work/sysusers.log" 2>&1 ||
  fail "systemd-sysusers rejected gyrod.sysusers: $(cat "$work/sysusers.log")"
grep -q "Creating user 'gyrod'" "$work/sysusers.log" || fail "sysusers creates no gyrod user"
grep -q "Creating group 'gpio'" "$work/sysusers.log" || fail "sysusers creates no gpio group"
grep -q 'KERNEL=="gpiochip\[0-9\]\*", GROUP="gpio", MODE="0660"' "$source_dir/systemd/60-gyrod-gpio.rules" ||
  fail "the udev rule does not give gpiochips to the gpio group"
echo "systemd units: ok"
