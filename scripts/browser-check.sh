#!/bin/sh
# Renders `spacearm reproduce`'s report in headless Chromium and checks it (figures drawn, no
# console errors, screenshot not blank). Needs Debian's `chromium` and ImageMagick:
#   apt-get install -y chromium imagemagick
# The screenshot is left at target/report-browser/screenshot.png.
set -eu
cd "$(dirname "$0")/.."
SPACEARM_REQUIRE_BROWSER=1 exec cargo test -p spacearm-report --test report_browser -- --nocapture "$@"
