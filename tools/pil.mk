# tools/pil.mk: the host end of the processor-in-the-loop link's fast way,
# build/host/bin/adcs-pil-relay (tools/pil/pil_relay.c; hil/py/pil.py HostCm3 way "udp"), and
# the bus end of its burst link, build/host/bin/adcs-pil-bridge (tools/pil/pil_bridge.c, the
# flight software's slcan codec; hil/py/pil.py link "burst").

ifeq ($(TARGET),host)
PIL_RELAY := $(BIN)/adcs-pil-relay
$(PIL_RELAY): $(OBJ)/tools/pil/pil_relay.o
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^
PIL_BRIDGE := $(BIN)/adcs-pil-bridge
$(PIL_BRIDGE): $(OBJ)/tools/pil/pil_bridge.o $(LIB_FSW_COMMON)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^
all: $(PIL_RELAY) $(PIL_BRIDGE)
endif

# One orbit of the main job with the host node and with the Cortex-M3 image of each board: equal
# bus logs and plant trajectories (tools/pil/soak.py; PIL_SOAK_ORBITS=N for more,
# PIL_SOAK_BOARDS=b,... for fewer boards).
.PHONY: pil-soak
ifeq ($(TARGET),host)
pil-soak: setup all
	$(foreach b,$(CM3_BOARDS),$(MAKE) CROSS_COMPILE=arm-none-eabi- BOARD=$(b) cm3-images &&) true
	$(PY) tools/pil/soak.py
endif
