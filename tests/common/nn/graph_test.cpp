// Skip connections (Add, Concat) and the Graph container: a node feeding two consumers must receive the
// sum of both gradients, and the flat parameter buffers must match the layout.
#include "common/nn/graph.hpp"

#include <gtest/gtest.h>

#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/linear.hpp"
#include "common/nn/layers/merge.hpp"
#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

TEST(Add, ForwardSumsAndRejectsShapeMismatch) {
  Graph graph({1, 1, 2});
  const int a = graph.add("a", Linear({.in_features = 2, .out_features = 3}), {Graph::kInput});
  const int b = graph.add("b", Linear({.in_features = 2, .out_features = 3}), {Graph::kInput});
  graph.add("sum", Add{}, {a, b});
  EXPECT_THROW(graph.add("bad", Add{}, {Graph::kInput, a}), std::invalid_argument);
  graph.finalize();
  Rng rng(1);
  testing::fill_parameters(graph.parameters(), rng);
  Tensor x = random_tensor(2, {1, 1, 2}, 2);
  const Tensor& y = graph.forward(x);
  for (std::size_t i = 0; i < y.size(); ++i) {
    EXPECT_FLOAT_EQ(y.data()[i], graph.output(a).data()[i] + graph.output(b).data()[i]);
  }
}

TEST(Concat, StacksChannelsFirstInputFirst) {
  Graph graph({2, 2, 1});
  const int c = graph.add("c", Conv2d({.in_channels = 1, .out_channels = 2, .kernel = 1}), {Graph::kInput});
  graph.add("cat", Concat{}, {Graph::kInput, c});
  graph.finalize();
  Rng rng(1);
  testing::fill_parameters(graph.parameters(), rng);
  Tensor x = random_tensor(1, {2, 2, 1}, 3);
  const Tensor& y = graph.forward(x);
  ASSERT_EQ(y.shape(), (Shape{2, 2, 3}));
  for (int yy = 0; yy < 2; ++yy)
    for (int xx = 0; xx < 2; ++xx) {
      EXPECT_EQ(y.at(0, yy, xx, 0), x.at(0, yy, xx, 0));
      EXPECT_EQ(y.at(0, yy, xx, 1), graph.output(c).at(0, yy, xx, 0));
      EXPECT_EQ(y.at(0, yy, xx, 2), graph.output(c).at(0, yy, xx, 1));
    }
}

TEST(Graph, SkipConnectionsGradientsMatchFiniteDifferences) {
  // input -> conv1 -> conv2 -> add(conv2, conv1) -> concat(add, input) -> conv3: conv1 and the input each
  // feed two consumers, so their gradients are sums.
  Graph graph({5, 5, 2});
  const int c1 = graph.add(
      "conv1",
      Conv2d({.in_channels = 2, .out_channels = 3, .kernel = 3, .padding = 1, .activation = Activation::kRelu}),
      {Graph::kInput});
  const int c2 = graph.add("conv2", Conv2d({.in_channels = 3, .out_channels = 3, .kernel = 3, .padding = 1}), {c1});
  const int sum = graph.add("skip", Add{}, {c2, c1});
  const int cat = graph.add("cat", Concat{}, {sum, Graph::kInput});
  graph.add("conv3", Conv2d({.in_channels = 5, .out_channels = 2, .kernel = 3, .stride = 2}), {cat});
  graph.finalize();
  Rng rng(4);
  testing::fill_parameters(graph.parameters(), rng, -0.5f, 0.5f);
  Tensor x = random_tensor(2, {5, 5, 2}, 5);
  const auto result = testing::check_graph(graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(Graph, ParametersLiveInOneAlignedFlatBuffer) {
  Graph graph({1, 1, 3});
  graph.add("fc1", Linear({.in_features = 3, .out_features = 5}), {Graph::kInput});
  graph.add("fc2", Linear({.in_features = 5, .out_features = 2}), {1});
  graph.finalize();
  const auto& layout = graph.parameters().layout();
  ASSERT_EQ(layout.size(), 4u);
  EXPECT_EQ(layout[0].name, "fc1.weight");
  EXPECT_EQ(layout[0].shape, (std::vector<int>{3, 5}));
  EXPECT_EQ(layout[1].name, "fc1.bias");
  EXPECT_EQ(layout[3].name, "fc2.bias");
  for (const auto& p : layout) EXPECT_EQ(p.offset % ParameterStore::kAlignment, 0u) << p.name;
  EXPECT_EQ(graph.parameters().parameter_count(), 15u + 5u + 10u + 2u);
  auto& fc1 = graph.layer_as<Linear>(1);
  EXPECT_EQ(fc1.weight().value, graph.parameters().values().data() + layout[0].offset);
  EXPECT_EQ(fc1.bias().grad, graph.parameters().grads().data() + layout[1].offset);
}

TEST(Graph, BackwardAccumulatesParameterGradientsAcrossCalls) {
  auto graph = single_layer({1, 1, 4}, Linear({.in_features = 4, .out_features = 3}));
  Tensor x = random_tensor(2, {1, 1, 4}, 6);
  graph->parameters().zero_grads();
  graph->forward(x);
  Tensor g = random_tensor(2, {1, 1, 3}, 7);
  Tensor g_copy = g;
  graph->backward(g);
  const std::vector<float> once(graph->parameters().grads().begin(), graph->parameters().grads().end());
  graph->forward(x);
  graph->backward(g_copy);
  for (std::size_t i = 0; i < once.size(); ++i) EXPECT_FLOAT_EQ(graph->parameters().grads()[i], 2.0f * once[i]);
}

}  // namespace
}  // namespace surveyor::nn
