# IGRF tables (tools/igrf_gen.py writes fsw/igrf/gen/; the directory is below the depth the
# top-level Makefile scans, so this fragment decides which tables each library carries).
#
#   FSW_IGRF_DEGREE   degree N (1..13) of the flight image's table. Cortex-M3 libraries carry
#                     only this degree (fixed and float); host and ARM Linux libraries carry
#                     every degree plus the full-span 1900-2030 degree-13 table for the tests
#                     and adcs-igrf. Switching the degree re-archives the Cortex-M3 flight
#                     libraries (the degree last archived is kept in $(OBJ)/fsw/igrf/degree);
#                     objects that use IGRF_TAB_*_FLIGHT need `make clean` (flags are not tracked).
#   make igrf-table   prints the truncation table: RMS and max error of degree 1..12 against 13
#                     over a 500 km shell, and the Cortex-M3 flash of each degree's fixed table
#                     (tools/igrf_truncation.py).

FSW_IGRF_DEGREE ?= 8
IGRF_DEG2 := $(shell printf '%02d' $(FSW_IGRF_DEGREE))
ifeq ($(filter $(IGRF_DEG2),01 02 03 04 05 06 07 08 09 10 11 12 13),)
  $(error FSW_IGRF_DEGREE=$(FSW_IGRF_DEGREE) must be 1..13)
endif
CPPFLAGS += -DFSW_IGRF_DEGREE_2D=$(IGRF_DEG2)

ifeq ($(TARGET),cm3)
  IGRF_TAB_DEGREES := $(IGRF_DEG2)
  IGRF_TAB_FULL :=
  # A library archived for another degree is out of date although its objects are not newer.
  IGRF_DEG_STAMP := $(OBJ)/fsw/igrf/degree
  ifneq ($(shell cat $(IGRF_DEG_STAMP) 2>/dev/null),$(IGRF_DEG2))
    $(shell mkdir -p $(OBJ)/fsw/igrf && rm -f $(LIB_FSW_FIXED) $(LIB_FSW_FLOAT) && echo $(IGRF_DEG2) > $(IGRF_DEG_STAMP))
  endif
else
  IGRF_TAB_DEGREES := 01 02 03 04 05 06 07 08 09 10 11 12 13
  IGRF_TAB_FULL := full
endif
IGRF_TAB_FIXED_SRCS := $(foreach d,$(addprefix n,$(IGRF_TAB_DEGREES)) $(IGRF_TAB_FULL),fsw/igrf/gen/igrf_tab_$(d)_fixed.c)
IGRF_TAB_FLOAT_SRCS := $(foreach d,$(addprefix n,$(IGRF_TAB_DEGREES)) $(IGRF_TAB_FULL),fsw/igrf/gen/igrf_tab_$(d)_float.c)

# Extra prerequisites of the flight libraries (their recipe archives $^).
$(LIB_FSW_FIXED): $(call objs,$(IGRF_TAB_FIXED_SRCS))
$(LIB_FSW_FLOAT): $(call objs,$(IGRF_TAB_FLOAT_SRCS))

# The Cortex-M3 test image of the IGRF unit tests needs every table, not only the flight one:
# they are linked into that image alone, as objects (CM3_LDFLAGS is expanded in its recipe).
ifeq ($(TARGET),cm3)
  IGRF_TEST_TAB_SRCS := $(filter-out %_n$(IGRF_DEG2)_fixed.c %_n$(IGRF_DEG2)_float.c,$(foreach d,01 02 03 04 05 06 07 08 09 10 11 12 13 full,$(patsubst %,fsw/igrf/gen/igrf_tab_%_fixed.c,$(if $(filter full,$(d)),$(d),n$(d))) $(patsubst %,fsw/igrf/gen/igrf_tab_%_float.c,$(if $(filter full,$(d)),$(d),n$(d)))))
  $(BIN)/tests/fsw/test_igrf.elf: $(call objs,$(IGRF_TEST_TAB_SRCS))
  $(BIN)/tests/fsw/test_igrf.elf: CM3_LDFLAGS += $(call objs,$(IGRF_TEST_TAB_SRCS))
  # and so do the bench images of tools/bench/cases/igrf_{fixed,float}.c (degrees 4, 8, 13)
  $(BIN)/bench/igrf_fixed.elf: $(call objs,$(filter %_fixed.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench/igrf_fixed.elf: CM3_LDFLAGS += $(call objs,$(filter %_fixed.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench/igrf_float.elf: $(call objs,$(filter %_float.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench/igrf_float.elf: CM3_LDFLAGS += $(call objs,$(filter %_float.c,$(IGRF_TEST_TAB_SRCS)))
  # the degree-13 flash probes (tools/bench/size/igrf_*_n13.c) link that table as an object
  $(BIN)/bench-size/igrf_fixed_n13.elf: $(call objs,fsw/igrf/gen/igrf_tab_n13_fixed.c)
  $(BIN)/bench-size/igrf_fixed_n13.elf: CM3_LDFLAGS += $(call objs,fsw/igrf/gen/igrf_tab_n13_fixed.c)
  $(BIN)/bench-size/igrf_float_n13.elf: $(call objs,fsw/igrf/gen/igrf_tab_n13_float.c)
  $(BIN)/bench-size/igrf_float_n13.elf: CM3_LDFLAGS += $(call objs,fsw/igrf/gen/igrf_tab_n13_float.c)
  $(BIN)/bench-profile/igrf_fixed.elf: $(call objs,$(filter %_fixed.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench-profile/igrf_fixed.elf: CM3_LDFLAGS += $(call objs,$(filter %_fixed.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench-profile/igrf_float.elf: $(call objs,$(filter %_float.c,$(IGRF_TEST_TAB_SRCS)))
  $(BIN)/bench-profile/igrf_float.elf: CM3_LDFLAGS += $(call objs,$(filter %_float.c,$(IGRF_TEST_TAB_SRCS)))
endif

.PHONY: igrf-table
igrf-table: $(BIN)/adcs-igrf
	@$(PY) tools/igrf_truncation.py
