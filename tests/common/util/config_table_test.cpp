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

// Fuzz finding (tests/data/fuzz/config/regressions/): a string field that is not UTF-8 was accepted, and
// writing the config into a checkpoint (to_json().dump()) then threw nlohmann's type_error.
TEST(ConfigTable, RejectsStringsThatAreNotUtf8SoTheJsonFormAlwaysSerialises) {
  Demo d;
  ConfigTable t = table_for(d);
  for (const char* bad : {"ru\xee-7", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "abc\xe2\x82"}) {
    EXPECT_THROW(t.set("name", bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(t.load_text("name: \"ru\xee-7\"\n", "bad.yaml"), std::runtime_error);
  t.set("name", "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x97\xba");  // café € 🗺
  EXPECT_EQ(d.name, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x97\xba");
  EXPECT_NO_THROW((void)t.to_json().dump());
}

TEST(ConfigTable, LoadsTextAndRefusesKeysThatAreNotPlainWords) {
  Demo d;
  ConfigTable t = table_for(d);
  t.load_text("steps: 7\nname: from-text\n", "inline");
  EXPECT_EQ(d.steps, 7);
  EXPECT_EQ(d.name, "from-text");
  try {
    t.load_text("[steps]: 1\n", "inline.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inline.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surveyor
