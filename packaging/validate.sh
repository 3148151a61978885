#!/usr/bin/env bash
# Validates the desktop entry, the AppStream metadata and the icon.
# Exit 0 = valid, 1 = invalid, 77 = a validator is not installed (ctest SKIP_RETURN_CODE 77).
# Validators: desktop-file-validate (desktop-file-utils), appstreamcli (appstream),
# rsvg-convert (librsvg2-bin).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

for tool in desktop-file-validate appstreamcli rsvg-convert; do
  command -v "$tool" >/dev/null || { echo "validate: $tool not installed" >&2; exit 77; }
done

status=0
desktop-file-validate "$here/scstudio.desktop" || status=1
appstreamcli validate --no-net --pedantic --explain "$here/io.github.scstudio.metainfo.xml" || status=1
# The icon must render: a broken SVG shows as a blank square in every launcher.
rsvg-convert -w 48 -h 48 "$here/scstudio.svg" >/dev/null || status=1
# The desktop id the metainfo names must be the file shipped.
grep -q '<launchable type="desktop-id">scstudio.desktop</launchable>' \
  "$here/io.github.scstudio.metainfo.xml" || { echo "validate: launchable mismatch" >&2; status=1; }
[ "$status" -eq 0 ] && echo "validate: packaging metadata OK"
exit "$status"
