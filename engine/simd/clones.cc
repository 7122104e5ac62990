// The one file with instruction-set code: every lane pass (kernels.h)
// compiled for each instruction set as a target clone, and the tables of
// them. The passes themselves are written once, over a lane type, in the
// physics headers (engine/*_lanes.h); here they are only instantiated.
//
// Why target attributes on wrappers, not -mavx2 on a file: the passes are
// always_inline, so each wrapper gets its own copy compiled for its target;
// any out-of-line helper stays baseline code, so no AVX instruction can
// leak into an inline function the linker might pick for a CPU without it.
//
// Every Isa runs the same IEEE operations per lane (lanes.h: no FMA,
// -ffp-contract=off), so every table gives the same numbers
// (tests/engine/beam_batching_test.cc, krash_lanes_test.cc,
// tests/scheduler/run_writer_test.cc).
#include "engine/simd/kernels.h"

#include "engine/beam_lanes.h"
#include "engine/krash_lanes.h"
#include "engine/newton_euler_lanes.h"
#include "engine/nonlinear_beam_lanes.h"
#include "engine/readings_lanes.h"
#include "engine/simd/lanes.h"

// D4 never crosses a call boundary: the wrappers take and pass references
// to plain data (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"
// A kernel added to the table but not here is an error, not a null pointer.
#pragma GCC diagnostic error "-Wmissing-field-initializers"

namespace openkrash::simd {
namespace {

using lanes::D4;

// One set of wrappers per instruction set: T is the lane type, kT whether
// per-mass arrays move by AVX-512VL transposes (mass_lanes.h).
#define OPENKRASH_CLONES(SUFFIX, TARGET, BEAM_TARGET, T, kT)                                      \
  TARGET void Rotations##SUFFIX(const Model& m, const BodyStates& y, Workspace& ws) {              \
    newton_euler_lanes::RotationsPass<T, kT>(m, y, ws);                                            \
  }                                                                                                \
  TARGET void NewtonEuler##SUFFIX(const Model& m, const BodyStates& y, BodyRates& f,               \
                                  const Workspace& ws) {                                           \
    newton_euler_lanes::NewtonEulerPass<T, kT>(m, y, f, ws);                                       \
  }                                                                                                \
  BEAM_TARGET void LinearBeams##SUFFIX(const Model& m, const BodyStates& y, const Histories& base, \
                                       double dt, Histories& next, Workspace& ws, bool commit) {   \
    beam_lanes::LinearBeamsPass<T>(m, y, base, dt, next, ws, commit);                              \
  }                                                                                                \
  BEAM_TARGET void NonlinearBeams##SUFFIX(const Model& m, const BodyStates& y,                     \
                                          const Histories& base, double dt, Histories& next,       \
                                          Workspace& ws) {                                         \
    beam_lanes::NonlinearBeamsPass<T>(m, y, base, dt, next, ws);                                   \
  }                                                                                                \
  TARGET void KrashPredict##SUFFIX(const Model& m, State& s, Workspace& ws) {                      \
    krash_lanes::KrashPass<T, true, kT>(m, s, ws);                                                 \
  }                                                                                                \
  TARGET void KrashCorrect##SUFFIX(const Model& m, State& s, Workspace& ws) {                      \
    krash_lanes::KrashPass<T, false, kT>(m, s, ws);                                                \
  }                                                                                                \
  TARGET void Readings##SUFFIX(const Model& m, const State& s, const Workspace& ws, double decay,   \
                               double ramp, Monitors& mon) {                                       \
    readings_lanes::ReadingsPass<T, kT>(m, s, ws, decay, ramp, mon);                               \
  }                                                                                                \
  constexpr Kernels k##SUFFIX{Isa::k##SUFFIX,         Rotations##SUFFIX,    NewtonEuler##SUFFIX,    \
                              LinearBeams##SUFFIX,    NonlinearBeams##SUFFIX, KrashPredict##SUFFIX, \
                              KrashCorrect##SUFFIX,                                               \
                              Readings##SUFFIX};

#define OPENKRASH_NO_TARGET
// One item at a time: every pass with T = double (tests, OPENKRASH_CPU=scalar).
OPENKRASH_CLONES(Scalar, OPENKRASH_NO_TARGET, OPENKRASH_NO_TARGET, double, false)
// Four lanes as two SSE2 halves: the baseline x86-64 code.
OPENKRASH_CLONES(Sse2, OPENKRASH_NO_TARGET, OPENKRASH_NO_TARGET, D4, false)
// Four lanes in one AVX2 register.
OPENKRASH_CLONES(Avx2, __attribute__((target("avx2"))), __attribute__((target("avx2"))), D4, false)
// The same code with AVX-512VL's 32 vector registers (fewer spills in the
// beam kernel) and its transposes for the per-mass arrays; still D4 lanes,
// so still the same numbers.
OPENKRASH_CLONES(Avx512, __attribute__((target("avx512f,avx512vl"))),
                 __attribute__((target("avx2,avx512f,avx512vl"))), D4, true)

#undef OPENKRASH_CLONES
#undef OPENKRASH_NO_TARGET

}  // namespace

const Kernels& KernelsFor(Isa isa) {
  switch (isa) {
    case Isa::kScalar: return kScalar;
    case Isa::kSse2: return kSse2;
    case Isa::kAvx2: return kAvx2;
    case Isa::kAvx512: return kAvx512;
  }
  return kSse2;
}

const Kernels& DefaultKernels() {
  static const Kernels& k = KernelsFor(DetectIsa());
  return k;
}

}  // namespace openkrash::simd
