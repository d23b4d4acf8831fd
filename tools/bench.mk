# tools/bench.mk: the bench harness (tools/bench/README.md). Every tools/bench/cases/<set>.c
# becomes a Cortex-M3 image build/cm3/bin/bench/<set>.elf (instructions per call, counted under
# QEMU -icount by tools/bench/cm3-count.sh) and a host program build/host/bin/bench/<set>
# (nanoseconds per call). A set named *_fixed links the fixed flight libraries and its image is
# checked for floating point like the flight image (and linked without libm); *_float links the
# float libraries and libm; any other name links both. A set written once, tools/bench/cases/
# <x>_num.c, is compiled per number system as the flight's one-source units are (-DADCS_NUM_FIXED
# into <x>_num.fixed.o, -DADCS_NUM_FLOAT into <x>_num.float.o) and gives the two sets <x>_fixed
# and <x>_float.

BENCH_NUM_SRCS := $(basename $(notdir $(wildcard tools/bench/cases/*_num.c)))
BENCH_NUM_SETS := $(foreach s,$(patsubst %_num,%,$(BENCH_NUM_SRCS)),$(s)_fixed $(s)_float)
BENCH_SETS := $(filter-out %_num,$(basename $(notdir $(wildcard tools/bench/cases/*.c)))) $(BENCH_NUM_SETS)
# The object of set $(1): cases/<set>.o, or cases/<x>_num.<fixed|float>.o of a one-source set.
bench_obj = $(OBJ)/tools/bench/cases/$(if $(filter $(1),$(BENCH_NUM_SETS)),$(patsubst %_fixed,%_num.fixed,$(patsubst %_float,%_num.float,$(1))),$(1)).o
bench_libs = $(if $(filter %_fixed,$(1)),$(FSW_LIBS_fixed),$(if $(filter %_float,$(1)),$(FSW_LIBS_float),$(FSW_LIBS_BOTH)))

$(OBJ)/tools/bench/%.o: CPPFLAGS += -Itools/bench/harness

ifeq ($(TARGET),cm3)
$(OBJ)/tools/bench/harness/%.o: CPPFLAGS += -I$(MCU_DIR) -I$(BOARD_DIR)
BENCH_CM3_HARNESS := $(OBJ)/tools/bench/harness/bench_cm3.o $(OBJ)/tools/bench/harness/bench_calib_cm3.o
BENCH_IMAGES := $(foreach s,$(BENCH_SETS),$(BIN)/bench/$(s).elf)

define bench_cm3_rule
$(BIN)/bench/$(1).elf: $(call bench_obj,$(1)) $(BENCH_CM3_HARNESS) $(call bench_libs,$(1)) $(CM3_RT) $(CM3_LDS)
	@mkdir -p $$(@D)
	$$(CC) $$(CM3_LDFLAGS) -o $$@ $(call bench_obj,$(1)) $(BENCH_CM3_HARNESS) \
	    $(call bench_libs,$(1)) $(CM3_RT) $(if $(filter %_fixed,$(1)),,-lm)
endef
$(foreach s,$(BENCH_SETS),$(eval $(call bench_cm3_rule,$(s))))

# Profiling images (tools/bench/cm3-profile.sh): the same cases and libraries, the harness built
# with BENCH_PROFILE_CALLS so that every case runs a few times only (QEMU's per-instruction log
# of a whole bench image would be gigabytes).
BENCH_PROFILE_CALLS ?= 4
BENCH_CM3_PROFILE_HARNESS := $(OBJ)/tools/bench/harness/bench_cm3_profile.o $(OBJ)/tools/bench/harness/bench_calib_cm3.o
$(OBJ)/tools/bench/harness/bench_cm3_profile.o: tools/bench/harness/bench_cm3.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -DBENCH_PROFILE_CALLS=$(BENCH_PROFILE_CALLS)u -c $< -o $@

define bench_cm3_profile_rule
$(BIN)/bench-profile/$(1).elf: $(call bench_obj,$(1)) $(BENCH_CM3_PROFILE_HARNESS) $(call bench_libs,$(1)) $(CM3_RT) $(CM3_LDS)
	@mkdir -p $$(@D)
	$$(CC) $$(CM3_LDFLAGS) -o $$@ $(call bench_obj,$(1)) $(BENCH_CM3_PROFILE_HARNESS) \
	    $(call bench_libs,$(1)) $(CM3_RT) $(if $(filter %_fixed,$(1)),,-lm)
endef
$(foreach s,$(BENCH_SETS),$(eval $(call bench_cm3_profile_rule,$(s))))

# Flash probes (tools/bench/35-routine-size.sh): tools/bench/size/<probe>.c is a main() that
# calls one routine; linked like a bench image (with --gc-sections), its flash less that of
# size/empty.c is what the routine costs an image: its code, its tables and every helper it
# pulls in (libgcc's soft-float and 64-bit division, libm). <probe> names containing _fixed
# link the fixed libraries and no libm, _float the float ones and libm.
SIZE_PROBES := $(basename $(notdir $(wildcard tools/bench/size/*.c)))
SIZE_IMAGES := $(foreach p,$(SIZE_PROBES),$(BIN)/bench-size/$(p).elf)
size_libs = $(if $(findstring _fixed,$(1)),$(FSW_LIBS_fixed),$(if $(findstring _float,$(1)),$(FSW_LIBS_float) -lm,))
define size_probe_rule
$(BIN)/bench-size/$(1).elf: $(OBJ)/tools/bench/size/$(1).o $(filter %.a,$(call size_libs,$(1))) $(CM3_RT) $(CM3_LDS)
	@mkdir -p $$(@D)
	$$(CC) $$(CM3_LDFLAGS) -o $$@ $(OBJ)/tools/bench/size/$(1).o $(call size_libs,$(1)) $(CM3_RT)
endef
$(foreach p,$(SIZE_PROBES),$(eval $(call size_probe_rule,$(p))))

.PHONY: bench-images
bench-images: $(BENCH_IMAGES) $(SIZE_IMAGES)
	@for img in $(filter %_fixed.elf,$(BENCH_IMAGES)); do \
	    NM=$(NM) bash $(CHECK_NO_FLOAT) $$img || exit 1; \
	done

# The Cortex-M3 budgets of the flight routines (tools/bench/budgets.txt: instructions, stack,
# flash; deterministic figures), asserted with the target tests.
.PHONY: bench-budgets
bench-budgets: bench-images
	@python3 tools/bench/routines.py --check tools/bench/budgets.txt
# (counted on mps2-an385's build, build/cm3: the instructions are the core's, not the board's)
ifeq ($(BOARD),mps2-an385)
target-test: bench-budgets
endif
endif

ifeq ($(TARGET),host)
BENCH_PROGRAMS := $(foreach s,$(BENCH_SETS),$(BIN)/bench/$(s))

define bench_host_rule
$(BIN)/bench/$(1): $(call bench_obj,$(1)) $(OBJ)/tools/bench/harness/bench_host.o $(call bench_libs,$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call bench_obj,$(1)) $(OBJ)/tools/bench/harness/bench_host.o \
	    $(call bench_libs,$(1)) -lm
endef
$(foreach s,$(BENCH_SETS),$(eval $(call bench_host_rule,$(s))))

.PHONY: bench-programs bench-cm3-images
bench-programs: $(BENCH_PROGRAMS)
bench-cm3-images:
	$(MAKE) CROSS_COMPILE=arm-none-eabi- cm3-images bench-images
	$(foreach b,$(filter-out mps2-an385,$(CM3_BOARDS)),$(MAKE) CROSS_COMPILE=arm-none-eabi- BOARD=$(b) cm3-images &&) true
# The bench scripts read what these build.
bench: bench-programs bench-cm3-images
endif
