/*
 * The flight images of the Cortex-M3 (build/cm3/bin/adcs-fsw-{fixed,float}.elf): what runs
 * behind the lock-step loop (image_loop.h). For now the flight core (adcs/fsw_core.h) with the
 * B-dot law of fsw/ctrl of the image's number system, configured as adcs-fsw --law bdot and
 * adcs-sil --law bdot configure it; its parameters are fixed here until the object dictionary
 * brings them over SDO.
 *
 * image_app_init is also what the host replay (tools/pil/pil_replay.c) links, so the reference
 * the image is compared with runs the same configuration.
 */
#ifndef ADCS_IMAGE_APP_H
#define ADCS_IMAGE_APP_H

#include "adcs/fsw_core.h"

/* B-dot gain [nN m s]: adcs-plant sim/scenarios/ctrl-detumble-3u.scn --gain 1 --print-gain
 * (the Avanzini-Giulietti gain of the main job's 3U), times 1e9, rounded; tests/py/test_pil.py
 * holds it to that command. */
#define IMAGE_BDOT_K_nNms 29979u
/* Dipole limit per axis [A m^2 in Q7.24]: round(0.2 x 2^24), the torquer board's default. */
#define IMAGE_M_MAX_Q24 3355443

/* Configures and initialises the core (DETUMBLE, waiting for the gyro as for the
 * magnetometer, B-dot of this image's number system). Returns ADCS_OK or the error of the law
 * or the core. */
adcs_status_t image_app_init(fsw_core_t *core);

/* "bdot-fixed" or "bdot-float". */
extern const char image_app_law_name[];

#endif /* ADCS_IMAGE_APP_H */
