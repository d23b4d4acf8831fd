#!/usr/bin/env bash
# Cost per call of the plant's environment models (sim/env): Sun, shadow, Jacchia 1971 density
# (numerical integration of the diffusion equation each call), plate torques.
set -eu
cd "$(dirname "$0")/../.."
build/host/bin/adcs-env bench 20000
