#pragma once
// Sample memory for Reader: returning loans without throwing, and the preallocated-sample alternative.
#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace surveyor::dds {

// dds_return_loan, for use from a scope guard: never throws, logs a failure.
void return_loan_noexcept(dds_entity_t reader, void** samples, std::int32_t count) noexcept;

// `count` zeroed C samples of one generated type, owned: freed (contents and all) with the descriptor.
// dds_take into them reuses their sequence buffers from one take to the next.
class SampleBuffer {
 public:
  SampleBuffer() = default;
  SampleBuffer(const dds_topic_descriptor_t& descriptor, std::size_t count);
  ~SampleBuffer() { release(); }
  SampleBuffer(const SampleBuffer&) = delete;
  SampleBuffer& operator=(const SampleBuffer&) = delete;
  SampleBuffer(SampleBuffer&& other) noexcept;
  SampleBuffer& operator=(SampleBuffer&& other) noexcept;

  [[nodiscard]] void** data() { return samples_.data(); }
  [[nodiscard]] std::size_t size() const { return samples_.size(); }

 private:
  void release() noexcept;
  const dds_topic_descriptor_t* descriptor_ = nullptr;
  std::vector<void*> samples_;
};

}  // namespace surveyor::dds
