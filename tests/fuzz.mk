# libFuzzer target over the flight frame decoders and the emulated boards (tests/fuzz/fuzz_drv.c),
# built with clang -fsanitize=fuzzer,address,undefined from the sources directly (not the gcc
# libraries).
#
#   make fuzz-smoke         bounded run (FUZZ_SMOKE_S seconds, default 20), part of `make test`
#   make fuzz               longer run (FUZZ_S seconds, default 600), corpus kept in
#                           build/fuzz/corpus
# A crash leaves its input in build/fuzz/ (crash-*) and fails the target.

FUZZ_CC      ?= clang
FUZZ_S       ?= 600
FUZZ_SMOKE_S ?= 20
FUZZ_DIR     := build/fuzz
FUZZ_BIN     := $(FUZZ_DIR)/fuzz_drv
FUZZ_SRCS    := tests/fuzz/fuzz_drv.c $(wildcard fsw/drv/*.c fsw/icd/*.c fsw/core/*.c sim/boards/*.c sim/rng/*.c)

.PHONY: fuzz fuzz-smoke

$(FUZZ_BIN): $(FUZZ_SRCS) $(wildcard fsw/include/adcs/*.h sim/include/sim/*.h sim/boards/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 -g -O1 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -Ifsw/include -Isim/include \
	    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -o $@ $(FUZZ_SRCS) -lm

fuzz-smoke: $(FUZZ_BIN)
	@mkdir -p $(FUZZ_DIR)/corpus
	@cd $(FUZZ_DIR) && if ./fuzz_drv -max_total_time=$(FUZZ_SMOKE_S) -max_len=1200 -seed=1 \
	    -print_final_stats=1 corpus >smoke.log 2>&1; then \
	    grep -E "^(Done|stat::number_of_executed_units)" smoke.log; \
	    echo "fuzz-smoke: no crash in $(FUZZ_SMOKE_S) s"; \
	else tail -40 smoke.log; echo "fuzz-smoke: FAILED (input in $(FUZZ_DIR)/crash-*)"; exit 1; fi

fuzz: $(FUZZ_BIN)
	@mkdir -p $(FUZZ_DIR)/corpus
	cd $(FUZZ_DIR) && ./fuzz_drv -max_total_time=$(FUZZ_S) -max_len=1200 corpus

# `make test` runs the bounded fuzz run before its suites.
test: fuzz-smoke
