// Simulation::Step() never allocates (STYLE.md: "Workspace: sized once;
// Step() never allocates"). This file replaces the global operator new and
// delete for the whole engine_tests binary: every variant forwards to
// malloc / posix_memalign / free, and allocations are counted only while
// g_counting is on, i.e. only around the steps below. Eigen's own aligned
// allocations bypass operator new, but the step uses fixed-size Eigen types
// only (no Dynamic matrices in engine/), so operator new sees everything the
// step could allocate: std::vector growth, std::string, std::function, ...
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "engine/beam.h"
#include "engine/compile.h"
#include "engine/simulation.h"
#include "engine/spec.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* Allocate(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}

void* AllocateAligned(std::size_t size, std::align_val_t align) noexcept {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  std::size_t a = static_cast<std::size_t>(align);
  if (a < sizeof(void*)) a = sizeof(void*);
  void* p = nullptr;
  if (posix_memalign(&p, a, size == 0 ? 1 : size) != 0) return nullptr;
  return p;
}

}  // namespace

// --- replaceable global allocation functions ([new.delete]) --------------
// GCC 12 warns that free() does not match operator new; here it does, since
// every operator new above comes from malloc or posix_memalign.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = AllocateAligned(size, align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  if (void* p = AllocateAligned(size, align)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace openkrash {
namespace {

// Counts the allocations made while `body` runs.
template <typename F>
long CountAllocations(F&& body) {
  g_allocations.store(0);
  g_counting.store(true);
  body();
  g_counting.store(false);
  return g_allocations.load();
}

MassSpec Mass(const std::string& id, double m, Vec3Spec inertia, Vec3Spec p) {
  MassSpec s;
  s.id = id;
  s.mass = m;
  s.inertia = inertia;
  s.position.xyz = p;
  s.path = "/masses/" + id;
  s.position.path = s.path + "/position";
  return s;
}

SectionSpec Tube() {
  SectionSpec s;
  s.E = 7.1e10, s.G = 2.7e10, s.A = 4e-4, s.Iy = 2e-7, s.Iz = 2e-7, s.J = 4e-7;
  s.Asy = 2e-4, s.Asz = 2e-4;
  return s;
}

BeamSpec Beam(const std::string& id, const std::string& from, const std::string& to,
              const std::string& ends) {
  BeamSpec b;
  b.id = id;
  b.from = from;
  b.to = to;
  b.section = Tube();
  b.ends = ends;
  b.damping_ratio = 0.05;
  b.path = "/beams/" + id;
  return b;
}

// Three free masses in a triangle, a fixed rig and a prescribed sled, joined
// by beams of every end fixity and one direct-stiffness beam; two ground
// springs (a crush curve and a linear one) with sliding friction on soft
// soil; lift on one mass. The spring tips start on the ground (z = 0) and
// the frame moves forward and down, so both springs crush and slide within
// the steps below. (No initial.height or attitude: Compile moves and turns
// only the free masses, which would preload the beams to the rig and sled.)
ModelSpec SmallFrame(const std::string& integrator) {
  ModelSpec s;
  s.file = "<no_alloc_test>";
  s.name = "no-allocation frame";
  s.run.dt = 1e-5;
  s.run.t_end = 0.01;
  s.run.output_dt = 1e-4;
  s.run.integrator = integrator;
  s.initial.velocity = {3.0, 0.0, 4.0};
  s.ground.friction = 0.3;
  s.ground.stiffness = 5e7;

  s.masses.push_back(Mass("a", 50, {2, 3, 4}, {0, 0, -0.3}));
  s.masses.push_back(Mass("b", 30, {1, 1.5, 2}, {1, 0, -0.3}));
  s.masses.push_back(Mass("c", 20, {1, 1, 1}, {0.5, 0.2, -1.0}));
  s.masses.back().lift_factor = 0.5;
  MassSpec rig = Mass("rig", 100, {1, 1, 1}, {0.5, 0, -2.8});
  rig.fixed = true;
  s.masses.push_back(rig);
  MassSpec sled = Mass("sled", 40, {1, 1, 1}, {2, 0, -0.6});
  sled.velocity = Vec3Spec{3.0, 0.0, 4.0};  // moves with the frame
  PrescribedSpec acc;
  acc.quantity = "acceleration";
  acc.axis = "x";
  acc.frame = "ground";
  acc.table.points = {{0, 0}, {0.001, -50}, {0.01, 0}};
  acc.path = "/masses/sled/prescribed/acceleration";
  acc.table.path = acc.path + "/table";
  sled.prescribed.push_back(acc);
  s.masses.push_back(sled);

  NodeSpec n;
  n.id = "a_fwd";
  n.mass = "a";
  n.offset = {0.1, 0, 0};
  n.path = "/nodes/0";
  s.nodes.push_back(n);

  s.beams.push_back(Beam("ab", "a_fwd", "b", "fixed-fixed"));
  s.beams.push_back(Beam("bc", "b", "c", "pinned-pinned"));
  s.beams.push_back(Beam("ca", "c", "a", "fixed-pinned"));
  s.beams.push_back(Beam("b_sled", "b", "sled", "pinned-fixed"));
  BeamSpec tether;
  tether.id = "tether";
  tether.from = "c";
  tether.to = "rig";
  tether.stiffness = StiffnessSpec{1e5, 1e3, 1e3, 10, 10, 10, "/beams/tether/stiffness"};
  tether.path = "/beams/tether";
  s.beams.push_back(tether);

  CurveSpec pad;
  pad.id = "pad";
  pad.type = "load_deflection";
  pad.points = {{0, 0}, {0.01, 2e4}, {0.2, 2.5e4}};
  pad.path = "/curves/pad";
  s.curves.push_back(pad);

  SpringSpec belly;
  belly.id = "belly";
  belly.at = "a";
  belly.length = 0.3;
  belly.crush = "pad";
  belly.damping = 200;
  belly.friction = 0.4;
  belly.path = "/springs/0";
  s.springs.push_back(belly);
  SpringSpec skid;
  skid.id = "skid";
  skid.at = "b";
  skid.direction = "z";
  skid.length = 0.3;
  skid.stiffness = 1e6;
  skid.friction = 0.3;
  skid.static_friction = 0.5;
  skid.path = "/springs/1";
  s.springs.push_back(skid);
  return s;
}

// The frame on rigid ground (a strut on soft ground is refused) with an
// oleo strut and tire (metering pin, seal friction) under mass c and an
// aerodynamic surface shared by a and b.
ModelSpec GearAeroFrame(const std::string& integrator) {
  ModelSpec s = SmallFrame(integrator);
  s.ground.stiffness.reset();
  SpringSpec gear;
  gear.id = "gear";
  gear.at = "c";
  gear.length = 1.0;
  gear.type = "oleo";
  gear.friction = 0.3;
  gear.path = "/springs/2";
  OleoSpec o;
  o.piston_area = 0.002, o.p0 = 1.2e6, o.v0 = 0.0008, o.stroke = 0.2, o.seal_friction = 100;
  o.has_orifice = true, o.cd = 0.7, o.orifice_path = "/springs/2/orifice";
  o.metering_pin = TablePoints{{0, 2e-4}, {0.1, 1.5e-4}, {0.2, 1e-4}};
  o.has_tire = true, o.tire_stiffness = 2e5, o.tire_path = "/springs/2/tire";
  gear.oleo = o;
  s.springs.push_back(gear);
  AeroSpec a;
  a.at = {{"a", 0.6}, {"b", 0.4}};
  a.reference_area = 2, a.reference_chord = 0.5;
  a.CL0 = 0.3, a.CL_alpha = 5, a.CD0 = 0.05, a.CD_alpha2 = 0.5, a.Cm0 = 0.01, a.Cm_alpha = -0.5, a.Cm_q = -5;
  a.path = "/aero";
  s.aero.push_back(a);
  return s;
}

// Steps `sim` as RunSimulation does (step, energy check at output steps)
// `steps` times; REQUIREs that every step succeeded and returns the number
// of allocations made meanwhile.
long StepsWithoutAllocating(const Model& model, Simulation* sim, int steps) {
  bool ok = true;
  const long n = CountAllocations([&] {
    for (int k = 1; k <= steps && ok; ++k) {
      ok = sim->Step();
      if (ok && k % model.output_every == 0) ok = sim->CheckEnergy();
    }
  });
  REQUIRE(ok);
  return n;
}

TEST_CASE("Simulation::Step() never allocates with an oleo strut, a tire and aerodynamics", "[alloc][gear][aero]") {
  for (const char* integrator : {"krash", "verlet"}) {
    INFO("integrator " << integrator);
    const Model model = Compile(GearAeroFrame(integrator));
    Simulation sim(model);
    CHECK(StepsWithoutAllocating(model, &sim, 400) == 0);
    // The strut stroked with its tire, and the aerodynamic loads did work.
    const SpringState& g = sim.state().h.springs[2];
    CHECK(g.gear.max_stroke > 0);
    CHECK(g.gear.tire_work > 0);
    CHECK(g.gear.orifice_work > 0);
    CHECK(sim.state().work_external != 0);
  }
}

TEST_CASE("the allocation counter sees an explicit operator new", "[alloc]") {
  const long n = CountAllocations([] {
    void* p = ::operator new(24);
    ::operator delete(p);
  });
  CHECK(n == 1);
}

TEST_CASE("Simulation::Step() never allocates, with either integrator", "[alloc]") {
  for (const char* integrator : {"krash", "verlet"}) {
    INFO("integrator " << integrator);
    const Model model = Compile(SmallFrame(integrator));
    REQUIRE(model.dt < model.dt_stable);
    Simulation sim(model);
    CHECK(StepsWithoutAllocating(model, &sim, 400) == 0);
    // The contact paths really ran: both springs crushed and slid.
    for (int k = 0; k < model.nspring; ++k) {
      const SpringState& sp = sim.state().h.springs[k];
      INFO("spring " << model.spring_id[k]);
      CHECK(sp.crush_work > 0);
      CHECK(sp.friction_work > 0);
    }
    CHECK(GetBeamHistory(model, sim.state().h, 0).strain_work != 0);
  }
}

}  // namespace
}  // namespace openkrash
