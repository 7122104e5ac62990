// Half models ("symmetry": "y=0"): a symmetric full model and its half,
// given half masses, inertias and springs for what the plane cuts, move
// alike.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/compile.h"
#include "engine/diagnostics.h"
#include "engine/energy.h"
#include "engine/simulation.h"
#include "engine/spec.h"
#include "test_models.h"

namespace openkrash {
namespace {

constexpr double kG = 9.80665;

// A fuselage section on the plane (keel and roof) with side masses, joined
// by a ring of tubes, landing pitched 8° nose up at 5 m/s down and 4 m/s
// forward on springs with friction. half: only the right side (y > 0), the
// plane masses and the keel spring halved.
ModelSpec Section(bool half, double dt) {
  ModelSpec s = test::Spec(0.06, dt, "krash", kG);
  const double f = half ? 0.5 : 1.0;
  s.masses.push_back(test::Mass("keel", 400 * f, {0, 0, -0.5}, {40 * f, 60 * f, 80 * f}));
  s.masses.push_back(test::Mass("roof", 200 * f, {0.2, 0, -1.6}, {20 * f, 25 * f, 30 * f}));
  s.masses.push_back(test::Mass("right", 100, {0, 1.0, -0.7}, {6, 8, 9}));
  if (!half) s.masses.push_back(test::Mass("left", 100, {0, -1.0, -0.7}, {6, 8, 9}));
  test::Section tube;
  tube.A = 4e-4, tube.Iy = tube.Iz = 2e-7, tube.J = 4e-7;
  for (const char* side : {"right", "left"}) {
    if (half && std::string(side) == "left") continue;
    s.beams.push_back(test::Beam(std::string("floor_") + side, "keel", side, tube, "fixed-fixed", 0.02));
    s.beams.push_back(test::Beam(std::string("frame_") + side, side, "roof", tube, "fixed-fixed", 0.02));
  }
  auto spring = [&](const std::string& id, const std::string& at, double k, double c) {
    SpringSpec sp;
    sp.id = id;
    sp.at = at;
    sp.length = 0.25;
    sp.stiffness = k;
    sp.damping = c;
    sp.friction = 0.3;
    sp.path = "/springs/" + std::to_string(s.springs.size());
    s.springs.push_back(sp);
  };
  spring("keel", "keel", 8e5 * f, 2000 * f);
  spring("right", "right", 3e5, 500);
  if (!half) spring("left", "left", 3e5, 500);
  s.initial.velocity = {4, 0, 5};
  s.initial.pitch_deg = 8;
  s.initial.height = 0.0;
  if (half) s.symmetry = "y=0";
  return s;
}

TEST_CASE("a symmetric model and its half model, pitched and sliding, read the same accelerometers within "
          "1e-6 relative",
          "[symmetry]") {
  const double dt = GENERATE(1e-5, 2e-5);
  INFO("dt " << dt);
  const Model full = Compile(Section(false, dt));
  const Model half = Compile(Section(true, dt));
  REQUIRE(half.half_model);
  REQUIRE(half.mass_on_plane == std::vector<int>{0, 1});
  Simulation a(full), b(half);
  double worst = 0, peak = 0, slide = 0;
  const int64_t n = std::llround(full.t_end / full.dt);
  for (int64_t k = 0; k < n; ++k) {
    REQUIRE(a.Step());
    REQUIRE(b.Step());
    for (int i = 0; i < 3; ++i) {  // keel, roof, right: the same index in both
      const Vec3 ra = a.monitors().accel_B[i], rb = b.monitors().accel_B[i];
      peak = std::max(peak, ra.norm());
      worst = std::max(worst, (ra - rb).norm() / std::max(ra.norm(), kG));
    }
    slide = std::max(slide, b.state().h.springs[0].friction_work);
  }
  INFO("largest difference " << worst << " of the reading (peak " << peak / kG << " g)");
  REQUIRE(peak > 10 * kG);  // a real impact
  REQUIRE(slide > 0);       // and friction
  CHECK(worst < 1e-6);
  // The half's energies are half the whole's.
  const EnergyTotals ea = ComputeEnergy(full, a.state()), eb = ComputeEnergy(half, b.state());
  CHECK(eb.CE == Approx(0.5 * ea.CE).epsilon(1e-6));
  CHECK(eb.FE == Approx(0.5 * ea.FE).epsilon(1e-6));
  CHECK(eb.KE == Approx(0.5 * ea.KE).epsilon(1e-6));
  // The plane masses never leave it.
  for (int i : half.mass_on_plane) {
    CHECK(b.state().y.p_W[i].y() == 0);
    CHECK(b.state().y.v_W[i].y() == 0);
    CHECK(b.state().y.w_B[i].x() == 0);
    CHECK(b.state().y.w_B[i].z() == 0);
  }
}

TEST_CASE("a half model's summary says so (half_model = 1) and a full model's has no half_model",
          "[symmetry]") {
  ModelSpec hs = Section(true, 2e-5), fs = Section(false, 2e-5);
  hs.run.t_end = fs.run.t_end = 1e-3;
  const RunSummary half = RunSimulation(Compile(hs), nullptr);
  const RunSummary full = RunSimulation(Compile(fs), nullptr);
  CHECK(half.Metric("half_model", -1) == 1);
  CHECK(full.Metric("half_model", -1) == -1);
}

TEST_CASE("a half model refuses an unsymmetric start", "[symmetry][input]") {
  auto message = [](const ModelSpec& spec) {
    try {
      Compile(spec);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ModelSpec s = Section(true, 1e-5);
  s.initial.roll_deg = 5;
  CHECK_THAT(message(s), Catch::Contains("test.json:/initial/attitude_deg: a half model (symmetry y=0) needs roll = yaw = 0"));
  s = Section(true, 1e-5);
  s.initial.velocity = {4, 1, 5};
  CHECK_THAT(message(s), Catch::Contains("test.json:/initial/velocity: a half model"));
  s = Section(true, 1e-5);
  s.masses[0].products = {1, 0, 0};
  CHECK_THAT(message(s), Catch::Contains("test.json:/masses/keel/products: a mass on the plane of symmetry"));
  s = Section(true, 1e-5);
  s.symmetry = "x=0";
  CHECK_THAT(message(s), Catch::Contains("test.json:/symmetry: unknown symmetry \"x=0\""));
}

}  // namespace
}  // namespace openkrash
