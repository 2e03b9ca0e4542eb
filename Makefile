# shimmy - post-flight analysis of landing-gear shimmy.
#
#   make            build build/shimmy (warnings of DESIGN.md section 8)
#   make deps       install the Debian packages the project needs (as root)
#   make check      deps, build with -Werror, run every test; ends with a summary
#   make check-asan the suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make check-oom  fault injection: each allocation fails in turn, under ASan
#   make check-browser  headless Chromium opens the report (deps-browser installs it)
#   make check-cluster  `shimmy screen` as a Slurm job array on a single-node cluster
#                   that the test starts and stops (deps-cluster installs Slurm, munge)
#   make demo       deps, build, `shimmy analyse` of the bundled recording into out/demo
#   make bench      the benchmarks, side by side with the reference tools
#   make study      the study programs of tests/identify/study/ (identify/NOTES.md)
#   make fuzz       libFuzzer targets of tests/fuzz/ (clang, ASan + UBSan), FUZZ_SECONDS each
#   make clean
#
# Libraries are found with pkg-config; libcsv and UDUNITS-2 ship no .pc file,
# so their flags are variables (CSV_CFLAGS/CSV_LIBS, UDUNITS_CFLAGS/UDUNITS_LIBS).

BUILD    ?= build
CC       ?= cc
OPT      ?= -O2 -g
WERROR   ?=
SAN      ?=
# Debian's interpreter with NumPy/SciPy/pandas (the first python3 on PATH may lack them).
PYTHON   ?= /usr/bin/python3

PKGS           = fftw3 matio zlib inih plplot lapacke jansson cairo pangocairo gsl nettle
# The plotting libraries: the test programs link them; the shimmy binary loads
# them with its plotting module (cli/plot_module.c, $(PLOT_MODULE)).
PLOT_PKGS      = plplot cairo pangocairo
CSV_CFLAGS    ?=
CSV_LIBS      ?= -lcsv
UDUNITS_CFLAGS ?=
UDUNITS_LIBS  ?= -ludunits2

WARN      = -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wvla -Wmissing-prototypes
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# matio and HDF5 are linked from their static archives where they are installed
# (Debian's libmatio-dev and libhdf5-dev ship them; MAT_STATIC=no links them
# shared). The shared HDF5 needs about 35 more shared libraries (curl, TLS,
# Kerberos, LDAP: its S3 file driver, which shimmy does not use), and loading
# them was about half of every run's start-up (perf stat of `shimmy --version`:
# 34 ms of CPU, of which 15 ms for matio and HDF5 alone; statically 4 ms).
MAT_LIBDIR  := $(shell pkg-config --variable=libdir matio 2>/dev/null)
HDF5_LIBDIR := $(patsubst -L%,%,$(filter -L%,$(shell pkg-config --libs matio 2>/dev/null)))
MAT_ARCHIVES = $(MAT_LIBDIR)/libmatio.a $(firstword $(HDF5_LIBDIR) $(MAT_LIBDIR))/libhdf5.a
MAT_STATIC ?= $(if $(filter 2,$(words $(wildcard $(MAT_ARCHIVES)))),yes,no)
ifeq ($(MAT_STATIC),yes)
MAT_LIBS   := $(MAT_ARCHIVES) -lsz -lz -ldl -lm
else
MAT_LIBS   := $(shell pkg-config --libs matio 2>/dev/null)
endif
PKG_LIBS   := $(shell pkg-config --libs $(filter-out matio,$(PKGS)) 2>/dev/null) $(MAT_LIBS)
CORE_PKG_LIBS := $(shell pkg-config --libs $(filter-out matio $(PLOT_PKGS),$(PKGS)) 2>/dev/null) \
                 $(MAT_LIBS)
PLOT_PKG_LIBS := $(shell pkg-config --libs $(PLOT_PKGS) 2>/dev/null)
ALL_CPPFLAGS = -I. -D_DEFAULT_SOURCE $(CPPFLAGS)
ALL_CFLAGS   = $(OPT) $(WARN) $(WERROR) $(SAN) -pthread $(PKG_CFLAGS) $(CSV_CFLAGS) \
               $(UDUNITS_CFLAGS) $(CFLAGS)
ALL_LDFLAGS  = $(SAN) -pthread $(LDFLAGS)
ALL_LDLIBS   = $(PKG_LIBS) $(CSV_LIBS) $(UDUNITS_LIBS) -lm $(LDLIBS)
CORE_LDLIBS  = $(CORE_PKG_LIBS) $(CSV_LIBS) $(UDUNITS_LIBS) -ldl -lm $(LDLIBS)

# Every library folder is compiled into one archive; cli/ is the command layer.
LIB_DIRS  = common ingest dsp model identify report campaign testdata
LIB_SRCS  = $(foreach d,$(LIB_DIRS),$(wildcard $(d)/*.c))
CLI_SRCS  = $(wildcard cli/*.c)
LIB_OBJS  = $(LIB_SRCS:%.c=$(BUILD)/obj/%.o)
CLI_OBJS  = $(CLI_SRCS:%.c=$(BUILD)/obj/%.o)
LIBSHIMMY = $(BUILD)/libshimmy.a
SHIMMY    = $(BUILD)/shimmy
# The shimmy binary = cli/ + the library without its plotting part, which is
# the module $(PLOT_MODULE) beside it (cli/plot_module.c opens it at the first
# figure). The test programs link $(LIBSHIMMY), plotting included.
PLOT_SRCS   = $(filter-out report/results.c,$(wildcard report/*.c))
PLOT_OBJS   = $(PLOT_SRCS:%.c=$(BUILD)/obj/%.o)
CORE_OBJS   = $(filter-out $(PLOT_OBJS),$(LIB_OBJS))
LIBCORE     = $(BUILD)/libshimmy-core.a
PLOT_MODULE = $(BUILD)/shimmy-plot.so

# One cmocka test program per folder: tests/<folder>/*.c -> build/tests/test_<folder>
# (support/ holds helpers linked into every program).
TEST_DIRS  = $(filter-out support e2e bench golden data fuzz oom,$(patsubst tests/%/,%,$(sort $(dir $(wildcard tests/*/*.c)))))
TEST_BINS  = $(TEST_DIRS:%=$(BUILD)/tests/test_%)
TEST_SUPPORT_SRCS = $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJS = $(TEST_SUPPORT_SRCS:%.c=$(BUILD)/obj/%.o)

# Bundled recording for `make demo`.
DEMO_RECORDING ?= testdata/flight228.csv
DEMO_GEAR      ?= testdata/flight228.gear

DEBIAN_PACKAGES = build-essential pkg-config libfftw3-dev libmatio-dev libcsv-dev \
                  libinih-dev libudunits2-dev libplplot-dev plplot-driver-cairo \
                  liblapacke-dev libcmocka-dev libjansson-dev libgsl-dev \
                  libcairo2-dev libpango1.0-dev zlib1g-dev nettle-dev parallel \
                  python3-numpy python3-scipy python3-pandas python3-h5py python3-jsonschema \
                  poppler-utils
BROWSER_PACKAGES = chromium
CLUSTER_PACKAGES = slurm-wlm munge
# clang with its libFuzzer runtime (Debian 12: libclang-rt-14-dev), for `make fuzz` only.
FUZZ_PACKAGES = clang libclang-rt-14-dev

.PHONY: all deps deps-browser deps-cluster deps-fuzz check check-asan check-oom check-browser \
        check-cluster demo bench fuzz fuzz-bins clean tests study FORCE print-flags-stamp
all: $(SHIMMY) $(PLOT_MODULE)

# Rebuild everything when the flags that change the objects change. -Werror
# changes no object, so it is left out of the stamp: `make check` (-Werror)
# and `make demo` / `make` share the objects. Instead every compile keeps its
# warnings in OBJ.warn, and `make check` fails while any .warn file is
# non-empty (an object compiled earlier without -Werror is not let through).
STAMP_FLAGS = $(CC) $(ALL_CPPFLAGS) $(filter-out $(WERROR),$(ALL_CFLAGS)) $(ALL_LDFLAGS)
FLAGS_STAMP = $(BUILD)/.flags
$(FLAGS_STAMP): FORCE
	@mkdir -p $(BUILD)
	@echo '$(STAMP_FLAGS)' | cmp -s - $@ || echo '$(STAMP_FLAGS)' > $@
# What the stamp would hold (tests/e2e/test_make.sh compares it across WERROR).
print-flags-stamp:
	@echo '$(STAMP_FLAGS)'

# The build's commit for common/provenance.c only: its object depends on a
# stamp that changes when `git describe` does (so a new commit recompiles one
# file, not the tree); "unknown" outside a git checkout.
BUILD_COMMIT := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
COMMIT_STAMP = $(BUILD)/.commit
$(COMMIT_STAMP): FORCE
	@mkdir -p $(BUILD)
	@echo '$(BUILD_COMMIT)' | cmp -s - $@ || echo '$(BUILD_COMMIT)' > $@
$(BUILD)/obj/common/provenance.o: $(COMMIT_STAMP)
$(BUILD)/obj/common/provenance.o: EXTRA_CPPFLAGS = -DSHIMMY_BUILD_COMMIT='"$(BUILD_COMMIT)"'

# compile FLAGS: $< -> $@ with dependency file, warnings also kept in $@.warn.
define compile
	@mkdir -p $(dir $@)
	@echo '$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) $(1) -MMD -MP -c $< -o $@'
	@$(CC) $(ALL_CPPFLAGS) $(EXTRA_CPPFLAGS) $(ALL_CFLAGS) $(1) -MMD -MP -c $< -o $@ 2>$@.warn; \
	  st=$$?; cat $@.warn >&2; exit $$st
endef

# Test files define their groups without separate prototypes (the generated
# main declares them), so -Wmissing-prototypes is relaxed for tests/ only.
$(BUILD)/obj/tests/%.o: tests/%.c $(FLAGS_STAMP)
	$(call compile,-Wno-missing-prototypes)

$(BUILD)/obj/%.o: %.c $(FLAGS_STAMP)
	$(call compile,)

$(LIBSHIMMY): $(LIB_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(LIBCORE): $(CORE_OBJS)
	@rm -f $@
	ar rcs $@ $^

# The whole core archive, its symbols exported: the module calls back into it.
$(SHIMMY): $(CLI_OBJS) $(LIBCORE) | $(PLOT_MODULE)
	$(CC) $(ALL_LDFLAGS) -rdynamic -o $@ $(CLI_OBJS) -Wl,--whole-archive $(LIBCORE) \
	  -Wl,--no-whole-archive $(CORE_LDLIBS)

# report/ objects are position-independent (they also go into the module).
# (The stamp makes a build folder from before the module recompile them.)
$(PLOT_OBJS): ALL_CFLAGS += -fPIC
$(PLOT_OBJS): $(BUILD)/.plot-pic
$(BUILD)/.plot-pic:
	@mkdir -p $(BUILD)
	@touch $@
$(PLOT_MODULE): $(PLOT_OBJS)
	$(CC) $(ALL_LDFLAGS) -shared -Wl,-Bsymbolic -o $@ $(PLOT_OBJS) $(PLOT_PKG_LIBS) -lm

.SECONDEXPANSION:
# Each test file defines its groups as `int test_<name>(void)` at the start of
# a line (returning the number of failures); the program's main, generated
# here, runs every group of the folder in file order.
test_srcs = $(wildcard tests/$(1)/*.c)
test_objs = $(patsubst %.c,$(BUILD)/obj/%.o,$(call test_srcs,$(1)))
$(BUILD)/tests/%_main.c: $$(call test_srcs,$$*) tests/gen_test_main.sh
	@mkdir -p $(dir $@)
	sh tests/gen_test_main.sh $(call test_srcs,$*) > $@.tmp && mv $@.tmp $@
$(BUILD)/tests/%_main.o: $(BUILD)/tests/%_main.c
	$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -Wno-missing-prototypes -c $< -o $@
$(BUILD)/tests/test_%: $$(call test_objs,$$*) $(BUILD)/tests/%_main.o $(TEST_SUPPORT_OBJS) \
                       $(LIBSHIMMY)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $(filter %.o,$^) $(LIBSHIMMY) -lcmocka $(ALL_LDLIBS)

# tests/cli/ tests the command layer's option parser: its objects, without main.
$(BUILD)/tests/test_cli: $(filter-out $(BUILD)/obj/cli/main.o $(BUILD)/obj/cli/plot_module.o,$(CLI_OBJS))

# Study programs (tests/identify/study/*.c, the measurements behind
# identify/NOTES.md): built with every `make tests` so that they keep
# compiling; tests/e2e/test_study.sh runs each once (smoke run). `make study`
# builds them alone.
STUDY_SRCS = $(wildcard tests/identify/study/*.c)
STUDY_BINS = $(STUDY_SRCS:tests/identify/study/%.c=$(BUILD)/study/%)
$(BUILD)/study/%: $(BUILD)/obj/tests/identify/study/%.o $(BUILD)/obj/tests/identify/motion_fixture.o \
                  $(LIBSHIMMY)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $(filter %.o,$^) $(LIBSHIMMY) $(ALL_LDLIBS)
study: $(STUDY_BINS)
tests: $(SHIMMY) $(TEST_BINS) $(STUDY_BINS)

# Benchmark programs: tests/bench/bench_<name>.c -> build/bench/bench_<name>.
BENCH_SRCS = $(wildcard tests/bench/*.c)
BENCH_BINS = $(BENCH_SRCS:tests/bench/%.c=$(BUILD)/bench/%)
$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(LIBSHIMMY)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -o $@ $< $(LIBSHIMMY) $(ALL_LDLIBS)

# install_missing PACKAGES: installs the Debian packages not yet installed (as root).
define install_missing
	@missing=""; \
	for p in $(1); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' \
	    || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "$@: every Debian package is installed"; exit 0; fi; \
	echo "$@: missing:$$missing"; \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "$@: run as root, or: sudo apt-get install -y$$missing"; exit 1; \
	fi; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get install -y --no-install-recommends $$missing \
	  || { apt-get update && apt-get install -y --no-install-recommends $$missing; }
endef

deps:
	$(call install_missing,$(DEBIAN_PACKAGES))

# The browser test's Chromium (Debian's), apart from `make deps`: only
# `make check-browser` needs it.
deps-browser:
	$(call install_missing,$(BROWSER_PACKAGES))

# Slurm and munge for `make check-cluster` only.
deps-cluster:
	$(call install_missing,$(CLUSTER_PACKAGES))

check: deps
	$(MAKE) WERROR=-Werror tests
	@warned=$$(find $(BUILD)/obj -name '*.warn' -size +0 2>/dev/null); \
	  if [ -n "$$warned" ]; then \
	    echo "make check: compiler warnings (see these files; touch the sources to rebuild):"; \
	    echo "$$warned"; exit 1; fi
	@SHIMMY=$(SHIMMY) BUILD=$(BUILD) PYTHON=$(PYTHON) sh tests/run.sh $(TEST_BINS)

check-asan: deps
	$(MAKE) BUILD=build-asan OPT="-O1 -g -fno-omit-frame-pointer" WERROR=-Werror \
	  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all" tests build-asan/tests/check_oom
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  SHIMMY=build-asan/shimmy BUILD=build-asan PYTHON=$(PYTHON) sh tests/run.sh \
	  $(TEST_DIRS:%=build-asan/tests/test_%) build-asan/tests/check_oom

# Fault injection (tests/oom/): the k-th allocation of shimmy's code fails,
# by the linker's --wrap (only this program is linked so), walked under ASan
# over CSV, MAT v5 and v7.3 read, motion, identify and its JSON summary, the
# plausibility checks and axis-sensitivity re-runs, the investigation and its
# JSON summary, the report, compare and comparison.json, stability and both
# simulations (jansson's allocations too in the JSON paths, the plausibility
# checks and compare): every
# failure SHIMMY_ERR_NOMEM (asserted),
# no leak (LeakSanitizer after each path), no output or temporary left.
# `make check-asan` runs it with the suite; `make check-oom` alone.
OOM_SRCS = $(wildcard tests/oom/*.c)
OOM_BIN  = $(BUILD)/tests/check_oom
$(OOM_BIN): $(OOM_SRCS:%.c=$(BUILD)/obj/%.o) $(TEST_SUPPORT_OBJS) $(LIBSHIMMY)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_LDFLAGS) -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc -o $@ \
	  $(filter %.o,$^) $(LIBSHIMMY) -lcmocka $(ALL_LDLIBS)
check-oom: deps
	$(MAKE) BUILD=build-asan OPT="-O1 -g -fno-omit-frame-pointer" WERROR=-Werror \
	  SAN="-fsanitize=address,undefined -fno-sanitize-recover=all" build-asan/tests/check_oom
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  build-asan/tests/check_oom

# Headless Chromium opens the report from disk with the network off.
check-browser: deps-browser
	$(MAKE) all
	@SHIMMY=$(SHIMMY) BUILD=$(BUILD) PYTHON=$(PYTHON) sh tests/browser/run.sh

# A single-node Slurm cluster (started and stopped by the test) runs the
# campaign as a job array; skipped, saying why, where the daemons cannot run.
check-cluster: deps-cluster
	$(MAKE) WERROR=-Werror all
	@SHIMMY=$(SHIMMY) PYTHON=$(PYTHON) timeout 600 sh tests/cluster/run.sh

demo: deps
	$(MAKE) all
	$(SHIMMY) analyse $(DEMO_RECORDING) --gear $(DEMO_GEAR) -o out/demo --force

bench: deps
	$(MAKE) all $(BENCH_BINS)
	@SHIMMY=$(SHIMMY) BUILD=$(BUILD) PYTHON=$(PYTHON) sh tests/bench/run.sh

# libFuzzer targets (tests/fuzz/fuzz_<name>.c): the library is built with
# clang into build-fuzz/ with coverage instrumentation, each target linked with
# -fsanitize=fuzzer; tests/fuzz/run.sh runs each for FUZZ_SECONDS with seed
# corpora from tests/data and testdata/. Failing inputs land in
# build-fuzz/artifacts/<target>/ (copy them into tests/data/fuzz/ as tests).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS  = csv mat gear model roundtrip
FUZZ_SAN      = -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_BINS     = $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
deps-fuzz:
	$(call install_missing,$(FUZZ_PACKAGES))

fuzz: deps deps-fuzz
	$(MAKE) BUILD=build-fuzz CC=clang OPT="-O1 -g -fno-omit-frame-pointer" \
	  SAN="$(FUZZ_SAN) -fsanitize=fuzzer-no-link" fuzz-bins
	@FUZZ_SECONDS=$(FUZZ_SECONDS) BUILD=build-fuzz sh tests/fuzz/run.sh $(FUZZ_TARGETS)
fuzz-bins: $(FUZZ_BINS)
.PRECIOUS: $(BUILD)/obj/tests/fuzz/%.o
$(BUILD)/fuzz/fuzz_%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(BUILD)/obj/tests/fuzz/fuzz_common.o \
                      $(LIBSHIMMY)
	@mkdir -p $(dir $@)
	$(CC) $(SAN) -fsanitize=fuzzer -pthread $(LDFLAGS) -o $@ $(filter %.o,$^) $(LIBSHIMMY) \
	  $(ALL_LDLIBS)

clean:
	rm -rf build build-asan build-fuzz out

-include $(LIB_OBJS:.o=.d) $(CLI_OBJS:.o=.d) $(TEST_SUPPORT_OBJS:.o=.d) \
         $(wildcard $(BUILD)/obj/tests/*/*.d)
