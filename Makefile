# ridecont — plain Makefile. `make help` lists the targets.
#
#   make demo      city-bus frequency response (installs dependencies first when missing)
#   make check     the test suite (installs dependencies first when missing)
#
PREFIX  ?= /usr/local
DESTDIR ?=
CC      ?= cc
OPT     ?= -O2 -g
WERROR  ?= -Werror
SANFLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
VERSION := 0.1.0
SOVER   := 0

BINDIR  ?= bin
BUILD   ?= build
MODULES := base la coll floquet cont conf flex model modal fit io sim study

RC_CFLAGS := -std=c11 -Wall -Wextra -pedantic $(WERROR) -fPIC -fopenmp -D_POSIX_C_SOURCE=200809L \
             -D_DEFAULT_SOURCE $(OPT) -Isrc -I/usr/include/x86_64-linux-gnu/openblas-pthread \
             -DRIDECONT_INCLUDEDIR='"$(PREFIX)/include/ridecont"' \
             -DRIDECONT_SRCDIR='"$(CURDIR)/src"'
# OpenBLAS first: the dynamic linker looks a symbol up in the libraries in this order, and
# OpenBLAS's own 14 000 references to its exported symbols, resolved at every start, then find
# them at once (10 % of the start-up's instructions); the LAPACK routines the program calls bind
# to OpenBLAS's copies, which are the same compiled code as liblapack.so.3's (doc/validation.md,
# "The fixed cost of a process")
LIBS := -fopenmp -lopenblas -lslicot -llapack -lsundials_cvode -lsundials_nvecserial -lnlopt -linih \
        -lfftw3 -lcholmod -larpack -lgfortran -ldl -lm
# The command's link, LINK=static (the default) or LINK=dynamic. Static: OpenBLAS (with its
# LAPACK), SLICOT, ARPACK, CHOLMOD with its orderings, SUNDIALS, FFTW and inih from their .a
# files, which halves the fixed cost of a process (`ridecont --version` 10-16 -> 6-8 ms of CPU,
# 326 -> 207 page faults: the dynamic OpenBLAS's relocations and pages; doc/architecture.md).
# Every library that calls BLAS or LAPACK is in the static group: a dynamic one would load
# libopenblas.so.0 beside the static copy. NLopt and METIS, which call neither, stay dynamic
# (Debian ships no .a of either; libmetis5 has no unversioned link name without libmetis-dev).
# libgfortran and libquadmath are static too, and the command is linked -no-pie: a
# position-independent executable had 15 000 relocations of the static libraries' pointer
# tables to apply, and their pages to copy, at every start (--version 0.85 -> 0.58 million
# instructions, 210 -> 152 page faults).
# libridecont.a's and libridecont.so's users, the tests and the benches link with $(LIBS).
LINK ?= static
STATIC_LIBS := -fopenmp -Wl,-Bstatic -lslicot -larpack -lcholmod -lamd -lcamd -lcolamd -lccolamd \
        -lsuitesparseconfig -lopenblas -lsundials_cvode -lsundials_nvecserial -linih -lfftw3 \
        -lgfortran -lquadmath -Wl,-Bdynamic -lnlopt -l:libmetis.so.5 -lpthread -ldl -lm
CLI_LDFLAGS := $(if $(filter static,$(LINK)),-no-pie)
CLI_LIBS := $(if $(filter static,$(LINK)),$(STATIC_LIBS),$(if $(filter dynamic,$(LINK)),$(LIBS),\
        $(error LINK=$(LINK): use LINK=static or LINK=dynamic)))

# MPI for `ridecont family` under mpirun: src/cli/family_mpi.c alone includes mpi.h and is built
# as a module, $(MPI_MOD), that the command loads only under mpirun (the command itself is not
# linked with libmpi); without mpicc there is no module and the command says so under mpirun
HAVE_MPI   := $(shell mpicc --showme:compile >/dev/null 2>&1 && echo yes)
MPI_CFLAGS := $(shell mpicc --showme:compile 2>/dev/null)
MPI_LIBS   := $(shell mpicc --showme:link 2>/dev/null) -lpthread
MPI_MOD    := $(if $(HAVE_MPI),$(BUILD)/lib/ridecont/family_mpi.so)

LIB_SRC := $(foreach m,$(MODULES),$(wildcard src/$(m)/*.c))
LIB_OBJ := $(patsubst src/%.c,$(BUILD)/%.o,$(LIB_SRC))
CLI_SRC := $(filter-out src/cli/family_mpi.c,$(wildcard src/cli/*.c))
CLI_OBJ := $(patsubst src/%.c,$(BUILD)/%.o,$(CLI_SRC))
HDRS    := $(wildcard src/*.h src/*/*.h)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))
# fuzz harnesses: libFuzzer binaries (make fuzz) and their corpus replays (make check)
FUZZ_NAMES := constants sfile bfile dfile plot
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?= -1
FUZZ_CC ?= clang-14
FUZZ_BUILD := build-fuzz
# the harnesses write each input to a file here: a RAM disk is many times faster
FUZZ_TMPDIR ?= $(if $(wildcard /dev/shm),/dev/shm,/tmp)
FUZZ_SAN := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
FUZZ_BIN := $(patsubst %,$(FUZZ_BUILD)/fuzz/fuzz_%,$(FUZZ_NAMES))
TEST_BIN += $(patsubst %,$(BUILD)/tests/test_fuzz_%,$(FUZZ_NAMES))
BENCH_SRC := $(wildcard tests/bench/*.c)
BENCH_BIN := $(patsubst tests/bench/%.c,$(BUILD)/bench/%,$(BENCH_SRC))
# the bench's timer: a command's CPU time to the microsecond (run.sh's cpu)
BENCH_TIMER := $(BUILD)/bench-tools/cputime

# the commands a newcomer types first install what is missing
DEPS_OK = ./tools/deps.sh --check >/dev/null 2>&1 || $(MAKE) --no-print-directory deps

.PHONY: FORCE all deps deps-bench check check-only check-peers sanitize demo bench stress install uninstall clean \
        help tests fuzz fuzz-build fuzz-merge

all: $(BINDIR)/ridecont $(BUILD)/libridecont.a $(BUILD)/libridecont.so $(MPI_MOD)

help:
	@echo "make              build bin/ridecont, libridecont.a, libridecont.so and the MPI module"
	@echo "make LINK=dynamic the same with bin/ridecont linked to the shared BLAS/LAPACK (default static)"
	@echo "make deps         install the Debian packages ridecont needs (apt-get; sudo if not root)"
	@echo "make check        run the test suite"
	@echo "make check-peers  every AUTO-07p peer demo against AUTO's reference output (doc/validation.md)"
	@echo "make demo         the city-bus frequency-response diagram (files and PNG)"
	@echo "make bench        speed measurements (ratios against a baseline in the same run)"
	@echo "make deps-bench   gfortran for the AUTO-07p runs of make bench"
	@echo "make stress       60 bus-full runs killed at random moments (SIGINT/SIGTERM/SIGKILL)"
	@echo "make sanitize     the test suite under AddressSanitizer and UBSan"
	@echo "make fuzz         each libFuzzer harness for FUZZ_SECONDS=$(FUZZ_SECONDS) s (clang-14)"
	@echo "make fuzz-merge   minimize the fuzzing corpora into tests/fuzz/corpus"
	@echo "make install      install under PREFIX=$(PREFIX) (DESTDIR supported); make uninstall"
	@echo "make clean        remove build products"

deps:
	./tools/deps.sh

# gfortran for the AUTO-07p runs of make bench (optional; tools/deps.sh --bench)
deps-bench:
	./tools/deps.sh --bench

$(BUILD)/%.o: src/%.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -c $< -o $@

$(BUILD)/libridecont.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/libridecont.so: $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,libridecont.so.$(SOVER) $(LDFLAGS) -o $@ $^ $(LIBS)

$(BUILD)/cli/family_mpi.o: RC_CFLAGS += $(MPI_CFLAGS)
# where the command looks for the module (src/cli/family_module.c)
$(BUILD)/cli/family_module.o: RC_CFLAGS += $(if $(HAVE_MPI),,-DRC_NO_MPI) \
    -DRIDECONT_MODULE_BUILDDIR='"$(CURDIR)/$(BUILD)/lib/ridecont"' \
    -DRIDECONT_MODULE_LIBDIR='"$(PREFIX)/lib/ridecont"'
# its undefined symbols are the command's (linked -rdynamic)
$(BUILD)/lib/ridecont/family_mpi.so: $(BUILD)/cli/family_mpi.o
	@mkdir -p $(dir $@)
	$(CC) -shared $(LDFLAGS) -o $@ $< $(MPI_LIBS)
# the small dense kernels (LU, solves, the condensation's loops): -O3 vectorizes their
# element-wise loops, which -O2 leaves scalar; no reassociation, so the results are the same
$(BUILD)/la/la.o $(BUILD)/coll/coll.o: RC_CFLAGS += -O3

# a stamp file holding TEXT, rewritten (so newer than its dependents) only when TEXT changes
stamp = @mkdir -p $(dir $@); echo "$(1)" | cmp -s - $@ || echo "$(1)" > $@
# LINK or the link line differs from the last build's: a change relinks the command
$(BUILD)/link-mode: FORCE
	$(call stamp,$(LINK) $(CLI_LDFLAGS) $(CLI_LIBS))
# mpicc appeared or went (make deps installs OpenMPI after a first build): the command's module
# loader is compiled again with or without RC_NO_MPI
$(BUILD)/mpi-mode: FORCE
	$(call stamp,mpi=$(HAVE_MPI))
$(BUILD)/cli/family_module.o: $(BUILD)/mpi-mode
FORCE:

$(BINDIR)/ridecont: $(CLI_OBJ) $(BUILD)/libridecont.a $(BUILD)/link-mode
	@mkdir -p $(BINDIR)
	$(CC) -rdynamic $(CLI_LDFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJ) -Wl,--whole-archive $(BUILD)/libridecont.a \
	    -Wl,--no-whole-archive $(CLI_LIBS)

$(BUILD)/tests/%: tests/%.c tests/*.h $(BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(BUILD)/libridecont.a -lcmocka $(LIBS)

# counts allocations in the inner loops through the linker's --wrap
$(BUILD)/tests/test_alloc: tests/test_alloc.c tests/*.h $(BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -Itests $(LDFLAGS) -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc \
	    -o $@ $< $(BUILD)/libridecont.a -lcmocka $(LIBS)

# the corpus replay: every committed corpus file through the harness, built with $(CC)
$(BUILD)/tests/test_fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c tests/fuzz/*.h \
        $(BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -Itests/fuzz -DRC_FUZZ_CORPUS='"$(CURDIR)/tests/fuzz/corpus/$*"' \
	    $(LDFLAGS) -o $@ tests/fuzz/replay.c $< $(BUILD)/libridecont.a $(LIBS)

$(FUZZ_BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/*.h $(FUZZ_BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(RC_CFLAGS) -Wno-error -Itests/fuzz -fsanitize=fuzzer $(FUZZ_SAN) -o $@ $< \
	    $(FUZZ_BUILD)/libridecont.a $(LIBS)

fuzz-build:
	@./tools/deps.sh --fuzz --check >/dev/null 2>&1 || ./tools/deps.sh --fuzz
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=$(FUZZ_CC) WERROR= \
	    OPT="-O1 -g -fsanitize=fuzzer-no-link $(FUZZ_SAN)" $(FUZZ_BUILD)/libridecont.a
	@$(MAKE) --no-print-directory $(FUZZ_BIN)

# each harness for FUZZ_SECONDS (or FUZZ_RUNS executions, when sooner), from the committed
# corpus; new inputs go to $(FUZZ_BUILD)/corpus/NAME, crashes to $(FUZZ_BUILD)/crash-NAME-*
fuzz: fuzz-build
	@for n in $(FUZZ_NAMES); do mkdir -p $(FUZZ_BUILD)/corpus/$$n; \
	    echo "fuzz: $$n for $(FUZZ_SECONDS) s"; \
	    TMPDIR=$(FUZZ_TMPDIR) OPENBLAS_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1 \
	        $(FUZZ_BUILD)/fuzz/fuzz_$$n -max_total_time=$(FUZZ_SECONDS) -runs=$(FUZZ_RUNS) \
	        -max_len=8192 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_BUILD)/crash-$$n- \
	        $(FUZZ_BUILD)/corpus/$$n tests/fuzz/corpus/$$n 2>&1 | \
	        grep -E '^#[0-9]+[[:space:]]+DONE|^stat::|ERROR|SUMMARY|artifact' || exit 1; \
	    ! ls $(FUZZ_BUILD)/crash-$$n-* >/dev/null 2>&1 || exit 1; done

# the committed corpora minimized with what fuzzing found: the fewest inputs that reach every
# edge (libFuzzer -merge without hit counts), and the regression inputs (crash-*, regress-*)
fuzz-merge: fuzz-build
	@for n in $(FUZZ_NAMES); do rm -rf $(FUZZ_BUILD)/merged/$$n; mkdir -p $(FUZZ_BUILD)/merged/$$n; \
	    TMPDIR=$(FUZZ_TMPDIR) OPENBLAS_NUM_THREADS=1 $(FUZZ_BUILD)/fuzz/fuzz_$$n -merge=1 \
	        -use_counters=0 -max_len=8192 $(FUZZ_BUILD)/merged/$$n tests/fuzz/corpus/$$n \
	        $(FUZZ_BUILD)/corpus/$$n 2>&1 | tail -1; \
	    for f in tests/fuzz/corpus/$$n/crash-* tests/fuzz/corpus/$$n/regress-*; do \
	        [ ! -f "$$f" ] || cp "$$f" $(FUZZ_BUILD)/merged/$$n/; done; \
	    rm -rf tests/fuzz/corpus/$$n && mv $(FUZZ_BUILD)/merged/$$n tests/fuzz/corpus/$$n; done

$(BUILD)/bench/%: tests/bench/%.c $(BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(BUILD)/libridecont.a $(LIBS)

$(BENCH_TIMER): tests/bench/tools/cputime.c
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $<

tests: all $(TEST_BIN) $(BUILD)/peers/orbit_max

check:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory check-only

check-only: tests
	@BUILD=$(BUILD) BINDIR=$(BINDIR) ./tests/run.sh

# the AUTO-07p peer suite (tests/peers/auto07p; a fast subset runs in make check); orbit_max
# loads user systems like the CLI, hence -rdynamic and the whole archive
$(BUILD)/peers/orbit_max: tests/peers/auto07p/orbit_max.c $(BUILD)/libridecont.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -rdynamic $(LDFLAGS) -o $@ $< \
	    -Wl,--whole-archive $(BUILD)/libridecont.a -Wl,--no-whole-archive $(LIBS)

check-peers:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory all $(BUILD)/peers/orbit_max
	@RIDECONT_BIN=$(CURDIR)/$(BINDIR)/ridecont PEERS_ORBIT=$(CURDIR)/$(BUILD)/peers/orbit_max \
	    ./tests/peers/auto07p/run.sh

sanitize:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory BUILD=build-san BINDIR=build-san/bin \
	    OPT="-O1 -g $(SANFLAGS)" LDFLAGS="$(SANFLAGS)" check-only

demo:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory all
	@./demos/run-demo.sh

bench:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory all $(BENCH_BIN) $(BENCH_TIMER)
	@./tools/deps.sh --bench --check || echo "bench: packages missing for the AUTO-07p runs (make deps-bench)"
	@BUILD=$(BUILD) ./tests/bench/run.sh

# slow (a few minutes), so not part of make check; STRESS_SEED repeats a sequence of kills
stress:
	@$(DEPS_OK)
	@$(MAKE) --no-print-directory all
	@BUILD=$(BUILD) ./tests/stress/kill.sh

INC_DEST := $(DESTDIR)$(PREFIX)/include/ridecont
LIB_DEST := $(DESTDIR)$(PREFIX)/lib
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(LIB_DEST)/pkgconfig $(INC_DEST) \
	    $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(PREFIX)/share/doc/ridecont
	install -m 755 $(BINDIR)/ridecont $(DESTDIR)$(PREFIX)/bin/ridecont
	install -m 644 $(BUILD)/libridecont.a $(LIB_DEST)/libridecont.a
	install -m 755 $(BUILD)/libridecont.so $(LIB_DEST)/libridecont.so.$(VERSION)
	$(if $(MPI_MOD),install -d $(LIB_DEST)/ridecont && install -m 755 $(MPI_MOD) $(LIB_DEST)/ridecont/family_mpi.so)
	ln -sf libridecont.so.$(VERSION) $(LIB_DEST)/libridecont.so.$(SOVER)
	ln -sf libridecont.so.$(VERSION) $(LIB_DEST)/libridecont.so
	install -m 644 src/ridecont.h $(INC_DEST)/ridecont.h
	for m in $(MODULES); do install -d $(INC_DEST)/$$m; \
	    for h in src/$$m/*.h; do case $$h in *_impl.h) ;; *) install -m 644 $$h $(INC_DEST)/$$m/;; esac; done; done
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' ridecont.pc.in > $(LIB_DEST)/pkgconfig/ridecont.pc
	install -m 644 doc/ridecont.1 $(DESTDIR)$(PREFIX)/share/man/man1/ridecont.1
	install -m 644 doc/*.md $(DESTDIR)$(PREFIX)/share/doc/ridecont/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/ridecont $(LIB_DEST)/libridecont.a \
	    $(LIB_DEST)/libridecont.so $(LIB_DEST)/libridecont.so.$(SOVER) \
	    $(LIB_DEST)/libridecont.so.$(VERSION) $(LIB_DEST)/pkgconfig/ridecont.pc \
	    $(DESTDIR)$(PREFIX)/share/man/man1/ridecont.1
	rm -rf $(INC_DEST) $(DESTDIR)$(PREFIX)/share/doc/ridecont $(LIB_DEST)/ridecont

clean:
	rm -rf $(BUILD) build-san $(FUZZ_BUILD) $(BINDIR) demo-out tests/out
