#include "engine/beam.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/beam_kernel.h"
#include "engine/beam_lanes.h"
#include "engine/nonlinear_beam.h"
#include "engine/nonlinear_beam_lanes.h"
#include "engine/simd/beam_block_io.h"
#include "engine/simd/kernels.h"
#include "engine/workspace.h"

namespace openkrash {
namespace {

// The condensed bending block k (CondenseBendingBlock for the beam's end
// fixity) with the ends that hold an active hinge released too. Releasing
// an end twice changes nothing, so this equals condensing the fixed-fixed
// block for the end fixity and the hinges at once, bit for bit.
inline std::array<double, 3> TangentBlock(const std::array<double, 3>& k, bool hinge_i,
                                          bool hinge_j) {
  if (!hinge_i && !hinge_j) return k;
  return CondenseBendingBlock(k, {hinge_i ? EndFixity::kPinned : EndFixity::kFixed,
                                  hinge_j ? EndFixity::kPinned : EndFixity::kFixed});
}

// The Figure-6 update of every direction with a curve, the coupled-block
// governors and the plastic hinges (see beam.h).
void NonlinearUpdate(const Model& m, int b, const beam_kernel::LinearInput<double>& kc,
                     const BeamVec& q0, const BeamNonlinearState& s0,
                     BeamNonlinearState& s1, const BeamVec& q,
                     const BeamVec& dq, double L, BeamVec& g, std::array<double, 2>& kr_block,
                     std::array<double, 3>& ky_out, std::array<double, 3>& kz_out,
                     Workspace& ws) {
  const auto& curve = m.beam_curve[b];
  const auto& kdir = m.beam_kdir[b];
  const std::array<double, 6> d1 = BeamDeflections(q, L);
  const std::array<double, 6> d0 = BeamDeflections(q0, L);
  auto& kr_out = ws.beam_kr[b];
  double secant[6];
  for (int d = 0; d < 6; ++d) {
    secant[d] = 1.0;
    kr_out[d] = 1.0;
    if (curve[d] < 0) continue;
    double kr_t = 1.0;
    const double f_old = s0.hyst[d].f;
    const double f_new = HystUpdate(m.curves[curve[d]], kdir[d], s1.hyst[d], d1[d], &kr_t,
                                    &ws.beam_curve_hint[b][d]);
    const double dd = d1[d] - d0[d];
    secant[d] = std::abs(dd) > 1e-300 ? (f_new - f_old) / (kdir[d] * dd) : kr_t;
    kr_out[d] = kr_t;
    ws.beam_perm_set[b][d] = HystPermanentSet(s1.hyst[d], kdir[d]);
    ws.beam_branch[b][d] = s1.hyst[d].mode;
  }

  // Axial and torsion follow their curves exactly.
  const double ka = kc.ka, kt = kc.kt;
  if (curve[0] >= 0) g[0] = s1.hyst[0].f;
  else g[0] += ka * dq[0];
  if (curve[3] >= 0) {
    g[4] = s1.hyst[3].f;
    g[1] = -g[4];
  } else {
    const double dtw = dq[4] - dq[1];
    g[1] -= kt * dtw;
    g[4] += kt * dtw;
  }

  // Bending blocks: 0 = about y on (θi_y, θj_y) = q[2], q[5], directions
  // z (lateral) and θy; 1 = about z on q[3], q[6], directions y and θz.
  static constexpr int kLat[2] = {2, 1}, kRot[2] = {4, 5}, kQi[2] = {2, 3}, kQj[2] = {5, 6};
  for (int blk = 0; blk < 2; ++blk) {
    const int lat = kLat[blk], rot = kRot[blk], qi = kQi[blk], qj = kQj[blk];
    // Governor: the first direction of the pair to go nonlinear.
    if (s1.governor[blk] < 0) {
      const bool nl_lat = curve[lat] >= 0 && HystIsNonlinear(s1.hyst[lat]);
      const bool nl_rot = curve[rot] >= 0 && HystIsNonlinear(s1.hyst[rot]);
      if (nl_lat && nl_rot) s1.governor[blk] = secant[lat] <= secant[rot] ? lat : rot;
      else if (nl_lat) s1.governor[blk] = lat;
      else if (nl_rot) s1.governor[blk] = rot;
    }
    const double kr = s1.governor[blk] >= 0 ? secant[s1.governor[blk]] : 1.0;
    kr_block[blk] = kr;
    if (s1.governor[blk] >= 0) kr_out[lat] = kr_out[rot] = kr;

    // The block condensed for the end fixity.
    const double* kk = blk == 0 ? kc.ky : kc.kz;
    const std::array<double, 3> kfix{kk[0], kk[1], kk[2]};
    const double dqi = dq[qi], dqj = dq[qj];
    bool hi = s1.hinge[0][blk], hj = s1.hinge[1][blk];
    // A hinge unloads (fixes again) when the fixed-coded increment at its
    // end would reduce the moment it holds.
    if (hi || hj) {
      if (hi && (kfix[0] * dqi + kfix[1] * dqj) * g[qi] < 0) hi = false;
      if (hj && (kfix[1] * dqi + kfix[2] * dqj) * g[qj] < 0) hj = false;
    }
    const auto kb = TangentBlock(kfix, hi, hj);
    g[qi] += kr * (kb[0] * dqi + kb[1] * dqj);
    g[qj] += kr * (kb[1] * dqi + kb[2] * dqj);
    // Hinge formation: the moment reached the hinge moment.
    const double mhi = m.beam_hinge[b][0][blk], mhj = m.beam_hinge[b][1][blk];
    if (mhi > 0 && std::abs(g[qi]) >= mhi) {
      g[qi] = std::copysign(mhi, g[qi]);
      hi = true;
    }
    if (mhj > 0 && std::abs(g[qj]) >= mhj) {
      g[qj] = std::copysign(mhj, g[qj]);
      hj = true;
    }
    s1.hinge[0][blk] = hi;
    s1.hinge[1][blk] = hj;
    (blk == 0 ? ky_out : kz_out) = TangentBlock(kfix, hi, hj);
  }
}

// Deflection limits, then interaction curves (P1/P1a)^a + (P2/P2a)^b >= 1
// on the loads at end j (moments: the larger end).
bool CheckRupture(const Model& m, int b, const BeamVec& q, const BeamVec& g, double L,
                  BeamState& s1) {
  const auto& lim = m.beam_rupture_limit[b];
  const auto& lics = m.beam_lic[b];
  bool any = false;
  for (double v : lim) any |= v > 0;
  if (!any && lics.empty()) return false;
  const std::array<double, 6> d = BeamDeflections(q, L);
  for (int k = 0; k < 6; ++k) {
    if (lim[k] > 0 && std::abs(d[k]) >= lim[k]) {
      s1.ruptured = true;
      s1.rupture_cause = kRuptureDeflection + k;
      return true;
    }
  }
  const double loads[6] = {g[0],
                           -(g[3] + g[6]) / L,
                           (g[2] + g[5]) / L,
                           g[4],
                           std::max(std::abs(g[2]), std::abs(g[5])),
                           std::max(std::abs(g[3]), std::abs(g[6]))};
  for (size_t k = 0; k < lics.size(); ++k) {
    const Model::Lic& l = lics[k];
    const double r = std::pow(std::abs(loads[l.load1]) / l.p1, l.a) +
                     std::pow(std::abs(loads[l.load2]) / l.p2, l.b);
    if (r >= 1.0) {
      s1.ruptured = true;
      s1.rupture_cause = kRuptureLic + static_cast<int>(k);
      return true;
    }
  }
  return false;
}

}  // namespace

// The per-lane pieces of the nonlinear pass (nonlinear_beam_lanes.h).
namespace nonlinear_beam {
namespace bk = beam_kernel;

bool CarryRuptured(const Model& m, int b, const Histories& base, Histories& next,
                   Workspace& ws) {
  const int slot = m.beam_nl_slot[b];
  if (!base.beams[slot].ruptured) return false;
  next.beams[slot] = base.beams[slot];
  next.beams_nl[slot] = base.beams_nl[slot];
  ws.beam_g_total[b] = BeamVec{};  // carries nothing; peaks stay
  return true;
}

bool UpdateLane(const Model& m, int b, const bk::LinearInput<double>& fixed, const BeamVec& q,
                double L, const Histories& base, Histories& next, Workspace& ws,
                bk::LinearInput<double>& li) {
  const int slot = m.beam_nl_slot[b];
  const BeamState& s0 = base.beams[slot];
  BeamState& s1 = next.beams[slot];
  const BeamNonlinearState& n0 = base.beams_nl[slot];
  BeamNonlinearState& n1 = next.beams_nl[slot];
  s1 = s0;
  n1 = n0;
  BeamVec dq;
  for (int k = 0; k < kBeamQ; ++k) dq[k] = q[k] - s0.q[k];
  BeamVec g = s0.g;
  std::array<double, 2> kr_block{1.0, 1.0};
  std::array<double, 3> ky, kz;
  NonlinearUpdate(m, b, fixed, s0.q, n0, n1, q, dq, L, g, kr_block, ky, kz, ws);
  // Rupture: deflection limits and load interaction curves.
  if (CheckRupture(m, b, q, g, L, s1)) {
    s1.ruptured_at = ws.time;
    s1.q = q;
    s1.g = BeamVec{};
    s1.damping_power = 0;
    ws.beam_g_total[b] = BeamVec{};
    ws.beam_length[b] = L;
    return false;
  }
  // Damping proportional to each block's stiffness, optionally scaled by
  // the blocks' KR (KRASH 85): a softened beam damps less. Axial and
  // torsion use the tangent KR of their own direction. The kernel then
  // does the rest with the tangent blocks and these coefficients.
  li.ka = fixed.ka;
  li.kt = fixed.kt;
  for (int k = 0; k < 3; ++k) li.ky[k] = ky[k], li.kz[k] = kz[k];
  const double* cd = fixed.cd;
  const bool dkr = m.beam_damp_kr[b];
  const auto& krd = ws.beam_kr[b];
  li.cd[0] = cd[0] * (dkr ? std::max(0.0, krd[0]) : 1.0);
  li.cd[1] = cd[1] * (dkr ? std::max(0.0, krd[3]) : 1.0);
  li.cd[2] = cd[2] * (dkr ? std::max(0.0, kr_block[0]) : 1.0);
  li.cd[3] = cd[3] * (dkr ? std::max(0.0, kr_block[1]) : 1.0);
  // The kernel's elastic increment is K Δq; the nonlinear g is already
  // known, so feed it as g0 with Δq = 0 (q0 = q), and book Δq's work here.
  for (int k = 0; k < kBeamQ; ++k) li.q0[k] = q[k], li.g0[k] = g[k];
  double dW = 0;
  for (int k = 0; k < kBeamQ; ++k) dW += 0.5 * (s0.g[k] + g[k]) * dq[k];
  s1.q = q;
  s1.g = g;
  s1.strain_work = s0.strain_work + dW;
  return true;
}

void BookLane(const Model& m, int b, const BeamVec& g, const BeamVec& gd, double L, double P,
              double dt, const Histories& base, Histories& next, Workspace& ws) {
  const int slot = m.beam_nl_slot[b];
  const BeamState& s0 = base.beams[slot];
  BeamState& s1 = next.beams[slot];
  s1.damping_work = s0.damping_work + 0.5 * (s0.damping_power + P) * dt;
  s1.damping_power = P;
  BeamVec& gt = ws.beam_g_total[b];
  for (int k = 0; k < kBeamQ; ++k) gt[k] = g[k] + gd[k];
  ws.beam_length[b] = L;
  beam_lanes::BookPeaks(gt.data(), s0.peak_axial, s0.peak_moment2, s1.peak_axial,
                        s1.peak_moment2);
}

void OneLane(const Model& m, int k, int l, const BodyStates& y, const Histories& base, double dt,
             Histories& next, Workspace& ws) {
  beam_lanes::NonlinearBlock<double>(m, k, l, 1, y, base, dt, next, ws);
}

}  // namespace nonlinear_beam

const char* DirectionName(int d) {
  static const char* kNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
  return d >= 0 && d < 6 ? kNames[d] : "?";
}

std::array<double, 4> BeamStresses(const Model& m, int b, const BeamVec& g) {
  const auto& s = m.beam_section[b];  // A, Iy, Iz, J, cy, cz
  if (s[0] <= 0) return {0, 0, 0, 0};
  const double sa = g[0] / s[0];
  auto fibre = [&](double My, double Mz) {
    double v = std::abs(sa);
    if (s[1] > 0) v += std::abs(My) * s[5] / s[1];
    if (s[2] > 0) v += std::abs(Mz) * s[4] / s[2];
    return v;
  };
  const double fi = fibre(g[2], g[3]), fj = fibre(g[5], g[6]);
  return {sa, fi, fj, m.beam_yield[b] > 0 ? std::max(fi, fj) / m.beam_yield[b] : 0.0};
}

std::array<double, 6> BeamDeflections(const BeamVec& q, double L) {
  return {q[0], -L * q[3], L * q[2], q[4] - q[1], q[5] - q[2], q[6] - q[3]};
}

void BeamStiffnessMatrix(const Model& m, int b, double* K) {
  for (int i = 0; i < 49; ++i) K[i] = 0;
  auto at = [&](int r, int c) -> double& { return K[r * 7 + c]; };
  const BeamConstants bc = GetBeamConstants(m, b);
  at(0, 0) = bc.ka;
  const double kt = bc.kt;
  at(1, 1) = kt, at(1, 4) = -kt, at(4, 1) = -kt, at(4, 4) = kt;
  const auto& ky = bc.ky;
  const auto& kz = bc.kz;
  at(2, 2) = ky[0], at(2, 5) = ky[1], at(5, 2) = ky[1], at(5, 5) = ky[2];
  at(3, 3) = kz[0], at(3, 6) = kz[1], at(6, 3) = kz[1], at(6, 6) = kz[2];
}

double BeamLinearEnergy(const Model& m, int b, const BeamVec& q) {
  double K[49];
  BeamStiffnessMatrix(m, b, K);
  double e = 0;
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) e += 0.5 * q[r] * K[r * 7 + c] * q[c];
  return e;
}

void ComputeBeamForces(const Model& m, const BodyStates& y, const Histories& base, double dt,
                       Histories& next, Workspace& ws, Evaluation eval) {
  // The linear beams four at a time, with the instruction set of the
  // workspace's kernel table (simd/kernels.h); the same numbers every way.
  ws.kernels->linear_beams(m, y, base, dt, next, ws, eval == Evaluation::kCommit);
  ComputeNonlinearBeamForces(m, y, base, dt, next, ws);
}

void ComputeNonlinearBeamForces(const Model& m, const BodyStates& y, const Histories& base,
                                double dt, Histories& next, Workspace& ws) {
  // Four at a time through the lanes of the workspace's kernel table
  // (nonlinear_beam_lanes.h), their data-dependent update lane by lane.
  // A model without nonlinear beams skips the call (and the pass's large
  // stack frame) altogether.
  if (m.beam_nl_blocks.empty()) return;
  ws.kernels->nonlinear_beams(m, y, base, dt, next, ws);
}

BeamState GetBeamHistory(const Model& m, const Histories& h, int b) {
  if (m.beam_nl_slot[b] >= 0) return h.beams[m.beam_nl_slot[b]];
  const int k = m.beam_lane[b] / 4, l = m.beam_lane[b] % 4;
  const LinearBeamBlock& s = h.linear[k];
  BeamState r;
  for (int c = 0; c < kBeamQ; ++c) r.q[c] = s.q[c][l], r.g[c] = s.g[c][l];
  r.strain_work = s.strain_work[l];
  r.damping_work = s.damping_work[l];
  r.damping_power = s.damping_power[l];
  r.peak_axial = s.peak_axial[l];
  r.peak_moment2 = s.peak_moment2[l];
  return r;
}

void SetBeamHistory(const Model& m, Histories& h, int b, const BeamState& v) {
  if (m.beam_nl_slot[b] >= 0) {
    h.beams[m.beam_nl_slot[b]] = v;
    return;
  }
  const int k = m.beam_lane[b] / 4;
  LinearBeamBlock& s = h.linear[k];
  for (int l = 0; l < 4; ++l) {
    if (m.beam_blocks[k].beam[l] != b) continue;
    for (int c = 0; c < kBeamQ; ++c) s.q[c][l] = v.q[c], s.g[c][l] = v.g[c];
    s.strain_work[l] = v.strain_work;
    s.damping_work[l] = v.damping_work;
    s.damping_power[l] = v.damping_power;
    s.peak_axial[l] = v.peak_axial;
    s.peak_moment2[l] = v.peak_moment2;
  }
}

void ResetHistories(const Model& m, Histories& h) {
  h.linear.assign(m.beam_blocks.size(), LinearBeamBlock{});
  h.beams.assign(m.beam_nonlinear_ids.size(), BeamState{});
  h.beams_nl.assign(m.beam_nonlinear_ids.size(), BeamNonlinearState{});
  h.springs.assign(m.nspring, SpringState{});
}

std::array<double, 3> CondenseBendingBlock(const std::array<double, 3>& k,
                                           const std::array<EndFixity, 2>& ends) {
  // A pinned end carries no moment, so its row and column vanish and the
  // other end sees a - b²/c (or c - b²/a). A block without stiffness at the
  // released end (c = 0, so b = 0: the block is positive semi-definite) has
  // nothing to condense.
  const bool pi = ends[0] == EndFixity::kPinned;
  const bool pj = ends[1] == EndFixity::kPinned;
  if (pi && pj) return {0, 0, 0};
  if (pj) return {k[2] > 0 ? k[0] - k[1] * k[1] / k[2] : k[0], 0, 0};
  if (pi) return {0, 0, k[0] > 0 ? k[2] - k[1] * k[1] / k[0] : k[2]};
  return k;
}

namespace {

// Beam b's constants into lane l of blk.
void PutConstants(const BeamConstants& bc, int l, Model::BeamBlock& blk) {
  auto& c = blk.c;
  for (int k = 0; k < 3; ++k) c[kBlockRi + k][l] = bc.r_i[k], c[kBlockRj + k][l] = bc.r_j[k];
  const Quat& qi = bc.q_iE0;
  const Quat& qj = bc.q_jE0;
  c[kBlockQi][l] = qi.w(), c[kBlockQi + 1][l] = qi.x(), c[kBlockQi + 2][l] = qi.y(), c[kBlockQi + 3][l] = qi.z();
  c[kBlockQj][l] = qj.w(), c[kBlockQj + 1][l] = qj.x(), c[kBlockQj + 2][l] = qj.y(), c[kBlockQj + 3][l] = qj.z();
  c[kBlockL0][l] = bc.L0;
  c[kBlockKa][l] = bc.ka;
  c[kBlockKt][l] = bc.kt;
  for (int k = 0; k < 3; ++k) c[kBlockKy + k][l] = bc.ky[k], c[kBlockKz + k][l] = bc.kz[k];
  for (int k = 0; k < 4; ++k) c[kBlockCd + k][l] = bc.cd[k];
}

// `ids` in blocks of four (a last partial block repeats its last beam);
// lane[b] = 4 block + lane.
std::vector<Model::BeamBlock> Blocks(const std::vector<int>& ids,
                                     const std::vector<BeamConstants>& constants,
                                     std::vector<int>& lane) {
  std::vector<Model::BeamBlock> blocks;
  for (size_t first = 0; first < ids.size(); first += 4) {
    Model::BeamBlock blk;
    blk.n = static_cast<int>(std::min<size_t>(4, ids.size() - first));
    for (int l = 0; l < 4; ++l) {
      const int b = ids[first + std::min(l, blk.n - 1)];
      blk.beam[l] = b;
      if (l < blk.n) lane[b] = static_cast<int>(4 * blocks.size()) + l;
      PutConstants(constants[b], l, blk);
    }
    blocks.push_back(blk);
  }
  return blocks;
}

}  // namespace

void PackBeamBlocks(Model& m, const std::vector<BeamConstants>& constants) {
  m.beam_nonlinear_ids.clear();
  m.beam_nl_slot.assign(m.nbeam, -1);
  m.beam_lane.assign(m.nbeam, -1);
  std::vector<int> linear;
  for (int b = 0; b < m.nbeam; ++b) {
    if (!m.beam_nonlinear[b]) {
      linear.push_back(b);
      continue;
    }
    m.beam_nl_slot[b] = static_cast<int>(m.beam_nonlinear_ids.size());
    m.beam_nonlinear_ids.push_back(b);
  }
  m.beam_blocks = Blocks(linear, constants, m.beam_lane);
  std::vector<int> nl_lane(m.nbeam, -1);  // equals beam_nl_slot
  m.beam_nl_blocks = Blocks(m.beam_nonlinear_ids, constants, nl_lane);
}

BeamConstants GetBeamConstants(const Model& m, int b) {
  const bool nl = m.beam_nl_slot[b] >= 0;
  const int lane = nl ? m.beam_nl_slot[b] : m.beam_lane[b];
  const Model::BeamBlock& blk = (nl ? m.beam_nl_blocks : m.beam_blocks)[lane / 4];
  const int l = lane % 4;
  auto f = [&](int field) { return blk.c[field][l]; };
  BeamConstants bc;
  bc.r_i = Vec3(f(kBlockRi), f(kBlockRi + 1), f(kBlockRi + 2));
  bc.r_j = Vec3(f(kBlockRj), f(kBlockRj + 1), f(kBlockRj + 2));
  bc.q_iE0 = Quat(f(kBlockQi), f(kBlockQi + 1), f(kBlockQi + 2), f(kBlockQi + 3));
  bc.q_jE0 = Quat(f(kBlockQj), f(kBlockQj + 1), f(kBlockQj + 2), f(kBlockQj + 3));
  bc.L0 = f(kBlockL0);
  bc.ka = f(kBlockKa);
  bc.kt = f(kBlockKt);
  for (int k = 0; k < 3; ++k) bc.ky[k] = f(kBlockKy + k), bc.kz[k] = f(kBlockKz + k);
  for (int k = 0; k < 4; ++k) bc.cd[k] = f(kBlockCd + k);
  return bc;
}

}  // namespace openkrash
