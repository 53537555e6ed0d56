#!/bin/sh
# make bench: speed measurements, printed; nothing here is asserted (a timing is never a test).
# Every time below is the CPU time (user + system, from wait4's rusage of the finished child,
# to the microsecond: tests/bench/tools/cputime.c) of one whole process, one thread (OMP_NUM_THREADS=1,
# OPENBLAS_NUM_THREADS=1), on one processor (BENCH_CPU, below): the machine is shared, so wall
# times would measure the load. Runs
# of the programs compared are interleaved (A B A B ...) and each figure is the median of
# BENCH_RUNS runs (default 5). AUTO-07p (Debian's auto-07p; gfortran from `make deps-bench`) runs the same
# equations (tests/bench/auto: Duffing in C, the quarter car of constants/bus-quarter.ini in
# Fortran), compiled once by its own front-end with its -O2 flags; its executable is timed
# alone (fort.2 = the constants), as ridecont's whole command is.
set -u
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
RUNS=${BENCH_RUNS:-5}
RC=bin/ridecont
CPUTIME=${CPUTIME:-$BUILD/bench-tools/cputime}
# every timed process runs on one processor, the same for all (cputime -c): the two cores of
# the virtual machine this was measured on differ by up to a third in speed, and by a different
# factor for each program (doc/validation.md, "Side by side"); BENCH_CPU=none leaves the placing
# to the scheduler
# (the default: the last processor this process may run on)
last_cpu=$(awk '/^Cpus_allowed_list/ { n = split($2, a, /[,-]/); print a[n] }' /proc/self/status 2>/dev/null)
BENCH_CPU=${BENCH_CPU:-${last_cpu:-$(($(getconf _NPROCESSORS_ONLN) - 1))}}
PIN=
[ "$BENCH_CPU" = none ] || PIN="-c $BENCH_CPU"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
TMPB=$(mktemp -d "${TMPDIR:-/tmp}/ridecont-bench.XXXXXX")
trap 'rm -rf "$TMPB"' EXIT

# BENCH_PART=accuracy: only the equal-accuracy comparison (tests/bench/accuracy.sh)
PART=${BENCH_PART:-all}
[ "$PART" = all ] && for b in "$BUILD"/bench/*; do
    [ -x "$b" ] || continue
    echo "## $(basename "$b")"
    "$b"
    echo
done

cpu() { # CMD...: CPU seconds (user + sys) of the process; "fail" when it did not exit 0
    if "$CPUTIME" $PIN "$TMPB/time" "$@" >/dev/null 2>"$TMPB/err"; then
        awk '{ printf "%.4f\n", $1 + $2 }' "$TMPB/time"
    else
        echo fail
    fi
}
median() { # the median of the numbers on stdin ("fail" when any run failed)
    sort -g | awk '/fail/ { f = 1 } { a[NR] = $1 } END {
        if (f || !NR) print "fail"; else if (NR % 2) print a[(NR + 1) / 2];
        else printf "%.4f\n", (a[NR / 2] + a[NR / 2 + 1]) / 2 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.2f", a / b; else print "-" }'; }
# interleaved A B A B ...: ONE-COMMAND and TWO-COMMAND as strings; medians into MA, MB
interleave() {
    : >"$TMPB/a"
    : >"$TMPB/b"
    i=0
    while [ $i -lt "$RUNS" ]; do
        eval cpu "$1" >>"$TMPB/a"
        eval cpu "$2" >>"$TMPB/b"
        i=$((i + 1))
    done
    MA=$(median <"$TMPB/a")
    MB=$(median <"$TMPB/b")
}
points() { grep -v '^#' "$1" | grep -c .; }
# CMD...: runs it (its output discarded) and prints its wall seconds; returns its status
elapsed() {
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    st=$?
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc -l
    return $st
}

echo "## machine"
echo "  $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(getconf _NPROCESSORS_ONLN) cores; load at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ -n "$PIN" ]; then
    if ! "$CPUTIME" $PIN "$TMPB/time" true 2>"$TMPB/err"; then
        echo "bench: BENCH_CPU=$BENCH_CPU: $(cat "$TMPB/err")" >&2
        exit 2
    fi
    echo "  every timed process on processor $BENCH_CPU (BENCH_CPU=N chooses another, none the scheduler)"
else
    echo "  the timed processes wherever the scheduler puts them (BENCH_CPU=none)"
fi
AUTOV=""
if command -v auto-07p >/dev/null 2>&1 && command -v gfortran >/dev/null 2>&1; then
    AUTOV=$(dpkg-query -W -f='${Version}' auto-07p 2>/dev/null || echo "?")
    echo "  AUTO-07p $AUTOV (Debian auto-07p), gfortran $(gfortran -dumpversion)"
    for e in duf qcar; do
        mkdir -p "$TMPB/auto-$e"
        cp tests/bench/auto/$e.* tests/bench/auto/c.$e "$TMPB/auto-$e/"
        (cd "$TMPB/auto-$e" && auto-07p $e.auto >log 2>&1)
        [ -x "$TMPB/auto-$e/$e.exe" ] || { echo "  AUTO-07p could not build $e: $TMPB/auto-$e/log"; AUTOV=""; }
    done
else
    echo "  AUTO-07p or gfortran not installed (make deps-bench): no side-by-side columns"
fi
# AUTO's executable NAME in its directory, which holds the constants as fort.2
auto_cmd() { echo "env -C $TMPB/auto-$1 ./$1.exe"; }
auto_points() { # the largest |PT| of fort.7 (AUTO's points, each step one)
    awk '$1 != 0 && NF > 6 { p = $2 < 0 ? -$2 : $2; if (p > m) m = p } END { print m + 0 }' "$TMPB/auto-$1/fort.7"
}
# a variant of a constants file: KEY=VALUE ... replaced on their lines
auto_c() { # NAME OUT KEY VALUE ...
    n=$1 out=$2
    shift 2
    cp "tests/bench/auto/c.$n" "$TMPB/auto-$n/$out"
    while [ $# -gt 1 ]; do
        sed -i "s/\\b$1 *= *[0-9.e+-]*/$1= $2/" "$TMPB/auto-$n/$out"
        shift 2
    done
}

# The machine's speed now: the Duffing branch of both programs (the side-by-side case, median of
# 3 each), at the start and again at the end. A virtual machine's processors change speed for
# minutes at a time, and not by the same factor for each program (doc/validation.md, "Side by
# side"): when the two measurements differ, the seconds of different sections are not
# comparable, the ratios of one section are.
SPEED_RC="$RC run demos/duffing/duffing.ini --set arclength=oscillator --out $TMPB/rc --name speed --force --quiet"
speed_check() { # LABEL: the medians into SA (AUTO-07p, "-" without it) and SR (ridecont)
    if [ -n "$AUTOV" ]; then
        cp "$TMPB/auto-duf/c.duf" "$TMPB/auto-duf/fort.2"
        SA=$(for i in 1 2 3; do eval cpu "$(auto_cmd duf)"; done | median)
    else
        SA=-
    fi
    SR=$(for i in 1 2 3; do eval cpu "$SPEED_RC"; done | median)
    printf '  the machine %s: AUTO-07p'"'"'s Duffing %s s, ridecont'"'"'s %s s\n' "$1" "$SA" "$SR"
}
echo
echo "## the machine's speed (Duffing, NTST 40, DSMAX 0.02; CPU s, median of 3)"
speed_check "at the start"
SA0=$SA SR0=$SR

if [ "$PART" = accuracy ]; then
    . tests/bench/accuracy.sh
    exit 0
fi

echo
echo "## ridecont against AUTO-07p, the same branch (CPU s, median of $RUNS, interleaved)"
printf '  %-58s %7s %7s %8s %8s %7s\n' case "AUTO pts" "rc pts" "AUTO s" "rc s" "rc/AUTO"
side() { # LABEL AUTONAME CFILE RIDECONT-ARGS...
    label=$1 an=$2 cf=$3
    shift 3
    rcargs="$*"
    $RC run $rcargs --out "$TMPB/rc" --name side --force --quiet >/dev/null 2>&1
    rp=$(points "$TMPB/rc/b.side")
    if [ -n "$AUTOV" ]; then
        cp "$TMPB/auto-$an/$cf" "$TMPB/auto-$an/fort.2"
        interleave "$(auto_cmd "$an")" "$RC run $rcargs --out $TMPB/rc --name side --force --quiet"
        ap=$(auto_points "$an")
        printf '  %-58s %7s %7s %8s %8s %7s\n' "$label" "$ap" "$rp" "$MA" "$MB" "$(ratio "$MB" "$MA")"
        SIDE="$ap $rp $MA $MB" # for the cost per point (per_point below)
    else
        interleave "true" "$RC run $rcargs --out $TMPB/rc --name side --force --quiet"
        printf '  %-58s %7s %7s %8s %8s %7s\n' "$label" - "$rp" - "$MB" -
    fi
}
if [ -n "$AUTOV" ]; then
    auto_c qcar c.q025
    auto_c qcar c.q005 DSMAX 0.05
    auto_c qcar c.q200 NTST 200
fi
# AUTO's two systems append an oscillator for the forcing: ridecont measures its steps in that
# formulation's arclength (arclength = oscillator, doc/methods.md section 5), so that the same
# DSMAX means the same steps
OSC="--set arclength=oscillator"
# Each program ending after its first point (NMX=1), timed right after its whole branch (the
# machine's speed drifts: doc/validation.md, "Side by side"): "AUTO-S RC-S" of the first points
# into FIRST, printed with the cost of each further point in the section on the fixed cost below
first_point() { # AUTONAME RIDECONT-ARGS...
    an=$1
    shift
    FIRST=
    [ -n "$AUTOV" ] || return 0
    auto_c "$an" c.nmx1 NMX 1
    cp "$TMPB/auto-$an/c.nmx1" "$TMPB/auto-$an/fort.2"
    interleave "$(auto_cmd "$an")" "$RC run $* --set NMX=1 --out $TMPB/rc --name first --force --quiet"
    FIRST="$MA $MB"
}
SIDE=
side "Duffing omega 0.2-3, NTST 40, NCOL 4, DSMAX 0.02" duf c.duf demos/duffing/duffing.ini $OSC
first_point duf demos/duffing/duffing.ini $OSC
SIDE_DUF="$SIDE $FIRST"
SIDE=
side "quarter car 0.5-30 Hz, NTST 60, NCOL 4, DSMAX 0.25" qcar c.q025 constants/bus-quarter.ini --set DSMAX=0.25 $OSC
first_point qcar constants/bus-quarter.ini --set DSMAX=0.25 $OSC
SIDE_QCAR="$SIDE $FIRST"
side "the same, DSMAX 0.05" qcar c.q005 constants/bus-quarter.ini --set DSMAX=0.05 $OSC
side "the same, NTST 200" qcar c.q200 constants/bus-quarter.ini --set DSMAX=0.25 --set NTST=200 $OSC
echo "  target: rc/AUTO <= 0.2 at the same NTST, NCOL, DSMAX"
. tests/bench/accuracy.sh

# the floor under every time above: what a process costs before it computes anything
echo
echo "## the fixed cost of a process (CPU s, median of $RUNS)"
interleave "env -C / true" "$RC --version"
printf '  a process that does nothing (env -C / true): %s s; ridecont --version: %s s\n' "$MA" "$MB"
# the side-by-side branches' start (the process, the model, the first orbit) apart from the cost
# of each further point, (whole - first) / (points - 1), which a longer branch multiplies
per_point() { # LABEL "AUTO-PTS RC-PTS AUTO-S RC-S AUTO-FIRST-S RC-FIRST-S"
    set -- "$1" $2
    [ $# -eq 7 ] || return 0
    each() { awk -v w="$1" -v f="$2" -v n="$3" 'BEGIN {
        if (w + 0 > 0 && f + 0 > 0 && n > 1) printf "%.4f", 1000 * (w - f) / (n - 1); else print "-" }'; }
    pa=$(each "$4" "$6" "$2") pr=$(each "$5" "$7" "$3")
    printf '  %-12s first point: AUTO-07p %s s, ridecont %s s; each further point: %s ms, %s ms; rc/AUTO %s\n' \
        "$1" "$6" "$7" "$pa" "$pr" "$(ratio "$pr" "$pa")"
}
per_point Duffing "$SIDE_DUF"
per_point "quarter car" "$SIDE_QCAR"

echo
echo "## ridecont against its own time-domain sweep (ridecont sweep --tol 1e-5), quarter car"
echo "## 0.5-30 Hz, 60 frequencies (CPU s, median of $RUNS, interleaved)"
SW="$RC sweep constants/bus-quarter.ini --from 0.5 --to 30 --points 60 --tol 1e-5 --out $TMPB/sw --force --quiet"
BR="$RC run constants/bus-quarter.ini --out $TMPB/rc --name q --force --quiet"
interleave "$SW --up" "$BR"
printf '  sweep up: %s s; branch (%s points, its defaults): %s s; sweep / branch %s\n' "$MA" \
    "$(points "$TMPB/rc/b.q")" "$MB" "$(ratio "$MA" "$MB")"
TBR=$MB
interleave "$SW" "true"
printf '  sweep up and down (the jumps): %s s; / branch %s\n' "$MA" "$(ratio "$MA" "$TBR")"
echo "  goal: the branch at least 50 times cheaper than the sweep"

echo
echo "## whole models (CPU s, median of $RUNS, one thread)"
whole() { # LABEL GOAL RIDECONT-ARGS...
    label=$1 goal=$2
    shift 2
    interleave "$RC run $* --out $TMPB/rc --name w --force --quiet" "true"
    printf '  %-52s %5s points %8s s   (goal <= %s s)\n' "$label" "$(points "$TMPB/rc/b.w")" "$MA" "$goal"
}
whole "bus-full, 0.5-30 Hz main branch (its defaults)" 0.3 constants/bus-full.ini
whole "rail-full, 0.2-30 Hz (its defaults)" 2 constants/rail-full.ini
# the whole demo script: its 5 branches, the summary and gnuplot's 5 images
interleave "demos/bus-frequency-response/run.sh $TMPB/demo" true
printf '  %-52s %5s        %8s s   (goal <= 3 s)\n' "make demo (5 branches, summary, gnuplot images)" "" "$MA"

echo
echo "## threads: whole models, one and two threads (wall s, median of $RUNS, interleaved, not pinned)"
# what a user sees with the default thread count of a 2-core machine: the condensation's
# intervals in parallel (doc/architecture.md); wall time, so the load is printed with it
wall() { # CMD...: wall seconds of the process (elapsed); "fail" when it did not exit 0
    if t=$(elapsed "$@"); then printf '%.4f\n' "$t"; else echo fail; fi
}
threads() { # LABEL RIDECONT-ARGS...
    label=$1
    shift
    : >"$TMPB/a"
    : >"$TMPB/b"
    i=0
    while [ $i -lt "$RUNS" ]; do
        wall env OMP_NUM_THREADS=1 $RC run "$@" --out "$TMPB/rc" --name t --force --quiet >>"$TMPB/a"
        wall env OMP_NUM_THREADS=2 $RC run "$@" --out "$TMPB/rc" --name t --force --quiet >>"$TMPB/b"
        i=$((i + 1))
    done
    t1=$(median <"$TMPB/a") t2=$(median <"$TMPB/b")
    printf '  %-40s 1 thread %7s s, 2 threads %7s s, speedup %s\n' "$label" "$t1" "$t2" \
        "$(ratio "$t1" "$t2")"
}
echo "  load at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
threads "bus-full (n = 14), its defaults" constants/bus-full.ini
threads "rail-full (n = 34), its defaults" constants/rail-full.ini

echo
echo "## family: 8 members of bus-full (eps 0.4-1.0 x amp 0.01, 0.02), one thread each"
fam=$TMPB/fam
mkdir -p "$fam"
printf '[family]\nmodel = %s/constants/bus-full.ini\neps = 0.4:0.2:1\namp = 0.01, 0.02\n' "$(pwd)" > "$fam/f.ini"
fam_time() { # ENGINE-COMMAND...: wall time of the whole family from scratch
    rm -rf "$fam/out"
    elapsed env OMP_NUM_THREADS=1 "$@" --out "$fam/out" --quiet
}
tj1=$(fam_time $RC family "$fam/f.ini" -j 1)
[ -f "$fam/out/index.csv" ] || echo "  the family did not run ($RC family $fam/f.ini)"
sum=$(awk -F, 'NR > 1 { s += $NF } END { printf "%.3f", s / (NR - 1) }' "$fam/out/index.csv")
tj2=$(fam_time $RC family "$fam/f.ini" -j 2)
printf '  local -j 1: %.2f s wall (%s s per member: their own run times)\n' "$tj1" "$sum"
printf '  local -j 2: %.2f s wall, speedup %.2f\n' "$tj2" "$(echo "$tj1 / $tj2" | bc -l)"
if command -v mpirun >/dev/null 2>&1; then
    MPIRUN="mpirun --oversubscribe"
    [ "$(id -u)" -eq 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
    tm1=$(fam_time $MPIRUN -np 1 $RC family "$fam/f.ini")
    tm2=$(fam_time $MPIRUN -np 2 $RC family "$fam/f.ini")
    printf '  mpirun -np 1: %.2f s wall; -np 2: %.2f s, speedup %.2f\n' "$tm1" "$tm2" "$(echo "$tm1 / $tm2" | bc -l)"
fi
echo
echo "## the machine's speed again"
speed_check "at the end"
printf '  end / start: AUTO-07p %s, ridecont %s' "$(ratio "$SA" "$SA0")" "$(ratio "$SR" "$SR0")"
moved() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 > 0 && b + 0 > 0 && (a / b > 1.1 || b / a > 1.1)) }'; }
if moved "$SR" "$SR0" || moved "$SA" "$SA0"; then
    printf '\n  the machine changed speed during the run: compare the ratios within a section, not\n'
    printf '  the seconds across sections\n'
else
    printf '\n'
fi
echo "load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
