#include "undulate/mechanics_io/sweep.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "undulate/core/error.hpp"
#include "undulate/io/bytes.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"

namespace undulate::mechanics_io {
namespace {

constexpr int kMaxPoints = 1000000;

double parse_number(const std::string& text, const std::string& label, const char* form) {
  double value = 0.0;
  if (!io::parse_double(text, value) || !std::isfinite(value)) {
    throw InputError(label + ": expected " + form + " with finite numbers, got '" + text + "'");
  }
  return value;
}

constexpr const char* kRange = "KEY=START:STOP:COUNT";
constexpr const char* kList = "KEY=v1,v2,...";

constexpr const char* kJournalPrefix = "# undulate sweep journal ";

std::string journal_header(const std::string& fingerprint) {
  // The spec's digest: a journal is only resumed by the same sweep.
  return kJournalPrefix + io::digest(fingerprint);
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

// index, ok|failed, the cells, and the digest of all that: a line edited or damaged since it was
// written is not resumed but computed again.
std::string journal_line(std::size_t index, const SweepRow& row) {
  std::ostringstream line;
  line << index << '\t' << (row.ok ? "ok" : "failed");
  for (const auto& cell : row.cells) line << '\t' << cell;
  const std::string text = line.str();
  return text + '\t' + io::digest(text) + '\n';
}

struct Evaluation {
  mechanics::Model model;
  mechanics::FourierGait gait;
};

Evaluation prepare(const Sweep& sweep, std::size_t index) {
  std::vector<std::pair<std::string, double>> keys, fields;
  const std::vector<double> values = sweep.point(index);
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    auto& list = sweep.axes[a].target == SweepTarget::model_key ? keys : fields;
    list.emplace_back(sweep.axes[a].key, values[a]);
  }
  return {sweep.model.at(keys), sweep.gait.at(fields)};
}

std::string row_bytes(const SweepRow& row) {
  io::ByteWriter out;
  out.count(row.ok ? 1 : 0);
  out.text(row.status);
  out.count(row.cells.size());
  for (const auto& cell : row.cells) out.text(cell);
  return out.take();
}

SweepRow row_from_bytes(const std::string& bytes) {
  io::ByteReader in(bytes);
  SweepRow row;
  row.ok = in.count() == 1;
  row.status = in.text();
  row.cells.resize(in.count());
  for (auto& cell : row.cells) cell = in.text();
  in.finish();
  return row;
}

// Rows already in the journal, by grid index; a journal of another spec gives none.
std::map<std::size_t, SweepRow> read_journal(const std::filesystem::path& path,
                                             const std::string& fingerprint, std::size_t columns,
                                             std::size_t points) {
  std::map<std::size_t, SweepRow> rows;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line) || line != journal_header(fingerprint)) return rows;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a last line without its newline was cut off mid-write
    const auto last_tab = line.rfind('\t');
    if (last_tab == std::string::npos ||
        line.substr(last_tab + 1) != io::digest(line.substr(0, last_tab))) {
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream fields(line.substr(0, last_tab));
    for (std::string cell; std::getline(fields, cell, '\t');) cells.push_back(cell);
    double index = 0.0;
    if (cells.size() != columns + 2 || !io::parse_double(cells[0], index) || index < 0 ||
        index >= static_cast<double>(points) || (cells[1] != "ok" && cells[1] != "failed")) {
      continue;
    }
    SweepRow row;
    row.ok = cells[1] == "ok";
    row.cells.assign(cells.begin() + 2, cells.end());
    row.status = row.cells.back();
    rows[static_cast<std::size_t>(index)] = std::move(row);
  }
  return rows;
}

}  // namespace

SweepTarget sweep_target(const std::string& key) {
  return key.find('.') != std::string::npos ? SweepTarget::model_key : SweepTarget::gait_field;
}

SweepModel::SweepModel(mechanics::Model model) : model_(std::move(model)) {}

SweepModel::SweepModel(std::function<io::ConfigDocument()> open) : open_(std::move(open)) {
  UNDULATE_ASSERT(open_, "a sweep model needs its document");
}

mechanics::Model SweepModel::at(const std::vector<std::pair<std::string, double>>& keys) const {
  if (model_) {
    if (!keys.empty()) {
      throw InputError("sweep key " + keys.front().first +
                       ": a built model has no keys to set; sweep its model document instead");
    }
    return *model_;
  }
  io::ConfigDocument document = open_();
  for (const auto& [key, value] : keys) document.set(key + "=" + io::format_double(value));
  return read_model(document);
}

SweepGait::SweepGait(mechanics::FourierGait gait) : gait_(std::move(gait)) {}

SweepGait::SweepGait(std::string spec) : spec_(std::move(spec)) {
  parse_gait(spec_);
}

mechanics::FourierGait SweepGait::at(
    const std::vector<std::pair<std::string, double>>& fields) const {
  if (gait_) {
    if (!fields.empty()) {
      throw InputError("sweep field " + fields.front().first + ": the gait " +
                       gait_->description() + " is a fixed loop; sweep a gait SPEC instead");
    }
    return *gait_;
  }
  std::string spec = spec_;
  for (const auto& [field, value] : fields) {
    spec = with_gait_field(spec, field, io::format_double(value));
  }
  return parse_gait(spec);
}

SweepAxis parse_sweep_axis(const std::string& text) {
  const std::string& label = text;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(label + ": expected KEY=START:STOP:COUNT or KEY=v1,v2,...");
  }
  SweepAxis axis;
  axis.key = text.substr(0, eq);
  axis.target = sweep_target(axis.key);
  const std::string range = text.substr(eq + 1);
  if (range.find(':') != std::string::npos) {
    const auto c1 = range.find(':');
    const auto c2 = range.find(':', c1 + 1);
    if (c2 == std::string::npos) throw InputError(label + ": expected KEY=START:STOP:COUNT");
    const double start = parse_number(range.substr(0, c1), label, kRange);
    const double stop = parse_number(range.substr(c1 + 1, c2 - c1 - 1), label, kRange);
    const double count = parse_number(range.substr(c2 + 1), label, kRange);
    if (count < 2 || count > kMaxPoints || count != std::floor(count)) {
      throw InputError(label + ": COUNT must be a whole number from 2 to " +
                       std::to_string(kMaxPoints));
    }
    for (int i = 0; i < static_cast<int>(count); ++i) {
      axis.values.push_back(start + (stop - start) * i / (count - 1));
    }
    return axis;
  }
  std::istringstream items(range);
  for (std::string item; std::getline(items, item, ',');) {
    axis.values.push_back(parse_number(item, label, kList));
  }
  if (axis.values.empty()) throw InputError(label + ": no values");
  return axis;
}

std::size_t Sweep::size() const {
  std::size_t total = 1;
  for (const auto& axis : axes) total *= axis.values.size();
  return total;
}

std::vector<double> Sweep::point(std::size_t index) const {
  std::vector<double> values(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const std::size_t n = axes[a].values.size();
    values[a] = axes[a].values[index % n];
    index /= n;
  }
  return values;
}

std::vector<io::Column> sweep_columns(const Sweep& sweep) {
  std::vector<io::Column> columns;
  for (const auto& axis : sweep.axes) columns.push_back({axis.key, "as the parameter"});
  const std::vector<io::Column> results = {
      {"exact_x", "BL/cycle"},
      {"exact_y", "BL/cycle"},
      {"exact_theta", "rad/cycle"},
      {"linear_x", "BL/cycle"},
      {"linear_y", "BL/cycle"},
      {"linear_theta", "rad/cycle"},
      {"stokes_x", "BL/cycle"},
      {"stokes_y", "BL/cycle"},
      {"stokes_theta", "rad/cycle"},
      {"stokes_quadrature_error", "1"},
      {"stokes_smooth", "1 when stokes_quadrature_error <= 1e-2, else 0"},
      {"speed_bl_per_cycle", "BL/cycle"},
      {"tipover_fraction", "1"},
      {"status", "ok, or why the point failed"}};
  columns.insert(columns.end(), results.begin(), results.end());
  return columns;
}

SweepRow evaluate_sweep_point(const Sweep& sweep, std::size_t index) {
  SweepRow row;
  for (const double value : sweep.point(index)) row.cells.push_back(io::format_double(value));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> numbers(13, nan);
  try {
    const Evaluation evaluation = prepare(sweep, index);
    mechanics::MechanicsWorkspace workspace;
    const auto d =
        mechanics::gait_displacement(evaluation.model, evaluation.gait, sweep.options, workspace);
    numbers = {d.exact.x(),
               d.exact.y(),
               d.exact.theta(),
               d.linear.x(),
               d.linear.y(),
               d.linear.theta(),
               d.stokes ? d.stokes->x() : nan,
               d.stokes ? d.stokes->y() : nan,
               d.stokes ? d.stokes->z() : nan,
               d.stokes_parts ? d.stokes_parts->quadrature_error : nan,
               d.stokes_parts ? (d.stokes_parts->smooth ? 1.0 : 0.0) : nan,
               std::hypot(d.exact.x(), d.exact.y()),
               d.tipover_fraction};
    if (!std::isfinite(numbers[0]) || !std::isfinite(numbers[1]) || !std::isfinite(numbers[2])) {
      throw ComputationError("the exact displacement is not finite");
    }
    row.status = "ok";
  } catch (const std::exception& error) {
    numbers.assign(13, nan);
    row.ok = false;
    row.status = one_line(error.what());
  }
  for (const double value : numbers) row.cells.push_back(io::format_double(value));
  row.cells.push_back(row.status);
  return row;
}

SweepResult run_sweep(const Sweep& sweep, const std::string& fingerprint,
                      const std::filesystem::path& journal, const std::function<void()>& on_row,
                      const io::TaskRunner& tasks) {
  const std::size_t total = sweep.size();
  if (total == 0 || total > static_cast<std::size_t>(kMaxPoints)) {
    throw InputError("the sweep grid has " + std::to_string(total) + " points (at most " +
                     std::to_string(kMaxPoints) + ")");
  }
  // Bad keys and values are the caller's, not a point's failure: check every point first.
  for (std::size_t i = 0; i < total; ++i) prepare(sweep, i);

  SweepResult result{sweep_columns(sweep), {}};
  const auto evaluate = [&sweep](std::size_t index) {
    return row_bytes(evaluate_sweep_point(sweep, index));
  };
  if (!tasks.collects()) {
    tasks.run(total, {}, evaluate, {});
    return result;
  }
  std::vector<SweepRow>& rows = result.rows;
  rows.resize(total);
  std::vector<bool> done(total, false);
  std::ofstream log;
  if (!journal.empty()) {
    {  // A journal of another sweep is replaced; a file that is no sweep journal is left alone.
      std::ifstream existing(journal);
      std::string first;
      if (existing && std::getline(existing, first) && first.rfind(kJournalPrefix, 0) != 0) {
        throw InputError(
            journal.string() +
            ": exists and is not a sweep journal (not overwritten; give another path)");
      }
    }
    for (auto& [index, row] : read_journal(journal, fingerprint, result.columns.size(), total)) {
      rows[index] = std::move(row);
      done[index] = true;
    }
    // Rewrite the journal with what is kept, so a foreign or damaged one is replaced.
    log.open(journal, std::ios::trunc);
    if (!log) throw InputError(journal.string() + ": cannot create the sweep journal");
    log << journal_header(fingerprint) << '\n';
    for (std::size_t i = 0; i < total; ++i) {
      if (!done[i]) continue;
      log << journal_line(i, rows[i]);
      if (on_row) on_row();
    }
    log.flush();
  }
  // An exception thrown by `on_row` (a caller's cancellation) stops the sweep: the points not yet
  // started are skipped (the journal keeps the finished ones) and it is rethrown.
  tasks.run(total, done, evaluate, [&](std::size_t index, std::string bytes) {
    rows[index] = row_from_bytes(bytes);
    if (log.is_open()) log << journal_line(index, rows[index]) << std::flush;
    if (on_row) on_row();
  });
  return result;
}

}  // namespace undulate::mechanics_io
