# fsw/fsw.mk: the cross-compiled flight software ("make cross").
#
#   make cross                               both Cortex-M3 flavours + ARM Linux, with checks
#   make CROSS_COMPILE=arm-none-eabi-        flight libraries + the FSW_NUM image (default fixed)
#   make CROSS_COMPILE=arm-none-eabi- FSW_NUM=float
#   make CROSS_COMPILE=arm-none-eabi- cm3-images    both images, checked and booted under QEMU
#   make CROSS_COMPILE=arm-linux-gnueabihf- armhf-test   fsw unit tests under qemu-arm
#
# Cortex-M3 images (build/cm3/bin/adcs-fsw-<num>.elf) are bare-metal programs for Arm's
# mps2-an385 or lm3s6965evb board as QEMU models it (BOARD): fsw/port/mcu holds the start-up,
# linker script and run time, fsw/app/cm3 the program (both flight applications live under
# fsw/app, fsw/app.mk). The fixed flavour links libadcs_fsw_fixed.a +
# libadcs_fsw_common.a and no libm (a libm call fails the link), the float flavour
# libadcs_fsw_float.a + libadcs_fsw_common.a + libm.
#
# The no-float check (tools/cross/check-no-float.sh) fails the build if the fixed and common
# libraries reference a soft-float helper or libm, or the linked fixed image contains a helper.
# Before trusting it, the build runs it on tools/cross/float_canary_fixed.c, a deliberately
# float-using "fixed" unit, and requires it to fail there.

# Every port's sources see the private header between the ports and their common layer
# (fsw/port/port_impl.h; fsw/port/port.c is part of libadcs_fsw_common.a).
$(OBJ)/fsw/port/%: CPPFLAGS += -Ifsw/port
# What a port offers beyond adcs/port.h is its own header, adcs/port_<p>.h in
# fsw/port/<p>/include, not in the flight include folder: only the code that links that port
# sees it. The port itself; the Linux one: the Linux flight program, hil/ and the bus tests;
# the fake: the fsw unit tests; the mcu: the Cortex-M3 flight program and the PIL test images.
PORT_INC = -Ifsw/port/$(1)/include
$(foreach p,$(PORTS),$(eval $(OBJ)/fsw/port/$(p)/%: CPPFLAGS += $(call PORT_INC,$(p))))
$(OBJ)/fsw/app/fsw/%: CPPFLAGS += $(call PORT_INC,linux)
$(OBJ)/hil/%: CPPFLAGS += $(call PORT_INC,linux)
$(OBJ)/tests/vcan/%: CPPFLAGS += $(call PORT_INC,linux)
$(OBJ)/tests/fsw/%: CPPFLAGS += $(call PORT_INC,fake)
$(OBJ)/tests/pil/%: CPPFLAGS += $(call PORT_INC,mcu)

MCU_DIR     := fsw/port/mcu
BOARD_DIR   := $(MCU_DIR)/board/$(BOARD)
CM3_LDS     := $(BOARD_DIR)/board.ld
RUN_CM3     := bash tools/cross/run-cm3.sh
QEMU_ARMHF  := qemu-arm -L /usr/arm-linux-gnueabihf
CHECK_NO_FLOAT := tools/cross/check-no-float.sh

ifeq ($(TARGET),cm3)
# The board's part of the mcu port (fsw/port/mcu/mcu_board.h: the board's own folder and the
# drivers both boards share, fsw/port/mcu/board/*.c) joins the port's library; the
# port's objects, the start-up and the PIL test images see the board's header (board.h,
# vectors.inc).
$(call port_lib,mcu): $(call objs,$(wildcard $(BOARD_DIR)/*.c) $(wildcard $(MCU_DIR)/board/*.c))
$(OBJ)/$(MCU_DIR)/%: CPPFLAGS += -I$(MCU_DIR) -I$(BOARD_DIR)
$(OBJ)/tests/pil/%: CPPFLAGS += -I$(MCU_DIR) -I$(BOARD_DIR)
CM3_LDS_ALL := $(CM3_LDS) $(MCU_DIR)/cm3_sections.ld
# Link of every Cortex-M3 image: our start-up and linker script, newlib with semihosting
# (librdimon), no C run-time start files (mcu_start in mcu_rt.c replaces crt0: the debugger's
# SYS_HEAPINFO would otherwise move the stack off this board's RAM).
CM3_STARTUP := $(OBJ)/$(MCU_DIR)/startup_cm3.o
CM3_RT      := $(CM3_STARTUP) $(call port_lib,mcu)
CM3_LDFLAGS  = $(LDFLAGS) -L$(MCU_DIR) -T $(CM3_LDS) -nostartfiles --specs=rdimon.specs
CM3_LIBM    := $(shell $(CC) $(ARCH_FLAGS) -print-file-name=libm.a)

# The image's program (fsw/app/cm3) sees the mcu port's own header and its run-time hooks
# (mcu_rt.h: flight_rt.c replaces the port's semihosting run time).
CM3_APP_DIR := fsw/app/cm3
$(OBJ)/$(CM3_APP_DIR)/%: CPPFLAGS += -I$(MCU_DIR) $(call PORT_INC,mcu)

FSW_IMAGE_fixed := $(BIN)/adcs-fsw-fixed.elf
FSW_IMAGE_float := $(BIN)/adcs-fsw-float.elf

# A flight image: the flight node (fsw/node: dictionary, SDO, NMT, core, both laws) of one
# number system behind the lock-step loop (image_loop.c) and its main (image_main.c), on the
# mcu port, with its own run time (flight_rt.c: no semihosting, no C library start-up) and a
# main stack of FLIGHT_STACK_B bytes (the RAM budget is 16 KiB with the stack;
# tools/bench/85-pil.sh measures its high-water mark). The number system is the library's:
# fsw_node_binding_build comes from libadcs_fsw_<num>.a, so both flavours link the same objects.
FLIGHT_STACK_B  ?= 4096
FLIGHT_LOOP_OBJS := $(call objs,$(CM3_APP_DIR)/image_loop.c $(CM3_APP_DIR)/flight_rt.c)
FLIGHT_MAIN_OBJ := $(call objs,$(CM3_APP_DIR)/image_main.c)
CM3_FLIGHT_LDFLAGS = $(LDFLAGS) -L$(MCU_DIR) -T $(CM3_LDS) -nostartfiles --specs=nosys.specs \
                     -Wl,--defsym=ADCS_STACK_SIZE=$(FLIGHT_STACK_B)

# $(1) = image name, $(2) = its main object, $(3) = fixed | float
define flight_image_rule
$(1): $(2) $(FLIGHT_LOOP_OBJS) $(FSW_LIBS_$(3)) $(CM3_RT) $(CM3_LDS_ALL)
	@mkdir -p $$(@D)
	$$(CC) $$(CM3_FLIGHT_LDFLAGS) -Wl,-Map=$$(@:.elf=.map) -o $$@ $(2) $(FLIGHT_LOOP_OBJS) \
	    $(call port_lib,mcu) $(FSW_LIBS_$(3)) $(call port_lib,mcu) $(CM3_STARTUP) $(if $(filter float,$(3)),-lm)
endef
$(foreach n,fixed float,$(eval $(call flight_image_rule,$(FSW_IMAGE_$(n)),$(FLIGHT_MAIN_OBJ),$(n))))

# The fault-path test images of tests/py/test_pil.py (tests/pil/pil_fault.c): the fixed image
# with the node's entry wrapped to fault at its third tick.
PIL_TEST_IMAGES := $(BIN)/tests/pil/pil-hardfault.elf $(BIN)/tests/pil/pil-watchdog.elf
PIL_FAULT_OBJS := $(OBJ)/tests/pil/pil_fault_hardfault.o $(OBJ)/tests/pil/pil_fault_watchdog.o
$(PIL_FAULT_OBJS): $(OBJ)/tests/pil/pil_fault_%.o: tests/pil/pil_fault.c
	@mkdir -p $(@D)
	$(CC) $(INC_fsw) $(CPPFLAGS) -I$(CM3_APP_DIR) $(CFLAGS) -DPIL_FAULT=$(if $(filter hardfault,$*),1,2) -c $< -o $@
$(foreach f,hardfault watchdog,$(eval $(call flight_image_rule,$(BIN)/tests/pil/pil-$(f).elf,$(OBJ)/tests/pil/pil_fault_$(f).o,fixed)))
# The clock's test image (tests/pil/pil_clock.c) and the watchdog probe (pil_wdog_probe.c):
# semihosting, like the unit-test images.
PIL_TEST_IMAGES += $(BIN)/tests/pil/pil-clock.elf $(BIN)/tests/pil/pil-wdog-probe.elf
$(BIN)/tests/pil/pil-clock.elf: $(OBJ)/tests/pil/pil_clock.o $(CM3_RT) $(CM3_LDS_ALL)
	@mkdir -p $(@D)
	$(CC) $(CM3_LDFLAGS) -o $@ $(OBJ)/tests/pil/pil_clock.o $(CM3_RT)
$(BIN)/tests/pil/pil-wdog-probe.elf: $(OBJ)/tests/pil/pil_wdog_probe.o $(CM3_RT) $(CM3_LDS_ALL)
	@mkdir -p $(@D)
	$(CC) $(CM3_LDFLAGS) -o $@ $(OBJ)/tests/pil/pil_wdog_probe.o $(CM3_RT)

# The canary: must fail the check, or the check is broken.
FLOAT_CANARY_LIB := $(BUILD)/canary/libfloat_canary.a
$(FLOAT_CANARY_LIB): $(OBJ)/tools/cross/float_canary_fixed.o
	@mkdir -p $(@D)
	@rm -f $@
	$(AR) rcs $@ $^

.PHONY: no-float-check no-float-canary cm3-boot
# It must fail for the right reason: status 1 (floating point found), naming a soft-float helper
# and the libm call of the canary; any other failure (status 2: a broken check) stops the build.
no-float-canary: $(FLOAT_CANARY_LIB)
	@NM=$(NM) bash $(CHECK_NO_FLOAT) --libm $(CM3_LIBM) $(FLOAT_CANARY_LIB) >/dev/null \
	    2>$(BUILD)/canary/check.log; rc=$$?; \
	if [ $$rc -eq 1 ] && grep -q ' __aeabi_fmul$$' $(BUILD)/canary/check.log \
	        && grep -q ' sqrtf (libm)$$' $(BUILD)/canary/check.log; then \
	    echo "no-float check: catches the float-using canary (tools/cross/float_canary_fixed.c)"; \
	else \
	    echo "no-float check: BROKEN, status $$rc on the float-using canary $(FLOAT_CANARY_LIB):" >&2; \
	    cat $(BUILD)/canary/check.log >&2; exit 1; \
	fi

no-float-check: no-float-canary $(FSW_LIBS_fixed) $(FSW_IMAGE_fixed)
	@NM=$(NM) bash $(CHECK_NO_FLOAT) --libm $(CM3_LIBM) $(FSW_LIBS_fixed)
	@NM=$(NM) bash $(CHECK_NO_FLOAT) $(FSW_IMAGE_fixed)

# Each flight image must boot under QEMU and announce itself on its CAN link (the slcan line on
# UART 0): tools/cross/boot-flight-cm3.sh.
cm3-boot: $(FSW_IMAGE_fixed) $(FSW_IMAGE_float)
	@for img in $^; do \
	    bash tools/cross/boot-flight-cm3.sh $$img $(BOARD) || exit 1; \
	done

# What "make cross" asks of the Cortex-M3 build: both flavours linked, checked and booted.
cm3-images: $(LIBS) $(FSW_IMAGE_fixed) $(FSW_IMAGE_float) $(PIL_TEST_IMAGES) no-float-check cm3-boot fsw-include-check

# A plain build of one flavour (FSW_NUM) links that image; the fixed one is always checked.
all: $(FSW_IMAGE_$(FSW_NUM)) $(if $(filter fixed,$(FSW_NUM)),no-float-check)
endif

# The bad calls every port answers alike (tests/fsw/test_port_args.c): linked with the fake by the
# test rule, and here with the Linux port as well (none of its calls reaches the OS: no bus).
ifneq ($(TARGET),cm3)
PORT_ARGS_LINUX := $(BIN)/tests/fsw/test_port_args_linux
$(PORT_ARGS_LINUX): $(OBJ)/tests/fsw/test_port_args.o $(LIB_FSW_COMMON) $(call port_lib,linux)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $< $(LIB_FSW_COMMON) $(call port_lib,linux) -lcmocka
TEST_BINS += $(PORT_ARGS_LINUX)
endif

ifeq ($(TARGET),armhf)
.PHONY: armhf-test
# The ARM Linux build's programs run under user-mode QEMU: every fsw unit test binary.
armhf-test: all
	@TEST_RUNNER="$(QEMU_ARMHF)" bash tools/run-unit-tests.sh $(TEST_BINS)
endif

ifeq ($(TARGET),host)
.PHONY: cross-armhf-test
# "make cross" also runs the ARM Linux test programs under qemu-arm.
cross: cross-armhf-test
cross-armhf-test:
	$(MAKE) CROSS_COMPILE=arm-linux-gnueabihf- armhf-test
endif
