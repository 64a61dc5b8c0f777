#pragma once
// Topic<Binding>: a DDS topic typed by a common/wire binding (wire::WeightsTopic, ...). Each Writer and
// Reader owns its own Topic entity (Cyclone shares the underlying topic between same-named entities), so
// nothing outside needs to keep topics alive.
#include <dds/dds.h>

#include <string>

#include "common/dds/entity.hpp"

namespace surveyor::dds {

template <class Binding>
class Topic {
 public:
  explicit Topic(dds_entity_t participant)
      : topic_(dds_create_topic(participant, &Binding::descriptor(), Binding::kName, nullptr, nullptr),
               std::string("topic ") + Binding::kName) {}

  [[nodiscard]] dds_entity_t get() const { return topic_.get(); }
  [[nodiscard]] static const char* name() { return Binding::kName; }

 private:
  Entity topic_;
};

}  // namespace surveyor::dds
