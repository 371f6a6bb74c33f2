#!/bin/sh
# Re-draws the pictures of docs/perception.md, section 6, from the bundled realistic click scenario:
# the microscope's view, its region map and the view with the clicked nerve tinted, plus what
# `hapnav click` says about the click. Deterministic: the same hapnav gives the same bytes.
#
# usage (from the repository root): scripts/perception_figures.sh [HAPNAV]
#   HAPNAV defaults to build/release/apps/hapnav; the anatomy must exist (hapnav make-anatomy).
set -eu
hapnav=${1:-build/release/apps/hapnav}
scenario=scenarios/click_marks_realistic_facial_nerve.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$hapnav" snapshot "$scenario" --out "$out/snap" >/dev/null
mkdir -p docs/images
cp "$out/snap/colour.png" docs/images/realistic_view.png
cp "$out/snap/labels.png" docs/images/realistic_regions.png
cp "$out/snap/marked.png" docs/images/realistic_click.png
"$hapnav" click "$scenario" --at 400,216 > docs/images/realistic_click.txt
echo "wrote docs/images/realistic_view.png, realistic_regions.png, realistic_click.png, realistic_click.txt"
