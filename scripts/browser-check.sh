#!/bin/sh
# Renders `spacearm reproduce`'s report in headless Chromium and checks it (figures drawn, no
# console errors, screenshot not blank), then the 3D replay pages of spatial-case3 and Case 3
# (WebGL context, no console error or network request, pixels, controller switch, drawn poses
# against the forward kinematics of timeseries.csv; driven over the DevTools protocol by
# crates/report/tests/browser/cdp.py with python3). Needs Debian's `chromium` and ImageMagick:
#   apt-get install -y chromium imagemagick
# The screenshots are left at target/report-browser/screenshot.png and
# target/replay-browser/{spatial-case3,case3}.png (docs/replay-spatial-case3.png is a
# copy of the first replay screenshot).
set -eu
cd "$(dirname "$0")/.."
SPACEARM_REQUIRE_BROWSER=1 exec cargo test -p spacearm-report --test report_browser --test replay_browser -- --nocapture "$@"
