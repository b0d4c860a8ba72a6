#pragma once

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace undulate::io {

/// A parsed TOML model/config document with `key.path=value` overrides applied (the CLI's `--set`,
/// Python's `set=`).
/// Every value read through a ConfigTable is also recorded, defaults included, in `resolved()`,
/// which results store as "the full resolved parameters".
class ConfigDocument {
 public:
  /// Parses TOML text; `source` names it in messages (a file path or "preset NAME").
  /// Throws InputError "SOURCE:LINE: reason" on a syntax error.
  static ConfigDocument parse(std::string_view text, std::string source);
  static ConfigDocument from_file(const std::string& path);

  /// Applies one override "key.path=value"; value is a TOML value (3, 0.5, "granular", [1, 2]).
  /// Messages name it "override key.path=value" (InputError "override garbage: expected
  /// key.path=value"), never a CLI flag: the CLI renames its own `--set` values (cli::run).
  void set(std::string_view assignment);

  const std::string& source() const { return source_; }
  nlohmann::json& resolved() { return *resolved_; }
  const nlohmann::json& resolved() const { return *resolved_; }

 private:
  std::string source_;
  // The parsed toml::table (config.cpp; toml++ is not part of this header).
  std::shared_ptr<void> root_;
  std::shared_ptr<nlohmann::json> resolved_;
  /// Key path → "override key=value", so errors in overridden values name the override.
  std::map<std::string, std::string> overrides_;
  friend class ConfigTable;
};

/// Inclusive numeric bounds for a config value; open bounds make "> lower" checks.
struct Bounds {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;

  static Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Bounds closed(double lo, double hi) { return {lo, hi}; }
  static Bounds at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  bool contains(double v) const;
  std::string describe() const;
};

/// A view of one TOML table with typed, range-checked accessors. Errors are InputError with
/// "SOURCE:LINE: key.path: reason". Call finish() once all keys are read: it rejects any key
/// that nothing asked for.
class ConfigTable {
 public:
  static ConfigTable root(ConfigDocument& document);

  bool has(std::string_view key) const;
  double number(std::string_view key, double fallback, Bounds bounds = {}) const;
  double required_number(std::string_view key, Bounds bounds = {}) const;
  int integer(std::string_view key, int fallback, int lower, int upper) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key, std::string_view fallback,
                     const std::vector<std::string>& allowed) const;
  std::vector<double> numbers(std::string_view key, const std::vector<double>& fallback,
                              Bounds bounds = {}) const;
  std::vector<std::vector<double>> matrix(std::string_view key) const;
  std::vector<std::string> strings(std::string_view key,
                                   const std::vector<std::string>& fallback) const;
  /// A sub-table; absent keys give an empty table (so defaults apply).
  ConfigTable table(std::string_view key) const;
  std::vector<ConfigTable> tables(std::string_view key) const;
  void finish() const;

  /// "SOURCE:LINE: path.key: reason" for a key in this table (the table's line when absent).
  [[noreturn]] void fail(std::string_view key, const std::string& reason) const;
  std::string key_path(std::string_view key) const;
  /// "SOURCE:LINE: path.key" (or "override path.key=value: path.key" where overridden): where a
  /// value came from, for errors found later (e.g. a body-part name the data file lacks).
  std::string where(std::string_view key) const;
  /// Whether `key` (in this table) was set by an override (path.key=value).
  bool overridden(std::string_view key) const;
  /// Accepts `key` without reading it: finish() does not reject it and resolved() leaves it out.
  void ignore(std::string_view key) const;

 private:
  // The toml++ side (config.cpp): the table read, its keys' lookup and source lines.
  struct Toml;
  ConfigTable(ConfigDocument& document, const void* table, std::string path,
              nlohmann::json* resolved);
  void record(std::string_view key, nlohmann::json value) const;

  ConfigDocument* document_;
  const void* table_;  // a toml::table of document_'s tree, or empty_
  std::string path_;
  nlohmann::json* resolved_;
  std::shared_ptr<const void> empty_;
  mutable std::set<std::string, std::less<>> used_;
};

}  // namespace undulate::io
