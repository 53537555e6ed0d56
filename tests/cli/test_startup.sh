#!/bin/sh
# The start of a ridecont process: one image (the command does not start itself again to set
# the OpenMP wait policy), the wait policy passive unless the environment says otherwise, and
# no OpenBLAS thread pool, with neither OMP_NUM_THREADS nor OPENBLAS_NUM_THREADS set; the
# environment the command's children inherit is left as it was.
. "$(dirname "$0")/lib.sh"
CLEAN="env -u OMP_NUM_THREADS -u OPENBLAS_NUM_THREADS -u OMP_WAIT_POLICY"

# the dynamic linker starts the program once (LD_DEBUG=files: a line per image it starts)
n=$($CLEAN LD_DEBUG=files "$RC" --version 2>&1 | grep -c "transferring control")
[ "$n" = 1 ] && ok "one start" || notok "one start" "$n images started"

# one OpenBLAS in the process. The default build (LINK=static, the mode $BUILD/link-mode records)
# links it, with its LAPACK, into the executable together with every library that calls BLAS
# or LAPACK: none of those may then be a shared object, which would load libopenblas.so.0
# beside the static copy. LINK=dynamic loads libopenblas.so.0 once.
mode=$(cat "${BUILD:-build}/link-mode" 2>/dev/null || echo static)
deps=$(ldd "$RC" 2>&1)
nso=$(echo "$deps" | grep -c 'libopenblas')
if nm "$RC" 2>/dev/null | grep -q ' T openblas_set_num_threads$'; then nin=1; else nin=0; fi
[ $((nso + nin)) = 1 ] && ok "one OpenBLAS" || notok "one OpenBLAS" "$nin in the executable, $nso shared"
if [ "$mode" = static ]; then
    dyn=$(echo "$deps" | grep -E 'lib(openblas|lapack|blas|slicot|arpack|cholmod|amd|camd|colamd|ccolamd|suitesparseconfig|sundials_[a-z]*|fftw3|inih)\.so' |
        awk '{print $1}' | tr '\n' ' ')
    [ "$nin" = 1 ] && [ -z "$dyn" ] && ok "static link: BLAS, LAPACK and their users in the executable" ||
        notok "static link: BLAS, LAPACK and their users in the executable" "shared: ${dyn:-none}; OpenBLAS in the executable: $nin"
fi

# libgomp's own report of the policy it read in its constructor
out=$($CLEAN OMP_DISPLAY_ENV=TRUE "$RC" --version 2>&1)
echo "$out" | grep -q "OMP_WAIT_POLICY = 'PASSIVE'" && ok "wait policy passive" ||
    notok "wait policy passive" "$(echo "$out" | grep WAIT)"
out=$($CLEAN OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=TRUE "$RC" --version 2>&1)
echo "$out" | grep -q "OMP_WAIT_POLICY = 'ACTIVE'" && ok "the environment's wait policy kept" ||
    notok "the environment's wait policy kept" "$(echo "$out" | grep WAIT)"

# the command's threads and its children's environment, seen from a child: a stand-in for
# gnuplot that `ridecont plot` starts (its parent is the command)
"$RC" run demos/duffing/duffing.ini --set NTST=20 --set DSMAX=0.5 --out "$TMP/d" --quiet >/dev/null 2>&1 ||
    notok "duffing run" "failed"
cat > "$TMP/gp" <<EOF
#!/bin/sh
grep '^Threads:' /proc/\$PPID/status > "$TMP/threads"
env > "$TMP/env"
EOF
chmod +x "$TMP/gp"
$CLEAN RIDECONT_GNUPLOT="$TMP/gp" "$RC" plot "$TMP/d/b.duffing" -o "$TMP/p.png" >/dev/null 2>&1
t=$(awk '{print $2}' "$TMP/threads" 2>/dev/null)
[ "$t" = 1 ] && ok "no OpenBLAS threads" || notok "no OpenBLAS threads" "${t:-no} threads in the command"
grep -q '^OMP_WAIT_POLICY=\|^OPENBLAS_NUM_THREADS=\|^RIDECONT_NO_REEXEC=' "$TMP/env" 2>/dev/null &&
    notok "children's environment unchanged" "$(grep 'OMP\|OPENBLAS\|RIDECONT' "$TMP/env")" ||
    ok "children's environment unchanged"
[ -s "$TMP/env" ] && ok "the stand-in ran" || notok "the stand-in ran" "no environment written"
finish
