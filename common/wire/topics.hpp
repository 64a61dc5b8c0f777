#pragma once
// Topic bindings: each pairs a message struct (common/wire/messages.hpp) with its DDS topic name, the
// idlc-generated type descriptor and the conversion to and from the generated C struct. common/dds's
// Writer<Binding> and Reader<Binding> are templates over these; the generated structs themselves appear
// only in topics.cpp.
//
// Encoding borrows: the C struct handed to the visitor points into the message's vectors and strings
// (no copy), so it is valid only during the call. Decoding copies out of the (loaned) sample.
#include <dds/dds.h>

#include "common/wire/messages.hpp"

namespace surveyor::wire {

// Called with a fully encoded C sample; returns the dds_write (or similar) result code.
using SampleVisitor = dds_return_t (*)(const void* sample, void* context);

#define SURVEYOR_WIRE_TOPIC(Binding, MessageType, topic_name)                               \
  struct Binding {                                                                          \
    using Message = MessageType;                                                            \
    static constexpr const char* kName = topic_name;                                        \
    static const dds_topic_descriptor_t& descriptor();                                      \
    /* Throws std::length_error if a field exceeds a DDS sequence (2^32 - 1), */            \
    /* std::invalid_argument for an enum value the IDL does not define.       */            \
    static dds_return_t encode(const Message& message, SampleVisitor visit, void* context); \
    /* `out` keeps its capacity: decoding into a reused message does not allocate. */       \
    static void decode(const void* sample, Message& out);                                   \
  }

SURVEYOR_WIRE_TOPIC(WeightsTopic, PolicyWeights, "surveyor_PolicyWeights");
SURVEYOR_WIRE_TOPIC(TrajectoryTopic, TrajectoryChunk, "surveyor_TrajectoryChunk");
SURVEYOR_WIRE_TOPIC(LearnerStatusTopic, LearnerStatus, "surveyor_LearnerStatus");
SURVEYOR_WIRE_TOPIC(ActorStatusTopic, ActorStatus, "surveyor_ActorStatus");
SURVEYOR_WIRE_TOPIC(PredictRequestTopic, PredictRequest, "surveyor_PredictRequest");
SURVEYOR_WIRE_TOPIC(PredictReplyTopic, PredictReply, "surveyor_PredictReply");

#undef SURVEYOR_WIRE_TOPIC

}  // namespace surveyor::wire
