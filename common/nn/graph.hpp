#pragma once
// A network as a directed acyclic graph of layers. Node 0 is the input; every other node applies one
// layer to the outputs of earlier nodes, so insertion order is a topological order, and the last node added
// is the output. Skip connections are nodes with two inputs (Add, Concat).
//
// The graph owns the parameters of all its layers in one ParameterStore (flat value and gradient buffers),
// the thread pool its layers run on, and each node's output tensor: those outputs are the forward cache
// that backward reads, valid until the next forward.
#include <concepts>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/nn/layers/layer.hpp"
#include "common/nn/parameters.hpp"
#include "common/nn/tensor.hpp"
#include "common/nn/thread_pool.hpp"

namespace surveyor::nn {

class Graph {
 public:
  static constexpr int kInput = 0;

  // `input_shape` is the per-sample shape that layers are checked against as they are added.
  explicit Graph(Shape input_shape, int threads = 1);

  // Adds `layer` applied to the outputs of `inputs` (node ids); returns the new node's id. Its parameters
  // are named "<name>.<parameter>". Throws std::invalid_argument on a bad name, id or shape.
  int add(std::string name, std::unique_ptr<Layer> layer, std::vector<int> inputs);
  template <class L>
  requires std::derived_from<L, Layer>
  int add(std::string name, L layer, std::vector<int> inputs) {
    return add(std::move(name), std::make_unique<L>(std::move(layer)), std::move(inputs));
  }
  // Allocates the parameters (zero) and binds them to the layers. No node can be added afterwards.
  void finalize();

  // Runs on `threads` threads from now on (1 = the calling thread only).
  void set_threads(int threads);
  [[nodiscard]] int threads() const { return pool_->threads(); }
  [[nodiscard]] ThreadPool& pool() { return *pool_; }

  // Output of the last node for a batch of inputs [batch][h][w][c]. `input` must stay alive and unchanged
  // until backward.
  const Tensor& forward(const Tensor& input);
  // The same from raw bytes (observations): input = scale * bytes, converted into a buffer the graph owns.
  const Tensor& forward_bytes(std::span<const std::uint8_t> bytes, int batch, Shape shape, float scale);

  // Back-propagates dL/d(output) (which it overwrites) through the latest forward: adds dL/d(parameters)
  // to parameters().grads() and, if grad_input is not null, writes dL/d(input) there.
  void backward(Tensor& grad_output, Tensor* grad_input = nullptr);

  [[nodiscard]] ParameterStore& parameters() { return parameters_; }
  [[nodiscard]] const ParameterStore& parameters() const { return parameters_; }
  [[nodiscard]] int size() const { return static_cast<int>(nodes_.size()); }
  [[nodiscard]] int output_node() const { return size() - 1; }
  [[nodiscard]] const std::string& name(int node) const { return nodes_.at(static_cast<std::size_t>(node)).name; }
  [[nodiscard]] Shape shape(int node) const { return nodes_.at(static_cast<std::size_t>(node)).shape; }
  [[nodiscard]] Shape input_shape() const { return shape(kInput); }
  [[nodiscard]] Shape output_shape() const { return shape(output_node()); }
  [[nodiscard]] Layer& layer(int node);
  template <class L>
  [[nodiscard]] L& layer_as(int node) {
    return dynamic_cast<L&>(layer(node));
  }
  // Output of `node` in the latest forward.
  [[nodiscard]] const Tensor& output(int node) const;

  // Multiply-adds of one forward pass per sample, at the nominal input shape.
  [[nodiscard]] double forward_macs() const;
  // {"input": [h, w, c], "nodes": [{"name", "kind", "inputs": [names], "config": {...}}, ...]}
  [[nodiscard]] nlohmann::json architecture() const;

 private:
  struct Node {
    std::string name;
    std::unique_ptr<Layer> layer;  // null for the input node
    std::vector<int> inputs;
    Shape shape;
    std::vector<int> parameter_indices;
    Tensor output;  // [batch][shape]; unused for the input node
    Tensor grad;    // [batch][shape]: dL/d(output) during backward
  };

  std::vector<Node> nodes_;
  ParameterStore parameters_;
  std::unique_ptr<ThreadPool> pool_;
  const Tensor* input_ = nullptr;  // the latest forward's input
  Tensor byte_input_;              // forward_bytes' converted input
  bool finalized_ = false;
};

}  // namespace surveyor::nn
