#include "undulate/io/tracks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>

#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/csv_reader.hpp"
#include "undulate/io/hdf5_file.hpp"
#include "undulate/io/results.hpp"

namespace undulate::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A cell as a number; empty and "nan" are missing (NaN). False for anything else.
bool cell_number(std::string_view cell, double& v) {
  if (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NA") {
    v = kNaN;
    return true;
  }
  return parse_double(cell, v);
}

[[noreturn]] void bad_cell(const std::string& path, int line, const std::string& field,
                           std::string_view cell) {
  throw InputError(path + ":" + std::to_string(line) + ": " + field + ": expected a number, got '" +
                   std::string(cell) + "'");
}

// A cell as a number, or an InputError naming the file, line and field.
double cell_value(const std::string& path, int line, const std::string& field,
                  std::string_view cell) {
  double v = 0.0;
  if (!cell_number(cell, v)) bad_cell(path, line, field, cell);
  return v;
}

// Accumulates rows keyed by frame number into a contiguous TrackSet (missing frames are NaN).
class TrackBuilder {
 public:
  TrackBuilder(std::vector<std::string> names, std::string path, std::string format)
      : names_(std::move(names)), path_(std::move(path)), format_(std::move(format)) {}

  // Row for `frame` (one entry per point), created on first use, all NaN / likelihood 1.
  std::span<std::array<double, 3>> frame(long number, int line) {
    // Files list frames in order: a new last frame is added at the end without a search.
    const auto at = frames_.empty() || number > frames_.rbegin()->first
                        ? frames_.end()
                        : frames_.lower_bound(number);
    if (at != frames_.end() && at->first == number) {
      if (!allow_repeats_) {
        throw InputError(path_ + ":" + std::to_string(line) + ": frame " + std::to_string(number) +
                         " appears twice");
      }
      return values(at->second.slot);
    }
    const std::size_t slot = frames_.size();
    if (slot % chunk_frames_ == 0) {
      chunks_.push_back(
          std::make_unique_for_overwrite<std::array<double, 3>[]>(chunk_frames_ * names_.size()));
    }
    frames_.emplace_hint(at, number, Entry{slot, line});
    const auto row = values(slot);
    std::fill(row.begin(), row.end(), std::array<double, 3>{kNaN, kNaN, 1.0});
    return row;
  }
  void allow_repeats() { allow_repeats_ = true; }

  TrackSet build() const {
    if (frames_.empty()) throw InputError(path_ + ": no frames");
    TrackSet t;
    t.source = path_;
    t.format = format_;
    t.point_names = names_;
    const long first = frames_.begin()->first;
    const long last = frames_.rbegin()->first;
    check_span(first, last);
    const auto count = static_cast<Eigen::Index>(last - first + 1);
    const auto points = static_cast<Eigen::Index>(names_.size());
    t.x = Eigen::MatrixXd::Constant(count, points, kNaN);
    t.y = Eigen::MatrixXd::Constant(count, points, kNaN);
    t.likelihood = Eigen::MatrixXd::Zero(count, points);
    for (long f = first; f <= last; ++f) t.frames.push_back(f);
    for (const auto& [number, entry] : frames_) {
      const auto row = static_cast<Eigen::Index>(number - first);
      for (Eigen::Index p = 0; p < points; ++p) {
        const auto& v = values(entry.slot)[static_cast<std::size_t>(p)];
        t.x(row, p) = v[0];
        t.y(row, p) = v[1];
        t.likelihood(row, p) = std::isnan(v[2]) ? 0.0 : v[2];
      }
    }
    return t;
  }

 private:
  // The frame range sizes the track array: it may not be far larger than the rows present (a
  // stray frame number would otherwise cost gigabytes). The error names the outlying row.
  void check_span(long first, long last) const {
    const auto rows = static_cast<double>(frames_.size());
    const double span = static_cast<double>(last) - static_cast<double>(first) + 1.0;
    if (span <= std::max(kMaxSpanRatio * rows, rows + kMaxMissingFrames)) return;
    auto median = frames_.begin();
    std::advance(median, static_cast<long>(frames_.size() / 2));
    const bool last_is_outlier = static_cast<double>(last) - static_cast<double>(median->first) >=
                                 static_cast<double>(median->first) - static_cast<double>(first);
    const long outlier = last_is_outlier ? last : first;
    throw InputError(path_ + ":" + std::to_string(frames_.at(outlier).line) + ": frame " +
                     std::to_string(outlier) + ": the frames would span " + std::to_string(first) +
                     " to " + std::to_string(last) + " for only " + std::to_string(frames_.size()) +
                     " frames present (a stray frame number?); at most " +
                     std::to_string(static_cast<long>(kMaxMissingFrames)) +
                     " missing frames, or 16 times the frames present, are accepted");
  }

  static constexpr double kMaxSpanRatio = 16.0;
  static constexpr double kMaxMissingFrames = 100000.0;
  std::vector<std::string> names_;
  std::string path_;
  std::string format_;
  struct Entry {
    std::size_t slot;  // order of appearance
    int line;
  };
  std::span<std::array<double, 3>> values(std::size_t slot) const {
    return {chunks_[slot / chunk_frames_].get() + (slot % chunk_frames_) * names_.size(),
            names_.size()};
  }
  std::map<long, Entry> frames_;
  // Rows stored in chunks of about 64k points: growing never moves what is stored.
  std::size_t chunk_frames_ =
      std::max<std::size_t>(1, 65536 / std::max<std::size_t>(names_.size(), 1));
  std::vector<std::unique_ptr<std::array<double, 3>[]>> chunks_;
  bool allow_repeats_ = false;
};

long frame_number(const std::string& path, int line, std::string_view cell, long fallback) {
  double v = 0.0;
  if (!parse_double(cell, v)) return fallback;
  if (v != std::floor(v) || std::abs(v) > 1e15) {
    throw InputError(path + ":" + std::to_string(line) + ": frame: not a whole number '" +
                     std::string(cell) + "'");
  }
  return static_cast<long>(v);
}

// 0, 1, 2 for x, y, z; 3 for the likelihood; -1 for anything else.
int coordinate_axis(const std::string& coord) {
  if (coord == "x") return 0;
  if (coord == "y") return 1;
  if (coord == "z") return 2;
  return coord == "likelihood" ? 3 : -1;
}

std::pair<int, int> plane_axes(const std::string& plane, const std::string& path) {
  if (plane == "xy") return {0, 1};
  if (plane == "xz") return {0, 2};
  if (plane == "yz") return {1, 2};
  throw InputError(path + ": plane: expected xy, xz or yz, got '" + plane + "'");
}

// The current row's cells as strings.
std::vector<std::string> row_text(const CsvReader& reader) {
  return {reader.cells().begin(), reader.cells().end()};
}

// `reader` is on the first row (scorer).
TrackSet read_deeplabcut_csv(const std::string& path, CsvReader& reader,
                             const TrackReadOptions& options) {
  // The header rows are among the first five; those after 'coords' are data.
  constexpr std::size_t kHeadRows = 5;
  std::vector<std::vector<std::string>> head;
  std::vector<int> head_lines;
  bool more = true;
  do {
    head.push_back(row_text(reader));
    head_lines.push_back(reader.line());
  } while (head.size() < kHeadRows && (more = reader.next()));
  int individuals_row = -1, bodyparts_row = -1, coords_row = -1;
  for (int r = 0; r < static_cast<int>(head.size()); ++r) {
    const std::string& first = head[static_cast<std::size_t>(r)][0];
    if (first == "individuals") individuals_row = r;
    if (first == "bodyparts") bodyparts_row = r;
    if (first == "coords") coords_row = r;
  }
  if (bodyparts_row < 0 || coords_row < 0 || coords_row != bodyparts_row + 1) {
    throw InputError(path + ":" + std::to_string(head_lines[0]) +
                     ": DeepLabCut header needs rows 'bodyparts' then 'coords' after 'scorer'");
  }
  const auto& bodyparts = head[static_cast<std::size_t>(bodyparts_row)];
  const auto& coords = head[static_cast<std::size_t>(coords_row)];
  const std::vector<std::string>* individuals =
      individuals_row >= 0 ? &head[static_cast<std::size_t>(individuals_row)] : nullptr;
  std::size_t index_columns = 1;
  while (index_columns < coords.size() && coords[index_columns].empty()) ++index_columns;
  std::string chosen = options.individual;
  if (individuals != nullptr && chosen.empty() && individuals->size() > index_columns) {
    chosen = (*individuals)[index_columns];
  }
  if (individuals == nullptr && !chosen.empty()) {
    throw InputError(path + ": individual " + chosen + ": the file is single-animal");
  }
  const auto [axis_a, axis_b] = plane_axes(options.plane, path);
  // Column → (point, slot): slot 0/1 the analysed plane's coordinates, 2 the likelihood.
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> map(coords.size(), {-1, -1});
  bool has_z = false;
  bool found_individual = individuals == nullptr;
  std::set<std::pair<std::string, std::string>> seen_columns;
  for (std::size_t c = index_columns; c < coords.size(); ++c) {
    if (individuals != nullptr) {
      if (c >= individuals->size() || (*individuals)[c] != chosen) continue;
      found_individual = true;
    }
    if (c >= bodyparts.size() || bodyparts[c].empty()) {
      throw InputError(path + ":" +
                       std::to_string(head_lines[static_cast<std::size_t>(bodyparts_row)]) +
                       ": column " + std::to_string(c + 1) + ": empty body part name");
    }
    auto it = std::find(names.begin(), names.end(), bodyparts[c]);
    const int point = static_cast<int>(it - names.begin());
    if (it == names.end()) names.push_back(bodyparts[c]);
    const std::string& coord = coords[c];
    const int axis = coordinate_axis(coord);
    if (axis < 0) {
      throw InputError(path + ":" +
                       std::to_string(head_lines[static_cast<std::size_t>(coords_row)]) +
                       ": column " + std::to_string(c + 1) + ": unknown coordinate '" + coord +
                       "' (expected x, y, z or likelihood)");
    }
    if (!seen_columns.emplace(bodyparts[c], coord).second) {
      throw InputError(path + ":" +
                       std::to_string(head_lines[static_cast<std::size_t>(bodyparts_row)]) +
                       ": column " + std::to_string(c + 1) + ": body part '" + bodyparts[c] +
                       "' has a second '" + coord + "' column (duplicate body-part name)");
    }
    has_z = has_z || axis == 2;
    const int slot = axis == 3 ? 2 : axis == axis_a ? 0 : axis == axis_b ? 1 : -1;
    map[c] = {point, slot};
  }
  if (!found_individual) {
    throw InputError(path + ": individual " + chosen + ": no such individual in the file");
  }
  if (!has_z && options.plane != "xy") {
    throw InputError(path + ": plane " + options.plane + ": the file has no z coordinate");
  }
  if (names.empty()) throw InputError(path + ": no body parts in the header");
  TrackBuilder builder(names, path, "deeplabcut-csv");
  long sequence = 0;
  const auto add_row = [&](std::span<const std::string_view> row, int line) {
    if (row.size() != coords.size()) {
      throw InputError(path + ":" + std::to_string(line) + ": expected " +
                       std::to_string(coords.size()) + " fields as in the header, got " +
                       std::to_string(row.size()));
    }
    const auto values = builder.frame(frame_number(path, line, row[0], sequence), line);
    ++sequence;
    for (std::size_t c = index_columns; c < row.size(); ++c) {
      const auto [point, slot] = map[c];
      if (point < 0 || slot < 0) continue;
      double& value = values[static_cast<std::size_t>(point)][static_cast<std::size_t>(slot)];
      if (!cell_number(row[c], value)) bad_cell(path, line, bodyparts[c] + "." + coords[c], row[c]);
    }
  };
  for (std::size_t r = static_cast<std::size_t>(coords_row) + 1; r < head.size(); ++r) {
    const std::vector<std::string_view> row(head[r].begin(), head[r].end());
    add_row(row, head_lines[r]);
  }
  while (more && reader.next()) add_row(reader.cells(), reader.line());
  return builder.build();
}

// `reader` is on the header row.
TrackSet read_sleap_csv(const std::string& path, CsvReader& reader,
                        const TrackReadOptions& options) {
  const auto header = row_text(reader);
  const int header_line = reader.line();
  std::vector<std::string> names;
  for (std::size_t c = 3; c + 2 < header.size(); c += 3) {
    const std::string& h = header[c];
    if (h.size() < 3 || h.substr(h.size() - 2) != ".x" ||
        header[c + 1] != h.substr(0, h.size() - 2) + ".y" ||
        header[c + 2] != h.substr(0, h.size() - 2) + ".score") {
      throw InputError(path + ":" + std::to_string(header_line) + ": column " +
                       std::to_string(c + 1) + ": expected <node>.x, <node>.y, <node>.score");
    }
    names.push_back(h.substr(0, h.size() - 2));
  }
  if (names.empty() || (header.size() - 3) % 3 != 0) {
    throw InputError(path + ":" + std::to_string(header_line) + ": no <node>.x/.y/.score columns");
  }
  std::string chosen = options.individual;
  TrackBuilder builder(names, path, "sleap-csv");
  bool found = false;
  for (bool first = true; reader.next(); first = false) {
    const auto row = reader.cells();
    const int line = reader.line();
    if (first && chosen.empty()) chosen = row[0];  // the first row's track
    if (row.size() != header.size()) {
      throw InputError(path + ":" + std::to_string(line) + ": expected " +
                       std::to_string(header.size()) + " fields as in the header, got " +
                       std::to_string(row.size()));
    }
    if (row[0] != chosen) continue;
    found = true;
    double f = 0.0;
    if (!parse_double(row[1], f) || f != std::floor(f) || std::abs(f) > 1e15) {
      throw InputError(path + ":" + std::to_string(line) + ": frame_idx: not a frame number '" +
                       std::string(row[1]) + "'");
    }
    const auto values = builder.frame(static_cast<long>(f), line);
    for (std::size_t p = 0; p < names.size(); ++p) {
      for (int k = 0; k < 3; ++k) {
        const std::size_t c = 3 + 3 * p + static_cast<std::size_t>(k);
        double v = cell_value(path, line, header[c], row[c]);
        if (k == 2 && std::isnan(v)) v = std::isnan(values[p][0]) ? 0.0 : 1.0;
        values[p][static_cast<std::size_t>(k)] = v;
      }
    }
  }
  if (!found) throw InputError(path + ": track '" + chosen + "': no rows for it");
  return builder.build();
}

TrackSet read_long_csv(const std::string& path, const TrackReadOptions& options) {
  const CsvDocument csv = read_csv(path);
  const auto& names = options.columns;
  const std::size_t cf = csv.column(names.frame);
  const std::size_t cp = csv.column(names.point);
  const std::size_t cx = csv.column(names.x);
  const std::size_t cy = csv.column(names.y);
  std::optional<std::size_t> cl;
  if (!names.likelihood.empty() &&
      std::find(csv.header.begin(), csv.header.end(), names.likelihood) != csv.header.end()) {
    cl = csv.column(names.likelihood);
  }
  std::vector<std::string> points;
  for (const auto& row : csv.rows) {
    if (std::find(points.begin(), points.end(), row[cp]) == points.end()) points.push_back(row[cp]);
  }
  // Every distinct frame holds a row for every point: bound that by the rows the file has.
  std::set<long> distinct;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    distinct.insert(frame_number(path, csv.lines[r], csv.rows[r][cf], 0));
  }
  const double cells = static_cast<double>(distinct.size()) * static_cast<double>(points.size());
  if (cells > 16.0 * static_cast<double>(csv.rows.size()) + 1e6) {
    throw InputError(path + ":" + std::to_string(csv.header_line) + ": " +
                     std::to_string(points.size()) + " points in " +
                     std::to_string(distinct.size()) + " frames would need " +
                     format_double(cells) + " cells for " + std::to_string(csv.rows.size()) +
                     " rows; is '" + names.point + "' really the point column?");
  }
  TrackBuilder builder(points, path, "long-csv");
  builder.allow_repeats();
  std::map<std::pair<long, std::size_t>, int> seen;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& row = csv.rows[r];
    const int line = csv.lines[r];
    const long frame = frame_number(path, line, row[cf], std::numeric_limits<long>::min());
    if (frame == std::numeric_limits<long>::min()) {
      throw InputError(path + ":" + std::to_string(line) + ": " + names.frame +
                       ": not a frame number '" + row[cf] + "'");
    }
    const auto point =
        static_cast<std::size_t>(std::find(points.begin(), points.end(), row[cp]) - points.begin());
    if (!seen.emplace(std::make_pair(frame, point), line).second) {
      throw InputError(path + ":" + std::to_string(line) + ": point '" + row[cp] + "' in frame " +
                       std::to_string(frame) + " appears twice");
    }
    auto& v = builder.frame(frame, line)[point];  // used before the next frame()
    v[0] = cell_value(path, line, names.x, row[cx]);
    v[1] = cell_value(path, line, names.y, row[cy]);
    v[2] = cl ? cell_value(path, line, names.likelihood, row[*cl]) : 1.0;
  }
  return builder.build();
}

TrackSet read_sleap_h5(const Hdf5File& file, const TrackReadOptions& options) {
  const std::string& path = file.path();
  std::vector<std::size_t> dims;
  const std::vector<double> tracks = file.read_numbers("tracks", dims);
  if (dims.size() != 4 || dims[1] != 2) {
    throw InputError(path + ": dataset tracks: expected shape (tracks, 2, nodes, frames)");
  }
  const auto names = file.read_strings("node_names");
  const std::size_t n_tracks = dims[0], n_nodes = dims[2], n_frames = dims[3];
  if (n_tracks == 0) throw InputError(path + ": dataset tracks: the file holds no tracks");
  if (n_nodes == 0) throw InputError(path + ": dataset tracks: no nodes");
  if (n_frames == 0) throw InputError(path + ": dataset tracks: no frames");
  if (names.size() != n_nodes) {
    throw InputError(path + ": dataset node_names: " + std::to_string(names.size()) +
                     " names for " + std::to_string(n_nodes) + " nodes in tracks");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) {
      throw InputError(path + ": dataset node_names: node " + std::to_string(i) +
                       " has an empty name");
    }
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) !=
        names.begin() + static_cast<long>(i)) {
      throw InputError(path + ": dataset node_names: node name '" + names[i] + "' appears twice");
    }
  }
  std::size_t track = 0;
  if (!options.individual.empty()) {
    const auto track_names =
        file.has("track_names") ? file.read_strings("track_names") : std::vector<std::string>{};
    const auto it = std::find(track_names.begin(), track_names.end(), options.individual);
    if (it == track_names.end()) {
      throw InputError(path + ": dataset track_names: no track '" + options.individual + "'");
    }
    track = static_cast<std::size_t>(it - track_names.begin());
    if (track >= n_tracks) {
      throw InputError(path + ": dataset track_names: track '" + options.individual +
                       "' is number " + std::to_string(track + 1) + " but tracks holds only " +
                       std::to_string(n_tracks));
    }
  }
  std::vector<double> scores;
  if (file.has("point_scores")) {
    std::vector<std::size_t> score_dims;
    scores = file.read_numbers("point_scores", score_dims);
    if (score_dims != std::vector<std::size_t>{n_tracks, n_nodes, n_frames}) {
      std::string shape;
      for (auto d : score_dims) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
      throw InputError(path + ": dataset point_scores: shape (" + shape +
                       ") does not match tracks (expected (" + std::to_string(n_tracks) + ", " +
                       std::to_string(n_nodes) + ", " + std::to_string(n_frames) + "))");
    }
  }
  // The declared frames size everything after: they may not be far more than those with data.
  std::size_t with_data = 0;
  for (std::size_t frame = 0; frame < n_frames; ++frame) {
    for (std::size_t node = 0; node < n_nodes; ++node) {
      if (std::isfinite(tracks[((track * 2) * n_nodes + node) * n_frames + frame])) {
        ++with_data;
        break;
      }
    }
  }
  const auto justified = static_cast<double>(with_data);
  if (static_cast<double>(n_frames) > std::max(16.0 * justified, justified + 100000.0)) {
    throw InputError(path + ": dataset tracks: declares " + std::to_string(n_frames) +
                     " frames but only " + std::to_string(with_data) + " hold a point of track " +
                     std::to_string(track) + "; refusing a size the data do not justify");
  }
  TrackSet t;
  t.source = path;
  t.format = "sleap-h5";
  t.point_names = names;
  const auto f = static_cast<Eigen::Index>(n_frames);
  const auto n = static_cast<Eigen::Index>(n_nodes);
  t.x.resize(f, n);
  t.y.resize(f, n);
  t.likelihood.resize(f, n);
  for (std::size_t frame = 0; frame < n_frames; ++frame) {
    t.frames.push_back(static_cast<long>(frame));
    for (std::size_t node = 0; node < n_nodes; ++node) {
      const auto at = [&](std::size_t xy) {
        return tracks[((track * 2 + xy) * n_nodes + node) * n_frames + frame];
      };
      const auto r = static_cast<Eigen::Index>(frame);
      const auto c = static_cast<Eigen::Index>(node);
      t.x(r, c) = at(0);
      t.y(r, c) = at(1);
      const double score =
          scores.empty() ? 1.0 : scores[(track * n_nodes + node) * n_frames + frame];
      t.likelihood(r, c) = std::isnan(t.x(r, c)) ? 0.0 : (std::isnan(score) ? 1.0 : score);
    }
  }
  return t;
}

TrackSet read_deeplabcut_h5(const Hdf5File& file, const TrackReadOptions& options) {
  const std::string& path = file.path();
  const std::string group = "/df_with_missing";
  if (file.has(group + "/table")) {
    throw InputError(path +
                     ": DeepLabCut 'table'-format .h5 keeps its column names in a Python "
                     "pickle; read the CSV DeepLabCut writes beside it");
  }
  if (!file.has(group + "/block0_values")) {
    throw InputError(path + ": not a DeepLabCut .h5 (no df_with_missing/block0_values)");
  }
  std::vector<std::size_t> dims;
  const std::vector<double> values = file.read_numbers(group + "/block0_values", dims);
  if (dims.size() != 2) throw InputError(path + ": block0_values: expected a 2-D table");
  // Column MultiIndex levels; the last is coords, the one before bodyparts, then individuals.
  std::vector<std::vector<std::string>> levels;
  std::vector<std::vector<double>> labels;
  for (int level = 0; file.has(group + "/axis0_level" + std::to_string(level)); ++level) {
    levels.push_back(file.read_strings(group + "/axis0_level" + std::to_string(level)));
    std::vector<std::size_t> label_dims;
    labels.push_back(file.read_numbers(group + "/axis0_label" + std::to_string(level), label_dims));
  }
  if (levels.size() < 3) {
    throw InputError(path + ": " + group +
                     ": expected axis0_level0..2 (scorer, bodyparts, coords), found " +
                     std::to_string(levels.size()) + " levels");
  }
  const std::size_t columns = dims[1];
  // Every label must be a whole-number index into its level's names, one per column.
  std::vector<std::vector<std::size_t>> index(levels.size());
  for (std::size_t level = 0; level < levels.size(); ++level) {
    const std::string label_set = group + "/axis0_label" + std::to_string(level);
    if (labels[level].size() != columns) {
      throw InputError(path + ": dataset " + label_set + ": " +
                       std::to_string(labels[level].size()) + " labels for " +
                       std::to_string(columns) + " columns of block0_values");
    }
    if (levels[level].empty()) {
      throw InputError(path + ": dataset " + group + "/axis0_level" + std::to_string(level) +
                       ": empty level (no names)");
    }
    for (std::size_t c = 0; c < columns; ++c) {
      const double v = labels[level][c];
      if (!(v >= 0.0) || v != std::floor(v) || v >= static_cast<double>(levels[level].size())) {
        throw InputError(path + ": dataset " + label_set + ": column " + std::to_string(c) +
                         ": label " + format_double(v) + " is not an index into the " +
                         std::to_string(levels[level].size()) + " names of axis0_level" +
                         std::to_string(level));
      }
      index[level].push_back(static_cast<std::size_t>(v));
    }
  }
  auto name = [&](std::size_t level, std::size_t column) -> const std::string& {
    return levels[level][index[level][column]];
  };
  const std::size_t coord_level = levels.size() - 1;
  const std::size_t part_level = levels.size() - 2;
  const bool multi = levels.size() >= 4;
  std::string chosen = options.individual;
  if (multi && chosen.empty()) chosen = name(1, 0);
  std::vector<std::string> parts;
  TrackSet t;
  t.source = path;
  t.format = "deeplabcut-h5";
  const auto [axis_a, axis_b] = plane_axes(options.plane, path);
  std::vector<std::pair<int, int>> map(columns, {-1, -1});
  std::set<std::pair<std::string, std::string>> seen_columns;
  for (std::size_t c = 0; c < columns; ++c) {
    if (multi && name(1, c) != chosen) continue;
    const std::string& part = name(part_level, c);
    if (part.empty()) {
      throw InputError(path + ": dataset " + group + "/axis0_level" + std::to_string(part_level) +
                       ": column " + std::to_string(c) + ": empty body part name");
    }
    const std::string& coord = name(coord_level, c);
    const int axis = coordinate_axis(coord);
    if (axis < 0) {
      throw InputError(path + ": dataset " + group + "/axis0_level" + std::to_string(coord_level) +
                       ": column " + std::to_string(c) + ": unknown coordinate '" + coord +
                       "' (expected x, y, z or likelihood)");
    }
    if (!seen_columns.emplace(part, coord).second) {
      throw InputError(path + ": dataset " + group + "/axis0_level" + std::to_string(part_level) +
                       ": column " + std::to_string(c) + ": body part '" + part +
                       "' has a second '" + coord + "' column (duplicate body-part name)");
    }
    auto it = std::find(parts.begin(), parts.end(), part);
    const int point = static_cast<int>(it - parts.begin());
    if (it == parts.end()) parts.push_back(part);
    map[c] = {point, axis == 3 ? 2 : axis == axis_a ? 0 : axis == axis_b ? 1 : -1};
  }
  if (parts.empty()) throw InputError(path + ": individual '" + chosen + "' not in the file");
  t.point_names = parts;
  const auto rows = static_cast<Eigen::Index>(dims[0]);
  const auto n = static_cast<Eigen::Index>(parts.size());
  t.x = Eigen::MatrixXd::Constant(rows, n, kNaN);
  t.y = Eigen::MatrixXd::Constant(rows, n, kNaN);
  t.likelihood = Eigen::MatrixXd::Ones(rows, n);
  for (Eigen::Index r = 0; r < rows; ++r) {
    t.frames.push_back(static_cast<long>(r));
    for (std::size_t c = 0; c < columns; ++c) {
      const auto [point, slot] = map[c];
      if (point < 0 || slot < 0) continue;
      const double v = values[static_cast<std::size_t>(r) * columns + c];
      (slot == 0 ? t.x : slot == 1 ? t.y : t.likelihood)(r, point) = v;
    }
  }
  return t;
}

}  // namespace

int TrackSet::point(const std::string& name) const {
  const auto it = std::find(point_names.begin(), point_names.end(), name);
  if (it != point_names.end()) return static_cast<int>(it - point_names.begin());
  std::string known;
  for (const auto& n : point_names) known += (known.empty() ? "" : ", ") + n;
  throw InputError(source + ": no body part '" + name + "' (the file has: " + known + ")");
}

bool looks_like_curvature_matrix(const std::string& path) {
  if (is_hdf5(path)) return false;
  std::ifstream in = open_text_input(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    for (const auto& cell : split_csv_line(line)) {
      double v = 0.0;
      if (!parse_double(cell, v)) return false;
    }
    return true;
  }
  return false;
}

Eigen::MatrixXd read_curvature_matrix(const std::string& path) {
  CsvReader reader(path, false);
  if (!reader.next()) throw InputError(path + ":1: empty file");
  double probe = 0.0;
  const bool header = !parse_double(reader.cells()[0], probe);
  if (header && !reader.next()) throw InputError(path + ": no curvature rows");
  const std::size_t width = reader.cells().size();
  if (width < 3)
    throw InputError(path + ":" + std::to_string(reader.line()) +
                     ": a curvature row needs at least 3 arc-length samples");
  std::vector<double> values;  // row-major
  do {
    const int line = reader.line();
    const auto row = reader.cells();
    if (row.size() != width) {
      throw InputError(path + ":" + std::to_string(line) + ": expected " + std::to_string(width) +
                       " samples, got " + std::to_string(row.size()));
    }
    for (std::size_t c = 0; c < width; ++c) {
      double value = 0.0;
      if (!cell_number(row[c], value))
        bad_cell(path, line, "sample " + std::to_string(c + 1), row[c]);
      values.push_back(value);
    }
  } while (reader.next());
  const auto rows = static_cast<Eigen::Index>(values.size() / width);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, static_cast<Eigen::Index>(width));
}

void write_deeplabcut_csv(const std::string& path, const TrackSet& tracks) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "scorer";
  for (int p = 0; p < tracks.point_count(); ++p) out << ",undulate,undulate,undulate";
  out << "\nbodyparts";
  for (const auto& name : tracks.point_names) out << ',' << name << ',' << name << ',' << name;
  out << "\ncoords";
  for (int p = 0; p < tracks.point_count(); ++p) out << ",x,y,likelihood";
  out << '\n';
  for (int t = 0; t < tracks.frame_count(); ++t) {
    out << tracks.frames[static_cast<std::size_t>(t)];
    for (int p = 0; p < tracks.point_count(); ++p) {
      for (double v : {tracks.x(t, p), tracks.y(t, p), tracks.likelihood(t, p)}) {
        out << ',';
        if (std::isfinite(v)) out << format_double(v);
      }
    }
    out << '\n';
  }
  file.commit();
}

TrackSet read_tracks(const std::string& path, const TrackReadOptions& options) {
  if (is_hdf5(path)) {
    const Hdf5File file(path);
    if (file.has("tracks") && file.has("node_names")) return read_sleap_h5(file, options);
    if (file.has("df_with_missing")) return read_deeplabcut_h5(file, options);
    throw InputError(path +
                     ": HDF5 file is neither a SLEAP analysis file (tracks, node_names) nor "
                     "a DeepLabCut file (df_with_missing)");
  }
  CsvReader reader(path, false);
  if (!reader.next()) throw InputError(path + ":1: empty file");
  const auto first = row_text(reader);
  if (first[0] == "scorer") return read_deeplabcut_csv(path, reader, options);
  if (first.size() >= 3 && first[0] == "track" && first[1] == "frame_idx") {
    return read_sleap_csv(path, reader, options);
  }
  const auto has = [&](const std::string& name) {
    return std::find(first.begin(), first.end(), name) != first.end();
  };
  if (has(options.columns.frame) && has(options.columns.point)) return read_long_csv(path, options);
  throw InputError(
      path + ":" + std::to_string(reader.line()) +
      ": unrecognised header (expected DeepLabCut 'scorer' rows, SLEAP 'track,frame_idx,...', "
      "or a long CSV with columns '" +
      options.columns.frame + "', '" + options.columns.point + "', '" + options.columns.x + "', '" +
      options.columns.y + "')");
}

}  // namespace undulate::io
