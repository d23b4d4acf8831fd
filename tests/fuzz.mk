# libFuzzer targets (tests/README.md "Fuzzing"). Every tests/fuzz/fuzz_<name>.c is a target:
# it defines LLVMFuzzerTestOneInput and may call anything of fsw/, sim/ and hil/ (all their
# unit sources are compiled once with clang -fsanitize=fuzzer-no-link,address,undefined into
# one archive, build/fuzz/libunits.a; a target links what it uses). A new parser adds its file
# and nothing else. Optional per target, next to it:
#   tests/fuzz/corpus/<name>/   the committed corpus: minimised, replayed by `make test`
#   tests/fuzz/fuzz_<name>.dict a libFuzzer dictionary
#   a line "FUZZ_MAX_LEN <n>" in the source: the longest input (default 4096 bytes)
#   a line "FUZZ_LONG_RUNS <n>" in the source: its fuzz-long executions (default FUZZ_LONG_RUNS)
#
#   make fuzz-replay   every corpus input through its target once (-runs=0): a regression
#   make fuzz-smoke    fuzz-replay, then FUZZ_SMOKE_S seconds (default 20) of fuzzing shared
#                      among the targets; part of `make test`
#   make fuzz          FUZZ_S seconds (default 600) per target
#   make fuzz-long     FUZZ_LONG_RUNS executions per target (default 10^7); prints executions
#                      and wall time per target (build/fuzz/long-<name>.log) and records them
#                      for tools/figures.py (build/results/fuzz-long.json, tests/README.md)
#   make fuzz-merge    merges what the runs found (build/fuzz/corpus/<name>) into the committed
#                      corpus, minimised (libFuzzer -set_cover_merge=1: a greedy smallest set
#                      with the same coverage); commit tests/fuzz/corpus afterwards
# A crash leaves its input in build/fuzz/ (crash-*) and fails the target; once the bug is fixed,
# add the input to the target's corpus as regress-<what> (fuzz-merge keeps regress-* files), so
# it is replayed from then on.

FUZZ_CC        ?= clang
FUZZ_S         ?= 600
FUZZ_SMOKE_S   ?= 20
FUZZ_LONG_RUNS ?= 10000000
FUZZ_DIR       := build/fuzz
FUZZ_TARGETS   := $(sort $(patsubst tests/fuzz/fuzz_%.c,%,$(wildcard tests/fuzz/fuzz_*.c)))
FUZZ_BINS      := $(addprefix $(FUZZ_DIR)/fuzz_,$(FUZZ_TARGETS))

FUZZ_CFLAGS := -std=c11 -g -O1 -Wall -Wextra -Werror -D_DEFAULT_SOURCE \
               -Ifsw/include -Isim/include -Ihil/include -Ifsw/port/linux/include -DFSW_IGRF_DEGREE_2D=$(IGRF_DEG2) \
               -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_UNIT_SRCS := $(filter-out %_num.c,$(FSW_ALL_SRCS)) $(FSW_FIXED_SRCS) $(FSW_FLOAT_SRCS) $(wildcard fsw/igrf/gen/*.c) $(SIM_SRCS) $(HIL_SRCS)
# one-source units (adcs/num.h) once per number system, as in the flight libraries
FUZZ_UNIT_OBJS := $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(FUZZ_UNIT_SRCS)) \
                  $(patsubst %.c,$(FUZZ_DIR)/obj/%.fixed.o,$(FSW_NUM_SRCS)) \
                  $(patsubst %.c,$(FUZZ_DIR)/obj/%.float.o,$(FSW_NUM_SRCS))
FUZZ_LIB       := $(FUZZ_DIR)/libunits.a

.PHONY: fuzz fuzz-smoke fuzz-replay fuzz-long fuzz-merge fuzz-build

$(FUZZ_DIR)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/%.fixed.o: %.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -DADCS_NUM_FIXED -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/%.float.o: %.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -DADCS_NUM_FLOAT -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_LIB): $(FUZZ_UNIT_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(FUZZ_DIR)/fuzz_%: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o $(FUZZ_LIB)
	$(FUZZ_CC) -fsanitize=fuzzer,address,undefined -o $@ $< $(FUZZ_LIB) -lerfa -lm

fuzz-build: $(FUZZ_BINS)
# The targets' objects are kept (not intermediates of the chained pattern rules).
.SECONDARY: $(patsubst %,$(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o,$(FUZZ_TARGETS))

-include $(shell find $(FUZZ_DIR)/obj -name '*.d' 2>/dev/null)

# The options of target $$t (shell code in the recipes): its dictionary and its longest input.
FUZZ_OPTS_SH = $$([ -f tests/fuzz/fuzz_$$t.dict ] && echo -dict=tests/fuzz/fuzz_$$t.dict) \
    -max_len=$$(sed -n 's/.*FUZZ_MAX_LEN \([0-9][0-9]*\).*/\1/p' tests/fuzz/fuzz_$$t.c | grep . || echo 4096)

# Replay: each committed input once; a target without a corpus runs on an empty input.
fuzz-replay: $(FUZZ_BINS)
	@set -e; for t in $(FUZZ_TARGETS); do \
	    c=tests/fuzz/corpus/$$t; mkdir -p $$c; \
	    if ! $(FUZZ_DIR)/fuzz_$$t -runs=0 $$c >$(FUZZ_DIR)/replay-$$t.log 2>&1; then \
	        tail -30 $(FUZZ_DIR)/replay-$$t.log; echo "fuzz-replay: $$t FAILED"; exit 1; fi; \
	    echo "fuzz-replay: $$t: $$(ls $$c | wc -l) inputs, no crash"; \
	done

# Bounded fuzzing shared among the targets, on top of the committed corpus (new inputs go to
# build/fuzz/corpus/<name>, not into the repository).
fuzz-smoke: fuzz-replay
	@set -e; n=$(words $(FUZZ_TARGETS)); s=$$(( $(FUZZ_SMOKE_S) / n )); [ $$s -ge 1 ] || s=1; \
	for t in $(FUZZ_TARGETS); do \
	    mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	    if $(FUZZ_DIR)/fuzz_$$t -max_total_time=$$s -seed=1 -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_DIR)/ $(FUZZ_OPTS_SH) \
	        $(FUZZ_DIR)/corpus/$$t tests/fuzz/corpus/$$t >$(FUZZ_DIR)/smoke-$$t.log 2>&1; then \
	        echo "fuzz-smoke: $$t: $$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZ_DIR)/smoke-$$t.log) runs in $$s s, no crash"; \
	    else tail -40 $(FUZZ_DIR)/smoke-$$t.log; echo "fuzz-smoke: $$t FAILED (input in $(FUZZ_DIR)/crash-*)"; exit 1; fi; \
	done

fuzz: $(FUZZ_BINS)
	@set -e; for t in $(FUZZ_TARGETS); do mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	    $(FUZZ_DIR)/fuzz_$$t -max_total_time=$(FUZZ_S) -artifact_prefix=$(FUZZ_DIR)/ \
	        $(FUZZ_OPTS_SH) $(FUZZ_DIR)/corpus/$$t tests/fuzz/corpus/$$t; done

fuzz-long: $(FUZZ_BINS)
	@set -e; for t in $(FUZZ_TARGETS); do mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	    s0=$$(date +%s); \
	    runs=$$(sed -n 's/.*FUZZ_LONG_RUNS \([0-9][0-9]*\).*/\1/p' tests/fuzz/fuzz_$$t.c | grep . || echo $(FUZZ_LONG_RUNS)); \
	    if ! $(FUZZ_DIR)/fuzz_$$t -runs=$$runs -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_DIR)/ $(FUZZ_OPTS_SH) \
	        $(FUZZ_DIR)/corpus/$$t tests/fuzz/corpus/$$t >$(FUZZ_DIR)/long-$$t.log 2>&1; then \
	        tail -40 $(FUZZ_DIR)/long-$$t.log; echo "fuzz-long: $$t FAILED"; exit 1; fi; \
	    n=$$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZ_DIR)/long-$$t.log); \
	    w=$$(( $$(date +%s) - s0 )); \
	    echo "fuzz-long: $$t: $$n executions in $$w s wall, no crash"; \
	    $(PY) tools/figures.py record fuzz-long $${t}_runs=$$n $${t}_wall_s=$$w \
	        $${t}_per_s=$$(( n / (w > 0 ? w : 1) )) >/dev/null; \
	done

fuzz-merge: $(FUZZ_BINS)
	@set -e; for t in $(FUZZ_TARGETS); do \
	    mkdir -p tests/fuzz/corpus/$$t $(FUZZ_DIR)/corpus/$$t; rm -rf $(FUZZ_DIR)/merged-$$t; \
	    mkdir -p $(FUZZ_DIR)/merged-$$t; \
	    $(FUZZ_DIR)/fuzz_$$t -set_cover_merge=1 $(FUZZ_OPTS_SH) $(FUZZ_DIR)/merged-$$t \
	        tests/fuzz/corpus/$$t $(FUZZ_DIR)/corpus/$$t >$(FUZZ_DIR)/merge-$$t.log 2>&1; \
	    cp tests/fuzz/corpus/$$t/regress-* $(FUZZ_DIR)/merged-$$t/ 2>/dev/null || true; \
	    rm -rf tests/fuzz/corpus/$$t; mv $(FUZZ_DIR)/merged-$$t tests/fuzz/corpus/$$t; \
	    echo "fuzz-merge: $$t: $$(ls tests/fuzz/corpus/$$t | wc -l) inputs, $$(cat tests/fuzz/corpus/$$t/* | wc -c) bytes"; \
	done

# `make test` replays the corpus and runs the bounded fuzzing beside its other suites.
TEST_SUITES += fuzz-smoke
