/*
 * The node's laws (adcs/fsw_node.h), one source for both number systems (adcs/num.h): the
 * binding fsw_node_binding_fixed or fsw_node_binding_float. How the dictionary's values are
 * read into the build's numbers is node_bind_fixed.h / node_bind_float.h.
 */
#include <string.h>

#include "adcs/num.h"
#include "node_bind.h"

#ifdef ADCS_NUM_FIXED
#include "node_bind_fixed.h"
#define node_bind_num_binding fsw_node_binding_fixed /* adcs/fsw_node.h */
#define NODE_BIND_NUM_NAME "fixed"
#define NODE_LAWS fx                                  /* fsw_node_laws_t's member */
typedef bdot_fixed_params_t bdot_num_params_t;
typedef adcs_app_fixed_t adcs_app_num_t;
typedef adcs_app_fixed_params_t adcs_app_num_params_t;
#define ctrl_law_num ctrl_law_fixed
#define ctrl_law_num_init ctrl_law_fixed_init
#define bdot_num_params_validate bdot_fixed_params_validate
#define adcs_app_num adcs_app_fixed
#define adcs_app_num_init adcs_app_fixed_init
#define adcs_app_num_set_params adcs_app_fixed_set_params
#else
#include "node_bind_float.h"
#define node_bind_num_binding fsw_node_binding_float
#define NODE_BIND_NUM_NAME "float"
#define NODE_LAWS fl
typedef bdot_float_params_t bdot_num_params_t;
typedef adcs_app_float_t adcs_app_num_t;
typedef adcs_app_float_params_t adcs_app_num_params_t;
#define ctrl_law_num ctrl_law_float
#define ctrl_law_num_init ctrl_law_float_init
#define bdot_num_params_validate bdot_float_params_validate
#define adcs_app_num adcs_app_float
#define adcs_app_num_init adcs_app_float_init
#define adcs_app_num_set_params adcs_app_float_set_params
#endif

static adcs_status_t check(const fsw_params_t *p, uint32_t *refusal)
{
    bdot_num_params_t b;
    num_pointing_params_t q;
    adcs_app_common_params_t c;
    node_bind_bdot(p, &b);
    node_bind_point(p, &q);
    node_bind_common(p, &c);
    if (bdot_num_params_validate(&b) != ADCS_OK) {
        *refusal = 0x210000u;
        return ADCS_E_PARAM;
    }
    if (num_pointing_params_validate(&q) != ADCS_OK) {
        *refusal = 0x220000u;
        return ADCS_E_PARAM;
    }
    pointing_tilt_params_t t;
    node_bind_tilt(p, &t);
    if (num_pointing_tilt_validate(&t) != ADCS_OK) {
        *refusal = 0x221000u;
        return ADCS_E_PARAM;
    }
    return node_bind_check_common(&c, refusal);
}

static void att(const void *ctx, fsw_node_att_t *out)
{
    node_bind_att(&((const adcs_app_num_t *)ctx)->c, out);
}

/* The law record of *laws's B-dot law alone and of its ADCS application. */
static fsw_node_law_t bdot_law(fsw_node_laws_t *laws)
{
    return (fsw_node_law_t){ctrl_law_num, &laws->NODE_LAWS.bdot, false, 0,
                            &laws->NODE_LAWS.bdot.cnt, 0, 0};
}

static fsw_node_law_t app_law(fsw_node_laws_t *laws)
{
    return (fsw_node_law_t){adcs_app_num, &laws->NODE_LAWS.app, true, att,
                            &laws->NODE_LAWS.app.bdot.cnt, &laws->NODE_LAWS.app.c,
                            &laws->NODE_LAWS.app.know.c};
}

static void app_params(const fsw_params_t *p, adcs_app_num_params_t *a)
{
    node_bind_common(p, &a->c);
    node_bind_bdot(p, &a->bdot);
    node_bind_point(p, &a->point);
    node_bind_tilt(p, &a->tilt);
}

/* bind (running false) or set_params (running true) of adcs/fsw_node.h: the running
 * application keeps its mode and knowledge, the running B-dot law alone its filter unless its
 * table changed. */
static adcs_status_t take(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                          uint32_t *refusal, bool running)
{
    adcs_status_t st = check(p, refusal);
    if (st != ADCS_OK) {
        return st;
    }
    if (p->law == (uint8_t)FSW_NODE_LAW_BDOT) {
        bdot_num_params_t b;
        node_bind_bdot(p, &b);
        if (!running) {
            st = ctrl_law_num_init(&laws->NODE_LAWS.bdot, &b);
        } else if (memcmp(&b, &laws->NODE_LAWS.bdot.p, sizeof(b)) != 0) {
            const ctrl_law_counters_t cnt = laws->NODE_LAWS.bdot.cnt;
            st = ctrl_law_num_init(&laws->NODE_LAWS.bdot, &b);
            laws->NODE_LAWS.bdot.cnt = cnt;
        }
        *out = bdot_law(laws);
    } else if (p->law == (uint8_t)FSW_NODE_LAW_ADCS) {
        adcs_app_num_params_t a;
        app_params(p, &a);
        st = running ? adcs_app_num_set_params(&laws->NODE_LAWS.app, &a)
                     : adcs_app_num_init(&laws->NODE_LAWS.app, &a);
        *out = app_law(laws);
    } else {
        *out = (fsw_node_law_t){0, 0, false, 0, 0, 0, 0};
    }
    if (st != ADCS_OK) {
        *refusal = 0x200000u;
    }
    return st;
}

static adcs_status_t bind(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                          uint32_t *refusal)
{
    return take(laws, p, out, refusal, false);
}

static adcs_status_t set_params(fsw_node_laws_t *laws, const fsw_params_t *p, fsw_node_law_t *out,
                                uint32_t *refusal)
{
    return take(laws, p, out, refusal, true);
}

const fsw_node_binding_t node_bind_num_binding = {NODE_BIND_NUM_NAME, check, bind, set_params};
