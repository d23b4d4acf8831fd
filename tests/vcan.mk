# Tests that need a real SocketCAN bus (tests/vcan/test_*.c): built with the other test binaries
# but not run by `make unit-test`, which has no bus. They link the Linux port (with the common
# flight library: the checks every port shares, fsw/port/port.c) and nothing else, and run
# through hil/uml/vcan-run (natively or inside User-Mode Linux); tests/py/test_vcan.py does.
# Host build only (the bus runs on the host; the ARM Linux build carries tests/fsw).
ifeq ($(TARGET),host)
VCAN_TEST_SRCS := $(wildcard tests/vcan/test_*.c)
VCAN_TEST_BINS := $(foreach t,$(VCAN_TEST_SRCS),$(call test_bin,$(t)))

define vcan_test_rule
$(call test_bin,$(1)): $(call objs,$(1)) $(LIB_FSW_COMMON) $(call port_lib,linux)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call objs,$(1)) $(LIB_FSW_COMMON) $(call port_lib,linux) -lcmocka
endef
$(foreach t,$(VCAN_TEST_SRCS),$(eval $(call vcan_test_rule,$(t))))

all: $(VCAN_TEST_BINS)

.PHONY: vcan-test
# The bus tests on their own: make vcan-test
vcan-test: $(VCAN_TEST_BINS)
	@hil/uml/vcan-run -t 60 --module sch_plug -- sh -c 'for t in $(VCAN_TEST_BINS); do $$t || exit 1; done'
endif
