# tests/target.mk: the fsw unit tests on the emulated Cortex-M3 ("make target-test") and on
# ARM Linux (run by "make cross" under qemu-arm).
#
# Every tests/fsw/test_<unit>.c is cross-compiled with arm-none-eabi-gcc for Cortex-M3 (soft
# float: the tests' double-precision references run in software) and linked with
#   - cmocka compiled from Debian's source package (build/third_party/cmocka, fetched by
#     tools/setup.sh) with tests/target/cmocka/config.h,
#   - newlib with semihosting (--specs=rdimon.specs), the heap of tests/target/target_sbrk.c,
#   - the start-up, linker script and run time of fsw/port/mcu (mps2-an385 memory),
#   - both flight libraries, the fake port and tests/fsw/support/*.c, as on the host;
# into build/cm3/bin/tests/fsw/test_<unit>.elf, and each image runs under
# qemu-system-arm -M mps2-an385 -semihosting (tools/run-target-tests.sh): cmocka's exit status
# (the number of failed tests) comes back through semihosting as QEMU's exit status.
#
# Opting out: a test file that truly cannot run on the target (it needs files, sockets,
# threads, or more than the board's 4 MiB of RAM) carries a line
#     /* ADCS_TARGET_SKIP: <the reason> */
# and is then built and run on the host only; the runner lists it with its reason. A test that
# does not fit one board (lm3s6965evb has 64 KiB of SRAM) carries
#     /* ADCS_TARGET_SKIP_<board>: <the reason> */
# and is left out of that board's target tests only (listed with its reason likewise).

CMOCKA_SRC := build/third_party/cmocka
CMOCKA_CFLAGS = -std=gnu99 -O2 -g $(ARCH_FLAGS) -ffunction-sections -fdata-sections \
                -DHAVE_CONFIG_H -Itests/target/cmocka -I$(CMOCKA_SRC)/include
CMOCKA_OBJ := $(OBJ)/third_party/cmocka/cmocka.o

$(CMOCKA_SRC)/src/cmocka.c $(CMOCKA_SRC)/include/cmocka.h:
	@echo "$@ is missing: run 'bash tools/setup.sh' (it fetches Debian's cmocka source)" >&2
	@exit 1

$(CMOCKA_OBJ): $(CMOCKA_SRC)/src/cmocka.c tests/target/cmocka/config.h
	@mkdir -p $(@D)
	$(CC) $(CMOCKA_CFLAGS) -c $< -o $@

TARGET_TEST_SKIP_MARK := ADCS_TARGET_SKIP:
TARGET_TEST_SKIPPED    = $(shell grep -l -e '$(TARGET_TEST_SKIP_MARK)' -e 'ADCS_TARGET_SKIP_$(BOARD):' $(wildcard tests/fsw/test_*.c) /dev/null)

ifneq ($(filter cm3 armhf,$(TARGET)),)
# The cross compilers do not search /usr/include: tests take cmocka.h from the same source.
$(OBJ)/tests/%.o: CPPFLAGS += -I$(CMOCKA_SRC)/include
$(call objs,$(wildcard tests/fsw/test_*.c tests/fsw/support/*.c)): $(CMOCKA_SRC)/include/cmocka.h
endif

ifeq ($(TARGET),cm3)
TARGET_TEST_SRCS := $(filter-out $(TARGET_TEST_SKIPPED),$(wildcard tests/fsw/test_*.c))
TARGET_TEST_ELFS := $(patsubst %.c,$(BIN)/%.elf,$(TARGET_TEST_SRCS))
TARGET_TEST_RT   := $(CMOCKA_OBJ) $(OBJ)/tests/target/target_sbrk.o
TARGET_TEST_LIBS := $(FSW_LIBS_BOTH) $(call port_lib_if,fake) $(CM3_RT)

define target_test_rule
$(patsubst %.c,$(BIN)/%.elf,$(1)): $(call objs,$(1) $(wildcard tests/fsw/support/*.c)) $(TARGET_TEST_RT) $(TARGET_TEST_LIBS) $(CM3_LDS)
	@mkdir -p $$(@D)
	$$(CC) $$(CM3_LDFLAGS) -o $$@ $(call objs,$(1) $(wildcard tests/fsw/support/*.c)) \
	    $(TARGET_TEST_RT) $(TARGET_TEST_LIBS) -lm
endef
$(foreach t,$(TARGET_TEST_SRCS),$(eval $(call target_test_rule,$(t))))
# The bad calls every port answers alike (tests/fsw/test_port_args.c) on the mcu port as well:
# its image links the mcu port instead of the fake (no call reaches the UART).
PORT_ARGS_MCU := $(BIN)/tests/fsw/test_port_args_mcu.elf
$(PORT_ARGS_MCU): $(OBJ)/tests/fsw/test_port_args.o $(TARGET_TEST_RT) $(LIB_FSW_COMMON) $(CM3_RT) $(CM3_LDS)
	@mkdir -p $(@D)
	$(CC) $(CM3_LDFLAGS) -o $@ $< $(TARGET_TEST_RT) $(LIB_FSW_COMMON) $(CM3_RT) $(LIB_FSW_COMMON) -lm
TARGET_TEST_ELFS += $(PORT_ARGS_MCU)

.PHONY: target-test-images
target-test-images: $(TARGET_TEST_ELFS)
target-test: $(TARGET_TEST_ELFS)
	@CM3_BOARD=$(BOARD) bash tools/run-target-tests.sh $(TARGET_TEST_ELFS) -- $(TARGET_TEST_SKIPPED)
endif

ifeq ($(TARGET),armhf)
# Debian has no armhf libcmocka in this cross set-up: build it from the same source. The ARM
# Linux build carries the flight software only (sim/ is host-only), so its tests are tests/fsw.
CMOCKA_ARMHF_LIB := $(LIB)/cmocka/libcmocka.a
$(CMOCKA_ARMHF_LIB): $(CMOCKA_OBJ)
	@mkdir -p $(@D)
	@rm -f $@
	$(AR) rcs $@ $^
LDFLAGS   += -L$(LIB)/cmocka
TEST_BINS := $(filter $(BIN)/tests/fsw/%,$(TEST_BINS))
$(TEST_BINS): $(CMOCKA_ARMHF_LIB)
endif

ifeq ($(TARGET),host)
# The host asks the Cortex-M3 build to build and run the images, after "make cross" (which the
# whole-suite "make test" thereby proves too).
target-test: cross
	$(foreach b,$(CM3_BOARDS),$(MAKE) CROSS_COMPILE=arm-none-eabi- BOARD=$(b) target-test &&) true
endif
