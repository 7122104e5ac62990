// The fast step (integrator.cc, dynamics.cc, beam.cc through the lane
// passes of engine/simd/) against the plain reference step
// (engine/reference/reference_step.h) on random models: masses with full
// inertia tensors, one fixed, linear beams of every end fixity with shear
// and damping, KR beams, plastic hinges that form, beams that rupture part
// way, and crush springs in sliding ground contact, under
// gravity. Every step starts both from the fast step's state and compares
// what each computes.
//
// Tolerance: relative 1e-11 per step, each quantity against the largest of
// its kind in the model (positions, attitudes, velocities, rates,
// accelerations, beam coordinates and forces, works, spring loads). The two
// compute the same formulas by different operations (Eigen's angle-axis log
// and FromTwoVectors against the kernel's series and explicit arc, an LDLT
// solve against the precomputed inverse inertia, a division against a
// multiplication by 1/m), each rounding near 1e-16; a step chains a few
// hundred such operations and the incremental beam force g + K Δq
// differences two nearly equal coordinates, so agreement at 1e-13 to 1e-12
// is what round-off allows (largest seen: 2.5e-12, a beam force; each
// model's largest is printed). A physics difference is far larger: with
// the reference's σ spin_j term dropped from the moment on node j the
// differences were 7e-6 to 1e-4, with its bending damping blocks swapped
// 1e-3 to 1e-2 (both tried, both failed this test).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "engine/beam.h"
#include "engine/reference/reference_step.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

namespace {

constexpr double kTol = 1e-11;

ModelSpec RandomModel(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  ModelSpec s = Spec(0.003, 1e-5, "krash", 9.80665);
  s.ground.friction = 0.4;
  const int n = 6 + static_cast<int>(rng() % 7);  // 6 to 12 masses
  for (int i = 0; i < n; ++i) {
    const double mass = 2 + 3 * (1 + u(rng));
    MassSpec ms = Mass("m" + std::to_string(i), mass,
                       {0.6 * i + 0.1 * u(rng), 0.4 * u(rng), -0.4 + 0.1 * u(rng)},
                       {0.15 + 0.03 * u(rng), 0.18 + 0.03 * u(rng), 0.2 + 0.03 * u(rng)});
    ms.products = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
    ms.fixed = i == n - 1 && seed % 2 == 0;  // every other model holds one end
    s.masses.push_back(ms);
    NodeSpec nd;
    nd.id = "n" + std::to_string(i);
    nd.mass = ms.id;
    nd.offset = {0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng)};
    nd.path = "/nodes/" + nd.id;
    s.nodes.push_back(nd);
  }
  // KR curves (the KR factor against deflection).
  CurveSpec kx{"kr_x", "kr", {{0.0, 1.0}, {1e-5, 1.0}, {1e-4, 0.3}, {1e-2, 0.1}}, {}, "", "", "/curves/kr_x"};
  CurveSpec kry{"kr_ry", "kr", {{0.0, 1.0}, {1e-4, 1.0}, {1e-3, 0.3}, {0.1, 0.1}}, {}, "", "", "/curves/kr_ry"};
  CurveSpec crush{"crush", "load_deflection", {{0, 0}, {0.002, 3e3}, {0.5, 3e3}}, {}, "", "", "/curves/crush"};
  s.curves = {kx, kry, crush};
  // Beams: a chain, then random chords; every third beam nonlinear.
  const char* ends[] = {"fixed-fixed", "pinned-pinned", "fixed-pinned", "pinned-fixed"};
  const int nb = n - 1 + static_cast<int>(rng() % n);
  for (int k = 0; k < nb; ++k) {
    const int i = k < n - 1 ? k : static_cast<int>(rng() % n);
    int j = k < n - 1 ? k + 1 : static_cast<int>(rng() % n);
    if (j == i) j = (i + 2) % n;
    Section sec;
    sec.A = 1e-4 * (1.5 + u(rng));
    sec.Iy = 1e-8 * (1.5 + u(rng));
    sec.Iz = 1e-8 * (1.5 + u(rng));
    sec.J = 2e-8 * (1.5 + u(rng));
    if (k % 2) sec.Asy = 0.6 * sec.A, sec.Asz = 0.5 * sec.A;
    const std::string from = (k % 2 ? "n" : "m") + std::to_string(i);
    const std::string to = (k % 3 ? "m" : "n") + std::to_string(j);
    BeamSpec b = Beam("b" + std::to_string(k), from, to, sec, ends[rng() % 4], 0.02 * (1 + u(rng)));
    if (k % 3 == 2) b.kr = {{"x", "kr_x"}, {"ry", "kr_ry"}};
    // Plastic hinges that the motion reaches, and deflection limits that
    // rupture a beam part way (its block then goes one beam at a time).
    if (k % 4 == 1) b.hinges.push_back({"both", "both", 1.0, b.path + "/hinges/0"});
    if (k % 7 == 5) {
      RuptureSpec r;
      r.limits = {{"x", 2e-5}};
      b.rupture = r;
    }
    s.beams.push_back(b);
  }
  // Crush springs under the masses, their tips 2 mm into the ground: in
  // contact from the start, sliding (the masses move sideways).
  for (int i = 0; i < n; i += 2) {
    SpringSpec sp;
    sp.id = "s" + std::to_string(i);
    sp.at = "m" + std::to_string(i);
    sp.length = -s.masses[i].position.xyz[2] + 0.002;
    sp.crush = "crush";
    sp.damping = 20;
    sp.path = "/springs/" + std::to_string(s.springs.size());
    s.springs.push_back(sp);
  }
  s.initial.velocity = {1.5, -0.5, 3.0};
  s.initial.angular_velocity = {0.5, -1.0, 0.3};
  return s;
}

// Largest difference of a and b over the largest |a| (each a family of
// numbers of one kind).
struct RelErr {
  double diff = 0, scale = 0;
  void Add(double a, double b) {
    diff = std::max(diff, std::abs(a - b));
    scale = std::max(scale, std::abs(a));
  }
  void Add(const Vec3& a, const Vec3& b) {
    for (int k = 0; k < 3; ++k) Add(a[k], b[k]);
  }
  double value() const { return scale > 0 ? diff / scale : diff; }
};

struct Comparison {
  RelErr p, q, v, w, a, dw, beam_q, beam_g, beam_work, beam_peak, spring_force, spring_work;
  double Worst() const {
    double x = 0;
    for (const RelErr* e : {&p, &q, &v, &w, &a, &dw, &beam_q, &beam_g, &beam_work, &beam_peak,
                            &spring_force, &spring_work})
      x = std::max(x, e->value());
    return x;
  }
};

void Compare(const Model& m, const State& fast, const State& ref, Comparison& c) {
  for (int i = 0; i < m.nmass; ++i) {
    c.p.Add(fast.y.p_W[i], ref.y.p_W[i]);
    for (int k = 0; k < 4; ++k) c.q.Add(fast.y.q_WB[i].coeffs()[k], ref.y.q_WB[i].coeffs()[k]);
    c.v.Add(fast.y.v_W[i], ref.y.v_W[i]);
    c.w.Add(fast.y.w_B[i], ref.y.w_B[i]);
    c.a.Add(fast.f.a_W[i], ref.f.a_W[i]);
    c.dw.Add(fast.f.dw_B[i], ref.f.dw_B[i]);
    c.p.Add(fast.y_prev.p_W[i], ref.y_prev.p_W[i]);
    c.v.Add(fast.y_prev.v_W[i], ref.y_prev.v_W[i]);
  }
  for (int b = 0; b < m.nbeam; ++b) {
    const BeamState x = GetBeamHistory(m, fast.h, b), y = GetBeamHistory(m, ref.h, b);
    for (int k = 0; k < kBeamQ; ++k) c.beam_q.Add(x.q[k], y.q[k]), c.beam_g.Add(x.g[k], y.g[k]);
    c.beam_work.Add(x.strain_work, y.strain_work);
    c.beam_work.Add(x.damping_work, y.damping_work);
    c.beam_peak.Add(x.peak_axial, y.peak_axial);
    c.beam_peak.Add(std::sqrt(x.peak_moment2), std::sqrt(y.peak_moment2));
  }
  for (int k = 0; k < m.nspring; ++k) {
    const SpringState& x = fast.h.springs[k];
    const SpringState& y = ref.h.springs[k];
    c.spring_force.Add(x.force, y.force);
    c.spring_force.Add(x.friction_W, y.friction_W);
    c.spring_work.Add(x.crush_work, y.crush_work);
    c.spring_work.Add(x.friction_work, y.friction_work);
  }
}

}  // namespace

TEST_CASE("the fast step matches the plain reference step to round-off on random models",
          "[reference]") {
  long hinges = 0, ruptures = 0;  // beam-steps with a hinge active, ruptured
  for (unsigned seed = 1; seed <= 6; ++seed) {
    INFO("seed " << seed);
    const Model m = Compile(RandomModel(seed));
    std::string why;
    REQUIRE(reference::Covers(m, &why));
    REQUIRE(!m.beam_nonlinear_ids.empty());
    REQUIRE(!m.beam_blocks.empty());
    Simulation sim(m);
    Workspace rws = MakeWorkspace(m);
    Comparison c;
    bool contact = false, softened = false;
    const int64_t steps = std::llround(m.t_end / m.dt);
    for (int64_t k = 0; k < steps; ++k) {
      State ref = sim.state();
      REQUIRE(sim.Step());
      reference::StepKrash(m, ref, rws);
      Compare(m, sim.state(), ref, c);
      for (const SpringState& sp : sim.state().h.springs) contact |= sp.in_contact && sp.force > 0;
      for (int b : m.beam_nonlinear_ids)
        for (double kr : sim.workspace().beam_kr[b]) softened |= kr < 0.99;
      for (size_t sl = 0; sl < sim.state().h.beams_nl.size(); ++sl) {
        const BeamNonlinearState& nl = sim.state().h.beams_nl[sl];
        hinges += nl.hinge[0][0] + nl.hinge[0][1] + nl.hinge[1][0] + nl.hinge[1][1];
        ruptures += sim.state().h.beams[sl].ruptured;
      }
    }
    // The runs exercise what the comparison is for.
    CHECK(contact);
    CHECK(softened);
    CHECK(c.a.scale > 10 * m.gravity);  // beams and contact load the masses
    CHECK(c.beam_g.scale > 0);
    WARN("seed " << seed << ": largest relative difference " << c.Worst() << " (p " << c.p.value()
                 << ", a " << c.a.value() << ", dw " << c.dw.value() << ", beam g "
                 << c.beam_g.value() << ", springs " << c.spring_force.value() << ")");
    CHECK(c.Worst() < kTol);
  }
  // Hinges formed and beams ruptured somewhere in the six runs.
  INFO("hinge-steps " << hinges << ", ruptured beam-steps " << ruptures);
  CHECK(hinges > 0);
  CHECK(ruptures > 0);
}

TEST_CASE("the reference step says what it does not cover", "[reference]") {
  ModelSpec s = RandomModel(1);
  std::string why;
  CHECK(reference::Covers(Compile(s), &why));
  s.run.integrator = "verlet";
  CHECK_FALSE(reference::Covers(Compile(s), &why));
  CHECK(why == "the verlet integrator");
}
