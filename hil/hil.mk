# HIL session targets (issue 7). hil/session is the runner; see hil/README.md.
.PHONY: hil-session hil-arm

# The main job: a 3-orbit lock-step session on the bus with its report.
HIL_SCENARIO ?= sim/scenarios/ctrl-detumble-3u.scn
HIL_ORBITS ?= 3
HIL_OUT ?= build/hil/main-job
hil-session: setup all
	hil/session $(HIL_SCENARIO) --orbits $(HIL_ORBITS) --seed 1 --out $(HIL_OUT)

# The ARM Linux flight node (fixed point) that hil/session --flight-node qemu-arm runs.
hil-arm:
	$(MAKE) CROSS_COMPILE=arm-linux-gnueabihf- FSW_NUM=fixed build/armhf/bin/adcs-fsw
