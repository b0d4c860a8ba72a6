#include "undulate/io/config.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "undulate/core/error.hpp"
#include "undulate/io/csv_reader.hpp"

namespace undulate::io {
namespace {

std::string trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  const auto end = s.find_last_not_of(" \t");
  return std::string(s.substr(begin, end - begin + 1));
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(trim(path.substr(start, dot - start)));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

std::optional<double> as_number(const toml::node& node) {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<double>(v->get());
  return std::nullopt;
}

}  // namespace

struct ConfigTable::Toml {
  static const toml::table& table(const ConfigTable& t) {
    return *static_cast<const toml::table*>(t.table_);
  }
  static const toml::node* lookup(const ConfigTable& t, std::string_view key) {
    return table(t).get(key);
  }
  // "SOURCE:LINE" of `key` (its node, or the table's line when absent), or the override.
  static std::string location(const ConfigTable& t, std::string_view key, const toml::node* node) {
    const auto override = t.document_->overrides_.find(t.key_path(key));
    if (override != t.document_->overrides_.end()) return override->second;
    const toml::source_region& region = node != nullptr ? node->source() : table(t).source();
    std::string where = t.document_->source();
    if (region.begin.line > 0) where += ":" + std::to_string(region.begin.line);
    return where;
  }
};

ConfigDocument ConfigDocument::parse(std::string_view text, std::string source) {
  ConfigDocument doc;
  doc.source_ = std::move(source);
  doc.resolved_ = std::make_shared<nlohmann::json>(nlohmann::json::object());
  try {
    doc.root_ = std::make_shared<toml::table>(toml::parse(text, doc.source_));
  } catch (const toml::parse_error& e) {
    throw InputError(doc.source_ + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  return doc;
}

ConfigDocument ConfigDocument::from_file(const std::string& path) {
  std::ifstream in = open_text_input(path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

void ConfigDocument::set(std::string_view assignment) {
  // The library's name for it; the CLI renames its own --set values (cli::name_set_flags).
  const std::string label = "override " + std::string(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) throw InputError(label + ": expected key.path=value");
  const auto parts = split_path(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  for (const auto& part : parts) {
    if (part.empty()) throw InputError(label + ": empty key in the key path");
  }
  if (value.empty()) throw InputError(label + ": missing value");
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value, label);
  } catch (const toml::parse_error&) {
    // A bare word such as `granular` is taken as a string.
    toml::table quoted;
    quoted.insert("value", value);
    parsed = std::move(quoted);
  }
  auto* table = static_cast<toml::table*>(root_.get());
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = table->get(parts[i]);
    if (child == nullptr) {
      table->insert(parts[i], toml::table{});
      child = table->get(parts[i]);
    }
    table = child->as_table();
    if (table == nullptr) throw InputError(label + ": " + parts[i] + " is not a table");
  }
  table->insert_or_assign(parts.back(), *parsed.get("value"));
  std::string path;
  for (const auto& part : parts) path += (path.empty() ? "" : ".") + part;
  overrides_[path] = label;
}

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lower_open ? v > lower : v >= lower;
  const bool below = upper_open ? v < upper : v <= upper;
  return above && below;
}

std::string Bounds::describe() const {
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  const std::string lo = (lower_open ? "> " : ">= ") + format_number(lower);
  const std::string hi = (upper_open ? "< " : "<= ") + format_number(upper);
  if (has_lower && has_upper) return "must be " + lo + " and " + hi;
  if (has_lower) return "must be " + lo;
  if (has_upper) return "must be " + hi;
  return "must be finite";
}

ConfigTable::ConfigTable(ConfigDocument& document, const void* table, std::string path,
                         nlohmann::json* resolved)
    : document_(&document), table_(table), path_(std::move(path)), resolved_(resolved) {}

ConfigTable ConfigTable::root(ConfigDocument& document) {
  return ConfigTable(document, document.root_.get(), "", document.resolved_.get());
}

std::string ConfigTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ConfigTable::where(std::string_view key) const {
  return Toml::location(*this, key, Toml::lookup(*this, key)) + ": " + key_path(key);
}

bool ConfigTable::overridden(std::string_view key) const {
  return document_->overrides_.count(key_path(key)) > 0;
}

void ConfigTable::ignore(std::string_view key) const {
  used_.emplace(key);
}

void ConfigTable::fail(std::string_view key, const std::string& reason) const {
  throw InputError(Toml::location(*this, key, Toml::lookup(*this, key)) + ": " + key_path(key) +
                   ": " + reason);
}

bool ConfigTable::has(std::string_view key) const {
  return Toml::lookup(*this, key) != nullptr;
}

void ConfigTable::record(std::string_view key, nlohmann::json value) const {
  used_.emplace(key);
  if (resolved_ != nullptr) (*resolved_)[std::string(key)] = std::move(value);
}

double ConfigTable::number(std::string_view key, double fallback, Bounds bounds) const {
  const toml::node* node = Toml::lookup(*this, key);
  double v = fallback;
  if (node != nullptr) {
    const auto parsed = as_number(*node);
    if (!parsed) fail(key, std::string("expected a number, got ") + type_name(*node));
    v = *parsed;
    if (!bounds.contains(v)) fail(key, bounds.describe() + ", got " + format_number(v));
  }
  record(key, v);
  return v;
}

double ConfigTable::required_number(std::string_view key, Bounds bounds) const {
  if (!has(key)) fail(key, "missing (required)");
  return number(key, 0.0, bounds);
}

int ConfigTable::integer(std::string_view key, int fallback, int lower, int upper) const {
  const toml::node* node = Toml::lookup(*this, key);
  int v = fallback;
  if (node != nullptr) {
    const auto* parsed = node->as_integer();
    if (parsed == nullptr) fail(key, std::string("expected an integer, got ") + type_name(*node));
    const auto raw = parsed->get();
    if (raw < lower || raw > upper) {
      fail(key, "must be >= " + std::to_string(lower) + " and <= " + std::to_string(upper) +
                    ", got " + std::to_string(raw));
    }
    v = static_cast<int>(raw);
  }
  record(key, v);
  return v;
}

bool ConfigTable::boolean(std::string_view key, bool fallback) const {
  const toml::node* node = Toml::lookup(*this, key);
  bool v = fallback;
  if (node != nullptr) {
    const auto* parsed = node->as_boolean();
    if (parsed == nullptr)
      fail(key, std::string("expected true or false, got ") + type_name(*node));
    v = parsed->get();
  }
  record(key, v);
  return v;
}

std::string ConfigTable::string(std::string_view key, std::string_view fallback,
                                const std::vector<std::string>& allowed) const {
  const toml::node* node = Toml::lookup(*this, key);
  std::string v(fallback);
  if (node != nullptr) {
    const auto* parsed = node->as_string();
    if (parsed == nullptr) fail(key, std::string("expected a string, got ") + type_name(*node));
    v = parsed->get();
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string choices;
    for (const auto& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
    fail(key, "unknown value \"" + v + "\" (expected one of: " + choices + ")");
  }
  record(key, v);
  return v;
}

std::vector<double> ConfigTable::numbers(std::string_view key, const std::vector<double>& fallback,
                                         Bounds bounds) const {
  const toml::node* node = Toml::lookup(*this, key);
  std::vector<double> v = fallback;
  if (node != nullptr) {
    const auto* array = node->as_array();
    if (array == nullptr) fail(key, std::string("expected an array, got ") + type_name(*node));
    v.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto parsed = as_number(*array->get(i));
      const std::string item = "[" + std::to_string(i) + "]";
      if (!parsed) fail(key, item + " expected a number, got " + type_name(*array->get(i)));
      if (!bounds.contains(*parsed)) {
        fail(key, item + " " + bounds.describe() + ", got " + format_number(*parsed));
      }
      v.push_back(*parsed);
    }
  }
  record(key, v);
  return v;
}

std::vector<std::string> ConfigTable::strings(std::string_view key,
                                              const std::vector<std::string>& fallback) const {
  const toml::node* node = Toml::lookup(*this, key);
  std::vector<std::string> v = fallback;
  if (node != nullptr) {
    const auto* array = node->as_array();
    if (array == nullptr)
      fail(key, std::string("expected an array of strings, got ") + type_name(*node));
    v.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto* item = array->get(i)->as_string();
      if (item == nullptr) fail(key, "[" + std::to_string(i) + "] expected a string");
      v.push_back(item->get());
    }
  }
  record(key, v);
  return v;
}

std::vector<std::vector<double>> ConfigTable::matrix(std::string_view key) const {
  const toml::node* node = Toml::lookup(*this, key);
  std::vector<std::vector<double>> rows;
  if (node == nullptr) return rows;
  const auto* array = node->as_array();
  if (array == nullptr)
    fail(key, std::string("expected an array of rows, got ") + type_name(*node));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* row = array->get(i)->as_array();
    if (row == nullptr) fail(key, "row " + std::to_string(i) + " is not an array");
    std::vector<double> values;
    for (std::size_t j = 0; j < row->size(); ++j) {
      const auto parsed = as_number(*row->get(j));
      if (!parsed || !std::isfinite(*parsed)) {
        fail(key, "row " + std::to_string(i) + " column " + std::to_string(j) +
                      " is not a finite number");
      }
      values.push_back(*parsed);
    }
    if (!rows.empty() && values.size() != rows.front().size()) {
      fail(key, "row " + std::to_string(i) + " has " + std::to_string(values.size()) +
                    " entries, row 0 has " + std::to_string(rows.front().size()));
    }
    rows.push_back(std::move(values));
  }
  record(key, rows);
  return rows;
}

ConfigTable ConfigTable::table(std::string_view key) const {
  const toml::node* node = Toml::lookup(*this, key);
  used_.emplace(key);
  nlohmann::json* child_resolved = nullptr;
  if (resolved_ != nullptr) {
    auto& slot = (*resolved_)[std::string(key)];
    if (!slot.is_object()) slot = nlohmann::json::object();
    child_resolved = &slot;
  }
  if (node == nullptr) {
    auto empty = std::make_shared<const toml::table>();
    ConfigTable child(*document_, empty.get(), key_path(key), child_resolved);
    child.empty_ = std::move(empty);
    return child;
  }
  const auto* t = node->as_table();
  if (t == nullptr) fail(key, std::string("expected a table, got ") + type_name(*node));
  return ConfigTable(*document_, t, key_path(key), child_resolved);
}

std::vector<ConfigTable> ConfigTable::tables(std::string_view key) const {
  const toml::node* node = Toml::lookup(*this, key);
  used_.emplace(key);
  std::vector<ConfigTable> result;
  if (node == nullptr) return result;
  const auto* array = node->as_array();
  if (array != nullptr && array->empty()) return result;
  if (array == nullptr || !array->is_array_of_tables()) {
    fail(key, "expected an array of tables ([[" + key_path(key) + "]] or [{...}, ...])");
  }
  nlohmann::json* slot = nullptr;
  if (resolved_ != nullptr) {
    slot = &(*resolved_)[std::string(key)];
    *slot = nlohmann::json::array();
    for (std::size_t i = 0; i < array->size(); ++i) slot->push_back(nlohmann::json::object());
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    result.push_back(ConfigTable(*document_, array->get(i)->as_table(),
                                 key_path(key) + "[" + std::to_string(i) + "]",
                                 slot != nullptr ? &(*slot)[i] : nullptr));
  }
  return result;
}

void ConfigTable::finish() const {
  for (const auto& [key, node] : Toml::table(*this)) {
    if (used_.find(key.str()) == used_.end()) {
      throw InputError(Toml::location(*this, key.str(), &node) + ": " + key_path(key.str()) +
                       ": unknown key");
    }
  }
}

}  // namespace undulate::io
