# The flight application adcs-fsw links the flight library of FSW_NUM (the generic program rule
# in the Makefile); adcs-fsw-float is the same program on the float library, so that a host or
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
