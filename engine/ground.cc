// Ground contact (docs/ground-contact.md).
//
// A spring hangs from a point on a mass and reaches `length` along its push
// direction d (a body axis, or the ground normal n). Its tip penetrates the
// ground plane n·x = 0 by pen = n·tip; the crush along the spring axis is
// δ = pen / (n·d), so a tilted spring crushes along its own axis while its
// tip stays on the surface. The axial load comes from the crush curve with
// elastic unloading and permanent crush (crush.h); soft soil, when given,
// is a second crush element in series whose deflection is found by
// bisection so both carry the same load. Damping acts while in contact and
// the ground never pulls: F = max(0, F_crush + c δ̇).
//
// Friction: an elastic-Coulomb element in the ground plane, a Kelvin element
// (stick spring k in parallel with a damper c) in series with a Coulomb
// slider, integrated by a return map like rate-independent plasticity:
//   s    elastic stretch of the stick spring (State), u the slip velocity of
//        the body's material point at the contact over the step h (the mean
//        of its values at the step's two ends, so that the work booked,
//        -f·u h, is the body's to second order in h);
//   T  = -k (s0 + u h) - c u          trial force, all the slip elastic;
//   |T| <= μ_s N:  stick, f = T, s1 = s0 + u h;
//   else        :  slide, f = μ_k N T/|T|, and the Kelvin element carries f:
//                  f = -k s1 - c (s1 - s0)/h  ->  s1 = (c s0 - h f)/(k h + c).
// The slider's slip is then Δp = u h - (s1 - s0) = (f - T) h/(k h + c),
// opposite to f, so the work it takes, -f·Δp = μ_k N (|T| - μ_k N) h/(k h + c),
// is never negative: that, and only that, is FE. With the body's work
// -f·u h split as ½k(|s1|² - |s0|²) (stored, in CE) + (k/2 + c/h)|s1 - s0|²
// (the damper and the step's own dissipation, in DE) + FE, the three add up
// exactly, DE and FE never fall, and nothing in the contact makes energy.
// The direction of f comes from the trial force, which at first contact
// (s0 = 0) is the slip velocity's: never from a zero stretch. When the slip
// reverses, |T| falls below the cap and the contact sticks: the sliding
// force never keeps an old direction and pushes the body. A block below its
// friction angle holds (s stays put), above it slides at g (sin β - μ cos β),
// and one sliding on level ground stops in v²/(2 μ g) within μ N / k.
// The slip velocity is that of the body point at the contact, so a body that
// rolls (u = 0) does not slip: a sliding body spun up by friction ends up
// rolling at v0 m r² / (I + m r²).
#include "engine/ground.h"

#include <cmath>

namespace openkrash {
namespace {

// Axial load of crush + soil in series at total deflection dt along the
// axis. Advances both states from their bases.
double SeriesLoad(const Model& m, int s, const SpringState& base, SpringState& next, double dt) {
  const Curve& spring_curve = m.curves[m.spring_curve[s]];
  const double ku = m.spring_k_unload[s];
  next.crush = base.crush;
  if (m.ground_soil_curve < 0) return CrushUpdate(spring_curve, ku, next.crush, dt);
  const Curve& soil_curve = m.curves[m.ground_soil_curve];
  const double ks = m.ground_k_soil;
  if (dt <= 0) {
    next.soil = base.soil;
    CrushUpdate(soil_curve, ks, next.soil, dt);
    return CrushUpdate(spring_curve, ku, next.crush, dt);
  }
  // Bisection on the spring's share x of dt: F_spring(x) - F_soil(dt - x)
  // is non-decreasing in x; 60 halvings reach round-off.
  double lo = 0, hi = dt;
  CrushState c, so;
  for (int it = 0; it < 60; ++it) {
    const double x = 0.5 * (lo + hi);
    c = base.crush;
    so = base.soil;
    const double fc = CrushUpdate(spring_curve, ku, c, x);
    const double fs = CrushUpdate(soil_curve, ks, so, dt - x);
    if (fc > fs) hi = x;
    else lo = x;
  }
  const double x = 0.5 * (lo + hi);
  next.crush = base.crush;
  next.soil = base.soil;
  const double fc = CrushUpdate(spring_curve, ku, next.crush, x);
  const double fs = CrushUpdate(soil_curve, ks, next.soil, dt - x);
  return 0.5 * (fc + fs);
}

}  // namespace

double SpringContactEnergy(const Model& m, int s, const SpringState& st) {
  return st.crush_work + 0.5 * m.spring_k_stick[s] * st.stretch_W.squaredNorm();
}

Vec3 SpringAxisAtStart(const Model& m, int s) {
  if (m.spring_axis[s] < 0) return m.ground_normal;
  return m.init_q[m.spring_mass[s]] * m.spring_axis_B[s];
}

double SpringStiffnessBound(const Model& m, int s) {
  if (m.spring_gear[s] >= 0) return OleoStiffnessBound(m.gear[m.spring_gear[s]], m.curves);
  const Curve& c = m.curves[m.spring_curve[s]];
  double k = std::max(c.MaxSlopePositive(), m.spring_k_unload[s]);
  if (m.ground_soil_curve >= 0) {
    // In series the pair is never stiffer than the spring alone; the soil's
    // own stiffest slope bounds it too.
    const double ks = std::max(m.curves[m.ground_soil_curve].MaxSlopePositive(), m.ground_k_soil);
    k = k * ks / (k + ks);
  }
  return k;
}

void ComputeSpringForces(const Model& m, double /*t*/, const BodyStates& y,
                         const std::vector<SpringState>& base, double dt,
                         std::vector<SpringState>& next, Workspace& ws) {
  const Vec3& n = m.ground_normal;
  for (int s = 0; s < m.nspring; ++s) {
    const SpringState& s0 = base[s];
    SpringState& s1 = next[s];
    s1 = s0;
    const int mi = m.spring_mass[s];
    const Mat3 R = ws.R(mi);
    const Vec3 r = R * m.spring_r_B[s];
    const Vec3 attach = y.p_W[mi] + r;
    const Vec3 d = m.spring_axis[s] < 0 ? n : Vec3(R * m.spring_axis_B[s]);
    const Vec3 tip = attach + m.spring_length[s] * d;
    const double nd = n.dot(d);
    const double pen = n.dot(tip);
    // Crush along the axis; a spring lying almost flat cannot crush.
    const double delta = nd > 0.05 ? pen / nd : -1.0;
    const Vec3 v_att = y.v_W[mi] + ws.w_W[mi].cross(r);

    // Contact point: the deformed tip, on the surface. Its velocity as a
    // point of the body is what the contact loads do work against: the
    // crush rate is n·v_c / (n·d) (d/dt of pen/nd with the tip on the axis),
    // and friction opposes the sliding of this point, not of the attachment.
    const Vec3 x_c_in = tip - std::max(delta, 0.0) * d;
    const Vec3 v_c = v_att + ws.w_W[mi].cross(x_c_in - attach);
    const double rate = nd > 0.05 ? n.dot(v_c) / nd : 0.0;

    double f_ax = 0;
    bool contact = false;
    if (m.spring_gear[s] >= 0) {
      // Oleo strut and tire (gear.h): its load, stroke and energies.
      f_ax = UpdateOleoStrut(m.gear[m.spring_gear[s]], m.curves, delta, rate, dt, s0, s1);
      contact = f_ax > 0;
    } else {
      double f_el = SeriesLoad(m, s, s0, s1, delta);
      double f_damp = 0;
      contact = delta > 0 && (f_el > 0 || delta > s1.crush.d_perm);
      if (contact) {
        f_damp = m.spring_c[s] * rate;
        f_ax = std::max(0.0, f_el + f_damp);
        f_damp = f_ax - f_el;
      }
      // Energies: crush work (spring + soil) and damping, by the trapezoid.
      s1.crush_work = s0.crush_work +
                      0.5 * (s0.crush.f + s1.crush.f) * (s1.crush.d - s0.crush.d) +
                      0.5 * (s0.soil.f + s1.soil.f) * (s1.soil.d - s0.soil.d);
      const double p_damp = f_damp * rate;
      s1.damping_work = s0.damping_work + 0.5 * (s0.damping_power + p_damp) * dt;
      s1.damping_power = p_damp;
    }
    s1.force = f_ax;
    s1.crush_rate = rate;

    // Contact point: the deformed tip, on the surface.
    const Vec3 x_c = contact ? Vec3(tip - delta * d) : tip;
    // The tip is massless and the ground reacts along its normal only
    // (friction apart): a strut tilted by α carries f along its axis while
    // the ground pushes N = f / cos α along n. This keeps the applied load
    // conjugate to the crush rate n·v / (n·d), so CE books all its work.
    const double normal = contact ? f_ax / nd : 0.0;
    Vec3 F = -normal * n;

    // Friction in the ground plane (see the note at the top).
    Vec3 f_t = Vec3::Zero();
    const double kt = m.spring_k_stick[s];
    const Vec3 s_base = s0.in_contact ? s0.stretch_W : Vec3::Zero();
    Vec3 stretch = Vec3::Zero();
    const Vec3 slip = v_c - n.dot(v_c) * n;
    s1.slip_W = slip;
    if (contact && normal > 0 && (m.spring_mu_s[s] > 0 || m.spring_mu_k[s] > 0)) {
      const Vec3 u = 0.5 * (s0.slip_W + slip);
      const double ct = std::sqrt(kt * m.mass_m[mi]);  // ζ = 0.5 for the stick mode
      const double kh_c = kt * dt + ct;
      const Vec3 trial = -kt * (s_base + dt * u) - ct * u;
      const double tn = trial.norm();
      if (tn <= m.spring_mu_s[s] * normal) {
        f_t = trial;
        stretch = s_base + dt * u;
        s1.sticking = true;
      } else {
        const double cap = m.spring_mu_k[s] * normal;
        f_t = (cap / tn) * trial;
        stretch = kh_c > 0 ? Vec3((ct * s_base - dt * f_t) / kh_c) : Vec3(-f_t / kt);
        if (kh_c > 0) s1.friction_work += cap * (tn - cap) * dt / kh_c;
        s1.sticking = false;
      }
      // The Kelvin element's own dissipation over the step.
      const Vec3 ds = stretch - s_base;
      if (dt > 0) s1.damping_work += (0.5 * kt + ct / dt) * ds.squaredNorm();
      F += f_t;
    } else {
      s1.sticking = false;
      // Contact lost (or no normal load): the stick spring lets go through
      // the slider, which takes its stored energy.
      s1.friction_work += 0.5 * kt * s_base.squaredNorm();
    }
    s1.stretch_W = stretch;
    s1.in_contact = contact;
    s1.friction_W = f_t;

    ws.force_W[mi] += F;
    ws.torque_W[mi] += (x_c - y.p_W[mi]).cross(F);
  }
}

}  // namespace openkrash
