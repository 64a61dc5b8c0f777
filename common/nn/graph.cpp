#include "common/nn/graph.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {

Graph::Graph(Shape input_shape, int threads) : pool_(std::make_unique<ThreadPool>(threads)) {
  if (input_shape.size() == 0) throw std::invalid_argument("Graph: empty input shape");
  nodes_.push_back(Node{"input", nullptr, {}, input_shape, {}, {}, {}});
}

int Graph::add(std::string name, std::unique_ptr<Layer> layer, std::vector<int> inputs) {
  if (finalized_) throw std::logic_error(fmt::format("Graph::add({}): graph already finalized", name));
  if (name.empty() || name.find('.') != std::string::npos) {
    throw std::invalid_argument(fmt::format("Graph::add: bad node name '{}' (empty or contains '.')", name));
  }
  for (const Node& node : nodes_) {
    if (node.name == name) throw std::invalid_argument(fmt::format("Graph::add: duplicate node name '{}'", name));
  }
  if (layer == nullptr) throw std::invalid_argument(fmt::format("Graph::add({}): null layer", name));
  if (static_cast<int>(inputs.size()) != layer->arity()) {
    throw std::invalid_argument(
        fmt::format("Graph::add({}): {} takes {} inputs, got {}", name, layer->kind(), layer->arity(), inputs.size()));
  }
  std::vector<Shape> input_shapes;
  for (int id : inputs) {
    if (id < 0 || id >= size()) throw std::invalid_argument(fmt::format("Graph::add({}): no node {}", name, id));
    input_shapes.push_back(nodes_[static_cast<std::size_t>(id)].shape);
  }
  Shape shape;
  try {
    shape = layer->output_shape(input_shapes);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("Graph::add({}): {}", name, e.what()));
  }
  std::vector<int> parameter_indices;
  for (const ParameterSpec& spec : layer->parameter_specs()) {
    parameter_indices.push_back(parameters_.add(name + "." + spec.name, spec.shape));
  }
  nodes_.push_back(
      Node{std::move(name), std::move(layer), std::move(inputs), shape, std::move(parameter_indices), {}, {}});
  return size() - 1;
}

void Graph::finalize() {
  if (finalized_) return;
  if (size() < 2) throw std::logic_error("Graph::finalize: no layers");
  parameters_.allocate();
  for (Node& node : nodes_) {
    if (node.layer == nullptr) continue;
    std::vector<ParameterSlot> slots;
    for (int index : node.parameter_indices) {
      auto value = parameters_.value(index);
      slots.push_back(ParameterSlot{value.data(), parameters_.grad(index).data(), value.size()});
    }
    node.layer->bind_parameters(slots);
  }
  finalized_ = true;
}

void Graph::set_threads(int threads) {
  if (threads != pool_->threads()) pool_ = std::make_unique<ThreadPool>(threads);
}

Layer& Graph::layer(int node) {
  if (node <= kInput || node >= size()) throw std::out_of_range(fmt::format("Graph::layer: no layer node {}", node));
  return *nodes_[static_cast<std::size_t>(node)].layer;
}

const Tensor& Graph::output(int node) const {
  if (node == kInput) {
    if (input_ == nullptr) throw std::logic_error("Graph::output: no forward yet");
    return *input_;
  }
  return nodes_.at(static_cast<std::size_t>(node)).output;
}

const Tensor& Graph::forward(const Tensor& input) {
  if (!finalized_) throw std::logic_error("Graph::forward: finalize() first");
  input_ = &input;
  std::vector<const Tensor*> inputs;
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    Node& node = nodes_[i];
    inputs.clear();
    for (int id : node.inputs) inputs.push_back(&output(id));
    node.layer->forward(inputs, node.output, *pool_);
  }
  return nodes_.back().output;
}

const Tensor& Graph::forward_bytes(std::span<const std::uint8_t> bytes, int batch, Shape shape, float scale) {
  if (bytes.size() != static_cast<std::size_t>(batch) * shape.size()) {
    throw std::invalid_argument(
        fmt::format("Graph::forward_bytes: {} bytes for {} samples of {}", bytes.size(), batch, shape.str()));
  }
  byte_input_.resize(batch, shape);
  float* out = byte_input_.data();
  parallel_blocks(*pool_, bytes.size(), kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) out[i] = scale * static_cast<float>(bytes[i]);
  });
  return forward(byte_input_);
}

void Graph::backward(Tensor& grad_output, Tensor* grad_input) {
  if (input_ == nullptr) throw std::logic_error("Graph::backward: no forward yet");
  const Tensor& out = nodes_.back().output;
  if (grad_output.batch() != out.batch() || !(grad_output.shape() == out.shape())) {
    throw std::invalid_argument(fmt::format("Graph::backward: gradient {} x {} for output {} x {}", grad_output.batch(),
                                            grad_output.shape().str(), out.batch(), out.shape().str()));
  }
  // needs[k]: dL/d(output of k) is wanted, because k or an ancestor has parameters (or k is the input and
  // the caller asked for its gradient).
  const std::size_t n = nodes_.size();
  std::vector<char> needs(n, 0);
  needs[0] = grad_input != nullptr ? 1 : 0;
  for (std::size_t i = 1; i < n; ++i) {
    needs[i] = nodes_[i].parameter_indices.empty() ? 0 : 1;
    for (int id : nodes_[i].inputs) needs[i] = static_cast<char>(needs[i] | needs[static_cast<std::size_t>(id)]);
  }
  std::vector<char> written(n, 0);  // a gradient has reached this node (later writers accumulate)
  written[n - 1] = 1;
  auto grad_of = [&](std::size_t id) -> Tensor* {
    if (id == 0) return grad_input;
    return id == n - 1 ? &grad_output : &nodes_[id].grad;
  };
  std::vector<const Tensor*> inputs;
  std::vector<GradTarget> targets;
  for (std::size_t i = n - 1; i >= 1; --i) {
    Node& node = nodes_[i];
    if (!written[i] || !needs[i]) continue;
    inputs.clear();
    targets.clear();
    for (int id : node.inputs) {
      const auto k = static_cast<std::size_t>(id);
      inputs.push_back(&output(id));
      if (!needs[k]) {
        targets.push_back(GradTarget{});
        continue;
      }
      targets.push_back(GradTarget{grad_of(k), written[k] != 0});
      written[k] = 1;
    }
    node.layer->backward(inputs, node.output, *grad_of(i), targets, *pool_);
  }
}

double Graph::forward_macs() const {
  double total = 0.0;
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    std::vector<Shape> shapes;
    for (int id : nodes_[i].inputs) shapes.push_back(nodes_[static_cast<std::size_t>(id)].shape);
    total += nodes_[i].layer->forward_macs(shapes);
  }
  return total;
}

nlohmann::json Graph::architecture() const {
  const Shape in = input_shape();
  nlohmann::json nodes = nlohmann::json::array();
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    nlohmann::json input_names = nlohmann::json::array();
    for (int id : nodes_[i].inputs) input_names.push_back(nodes_[static_cast<std::size_t>(id)].name);
    nodes.push_back({{"name", nodes_[i].name},
                     {"kind", nodes_[i].layer->kind()},
                     {"inputs", input_names},
                     {"config", nodes_[i].layer->config()}});
  }
  return {{"input", {in.h, in.w, in.c}}, {"nodes", nodes}};
}

}  // namespace surveyor::nn
