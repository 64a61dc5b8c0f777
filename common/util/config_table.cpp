#include "common/util/config_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/util/atomic_file.hpp"

namespace surveyor {

std::vector<double> parse_number_list(const std::string& text, const std::string& field) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw std::invalid_argument(fmt::format("{}: '{}' is not a comma-separated list of numbers", field, text));
    }
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument(fmt::format("{}: empty list", field));
  return out;
}
namespace {

template <typename T>
T parse_number(std::string_view name, std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) {
    throw std::invalid_argument(fmt::format("config field '{}': '{}' is not a valid {}", name, text,
                                            std::is_floating_point_v<T> ? "number" : "integer"));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      throw std::invalid_argument(fmt::format("config field '{}': '{}' is not finite", name, text));
  }
  return value;
}

// Strict UTF-8 (no overlong forms, surrogates or code points above U+10FFFF): configs are written into
// checkpoints as JSON, which cannot hold anything else.
bool is_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (text.size() - i < len) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    constexpr std::uint32_t kMinOfLength[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMinOfLength[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

std::string parse_string(std::string_view name, std::string_view text) {
  if (!is_utf8(text)) {
    throw std::invalid_argument(fmt::format("config field '{}': value is not valid UTF-8", name));
  }
  return std::string(text);
}

bool parse_bool(std::string_view name, std::string_view text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw std::invalid_argument(fmt::format("config field '{}': '{}' is not a boolean (true/false)", name, text));
}

std::string value_text(const ConfigTable::Target& target) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return *p;
        else return fmt::format("{}", *p);
      },
      target);
}

}  // namespace

void ConfigTable::add(std::string name, Target target, std::string help) {
  if (find(name) != nullptr) throw std::logic_error(fmt::format("ConfigTable: field '{}' added twice", name));
  fields_.push_back(Field{std::move(name), target, std::move(help)});
}

const ConfigTable::Field* ConfigTable::find(std::string_view name) const {
  for (const auto& f : fields_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void ConfigTable::set(std::string_view name, std::string_view value) {
  const Field* f = find(name);
  if (f == nullptr) throw std::invalid_argument(fmt::format("unknown config field '{}' (see --help-config)", name));
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) *p = parse_bool(name, value);
        else if constexpr (std::is_same_v<T, std::string>) *p = parse_string(name, value);
        else *p = parse_number<T>(name, value);
      },
      f->target);
}

void ConfigTable::set_assignment(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument(fmt::format("config override '{}' is not of the form key=value", assignment));
  }
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void ConfigTable::load_file(const std::filesystem::path& path) { load_text(read_file(path), path.string()); }

void ConfigTable::load_text(std::string_view text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: not valid YAML: {}", source, e.what()));
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw std::runtime_error(fmt::format("{}: config must be a mapping of field: value", source));
  for (const auto& kv : root) {
    // A key that is itself a list or mapping ("[a]: 1") has no string form: refuse it before as<>() throws.
    if (!kv.first.IsScalar()) throw std::runtime_error(fmt::format("{}: a field name is not a plain word", source));
    const auto key = kv.first.as<std::string>();
    if (!kv.second.IsScalar()) throw std::runtime_error(fmt::format("{}: field '{}' must be a scalar", source, key));
    try {
      set(key, kv.second.as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}: {}", source, e.what()));
    }
  }
}

void ConfigTable::load_json(const nlohmann::json& j, std::string_view source) {
  if (!j.is_object()) throw std::runtime_error(fmt::format("{}: config must be a JSON object", source));
  for (const auto& [key, value] : j.items()) {
    try {
      set(key, value.is_string() ? value.get<std::string>() : value.dump());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}: {}", source, e.what()));
    }
  }
}

nlohmann::json ConfigTable::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fields_) {
    std::visit([&](auto* p) { j[f.name] = *p; }, f.target);
  }
  return j;
}

std::string ConfigTable::help() const {
  std::string out;
  for (const auto& f : fields_) out += fmt::format("  {:<26} {:<12} {}\n", f.name, value_text(f.target), f.help);
  return out;
}

std::string ConfigTable::describe() const {
  std::string out;
  for (const auto& f : fields_) out += fmt::format("{}={} ", f.name, value_text(f.target));
  return out;
}

}  // namespace surveyor
