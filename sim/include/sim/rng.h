/*
 * Seeded, deterministic random numbers for the plant and the board emulators (never rand()):
 * xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64, normals by the polar
 * Box-Muller method. One generator per noise source, so that a source can be added without
 * changing the others' sequences; sim_rng_stream derives independent streams from one seed.
 */
#ifndef SIM_RNG_H
#define SIM_RNG_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint64_t s[4];
    double spare;       /* second normal of the last polar pair */
    bool have_spare;
} sim_rng_t;

/* Seed stream number `stream` of master seed `seed` (any values, 0 included). */
void sim_rng_seed(sim_rng_t *r, uint64_t seed, uint64_t stream);
uint64_t sim_rng_u64(sim_rng_t *r);
/* Uniform in [0, 1), 53 bits. */
double sim_rng_uniform(sim_rng_t *r);
/* Standard normal N(0, 1). */
double sim_rng_normal(sim_rng_t *r);

#endif /* SIM_RNG_H */
