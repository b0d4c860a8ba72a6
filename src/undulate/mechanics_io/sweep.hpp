#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "undulate/io/config.hpp"
#include "undulate/io/results.hpp"
#include "undulate/io/task_runner.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/model.hpp"

/// Gait sweeps over a grid of gait fields and model keys (docs/mechanics.md "Sweeps").
namespace undulate::mechanics_io {

/// What an axis sets: a field of the gait SPEC (sigma, psi, a, …) or a model key path
/// (limbs.gamma, …).
enum class SweepTarget { gait_field, model_key };

/// A model key path has a '.'; any other key is a gait field.
SweepTarget sweep_target(const std::string& key);

/// One swept parameter and its values.
struct SweepAxis {
  std::string key;
  std::vector<double> values;
  SweepTarget target = SweepTarget::gait_field;
};

/// Parses `KEY=START:STOP:COUNT` (COUNT ≥ 2 evenly spaced values, both ends included) or a list
/// `KEY=v1,v2,…`; the target from the key (sweep_target). InputError naming the text.
SweepAxis parse_sweep_axis(const std::string& text);

/// The model of each point: a built model that no axis changes, or a model document (opened
/// afresh per point, the caller's overrides applied) whose keys the model-key axes set.
class SweepModel {
 public:
  explicit SweepModel(mechanics::Model model);
  explicit SweepModel(std::function<io::ConfigDocument()> open);

  /// The model with each (key path, value) set; InputError for a bad key or value, or for any
  /// key on a built model.
  mechanics::Model at(const std::vector<std::pair<std::string, double>>& keys) const;

 private:
  std::optional<mechanics::Model> model_;
  std::function<io::ConfigDocument()> open_;
};

/// The gait of each point: a fixed loop that no axis changes, or a gait SPEC whose fields the
/// gait-field axes set (parse_gait).
class SweepGait {
 public:
  explicit SweepGait(mechanics::FourierGait gait);
  /// InputError for a bad SPEC.
  explicit SweepGait(std::string spec);

  /// The loop with each (field, value) set; InputError for a bad field or value, or for any field
  /// of a fixed loop.
  mechanics::FourierGait at(const std::vector<std::pair<std::string, double>>& fields) const;

 private:
  std::optional<mechanics::FourierGait> gait_;
  std::string spec_;
};

/// A sweep: the full grid of its axes' values (the last axis varying fastest), each point's gait
/// displacement on its model under `options`.
struct Sweep {
  SweepModel model;
  SweepGait gait;
  std::vector<SweepAxis> axes;
  mechanics::GaitOptions options;

  std::size_t size() const;
  /// The axes' values at grid point `index`.
  std::vector<double> point(std::size_t index) const;
};

/// One grid point's result, as text cells in the order of sweep_columns(); `ok` false when its
/// model, gait or solve failed (the cells then hold "nan" and `status` the reason).
struct SweepRow {
  std::vector<std::string> cells;
  bool ok = true;
  std::string status;
};

/// Columns: each axis key, exact_x/y/theta, linear_x/y/theta, stokes_x/y/theta,
/// stokes_quadrature_error, stokes_smooth, speed, tipover_fraction, status.
std::vector<io::Column> sweep_columns(const Sweep& sweep);

/// A sweep's table: its columns and one row per grid point, in grid order.
struct SweepResult {
  std::vector<io::Column> columns;
  std::vector<SweepRow> rows;
};

/// Evaluates grid point `index` (never throws for the point's own failure: see SweepRow).
SweepRow evaluate_sweep_point(const Sweep& sweep, std::size_t index);

/// Runs every grid point on `tasks`. With a `journal` path the sweep is resumable: each finished
/// row is appended to the journal as it completes, and a rerun of the same sweep (same
/// `fingerprint`) reads the journal and computes only the missing points; a journal of another
/// sweep is discarded. `on_row` is called once per point, computed or resumed (progress).
/// The rows come back in grid order, identical whether or not the run was resumed and wherever
/// its points ran. An exception thrown by `on_row` (e.g. a cancellation) stops the sweep and is
/// rethrown. A bad key or value of any point is an InputError before any point runs. Where
/// `tasks` does not collect (an MPI job's other ranks), the journal and `on_row` are unused and
/// the result has no rows.
SweepResult run_sweep(const Sweep& sweep, const std::string& fingerprint,
                      const std::filesystem::path& journal, const std::function<void()>& on_row,
                      const io::TaskRunner& tasks = io::local_tasks());

}  // namespace undulate::mechanics_io
