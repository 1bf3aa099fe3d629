#!/usr/bin/env bash
# The generated man pages (cmake/GyrodManPages.cmake) are man pages a terminal shows:
# man renders each without a single warning (what lintian's groff-message checks too),
# whatis finds its NAME line, and they cover what they document: gyrod(8) every long
# option of `gyrod --help`, gyroctl(1) every subcommand of `gyroctl --help`, gyrod.toml(5)
# every section of config/gyrod.toml. Exit 77 (skip) only if man-db is missing.
set -euo pipefail
man_dir=$1
gyrod=$2
gyroctl=$3
source_dir=$4
command -v man > /dev/null && command -v lexgrog > /dev/null || { echo "man-db missing: skipped"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }

render() { LC_ALL=C.UTF-8 MANWIDTH=80 man --warnings -E UTF-8 -l -Tutf8 -Z "$1" 2>&1 > /dev/null; }
text() { LC_ALL=C.UTF-8 MANWIDTH=200 man -l "$1" 2> /dev/null | col -b; }

for page in gyrod.8 gyroctl.1 gyrod.toml.5; do
  file=$man_dir/$page
  [ -s "$file" ] || fail "$file not generated"
  warnings=$(render "$file")
  [ -z "$warnings" ] || fail "$page: man warns: $warnings"
  name=${page%.*}
  grep -q ": \"$name - " <<< "$(lexgrog "$file")" || fail "$page: whatis finds no '$name - ...' NAME line: $(lexgrog "$file")"
  grep -q "^DESCRIPTION" <<< "$(text "$file")" || fail "$page has no DESCRIPTION section"
done

gyrod_text=$(text "$man_dir/gyrod.8")
for option in $("$gyrod" --help | grep -o -- '--[a-z][a-z-]*' | sort -u); do
  grep -q -- "$option" <<< "$gyrod_text" || fail "gyrod(8) does not document $option (gyrod --help has it)"
done
gyroctl_text=$(text "$man_dir/gyroctl.1")
for subcommand in $("$gyroctl" --help | sed -n '/^Subcommands:/,$s/^  \([a-z][a-z-]*\) .*/\1/p'); do
  grep -q -- "$subcommand" <<< "$gyroctl_text" || fail "gyroctl(1) does not document $subcommand"
done
config_text=$(text "$man_dir/gyrod.toml.5")
for section in $(sed -n 's/^\[\([a-z_.]*\)\]$/\1/p' "$source_dir/config/gyrod.toml"); do
  grep -qi -- "\[$section\]" <<< "$config_text" || grep -q -- "$section\." <<< "$config_text" ||
    fail "gyrod.toml(5) does not document [$section]"
done
echo "man pages: ok"
