#!/usr/bin/env bash
# The report test opens the HTML report in headless Chromium (Debian package `chromium`).
# Install it when missing and apt is usable as root; otherwise say so (the test then skips).
if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; then exit 0; fi
if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  echo "installing chromium for the report test (apt-get)..."
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >/dev/null 2>&1 \
    || echo "chromium could not be installed: the report test will be skipped"
else
  echo "chromium not found and apt-get unavailable: the report test will be skipped"
fi
exit 0
