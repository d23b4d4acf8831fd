# Host programs of the estimation that use BOTH number systems (like tools/att.mk):
#   tools/est/<name>/*.c -> $(BIN)/adcs-est-<name>, linked with the fixed and float flight
#   libraries. Host only.
ifeq ($(TARGET),host)
EST_TOOLS := replay
define est_tool_rule
$(BIN)/adcs-est-$(1): $(call objs,$(wildcard tools/est/$(1)/*.c)) $(FSW_LIBS_BOTH)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS) -o $$@ $(call objs,$(wildcard tools/est/$(1)/*.c)) $(FSW_LIBS_BOTH) -lm
endef
$(foreach t,$(EST_TOOLS),$(eval $(call est_tool_rule,$(t))))
all: $(foreach t,$(EST_TOOLS),$(BIN)/adcs-est-$(t))
endif
