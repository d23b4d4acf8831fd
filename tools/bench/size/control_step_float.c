/* Flash probe: one full control step of the flight software in software floating point (drivers, core,
 * onboard orbit, knowledge, IGRF at the flight degree, modes, both laws): the bench case of
 * tools/bench/cases/adcs_num.c (float), set up and run once. */
#define ADCS_NUM_FLOAT
#include "../cases/adcs_num.c"

int main(void);

int main(void)
{
    bench_cases[0].setup();
    bench_cases[0].run();
    bench_cases[1].setup();
    bench_cases[1].run();
    return 0;
}
