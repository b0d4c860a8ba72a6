// Benchmarks for the performance targets (docs/performance.md): fields on 101×101 grids
// and one exact gait integration of 1000 steps on a nonlinear law.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "undulate/cli/command.hpp"
#include "undulate/io/results.hpp"
#include "undulate/mechanics/connection.hpp"
#include "undulate/mechanics/displacement.hpp"
#include "undulate/mechanics/field.hpp"
#include "undulate/mechanics/hodge.hpp"
#include "undulate/mechanics/optimize.hpp"
#include "undulate/mechanics/solver.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/report.hpp"
#include "undulate/mechanics_io/sweep.hpp"

namespace undulate::mechanics {
namespace {

using mechanics_io::load_model;
using mechanics_io::parse_gait;

void field_101(benchmark::State& state, const char* preset) {
  const Model model = load_model(preset, {});
  const FieldGrid grid{model.field.r1, model.field.r2, 101, 101};
  for (auto _ : state) {
    const Field field = compute_field(model, grid, ConnectionOptions{});
    benchmark::DoNotOptimize(field.points.data());
  }
}
BENCHMARK_CAPTURE(field_101, purcell_viscous, "purcell-viscous")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(field_101, serpenoid_viscous, "serpenoid-viscous")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(field_101, serpenoid_granular, "serpenoid-granular")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(field_101, lizard_kadwa, "lizard-kadwa")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The natural Helmholtz-Hodge decomposition of the three connection rows on 101 x 101, which
// `undulate field` reports in field.json (docs/mechanics.md "Connection vector fields").
void connection_shares_101(benchmark::State& state) {
  const Model model = load_model("serpenoid-viscous", {});
  const Field field = compute_field(model, FieldGrid{model.field.r1, model.field.r2, 101, 101},
                                    ConnectionOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(connection_shares(field));
}
BENCHMARK(connection_shares_101)->Unit(benchmark::kMillisecond)->UseRealTime();

// field.csv of the serpenoid-viscous field on 101 x 101 (183,618 numbers in their shortest
// round-trip form), formatted on all threads and written to a temporary folder.
void field_csv_101(benchmark::State& state) {
  const Model model = load_model("serpenoid-viscous", {});
  const Field field = compute_field(model, FieldGrid{model.field.r1, model.field.r2, 101, 101},
                                    ConnectionOptions{});
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("undulate-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  for (auto _ : state) {
    io::write_csv(folder / "field.csv", mechanics_io::field_columns(model), field.points.size(),
                  mechanics_io::field_row_filler(model, field), io::RunInfo{});
  }
  std::filesystem::remove_all(folder);
}
BENCHMARK(field_csv_101)->Unit(benchmark::kMillisecond)->UseRealTime();

mechanics::GaitOptions sweep_options() {
  mechanics::GaitOptions options;
  options.integration.steps = 400;
  options.estimate_error = false;
  return options;
}

// The paper's Fig. 5c grid: 21 gamma x 3 xi x 3 limb lengths, one clockwise circle each, with the
// exact, linear and Stokes displacements and the tip-over share (docs/claims.md, C3).
void fig5c_sweep(benchmark::State& state) {
  const mechanics_io::Sweep sweep{
      mechanics_io::SweepModel([] { return mechanics_io::open_model_document("lizard-kadwa"); }),
      mechanics_io::SweepGait("circle:r=5,direction=cw"),
      {mechanics_io::parse_sweep_axis("limbs.gamma=0:1:21"),
       mechanics_io::parse_sweep_axis("body.spatial_frequency=1,0.75,0.5"),
       mechanics_io::parse_sweep_axis("limbs.length=0.05,0.17,0.30")},
      sweep_options()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(mechanics_io::run_sweep(sweep, "", {}, {}).rows.data());
  }
}
BENCHMARK(fig5c_sweep)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void connection_evaluation(benchmark::State& state, const char* preset) {
  const Model model = load_model(preset, {});
  MechanicsWorkspace ws;
  const Eigen::Vector2d r(1.0, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(local_connection(model, r, ws).data());
}
BENCHMARK_CAPTURE(connection_evaluation, purcell_viscous, "purcell-viscous")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(connection_evaluation, serpenoid_viscous, "serpenoid-viscous")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(connection_evaluation, serpenoid_granular, "serpenoid-granular")
    ->Unit(benchmark::kMicrosecond);

// One evaluation of the force balance at the connection's first column, with its Jacobian (the
// unit a Newton iteration costs) or without; the trunk's split segments for the granular law.
void force_balance_evaluation(benchmark::State& state, const char* preset, bool with_jacobian) {
  const Model model =
      resolve_quadrature(load_model(preset, {}), Model::TrunkQuadrature::split_segments);
  MechanicsWorkspace ws;
  const Eigen::Vector2d r(1.0, 0.5);
  const Eigen::Matrix3Xd a = local_connection(model, r, ws);
  evaluate_contacts(model, r, std::nullopt, ws);
  ShapeMotion motion;
  shape_motion(ws.contacts, Eigen::Vector2d::UnitX(), motion);
  Eigen::Vector3d residual;
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
  for (auto _ : state) {
    force_balance(ws.contacts, motion, Twist::from_vector(a.col(0)), model.solver.regulariser,
                  residual, with_jacobian ? &jacobian : nullptr);
    benchmark::DoNotOptimize(residual.data());
    benchmark::DoNotOptimize(jacobian.data());
  }
}
BENCHMARK_CAPTURE(force_balance_evaluation, serpenoid_granular, "serpenoid-granular", true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(force_balance_evaluation, serpenoid_granular_residual, "serpenoid-granular",
                  false)
    ->Unit(benchmark::kMicrosecond);

void exact_gait_1000_steps(benchmark::State& state, const char* preset) {
  const Model model = load_model(preset, {});
  const FourierGait gait = parse_gait("circle:r=5,direction=cw");
  MechanicsWorkspace ws;
  const LieIntegrationOptions options{LieScheme::magnus4, 1000};
  for (auto _ : state) {
    Twist previous;
    auto velocity = [&](double phi) {
      previous = body_velocity(model, gait.shape(phi), gait.velocity(phi), ws, &previous);
      return previous;
    };
    benchmark::DoNotOptimize(integrate_body_velocity(velocity, 0.0, 2 * M_PI, options).x());
  }
}
BENCHMARK_CAPTURE(exact_gait_1000_steps, serpenoid_granular, "serpenoid-granular")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(exact_gait_1000_steps, serpenoid_coulomb, "serpenoid-coulomb")
    ->Unit(benchmark::kMillisecond);

// `undulate optimize serpenoid-granular --family ellipse` with the Stokes objective (issue 9:
// under 5 s): the 101×101 field on the window, 8 BOBYQA starts on the interpolated ∬H_x, and the
// optimum's final exact, linear and Stokes evaluation. `Objective` alone: one interpolated Stokes
// evaluation (12 × 96 quadrature nodes).
void optimize_ellipse(benchmark::State& state, OptimizeObjective objective) {
  const Model model = load_model("serpenoid-granular", {});
  OptimizeOptions options = default_optimize_options(model);
  options.objective = objective;
  for (auto _ : state) {
    const OptimizeSummary summary = optimize_gait(model, options);
    if (!summary.success) state.SkipWithError(summary.message.c_str());
    benchmark::DoNotOptimize(summary.objective);
    state.counters["exact_x"] = summary.displacement.exact.x();
    state.counters["evaluations"] = summary.total_evaluations;
  }
}
BENCHMARK_CAPTURE(optimize_ellipse, stokes, OptimizeObjective::stokes)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(optimize_ellipse, exact, OptimizeObjective::exact)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void interpolated_stokes(benchmark::State& state) {
  const Model model = load_model("serpenoid-granular", {});
  ConnectionOptions connection;
  connection.linearity_directions = 0;
  const HeightInterpolant interpolant(
      compute_field(model, FieldGrid{model.field.r1, model.field.r2, 101, 101}, connection));
  const FourierGait gait = parse_gait("ellipse:a=6,sigma=0.5,angle=45,direction=cw");
  for (auto _ : state) benchmark::DoNotOptimize(interpolant.stokes(gait).x());
}
BENCHMARK(interpolated_stokes)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace undulate::mechanics

// The benchmarks run under the allocator settings `undulate`'s commands use
// (cli::grow_heap_in_huge_pages): with glibc's defaults, the decomposition's arrays, freed after
// each call, are returned to the system and faulted in again by the next (connection_shares_101
// 9.8 against 3.9 ms on two threads; docs/performance.md ¹⁷).
int main(int argc, char** argv) {
  undulate::cli::grow_heap_in_huge_pages();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
