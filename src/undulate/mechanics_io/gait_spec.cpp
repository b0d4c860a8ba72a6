#include "undulate/mechanics_io/gait_spec.hpp"

#include <cmath>
#include <map>
#include <optional>

#include "undulate/core/error.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {

using mechanics::FourierGait;

namespace {

// Key=value fields of a SPEC after its "kind:" prefix; `file:` keeps the path as field "path".
class SpecFields {
 public:
  SpecFields(const std::string& spec, const std::string& body) : spec_(spec) {
    std::size_t start = 0;
    while (start <= body.size()) {
      const auto comma = body.find(',', start);
      const std::string item = body.substr(start, comma - start);
      if (!item.empty()) {
        const auto eq = item.find('=');
        if (eq == std::string::npos) fail(item, "expected key=value");
        fields_[item.substr(0, eq)] = item.substr(eq + 1);
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw InputError("gait " + spec_ + ": " + key + ": " + reason);
  }

  double number(const std::string& key, std::optional<double> fallback) {
    const auto it = fields_.find(key);
    if (it == fields_.end()) {
      if (!fallback) fail(key, "missing (required)");
      return *fallback;
    }
    double value = 0.0;
    if (!io::parse_double(it->second, value))
      fail(key, "expected a number, got '" + it->second + "'");
    check_magnitude(key, value);
    used_.push_back(key);
    return value;
  }

  Eigen::VectorXd vector(const std::string& key) {
    const auto it = fields_.find(key);
    if (it == fields_.end()) fail(key, "missing (required)");
    used_.push_back(key);
    std::vector<double> values;
    std::size_t start = 0;
    while (true) {
      const auto semicolon = it->second.find(';', start);
      double v = 0.0;
      const std::string item = it->second.substr(start, semicolon - start);
      if (!io::parse_double(item, v))
        fail(key, "expected numbers separated by ';', got '" + item + "'");
      check_magnitude(key, v);
      values.push_back(v);
      if (semicolon == std::string::npos) break;
      start = semicolon + 1;
    }
    return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  }

  bool clockwise() {
    const auto it = fields_.find("direction");
    if (it == fields_.end()) return false;
    used_.push_back("direction");
    if (it->second == "cw") return true;
    if (it->second == "ccw") return false;
    fail("direction", "expected cw or ccw, got '" + it->second + "'");
  }

  bool has(const std::string& key) const { return fields_.count(key) > 0; }

  // Every number of a SPEC (a size, a centre, a coefficient, an angle in degrees) within the
  // widest field window, kMaxWindow: beyond it a loop is no body's shape, and its displacement
  // would be rounding error reported as a number.
  void check_magnitude(const std::string& key, double value) const {
    if (!(std::abs(value) <= kMaxWindow)) {
      fail(key,
           "must be within [-1e6, 1e6] (the widest field window), got " + format_number(value));
    }
  }

  void finish() const {
    for (const auto& [key, value] : fields_) {
      if (std::find(used_.begin(), used_.end(), key) == used_.end()) fail(key, "unknown field");
    }
  }

 private:
  std::string spec_;
  std::map<std::string, std::string> fields_;
  std::vector<std::string> used_;
};

void require(SpecFields& fields, bool condition, const std::string& key, const std::string& why) {
  if (!condition) fields.fail(key, why);
}

FourierGait parse_fourier(SpecFields& fields, const std::string& spec) {
  const Eigen::VectorXd offset = fields.vector("c0");
  int harmonics = 0;
  while (fields.has("a" + std::to_string(harmonics + 1)) ||
         fields.has("b" + std::to_string(harmonics + 1))) {
    ++harmonics;
  }
  require(fields, harmonics > 0, "a1", "a Fourier gait needs at least a1 or b1");
  Eigen::MatrixXd cosine = Eigen::MatrixXd::Zero(offset.size(), harmonics);
  Eigen::MatrixXd sine = Eigen::MatrixXd::Zero(offset.size(), harmonics);
  for (int k = 1; k <= harmonics; ++k) {
    for (const char* prefix : {"a", "b"}) {
      const std::string key = prefix + std::to_string(k);
      if (!fields.has(key)) continue;
      const Eigen::VectorXd v = fields.vector(key);
      require(fields, v.size() == offset.size(), key, "has a different dimension from c0");
      (prefix[0] == 'a' ? cosine : sine).col(k - 1) = v;
    }
  }
  fields.finish();
  return FourierGait(offset, cosine, sine, spec);
}

}  // namespace
FourierGait read_measured_loop(const std::string& path, int harmonics) {
  const io::CsvDocument csv = io::read_csv(path);
  const std::size_t c1 = csv.column("w1");
  const std::size_t c2 = csv.column("w2");
  // `undulate analyze` marks interpolated frames usable = 0: they are left out.
  const bool flagged =
      std::find(csv.header.begin(), csv.header.end(), "usable") != csv.header.end();
  const std::size_t cu = flagged ? csv.column("usable") : 0;
  std::vector<Eigen::Vector2d> kept;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    if (flagged && csv.number(i, cu) == 0.0) continue;
    kept.emplace_back(csv.number(i, c1), csv.number(i, c2));
  }
  Eigen::MatrixXd samples(2, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) samples.col(static_cast<Eigen::Index>(i)) = kept[i];
  return mechanics::fit_measured_loop(samples, harmonics, path);
}

std::string with_gait_field(const std::string& spec, const std::string& key,
                            const std::string& value) {
  const auto colon = spec.find(':');
  std::string out = colon == std::string::npos ? spec + ":" : spec.substr(0, colon + 1);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  bool replaced = false;
  std::size_t start = 0;
  bool first = true;
  while (start <= rest.size()) {
    const auto comma = rest.find(',', start);
    std::string item = rest.substr(start, comma - start);
    if (item.rfind(key + "=", 0) == 0) {
      item = key + "=" + value;
      replaced = true;
    }
    if (!item.empty()) {
      out += (first ? "" : ",") + item;
      first = false;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!replaced) out += (first ? "" : ",") + key + "=" + value;
  return out;
}

FourierGait parse_gait(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "file") {
    const auto comma = rest.find(',');
    const std::string path = rest.substr(0, comma);
    SpecFields fields(spec, comma == std::string::npos ? "" : rest.substr(comma + 1));
    if (path.empty()) fields.fail("path", "missing (file:PATH)");
    const double harmonics = fields.number("harmonics", 3.0);
    require(fields, harmonics >= 1 && harmonics <= 20 && harmonics == std::floor(harmonics),
            "harmonics", "must be a whole number from 1 to 20");
    fields.finish();
    return read_measured_loop(path, static_cast<int>(harmonics));
  }
  SpecFields fields(spec, rest);
  if (kind == "circle" || kind == "ellipse") {
    const bool circle = kind == "circle";
    const double amplitude = fields.number(circle ? "r" : "a", std::nullopt);
    require(fields, amplitude > 0.0, circle ? "r" : "a", "must be > 0");
    const double flatness = circle ? 1.0 : fields.number("sigma", 1.0);
    require(fields, flatness >= 0.0 && flatness <= 1.0, "sigma", "must be in [0, 1]");
    const double angle = circle ? 0.0 : fields.number("angle", 0.0);
    const Eigen::Vector2d centre(fields.number("cx", 0.0), fields.number("cy", 0.0));
    const bool clockwise = fields.clockwise();
    fields.finish();
    return mechanics::ellipse_gait(centre, amplitude, flatness, angle, clockwise, spec);
  }
  if (kind == "sinusoid") {
    const double amplitude = fields.number("A", std::nullopt);
    require(fields, amplitude > 0.0, "A", "must be > 0");
    const double psi = fields.number("psi", 90.0);
    fields.finish();
    return mechanics::sinusoid_gait(amplitude, psi, spec);
  }
  if (kind == "fourier") return parse_fourier(fields, spec);
  throw InputError("gait " + spec + ": unknown gait kind '" + kind +
                   "' (expected circle, ellipse, sinusoid, fourier or file)");
}

}  // namespace undulate::mechanics_io
