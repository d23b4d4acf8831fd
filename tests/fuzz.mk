# libFuzzer targets, built with clang -fsanitize=fuzzer,address,undefined from the sources
# directly (not the gcc libraries):
#   tests/fuzz/fuzz_drv.c     the flight frame decoders and the emulated boards
#   tests/fuzz/fuzz_slcan.c   the slcan line codec of the Cortex-M3 port (fsw/slcan)
#
#   make fuzz-smoke         bounded runs (FUZZ_SMOKE_S seconds for fuzz_drv, default 20;
#                           FUZZ_SLCAN_SMOKE_S for fuzz_slcan, default 5), part of `make test`
#   make fuzz               longer runs (FUZZ_S seconds each, default 600), corpora kept in
#                           build/fuzz/corpus and build/fuzz/corpus-slcan
# A crash leaves its input in build/fuzz/ (crash-*) and fails the target.

FUZZ_CC      ?= clang
FUZZ_S       ?= 600
FUZZ_SMOKE_S ?= 20
FUZZ_DIR     := build/fuzz
FUZZ_BIN     := $(FUZZ_DIR)/fuzz_drv
FUZZ_SLCAN_SMOKE_S ?= 5
FUZZ_SLCAN_BIN  := $(FUZZ_DIR)/fuzz_slcan
FUZZ_SLCAN_SRCS := tests/fuzz/fuzz_slcan.c fsw/slcan/slcan.c
FUZZ_SRCS    := tests/fuzz/fuzz_drv.c $(wildcard fsw/drv/*.c fsw/icd/*.c fsw/core/*.c sim/boards/*.c sim/rng/*.c)

.PHONY: fuzz fuzz-smoke

$(FUZZ_BIN): $(FUZZ_SRCS) $(wildcard fsw/include/adcs/*.h sim/include/sim/*.h sim/boards/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 -g -O1 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -Ifsw/include -Isim/include \
	    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -o $@ $(FUZZ_SRCS) -lm

$(FUZZ_SLCAN_BIN): $(FUZZ_SLCAN_SRCS) fsw/include/adcs/slcan.h fsw/include/adcs/status.h
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 -g -O1 -Wall -Wextra -Werror -Ifsw/include \
	    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -o $@ $(FUZZ_SLCAN_SRCS)

fuzz-smoke: $(FUZZ_BIN) $(FUZZ_SLCAN_BIN)
	@mkdir -p $(FUZZ_DIR)/corpus
	@cd $(FUZZ_DIR) && if ./fuzz_drv -max_total_time=$(FUZZ_SMOKE_S) -max_len=1200 -seed=1 \
	    -print_final_stats=1 corpus >smoke.log 2>&1; then \
	    grep -E "^(Done|stat::number_of_executed_units)" smoke.log; \
	    echo "fuzz-smoke: no crash in $(FUZZ_SMOKE_S) s"; \
	else tail -40 smoke.log; echo "fuzz-smoke: FAILED (input in $(FUZZ_DIR)/crash-*)"; exit 1; fi
	@mkdir -p $(FUZZ_DIR)/corpus-slcan
	@cd $(FUZZ_DIR) && if ./fuzz_slcan -max_total_time=$(FUZZ_SLCAN_SMOKE_S) -max_len=256 -seed=1 \
	    -print_final_stats=1 corpus-slcan >smoke-slcan.log 2>&1; then \
	    grep -E "^(Done|stat::number_of_executed_units)" smoke-slcan.log; \
	    echo "fuzz-smoke: fuzz_slcan: no crash in $(FUZZ_SLCAN_SMOKE_S) s"; \
	else tail -40 smoke-slcan.log; echo "fuzz-smoke: fuzz_slcan FAILED (input in $(FUZZ_DIR)/crash-*)"; exit 1; fi

fuzz: $(FUZZ_BIN) $(FUZZ_SLCAN_BIN)
	@mkdir -p $(FUZZ_DIR)/corpus $(FUZZ_DIR)/corpus-slcan
	cd $(FUZZ_DIR) && ./fuzz_drv -max_total_time=$(FUZZ_S) -max_len=1200 corpus
	cd $(FUZZ_DIR) && ./fuzz_slcan -max_total_time=$(FUZZ_S) -max_len=256 corpus-slcan

# `make test` runs the bounded fuzz run before its suites.
test: fuzz-smoke
