# tools/pil.mk: the host replay of the Cortex-M3 flight image (tools/pil/pil_replay.c), the
# reference of tests/py/test_pil.py: build/host/bin/adcs-pil-replay links the host build of the
# image's application (fsw/port/mcu/image/image_fixed.c) and the fixed flight libraries.

ifeq ($(TARGET),host)
PIL_REPLAY := $(BIN)/adcs-pil-replay
$(OBJ)/tools/pil/%.o: CPPFLAGS += -Ifsw/port/mcu/image
$(PIL_REPLAY): $(OBJ)/tools/pil/pil_replay.o $(OBJ)/fsw/port/mcu/image/image_fixed.o $(FSW_LIBS_fixed)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^
all: $(PIL_REPLAY)
endif
