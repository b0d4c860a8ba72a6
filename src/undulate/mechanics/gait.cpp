#include "undulate/mechanics/gait.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "undulate/core/error.hpp"
#include "undulate/io/csv_reader.hpp"

namespace undulate::mechanics {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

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
    throw InputError("--gait " + spec_ + ": " + key + ": " + reason);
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

FourierGait::FourierGait(Eigen::VectorXd offset, Eigen::MatrixXd cosine, Eigen::MatrixXd sine,
                         std::string description)
    : offset_(std::move(offset)),
      cosine_(std::move(cosine)),
      sine_(std::move(sine)),
      description_(std::move(description)) {
  UNDULATE_ASSERT(cosine_.rows() == offset_.size() && sine_.rows() == offset_.size() &&
                      cosine_.cols() == sine_.cols(),
                  "Fourier coefficient shapes disagree");
}

FourierGait FourierGait::reversed() const {
  return FourierGait(offset_, cosine_, -sine_, description_);
}

Eigen::VectorXd FourierGait::shape(double phi) const {
  Eigen::VectorXd r = offset_;
  for (int k = 1; k <= harmonics(); ++k) {
    r += cosine_.col(k - 1) * std::cos(k * phi) + sine_.col(k - 1) * std::sin(k * phi);
  }
  return r;
}

Eigen::VectorXd FourierGait::velocity(double phi) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(offset_.size());
  for (int k = 1; k <= harmonics(); ++k) {
    v += k * (sine_.col(k - 1) * std::cos(k * phi) - cosine_.col(k - 1) * std::sin(k * phi));
  }
  return v;
}

double FourierGait::signed_area() const {
  UNDULATE_ASSERT(shape_dim() == 2, "signed area needs a 2-D loop");
  // ½∮ r₁ dr₂ − r₂ dr₁ = π Σ_k k (a_k,1 b_k,2 − b_k,1 a_k,2).
  double area = 0.0;
  for (int k = 1; k <= harmonics(); ++k) {
    area += k * (cosine_(0, k - 1) * sine_(1, k - 1) - sine_(0, k - 1) * cosine_(1, k - 1));
  }
  return std::numbers::pi * area;
}

FourierGait ellipse_gait(const Eigen::Vector2d& centre, double amplitude, double flatness,
                         double angle_deg, bool clockwise, const std::string& description) {
  const double c = std::cos(angle_deg * kDegree);
  const double s = std::sin(angle_deg * kDegree);
  const Eigen::Vector2d major(c * amplitude, s * amplitude);
  const Eigen::Vector2d minor =
      (clockwise ? -1.0 : 1.0) * flatness * amplitude * Eigen::Vector2d(-s, c);
  return FourierGait(centre, major, minor, description);
}

FourierGait sinusoid_gait(double amplitude, double phase_lag_deg, const std::string& description) {
  const double psi = phase_lag_deg * kDegree;
  // A sin(φ + ψ) = A sin ψ cos φ + A cos ψ sin φ.
  const Eigen::Vector2d cosine(0.0, amplitude * std::sin(psi));
  const Eigen::Vector2d sine(amplitude, amplitude * std::cos(psi));
  return FourierGait(Eigen::Vector2d::Zero(), cosine, sine, description);
}

namespace {

// Least-squares Fourier series through samples at the given (increasing) phases.
FourierGait fit_series(const Eigen::MatrixXd& samples, const std::vector<double>& phase,
                       int harmonics, const std::string& description) {
  const int m = static_cast<int>(samples.rows());
  const int count = static_cast<int>(samples.cols());
  Eigen::MatrixXd design(count, 1 + 2 * harmonics);
  for (int t = 0; t < count; ++t) {
    design(t, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      design(t, 2 * k - 1) = std::cos(k * phase[static_cast<std::size_t>(t)]);
      design(t, 2 * k) = std::sin(k * phase[static_cast<std::size_t>(t)]);
    }
  }
  const Eigen::MatrixXd coefficients = design.colPivHouseholderQr().solve(samples.transpose());
  Eigen::MatrixXd cosine(m, harmonics);
  Eigen::MatrixXd sine(m, harmonics);
  for (int k = 1; k <= harmonics; ++k) {
    cosine.col(k - 1) = coefficients.row(2 * k - 1).transpose();
    sine.col(k - 1) = coefficients.row(2 * k).transpose();
  }
  return FourierGait(coefficients.row(0).transpose(), cosine, sine, description);
}

// Unwraps angles into a continuous sequence.
std::vector<double> unwrap(const std::vector<double>& angles) {
  std::vector<double> out(angles.size());
  for (std::size_t t = 0; t < angles.size(); ++t) {
    out[t] = t == 0
                 ? angles[0]
                 : out[t - 1] + std::remainder(angles[t] - angles[t - 1], 2.0 * std::numbers::pi);
  }
  return out;
}

}  // namespace

FourierGait fit_measured_loop(const Eigen::MatrixXd& samples, int harmonics,
                              const std::string& description) {
  const int count = static_cast<int>(samples.cols());
  if (samples.rows() != 2)
    throw InputError(description + ": a measured loop needs 2 shape coordinates");
  if (count < 2 * harmonics + 2) {
    throw InputError(description + ": " + std::to_string(count) + " frames are too few to fit " +
                     std::to_string(harmonics) + " harmonics");
  }
  // First phase estimate: the angle about the centre after scaling the principal axes to unit
  // variance (a rotation, never a reflection, so the direction is kept).
  const Eigen::Vector2d centre = samples.rowwise().mean();
  const Eigen::MatrixXd centred = samples.colwise() - centre;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(centred * centred.transpose() / count);
  Eigen::Matrix2d axes = eigen.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);
  const Eigen::Vector2d spread = eigen.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
  const Eigen::Matrix2d whiten = spread.cwiseInverse().asDiagonal() * axes.transpose();
  std::vector<double> angles(static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t) {
    const Eigen::Vector2d w = whiten * centred.col(t);
    angles[static_cast<std::size_t>(t)] = std::atan2(w.y(), w.x());
  }
  std::vector<double> phase = unwrap(angles);
  const double winding = (phase.back() - phase.front()) / (2.0 * std::numbers::pi);
  if (std::abs(winding) < 1.0) {
    throw InputError(description + ": the shape trajectory winds " +
                     std::to_string(std::abs(winding)) +
                     " times around its centre; at least one full cycle is needed");
  }
  FourierGait fit = fit_series(samples, phase, harmonics, description);
  // Refine: each frame's phase is that of the nearest point of the fitted loop, then refit.
  constexpr int kSearch = 720;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Eigen::Vector2d> curve(kSearch);
    for (int i = 0; i < kSearch; ++i)
      curve[static_cast<std::size_t>(i)] = fit.shape(2.0 * std::numbers::pi * i / kSearch);
    for (int t = 0; t < count; ++t) {
      int best = 0;
      double best_distance = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kSearch; ++i) {
        const double d = (curve[static_cast<std::size_t>(i)] - samples.col(t)).squaredNorm();
        if (d < best_distance) {
          best_distance = d;
          best = i;
        }
      }
      angles[static_cast<std::size_t>(t)] = 2.0 * std::numbers::pi * best / kSearch;
    }
    phase = unwrap(angles);
    fit = fit_series(samples, phase, harmonics, description);
  }
  if (phase.back() > phase.front()) return fit;
  // The data ran toward decreasing φ: reverse the parametrisation to keep its direction.
  return fit.reversed();
}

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
  return fit_measured_loop(samples, harmonics, path);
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
    return ellipse_gait(centre, amplitude, flatness, angle, clockwise, spec);
  }
  if (kind == "sinusoid") {
    const double amplitude = fields.number("A", std::nullopt);
    require(fields, amplitude > 0.0, "A", "must be > 0");
    const double psi = fields.number("psi", 90.0);
    fields.finish();
    return sinusoid_gait(amplitude, psi, spec);
  }
  if (kind == "fourier") return parse_fourier(fields, spec);
  throw InputError("--gait " + spec + ": unknown gait kind '" + kind +
                   "' (expected circle, ellipse, sinusoid, fourier or file)");
}

}  // namespace undulate::mechanics
