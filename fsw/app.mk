# The flight applications (fsw/app): fsw/app/fsw is the Linux onboard computer's program, adcs-fsw
# (host and ARM Linux, on the Linux port); fsw/app/cm3 the Cortex-M3 image, adcs-fsw-<num>.elf,
# linked on the mcu port by fsw/fsw.mk (for BOARD mps2-an385 or lm3s6965evb; the board's part
# stays in the port, fsw/port/mcu/board). Both run the same flight node (adcs/fsw_node.h).
#
# adcs-fsw links the flight library of FSW_NUM (the generic program rule in the Makefile); adcs-fsw-float is the same program on the float library, so that a host or
# ARM Linux build has both number systems as flight nodes (hil/session --law adcs-float).
ifneq ($(TARGET),cm3)
FSW_APP_OBJS := $(call objs,$(wildcard fsw/app/fsw/*.c))
$(BIN)/adcs-fsw-float: $(FSW_APP_OBJS) $(FSW_LIBS_float) $(call port_lib_if,linux)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $(FSW_APP_OBJS) $(FSW_LIBS_float) $(call port_lib_if,linux) -lm
all: $(BIN)/adcs-fsw-float
endif
# The float law rounds with libm (lrintf); the fixed program links no libm.
ifeq ($(FSW_NUM),float)
$(BIN)/adcs-fsw: LDFLAGS += -Wl,--no-as-needed -lm
endif
