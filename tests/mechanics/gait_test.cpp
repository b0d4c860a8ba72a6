#include "undulate/mechanics/gait.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"

namespace undulate::mechanics {
namespace {

using mechanics_io::parse_gait;
using mechanics_io::with_gait_field;
using ::testing::HasSubstr;

std::string error_of(const std::string& spec) {
  try {
    parse_gait(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Gait, EllipseAreaDirectionAndVelocity) {
  const FourierGait ccw = parse_gait("ellipse:a=2,sigma=0.5,angle=30,cx=1,cy=-1");
  EXPECT_NEAR(ccw.signed_area(), std::numbers::pi * 2 * 1, 1e-12);
  const FourierGait cw = parse_gait("ellipse:a=2,sigma=0.5,angle=30,direction=cw");
  EXPECT_NEAR(cw.signed_area(), -std::numbers::pi * 2 * 1, 1e-12);
  // Velocity is the derivative of shape.
  const double h = 1e-6;
  for (double phi : {0.0, 1.0, 4.0}) {
    const Eigen::VectorXd fd = (ccw.shape(phi + h) - ccw.shape(phi - h)) / (2 * h);
    EXPECT_NEAR((ccw.velocity(phi) - fd).norm(), 0.0, 1e-8);
  }
  EXPECT_NEAR(
      (ccw.shape(0.0) - Eigen::Vector2d(1 + 2 * std::cos(M_PI / 6), -1 + 2 * std::sin(M_PI / 6)))
          .norm(),
      0.0, 1e-12);
}

TEST(Gait, SinusoidIsTheRobotGait) {
  const FourierGait g = parse_gait("sinusoid:A=0.8,psi=90");
  for (double phi : {0.3, 2.0}) {
    EXPECT_NEAR(g.shape(phi)(0), 0.8 * std::sin(phi), 1e-15);
    EXPECT_NEAR(g.shape(phi)(1), 0.8 * std::sin(phi + M_PI / 2), 1e-15);
  }
  // ψ = 90°: clockwise circle; ψ = 0: a segment with zero area.
  EXPECT_NEAR(g.signed_area(), -std::numbers::pi * 0.64, 1e-12);
  EXPECT_NEAR(parse_gait("sinusoid:A=1,psi=0").signed_area(), 0.0, 1e-15);
}

TEST(Gait, FourierSpec) {
  const FourierGait g = parse_gait("fourier:c0=1;2,a1=1;0,b1=0;1,b2=0.1;0");
  EXPECT_EQ(g.harmonics(), 2);
  EXPECT_NEAR(g.shape(M_PI / 2)(0), 1.0 + 0.1 * std::sin(M_PI), 1e-15);
  EXPECT_NEAR(g.signed_area(), std::numbers::pi, 1e-12);
}

TEST(Gait, MeasuredLoopIsAveragedIntoOneCycle) {
  // Three noisy clockwise cycles of a known ellipse, 5 % noise, uneven phase speed.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const FourierGait truth = ellipse_gait({0.5, -0.2}, 4.0, 0.5, 20.0, true);
  const int frames = 300;
  Eigen::MatrixXd samples(2, frames);
  for (int t = 0; t < frames; ++t) {
    const double phi = 3 * 2 * M_PI * t / frames + 0.3 * std::sin(2 * M_PI * t / 50.0);
    samples.col(t) = truth.shape(phi) + Eigen::Vector2d(noise(rng), noise(rng));
  }
  const FourierGait fit = fit_measured_loop(samples, 2, "synthetic");
  EXPECT_NEAR(fit.signed_area() / truth.signed_area(), 1.0, 0.03);
  EXPECT_NEAR((fit.offset() - truth.offset()).norm(), 0.0, 0.03);
}

TEST(Gait, MeasuredLoopFromShapeCsvAndItsErrors) {
  const auto path = (std::filesystem::temp_directory_path() / "undulate-shape.csv").string();
  {
    std::ofstream out(path);
    out << "frame,time_s,w1,w2\n";
    for (int t = 0; t < 100; ++t) {
      out << t << ',' << t / 50.0 << ',' << 3 * std::cos(4 * M_PI * t / 100) << ','
          << 3 * std::sin(4 * M_PI * t / 100) << '\n';
    }
  }
  const FourierGait g = parse_gait("file:" + path + ",harmonics=1");
  EXPECT_NEAR(g.signed_area(), std::numbers::pi * 9, 0.05);
  {
    std::ofstream out(path);
    out << "frame,time_s,w1,w2\n0,0,1,0\n1,0.1,0,1\n2,0.2,-1,0\n3,0.3,0,-1\n4,0.4,0.9,-0.1\n";
  }
  EXPECT_THAT(error_of("file:" + path + ",harmonics=1"), HasSubstr("at least one full cycle"));
  EXPECT_THAT(error_of("file:" + path), HasSubstr("too few to fit 3 harmonics"));
}

TEST(Gait, WithGaitFieldReplacesOrAppends) {
  EXPECT_EQ(with_gait_field("ellipse:a=6,sigma=0.5", "sigma", "0.9"), "ellipse:a=6,sigma=0.9");
  EXPECT_EQ(with_gait_field("ellipse:a=6", "angle", "45"), "ellipse:a=6,angle=45");
  EXPECT_EQ(with_gait_field("circle", "r", "2"), "circle:r=2");
  EXPECT_NEAR(parse_gait(with_gait_field("sinusoid:A=1,psi=90", "psi", "0")).signed_area(), 0.0,
              1e-15);
}

TEST(Gait, BadSpecsNameTheField) {
  EXPECT_EQ(error_of("circle:r=-1"), "gait circle:r=-1: r: must be > 0");
  EXPECT_EQ(error_of("ellipse:a=1,sigma=2"), "gait ellipse:a=1,sigma=2: sigma: must be in [0, 1]");
  EXPECT_EQ(error_of("ellipse:sigma=0.5"), "gait ellipse:sigma=0.5: a: missing (required)");
  EXPECT_EQ(error_of("circle:r=1,radius=2"), "gait circle:r=1,radius=2: radius: unknown field");
  EXPECT_EQ(error_of("circle:r=x"), "gait circle:r=x: r: expected a number, got 'x'");
  EXPECT_THAT(error_of("square:a=1"), HasSubstr("unknown gait kind 'square'"));
  EXPECT_THAT(error_of("circle:r=1,direction=up"), HasSubstr("direction: expected cw or ccw"));
  EXPECT_THAT(error_of("file:/nonexistent.csv"), HasSubstr("cannot open"));
}

// A SPEC's numbers beyond the widest field window (kMaxWindow, 1e6) are refused as they are read:
// a loop centred at 1e308 had given a displacement of 4e-5 instead of an error (probe finding).
TEST(Gait, NumbersBeyondTheWidestWindowAreRefused) {
  EXPECT_EQ(error_of("ellipse:a=1,cx=1e308"),
            "gait ellipse:a=1,cx=1e308: cx: must be within [-1e6, 1e6] (the widest field "
            "window), got 1e+308");
  EXPECT_EQ(error_of("circle:r=2e6"),
            "gait circle:r=2e6: r: must be within [-1e6, 1e6] (the widest field window), got "
            "2e+06");
  EXPECT_THAT(error_of("ellipse:a=1,cy=-1e7"), HasSubstr(": cy: must be within [-1e6, 1e6]"));
  EXPECT_THAT(error_of("ellipse:a=1,angle=1e300"), HasSubstr(": angle: must be within"));
  EXPECT_THAT(error_of("sinusoid:A=1e9"), HasSubstr(": A: must be within"));
  EXPECT_THAT(error_of("fourier:c0=0;1e300,a1=1;0"), HasSubstr(": c0: must be within"));
  EXPECT_THAT(error_of("fourier:c0=0;0,a1=1;0,b2=0;-5e6"), HasSubstr(": b2: must be within"));
  // The bound itself is accepted.
  EXPECT_NEAR(parse_gait("ellipse:a=1e6,cx=-1e6").offset()[0], -1e6, 0.0);
}

}  // namespace
}  // namespace undulate::mechanics
