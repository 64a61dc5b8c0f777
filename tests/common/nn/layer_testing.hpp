#pragma once
// Small helpers for the per-layer tests: a one-layer graph with random parameters.
#include <memory>

#include "common/nn/graph.hpp"
#include "tests/support/gradcheck.hpp"

namespace surveyor::nn {

// A finalized graph input -> layer with parameters drawn uniformly from [-0.5, 0.5).
template <class L>
std::unique_ptr<Graph> single_layer(Shape input, L layer, std::uint64_t seed = 11, int threads = 1) {
  auto graph = std::make_unique<Graph>(input, threads);
  graph->add("layer", std::move(layer), {Graph::kInput});
  graph->finalize();
  Rng rng(seed);
  testing::fill_parameters(graph->parameters(), rng, -0.5f, 0.5f);
  return graph;
}

inline Tensor random_tensor(int batch, Shape shape, std::uint64_t seed, float lo = -1.0f, float hi = 1.0f) {
  Tensor t(batch, shape);
  Rng rng(seed);
  testing::fill_uniform(t, rng, lo, hi);
  return t;
}

}  // namespace surveyor::nn
