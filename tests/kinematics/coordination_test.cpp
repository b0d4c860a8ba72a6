#include "undulate/kinematics/coordination.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "undulate/core/error.hpp"
#include "undulate/kinematics/synthetic.hpp"

namespace undulate::kinematics {
namespace {

// A synthetic quadruped: 600 frames (8 strides), 0.2 % noise, feet FL FR HL HR.
struct Quadruped {
  SyntheticTrial spec;
  TrialConfig config;
  io::TrackSet tracks;
  TrialAnalysis wave;
  Coordination result;

  Quadruped(double limb_phase, double duty, double hind_offset, double amplitude = 0.7) {
    spec.feet = true;
    spec.limb_phase = limb_phase;
    spec.duty_factor = duty;
    spec.noise = 0.002;
    spec.sigma = 0.8;
    spec.frames = 600;
    spec.amplitude = amplitude;
    spec.footfall_offset = synthetic_left_convexity_phase(spec, false) + hind_offset;
    config.fps = spec.fps;
    for (int i = 1; i <= spec.points; ++i) config.midline.push_back("p" + std::to_string(i));
    config.feet = {"FL", "FR", "HL", "HR"};
    tracks = make_synthetic_trial(spec);
    wave = analyze_tracks(tracks, config);
    result = analyze_coordination(tracks, config, wave, {});
  }
};

double circular_distance(double a, double b) {
  return std::abs(std::remainder(a - b, 1.0));
}

struct GaitCase {
  double limb_phase;
  double duty;
  const char* hildebrand;
};

void PrintTo(const GaitCase& c, std::ostream* out) {
  *out << "limb phase " << c.limb_phase << ", duty " << c.duty << " (" << c.hildebrand << ")";
}

class Footfalls : public ::testing::TestWithParam<GaitCase> {};

// Tolerances: limb phase ± 0.04 of a stride, duty factor ± 0.04 (a frame is 1/75 of a stride).
TEST_P(Footfalls, LimbPhaseDutyFactorAndHildebrandClass) {
  const GaitCase c = GetParam();
  const Quadruped q(c.limb_phase, c.duty, 0.0);
  EXPECT_LT(circular_distance(q.result.limb_phase, c.limb_phase), 0.04) << q.result.limb_phase;
  EXPECT_NEAR(q.result.duty_factor, c.duty, 0.04);
  EXPECT_EQ(q.result.hildebrand, c.hildebrand);
  EXPECT_GE(q.result.strides.size(), 6u);
  for (const auto& stride : q.result.strides) {
    EXPECT_NEAR(stride.duration_s, 1.0 / q.spec.frequency_hz, 0.03);
    EXPECT_NEAR(stride.length_bl, q.spec.speed_bl_per_cycle, 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Gaits, Footfalls,
    ::testing::Values(GaitCase{0.0, 0.5, "pace"},
                      GaitCase{0.25, 0.6, "lateral-sequence singlefoot"},
                      GaitCase{0.5, 0.5, "trot"},
                      // B. kadwa / B. taylori: hind leads same-side fore by 38.1 % (paper).
                      GaitCase{0.381, 0.5, "lateral-sequence diagonal couplets"},
                      GaitCase{0.75, 0.5, "diagonal-sequence singlefoot"}));

TEST(Footfalls, SequenceOfALateralSequenceWalk) {
  const Quadruped q(0.25, 0.6, 0.0);
  EXPECT_EQ(q.result.sequence, "HL-FL-HR-FR");
}

TEST(LimbBodyPhase, FeetFollowingTheGirdlePhaseRuleAreInPhaseAndHalfACycleLaterAntiPhase) {
  const Quadruped in(0.25, 0.5, 0.0);
  const Quadruped anti(0.25, 0.5, 0.5);
  for (int limb : {2, 3}) {  // hind feet touch down when their girdle is most convex toward them
    EXPECT_EQ(in.result.limbs[limb].verdict, "in phase");
    EXPECT_LT(std::abs(in.result.limbs[limb].body_phase.mean), 30.0 * std::numbers::pi / 180);
    EXPECT_GT(in.result.limbs[limb].body_phase.resultant_length, 0.9);
    EXPECT_LT(in.result.limbs[limb].body_phase.rayleigh_p, 0.01);
    EXPECT_EQ(anti.result.limbs[limb].verdict, "anti-phase");
    // Shifting the footfalls by half a cycle shifts the phase by π.
    EXPECT_NEAR(std::abs(std::remainder(
                    anti.result.limbs[limb].body_phase.mean - in.result.limbs[limb].body_phase.mean,
                    2 * std::numbers::pi)),
                std::numbers::pi, 0.45);
  }
}

TEST(Hildebrand, BandEdges) {
  EXPECT_EQ(hildebrand_class(0.0), "pace");
  EXPECT_EQ(hildebrand_class(0.97), "pace");
  EXPECT_EQ(hildebrand_class(0.06), "pace");
  EXPECT_EQ(hildebrand_class(0.07), "lateral-sequence lateral couplets");
  EXPECT_EQ(hildebrand_class(0.3), "lateral-sequence singlefoot");
  EXPECT_EQ(hildebrand_class(0.32), "lateral-sequence diagonal couplets");
  EXPECT_EQ(hildebrand_class(0.5), "trot");
  EXPECT_EQ(hildebrand_class(0.6), "diagonal-sequence diagonal couplets");
  EXPECT_EQ(hildebrand_class(0.8), "diagonal-sequence singlefoot");
  EXPECT_EQ(hildebrand_class(0.9), "diagonal-sequence lateral couplets");
}

TEST(Coordination, UnknownFootIsAnInputError) {
  Quadruped q(0.25, 0.5, 0.0);
  q.config.feet.hind_left = "tail_tip";
  EXPECT_THROW(analyze_coordination(q.tracks, q.config, q.wave, {}), InputError);
}

}  // namespace
}  // namespace undulate::kinematics
