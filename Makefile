# ADCS flight software, plant simulator and virtual-CAN HIL harness.
#
# One switch picks the toolchain (CONTRIBUTING.md point 14):
#   make                                   host build into build/host/
#   make CROSS_COMPILE=arm-none-eabi-      Cortex-M3 (fixed and float flight libraries, images)
#        [BOARD=mps2-an385|lm3s6965evb]    its board (fsw/port/mcu/board/): build/cm3/ for
#                                          mps2-an385 (the default), build/cm3-<BOARD>/ else
#   make CROSS_COMPILE=arm-linux-gnueabihf-  ARM Linux onboard computer
#   make SAN=asan                          host build under ASan + UBSan into build/host-asan/
#
# Sources are found by directory, not listed (see ARCHITECTURE.md for the layout):
#   fsw/num/fixed/*.c       the number-system layer (fsw/num/README.md): vectors, matrices,
#   fsw/num/float/*.c       quaternions, Euler angles, scalars, propagation, the IGRF kernel;
#                           fixed/ into the fixed-point library, float/ into the float library
#   fsw/<unit>/*.c          flight units, integer only (never float), into the common library
#                           used by both; a per-number-system file (_fixed.c, _float.c) outside
#                           fsw/num/ fails the build (fsw-one-layer-check) unless the check's
#                           allow-list still names it
#   fsw/<unit>/*_num.c      one source, two number systems (CONTRIBUTING.md "The number-system rule"): compiled twice against
#                           adcs/num.h, with -DADCS_NUM_FIXED into the fixed library
#                           ($(OBJ)/<unit>/<name>_num.fixed.o) and with -DADCS_NUM_FLOAT into the
#                           float library (<name>_num.float.o); every target (host, ASan,
#                           Cortex-M3, ARM Linux, target-test) gets both
#   fsw/port/<port>/*.c     one library per port (linux, mcu, fake)
#   sim/<unit>/*.c          plant library (double precision, host only)
#   hil/<unit>/*.c          harness library (host and ARM Linux)
#   <part>/app/<name>/*.c   program build/<target>/bin/adcs-<name>
#   tests/<part>/test_*.c   one cmocka test binary each, plus tests/<part>/support/*.c
# A part that needs more than this adds a fragment <part>/<part>.mk (included below).

CROSS_COMPILE ?=
SAN ?=
# Number system of the flight application images: fixed | float.
FSW_NUM ?= fixed

CC      := $(CROSS_COMPILE)gcc
AR      := $(CROSS_COMPILE)ar
SIZE    := $(CROSS_COMPILE)size
NM      := $(CROSS_COMPILE)nm
OBJCOPY := $(CROSS_COMPILE)objcopy

ifeq ($(CROSS_COMPILE),)
  TARGET     := host
  ARCH_FLAGS :=
else ifeq ($(CROSS_COMPILE),arm-none-eabi-)
  TARGET     := cm3
  ARCH_FLAGS := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
else ifeq ($(CROSS_COMPILE),arm-linux-gnueabihf-)
  TARGET     := armhf
  ARCH_FLAGS :=
else
  $(error CROSS_COMPILE=$(CROSS_COMPILE) is not a supported toolchain)
endif

ifeq ($(SAN),asan)
  SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
else ifeq ($(SAN),)
  SAN_FLAGS :=
else
  $(error SAN=$(SAN): only asan is supported)
endif

# The Cortex-M3 boards (fsw/port/mcu/board/<board>/): memory, UART, timer, watchdog.
CM3_BOARDS := mps2-an385 lm3s6965evb
BOARD ?= mps2-an385
ifeq ($(filter $(BOARD),$(CM3_BOARDS)),)
  $(error BOARD=$(BOARD): one of $(CM3_BOARDS))
endif
CM3_BOARD_SUFFIX := $(if $(filter cm3,$(TARGET)),$(if $(filter-out mps2-an385,$(BOARD)),-$(BOARD)))
BUILD := build/$(TARGET)$(CM3_BOARD_SUFFIX)$(if $(SAN),-$(SAN))
OBJ   := $(BUILD)/obj
LIB   := $(BUILD)/lib
BIN   := $(BUILD)/bin

WARN     := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT      := -O2 -g
# Include path per part, following the one-way dependencies of ARCHITECTURE.md: objects of fsw/ see
# fsw/include alone, objects of sim/ also sim/include, everything else (hil/, tests/, tools/)
# all three. fsw-include-check (below) proves that no flight object reaches another part's
# header by any path.
INC_fsw := -Ifsw/include
INC_sim := $(INC_fsw) -Isim/include
INC_all := $(INC_sim) -Ihil/include
INC      = $(INC_all)
$(OBJ)/fsw/%: INC = $(INC_fsw)
$(OBJ)/sim/%: INC = $(INC_sim)
CPPFLAGS := -MMD -MP
CFLAGS   := -std=c11 $(OPT) $(WARN) $(ARCH_FLAGS) $(SAN_FLAGS) -ffunction-sections -fdata-sections
LDFLAGS  := $(ARCH_FLAGS) $(SAN_FLAGS) -Wl,--gc-sections
ifeq ($(TARGET),host)
  CPPFLAGS += -D_DEFAULT_SOURCE
endif
# Optimisation per directory on the Cortex-M3, the only target with a flash budget (the fixed
# flight image <= 64 KiB, tests/py/test_pil.py). The kernels whose instructions
# tools/bench/budgets.txt counts one by one keep -O2: fsw/num (math, propagation, IGRF), the
# laws in fsw/ctrl, fsw/ephem. The directories below are compiled for size (-Os after -O2: the
# last -O wins): the node, the dictionary and SDO, slcan, the ports with their common layer and
# the image's loop (never in the control step),
# and the step's orchestration and bookkeeping above the kernels (core, drivers, ICD packing,
# modes, the ADCS application, the estimators), where -O2 cost some 5 KB of flash for about
# 2.5 % of the control step's instructions; the whole step stays within its budget
# (bench-budgets). One rule for every object of the
# target, so the bench images measure the objects the flight image links. A changed rule needs
# a clean build (flags are not a prerequisite): rm -rf build/cm3.
# Link-time optimisation on the same target: calls between files inline and copies nobody calls
# go (about 6 KB of the fixed image). Each function keeps the -O of its directory (GCC streams it
# with the function); one partition keeps the link deterministic; inlining may not grow a frame
# above 128 B by more than 20 % (unbounded, the control step's stack grew from 1,584 to 2,096 B);
# fat objects keep machine code in the archives for the no-float check's nm
# (tools/cross/check-no-float.sh).
ifeq ($(TARGET),cm3)
  CM3_SIZE_DIRS := fsw/od fsw/node fsw/slcan fsw/port fsw/app/cm3 \
                   fsw/core fsw/drv fsw/icd fsw/mode fsw/fdir fsw/adcs fsw/est
  $(foreach d,$(CM3_SIZE_DIRS),$(eval $(OBJ)/$(d)/%: CFLAGS += -Os))
  CM3_LTO := -flto -flto-partition=one --param=large-stack-frame=128 \
             --param=large-stack-frame-growth=20
  CFLAGS  += $(CM3_LTO) -ffat-lto-objects
  LDFLAGS += $(CM3_LTO)
endif
ifeq ($(TARGET),armhf)
  CPPFLAGS += -D_DEFAULT_SOURCE
endif

PY  := .venv/bin/python
SETUP_STAMP := build/.setup-done

# ---------------------------------------------------------------------------------------------
# Generated files follow their sources (CONTRIBUTING.md "Generated files"). A generated set is declared with
#   $(eval $(call gen_set,INPUTS,OUTPUTS,COMMAND))
# INPUTS: the source files and the generator; every file in OUTPUTS carries their stamp
# "adcs-gen: INPUT@sha256:HEX ...;" in a comment (the generator writes it with
# tools/gen/stamp.py). On every make, tools/gen/check.sh compares the stamps with the inputs'
# content (not their mtimes, so git checkouts cannot fool it); only on a mismatch (or a missing
# output) does the set get a rule, which runs COMMAND after `make setup` (the .venv) and checks
# the result, before anything is compiled (every object waits for GEN_OUTPUTS). Current sets are
# plain sources. `make gen` brings every set up to date; `make gen-check` only reports.

GEN_OUTPUTS :=
GEN_CHECKS  :=
define gen_set
GEN_OUTPUTS += $(2)
GEN_CHECKS  += bash tools/gen/check.sh $(1) -- $(2) &&
ifneq ($$(shell bash tools/gen/check.sh $(1) -- $(2) >/dev/null 2>&1 || echo stale),)
$(2) &: $(SETUP_STAMP) gen-force
	@echo "gen: the sources of $(firstword $(2)) ... changed: regenerating (commit the result)"
	$(3)
	@bash tools/gen/check.sh $(1) -- $(2)
endif
endef
.PHONY: gen gen-check gen-force
gen-force:

# The CAN interface (DBC -> C pack/unpack), the IGRF tables (coefficient file -> C tables).
$(eval $(call gen_set,fsw/icd/adcs.dbc tools/gen-icd.py,fsw/icd/adcs_icd.c fsw/include/adcs/adcs_icd.h fsw/include/adcs/adcs_icd_scale.h,$(PY) tools/gen-icd.py))
IGRF_GEN_OUTPUTS := $(foreach k,fixed float,$(foreach d,01 02 03 04 05 06 07 08 09 10 11 12 13,fsw/igrf/gen/igrf_tab_n$(d)_$(k).c) fsw/igrf/gen/igrf_tab_full_$(k).c) sim/igrf/igrf_tab_double.c
$(eval $(call gen_set,data/igrf/IGRF14.shc tools/igrf_gen.py,$(IGRF_GEN_OUTPUTS),$(PY) tools/igrf_gen.py >/dev/null))
# The Earth's reflectivity map of the plant's sun-sensor albedo (data table -> C array).
$(eval $(call gen_set,data/albedo/ceres2018_allsky_10x10.csv tools/albedo_gen.py,sim/env/albedo_tab.c,$(PY) tools/albedo_gen.py))
# The object dictionary of the onboard computer (description -> C dictionary + EDS, the ground's
# descriptors, the Python dictionary module, the constants header and module).
$(eval $(call gen_set,fsw/od/adcs_od.toml tools/od_gen.py,fsw/od/od_gen.c fsw/include/adcs/od_gen.h fsw/od/adcs_obc.eds hil/params/params_gen.inc hil/params/refusals_gen.inc tools/adcs_od.py fsw/include/adcs/consts.h tools/adcs_consts.py,$(PY) tools/od_gen.py))

gen: $(GEN_OUTPUTS)
gen-check:
	@$(GEN_CHECKS) echo "gen check: every generated file is current"

# ---------------------------------------------------------------------------------------------
# Source sets.

FSW_UNIT_DIRS := $(filter-out fsw/include/ fsw/app/,$(sort $(dir $(wildcard fsw/*/*.c))))
FSW_ALL_SRCS  := $(wildcard $(addsuffix *.c,$(FSW_UNIT_DIRS)))
# The number-system layer: fsw/num/fixed/*.c into the fixed library, fsw/num/float/*.c into the
# float one (the same file names on both sides; fsw/num/README.md). Nowhere else in fsw/ is a
# file per number system (tools/check/fsw-one-layer.sh fails the build on one).
FSW_FIXED_SRCS  := $(wildcard fsw/num/fixed/*.c)
FSW_FLOAT_SRCS  := $(wildcard fsw/num/float/*.c)
FSW_NUM_SRCS    := $(filter %_num.c,$(FSW_ALL_SRCS))
FSW_COMMON_SRCS := $(filter-out %_fixed.c %_float.c %_num.c,$(FSW_ALL_SRCS))

SIM_SRCS := $(filter-out sim/app/%,$(wildcard sim/*/*.c))
HIL_SRCS := $(filter-out hil/app/%,$(wildcard hil/*/*.c))

objs = $(patsubst %.c,$(OBJ)/%.o,$(1))
# The objects of one-source files $(1) in number system $(2) (fixed | float).
num_objs = $(patsubst %.c,$(OBJ)/%.$(2).o,$(1))

LIB_FSW_COMMON := $(LIB)/libadcs_fsw_common.a
LIB_FSW_FIXED  := $(LIB)/libadcs_fsw_fixed.a
LIB_FSW_FLOAT  := $(LIB)/libadcs_fsw_float.a
LIB_SIM        := $(LIB)/libadcs_sim.a
LIB_HIL        := $(LIB)/libadcs_hil.a
# The flight libraries of one number system, in link order.
FSW_LIBS_fixed := $(LIB_FSW_FIXED) $(LIB_FSW_COMMON)
FSW_LIBS_float := $(LIB_FSW_FLOAT) $(LIB_FSW_COMMON)
FSW_LIBS_BOTH  := $(LIB_FSW_FIXED) $(LIB_FSW_FLOAT) $(LIB_FSW_COMMON)

# One library per port directory: fsw/port/<p>/*.c -> libadcs_port_<p>.a
PORTS := $(notdir $(patsubst %/,%,$(sort $(dir $(wildcard fsw/port/*/*.c)))))
port_lib = $(LIB)/libadcs_port_$(1).a
# The port library of port $(1) if that port has sources yet, else nothing.
port_lib_if = $(if $(filter $(1),$(PORTS)),$(call port_lib,$(1)))

$(LIB_FSW_COMMON): $(call objs,$(FSW_COMMON_SRCS))
$(LIB_FSW_FIXED):  $(call objs,$(FSW_FIXED_SRCS)) $(call num_objs,$(FSW_NUM_SRCS),fixed)
$(LIB_FSW_FLOAT):  $(call objs,$(FSW_FLOAT_SRCS)) $(call num_objs,$(FSW_NUM_SRCS),float)
$(LIB_SIM):        $(call objs,$(SIM_SRCS))
$(LIB_HIL):        $(call objs,$(HIL_SRCS))
$(foreach p,$(PORTS),$(eval $(call port_lib,$(p)): $(call objs,$(wildcard fsw/port/$(p)/*.c))))

$(LIB)/%.a:
	@mkdir -p $(@D)
	@rm -f $@
	$(AR) rcs $@ $^

$(OBJ)/%.o: %.c | $(GEN_OUTPUTS)
	@mkdir -p $(@D)
	$(CC) $(INC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

# A one-source file, once per number system (adcs/num.h).
$(OBJ)/%.fixed.o: %.c | $(GEN_OUTPUTS)
	@mkdir -p $(@D)
	$(CC) $(INC) $(CPPFLAGS) -DADCS_NUM_FIXED $(CFLAGS) -c $< -o $@

$(OBJ)/%.float.o: %.c | $(GEN_OUTPUTS)
	@mkdir -p $(@D)
	$(CC) $(INC) $(CPPFLAGS) -DADCS_NUM_FLOAT $(CFLAGS) -c $< -o $@

$(OBJ)/%.o: %.S
	@mkdir -p $(@D)
	$(CC) $(INC) $(CPPFLAGS) $(ARCH_FLAGS) -c $< -o $@

# ---------------------------------------------------------------------------------------------
# Programs: <part>/app/<name>/*.c -> $(BIN)/adcs-<name>. What each part may link follows the
# one-way dependencies of ARCHITECTURE.md.

HOST_LIBS := -lm
APP_LIBS_fsw = $(FSW_LIBS_$(FSW_NUM)) $(if $(filter cm3,$(TARGET)),$(call port_lib_if,mcu),$(call port_lib_if,linux))
APP_LIBS_sim = $(LIB_SIM) $(LIB_FSW_COMMON) $(HOST_LIBS)
APP_LIBS_hil = $(LIB_HIL) $(LIB_SIM) $(FSW_LIBS_BOTH) $(call port_lib_if,linux) $(HOST_LIBS)
# A program may name its own (APP_LIBS_<dir>): adcs-sil has its flight node in the process and no
# bus, so no port (tests/py/test_part_cycles.py).
APP_LIBS_hil/app/sil = $(LIB_HIL) $(LIB_SIM) $(FSW_LIBS_BOTH) $(HOST_LIBS)
app_libs = $(or $(APP_LIBS_$(1)),$(APP_LIBS_$(call app_part,$(1))))

# fsw/app/cm3 is the Cortex-M3 flight image, which fsw/fsw.mk links on the mcu port.
APP_DIRS := $(filter-out fsw/app/cm3,$(patsubst %/,%,$(sort $(dir $(wildcard fsw/app/*/*.c sim/app/*/*.c hil/app/*/*.c)))))
app_part = $(firstword $(subst /, ,$(1)))
app_bin  = $(BIN)/adcs-$(notdir $(1))

define app_rule
$(call app_bin,$(1)): $(call objs,$(wildcard $(1)/*.c)) $(filter %.a,$(call app_libs,$(1)))
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call objs,$(wildcard $(1)/*.c)) $(call app_libs,$(1))
endef
ifeq ($(TARGET),host)
  HOST_APPS := $(APP_DIRS)
else ifeq ($(TARGET),armhf)
  HOST_APPS := $(filter fsw/app/%,$(APP_DIRS))
else
  HOST_APPS :=
endif
$(foreach a,$(HOST_APPS),$(eval $(call app_rule,$(a))))
APPS := $(foreach a,$(HOST_APPS),$(call app_bin,$(a)))

# ---------------------------------------------------------------------------------------------
# Unit tests (cmocka): tests/<part>/test_<unit>.c -> $(BIN)/tests/<part>/test_<unit>

TEST_LIBS_fsw = $(FSW_LIBS_BOTH) $(call port_lib_if,fake)
TEST_LIBS_sim = $(LIB_SIM) $(FSW_LIBS_BOTH) $(HOST_LIBS)
TEST_LIBS_hil = $(LIB_HIL) $(LIB_SIM) $(FSW_LIBS_BOTH) $(call port_lib_if,fake) $(call port_lib_if,linux) $(HOST_LIBS)

TEST_SRCS := $(wildcard tests/fsw/test_*.c tests/sim/test_*.c tests/hil/test_*.c)
test_bin  = $(BIN)/$(basename $(1))

define test_rule
$(call test_bin,$(1)): $(call objs,$(1) $(wildcard $(dir $(1))support/*.c)) $(filter %.a,$(TEST_LIBS_$(word 2,$(subst /, ,$(1)))))
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call objs,$(1) $(wildcard $(dir $(1))support/*.c)) $(TEST_LIBS_$(word 2,$(subst /, ,$(1)))) -lcmocka -lm
endef
ifneq ($(TARGET),cm3)
$(foreach t,$(TEST_SRCS),$(eval $(call test_rule,$(t))))
endif
TEST_BINS := $(foreach t,$(TEST_SRCS),$(call test_bin,$(t)))

# ---------------------------------------------------------------------------------------------
# Fragments of parts that need more than the rules above.
-include $(sort $(wildcard fsw/*.mk sim/*.mk hil/*.mk tests/*.mk tools/*.mk))

# ---------------------------------------------------------------------------------------------
# Top-level targets.

.PHONY: all libs test unit-test target-test py-test cross cm3-images bench demo docs setup clean figures
.DEFAULT_GOAL := all

LIBS := $(LIB_FSW_COMMON) $(LIB_FSW_FIXED) $(LIB_FSW_FLOAT) \
        $(if $(filter host,$(TARGET)),$(LIB_SIM)) \
        $(if $(filter cm3,$(TARGET)),,$(LIB_HIL)) \
        $(foreach p,$(PORTS),$(if $(filter cm3,$(TARGET)),$(if $(filter mcu fake,$(p)),$(call port_lib,$(p))),$(if $(filter mcu,$(p)),,$(call port_lib,$(p)))))

all: $(LIBS) $(APPS) $(if $(filter cm3,$(TARGET)),,$(TEST_BINS)) fsw-include-check fsw-one-layer-check
libs: $(LIBS)

# fsw/ includes nothing of sim/ or hil/: tools/check/fsw-includes.sh reads the dependency files
# of every flight object this build made and fails on a header of another part, whatever path
# reached it. Before trusting it the build shows both defences working on canaries: a plant
# header does not even compile with fsw's include path (tools/check/fsw_include_canary.c), and
# relative includes that get past it are named by the check (fsw_include_canary_rel.c).
.PHONY: fsw-include-check fsw-include-canary
FSW_INC_CANARY := $(BUILD)/canary/fsw_include
fsw-include-canary:
	@mkdir -p $(dir $(FSW_INC_CANARY))
	@if $(CC) $(INC_fsw) -fsyntax-only tools/check/fsw_include_canary.c >$(FSW_INC_CANARY).log 2>&1 \
	        || ! grep -q 'sim/rng.h' $(FSW_INC_CANARY).log; then \
	    echo "fsw include path: BROKEN, a plant header compiles with $(INC_fsw) (or failed otherwise):" >&2; \
	    cat $(FSW_INC_CANARY).log >&2; exit 1; fi
	@$(CC) $(INC_fsw) -MM -MT canary.o -MF $(FSW_INC_CANARY).d tools/check/fsw_include_canary_rel.c
	@bash tools/check/fsw-includes.sh $(FSW_INC_CANARY).d >/dev/null 2>$(FSW_INC_CANARY).log; rc=$$?; \
	if [ $$rc -eq 1 ] && grep -q ' sim/include/sim/rng.h$$' $(FSW_INC_CANARY).log \
	        && grep -q ' hil/include/hil/bus.h$$' $(FSW_INC_CANARY).log; then \
	    echo "fsw include check: the canaries fail as they must (tools/check/fsw_include_canary*.c)"; \
	else \
	    echo "fsw include check: BROKEN, status $$rc on the canary $(FSW_INC_CANARY).d:" >&2; \
	    cat $(FSW_INC_CANARY).log >&2; exit 1; fi

fsw-include-check: fsw-include-canary $(LIBS) $(APPS)
	@bash tools/check/fsw-includes.sh $$(find $(OBJ)/fsw -name '*.d' | sort)

# Code per number system lives in fsw/num/ only: tools/check/fsw-one-layer.sh fails on a
# *_fixed.c / *_float.c outside it that its allow-list (tools/check/fsw-one-layer-allow.txt,
# today's files, each to go) does not name. Before trusting it the build shows it failing on a
# canary tree with a stray fsw/x/y_fixed.c beside an allowed and a layer file.
.PHONY: fsw-one-layer-check fsw-one-layer-canary
FSW_ONE_LAYER_CANARY := $(BUILD)/canary/one_layer
fsw-one-layer-canary:
	@rm -rf $(FSW_ONE_LAYER_CANARY) && mkdir -p $(FSW_ONE_LAYER_CANARY)/fsw/x $(FSW_ONE_LAYER_CANARY)/fsw/a \
	    $(FSW_ONE_LAYER_CANARY)/fsw/num/fixed
	@touch $(FSW_ONE_LAYER_CANARY)/fsw/x/y_fixed.c $(FSW_ONE_LAYER_CANARY)/fsw/a/b_float.c \
	    $(FSW_ONE_LAYER_CANARY)/fsw/num/fixed/vec3.c
	@echo fsw/a/b_float.c > $(FSW_ONE_LAYER_CANARY)/allow.txt
	@bash tools/check/fsw-one-layer.sh $(FSW_ONE_LAYER_CANARY) $(FSW_ONE_LAYER_CANARY)/allow.txt \
	    >/dev/null 2>$(FSW_ONE_LAYER_CANARY).log; rc=$$?; \
	if [ $$rc -eq 1 ] && [ "$$(grep -c . $(FSW_ONE_LAYER_CANARY).log)" = 1 ] \
	        && grep -q ' fsw/x/y_fixed.c is a per-number-system file' $(FSW_ONE_LAYER_CANARY).log; then \
	    echo "fsw one-layer check: the stray fsw/x/y_fixed.c of the canary fails it as it must"; \
	else \
	    echo "fsw one-layer check: BROKEN, status $$rc on the canary $(FSW_ONE_LAYER_CANARY):" >&2; \
	    cat $(FSW_ONE_LAYER_CANARY).log >&2; exit 1; fi

fsw-one-layer-check: fsw-one-layer-canary
	@bash tools/check/fsw-one-layer.sh

# Installs Debian packages and the pinned Python environment, skipping what is there.
setup: $(SETUP_STAMP)
$(SETUP_STAMP): tools/setup.sh requirements.txt pyproject.toml
	bash tools/setup.sh
	@mkdir -p build
	@touch $@

# The README's test command: every suite. The host build first, then the suites of TEST_SUITES
# side by side (tools/run-suites.sh; their builds share one make -j, TEST_MAKE_JOBS unless the
# caller gave -j), then the Python tests (tools/run-pytest.sh, which needs the images built).
# Each suite's runner runs its tests TEST_JOBS at a time (default: the number of CPUs).
TEST_MAKE_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
TEST_SUITES += unit-test asan-unit-test target-test
test: setup
	+@case " $$MAKEFLAGS " in *" -j"*) j= ;; *) j=-j$(TEST_MAKE_JOBS) ;; esac; \
	    $(MAKE) $$j test-suites
	$(MAKE) py-test
	@echo "make test: all suites passed"

.PHONY: test-suites asan-unit-test
test-suites: setup
	$(MAKE) all
	+@bash tools/run-suites.sh $(foreach s,$(TEST_SUITES),"$(MAKE) $(s)")

asan-unit-test:
	$(MAKE) SAN=asan unit-test

unit-test: all
	@bash tools/run-unit-tests.sh $(TEST_BINS)

py-test: setup all
	@bash tools/run-pytest.sh

cross:
	$(foreach b,$(CM3_BOARDS),$(MAKE) CROSS_COMPILE=arm-none-eabi- BOARD=$(b) cm3-images &&) true
	$(MAKE) CROSS_COMPILE=arm-linux-gnueabihf- all

# The README figures from runs: every figure's measure commands (figures.json; FIGURES="a b"
# for some of them), then the blocks rewritten (tools/figures.py). Some of the commands take
# long (the 100-run campaign, fuzz-long, the PIL bench): an hour or more in all.
.PHONY: figures
figures: setup all
	$(MAKE) CROSS_COMPILE=arm-none-eabi- cm3-images bench-images
	$(PY) tools/figures.py measure $(FIGURES)
	$(PY) tools/figures.py update

# Figures: every script in tools/bench/ in name order; prints, never fails on a time.
bench: setup all
	@bash tools/bench.sh

# The generated references (docs/reference/: the object dictionary, the ICD, the scenario keys,
# the programs' options) from their sources; the API reference of the public flight headers.
docs: setup all
	$(PY) tools/docs_gen.py
	$(PY) tools/doxygen/api.py

# The attitude demo (Euler angles of a tumbling body in the three sequences).
demo: setup all
	@bash tools/demo.sh

clean:
	rm -rf build

-include $(shell find $(OBJ) -name '*.d' 2>/dev/null)
