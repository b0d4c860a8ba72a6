// Mutation fuzzing of every text reader: random byte edits of valid inputs must either parse or
// throw InputError — never crash, hang or read out of bounds (this runs under ASan/UBSan too).
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/config.hpp"
#include "undulate/io/tracks.hpp"
#include "undulate/kinematics/batch.hpp"
#include "undulate/kinematics/trial.hpp"
#include "undulate/mechanics/gait.hpp"
#include "undulate/mechanics_io/gait_spec.hpp"
#include "undulate/mechanics_io/model_file.hpp"
#include "undulate/mechanics_io/presets.hpp"

namespace undulate {
namespace {

std::string mutate(const std::string& input, std::mt19937& rng) {
  std::string s = input;
  std::uniform_int_distribution<int> edits(1, 4);
  const std::string alphabet = ",\n\"=[]{}.-+0123456789eEnaxyz#:; \t\r";
  for (int e = edits(rng); e > 0 && !s.empty(); --e) {
    std::uniform_int_distribution<std::size_t> at(0, s.size() - 1);
    std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
    switch (rng() % 4) {
      case 0:
        s[at(rng)] = alphabet[pick(rng)];
        break;
      case 1:
        s.erase(at(rng), 1 + rng() % 5);
        break;
      case 2:
        s.insert(at(rng), 1, alphabet[pick(rng)]);
        break;
      default: {
        const std::size_t a = at(rng);
        s.insert(at(rng), s.substr(a, 1 + rng() % 12));
      }
    }
  }
  return s;
}

// Runs `parse` on many mutations of `seed`; every outcome must be success or InputError.
template <class Parse>
void fuzz(const std::string& seed, Parse parse, int rounds = 1500) {
  std::mt19937 rng(12345);
  for (int i = 0; i < rounds; ++i) {
    const std::string input = mutate(seed, rng);
    try {
      parse(input);
    } catch (const InputError&) {
    }
  }
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = undulate::tests::test_folder() / ("fuzz-" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

TEST(Fuzz, TrackReaders) {
  const std::string dlc =
      "scorer,s,s,s,s,s,s\nindividuals,a,a,a,a,a,a\nbodyparts,h,h,h,t,t,t\n"
      "coords,x,y,likelihood,x,y,likelihood\n0,1,2,0.9,3,4,0.8\n1,,,,5,6,0.7\n";
  const std::string sleap =
      "track,frame_idx,instance.score,A.x,A.y,A.score,B.x,B.y,B.score\n,0,1,1,2,0.5,3,4,0.6\n";
  const std::string long_csv = "frame,point,x,y,likelihood\n1,a,0,0,1\n1,b,1,0,1\n2,a,0,1,nan\n";
  const std::string kappa = "0.1,0.2,0.3,0.4\n0.5,0.6,0.7,0.8\n";
  for (const auto& seed : {dlc, sleap, long_csv, kappa}) {
    fuzz(seed, [](const std::string& text) {
      const std::string path = write("tracks.csv", text);
      if (io::looks_like_curvature_matrix(path)) {
        io::read_curvature_matrix(path);
      } else {
        io::read_tracks(path);
      }
    });
  }
}

TEST(Fuzz, ModelTrialAndManifestFiles) {
  const std::string model = mechanics_io::model_presets().front().toml;
  fuzz(
      model,
      [](const std::string& text) {
        auto doc = io::ConfigDocument::parse(text, "fuzz.toml");
        mechanics_io::read_model(doc);
      },
      800);
  const std::string trial =
      "[body]\nmidline = [\"a\", \"b\"]\n[tracks]\nfps = 100\nmax_gap = 3\n[analysis]\nsamples = "
      "21\n";
  fuzz(
      trial,
      [](const std::string& text) {
        auto doc = io::ConfigDocument::parse(text, "trial.toml");
        kinematics::read_trial_config(doc);
      },
      800);
  fuzz("path,config,fps,species\na.csv,,100,x\nb.csv,c.toml,50,y\n",
       [](const std::string& text) { kinematics::read_manifest(write("manifest.csv", text)); });
}

TEST(Fuzz, GaitSpecs) {
  for (const std::string seed :
       {"ellipse:a=6,sigma=0.5,angle=45,direction=cw", "sinusoid:A=0.8,psi=90",
        "fourier:c0=0;0,a1=1;0,b1=0;1", "circle:r=1,cx=2"}) {
    fuzz(seed, [](const std::string& text) { mechanics_io::parse_gait(text); });
  }
}

}  // namespace
}  // namespace undulate
