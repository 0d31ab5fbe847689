// Checkpoints (io/checkpoint.*, core/state_archive.hpp): the archive's round trip and its refusal
// of damaged input; a Simulation restored from a checkpoint continues bit for bit on any thread
// count, and refuses the state of another scene.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <optional>
#include <random>

#include "core/state_archive.hpp"
#include "sim/simulation.hpp"
#include "sim/time_step.hpp"
#include "small_scene.hpp"

namespace micpdem {
namespace {

TEST(StateArchive, RoundTripOfEveryKind) {
  struct Fields {
    double d = 0;
    std::uint64_t u = 0;
    bool b = false;
    std::string s;
    std::vector<Vec3> v;
    std::vector<std::string> names;
    std::optional<int> o;
    std::map<std::string, double> m;
    std::pair<int, std::vector<double>> p;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    void checkpoint(StateArchive& a) { a(d, u, b, s, v, names, o, m, p, q); }
  };
  Fields in;
  in.d = -0.1;
  in.u = 1ull << 60;
  in.b = true;
  in.s = std::string("a\0b", 3);
  in.v = {Vec3(1, 2, 3), Vec3(-0.0, 1e-300, 4)};
  in.names = {"x", "", "yz"};
  in.o = 7;
  in.m = {{"k", 2.5}, {"a", -1}};
  in.p = {3, {1.5, 2.5}};
  in.q = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  StateArchive w = StateArchive::writer();
  w.save(in);
  Fields out;
  out.o = std::nullopt;
  StateArchive r = StateArchive::reader(w.bytes());
  r(out);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(out.d, in.d);
  EXPECT_EQ(out.u, in.u);
  EXPECT_EQ(out.b, in.b);
  EXPECT_EQ(out.s, in.s);
  ASSERT_EQ(out.v.size(), 2u);
  EXPECT_TRUE(std::signbit(out.v[1].x()));  // the bits, not just the value
  EXPECT_EQ(out.v[1].y(), 1e-300);
  EXPECT_EQ(out.names, in.names);
  EXPECT_EQ(out.o, in.o);
  EXPECT_EQ(out.m, in.m);
  EXPECT_EQ(out.p, in.p);
  EXPECT_EQ(out.q.coeffs(), in.q.coeffs());
}

TEST(StateArchive, RefusesCutAndInconsistentInput) {
  std::vector<double> values(100, 1.0);
  StateArchive w = StateArchive::writer();
  w(values);
  const std::string bytes = w.bytes();
  std::vector<double> back;
  StateArchive cut = StateArchive::reader(std::string_view(bytes).substr(0, bytes.size() - 1));
  EXPECT_THROW(cut(back), CheckpointError);
  // A length that the rest of the input cannot hold: refused before any allocation.
  std::string huge = bytes;
  huge[7] = '\x7f';
  StateArchive h = StateArchive::reader(huge);
  EXPECT_THROW(h(back), CheckpointError);
  // A flag other than 0 or 1.
  const std::string flag(1, '\x05');
  bool b = false;
  StateArchive f = StateArchive::reader(flag);
  EXPECT_THROW(f(b), CheckpointError);
}

using test_scenes::grain_material;
using test_scenes::make_scene;

TEST(SimulationCheckpoint, ContinuesBitForBitOnAnyThreadCount) {
  const int previous = omp_get_max_threads();
  omp_set_num_threads(1);
  Simulation reference = make_scene();
  reference.run_steps(1500);
  const std::string expected = reference.state_hash();

  for (const int threads : {1, 2}) {
    omp_set_num_threads(1);
    Simulation first = make_scene();
    first.run_steps(700);
    StateArchive w = StateArchive::writer();
    w(first);
    omp_set_num_threads(threads);
    Simulation resumed = make_scene();  // built afresh, then overwritten
    StateArchive r = StateArchive::reader(w.bytes());
    r(resumed);
    EXPECT_TRUE(r.at_end());
    EXPECT_EQ(resumed.step_count(), 700u);
    EXPECT_EQ(resumed.state_hash(), first.state_hash());
    resumed.run_steps(800);
    EXPECT_EQ(resumed.state_hash(), expected) << threads << " thread(s)";
    EXPECT_EQ(resumed.neighbors().build_count(), reference.neighbors().build_count());
    EXPECT_EQ(resumed.boundary_work(), reference.boundary_work());
  }
  omp_set_num_threads(previous);
}

TEST(SimulationCheckpoint, RefusesAnotherScene) {
  Simulation sim = make_scene();
  sim.run_steps(10);
  StateArchive w = StateArchive::writer();
  w(sim);
  MaterialTable materials({grain_material()});
  ParticleStore p;
  p.add(Vec3::Zero(), 0.001, 2650, 0);
  Simulation other(materials, std::move(p), {}, SimulationSettings{});
  StateArchive r = StateArchive::reader(w.bytes());
  EXPECT_THROW(r(other), CheckpointError);
}

}  // namespace
}  // namespace micpdem
