// Nonlinear beams: KR hysteresis (Figure 6), coupled pairs, plastic hinges
// (Figure 3), rupture and stresses. Most tests drive one beam kinematically:
// the end masses are placed by the test and the beam kernel evaluated, as a
// test machine would drive a specimen.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "engine/beam.h"
#include "engine/energy.h"
#include "engine/materials.h"
#include "test_models.h"

using namespace openkrash;
using namespace openkrash::test;

namespace {

// A beam from a root at the origin to a tip at (L, 0, 0), driven by
// placing the tip and evaluating the beam with committed histories.
struct Rig {
  Model m;
  State st;
  Workspace ws;
  explicit Rig(const ModelSpec& s) : m(Compile(s)), st(MakeInitialState(m)), ws(MakeWorkspace(m)) {
    Place(m.init_p[1], Quat::Identity());
  }
  void Place(const Vec3& p, const Quat& q) {
    st.y.p_W[1] = p;
    st.y.q_WB[1] = q;
    for (int i = 0; i < m.nmass; ++i) {
      ws.SetR(i, st.y.q_WB[i].toRotationMatrix());
      ws.w_W[i].setZero();
      ws.force_W[i].setZero();
      ws.torque_W[i].setZero();
    }
    ComputeBeamForces(m, st.y, st.h, 1e-4, ws.h_trial, ws);
    std::swap(st.h, ws.h_trial);
  }
  BeamState beam(int b = 0) const { return GetBeamHistory(m, st.h, b); }
  const BeamNonlinearState& nl(int b = 0) const { return st.h.beams_nl[m.beam_nl_slot[b]]; }
};

ModelSpec OneBeam(const std::string& curve_type, std::map<std::string, double> params,
                  const std::string& dir) {
  ModelSpec s = Spec(0.01, 1e-4);
  MassSpec root = Mass("root", 1, {0, 0, 0});
  root.fixed = true;
  MassSpec tip = Mass("tip", 1, {1, 0, 0});
  tip.fixed = true;
  s.masses = {root, tip};
  CurveSpec c;
  c.id = "c";
  c.type = curve_type;
  c.params = params;
  c.path = "/curves/c";
  s.curves.push_back(c);
  BeamSpec b = Beam("b", "root", "tip");
  if (!dir.empty()) b.kr[dir] = "c";
  s.beams.push_back(b);
  return s;
}

}  // namespace

TEST_CASE("an elastic-perfectly-plastic beam retraces Figure 6 under cyclic axial deflection",
          "[nonlinear]") {
  const double k = 7.1e6, Fy = 1e4, dy = Fy / k, D = 3 * dy;
  Rig r(OneBeam("elastic_plastic", {{"k", k}, {"Fy", Fy}}, "x"));
  auto N = [&] { return r.beam().g[0]; };
  auto go = [&](double d, int steps) {
    const double d0 = r.beam().q[0];
    for (int i = 1; i <= steps; ++i) r.Place(Vec3(1 + d0 + (d - d0) * i / steps, 0, 0), Quat::Identity());
  };
  go(D, 300);
  CHECK(N() == Approx(Fy).epsilon(1e-9));                    // B: on the plateau
  go(D - dy, 50);
  CHECK(N() == Approx(0).margin(1e-6 * Fy));                 // elastic unloading to zero
  CHECK(r.ws.beam_perm_set[0][0] == Approx(D - dy).epsilon(1e-9));
  go(D - 2 * dy, 50);
  CHECK(N() == Approx(-Fy).epsilon(1e-9));                   // E: load -F_B
  go(D - 2 * dy + 0.5 * dy, 50);                             // reload from between E and B ...
  CHECK(N() == Approx(-0.5 * Fy).epsilon(1e-9));             //   ... along the elastic line
  go(D, 50);
  CHECK(N() == Approx(Fy).epsilon(1e-9));                    // back at B
  // A full cycle between ±D absorbs the loop area 4 Fy (D - dy).
  const double w0 = r.beam().strain_work;
  go(-D, 600);
  CHECK(N() == Approx(-Fy).epsilon(1e-9));
  go(D, 600);
  CHECK(r.beam().strain_work - w0 == Approx(4 * Fy * (D - dy)).epsilon(1e-6));
}

TEST_CASE("random cyclic deflections never give negative strain energy", "[nonlinear]") {
  const double k = 7.1e6;
  for (const char* type : {"elastic_plastic", "bilinear", "softening"}) {
    std::map<std::string, double> p{{"k", k}, {"Fy", 1e4}};
    if (std::string(type) == "bilinear") p["k2"] = 1e5;
    if (std::string(type) == "softening") p["d_soft"] = 0.01, p["F_res"] = 3e3;
    Rig r(OneBeam(type, p, "x"));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    double worst = 1e300;
    for (int leg = 0; leg < 60; ++leg) {
      const double target = u(rng), d0 = r.beam().q[0];
      for (int i = 1; i <= 40; ++i) {
        r.Place(Vec3(1 + d0 + (target - d0) * i / 40, 0, 0), Quat::Identity());
        const double N = r.beam().g[0];
        // Work done on the beam covers at least the recoverable N²/2k.
        worst = std::min(worst, r.beam().strain_work - N * N / (2 * k));
      }
    }
    INFO(type);
    CHECK(worst > -1e-6);
  }
}

TEST_CASE("the first direction of a coupled pair to go nonlinear governs both", "[nonlinear]") {
  // Lateral z is weak (yields first); θy has a strong curve that never
  // yields. Once z governs, the θy direction's KR equals z's.
  ModelSpec s = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "");
  s.curves.clear();
  CurveSpec cz{"cz", "elastic_plastic", {}, {{"k", 3 * 7.1e10 * 1e-8}, {"Fy", 20}}, "", "", "/curves/cz"};
  CurveSpec cr{"cr", "elastic_plastic", {}, {{"k", 7.1e10 * 1e-8}, {"Fy", 1e9}}, "", "", "/curves/cr"};
  s.curves = {cz, cr};
  s.beams[0].kr = {{"z", "cz"}, {"ry", "cr"}};
  Rig r(s);
  // Guided lateral motion (tip rotation held): z yields at δz = Fy / kz.
  double F_yield = 0;
  for (int i = 1; i <= 400; ++i) {
    r.Place(Vec3(1, 0, 0.02 * i / 400), Quat::Identity());
    const BeamState& b = r.beam();
    if (F_yield == 0 && r.nl().governor[0] >= 0) F_yield = (b.g[2] + b.g[5]) / 1.0;
  }
  const BeamState& b = r.beam();
  CHECK(r.nl().governor[0] == 2);                     // z governs the (z, θy) pair
  CHECK(r.nl().governor[1] == -1);                    // (y, θz) untouched
  CHECK(r.ws.beam_kr[0][4] == r.ws.beam_kr[0][2]);
  CHECK(r.ws.beam_kr[0][2] < 1e-9);              // on the plateau: KR = 0
  CHECK_FALSE(HystIsNonlinear(r.nl().hyst[4]));       // θy's own curve never yielded
  // KR = 0 scales the whole block: the lateral load holds its yield value
  // (4 Fy here: a guided beam is 4x stiffer than the cantilever the curve's
  // elastic slope describes, which is how KRASH reads KR).
  const double Fz = (b.g[2] + b.g[5]) / 1.0;
  CHECK(Fz == Approx(F_yield).epsilon(2e-2));
  CHECK(std::abs(Fz) == Approx(4 * 20).epsilon(3e-2));
}

TEST_CASE("a plastic hinge holds its moment and unloads elastically", "[nonlinear]") {
  ModelSpec s = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "");
  s.curves.clear();
  const double Mh = 50;
  HingeSpec h;
  h.end = "i";
  h.axis = "y";
  h.moment = Mh;
  h.path = "/beams/b/hinges/0";
  s.beams[0].hinges.push_back(h);
  Rig r(s);
  auto rot = [&](double a) { r.Place(Vec3(1, 0, 0), Quat(Eigen::AngleAxisd(a, Vec3::UnitY()))); };
  // Tip rotation θ: fixed-fixed gives M_i = 2EI/L θ (root), M_j = 4EI/L θ.
  const double EI = 7.1e10 * 1e-8;
  const double th_h = Mh / (2 * EI);
  double last = 0;
  for (int i = 1; i <= 300; ++i) {
    last = 3 * th_h * i / 300;
    rot(last);
  }
  const BeamState& b = r.beam();
  CHECK(r.nl().hinge[0][0]);
  CHECK(std::abs(b.g[2]) == Approx(Mh).epsilon(1e-12));
  // Unload a little: the hinge fixes again and the root moment falls along
  // the fixed-fixed elastic line, 2EI/L per radian.
  const double m_before = b.g[2];
  rot(last - 0.2 * th_h);
  CHECK_FALSE(r.nl().hinge[0][0]);
  CHECK(std::abs(r.beam().g[2]) == Approx(std::abs(m_before) - 2 * EI * 0.2 * th_h).epsilon(1e-6));
  CHECK(r.beam().strain_work > 0);
}

TEST_CASE("rupture by load interaction happens at the predicted load and is recorded",
          "[nonlinear]") {
  ModelSpec s = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "");
  s.curves.clear();
  RuptureSpec rs;
  rs.path = "/beams/b/rupture";
  RuptureSpec::Lic lic;
  lic.load1 = "Fx";
  lic.load2 = "My";
  lic.p1 = 5e3;
  lic.p2 = 100;
  lic.a = 1;
  lic.b = 2;
  lic.path = rs.path + "/lic";
  rs.lic.push_back(lic);
  s.beams[0].rupture = rs;
  Rig r(s);
  const double k = 7.1e6;
  double N_prev = 0;
  for (int i = 1; i <= 1000 && !r.beam().ruptured; ++i) {
    N_prev = r.beam().g[0];
    r.Place(Vec3(1 + 1e-3 * i / 1000, 0, 0), Quat::Identity());
  }
  REQUIRE(r.beam().ruptured);
  CHECK(r.beam().rupture_cause == kRuptureLic);
  // Ruptured on the first step whose load reached P1a (My = 0 here).
  CHECK(N_prev < 5e3);
  CHECK(N_prev + k * 1e-6 >= 5e3);
  r.Place(Vec3(1.002, 0, 0), Quat::Identity());
  CHECK(r.beam().g[0] == 0);
}

TEST_CASE("a two-path structure sheds load onto the surviving path when one ruptures",
          "[nonlinear]") {
  // Mass pulled by a constant force through two parallel bars; bar 1 (4x
  // stiffer) ruptures at a stretch below its share of the static load, so
  // the mass comes to rest at F / k2 on bar 2 alone.
  ModelSpec s = Spec(1.0, 2e-5, "krash", 0.0);
  MassSpec root = Mass("root", 1, {0, 0, 0});
  root.fixed = true;
  MassSpec tip = Mass("tip", 5.0, {1, 0, 0}, {0.1, 0.1, 0.1});
  PrescribedSpec f;
  f.quantity = "force";
  f.axis = "x";
  f.frame = "ground";
  f.table.points = {{0, 0}, {0.05, 2e3}, {10, 2e3}};
  tip.prescribed.push_back(f);
  s.masses = {root, tip};
  // Both paths join the same points, so the load stays on the axis.
  Section a, bsec;
  a.A = 4e-6;
  bsec.A = 1e-6;
  const double k1 = a.E * a.A, k2 = bsec.E * bsec.A;
  BeamSpec b1 = Beam("path1", "root", "tip", a, "fixed-fixed", 0.3);
  BeamSpec b2 = Beam("path2", "root", "tip", bsec, "fixed-fixed", 0.3);
  RuptureSpec rs;
  rs.limits["x"] = 0.5 * 2e3 / (k1 + k2);
  rs.path = "/beams/path1/rupture";
  b1.rupture = rs;
  s.beams = {b1, b2};
  const Model m = Compile(s);
  Simulation sim(m);
  RunSteps(sim, [](Simulation&) {});
  const BeamState p1 = GetBeamHistory(m, sim.state().h, 0);
  CHECK(p1.ruptured);
  CHECK(p1.rupture_cause == kRuptureDeflection + 0);
  CHECK(p1.ruptured_at > 0);
  CHECK(p1.ruptured_at < 0.05);
  const double stretch = sim.state().y.p_W[1].x() - 1.0;
  CHECK(stretch == Approx(2e3 / k2).epsilon(2e-2));
  CHECK(GetBeamHistory(m, sim.state().h, 1).g[0] == Approx(2e3).epsilon(2e-2));
  // The summary records it: count, time and cause per beam.
  const RunSummary r = RunSimulation(m, nullptr);
  CHECK(r.Metric("ruptures") == 1);
  CHECK(r.Metric("beams/path1/ruptured_at") == Approx(p1.ruptured_at));
  CHECK(r.Metric("first_rupture_t") == Approx(p1.ruptured_at));
  CHECK(std::isnan(r.Metric("beams/path2/ruptured_at")));
  bool cause_ok = false;
  for (const auto& t : r.entity_texts)
    if (t.name == "rupture_cause") cause_ok = t.values == std::vector<std::string>{"deflection x", ""};
  CHECK(cause_ok);
}

TEST_CASE("a beam section can name a bundled material and reports stress over yield",
          "[nonlinear]") {
  ModelSpec s = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "");
  s.curves.clear();
  s.beams[0].section->material = "Al-2024-T3";
  s.beams[0].section->E.reset();
  s.beams[0].section->G.reset();
  Rig r(s);
  CHECK(GetBeamConstants(r.m, 0).ka == Approx(FindMaterial("Al-2024-T3")->E * 1e-4));
  REQUIRE(r.m.beam_yield[0] > 2e8);
  r.Place(Vec3(1.001, 0, 0), Quat::Identity());
  const auto st = BeamStresses(r.m, 0, r.beam().g);
  CHECK(st[0] == Approx(r.beam().g[0] / 1e-4));
  CHECK(st[3] == Approx(std::abs(st[0]) / r.m.beam_yield[0]));
}

TEST_CASE("bad nonlinear-beam input is reported at its JSON path", "[nonlinear][compile]") {
  auto problems = [](const ModelSpec& s) {
    try {
      Compile(s);
    } catch (const InputError& e) {
      return InputError::Format("m.json", e.diagnostics());
    }
    return std::string();
  };
  ModelSpec s = OneBeam("kr", {}, "x");
  s.curves[0].points = {{0, 1}, {0.01, 0.5}, {0.005, 0.2}};
  CHECK(problems(s).find("m.json:/curves/c/points/2/0: ") != std::string::npos);
  s.curves[0].points = {{0, 1}, {0.01, -0.5}};
  CHECK(problems(s).find("m.json:/curves/c/points/1/1: ") != std::string::npos);
  ModelSpec u = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "x");
  u.beams[0].kr["x"] = "missing";
  CHECK(problems(u).find("m.json:/beams/b/kr/x: unknown curve \"missing\"") != std::string::npos);
  u.beams[0].kr.clear();
  u.beams[0].section->material = "unobtainium";
  CHECK(problems(u).find("m.json:/beams/b/section/material: unknown material") != std::string::npos);
  ModelSpec h = OneBeam("elastic_plastic", {{"k", 1.0}, {"Fy", 1.0}}, "");
  HingeSpec hs;
  hs.end = "j";
  hs.axis = "z";
  hs.moment = -5;
  hs.path = "/beams/b/hinges/0";
  h.beams[0].hinges.push_back(hs);
  CHECK(problems(h).find("m.json:/beams/b/hinges/0/moment: hinge moment must be > 0") != std::string::npos);
}
