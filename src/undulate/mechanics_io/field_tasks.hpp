#pragma once

#include <functional>
#include <string>

#include "undulate/io/task_runner.hpp"
#include "undulate/mechanics/field.hpp"

/// A field's rows as the tasks of a run: over this process's threads or the ranks of an MPI job
/// (docs/parallel.md).
namespace undulate::mechanics_io {

/// mechanics::compute_field with one task per grid row (mechanics::compute_field_row) on
/// `tasks`: each row's result travels as bytes, so the field is the same bit for bit wherever
/// its rows ran. `on_point` is called for every point of a row when the row arrives, in the
/// collecting process (on io::local_tasks(), mechanics::compute_field itself, which computes
/// the same rows: per point, from any thread). Throws as compute_field. Where `tasks` does not
/// collect (an MPI job's other ranks) it evaluates the rows it is handed and returns an empty
/// Field.
mechanics::Field compute_field(const mechanics::Model& model, const mechanics::FieldGrid& grid,
                               const mechanics::ConnectionOptions& options,
                               const io::TaskRunner& tasks,
                               const std::function<void()>& on_point = {});

/// A row as bytes (io/bytes.hpp), every number bit for bit.
std::string field_row_bytes(const mechanics::FieldRow& row);
/// The row field_row_bytes wrote; ComputationError for a record that is not a row's.
mechanics::FieldRow field_row_from_bytes(const std::string& bytes);

}  // namespace undulate::mechanics_io
