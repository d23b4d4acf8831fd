# Host programs of the attitude math that use BOTH number systems, so they cannot live in
# fsw/app/ (a flight application links only the FSW_NUM flavour):
#   tools/att/<name>/*.c -> $(BIN)/adcs-<name>, linked with the fixed and float flight libraries
#   and the double-precision reference of tests/fsw/support/ (the figures come from the same
#   scenario code the unit tests assert on). Host only.
ifeq ($(TARGET),host)
ATT_TOOLS := propagation-accuracy att-demo
att_tool_dir = tools/att/$(patsubst att-%,%,$(1))
ATT_TOOL_SUPPORT := $(call objs,$(wildcard tests/fsw/support/ref_*.c))
define att_tool_rule
$(BIN)/adcs-$(1): $(call objs,$(wildcard $(call att_tool_dir,$(1))/*.c)) $(ATT_TOOL_SUPPORT) $(FSW_LIBS_BOTH)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call objs,$(wildcard $(call att_tool_dir,$(1))/*.c)) $(ATT_TOOL_SUPPORT) $(FSW_LIBS_BOTH) -lm
endef
$(foreach t,$(ATT_TOOLS),$(eval $(call att_tool_rule,$(t))))
all: $(foreach t,$(ATT_TOOLS),$(BIN)/adcs-$(t))
endif
