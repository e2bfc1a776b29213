# ==== fuzz: the P2OS emulator's command parser and dispatch (owner: hal/p2os) ====================
# libFuzzer with clang, ASan + UBSan, as the receiver target in the Makefile (FUZZ_CXX,
# FUZZ_CXXFLAGS, FUZZ_SECONDS, FUZZ_RUNS from there). `make fuzz` runs it FUZZ_SECONDS, `make
# fuzz-short` FUZZ_EMU_RUNS inputs (each simulates up to seconds of robot). Seeds in
# tests/p2os/corpus_emu (sessions using every command); new inputs in build/<arch>-fuzz/corpus_p2os_emu.
FUZZ_EMU_SRC := tests/p2os/fuzz_emu.cpp $(wildcard hal/p2os/*.cpp) $(wildcard hal/sim/world*.cpp) hal/sim/config.cpp
FUZZ_EMU_BIN := $(FUZZ_BUILD)/fuzz_p2os_emu
FUZZ_EMU_RUNS ?= 10000
FUZZ_EMU_FLAGS := $(subst -DP2OS_FUZZ_MAIN,-DP2OS_EMU_FUZZ_MAIN,$(FUZZ_CXXFLAGS)) -isystem /usr/include/eigen3

$(FUZZ_EMU_BIN): $(FUZZ_EMU_SRC) $(wildcard hal/p2os/*.hpp hal/sim/*.hpp)
	@mkdir -p $(@D) $(FUZZ_BUILD)/corpus_p2os_emu
	@echo "  FUZZ-LD $@"
	$(Q)$(FUZZ_CXX) $(FUZZ_EMU_FLAGS) $(FUZZ_EMU_SRC) -o $@

fuzz:: $(FUZZ_EMU_BIN)
	$(FUZZ_EMU_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=512 \
	    -artifact_prefix=$(FUZZ_BUILD)/emu- $(FUZZ_BUILD)/corpus_p2os_emu tests/p2os/corpus_emu

fuzz-bins:: $(FUZZ_EMU_BIN)
fuzz-short:: $(FUZZ_EMU_BIN)
	@$(FUZZ_EMU_BIN) -runs=$(FUZZ_EMU_RUNS) -max_len=256 -seed=1 -artifact_prefix=$(FUZZ_BUILD)/emu- \
	    $(FUZZ_BUILD)/corpus_p2os_emu tests/p2os/corpus_emu >$(FUZZ_BUILD)/fuzz-short-emu.log 2>&1 || \
	    { tail -40 $(FUZZ_BUILD)/fuzz-short-emu.log; echo "fuzz_p2os_emu: FAILED"; exit 1; }
	@echo "fuzz_p2os_emu: $(FUZZ_EMU_RUNS) runs, no crash"
# ==== end fuzz (p2os emulator) ===================================================================
