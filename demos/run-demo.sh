#!/bin/sh
# make demo: the main job. Runs the city-bus frequency response when its model exists;
# until then the Duffing demo. Prints where the files are.
set -eu
cd "$(dirname "$0")/.."
export OPENBLAS_NUM_THREADS=1
OUT=demo-out
mkdir -p "$OUT"
if [ -x demos/bus-frequency-response/run.sh ]; then
    exec demos/bus-frequency-response/run.sh "$OUT"
fi
bin/ridecont run demos/duffing/duffing.ini --out "$OUT/duffing" --force
echo "demo files in $OUT/duffing/"
