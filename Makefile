# Build of the Pioneer 2-DX soccer-forward firmware, its tools, tests and benchmarks.
# GNU Make only; out-of-tree into build/<arch>/. See docs/build.md for every target and variable.

# ---- what we build for -------------------------------------------------------------------------
HOST_ARCH := $(shell uname -m | sed -e 's/^aarch64$$/arm64/' -e 's/^armv7l$$/armhf/')
ARCH      ?= $(HOST_ARCH)
CROSS_COMPILE_arm64 := aarch64-linux-gnu-
CROSS_COMPILE_armhf := arm-linux-gnueabihf-
ifneq ($(ARCH),$(HOST_ARCH))
CROSS_COMPILE ?= $(CROSS_COMPILE_$(ARCH))
endif
CXX := $(CROSS_COMPILE)g++
AR  := $(CROSS_COMPILE)ar

# SAN=1: the same build with AddressSanitizer + UndefinedBehaviorSanitizer, in its own folder.
SAN ?= 0
ifeq ($(SAN),1)
BUILD    := build/$(ARCH)-san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
# Line tables only (-g1): the sanitizers' reports keep FILE:LINE, the build takes ~30% less CPU.
OPT      := -O1 -g1
else
BUILD    := build/$(ARCH)
SANFLAGS :=
OPT      ?= -O2 -g
endif

PREFIX  ?= /usr/local
DESTDIR ?=

# ---- Debian packages: the one list of what the project needs --------------------------------
DEB_PACKAGES := g++ make pkg-config libeigen3-dev libopencv-dev libinih-dev \
                libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev

# ---- flags ---------------------------------------------------------------------------------------
CPPFLAGS := -I. -isystem /usr/include/eigen3 -MMD -MP
CXXFLAGS := -std=c++17 $(OPT) -Wall -Wextra -Wshadow -Wno-psabi $(SANFLAGS)
LDFLAGS  := $(SANFLAGS)
OPENCV_CFLAGS := -isystem /usr/include/opencv4
OPENCV_LIBS   := -lopencv_ml -lopencv_highgui -lopencv_videoio -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
INIH_LIBS     := -linih
GTEST_LIBS    := -lgtest_main -lgtest -lpthread
BENCH_LIBS    := -lbenchmark -lpthread

ifeq ($(V),1)
Q :=
else
Q := @
endif

# ---- modules: one static library per room --------------------------------------------------------
# Order matters for static linking: a library comes before what it uses.
MODULES := firmware hal_hil hal_p2os hal_sim hal_v4l2 hal_replay hal_log hal behaviors vision util
SRC_firmware  := $(filter-out firmware/main.cpp,$(wildcard firmware/*.cpp))
SRC_hal_hil   := $(wildcard hal/hil/*.cpp)
SRC_hal_p2os  := $(wildcard hal/p2os/*.cpp)
SRC_hal_sim   := $(wildcard hal/sim/*.cpp)
SRC_hal_v4l2  := $(wildcard hal/v4l2/*.cpp)
SRC_hal_log   := $(wildcard hal/log/*.cpp)
SRC_hal_replay := $(wildcard hal/replay/*.cpp)
SRC_hal       := $(wildcard hal/*.cpp)
SRC_behaviors := $(wildcard behaviors/*.cpp behaviors/*/*.cpp)
SRC_vision    := $(wildcard vision/*.cpp)
SRC_util      := $(wildcard util/*.cpp)

obj = $(patsubst %.cpp,$(BUILD)/obj/%.o,$(1))
lib = $(BUILD)/lib/lib$(1).a
LIBS := $(foreach m,$(MODULES),$(call lib,$(m)))

define module_rule
$(call lib,$(1)): $(call obj,$(SRC_$(1)))
	@mkdir -p $$(@D)
	@echo "  AR      $$@"
	$(Q)rm -f $$@ && $(AR) rcs $$@ $$^ && touch $$@
endef
$(foreach m,$(MODULES),$(eval $(call module_rule,$(m))))

# Code shared by tools, tests and benchmarks (never by the onboard binary): every tools/<dir>/*.cpp,
# one archive. Empty when there is none.
SRC_toollib := $(wildcard tools/*/*.cpp)
TOOLLIB     := $(if $(SRC_toollib),$(BUILD)/lib/libtools.a)
$(BUILD)/lib/libtools.a: $(call obj,$(SRC_toollib))
	@mkdir -p $(@D)
	@echo "  AR      $@"
	$(Q)rm -f $@ && $(AR) rcs $@ $^ && touch $@

# The onboard binary: no OpenCV in it.
FIRMWARE_BIN := $(BUILD)/bin/soccer
# Tools, tests and benchmarks may use everything, OpenCV included.
TOOL_SRC   := $(wildcard tools/*.cpp)
TOOL_BINS  := $(patsubst tools/%.cpp,$(BUILD)/bin/%,$(TOOL_SRC))
TEST_AREAS := $(notdir $(patsubst %/,%,$(filter %/,$(wildcard tests/*/))))
TEST_AREAS := $(filter-out bench data,$(TEST_AREAS))
TEST_BINS  := $(foreach a,$(TEST_AREAS),$(BUILD)/tests/test_$(a))
BENCH_SRC  := $(wildcard tests/bench/*.cpp)
BENCH_BINS := $(patsubst tests/bench/%.cpp,$(BUILD)/bench/%,$(BENCH_SRC))

.PHONY: all firmware tools tests bench-bins test run bench cross install clean deps check-deps \
        check-san fuzz
.DEFAULT_GOAL := all
# Keep the objects of tools and benchmarks (make would delete them as intermediates and rebuild).
.SECONDARY:
all: firmware tools
firmware: $(FIRMWARE_BIN)
tools: $(TOOL_BINS)
tests: $(TEST_BINS)
bench-bins: $(BENCH_BINS)

# Onboard code (vision, behaviors, hal, firmware) is compiled without the OpenCV include path,
# so an OpenCV include there fails to build.
$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "  CXX     $<"
	$(Q)$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(if $(filter $@,$(TEST_OBJS)),$(TEST_PCH_FLAGS)) -c $< -o $@

$(BUILD)/obj/tools/%.o $(BUILD)/obj/tests/%.o: CPPFLAGS += $(OPENCV_CFLAGS)

# The test objects (tests/<area>/*.cpp) include tests/pch.hpp first, precompiled once per build
# with their exact flags: GoogleTest, the C++ library, Eigen and OpenCV headers are parsed once
# instead of in each of ~100 files (docs/build.md, "Build time"). A flag mismatch is an error, not
# a silent fall-back. PCH=0 builds without it; cross builds never use it (their GoogleTest headers
# come from /usr/src/googletest).
PCH ?= 1
TEST_OBJS := $(call obj,$(foreach a,$(TEST_AREAS),$(wildcard tests/$(a)/*.cpp)))
ifeq ($(PCH)-$(ARCH),1-$(HOST_ARCH))
TEST_PCH       := $(BUILD)/pch/tests/pch.hpp
TEST_PCH_FLAGS := -include $(TEST_PCH) -Werror=invalid-pch
$(TEST_OBJS): $(TEST_PCH).gch
$(TEST_PCH).gch: tests/pch.hpp
	@mkdir -p $(@D)
	@echo "  PCH     $<"
	$(Q)cp $< $(TEST_PCH)
	$(Q)$(CXX) $(CPPFLAGS) $(OPENCV_CFLAGS) $(CXXFLAGS) -MF $@.d -MT $@ -x c++-header $(TEST_PCH) -o $@
endif

# Under the sanitizers the test files themselves (not the code they test, which keeps -O1) build
# at -O0: both sanitizers instrument them the same, and their GoogleTest macros compile in about
# half the CPU (docs/build.md, "CI and how long it takes"). The precompiled header follows them.
ifeq ($(SAN),1)
SAN_TEST_OPT ?= -O0 -g1
$(TEST_OBJS) $(TEST_PCH:%=%.gch): CXXFLAGS := $(filter-out $(OPT),$(CXXFLAGS)) $(SAN_TEST_OPT)
endif

$(FIRMWARE_BIN): $(call obj,firmware/main.cpp) $(LIBS)
	@mkdir -p $(@D)
	@echo "  LD      $@"
	$(Q)$(CXX) $(LDFLAGS) -o $@ $< $(LIBS) $(INIH_LIBS) -lpthread

$(BUILD)/bin/%: $(BUILD)/obj/tools/%.o $(TOOLLIB) $(LIBS)
	@mkdir -p $(@D)
	@echo "  LD      $@"
	$(Q)$(CXX) $(LDFLAGS) -o $@ $< $(TOOLLIB) $(LIBS) $(INIH_LIBS) $(OPENCV_LIBS) -lpthread

# Each folder tests/<area>/ is one GoogleTest binary test_<area>.
define test_rule
$(BUILD)/tests/test_$(1): $(call obj,$(wildcard tests/$(1)/*.cpp)) $(TOOLLIB) $(LIBS)
	@mkdir -p $$(@D)
	@echo "  LD      $$@"
	$(Q)$(CXX) $(LDFLAGS) -o $$@ $(call obj,$(wildcard tests/$(1)/*.cpp)) $(TOOLLIB) $(LIBS) $(INIH_LIBS) \
	    $(OPENCV_LIBS) $(GTEST_LIBS)
endef
$(foreach a,$(TEST_AREAS),$(eval $(call test_rule,$(a))))

$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(TOOLLIB) $(LIBS)
	@mkdir -p $(@D)
	@echo "  LD      $@"
	$(Q)$(CXX) $(LDFLAGS) -o $@ $< $(TOOLLIB) $(LIBS) $(INIH_LIBS) $(OPENCV_LIBS) $(BENCH_LIBS)

# ---- dependencies --------------------------------------------------------------------------------
# check-deps: install what is missing when root on a Debian machine, else print the command.
check-deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "deps: installing$$missing"; \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing) \
	      >$(or $(TMPDIR),/tmp)/soccer-deps.log 2>&1 || \
	      { echo "deps: apt-get failed, see $(or $(TMPDIR),/tmp)/soccer-deps.log"; exit 1; }; \
	  else \
	    echo "deps: missing$$missing"; echo "run: sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi

deps:
	apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $(DEB_PACKAGES)

# ---- the main jobs -------------------------------------------------------------------------------
RUN_ARGS ?=
run: check-deps
	@$(MAKE) --no-print-directory all
	$(BUILD)/bin/experiments --thesis --config config/soccer.ini --out out/run $(RUN_ARGS)

# tests/run_tests.sh runs TEST_JOBS binaries at once (default 2), the longest first (TEST_FIRST),
# then one at a time, alone, those whose tests have wall-clock deadlines (TEST_SERIAL: pty and
# serial-emulator links, the watchdog, signals and real cycles of a running firmware, the live
# viewer's socket, the crash recorder's timed kills).
TEST_JOBS   ?= 2
TEST_FIRST  := docs sweep sim learn vision e2e
TEST_SERIAL := cli hil onboard p2os recorder viewer
test_order   = $(foreach a,$(TEST_FIRST),$(filter %/test_$(a),$(1))) $(filter-out $(foreach a,$(TEST_FIRST),%/test_$(a)),$(1))
RUN_TESTS    = TEST_JOBS=$(TEST_JOBS) TEST_SERIAL='$(addprefix test_,$(TEST_SERIAL))' sh tests/run_tests.sh
# The fuzz targets (clang) build in the same -j pool as the rest; fuzz-short then only runs them.
test: check-deps
	@$(MAKE) --no-print-directory all tests fuzz-bins
	@$(RUN_TESTS) $(BUILD) $(call test_order,$(TEST_BINS)) -- "$(MAKE) --no-print-directory fuzz-short"

# test_docs is left out under the sanitizers: it reruns the tools to regenerate the docs' tables
# (minutes under ASan), and the code it runs is what the other suites run under them too.
# Left out too: the sweep of all 864 start layouts (placement geometry, 10x slower under ASan;
# the 20 thesis layouts' test runs).
SAN_TEST_BINS := $(patsubst build/$(ARCH)/%,build/$(ARCH)-san/%,$(filter-out %/test_docs,$(TEST_BINS)))
SAN_GTEST_FILTER ?= -Cells.EveryTriplet*
# Built under the sanitizers: the firmware, the tools the tests run and the test binaries; not the
# tools no test runs (SAN_SKIP_TOOLS; the normal build compiles them with the same warnings).
SAN_SKIP_TOOLS := p2os_drive pioneer_emu sim_cells timing_plot
SAN_TOOL_BINS  := $(patsubst build/$(ARCH)/%,build/$(ARCH)-san/%,$(filter-out $(addprefix %/,$(SAN_SKIP_TOOLS)),$(TOOL_BINS)))
check-san: check-deps
	@$(MAKE) --no-print-directory SAN=1 firmware $(SAN_TOOL_BINS) $(SAN_TEST_BINS)
	@GTEST_FILTER='$(SAN_GTEST_FILTER)' $(RUN_TESTS) build/$(ARCH)-san $(call test_order,$(SAN_TEST_BINS))

bench: check-deps
	@$(MAKE) --no-print-directory bench-bins
	@for b in $(BENCH_BINS); do echo "== $$b"; $$b --benchmark_min_time=0.2 || exit 1; done

cross:
	@test -n "$(CROSS_COMPILE)" || { echo "cross: set ARCH=arm64 or ARCH=armhf"; exit 2; }
	@command -v $(CXX) >/dev/null || { echo "cross: $(CXX) not found; install it with:"; \
	  echo "  apt-get install g++-$(patsubst %-,%,$(CROSS_COMPILE)) libinih-dev:$(ARCH)"; exit 2; }
	@$(MAKE) --no-print-directory ARCH=$(ARCH) firmware

install:: firmware
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/soccer/config
	install -m 755 $(FIRMWARE_BIN) $(DESTDIR)$(PREFIX)/bin/soccer
	install -m 644 config/*.ini $(DESTDIR)$(PREFIX)/share/soccer/config/
	cp -r models $(DESTDIR)$(PREFIX)/share/soccer/

clean:
	rm -rf build out

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# ==== fuzz: P2OS receiver + SIP parser (owner: hal/p2os) =========================================
# libFuzzer with clang, ASan + UBSan. `make fuzz` runs FUZZ_SECONDS (default 60); `make fuzz-short`
# is the bounded run for `make test` (FUZZ_RUNS inputs, default 200000, a few seconds). New
# inputs go to build/<arch>-fuzz/corpus_p2os; the seeds in tests/fuzz/corpus_p2os stay untouched.
FUZZ_CXX      ?= clang++
FUZZ_BUILD    := build/$(ARCH)-fuzz
FUZZ_CXXFLAGS := -std=c++17 -gline-tables-only -O1 -I. -DP2OS_FUZZ_MAIN -fno-omit-frame-pointer \
                 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
FUZZ_P2OS_SRC := tests/fuzz/fuzz_p2os.cpp hal/p2os/codec.cpp hal/p2os/receiver.cpp hal/p2os/sip.cpp
FUZZ_P2OS_BIN := $(FUZZ_BUILD)/fuzz_p2os
FUZZ_SECONDS  ?= 60
FUZZ_RUNS     ?= 200000

$(FUZZ_P2OS_BIN): $(FUZZ_P2OS_SRC) $(wildcard hal/p2os/*.hpp)
	@mkdir -p $(@D) $(FUZZ_BUILD)/corpus_p2os
	@echo "  FUZZ-LD $@"
	$(Q)$(FUZZ_CXX) $(FUZZ_CXXFLAGS) $(FUZZ_P2OS_SRC) -o $@

.PHONY: fuzz-short fuzz-bins
fuzz:: $(FUZZ_P2OS_BIN)
	$(FUZZ_P2OS_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=1024 \
	    -artifact_prefix=$(FUZZ_BUILD)/ $(FUZZ_BUILD)/corpus_p2os tests/fuzz/corpus_p2os

fuzz-bins:: $(FUZZ_P2OS_BIN)
fuzz-short:: $(FUZZ_P2OS_BIN)
	@$(FUZZ_P2OS_BIN) -runs=$(FUZZ_RUNS) -max_len=1024 -seed=1 -artifact_prefix=$(FUZZ_BUILD)/ \
	    $(FUZZ_BUILD)/corpus_p2os tests/fuzz/corpus_p2os >$(FUZZ_BUILD)/fuzz-short.log 2>&1 || \
	    { tail -40 $(FUZZ_BUILD)/fuzz-short.log; echo "fuzz_p2os: FAILED"; exit 1; }
	@echo "fuzz_p2os: $(FUZZ_RUNS) runs, no crash"

# The long run recorded in docs/reliability.md (FUZZ_LONG_RUNS from mk/harden.mk, niced).
.PHONY: fuzz-long-p2os
fuzz-long-p2os: $(FUZZ_P2OS_BIN)
	nice -n 10 $(FUZZ_P2OS_BIN) -runs=$(FUZZ_LONG_RUNS) -seed=1 -max_len=1024 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/ $(FUZZ_BUILD)/corpus_p2os tests/fuzz/corpus_p2os
fuzz-long: fuzz-long-p2os
# ==== end fuzz (hal/p2os) ========================================================================

# ==== v4l2 LD_PRELOAD fake driver (owner: hal/v4l2) ==============================================
# The in-process fake of tests/v4l2 as a shared object for running unchanged binaries, e.g.
# LD_PRELOAD=build/x86_64/lib/libfakev4l2.so build/x86_64/bin/v4l2_probe. See docs/v4l2.md.
V4L2_SHIM := $(BUILD)/lib/libfakev4l2.so
$(V4L2_SHIM): tests/v4l2/shim/fake_v4l2_preload.cpp tests/v4l2/fake_v4l2.cpp tests/v4l2/fake_v4l2.hpp
	@mkdir -p $(@D)
	@echo "  SO      $@"
	$(Q)$(CXX) -I. -std=c++17 $(OPT) -Wall -Wextra -Wshadow -fPIC -shared -o $@ $< -ldl

.PHONY: v4l2-shim
v4l2-shim: $(V4L2_SHIM)
# ==== end v4l2 shim (hal/v4l2) ===================================================================

# ==== per-room make fragments =====================================================================
# Each room may add its own targets in mk/<room>.mk. They extend the shared lists with `+=`
# (DEB_PACKAGES, ...) and the shared targets with double-colon rules (`fuzz::`, `fuzz-short::`),
# so a new room adds a file instead of editing the blocks above.
include $(sort $(wildcard mk/*.mk))
