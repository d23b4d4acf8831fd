# Plant (sim/) link rules: ERFA (Debian liberfa-dev) for Earth rotation and time scales.
#
# The top-level app and test rules expand their library lists when they are defined, before the
# fragments are included, so the library is added as a target-specific linker flag of every
# program and test that links the plant library (sim/ and hil/ apps, sim/ and hil/ tests).
# LDFLAGS comes before the objects on those link lines; --no-as-needed keeps the shared library.
ifeq ($(TARGET),host)
SIM_ERFA_BINS := $(foreach a,$(filter sim/app/% hil/app/%,$(HOST_APPS)),$(call app_bin,$(a))) \
                 $(filter $(BIN)/tests/sim/% $(BIN)/tests/hil/%,$(TEST_BINS))
$(SIM_ERFA_BINS): LDFLAGS += -Wl,--no-as-needed -lerfa
endif
