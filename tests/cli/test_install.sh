#!/bin/sh
# make install into a staging directory, then build and run the manual's C API example
# against the installed header, library and pkg-config file.
. "$(dirname "$0")/lib.sh"
BUILD=${BUILD:-build}
BINDIR=${BINDIR:-bin}
case "$BUILD" in build) ;; *) echo "ok skipped (install test runs on the default build)"; finish;; esac
STAGE="$TMP/stage"
PREFIX=/opt/ridecont-test
if make --no-print-directory -s install DESTDIR="$STAGE" PREFIX="$PREFIX" >"$TMP/install.log" 2>&1; then
    ok "make install"
else
    notok "make install" "$(tail -3 "$TMP/install.log")"
    finish
fi
R="$STAGE$PREFIX"
for f in bin/ridecont lib/libridecont.a lib/libridecont.so lib/pkgconfig/ridecont.pc \
    include/ridecont/ridecont.h include/ridecont/base/base.h share/man/man1/ridecont.1; do
    [ -e "$R/$f" ] && ok "installed $f" || notok "installed $f" "missing"
done
# pkg-config with the staged prefix
PC="$TMP/pc"
mkdir -p "$PC"
sed "s|^prefix=.*|prefix=$R|" "$R/lib/pkgconfig/ridecont.pc" > "$PC/ridecont.pc"
flags=$(PKG_CONFIG_PATH="$PC" pkg-config --cflags --libs --static ridecont)
if cc -std=c11 -D_DEFAULT_SOURCE -o "$TMP/own" doc/examples/own_program.c demos/duffing/duffing.c \
    $flags -lm -Wl,-rpath,"$R/lib" >"$TMP/cc.log" 2>&1; then
    ok "example builds with pkg-config"
else
    notok "example builds with pkg-config" "$(head -5 "$TMP/cc.log")"
    finish
fi
out=$(OPENBLAS_NUM_THREADS=1 "$TMP/own" 2>&1)
# the manual's build line as written (prog.c, duffing.c the example's files): the program runs
# from the custom prefix without LD_LIBRARY_PATH
line=$(sed -n 's/^Build: `\(cc prog\.c duffing\.c .*\)`\.$/\1/p' doc/manual.md)
line=$(echo "$line" | sed 's|prog\.c|doc/examples/own_program.c|; s|duffing\.c|demos/duffing/duffing.c|')
if [ -n "$line" ] && (export PKG_CONFIG_PATH="$PC"; eval "$line -std=c11 -D_DEFAULT_SOURCE -o $TMP/own2") >"$TMP/cc2.log" 2>&1 &&
    env -u LD_LIBRARY_PATH OPENBLAS_NUM_THREADS=1 "$TMP/own2" >"$TMP/own2.out" 2>&1; then
    ok "the manual's build line works for a custom prefix"
else
    notok "the manual's build line works for a custom prefix" "'$line': $(cat "$TMP/cc2.log" "$TMP/own2.out" 2>/dev/null | head -3)"
fi
n=$(echo "$out" | grep -c "fold at omega")
[ "$n" -eq 2 ] && ok "example finds the two folds" || notok "example finds the two folds" "$out"
echo "$out" | grep -q "2.2119353" && ok "upper fold value" || notok "upper fold value" "$out"
# the installed command compiles user systems against the installed header
out=$("$R/bin/ridecont" run demos/duffing/duffing.ini --out "$TMP/run" --quiet 2>&1) && ok "installed ridecont runs a C system" || notok "installed ridecont runs a C system" "$out"
# the MPI module beside the library, found by the installed command under mpirun
if command -v mpicc >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1; then
    M="$R/lib/ridecont/family_mpi.so"
    [ -f "$M" ] && ok "installed lib/ridecont/family_mpi.so" || notok "installed lib/ridecont/family_mpi.so" "missing"
    printf '[family]\nmodel = %s\nF = 0.1, 0.3\n' "$(pwd)/demos/duffing/duffing.ini" > "$TMP/fam.ini"
    MPIRUN="env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 mpirun --oversubscribe"
    [ "$(id -u)" -eq 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
    out=$(OMP_NUM_THREADS=1 $MPIRUN -np 2 "$R/bin/ridecont" family "$TMP/fam.ini" --out "$TMP/fam" 2>&1) &&
        echo "$out" | grep -q "2 MPI ranks" && [ "$(grep -c ',ok,' "$TMP/fam/index.csv")" = 2 ] &&
        ok "installed ridecont runs a family under mpirun" ||
        notok "installed ridecont runs a family under mpirun" "$out"
    # it is the installed module that loads (the build tree's comes after it)
    cp "$M" "$TMP/module.keep" && echo "not a shared object" > "$M"
    out=$(OMPI_COMM_WORLD_SIZE=1 "$R/bin/ridecont" family "$TMP/fam.ini" --out "$TMP/fam2" 2>&1)
    echo "$out" | grep -q "cannot load the MPI module: $R/bin/../lib/ridecont/family_mpi.so" &&
        ok "the installed module is the one loaded" || notok "the installed module is the one loaded" "$out"
    cp "$TMP/module.keep" "$M"
fi
# uninstall removes everything it installed
make --no-print-directory -s uninstall DESTDIR="$STAGE" PREFIX="$PREFIX" >/dev/null 2>&1
left=$(find "$R" -type f 2>/dev/null | wc -l)
[ "$left" -eq 0 ] && ok "make uninstall" || notok "make uninstall" "$left files left"
finish
