// Subnormal numbers are flushed to zero inside a step (engine/fp_env.h),
// and the caller's floating-point control register is left as it was.
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>

#include "engine/fp_env.h"
#include "test_models.h"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

using namespace openkrash;
using namespace openkrash::test;

TEST_CASE("a step treats subnormal values as zero and restores the caller's FP control",
          "[integrator][fp]") {
#if !defined(__SSE2__)
  WARN("no SSE control register on this CPU: nothing to check");
#else
  // One free mass at the origin moving at 1e-304 m/s: each step moves it
  // by 1e-304 * 1e-5 = 1e-309 m, below DBL_MIN (2.2e-308): subnormal.
  for (const char* integrator : {"krash", "verlet"}) {
    INFO(integrator);
    ModelSpec s = Spec(1e-4, 1e-5, integrator, 0.0);
    s.masses.push_back(Mass("m", 1, {0, 0, 0}));
    s.initial.velocity = {1e-304, 0, 0};
    const Model m = Compile(s);
    Simulation sim(m);
    REQUIRE(sim.state().y.v_W[0].x() == 1e-304);
    const unsigned before = _mm_getcsr();
    REQUIRE((before & 0x8040u) == 0);  // the test runner's default: IEEE subnormals
    for (int k = 0; k < 3; ++k) REQUIRE(sim.Step());
    CHECK(_mm_getcsr() == before);
    // Outside a step the same product is subnormal ...
    volatile double v = 1e-304, dt = 1e-5;
    CHECK(std::fpclassify(v * dt) == FP_SUBNORMAL);
    // ... inside, it was zero: the mass has not moved, its speed is kept.
    CHECK(sim.state().y.p_W[0].x() == 0.0);
    CHECK(sim.state().y.v_W[0].x() == 1e-304);
  }
  // The guard itself: set inside, restored after.
  const unsigned before = _mm_getcsr();
  {
    const FlushDenormals ftz;
    CHECK((_mm_getcsr() & 0x8040u) == 0x8040u);
    volatile double tiny = DBL_MIN;
    CHECK(tiny * 0.5 == 0.0);
  }
  CHECK(_mm_getcsr() == before);
#endif
}
