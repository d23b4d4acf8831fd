/*
 * The set-up that the bench sets adcs_* and adcs_mekf_* share (adcs_num.c, adcs_mekf_num.c),
 * after the build's names and law tables (adcs_fixed.h / adcs_float.h): the application's
 * integer tables at their defaults, and the application started behind the flight core's law
 * hook with the gyro required.
 */
#ifndef BENCH_ADCS_SETUP_H
#define BENCH_ADCS_SETUP_H

#include <string.h>

#include "adcs/adcs_app.h"
#include "adcs/fsw_core.h"

static inline void bench_app_params(APP_PARAMS_T *p)
{
    memset(p, 0, sizeof(*p));
    p->c.mode = adcs_app_mode_params_10hz;
    p->c.know = know_params_default;
    p->c.mag_tol_pct = 100u;
    p->c.est = adcs_est_params_default;
}

/* The law tables (bench_law_params), the application and the core. */
static inline void bench_app_start(APP_T *app, APP_PARAMS_T *p, fsw_core_t *core)
{
    bench_law_params(p);
    (void)APP_INIT(app, p);
    fsw_core_config_t cfg;
    fsw_core_config_default(&cfg);
    cfg.need_gyro = true;
    cfg.law_owns_mode = true;
    cfg.law = APP_FN;
    cfg.law_ctx = app;
    (void)fsw_core_init(core, &cfg);
}

#endif /* BENCH_ADCS_SETUP_H */
