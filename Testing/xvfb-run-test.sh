#!/usr/bin/env bash
# Runs a test under a virtual X display of its own (offscreen OpenGL needs one). xvfb-run -a searches upwards from
# -n for a free server number: a random start keeps a test off the number of a server that is still going away
# after the previous test (seen: "bad X server connection"). 24-bit colour: xvfb-run's default screen is 8-bit.
set -euo pipefail
exec xvfb-run -a -n $((100 + RANDOM % 9000)) -s "-screen 0 1280x1024x24 -nolisten tcp" "$@"
