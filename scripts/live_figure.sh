#!/bin/sh
# Re-draws docs/images/live.png, the picture of `hapnav live` in the README and docs/live.md: the
# window under Xvfb playing docs/live_demo.yaml on the bundled head-on scenario, its last frame.
# A live run follows the clock, so two runs differ in the loop's figures and the plot's samples.
#
# usage (from the repository root): scripts/live_figure.sh [HAPNAV]
#   HAPNAV defaults to build/release/apps/hapnav; needs xvfb-run (scripts/setup.sh).
set -eu
hapnav=${1:-build/release/apps/hapnav}
mkdir -p docs/images
xvfb-run -a -s "-screen 0 1920x1080x24" "$hapnav" live scenarios/facial_nerve_head_on.yaml \
  --script docs/live_demo.yaml --screenshot docs/images/live.png --exit-after 3
