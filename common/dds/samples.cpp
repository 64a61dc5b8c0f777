#include "common/dds/samples.hpp"

#include <spdlog/spdlog.h>

#include <new>
#include <utility>

namespace surveyor::dds {

void return_loan_noexcept(dds_entity_t reader, void** samples, std::int32_t count) noexcept {
  if (count <= 0) return;
  if (const dds_return_t rc = dds_return_loan(reader, samples, count); rc != DDS_RETCODE_OK) {
    spdlog::warn("dds: return loan of {} samples failed: {}", count, dds_strretcode(rc));
  }
}

SampleBuffer::SampleBuffer(const dds_topic_descriptor_t& descriptor, std::size_t count)
    : descriptor_(&descriptor), samples_(count, nullptr) {
  for (void*& sample : samples_) {
    sample = dds_alloc(descriptor.m_size);  // zeroed: empty sequences, null strings
    if (sample == nullptr) {
      release();
      throw std::bad_alloc();
    }
  }
}

SampleBuffer::SampleBuffer(SampleBuffer&& other) noexcept
    : descriptor_(std::exchange(other.descriptor_, nullptr)), samples_(std::exchange(other.samples_, {})) {}

SampleBuffer& SampleBuffer::operator=(SampleBuffer&& other) noexcept {
  if (this != &other) {
    release();
    descriptor_ = std::exchange(other.descriptor_, nullptr);
    samples_ = std::exchange(other.samples_, {});
  }
  return *this;
}

void SampleBuffer::release() noexcept {
  for (void* sample : samples_) {
    if (sample != nullptr) dds_sample_free(sample, descriptor_, DDS_FREE_ALL);
  }
  samples_.clear();
}

}  // namespace surveyor::dds
