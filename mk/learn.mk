# ==== learn: the learner library (tools/learn), its tools and its fuzz target ======================
# libFuzzer target of the ARFF/CSV readers with clang, ASan + UBSan, as the p2os block in the
# Makefile: `make fuzz` runs it FUZZ_SECONDS, `make fuzz-short` (part of `make test`) FUZZ_RUNS
# inputs. New inputs go to build/<arch>-fuzz/corpus_arff; tests/fuzz/corpus_arff stays untouched.
FUZZ_ARFF_SRC := tests/fuzz/fuzz_arff.cpp tools/learn/arff.cpp tools/learn/csv.cpp tools/learn/text.cpp \
                 tools/learn/folds.cpp tools/learn/c45_grow.cpp tools/learn/c45_prune.cpp tools/learn/c45_print.cpp
FUZZ_ARFF_BIN := $(FUZZ_BUILD)/fuzz_arff
FUZZ_ARFF_RUNS ?= 5000

$(FUZZ_ARFF_BIN): $(FUZZ_ARFF_SRC) $(wildcard tools/learn/*.hpp)
	@mkdir -p $(@D) $(FUZZ_BUILD)/corpus_arff
	@echo "  FUZZ-LD $@"
	$(Q)$(FUZZ_CXX) $(subst -DP2OS_FUZZ_MAIN,-DLEARN_FUZZ_MAIN,$(FUZZ_CXXFLAGS)) $(FUZZ_ARFF_SRC) -o $@

fuzz:: $(FUZZ_ARFF_BIN)
	$(FUZZ_ARFF_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	    -artifact_prefix=$(FUZZ_BUILD)/ $(FUZZ_BUILD)/corpus_arff tests/fuzz/corpus_arff

fuzz-bins:: $(FUZZ_ARFF_BIN)
fuzz-short:: $(FUZZ_ARFF_BIN)
	@$(FUZZ_ARFF_BIN) -runs=$(FUZZ_ARFF_RUNS) -max_len=4096 -seed=1 -artifact_prefix=$(FUZZ_BUILD)/ \
	    $(FUZZ_BUILD)/corpus_arff tests/fuzz/corpus_arff >$(FUZZ_BUILD)/fuzz-arff-short.log 2>&1 || \
	    { tail -40 $(FUZZ_BUILD)/fuzz-arff-short.log; echo "fuzz_arff: FAILED"; exit 1; }
	@echo "fuzz_arff: $(FUZZ_ARFF_RUNS) runs, no crash"
# ==== end learn ====================================================================================
