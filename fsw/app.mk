# The flight application adcs-fsw takes the B-dot law and the ADCS application of the number system
# it is linked with (FSW_NUM): its references to both are weak, and -u pulls in this build's.
$(BIN)/adcs-fsw: LDFLAGS += -Wl,-u,ctrl_law_$(FSW_NUM) -Wl,-u,ctrl_law_$(FSW_NUM)_init \
                            -Wl,-u,adcs_app_$(FSW_NUM) -Wl,-u,adcs_app_$(FSW_NUM)_init
# The float law rounds with libm (lrintf); the fixed image links no libm.
ifeq ($(FSW_NUM),float)
$(BIN)/adcs-fsw: LDFLAGS += -Wl,--no-as-needed -lm
endif
