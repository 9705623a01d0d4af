#!/usr/bin/env bash
# The program against a plain single-threaded C RK4 of the same model (docs/performance.md, "Against a plain
# C RK4"): builds both, checks that the C's 101 x 101 maps are the program's, then times whole processes and
# prints the program's time as a fraction of C's.
#
#   benches/yardstick/run.sh [RUNS]      (RUNS of each command, taking turns; default 7)
#   YARD_SKIP_BUILD=1 benches/yardstick/run.sh   (times target/release/javelin as it is, without cargo)
#
# Needs cc, cargo and python3 (3.11 or later: tomllib). Writes only under target/yardstick (or
# $CARGO_TARGET_DIR/yardstick). Timing on a loaded machine measures the load: say the load with the figures.
set -euo pipefail
cd "$(dirname "$0")/../.."
RUNS=${1:-7}
TARGET=${CARGO_TARGET_DIR:-target}
OUT=$TARGET/yardstick
YARD=benches/yardstick
mkdir -p "$OUT"

echo "== machine"
grep -m1 'model name' /proc/cpuinfo | sed 's/.*: /cpu: /'
echo "cores: $(nproc); avx512f: $(grep -q avx512f /proc/cpuinfo && echo yes || echo no)"
echo "load before: $(uptime | sed 's/.*load average: //')"

echo "== build"
cc -O2 -march=native -o "$OUT/javelin-yard" "$YARD/javelin.c" -lm
if [ -n "${YARD_SKIP_BUILD:-}" ] && [ -x "$TARGET/release/javelin" ]; then
    # The build script builds the crate again whenever the commit moves (build.rs, meta.commit): to time the
    # release binary already built, without that, set YARD_SKIP_BUILD=1.
    echo "YARD_SKIP_BUILD: the release binary as built ($(date -u -r "$TARGET/release/javelin" '+%F %H:%M UTC'))"
else
    cargo build --release --quiet
fi
BIN=$TARGET/release/javelin
C=$OUT/javelin-yard
for m in apollo-men-800 aerodyne-ladies-600 old-rules-men-800; do
    python3 "$YARD/flatten.py" "models/$m.toml" > "$OUT/$m.flat"
done

# The map of the issue, and the spread of docs/variability.md's example.
GRID=(--x angle:20:50:101 --y attack:-10:20:101)
SPREAD=(--angle 25 --attack -3 --sd speed=0.3 --sd angle=2 --sd attack=3 --sd pitch-rate=5)

echo "== the C's maps against the program's (101 x 101)"
for m in apollo-men-800 aerodyne-ladies-600; do
    echo "$m:"
    rm -f "$OUT/$m.map.json"
    "$BIN" map --model "$m" "${GRID[@]}" --out "$OUT/$m.map.json" 2> /dev/null
    "$C" map "$OUT/$m.flat" "${GRID[@]}" --precise > "$OUT/$m.c.csv"
    python3 "$YARD/measure.py" check-map "$OUT/$m.map.json" "$OUT/$m.c.csv"
done

echo "== timing: whole processes, $RUNS runs each: wall median and best, CPU median (user + system) (s)"
results=$(python3 "$YARD/measure.py" time "$RUNS" \
    c-map-men -- "$C" map "$OUT/apollo-men-800.flat" "${GRID[@]}" --- \
    map-men-1 -- RAYON_NUM_THREADS=1 "$BIN" map --model apollo-men-800 "${GRID[@]}" --- \
    map-men-all -- "$BIN" map --model apollo-men-800 "${GRID[@]}" --- \
    c-map-ladies -- "$C" map "$OUT/aerodyne-ladies-600.flat" "${GRID[@]}" --- \
    map-ladies-1 -- RAYON_NUM_THREADS=1 "$BIN" map --model aerodyne-ladies-600 "${GRID[@]}" --- \
    map-ladies-all -- "$BIN" map --model aerodyne-ladies-600 "${GRID[@]}" --- \
    c-flights -- "$C" flights "$OUT/old-rules-men-800.flat" 100489 "${SPREAD[@]}" --- \
    spread-1 -- RAYON_NUM_THREADS=1 "$BIN" spread --n 100000 --model old-rules-men-800 "${SPREAD[@]}" --- \
    spread-all -- "$BIN" spread --n 100000 --model old-rules-men-800 "${SPREAD[@]}" |
    sed -n '/^results:/,$p' | tail -n +2)
echo "$results" | awk '{ printf "  %-15s median %8.4f  best %8.4f  cpu %8.4f\n", $1, $2, $3, $4 }'
echo "load after: $(uptime | sed 's/.*load average: //')"

echo "== the program's time as a fraction of C's: wall median / median (best / best; CPU median / median)"
echo "$results" | awk '
    { med[$1] = $2; best[$1] = $3; cpu[$1] = $4 }
    function ratio(name, c, what) {
        printf "  %-48s %.3f  (best %.3f; cpu %.3f)\n", what, med[name] / med[c], best[name] / best[c],
            cpu[name] / cpu[c]
    }
    END {
        ratio("map-men-1", "c-map-men", "map, men (apollo-men-800), one thread")
        ratio("map-men-all", "c-map-men", "map, men (apollo-men-800), all threads")
        ratio("map-ladies-1", "c-map-ladies", "map, ladies (aerodyne-ladies-600), one thread")
        ratio("map-ladies-all", "c-map-ladies", "map, ladies (aerodyne-ladies-600), all threads")
        ratio("spread-1", "c-flights", "spread 100 000 / C 100 489 flights, one thread")
        ratio("spread-all", "c-flights", "spread 100 000 / C 100 489 flights, all threads")
        printf "  C, CPU a flight: %.1f us on the men'"'"'s map, %.1f on the ladies'"'"', %.1f in the spread (medians)\n",
            cpu["c-map-men"] / 10201 * 1e6, cpu["c-map-ladies"] / 10201 * 1e6, cpu["c-flights"] / 100489 * 1e6
    }'
