#pragma once
// One table of named fields drives a config's parsing (--key=value overrides, a YAML or JSON file),
// its --help text, its startup log and its JSON form in checkpoints. A config struct stays a plain
// aggregate with defaults; the table only points into it.
//
//   PpoConfig c;
//   ConfigTable t;
//   t.add("learning_rate", &c.learning_rate, "Adam step size");
//   t.set("learning_rate", "3e-4");        // throws naming the field and the bad value
//   t.load_file("ppo.yaml");               // keys must be known fields
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace surveyor {

// "0.25,0.5" -> {0.25, 0.5} (a list-valued field is a string of comma-separated numbers); throws
// std::invalid_argument naming `field` for an empty list or an entry that is not a finite number.
[[nodiscard]] std::vector<double> parse_number_list(const std::string& text, const std::string& field);

class ConfigTable {
 public:
  using Target = std::variant<int*, std::int64_t*, std::uint64_t*, float*, double*, bool*, std::string*>;

  struct Field {
    std::string name;
    Target target;
    std::string help;
  };

  void add(std::string name, Target target, std::string help);

  // Sets one field from text; throws std::invalid_argument naming the field and value on an unknown
  // name, a value that does not parse completely, a non-finite float, or a string that is not UTF-8.
  void set(std::string_view name, std::string_view value);
  // "key=value" (the CLI's --key=value form without the dashes).
  void set_assignment(std::string_view assignment);
  // A YAML (or JSON, which is YAML) mapping of field names to scalars; throws naming the file.
  void load_file(const std::filesystem::path& path);
  // The same from text already in memory; std::runtime_error names `source`.
  void load_text(std::string_view text, std::string_view source);
  // Every field from a JSON object as written by to_json(); unknown keys are errors.
  void load_json(const nlohmann::json& j, std::string_view source);

  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] std::string help() const;      // "name (default): help" lines
  [[nodiscard]] std::string describe() const;  // "name = value" lines for the startup log
  [[nodiscard]] const std::vector<Field>& fields() const { return fields_; }

 private:
  [[nodiscard]] const Field* find(std::string_view name) const;
  std::vector<Field> fields_;
};

}  // namespace surveyor
