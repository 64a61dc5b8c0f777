// Fuzz target: config files (common/util/config_table.hpp) into a table with one field of every type,
// as YAML text, as JSON (load_json) when the text parses as JSON, and each line as a --key=value override.
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/util/config_table.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

struct AllTypes {
  int i = 1;
  std::int64_t i64 = 2;
  std::uint64_t u64 = 3;
  float f = 4.0F;
  double d = 5.0;
  bool b = true;
  std::string s = "six";
};

surveyor::ConfigTable table_for(AllTypes& c) {
  surveyor::ConfigTable t;
  t.add("i", &c.i, "int");
  t.add("i64", &c.i64, "int64");
  t.add("u64", &c.u64, "uint64");
  t.add("f", &c.f, "float");
  t.add("d", &c.d, "double");
  t.add("b", &c.b, "bool");
  t.add("s", &c.s, "string");
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::string_view text = fuzz::as_text(std::span(data, size));
  AllTypes c;
  ConfigTable table = table_for(c);
  try {
    table.load_text(text, "fuzz.yaml");
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, "fuzz.yaml");
  }
  // Whatever loaded must round-trip through the JSON form written into checkpoints.
  AllTypes copy;
  ConfigTable copy_table = table_for(copy);
  copy_table.load_json(table.to_json(), "fuzz.json");
  if (copy_table.describe() != table.describe()) fuzz::fuzz_fail("config changed in a JSON round trip");
  (void)table.to_json().dump();  // checkpoints store this text: it must always serialise

  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_discarded()) {
    try {
      table.load_json(j, "fuzz.json");
    } catch (const std::runtime_error& e) {
      fuzz::expect_names_source(e, "fuzz.json");
    }
  }
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    try {
      table.set_assignment(text.substr(begin, end - begin));
    } catch (const std::invalid_argument&) {
      // Expected for most lines; the message is for a human at a terminal.
    }
    begin = end + 1;
  }
  return 0;
}
