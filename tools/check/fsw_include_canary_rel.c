/* Canary of tools/check/fsw-includes.sh (Makefile, fsw-include-canary): these relative includes
 * get past fsw's include path, and the check must name both headers. */
#include "../../hil/include/hil/bus.h"
#include "../../sim/include/sim/rng.h"

int fsw_include_canary_rel(void);
int fsw_include_canary_rel(void)
{
    return 0;
}
