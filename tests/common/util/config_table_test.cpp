#include "common/util/config_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace surveyor {
namespace {

struct Demo {
  int steps = 10;
  double lr = 0.001;
  bool anneal = true;
  std::string name = "run";
};

ConfigTable table_for(Demo& d) {
  ConfigTable t;
  t.add("steps", &d.steps, "rollout length");
  t.add("lr", &d.lr, "learning rate");
  t.add("anneal", &d.anneal, "anneal the learning rate");
  t.add("name", &d.name, "run name");
  return t;
}

TEST(ConfigTable, SetsFieldsFromTextAndRoundTripsThroughJson) {
  Demo d;
  ConfigTable t = table_for(d);
  t.set_assignment("steps=128");
  t.set("lr", "3e-4");
  t.set("anneal", "false");
  EXPECT_EQ(d.steps, 128);
  EXPECT_DOUBLE_EQ(d.lr, 3e-4);
  EXPECT_FALSE(d.anneal);
  Demo e;
  ConfigTable u = table_for(e);
  u.load_json(t.to_json(), "test");
  EXPECT_EQ(e.steps, 128);
  EXPECT_EQ(e.name, "run");
  EXPECT_FALSE(e.anneal);
}

TEST(ConfigTable, RejectsUnknownFieldsAndBadValuesNamingThem) {
  Demo d;
  ConfigTable t = table_for(d);
  try {
    t.set("stepz", "1");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'stepz'"), std::string::npos);
  }
  EXPECT_THROW(t.set("steps", "12abc"), std::invalid_argument);
  EXPECT_THROW(t.set("lr", "nan"), std::invalid_argument);
  EXPECT_THROW(t.set("anneal", "maybe"), std::invalid_argument);
  EXPECT_THROW(t.set_assignment("steps"), std::invalid_argument);
}

TEST(ConfigTable, LoadsYamlFilesAndNamesTheFileOnError) {
  const auto dir = std::filesystem::temp_directory_path() / ("cfg_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "good.yaml") << "steps: 64\nlr: 0.01\n";
    std::ofstream(dir / "bad.yaml") << "steps: many\n";
    std::ofstream(dir / "list.yaml") << "- 1\n- 2\n";
  }
  Demo d;
  ConfigTable t = table_for(d);
  t.load_file(dir / "good.yaml");
  EXPECT_EQ(d.steps, 64);
  try {
    t.load_file(dir / "bad.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'steps'"), std::string::npos);
  }
  EXPECT_THROW(t.load_file(dir / "list.yaml"), std::runtime_error);
  EXPECT_THROW(t.load_file(dir / "missing.yaml"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace surveyor
