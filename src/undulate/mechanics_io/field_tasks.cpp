#include "undulate/mechanics_io/field_tasks.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "undulate/core/error.hpp"
#include "undulate/io/bytes.hpp"

namespace undulate::mechanics_io {
namespace {

template <class Matrix>
void write_matrix(io::ByteWriter& out, const Matrix& m) {
  out.count(static_cast<std::uint64_t>(m.rows()));
  out.count(static_cast<std::uint64_t>(m.cols()));
  for (Eigen::Index k = 0; k < m.size(); ++k) out.number(m.data()[k]);
}

// Into a matrix of `m`'s type: its shape as recorded (a fixed-size one must match it).
template <class Matrix>
void read_matrix(io::ByteReader& in, Matrix& m) {
  const auto rows = static_cast<Eigen::Index>(in.count());
  const auto cols = static_cast<Eigen::Index>(in.count());
  if ((Matrix::RowsAtCompileTime != Eigen::Dynamic && rows != Matrix::RowsAtCompileTime) ||
      (Matrix::ColsAtCompileTime != Eigen::Dynamic && cols != Matrix::ColsAtCompileTime) ||
      rows < 0 || cols < 0 || rows > (1 << 20) || cols > (1 << 20)) {
    throw ComputationError("a field row's record has a matrix of the wrong shape");
  }
  m.resize(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = in.number();
}

// A point's matrices in the record's order, for writing and reading alike.
template <class Point, class Visit>
void visit_matrices(Point& point, Visit&& visit) {
  visit(point.shape);
  visit(point.connection);
  visit(point.height.total);
  visit(point.height.exterior_derivative);
  visit(point.height.bracket);
  visit(point.height.derivative_r1);
  visit(point.contact);
}

}  // namespace

std::string field_row_bytes(const mechanics::FieldRow& row) {
  io::ByteWriter out;
  out.count(row.points.size());
  for (const mechanics::FieldPoint& point : row.points) {
    visit_matrices(point, [&](const auto& m) { write_matrix(out, m); });
    out.number(point.linearity_error);
    out.count(point.tipover ? 1 : 0);
    out.count(point.collision ? 1 : 0);
  }
  const mechanics::SolverStats& stats = row.stats;
  for (const long value : {stats.solves, stats.iterations, stats.fallbacks, stats.failures}) {
    out.count(static_cast<std::uint64_t>(value));
  }
  out.count(static_cast<std::uint64_t>(stats.max_iterations));
  out.number(stats.worst_residual);
  out.count(static_cast<std::uint64_t>(row.failed_point + 1));
  out.text(row.failure);
  return out.take();
}

mechanics::FieldRow field_row_from_bytes(const std::string& bytes) {
  io::ByteReader in(bytes);
  mechanics::FieldRow row;
  const std::uint64_t points = in.count();
  // Every point takes more than 8 bytes: a count beyond the record is not a row's.
  if (points > bytes.size() / 8) throw ComputationError("a field row's record is cut short");
  row.points.resize(static_cast<std::size_t>(points));
  for (mechanics::FieldPoint& point : row.points) {
    visit_matrices(point, [&](auto& m) { read_matrix(in, m); });
    point.linearity_error = in.number();
    point.tipover = in.count() == 1;
    point.collision = in.count() == 1;
  }
  mechanics::SolverStats& stats = row.stats;
  for (long* value : {&stats.solves, &stats.iterations, &stats.fallbacks, &stats.failures}) {
    *value = static_cast<long>(in.count());
  }
  stats.max_iterations = static_cast<int>(in.count());
  stats.worst_residual = in.number();
  row.failed_point = static_cast<int>(in.count()) - 1;
  row.failure = in.text();
  in.finish();
  return row;
}

mechanics::Field compute_field(const mechanics::Model& model, const mechanics::FieldGrid& grid,
                               const mechanics::ConnectionOptions& options,
                               const io::TaskRunner& tasks, const std::function<void()>& on_point) {
  // On this process's threads alone the rows need not travel as bytes.
  if (&tasks == &io::local_tasks()) return mechanics::compute_field(model, grid, options, on_point);
  // A bad model or grid is refused here, by every rank alike, before any task runs.
  mechanics::check_field(model, grid);
  const auto count = static_cast<std::size_t>(grid.points2);
  const io::TaskRunner::Evaluate evaluate = [&](std::size_t row) {
    thread_local mechanics::MechanicsWorkspace workspace;
    return field_row_bytes(
        mechanics::compute_field_row(model, grid, static_cast<int>(row), options, workspace));
  };
  if (!tasks.collects()) {
    tasks.run(count, {}, evaluate, {});
    return {};
  }
  std::vector<mechanics::FieldRow> rows(count);
  tasks.run(count, {}, evaluate, [&](std::size_t row, std::string bytes) {
    rows[row] = field_row_from_bytes(bytes);
    if (!on_point) return;
    for (std::size_t k = 0; k < rows[row].points.size(); ++k) on_point();
  });
  return mechanics::assemble_field(model, grid, std::move(rows));
}

}  // namespace undulate::mechanics_io
