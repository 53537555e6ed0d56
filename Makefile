# ridecont — plain Makefile. `make help` lists the targets.
PREFIX  ?= /usr/local
DESTDIR ?=
CC      ?= cc
OPT     ?= -O2 -g
WERROR  ?=
VERSION := 0.1.0

BINDIR  := bin
BUILD   := build
MODULES := base la coll floquet cont conf model modal fit io sim
PKGS    := nlopt inih cmocka fftw3

RC_CFLAGS := -std=c11 -Wall -Wextra -pedantic $(WERROR) -fPIC -D_POSIX_C_SOURCE=200809L \
             -D_DEFAULT_SOURCE $(OPT) -Isrc -I/usr/include/x86_64-linux-gnu/openblas-pthread \
             -DRIDECONT_INCLUDEDIR='"$(PREFIX)/include/ridecont"' 
LIBS := -lslicot -llapack -lopenblas -lsundials_cvode -lsundials_nvecserial -lnlopt -linih \
        -lfftw3 -lgfortran -ldl -lm

LIB_SRC := $(foreach m,$(MODULES),$(wildcard src/$(m)/*.c))
LIB_OBJ := $(patsubst src/%.c,$(BUILD)/%.o,$(LIB_SRC))
CLI_SRC := $(wildcard src/cli/*.c)
CLI_OBJ := $(patsubst src/%.c,$(BUILD)/%.o,$(CLI_SRC))
HDRS    := $(wildcard src/*.h src/*/*.h)

.PHONY: all clean
all: $(BINDIR)/ridecont $(BUILD)/libridecont.a $(BUILD)/libridecont.so

$(BUILD)/%.o: src/%.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(RC_CFLAGS) $(CFLAGS) -c $< -o $@

$(BUILD)/libridecont.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/libridecont.so: $(LIB_OBJ)
	$(CC) -shared -o $@ $^ $(LIBS)

$(BINDIR)/ridecont: $(CLI_OBJ) $(BUILD)/libridecont.a
	@mkdir -p $(BINDIR)
	$(CC) -rdynamic -o $@ $(CLI_OBJ) -Wl,--whole-archive $(BUILD)/libridecont.a \
	    -Wl,--no-whole-archive $(LIBS)

clean:
	rm -rf $(BUILD) $(BINDIR)
