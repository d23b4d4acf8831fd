# tools/pil.mk: the host end of the processor-in-the-loop link's fast way,
# build/host/bin/adcs-pil-relay (tools/pil/pil_relay.c; hil/py/pil.py HostCm3 way "udp").

ifeq ($(TARGET),host)
PIL_RELAY := $(BIN)/adcs-pil-relay
$(PIL_RELAY): $(OBJ)/tools/pil/pil_relay.o
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^
all: $(PIL_RELAY)
endif
