#pragma once
// The firmware-safe core: Eigen only, no heap, no iostream, no exceptions on the hot path.
// vamm/urdf.hpp (urdfdom) is deliberately not included here.
#include "vamm/error.hpp"
#include "vamm/status.hpp"
#include "vamm/version.hpp"
