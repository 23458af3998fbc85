#pragma once
// TEST SUPPORT: the §11.4 remesh hook built from core/adapt, core/ops and core/optimize
// (adaptation to h with WALF placement, valence flips, variational iterations with WALF
// projection, energy flips). The pipeline builds the same hook for its evolve stage.

#include "core/evolve/mcf.h"

namespace remesh::evolve::testing {

struct HookOptions {
  int optimize_iterations = 3;
};

RemeshHook adapt_optimize_hook(const HookOptions& options = {});

}  // namespace remesh::evolve::testing
