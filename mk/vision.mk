# ==== vision: cross-test of the vision library and its tests, bench-check (owner: vision) ========
# make vision-cross-test ARCH=arm64 (or ARCH=armhf, NEON=1 for armhf with NEON): cross-builds
# libvision (+ hal/sim for the simulator-render tests) and the tests/vision files that need no
# OpenCV, with GoogleTest built from /usr/src/googletest by the cross compiler, into
# build/<arch>-vision/, and runs them under qemu-user. Packages: g++-aarch64-linux-gnu /
# g++-arm-linux-gnueabihf, qemu-user, googletest (sources). Not part of `make test`.
# make vision-insn ARCH=arm64: instructions per frame of the portable and the NEON pipeline,
# counted by qemu (docs/vision.md, "On arm64").
# make bench-check: reruns the vision benchmark's stages and compares each stage's cost relative
# to the OpenCV peer with tests/bench/vision_accepted.txt (docs/vision.md, "Regression guard").

# armhf's baseline (Debian: VFPv3-D16) has no NEON; NEON=1 builds for boards that have it.
ifeq ($(ARCH)$(NEON),armhf1)
CXXFLAGS += -mfpu=neon
endif

VX_QEMU_arm64 := qemu-aarch64 -L /usr/aarch64-linux-gnu
VX_QEMU_armhf := qemu-arm -L /usr/arm-linux-gnueabihf
VX_GTEST_SRC  := /usr/src/googletest/googletest
VX_TEST_SRC    = $(filter-out $(shell grep -l 'opencv2' tests/vision/*.cpp),$(wildcard tests/vision/*.cpp))
VX_DIR        := $(BUILD)/vision-cross
VX_GTEST      := $(VX_DIR)/libgtest.a
VX_TEST_BIN   := $(VX_DIR)/test_vision
VX_INSN_BIN   := $(VX_DIR)/vision_insn

.PHONY: vision-cross-test vision-cross-run vision-insn vision-insn-run bench-check
vision-cross-test:
	@test -n "$(VX_QEMU_$(ARCH))" || { echo "vision-cross-test: set ARCH=arm64 or ARCH=armhf"; exit 2; }
	@command -v $(CROSS_COMPILE_$(ARCH))g++ >/dev/null && command -v $(firstword $(VX_QEMU_$(ARCH))) >/dev/null && \
	  test -d $(VX_GTEST_SRC) || { echo "vision-cross-test: needs g++-$(patsubst %-,%,$(CROSS_COMPILE_$(ARCH))), qemu-user, googletest;"; \
	  echo "  apt-get install g++-$(patsubst %-,%,$(CROSS_COMPILE_$(ARCH))) qemu-user googletest"; exit 2; }
	@$(MAKE) --no-print-directory ARCH=$(ARCH) BUILD=build/$(ARCH)$(if $(filter 1,$(NEON)),-neon)-vision vision-cross-run

$(VX_DIR)/gtest/%.o: $(VX_GTEST_SRC)/src/%.cc
	@mkdir -p $(@D)
	@echo "  CXX     $<"
	$(Q)$(CXX) -std=c++17 -O2 $(filter -mfpu=%,$(CXXFLAGS)) -I$(VX_GTEST_SRC)/include -I$(VX_GTEST_SRC) -c $< -o $@

$(VX_GTEST): $(VX_DIR)/gtest/gtest-all.o $(VX_DIR)/gtest/gtest_main.o
	$(Q)rm -f $@ && $(AR) rcs $@ $^

# The cross compiler does not search /usr/include: GoogleTest's headers from its sources.
ifneq ($(ARCH),$(HOST_ARCH))
$(BUILD)/obj/tests/vision/%.o: CPPFLAGS += -I$(VX_GTEST_SRC)/include
endif

$(VX_TEST_BIN): $(call obj,$(VX_TEST_SRC)) $(call lib,hal_sim) $(call lib,hal) $(call lib,vision) $(VX_GTEST)
	@mkdir -p $(@D)
	@echo "  LD      $@"
	$(Q)$(CXX) $(LDFLAGS) -o $@ $(call obj,$(VX_TEST_SRC)) $(call lib,hal_sim) $(call lib,hal) $(call lib,vision) \
	    $(VX_GTEST) -lpthread
	@printf '#!/bin/sh\nexec $(VX_QEMU_$(ARCH)) "$$(dirname "$$0")/test_vision" "$$@"\n' >$@.qemu && chmod +x $@.qemu

vision-cross-run: $(VX_TEST_BIN)
	@echo "== vision tests on $(ARCH) under $(firstword $(VX_QEMU_$(ARCH)))"
	@$(VX_QEMU_$(ARCH)) $(VX_TEST_BIN) --gtest_filter='VectorPaths.TheDefault*' 2>&1 | grep '^\[ vector' || true
	@sh tests/run_tests.sh $(BUILD) $(VX_TEST_BIN).qemu

VISION_ACCEPTED := tests/bench/vision_accepted.txt
bench-check: check-deps
	@$(MAKE) --no-print-directory $(BUILD)/bench/bench_vision
	@sh tests/bench/vision_bench_check.sh $(BUILD)/bench/bench_vision $(VISION_ACCEPTED)

# Instructions per frame under qemu: every executed instruction is one logged block with
# -singlestep -d exec,nochain; per frame = (count(N frames) - count(0 frames)) / N.
VX_INSN_FRAMES ?= 32
vision-insn:
	@test -n "$(VX_QEMU_$(ARCH))" || { echo "vision-insn: set ARCH=arm64 or ARCH=armhf"; exit 2; }
	@$(MAKE) --no-print-directory ARCH=$(ARCH) BUILD=build/$(ARCH)$(if $(filter 1,$(NEON)),-neon)-vision vision-insn-run

$(VX_INSN_BIN): $(call obj,tests/bench/insn/vision_insn.cpp) $(call lib,vision)
	@mkdir -p $(@D)
	@echo "  LD      $@"
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ -lpthread

vision-insn-run: $(VX_INSN_BIN)
	@$(VX_QEMU_$(ARCH)) $(VX_INSN_BIN) --write $(VX_DIR)/frames.raw
	@for path in portable best; do \
	  count() { $(VX_QEMU_$(ARCH)) -singlestep -d exec,nochain -D /dev/stdout $(VX_INSN_BIN) $(VX_DIR)/frames.raw $$1 $$path | grep -c '^Trace'; }; \
	  n0=$$(count 0); n1=$$(count $(VX_INSN_FRAMES)); \
	  echo "bench: vision.insn_per_frame.$(ARCH)$(if $(filter 1,$(NEON)),_neon).$$path $$(( (n1 - n0) / $(VX_INSN_FRAMES) )) insn"; \
	  $(VX_QEMU_$(ARCH)) $(VX_INSN_BIN) $(VX_DIR)/frames.raw $(VX_INSN_FRAMES) $$path; \
	done
