#!/bin/sh
# Installs the Debian packages ridecont needs to build, test and plot (idempotent: only what
# is missing is installed). With --check it only reports and exits 1 when something is missing;
# --fuzz (first) adds what `make fuzz` needs, --bench (first) what `make bench` adds for its
# side-by-side runs: the Fortran compiler AUTO-07p builds its executables with (`make deps-bench`
# calls it; optional: build, tests and demos never need them, and the bench
# says what it left out).
set -eu
# The command links the static archives (Makefile LINK=static): libopenblas.a from
# libopenblas-pthread-dev (named here: libopenblas-dev accepts the openmp and serial variants too,
# and the build's include path is openblas-pthread's), libslicot.a, libarpack.a, libfftw3.a,
# libinih.a, the SUNDIALS and SuiteSparse .a files from their -dev packages below; libmetis.so.5
# (libmetis5) comes with libsuitesparse-dev.
PKGS="gcc make libc6-dev pkg-config libopenblas-dev libopenblas-pthread-dev liblapack-dev
libslicot-dev libfftw3-dev libsundials-dev libnlopt-dev libinih-dev libcmocka-dev gnuplot-nox
openmpi-bin libopenmpi-dev libsuitesparse-dev libarpack2-dev calculix-ccx auto-07p"
# make fuzz also needs clang and its libFuzzer runtime
if [ "${1:-}" = --fuzz ]; then
    PKGS="$PKGS clang-14 libclang-rt-14-dev"
    shift
fi
if [ "${1:-}" = --bench ]; then
    PKGS="$PKGS gfortran"
    shift
fi
missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
if [ -z "$missing" ]; then
    [ "${1:-}" = --check ] || echo "deps: all packages are installed"
    exit 0
fi
if [ "${1:-}" = --check ]; then
    echo "deps: missing:$missing"
    exit 1
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        SUDO="sudo"
    else
        echo "deps: need root (or sudo) to install:$missing" >&2
        exit 1
    fi
fi
echo "deps: installing$missing"
$SUDO apt-get update -q
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
