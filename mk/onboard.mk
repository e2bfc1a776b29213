# ==== onboard: cross-tests under qemu-user, cross toolchains, load generator (owner: onboard) ====
# `make cross-test ARCH=arm64` (or armhf) builds the core test areas for the target with the
# Debian cross toolchain and runs them under qemu-user from the repository root; the last line is
# the usual `tests: N passed, N failed`. `make cross-deps` (also part of `make deps`) installs the
# toolchains, qemu-user and the target's inih. GoogleTest is built from /usr/src/googletest with
# the cross compiler (the googletest package is architecture-independent source).
DEB_PACKAGES += stress-ng googletest nlohmann-json3-dev

CROSS_ARCHES         := arm64 armhf
CROSS_TRIPLET_arm64  := aarch64-linux-gnu
CROSS_TRIPLET_armhf  := arm-linux-gnueabihf
QEMU_arm64           := qemu-aarch64
QEMU_armhf           := qemu-arm
CROSS_DEPS_ARCHES    ?= $(CROSS_ARCHES)
CROSS_DEB_PACKAGES   := qemu-user $(foreach a,$(CROSS_DEPS_ARCHES),g++-$(CROSS_TRIPLET_$(a)) libinih-dev:$(a))

# The areas that run on the target: executive and config (firmware), behaviours, P2OS (p2os and
# the fuzz corpus replay), simulated field (sim), vision, the allocation check (alloc), the
# grabber against its fake driver (v4l2), the onboard watchdog / timing / deployment units
# (onboard). Left out: alloc (10,000 whole-firmware cycles: minutes under emulation; the
# vision and behaviours areas keep their own allocation checks), cli (runs the host's binaries by path), e2e (whole trials, minutes under
# emulation), hil (real-time pty rehearsals whose timeouts assume a native CPU). Inside an
# area, a file that includes OpenCV (an oracle test) or the tools library is left out: the target
# has no OpenCV, and the tools are host-only.
CROSS_TEST_AREAS ?= firmware behaviors p2os fuzz sim vision v4l2 onboard
CROSS_TEST_AREAS := $(filter $(CROSS_TEST_AREAS),$(TEST_AREAS))
cross_src = $(shell grep -L -e 'include *<opencv2/' -e 'include *"tools/' $(wildcard tests/$(1)/*.cpp))

# Tests left out under emulation, with the reason (CROSS_FULL=1 runs them too):
#  - the exhaustive layout sweeps of the simulated field (Cells.*): minutes under qemu;
#  - the golden hashes (SimGolden.*, SimTrajectory.SeededRunsMatchTheRecordedHashes): x86's; on arm64 the
#    trajectories differ in the last bits (floating-point contraction and libm), see docs/build.md;
#  - the watchdog's 3-period stall test: qemu's timing is not the target's (run it on the board);
#  - the trial through the LD_PRELOAD V4L2 shim (V4l2ShimTrial.*): it runs the host's tools.
CROSS_FILTER_sim     := -Cells.EveryTriplet*:Cells.EveryThesis*:Cells.ThesisStart*:SimGolden.*:SimTrajectory.SeededRunsMatchTheRecordedHashes
CROSS_FILTER_onboard := -Watchdog.StalledCapture*
CROSS_FILTER_v4l2    := -V4l2ShimTrial.*
CROSS_FULL ?= 0
cross_filter = $(if $(filter 1,$(CROSS_FULL)),,$(if $(CROSS_FILTER_$(1)),--gtest_filter=$(CROSS_FILTER_$(1))))

CROSS_GTEST_SRC := /usr/src/googletest/googletest
CROSS_GTEST     := $(BUILD)/gtest/libgtest.a $(BUILD)/gtest/libgtest_main.a
CROSS_TEST_DIR  := $(BUILD)/cross-tests
CROSS_TEST_BINS := $(foreach a,$(CROSS_TEST_AREAS),$(CROSS_TEST_DIR)/test_$(a))

.PHONY: cross-test cross-test-bins cross-deps
$(BUILD)/gtest/libgtest.a: $(CROSS_GTEST_SRC)/src/gtest-all.cc
$(BUILD)/gtest/libgtest_main.a: $(CROSS_GTEST_SRC)/src/gtest_main.cc
$(CROSS_GTEST):
	@mkdir -p $(@D)
	@echo "  CXX     $< ($(ARCH))"
	$(Q)$(CXX) -std=c++17 -O1 -isystem $(CROSS_GTEST_SRC)/include -I$(CROSS_GTEST_SRC) -c $< -o $(@:.a=.o)
	$(Q)rm -f $@ && $(AR) rcs $@ $(@:.a=.o)

# Each area: the .elf built from its non-OpenCV files, and a two-line wrapper of the same name as
# the host's test binary that runs it under qemu (so tests/run_tests.sh reports it as usual).
define cross_test_rule
$(CROSS_TEST_DIR)/test_$(1).elf: $(call obj,$(call cross_src,$(1))) $(LIBS) $(CROSS_GTEST)
	@mkdir -p $$(@D)
	@echo "  LD      $$@"
	$(Q)$(CXX) $(LDFLAGS) -o $$@ $(call obj,$(call cross_src,$(1))) $(LIBS) $(INIH_LIBS) \
	    $(BUILD)/gtest/libgtest_main.a $(BUILD)/gtest/libgtest.a -lpthread
$(CROSS_TEST_DIR)/test_$(1): $(CROSS_TEST_DIR)/test_$(1).elf mk/onboard.mk onboard-force
	@printf '#!/bin/sh\nexec $(QEMU_$(ARCH)) -L /usr/$(CROSS_TRIPLET_$(ARCH)) "$$$$0.elf" $(call cross_filter,$(1)) "$$$$@"\n' >$$@
	@chmod +x $$@
endef
ifneq ($(filter $(ARCH),$(CROSS_ARCHES)),)
ifneq ($(ARCH),$(HOST_ARCH))
$(foreach a,$(CROSS_TEST_AREAS),$(eval $(call cross_test_rule,$(a))))
# Test objects use the GoogleTest headers of the source they are linked with.
$(BUILD)/obj/tests/%.o: CPPFLAGS += -isystem $(CROSS_GTEST_SRC)/include
endif
endif

# 32-bit ARM: 64-bit file offsets (large files; and readdir works under qemu-arm on a 64-bit
# host's file system, whose directory cookies do not fit 32 bits: EOVERFLOW otherwise).
ifeq ($(ARCH),armhf)
CPPFLAGS += -D_FILE_OFFSET_BITS=64
endif

cross-test-bins: $(CROSS_TEST_BINS)
.PHONY: onboard-force
onboard-force:

cross-test:
	@case " $(CROSS_ARCHES) " in *" $(ARCH) "*) ;; *) echo "cross-test: set ARCH=arm64 or ARCH=armhf"; exit 2;; esac
	@command -v $(CXX) >/dev/null && command -v $(QEMU_$(ARCH)) >/dev/null || \
	  { echo "cross-test: $(CXX) or $(QEMU_$(ARCH)) missing: run make cross-deps (as root)"; exit 2; }
	@$(MAKE) --no-print-directory ARCH=$(ARCH) firmware cross-test-bins
	@$(RUN_TESTS) $(BUILD) $(call test_order,$(CROSS_TEST_BINS))

# Installs the cross toolchains, qemu-user and the targets' inih when missing (root, Debian);
# CROSS_DEPS_ARCHES=arm64 for one target only.
cross-deps:
	@missing=""; for p in $(CROSS_DEB_PACKAGES) googletest; do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "cross-deps: installing$$missing"; \
	  for a in $(CROSS_DEPS_ARCHES); do dpkg --add-architecture $$a; done && apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >$(or $(TMPDIR),/tmp)/soccer-cross-deps.log 2>&1 || \
	    { tail -20 $(or $(TMPDIR),/tmp)/soccer-cross-deps.log; echo "cross-deps: apt-get failed"; exit 1; }; \
	fi
deps: cross-deps
# ==== end onboard ================================================================================

# ==== onboard: deployment (owner: onboard) ========================================================
# `make install PREFIX=... DESTDIR=...` (the Makefile's part installs soccer, config/ and models/
# under share/soccer) adds the systemd unit, the udev rule, the bench tools that were built
# (p2os_drive, v4l2_probe: a native build on the board has them) and a README. SYSTEMD_UNIT_DIR
# and UDEV_RULES_DIR say where units and rules go; SOCCER_CONFIG is the config the unit starts.
SYSTEMD_UNIT_DIR ?= $(PREFIX)/lib/systemd/system
UDEV_RULES_DIR   ?= /etc/udev/rules.d
SOCCER_CONFIG    ?= $(PREFIX)/share/soccer/config/robot.ini
.PHONY: install
install::
	install -d $(DESTDIR)$(SYSTEMD_UNIT_DIR) $(DESTDIR)$(UDEV_RULES_DIR)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@CONFIG@|$(SOCCER_CONFIG)|g' deploy/soccer.service.in \
	    >$(DESTDIR)$(SYSTEMD_UNIT_DIR)/soccer.service
	chmod 644 $(DESTDIR)$(SYSTEMD_UNIT_DIR)/soccer.service
	install -m 644 deploy/99-soccer.rules $(DESTDIR)$(UDEV_RULES_DIR)/99-soccer.rules
	install -m 644 docs/deploy.md $(DESTDIR)$(PREFIX)/share/soccer/README
	@for t in p2os_drive v4l2_probe; do \
	  if [ -x $(BUILD)/bin/$$t ]; then install -m 755 $(BUILD)/bin/$$t $(DESTDIR)$(PREFIX)/bin/$$t; \
	  else echo "install: $(BUILD)/bin/$$t not built (make all on the board builds it)"; fi; \
	done
# ==== end onboard deployment =====================================================================
