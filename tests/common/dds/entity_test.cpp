// Ownership rules of dds::Entity, one test per rule (fmt's buffered_file tests are the model).
#include "common/dds/entity.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <type_traits>
#include <utility>

#include "common/dds/error.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/waitset.hpp"

namespace surveyor::dds {
namespace {

// A deleted handle has no parent any more (dds_get_parent returns an error code).
bool alive(dds_entity_t handle) { return dds_get_parent(handle) > 0; }

TEST(Entity, IsMoveOnly) {
  static_assert(!std::is_copy_constructible_v<Entity>);
  static_assert(!std::is_copy_assignable_v<Entity>);
  static_assert(std::is_nothrow_move_constructible_v<Entity>);
  static_assert(std::is_nothrow_move_assignable_v<Entity>);
  static_assert(std::is_nothrow_destructible_v<Entity>);
}

TEST(Entity, ConstructorThrowsNamingTheEntityAndReturnCode) {
  try {
    Entity bad(DDS_RETCODE_BAD_PARAMETER, "writer on topic t");
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find("create writer on topic t"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dds_strretcode(DDS_RETCODE_BAD_PARAMETER)), std::string::npos);
  }
}

TEST(Entity, DestructorDeletesTheHandle) {
  Participant participant;
  dds_entity_t raw = 0;
  {
    Entity guard(dds_create_guardcondition(participant.get()), "guard");
    raw = guard.get();
    ASSERT_GT(raw, 0);
    ASSERT_TRUE(alive(raw));
  }
  EXPECT_FALSE(alive(raw));
}

TEST(Entity, MoveTransfersOwnershipAndEmptiesTheSource) {
  Participant participant;
  Entity a(dds_create_guardcondition(participant.get()), "guard");
  const dds_entity_t raw = a.get();
  Entity b(std::move(a));
  EXPECT_EQ(a.get(), 0);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_FALSE(a);
  EXPECT_EQ(b.get(), raw);
  Entity c;
  c = std::move(b);
  EXPECT_EQ(c.get(), raw);
  EXPECT_TRUE(alive(raw));
}

TEST(Entity, MoveAssignmentDeletesWhatTheTargetOwned) {
  Participant participant;
  Entity a(dds_create_guardcondition(participant.get()), "a");
  Entity b(dds_create_guardcondition(participant.get()), "b");
  const dds_entity_t old_b = b.get();
  b = std::move(a);
  EXPECT_FALSE(alive(old_b));
}

TEST(Entity, ResetTwiceIsSafe) {
  Participant participant;
  Entity guard(dds_create_guardcondition(participant.get()), "guard");
  guard.reset();
  EXPECT_FALSE(guard);
  guard.reset();  // no-op
  EXPECT_EQ(guard.get(), 0);
}

TEST(Entity, ChildOutlivingItsDeletedParentIsHarmless) {
  auto participant = std::make_unique<Participant>();
  Entity guard(dds_create_guardcondition(participant->get()), "guard");
  const dds_entity_t raw = guard.get();
  participant.reset();  // deletes the guard condition too
  EXPECT_FALSE(alive(raw));
  guard.reset();  // dds_delete reports "already deleted": ignored, nothing thrown or logged as an error
  EXPECT_FALSE(guard);
}

}  // namespace
}  // namespace surveyor::dds
