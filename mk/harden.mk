# ==== fuzz: config reader, J48 model reader, V4L2 frame conversion (owner: hardening) ============
# libFuzzer with clang, ASan + UBSan, as the P2OS block in the Makefile (FUZZ_CXX, FUZZ_BUILD,
# FUZZ_SECONDS). Each target is tests/fuzz/fuzz_NAME.cpp compiled with exactly the sources it
# exercises; seeds in tests/fuzz/corpus_NAME (kept untouched), new inputs in
# build/<arch>-fuzz/corpus_NAME, crashes as build/<arch>-fuzz/NAME-crash-*.
#   make fuzz          every target for FUZZ_SECONDS (default 60) each
#   make fuzz-short    a bounded, seeded run of each (part of make test, a few seconds each)
#   make fuzz-long     FUZZ_LONG_RUNS (default 10 million) executions of each, niced: the runs
#                      recorded in docs/reliability.md
HARDEN_FUZZ        := ini j48 v4l2
HARDEN_FUZZ_FLAGS  := $(filter-out -DP2OS_FUZZ_MAIN,$(FUZZ_CXXFLAGS)) -DHARDEN_FUZZ_MAIN
FUZZ_SRC_ini       := tests/fuzz/fuzz_ini.cpp firmware/config.cpp firmware/config_paths.cpp firmware/ini_text.cpp util/read_file.cpp \
                      vision/config_text.cpp vision/vision_config.cpp
FUZZ_SRC_j48       := tests/fuzz/fuzz_j48.cpp $(wildcard behaviors/j48*.cpp) behaviors/line_schema.cpp util/read_file.cpp
FUZZ_SRC_v4l2      := tests/fuzz/fuzz_v4l2.cpp hal/v4l2/convert.cpp
# Test-side headers a target includes (the sources above are what it is compiled from).
FUZZ_HDR_j48       := tests/behaviors/j48_schemas.hpp
FUZZ_MAXLEN_ini    := 8192
FUZZ_MAXLEN_j48    := 8192
FUZZ_MAXLEN_v4l2   := 4096
# The pixel loops' comparisons made trace-cmp half of each run; the layout fields are plain
# u32s the fuzzer mutates well without it.
FUZZ_EXTRA_v4l2    := -fno-sanitize-coverage=trace-cmp
# Short runs: executions per target in make test (seeded, so the same inputs every time).
FUZZ_SHORT_ini     ?= 20000
FUZZ_SHORT_j48     ?= 20000
FUZZ_SHORT_v4l2    ?= 10000
FUZZ_LONG_RUNS     ?= 10000000

define harden_fuzz_rule
$(FUZZ_BUILD)/fuzz_$(1): $(FUZZ_SRC_$(1)) $(FUZZ_HDR_$(1)) mk/harden.mk $(wildcard firmware/*.hpp behaviors/*.hpp vision/*.hpp hal/v4l2/*.hpp util/*.hpp)
	@mkdir -p $$(@D) $(FUZZ_BUILD)/corpus_$(1)
	@echo "  FUZZ-LD $$@"
	$(Q)$(FUZZ_CXX) $(HARDEN_FUZZ_FLAGS) $(FUZZ_EXTRA_$(1)) $(FUZZ_SRC_$(1)) -o $$@

fuzz:: $(FUZZ_BUILD)/fuzz_$(1)
	$(FUZZ_BUILD)/fuzz_$(1) -max_total_time=$(FUZZ_SECONDS) -max_len=$(FUZZ_MAXLEN_$(1)) \
	    -artifact_prefix=$(FUZZ_BUILD)/$(1)- $(FUZZ_BUILD)/corpus_$(1) tests/fuzz/corpus_$(1)

# The short run starts from the seeds only (not the grown corpus), so make test is repeatable.
fuzz-bins:: $(FUZZ_BUILD)/fuzz_$(1)
fuzz-short:: $(FUZZ_BUILD)/fuzz_$(1)
	@mkdir -p $(FUZZ_BUILD)/short_$(1) && rm -f $(FUZZ_BUILD)/short_$(1)/*
	@$(FUZZ_BUILD)/fuzz_$(1) -runs=$(FUZZ_SHORT_$(1)) -seed=1 -max_len=$(FUZZ_MAXLEN_$(1)) \
	    -artifact_prefix=$(FUZZ_BUILD)/$(1)- $(FUZZ_BUILD)/short_$(1) tests/fuzz/corpus_$(1) \
	    >$(FUZZ_BUILD)/fuzz-short-$(1).log 2>&1 || \
	    { tail -40 $(FUZZ_BUILD)/fuzz-short-$(1).log; echo "fuzz_$(1): FAILED"; exit 1; }
	@echo "fuzz_$(1): $(FUZZ_SHORT_$(1)) runs, no crash"

.PHONY: fuzz-long-$(1)
fuzz-long-$(1): $(FUZZ_BUILD)/fuzz_$(1)
	nice -n 10 $(FUZZ_BUILD)/fuzz_$(1) -runs=$(FUZZ_LONG_RUNS) -seed=1 -max_len=$(FUZZ_MAXLEN_$(1)) \
	    -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/$(1)- $(FUZZ_BUILD)/corpus_$(1) tests/fuzz/corpus_$(1)
endef
$(foreach t,$(HARDEN_FUZZ),$(eval $(call harden_fuzz_rule,$(t))))

.PHONY: fuzz-long
fuzz-long: $(foreach t,$(HARDEN_FUZZ),fuzz-long-$(t))
# ==== end fuzz (hardening) =======================================================================
