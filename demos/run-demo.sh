#!/bin/sh
# make demo: the main job, the city-bus frequency response (demos/bus-frequency-response):
# files and PNGs in demo-out/bus-frequency-response/, a summary on stdout.
set -eu
cd "$(dirname "$0")/.."
exec demos/bus-frequency-response/run.sh "demo-out/bus-frequency-response"
