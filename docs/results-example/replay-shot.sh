#!/bin/bash
# Makes docs/results-replay.png: the Results window's Replay tab on the first logged trial
# of the study docs/results-example/make-study.sh writes (the player at its start).
# Run under a private X server:
#   xvfb-run -a -s '-screen 0 1600x1000x24' bash docs/results-example/replay-shot.sh DB OUT.png
# Xvfb has no window manager: the main window and the Results window both open at (0, 0),
# and the main window's GL-composed picture lands on the screen over the Results window,
# which a capture of the screen then shows black (its own `xwd -id` shows its widgets but
# not its native GL view). So the main window is moved aside first (minimizing needs a
# window manager), and the screen is captured where the Results window is.
set -e
B=${SCSTUDIO:-build/app/scstudio}
DB=${1:-/tmp/results-example.db}
OUT=${2:-docs/results-replay.png}
$B --results "$DB" >/dev/null 2>&1 &
app=$!
trap 'kill $app 2>/dev/null' EXIT
sleep ${WAIT_S:-45}
M=$(xdotool search --name "Shared Control Studio$" | head -1)
W=$(xdotool search --name "^Results$" | head -1)
xdotool windowmove "$M" 1200 0
sleep 3
xdotool mousemove --window "$W" 96 52 click 1  # the Replay tab
sleep 4
read -r X Y < <(xdotool getwindowgeometry "$W" | awk '/Geometry/ {split($2, s, "x"); print s[1], s[2]}')
read -r PX PY < <(xdotool getwindowgeometry "$W" | awk '/Position/ {split($2, p, ","); print p[1], p[2]}')
xwd -root -silent | convert xwd:- -crop "${X}x${Y}+${PX}+${PY}" +repage "$OUT"
echo "wrote $OUT"
