#include "engine/compile.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "engine/balance.h"
#include "engine/beam.h"
#include "engine/compile_warnings.h"
#include "engine/materials.h"
#include "engine/stable_dt.h"

namespace openkrash {
namespace {

std::string Num(double v) { return FormatValue(v); }

bool Finite3(const Vec3Spec& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

Vec3 ToVec(const Vec3Spec& v) { return Vec3(v[0], v[1], v[2]); }

// Airplane stations (FS aft, BL, WL up) to ground axes (x forward, y
// right, z down) about the reference station.
Vec3 StationToGround(const StationsSpec& st, const Vec3Spec& fbw) {
  const double bl = st.bl_positive_right ? fbw[1] - st.bl_ref : st.bl_ref - fbw[1];
  return Vec3(-(fbw[0] - st.fs_ref), bl, -(fbw[2] - st.wl_ref));
}

Vec3 ResolvePosition(const ModelSpec& spec, const PositionSpec& p) {
  return p.stations ? StationToGround(spec.stations, p.xyz) : ToVec(p.xyz);
}

class Compiler {
 public:
  explicit Compiler(const ModelSpec& spec) : spec_(spec) {}

  Model Run() {
    CompileGlobals();
    CompileMasses();
    CompileNodes();
    CompileGround();
    CompileBeams();
    CompileSprings();
    CompileAero(spec_, m_, d_);
    if (d_.empty()) ApplyInitialConditions();
    if (d_.empty()) ApplySymmetry();
    CompileAuxiliary(spec_, m_, d_);
    if (!d_.empty()) throw InputError(spec_.file, d_);
    PackBeamBlocks(m_, beam_constants_);
    m_.mass_inv_m.resize(m_.nmass);
    for (int i = 0; i < m_.nmass; ++i) m_.mass_inv_m[i] = 1.0 / m_.mass_m[i];
    m_.mass_kinematic.clear();
    m_.mass_with_power.clear();
    for (int i = 0; i < m_.nmass; ++i) {
      const bool kinematic = m_.mass_kind[i] != MassKind::kFree;
      if (kinematic) m_.mass_kinematic.push_back(i);
      if (kinematic || m_.mass_lift_W[i] != Vec3::Zero()) m_.mass_with_power.push_back(i);
    }
    for (int k = 0; k < 9; ++k) {
      m_.mass_I_soa[k].resize(m_.nmass);
      m_.mass_Iinv_soa[k].resize(m_.nmass);
    }
    for (int i = 0; i < m_.nmass; ++i) {
      const Mat3 Iinv = m_.mass_I[i].inverse();
      for (int k = 0; k < 9; ++k) {
        m_.mass_I_soa[k][i] = m_.mass_I[i](k / 3, k % 3);
        m_.mass_Iinv_soa[k][i] = Iinv(k / 3, k % 3);
      }
    }
    if (spec_.initial.balance) Balance();
    EstimateStableStep(m_);
    if (m_.dt > m_.dt_stable) {
      m_.warnings.push_back("run.dt = " + Num(m_.dt) + " s exceeds the stable estimate " +
                            Num(m_.dt_stable) + " s set by " + m_.stiffest +
                            "; the run may diverge");
    }
    AddInputWarnings(spec_, &m_);
    return std::move(m_);
  }

 private:
  void Err(const std::string& path, const std::string& msg) { d_.Error(path, msg); }

  void CheckPositive(const std::string& path, double v, const std::string& what) {
    if (!std::isfinite(v)) Err(path, what + " must be a finite number");
    else if (v <= 0) Err(path, what + " must be > 0, got " + Num(v));
  }

  void CompileGlobals() {
    m_.name = spec_.name;
    m_.source_file = spec_.file;
    m_.source_text = spec_.text;
    if (!MakeUnitSystem(spec_.units, &m_.units))
      Err("/units", "unknown units \"" + spec_.units + "\" (use SI, in-lbf-s or mm-t-s)");
    m_.g_unit = m_.units.g0;
    m_.gravity = spec_.gravity.value_or(m_.units.g0);
    if (!std::isfinite(m_.gravity) || m_.gravity < 0)
      Err("/gravity", "must be >= 0, got " + Num(m_.gravity));

    const RunSpec& r = spec_.run;
    CheckPositive(r.path + "/t_end", r.t_end, "t_end");
    CheckPositive(r.path + "/dt", r.dt, "dt");
    CheckPositive(r.path + "/output_dt", r.output_dt, "output_dt");
    m_.t_end = r.t_end;
    m_.dt = r.dt;
    m_.output_dt = r.output_dt;
    if (r.dt > 0 && r.output_dt > 0) {
      if (r.output_dt < r.dt * (1 - 1e-9))
        Err(r.path + "/output_dt", "must be >= dt (" + Num(r.dt) + "), got " + Num(r.output_dt));
      m_.output_every = std::max(1, static_cast<int>(std::lround(r.output_dt / r.dt)));
      if (r.t_end > 0 && r.t_end / r.dt > 2e9)
        Err(r.path + "/dt", "t_end / dt is over 2e9 steps");
    }
    if (r.integrator == "krash") m_.integrator = Integrator::kKrash;
    else if (r.integrator == "verlet" || r.integrator == "central_difference")
      m_.integrator = Integrator::kVerlet;
    else
      Err(r.path + "/integrator", "unknown integrator \"" + r.integrator + "\" (use krash or verlet)");
    if (!(r.divergence_factor > 0))
      Err(r.path + "/divergence_factor", "must be > 0");
    m_.divergence_factor = r.divergence_factor;
    const std::string& fc = r.filter_class;
    if (fc == "CFC60") m_.filter_cfc = 60;
    else if (fc == "CFC180") m_.filter_cfc = 180;
    else if (fc == "CFC600") m_.filter_cfc = 600;
    else if (fc == "CFC1000") m_.filter_cfc = 1000;
    else Err(r.path + "/filter", "unknown filter class \"" + fc + "\" (CFC60, CFC180, CFC600, CFC1000)");
    if (r.output_precision != "float32" && r.output_precision != "float64")
      Err(r.path + "/output_precision", "must be \"float32\" or \"float64\", got \"" + r.output_precision + "\"");
    m_.output_float64 = r.output_precision == "float64";
    if (!r.output_compression.empty() && r.output_compression != "none" && r.output_compression != "deflate")
      Err(r.path + "/output_compression",
          "must be \"none\" or \"deflate\", got \"" + r.output_compression + "\"");
    m_.output_compression = r.output_compression;

    const GroundSpec& g = spec_.ground;
    if (!std::isfinite(g.slope_deg) || g.slope_deg < 0 || g.slope_deg >= 90)
      Err(g.path + "/slope_deg", "must be in [0, 90), got " + Num(g.slope_deg));
    if (!std::isfinite(g.friction) || g.friction < 0)
      Err(g.path + "/friction", "must be >= 0, got " + Num(g.friction));
    m_.ground_slope = g.slope_deg * kDegToRad;
    // The ground rises ahead: surface z = -x tan β; normal into the ground.
    m_.ground_normal = Vec3(std::sin(m_.ground_slope), 0, std::cos(m_.ground_slope));
    m_.ground_mu = g.friction;
  }

  void CompileMasses() {
    const int n = static_cast<int>(spec_.masses.size());
    if (n == 0) Err("/masses", "a model needs at least one mass");
    m_.nmass = n;
    m_.mass_id.resize(n);
    m_.mass_m.assign(n, 1.0);
    m_.mass_I.assign(n, Mat3::Identity());
    m_.mass_kind.assign(n, MassKind::kFree);
    m_.mass_role.assign(n, MassRole::kOther);
    m_.mass_lift_W.assign(n, Vec3::Zero());
    m_.mass_accel_table.assign(n, -1);
    m_.init_p.assign(n, Vec3::Zero());
    m_.init_v.assign(n, Vec3::Zero());
    m_.init_w_B.assign(n, Vec3::Zero());
    m_.init_q.assign(n, Quat::Identity());
    for (int i = 0; i < n; ++i) {
      const MassSpec& ms = spec_.masses[i];
      const std::string& p = ms.path;
      m_.mass_id[i] = ms.id;
      if (ms.id.empty()) Err(p + "/id", "missing id");
      else if (!ids_.insert(ms.id).second) Err(p + "/id", "duplicate id \"" + ms.id + "\"");
      mass_index_[ms.id] = i;

      if (ms.fixed) m_.mass_kind[i] = MassKind::kFixed;
      double mass = 0;
      if (ms.mass && ms.weight) {
        Err(p, "give either mass or weight, not both (mass \"" + ms.id + "\")");
      } else if (ms.mass) {
        mass = *ms.mass;
        if (!std::isfinite(mass) || mass <= 0)
          Err(p + "/mass", "must be > 0, got " + Num(mass) + " (mass \"" + ms.id + "\")");
      } else if (ms.weight) {
        mass = *ms.weight / m_.units.g0;
        if (!std::isfinite(mass) || mass <= 0)
          Err(p + "/weight", "must be > 0, got " + Num(*ms.weight) + " (mass \"" + ms.id + "\")");
      } else {
        Err(p, "missing mass (or weight) (mass \"" + ms.id + "\")");
      }
      m_.mass_m[i] = mass > 0 && std::isfinite(mass) ? mass : 1.0;

      // Inertia tensor from moments and products (Ixy = ∫ x y dm, ...).
      const auto& I = ms.inertia;
      const auto& P = ms.products;
      Mat3 T;
      T << I[0], -P[0], -P[1], -P[0], I[1], -P[2], -P[1], -P[2], I[2];
      bool finite = T.allFinite();
      if (!finite) {
        Err(p + "/inertia", "must be finite numbers (mass \"" + ms.id + "\")");
      } else {
        Eigen::SelfAdjointEigenSolver<Mat3> es(T);
        const double lo = es.eigenvalues().minCoeff();
        const double hi = es.eigenvalues().maxCoeff();
        const bool pd = lo > 1e-12 * std::max(hi, 1e-300);
        if (!pd && m_.mass_kind[i] == MassKind::kFree && ms.prescribed.empty()) {
          Err(p + "/inertia", "inertia tensor is not positive definite (principal moments " +
                                  Num(es.eigenvalues()[0]) + ", " + Num(es.eigenvalues()[1]) +
                                  ", " + Num(es.eigenvalues()[2]) + ") (mass \"" + ms.id + "\")");
        } else if (pd) {
          // Triangle inequality of principal moments (a physical body).
          const auto e = es.eigenvalues();
          if (e[2] > (e[0] + e[1]) * (1 + 1e-9))
            Err(p + "/inertia", "principal moments " + Num(e[0]) + ", " + Num(e[1]) + ", " +
                                    Num(e[2]) + " violate the triangle inequality (mass \"" +
                                    ms.id + "\")");
          m_.mass_I[i] = T;
        }
      }

      if (!Finite3(ms.position.xyz)) Err(ms.position.path, "must be finite numbers");
      m_.init_p[i] = ResolvePosition(spec_, ms.position);
      if (ms.velocity) {
        if (!Finite3(*ms.velocity)) Err(p + "/velocity", "must be finite numbers");
        m_.init_v[i] = ToVec(*ms.velocity);
      }

      if (ms.role == "floor") m_.mass_role[i] = MassRole::kFloor;
      else if (ms.role == "seat") m_.mass_role[i] = MassRole::kSeat;
      else if (ms.role != "other")
        Err(p + "/role", "unknown role \"" + ms.role + "\" (floor, seat or other)");

      if (ms.lift_force && ms.lift_factor)
        Err(p, "give either lift or lift_factor, not both");
      if (ms.lift_force) {
        if (!std::isfinite(*ms.lift_force)) Err(p + "/lift", "must be finite");
        m_.mass_lift_W[i] = Vec3(0, 0, -*ms.lift_force);
      }
      if (ms.lift_factor) {
        if (!std::isfinite(*ms.lift_factor)) Err(p + "/lift_factor", "must be finite");
        m_.mass_lift_W[i] = Vec3(0, 0, -*ms.lift_factor * m_.mass_m[i] * m_.gravity);
      }

      for (size_t k = 0; k < ms.prescribed.size(); ++k) {
        const PrescribedSpec& ps = ms.prescribed[k];
        PrescribedLoad pl;
        pl.mass = i;
        if (ps.quantity == "acceleration") pl.quantity = PrescribedLoad::Quantity::kAcceleration;
        else if (ps.quantity == "force") pl.quantity = PrescribedLoad::Quantity::kForce;
        else if (ps.quantity == "moment") pl.quantity = PrescribedLoad::Quantity::kMoment;
        else Err(ps.path, "unknown prescribed quantity \"" + ps.quantity + "\"");
        if (ps.axis == "x") pl.axis = 0;
        else if (ps.axis == "y") pl.axis = 1;
        else if (ps.axis == "z") pl.axis = 2;
        else Err(ps.path + "/axis", "must be x, y or z, got \"" + ps.axis + "\"");
        if (ps.frame == "body") pl.body_frame = true;
        else if (ps.frame != "ground") Err(ps.path + "/frame", "must be ground or body, got \"" + ps.frame + "\"");
        CheckTimeTable(ps.table);
        pl.table = Table(ps.table.points);
        if (pl.quantity == PrescribedLoad::Quantity::kAcceleration) {
          if (m_.mass_accel_table[i] >= 0)
            Err(ps.path, "only one prescribed acceleration per mass");
          if (ms.fixed) Err(ps.path, "a fixed mass cannot also have a prescribed acceleration");
          m_.mass_kind[i] = MassKind::kPrescribed;
          m_.mass_accel_table[i] = static_cast<int>(m_.prescribed.size());
        }
        m_.prescribed.push_back(std::move(pl));
      }
    }
  }

  void CheckTimeTable(const TableSpec& t) {
    if (t.points.empty()) {
      Err(t.path, "table needs at least one point");
      return;
    }
    for (size_t k = 0; k < t.points.size(); ++k) {
      if (!std::isfinite(t.points[k][0]) || !std::isfinite(t.points[k][1]))
        Err(t.path + "/" + std::to_string(k), "must be finite numbers");
      if (k > 0 && !(t.points[k][0] > t.points[k - 1][0]))
        Err(t.path + "/" + std::to_string(k) + "/0", "time must increase, got " +
                                                        Num(t.points[k][0]) + " after " +
                                                        Num(t.points[k - 1][0]));
    }
  }

  void CompileNodes() {
    const int n = static_cast<int>(spec_.nodes.size());
    m_.nnode = n;
    for (int k = 0; k < n; ++k) {
      const NodeSpec& ns = spec_.nodes[k];
      if (ns.id.empty()) Err(ns.path + "/id", "missing id");
      else if (!ids_.insert(ns.id).second)
        Err(ns.path + "/id", "duplicate id \"" + ns.id + "\" (ids of masses and nodes must differ)");
      node_index_[ns.id] = k;
      int mi = -1;
      auto it = mass_index_.find(ns.mass);
      if (it == mass_index_.end()) Err(ns.path + "/mass", "unknown mass \"" + ns.mass + "\"");
      else mi = it->second;
      Vec3 off = ToVec(ns.offset);
      if (!Finite3(ns.offset)) Err(ns.path + "/offset", "must be finite numbers");
      if (ns.position && mi >= 0) off = ResolvePosition(spec_, *ns.position) - m_.init_p[mi];
      m_.node_id.push_back(ns.id);
      m_.node_mass.push_back(mi);
      m_.node_offset_B.push_back(off);
    }
  }

  // A beam end: a node, or a mass (its c.g.).
  bool ResolveEnd(const std::string& id, const std::string& path, int* mass, Vec3* off) {
    if (auto it = node_index_.find(id); it != node_index_.end()) {
      *mass = m_.node_mass[it->second];
      *off = m_.node_offset_B[it->second];
      return *mass >= 0;
    }
    if (auto it = mass_index_.find(id); it != mass_index_.end()) {
      *mass = it->second;
      off->setZero();
      return true;
    }
    Err(path, "unknown node or mass \"" + id + "\"");
    return false;
  }

  void CompileBeams() {
    const int n = static_cast<int>(spec_.beams.size());
    m_.nbeam = n;
    std::set<std::string> beam_ids;
    for (int b = 0; b < n; ++b) {
      const BeamSpec& bs = spec_.beams[b];
      const std::string& p = bs.path;
      const std::string who = " (beam \"" + bs.id + "\")";
      if (bs.id.empty()) Err(p + "/id", "missing id");
      else if (!beam_ids.insert(bs.id).second) Err(p + "/id", "duplicate beam id \"" + bs.id + "\"");
      int ma = -1, mb = -1;
      Vec3 ra = Vec3::Zero(), rb = Vec3::Zero();
      bool ok = ResolveEnd(bs.from, p + "/from", &ma, &ra);
      ok = ResolveEnd(bs.to, p + "/to", &mb, &rb) && ok;
      if (ok && ma == mb) {
        Err(p + "/to", "both ends are on mass \"" + m_.mass_id[ma] + "\"" + who);
        ok = false;
      }
      Vec3 chord = Vec3::UnitX();
      double L = 1;
      if (ok) {
        chord = (m_.init_p[mb] + rb) - (m_.init_p[ma] + ra);
        L = chord.norm();
        const double scale = std::max(1.0, std::max(m_.init_p[ma].norm(), m_.init_p[mb].norm()));
        if (!(L > 1e-9 * scale)) {
          Err(p, "zero-length beam: nodes \"" + bs.from + "\" and \"" + bs.to + "\" coincide" + who);
          ok = false;
        }
      }
      const Vec3 ex = ok ? Vec3(chord / L) : Vec3::UnitX();
      // Beam y axis: the orientation vector, else ground y, else ground z,
      // made normal to the chord.
      Vec3 yref = Vec3::UnitY();
      if (bs.orientation) {
        yref = ToVec(*bs.orientation);
        if (!Finite3(*bs.orientation) || yref.norm() == 0 ||
            yref.normalized().cross(ex).norm() < 1e-6) {
          Err(p + "/orientation", "must be a finite vector not parallel to the beam" + who);
          yref = Vec3::UnitY();
        }
      }
      if (std::abs(yref.normalized().dot(ex)) > 0.99) yref = Vec3::UnitZ();
      Vec3 ey = (yref - yref.dot(ex) * ex).normalized();
      Vec3 ez = ex.cross(ey);
      Mat3 R_WE;
      R_WE.col(0) = ex, R_WE.col(1) = ey, R_WE.col(2) = ez;
      const Quat q_WE(R_WE);

      double Lk = L;
      if (bs.length) {
        CheckPositive(p + "/length", *bs.length, "length");
        if (*bs.length > 0) Lk = *bs.length;
      }

      double ka = 0, kt = 0, yield = 0, ultimate = 0;
      std::array<double, 3> kby{0, 0, 0}, kbz{0, 0, 0};
      std::array<double, 6> sec{0, 0, 0, 0, 0, 0};
      if (bs.section && bs.stiffness) {
        Err(p, "give either section or stiffness, not both" + who);
      } else if (bs.section) {
        const SectionSpec& s = *bs.section;
        auto need = [&](const std::optional<double>& v, const char* key) {
          if (!v) {
            Err(s.path + "/" + key, std::string("missing ") + key + who);
            return 1.0;
          }
          if (!std::isfinite(*v) || *v <= 0) {
            Err(s.path + "/" + key, "must be > 0, got " + Num(*v) + who);
            return 1.0;
          }
          return *v;
        };
        // A named material gives E, G, yield and ultimate (SI table,
        // converted to the model's stress unit); E or G given override it.
        const Material* mat = nullptr;
        const double to_stress = m_.units.to_N / (m_.units.to_m * m_.units.to_m);
        if (s.material) {
          mat = FindMaterial(*s.material);
          if (!mat) {
            std::string names;
            for (const auto& n : MaterialNames()) names += (names.empty() ? "" : ", ") + n;
            Err(s.path + "/material", "unknown material \"" + *s.material + "\" (known: " + names + ")" + who);
          }
        }
        const double E = (mat && !s.E) ? mat->E / to_stress : need(s.E, "E");
        const double G = (mat && !s.G) ? mat->G / to_stress : need(s.G, "G");
        const double A = need(s.A, "A");
        if (mat) {
          yield = mat->yield / to_stress;
          ultimate = mat->ultimate / to_stress;
        }
        const double Iy = need(s.Iy, "Iy"), Iz = need(s.Iz, "Iz"), J = need(s.J, "J");
        auto optpos = [&](const std::optional<double>& v, const char* key) {
          if (!v) return 0.0;
          if (!std::isfinite(*v) || *v <= 0) {
            Err(s.path + "/" + key, "must be > 0, got " + Num(*v) + who);
            return 0.0;
          }
          return *v;
        };
        const double Asy = optpos(s.Asy, "Asy"), Asz = optpos(s.Asz, "Asz");
        ka = E * A / Lk;
        kt = G * J / Lk;
        // Timoshenko bending blocks; Φ = 0 without a shear area.
        auto block = [&](double EI, double As) -> std::array<double, 3> {
          const double phi = As > 0 ? 12 * EI / (G * As * Lk * Lk) : 0.0;
          const double c = EI / (Lk * (1 + phi));
          return {c * (4 + phi), c * (2 - phi), c * (4 + phi)};
        };
        kby = block(E * Iy, Asz);  // bending about y: shear along z
        kbz = block(E * Iz, Asy);
        sec = {A, Iy, Iz, J, optpos(s.cy, "cy"), optpos(s.cz, "cz")};
      } else if (bs.stiffness) {
        const StiffnessSpec& k = *bs.stiffness;
        // All six, stated: a direction left out is a typo far more often
        // than a deliberate zero, and a silent zero makes a mechanism.
        auto get = [&](const std::optional<double>& v, const char* key) {
          if (!v) {
            Err(k.path + "/" + key,
                "missing: a beam given by stiffness names all six directions x, y, z, rx, ry, "
                "rz (0 for a direction that carries nothing)" + who);
            return 0.0;
          }
          if (!std::isfinite(*v) || *v < 0) {
            Err(k.path + "/" + key, "must be >= 0, got " + Num(*v) + who);
            return 0.0;
          }
          return *v;
        };
        ka = get(k.x, "x");
        kt = get(k.rx, "rx");
        // Cantilever stiffnesses on (δz, θy) and (δy, θz) mapped to (θi, θj).
        const double kz = get(k.z, "z"), kry = get(k.ry, "ry");
        const double ky = get(k.y, "y"), krz = get(k.rz, "rz");
        kby = {Lk * Lk * kz + kry, -kry, kry};
        kbz = {Lk * Lk * ky + krz, -krz, krz};
      } else {
        Err(p, "missing section or stiffness" + who);
      }

      std::array<EndFixity, 2> ends{EndFixity::kFixed, EndFixity::kFixed};
      if (bs.ends == "fixed-fixed") {
      } else if (bs.ends == "pinned-pinned") {
        ends = {EndFixity::kPinned, EndFixity::kPinned};
      } else if (bs.ends == "fixed-pinned") {
        ends = {EndFixity::kFixed, EndFixity::kPinned};
      } else if (bs.ends == "pinned-fixed") {
        ends = {EndFixity::kPinned, EndFixity::kFixed};
      } else {
        Err(p + "/ends", "unknown end fixity \"" + bs.ends +
                             "\" (fixed-fixed, pinned-pinned, fixed-pinned, pinned-fixed)" + who);
      }

      if (!std::isfinite(bs.damping_ratio) || bs.damping_ratio < 0)
        Err(p + "/damping_ratio", "must be >= 0, got " + Num(bs.damping_ratio) + who);
      CompileBeamNonlinear(bs, who, ka, kt, kby, kbz, Lk);

      m_.beam_id.push_back(bs.id);
      m_.beam_mass_i.push_back(std::max(ma, 0));
      m_.beam_mass_j.push_back(std::max(mb, 0));
      BeamConstants bc;
      bc.r_i = ra;
      bc.r_j = rb;
      bc.q_iE0 = q_WE;  // body frames are the ground frame here;
      bc.q_jE0 = q_WE;  // initial attitude is applied later
      bc.L0 = L;
      bc.ka = ka;
      bc.kt = kt;
      bc.ky = CondenseBendingBlock(kby, ends);
      bc.kz = CondenseBendingBlock(kbz, ends);
      m_.beam_section.push_back(sec);
      m_.beam_yield.push_back(yield);
      m_.beam_ultimate.push_back(ultimate);
      m_.beam_damp_kr.push_back(bs.damping_scaled_by_kr);

      // Damping coefficient per block: 2ζ/ω, with ω from the block
      // stiffness and the reduced mass (or inertia about the beam axis).
      std::array<double, 4> cd{0, 0, 0, 0};
      if (ok && bs.damping_ratio > 0) {
        auto reduced = [&](double a, double b2, bool ka_, bool kb_) {
          if (ka_ && kb_) return a * b2 / (a + b2);
          if (ka_) return a;
          if (kb_) return b2;
          return 0.0;
        };
        const bool fa = m_.mass_kind[ma] == MassKind::kFree;
        const bool fb = m_.mass_kind[mb] == MassKind::kFree;
        // A half model's masses on the plane are half masses: the whole
        // one sets the damping, as in the full model.
        const double wa = HalvedOnPlane(ma) ? 2.0 : 1.0, wb = HalvedOnPlane(mb) ? 2.0 : 1.0;
        const double m_eff = reduced(wa * m_.mass_m[ma], wb * m_.mass_m[mb], fa, fb);
        const double i_eff = reduced(wa * ex.dot(m_.mass_I[ma] * ex), wb * ex.dot(m_.mass_I[mb] * ex), fa, fb);
        auto coef = [&](double k, double mm) {
          return (k > 0 && mm > 0) ? 2 * bs.damping_ratio / std::sqrt(k / mm) : 0.0;
        };
        cd[0] = coef(ka, m_eff);
        cd[1] = coef(kt, i_eff);
        cd[2] = coef((kby[0] + 2 * kby[1] + kby[2]) / (Lk * Lk), m_eff);
        cd[3] = coef((kbz[0] + 2 * kbz[1] + kbz[2]) / (Lk * Lk), m_eff);
      }
      bc.cd = cd;
      beam_constants_.push_back(bc);
    }
  }

  // Elastic stiffness of each KRASH direction, cantilever sense: the load
  // at node j per unit deflection of that direction with its coupled
  // partner free (x, θx direct; (z, θy) from the y block, (y, θz) from z).
  static std::array<double, 6> DirectionStiffness(double ka, double kt,
                                                   const std::array<double, 3>& kby,
                                                   const std::array<double, 3>& kbz, double L) {
    auto pair = [&](const std::array<double, 3>& k, double sgn) {
      // q_θ = S q_d with q_d = (δ, θ): θi = sgn δ/L, θj = θ + sgn δ/L.
      const double a = k[0], b = k[1], c = k[2];
      const double s1 = sgn / L;
      const double k11 = s1 * s1 * (a + 2 * b + c);
      const double k12 = s1 * (b + c);
      const double k22 = c;
      const double kd = k22 > 0 ? k11 - k12 * k12 / k22 : k11;
      const double kr = k11 > 0 ? k22 - k12 * k12 / k11 : k22;
      return std::array<double, 2>{kd, kr};
    };
    const auto py = pair(kby, 1.0);   // (z, θy): δz = L θi_y
    const auto pz = pair(kbz, -1.0);  // (y, θz): δy = -L θi_z
    return {ka, pz[0], py[0], kt, py[1], pz[1]};
  }

  void CompileBeamNonlinear(const BeamSpec& bs, const std::string& who, double ka, double kt,
                            const std::array<double, 3>& kby, const std::array<double, 3>& kbz,
                            double L) {
    static const char* kDir[6] = {"x", "y", "z", "rx", "ry", "rz"};
    auto dir_index = [&](const std::string& k) {
      for (int d = 0; d < 6; ++d)
        if (k == kDir[d]) return d;
      return -1;
    };
    const std::string& p = bs.path;
    std::array<double, 6> ksec = DirectionStiffness(ka, kt, kby, kbz, L);
    std::array<int, 6> curve{-1, -1, -1, -1, -1, -1};
    std::array<double, 6> kdir = ksec;
    auto attach = [&](int d, int idx, const std::string& path) {
      if (idx < 0) return;
      if (curve[d] >= 0) {
        Err(path, "direction " + std::string(kDir[d]) + " has more than one KR curve" + who);
        return;
      }
      curve[d] = idx;
      const Curve& c = m_.curves[idx];
      // KR is relative to the curve's own elastic slope (KR = 1 at first).
      const double k0 = c.InitialSlope();
      if (k0 > 0) kdir[d] = k0;
      else if (ksec[d] > 0) kdir[d] = ksec[d];
      else Err(path, "the curve has no initial slope and the beam no stiffness in this direction" + who);
      for (const CurveIssue& is : ValidateCurveStiffness(c, kdir[d]))
        m_.warnings.push_back("beam \"" + bs.id + "\" direction " + kDir[d] + ": " + is.message);
      // Axial and torsion follow their curves exactly; the bending blocks
      // scale the beam's own stiffness by KR, so there the curve's loads
      // are reached only if its initial slope is the beam's.
      const bool bending = d == 1 || d == 2 || d == 4 || d == 5;
      if (bending && k0 > 0 && ksec[d] > 0 && std::abs(k0 - ksec[d]) > 0.05 * ksec[d])
        m_.warnings.push_back("beam \"" + bs.id + "\" direction " + kDir[d] +
                              ": the curve's initial slope " + Num(k0) +
                              " differs from the beam's own stiffness " + Num(ksec[d]) +
                              " in this direction; KR scales the beam's stiffness, so its loads "
                              "are the curve's times " + Num(ksec[d] / k0) +
                              " (give the beam this stiffness, or a kr table)");
    };
    for (const auto& [key, id] : bs.kr) {
      const int d = dir_index(key);
      if (d < 0) continue;  // the loader already reported it
      attach(d, BuildCurve(id, p + "/kr/" + key, CurveUse::kBeam, ksec[d]), p + "/kr/" + key);
    }
    // Unsymmetrical beams: a tension curve and a compression curve.
    std::set<std::string> keys;
    for (const auto& kv : bs.kr_tension) keys.insert(kv.first);
    for (const auto& kv : bs.kr_compression) keys.insert(kv.first);
    for (const std::string& key : keys) {
      const int d = dir_index(key);
      if (d < 0) continue;
      auto t = bs.kr_tension.find(key);
      auto c = bs.kr_compression.find(key);
      if (t == bs.kr_tension.end() || c == bs.kr_compression.end()) {
        Err(p + (t == bs.kr_tension.end() ? "/kr_tension/" : "/kr_compression/") + key,
            "missing; an unsymmetrical direction needs both a tension and a compression curve" + who);
        continue;
      }
      const int it = BuildCurve(t->second, p + "/kr_tension/" + key, CurveUse::kBeam, ksec[d]);
      const int ic = BuildCurve(c->second, p + "/kr_compression/" + key, CurveUse::kBeam, ksec[d]);
      if (it < 0 || ic < 0) continue;
      try {
        m_.curve_id.push_back(t->second + "|" + c->second);
        m_.curves.push_back(Curve::FromPair(m_.curves[it], m_.curves[ic]));
        attach(d, static_cast<int>(m_.curves.size()) - 1, p + "/kr_tension/" + key);
      } catch (const std::exception& e) {
        Err(p + "/kr_tension/" + key, std::string(e.what()) + who);
      }
    }
    m_.beam_curve.push_back(curve);
    m_.beam_kdir.push_back(kdir);

    std::array<std::array<double, 2>, 2> hinge{{{0, 0}, {0, 0}}};
    for (const HingeSpec& h : bs.hinges) {
      if (!std::isfinite(h.moment) || h.moment <= 0)
        Err(h.path + "/moment", "hinge moment must be > 0, got " + Num(h.moment) + who);
      std::vector<int> ends, axes;
      if (h.end == "i") ends = {0};
      else if (h.end == "j") ends = {1};
      else if (h.end == "both") ends = {0, 1};
      else Err(h.path + "/end", "must be i, j or both, got \"" + h.end + "\"" + who);
      if (h.axis == "y") axes = {0};
      else if (h.axis == "z") axes = {1};
      else if (h.axis == "both") axes = {0, 1};
      else Err(h.path + "/axis", "must be y, z or both, got \"" + h.axis + "\"" + who);
      for (int e : ends)
        for (int a : axes) hinge[e][a] = std::max(h.moment, 0.0);
    }
    m_.beam_hinge.push_back(hinge);

    std::array<double, 6> limits{0, 0, 0, 0, 0, 0};
    std::vector<Model::Lic> lics;
    if (bs.rupture) {
      const RuptureSpec& r = *bs.rupture;
      for (const auto& [key, v] : r.limits) {
        const int d = dir_index(key);
        if (d < 0) continue;
        if (!std::isfinite(v) || v <= 0) Err(r.path + "/" + key, "rupture deflection must be > 0, got " + Num(v) + who);
        else limits[d] = v;
      }
      static const char* kLoads[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
      for (const auto& l : r.lic) {
        Model::Lic lic;
        auto load_index = [&](const std::string& n) {
          for (int k = 0; k < 6; ++k)
            if (n == kLoads[k]) return k;
          return -1;
        };
        lic.load1 = load_index(l.load1);
        lic.load2 = load_index(l.load2);
        if (lic.load1 < 0 || lic.load2 < 0)
          Err(l.path + "/loads", "loads must be Fx, Fy, Fz, Mx, My or Mz, got \"" + l.load1 + "\", \"" + l.load2 + "\"" + who);
        if (!(l.p1 > 0) || !(l.p2 > 0)) Err(l.path + "/allowables", "allowables must be > 0" + who);
        if (!(l.a > 0) || !(l.b > 0)) Err(l.path + "/exponents", "exponents must be > 0" + who);
        lic.p1 = l.p1, lic.p2 = l.p2, lic.a = l.a, lic.b = l.b;
        lics.push_back(lic);
      }
    }
    m_.beam_rupture_limit.push_back(limits);
    m_.beam_lic.push_back(lics);
    bool nonlinear = !lics.empty();
    for (int d = 0; d < 6; ++d) nonlinear |= curve[d] >= 0 || limits[d] > 0;
    for (const auto& e : hinge) nonlinear |= e[0] > 0 || e[1] > 0;
    m_.beam_nonlinear.push_back(nonlinear);
  }

  // How a curve is used decides its validation and construction.
  enum class CurveUse { kCrush, kBeam };

  const CurveSpec* FindCurve(const std::string& id) const {
    for (const CurveSpec& c : spec_.curves)
      if (c.id == id) return &c;
    return nullptr;
  }

  // Builds curve `id` for one use; returns its index in m_.curves or -1.
  // `k` is the elastic stiffness (KR tables need it). `ref` is the path of
  // the reference, for "unknown curve" messages.
  int BuildCurve(const std::string& id, const std::string& ref, CurveUse use, double k,
                 int depth = 0) {
    const CurveSpec* cs = FindCurve(id);
    if (!cs) {
      Err(ref, "unknown curve \"" + id + "\"");
      return -1;
    }
    if (depth > 2) {
      Err(cs->path, "curve pairs nest too deep");
      return -1;
    }
    auto report = [&](const std::vector<CurveIssue>& issues) {
      for (const CurveIssue& is : issues) Err(cs->path + is.where, is.message + " (curve \"" + id + "\")");
      return issues.empty();
    };
    std::vector<CurvePoint> pts;
    for (const auto& p : cs->points) pts.push_back({p[0], p[1]});
    Curve c;
    try {
      if (cs->type == "load_deflection") {
        if (use == CurveUse::kCrush) {
          if (!report(ValidateCurvePoints(pts, CurveKind::kCrush))) return -1;
          c = Curve::FromPointsAsGiven(pts);
        } else {
          if (!report(ValidateCurvePoints(pts, CurveKind::kLoadDeflection))) return -1;
          c = Curve::FromPoints(pts);
        }
      } else if (cs->type == "kr") {
        if (!report(ValidateCurvePoints(pts, CurveKind::kKr))) return -1;
        if (!(k > 0)) {
          Err(ref, "a KR curve needs an elastic stiffness to scale (curve \"" + id + "\")");
          return -1;
        }
        c = Curve::FromKrTable(pts, k);
      } else if (cs->type == "pair") {
        const int t = BuildCurve(cs->tension, cs->path + "/tension", use, k, depth + 1);
        const int cm = BuildCurve(cs->compression, cs->path + "/compression", use, k, depth + 1);
        if (t < 0 || cm < 0) return -1;
        c = Curve::FromPair(m_.curves[t], m_.curves[cm]);
      } else {
        CurveParams params(cs->params.begin(), cs->params.end());
        if (!report(ValidateStandardCurve(cs->type, params, ""))) return -1;
        c = MakeStandardCurve(cs->type, params);
      }
    } catch (const std::exception& e) {
      Err(cs->path, std::string(e.what()) + " (curve \"" + id + "\")");
      return -1;
    }
    m_.curve_id.push_back(id);
    m_.curves.push_back(std::move(c));
    return static_cast<int>(m_.curves.size()) - 1;
  }

  void CompileGround() {
    const GroundSpec& g = spec_.ground;
    ground_mu_s_ = g.static_friction.value_or(g.friction);
    if (!std::isfinite(ground_mu_s_) || ground_mu_s_ < 0)
      Err(g.path + "/static_friction", "must be >= 0, got " + Num(ground_mu_s_));
    if (g.stiffness && !g.soil_curve.empty())
      Err(g.path, "give either stiffness or soil_curve, not both");
    if (g.stiffness) {
      if (!std::isfinite(*g.stiffness) || *g.stiffness <= 0) {
        Err(g.path + "/stiffness", "must be > 0 (or null for rigid ground), got " + Num(*g.stiffness));
      } else {
        m_.curve_id.push_back("ground soil");
        m_.curves.push_back(Curve::Linear(*g.stiffness));
        m_.ground_soil_curve = static_cast<int>(m_.curves.size()) - 1;
        m_.ground_k_soil = *g.stiffness;
      }
    } else if (!g.soil_curve.empty()) {
      m_.ground_soil_curve = BuildCurve(g.soil_curve, g.path + "/soil_curve", CurveUse::kCrush, 0);
      if (m_.ground_soil_curve >= 0)
        m_.ground_k_soil = CrushDefaultUnloadSlope(m_.curves[m_.ground_soil_curve]);
    }
  }

  void CompileSprings() {
    const int n = static_cast<int>(spec_.springs.size());
    m_.nspring = n;
    std::set<std::string> sids;
    for (int s = 0; s < n; ++s) {
      const SpringSpec& ss = spec_.springs[s];
      const std::string& p = ss.path;
      const std::string who = " (spring \"" + ss.id + "\")";
      if (ss.id.empty()) Err(p + "/id", "missing id");
      else if (!sids.insert(ss.id).second) Err(p + "/id", "duplicate spring id \"" + ss.id + "\"");
      int mi = 0;
      Vec3 off = Vec3::Zero();
      if (!ResolveEnd(ss.at, p + "/at", &mi, &off)) mi = 0;
      if (!Finite3(ss.offset)) Err(p + "/offset", "must be finite numbers" + who);
      off += ToVec(ss.offset);
      int axis = -1;
      Vec3 axis_B = Vec3::UnitZ();
      const std::string& dir = ss.direction;
      if (dir == "ground_normal") {
      } else if (dir.size() <= 2 && !dir.empty() && std::string("xyz").find(dir.back()) != std::string::npos &&
                 (dir.size() == 1 || dir[0] == '-' || dir[0] == '+')) {
        axis = static_cast<int>(std::string("xyz").find(dir.back()));
        axis_B = Vec3::Zero();
        axis_B[axis] = dir[0] == '-' ? -1.0 : 1.0;
      } else {
        Err(p + "/direction", "must be ground_normal or a body axis x, y, z, -x, -y, -z, got \"" + dir + "\"" + who);
      }
      if (!std::isfinite(ss.length) || ss.length < 0)
        Err(p + "/length", "must be >= 0, got " + Num(ss.length) + who);
      int curve = -1, gear = -1;
      double ku = 1;
      if (ss.type == "oleo") {
        gear = CompileOleo(ss, s, who);
        if (gear >= 0) ku = OleoStickStiffness(m_.gear[gear]);
      } else if (ss.type != "crush") {
        Err(p + "/type", "unknown spring type \"" + ss.type + "\" (crush or oleo)" + who);
      } else if (!ss.crush.empty() && ss.stiffness) {
        Err(p, "give either crush or stiffness, not both" + who);
      } else if (!ss.crush.empty()) {
        curve = BuildCurve(ss.crush, p + "/crush", CurveUse::kCrush, ss.stiffness.value_or(0));
      } else if (ss.stiffness) {
        if (!std::isfinite(*ss.stiffness) || *ss.stiffness <= 0) {
          Err(p + "/stiffness", "must be > 0, got " + Num(*ss.stiffness) + who);
        } else {
          m_.curve_id.push_back("spring " + ss.id);
          m_.curves.push_back(Curve::Linear(*ss.stiffness));
          curve = static_cast<int>(m_.curves.size()) - 1;
        }
      } else {
        Err(p, "missing crush curve (or stiffness, or \"type\": \"oleo\")" + who);
      }
      if (curve >= 0) {
        ku = CrushDefaultUnloadSlope(m_.curves[curve]);
        if (ss.unload_stiffness) {
          if (!std::isfinite(*ss.unload_stiffness) || *ss.unload_stiffness <= 0)
            Err(p + "/unload_stiffness", "must be > 0, got " + Num(*ss.unload_stiffness) + who);
          else ku = *ss.unload_stiffness;
        }
        if (!(ku > 0)) {
          Err(p + "/crush", "the crush curve has no stiffness to unload along; give unload_stiffness" + who);
          ku = 1;
        }
      }
      if (!std::isfinite(ss.damping) || ss.damping < 0)
        Err(p + "/damping", "must be >= 0, got " + Num(ss.damping) + who);
      const double mu_k = ss.friction.value_or(m_.ground_mu);
      const double mu_s = ss.static_friction.value_or(ss.friction ? mu_k : std::max(mu_k, ground_mu_s_));
      if (!std::isfinite(mu_k) || mu_k < 0) Err(p + "/friction", "must be >= 0, got " + Num(mu_k) + who);
      if (!std::isfinite(mu_s) || mu_s < 0) Err(p + "/static_friction", "must be >= 0, got " + Num(mu_s) + who);
      else if (mu_s < mu_k) Err(p + "/static_friction", "must be >= the sliding friction " + Num(mu_k) + who);

      m_.spring_id.push_back(ss.id);
      m_.spring_mass.push_back(mi);
      m_.spring_r_B.push_back(off);
      m_.spring_axis.push_back(axis);
      m_.spring_axis_B.push_back(axis_B);
      m_.spring_length.push_back(ss.length);
      m_.spring_curve.push_back(std::max(curve, 0));
      m_.spring_k_unload.push_back(ku);
      m_.spring_c.push_back(ss.damping);
      m_.spring_mu_s.push_back(mu_s);
      m_.spring_mu_k.push_back(mu_k);
      // Stick stiffness: as stiff as the spring itself, so the elastic slip
      // before sliding (μ N / k) is of the order of the elastic crush.
      m_.spring_k_stick.push_back(ku);
      m_.spring_gear.push_back(gear);
    }
    if (m_.curves.empty()) m_.curves.push_back(Curve());
  }

  // Stick stiffness of a strut's ground friction: the tire's stiffest
  // slope, or the gas spring's at full stroke for a rigid wheel.
  double OleoStickStiffness(const OleoStrut& g) const {
    if (g.tire >= 0) return std::max(m_.curves[g.tire].MaxSlopePositive(), 1e-300);
    const double V = g.v0 - g.piston_area * g.stroke;
    return g.n * g.piston_area * g.piston_area * g.p0 * std::pow(g.v0 / V, g.n) / V;
  }

  // An oleo strut (gear.h); returns its index in m_.gear or -1.
  int CompileOleo(const SpringSpec& ss, int spring, const std::string& who) {
    const std::string& p = ss.path;
    if (!ss.crush.empty() || ss.stiffness || ss.unload_stiffness || ss.damping != 0)
      Err(p, "an oleo strut takes no crush, stiffness, unload_stiffness or damping (its load "
             "comes from gas, orifice, seal and tire)" + who);
    if (m_.ground_soil_curve >= 0)
      Err(p + "/type", "an oleo strut on soft ground (ground stiffness or soil_curve) is not "
                       "available" + who);
    if (!ss.oleo) {
      Err(p, "missing the oleo strut's parameters" + who);
      return -1;
    }
    const OleoSpec& o = *ss.oleo;
    const UnitSystem& u = m_.units;
    const size_t errors = d_.size();
    OleoStrut g;
    g.spring = spring;
    auto need = [&](const std::optional<double>& v, const char* key, double* out) {
      if (!v) {
        Err(p + "/" + key, std::string("missing ") + key + who);
      } else if (!std::isfinite(*v) || *v <= 0) {
        Err(p + "/" + key, std::string("must be > 0, got ") + Num(*v) + who);
      } else {
        *out = *v;
      }
    };
    auto opt = [&](const std::optional<double>& v, const char* key, double dflt, bool zero_ok,
                   double* out) {
      *out = dflt;
      if (!v) return;
      if (!std::isfinite(*v) || *v < 0 || (!zero_ok && *v == 0))
        Err(p + "/" + key, std::string("must be ") + (zero_ok ? ">= 0" : "> 0") + ", got " +
                               Num(*v) + who);
      else
        *out = *v;
    };
    need(o.piston_area, "piston_area", &g.piston_area);
    need(o.p0, "p0", &g.p0);
    need(o.v0, "v0", &g.v0);
    need(o.stroke, "stroke", &g.stroke);
    // Defaults in SI, converted: 1 atm outside, hydraulic oil (MIL-PRF-5606,
    // 850 kg/m³), a polytropic exponent of 1.1, the seal friction smoothed
    // over 1 mm/s (docs/gear-and-aero.md).
    opt(o.n, "n", 1.1, false, &g.n);
    opt(o.p_atm, "p_atm", 101325.0 * u.to_m * u.to_m / u.to_N, true, &g.p_atm);
    opt(o.hydraulic_area, "hydraulic_area", g.piston_area, false, &g.hydraulic_area);
    opt(o.oil_density, "oil_density", 850.0 * u.to_m * u.to_m * u.to_m / u.to_kg, false,
        &g.oil_density);
    opt(o.seal_friction, "seal_friction", 0.0, true, &g.seal_friction);
    opt(o.seal_velocity, "seal_velocity", 1e-3 / u.to_m, false, &g.seal_velocity);
    if (g.p0 > 0 && !(g.p0 > g.p_atm))
      Err(p + "/p0", "p0 is the absolute gas pressure: it must exceed p_atm = " + Num(g.p_atm) +
                         ", got " + Num(g.p0) + " (for a gauge pressure give p_atm 0)" + who);
    if (g.v0 > 0 && g.piston_area > 0 && g.stroke > 0 && !(g.v0 > g.piston_area * g.stroke))
      Err(p + "/v0", "the gas volume must stay > 0 at full stroke: v0 = " + Num(g.v0) +
                         " <= piston_area * stroke = " + Num(g.piston_area * g.stroke) + who);
    // Orifice: a constant area or a metering-pin table of stroke.
    if (!o.has_orifice) {
      Err(p + "/orifice", "missing orifice {cd, area or metering_pin}" + who);
    } else {
      const std::string& op = o.orifice_path;
      if (!o.cd) Err(op + "/cd", "missing cd (discharge coefficient)" + who);
      else if (!std::isfinite(*o.cd) || *o.cd <= 0 || *o.cd > 1)
        Err(op + "/cd", "must be in (0, 1], got " + Num(*o.cd) + who);
      else g.cd = *o.cd;
      if (o.orifice_area && o.metering_pin) {
        Err(op, "give either area or metering_pin, not both" + who);
      } else if (o.orifice_area) {
        if (!std::isfinite(*o.orifice_area) || *o.orifice_area <= 0)
          Err(op + "/area", "must be > 0, got " + Num(*o.orifice_area) + who);
        else g.orifice_area = *o.orifice_area;
      } else if (o.metering_pin) {
        const TablePoints& t = *o.metering_pin;
        const std::string mp = op + "/metering_pin";
        bool ok = !t.empty();
        if (t.empty()) Err(mp, "needs at least one [stroke, area] point" + who);
        for (size_t k = 0; k < t.size(); ++k) {
          const std::string kp = mp + "/" + std::to_string(k);
          if (!std::isfinite(t[k][0]) || t[k][0] < 0) {
            Err(kp + "/0", "stroke must be >= 0, got " + Num(t[k][0]) + who);
            ok = false;
          } else if (k > 0 && !(t[k][0] > t[k - 1][0])) {
            Err(kp + "/0", "stroke must increase, got " + Num(t[k][0]) + " after " +
                               Num(t[k - 1][0]) + who);
            ok = false;
          }
          if (!std::isfinite(t[k][1]) || t[k][1] <= 0) {
            Err(kp + "/1", "orifice area must be > 0, got " + Num(t[k][1]) + who);
            ok = false;
          }
        }
        if (ok && t.size() == 1) {
          g.orifice_area = t[0][1];  // one point: a constant area
        } else if (ok) {
          std::vector<CurvePoint> pts;
          for (const auto& q : t) pts.push_back({q[0], q[1]});
          m_.curve_id.push_back("metering pin " + ss.id);
          m_.curves.push_back(Curve::FromPointsAsGiven(pts, Curve::Extrapolation::kHoldLoad));
          g.metering = static_cast<int>(m_.curves.size()) - 1;
        }
      } else {
        Err(op, "missing area or metering_pin" + who);
      }
    }
    // Tire in series: a curve (elastic along it) or a linear stiffness.
    if (o.has_tire) {
      if (!o.tire_curve.empty() && o.tire_stiffness) {
        Err(o.tire_path, "give either a tire curve or a stiffness, not both" + who);
      } else if (!o.tire_curve.empty()) {
        g.tire = BuildCurve(o.tire_curve, o.tire_path, CurveUse::kCrush, 0);
        if (g.tire >= 0 && !(m_.curves[g.tire].MaxSlopePositive() > 0)) {
          Err(o.tire_path, "the tire curve carries no load" + who);
          g.tire = -1;
        }
      } else if (o.tire_stiffness) {
        if (!std::isfinite(*o.tire_stiffness) || *o.tire_stiffness <= 0) {
          Err(o.tire_path + "/stiffness", "must be > 0, got " + Num(*o.tire_stiffness) + who);
        } else {
          m_.curve_id.push_back("tire " + ss.id);
          m_.curves.push_back(Curve::Linear(*o.tire_stiffness));
          g.tire = static_cast<int>(m_.curves.size()) - 1;
        }
      } else {
        Err(o.tire_path, "a tire needs a curve id or {\"stiffness\": k}" + who);
      }
    }
    if (d_.size() != errors) return -1;
    // Bottoming: 100 times the gas spring's stiffness at full stroke unless given.
    const double V = g.v0 - g.piston_area * g.stroke;
    const double k_gas = g.n * g.piston_area * g.piston_area * g.p0 * std::pow(g.v0 / V, g.n) / V;
    opt(o.stop_stiffness, "stop_stiffness", 100.0 * k_gas, false, &g.stop_stiffness);
    m_.gear.push_back(g);
    return static_cast<int>(m_.gear.size()) - 1;
  }

  // In a half model, mass i lies on the plane y = 0 (and was given halved).
  bool HalvedOnPlane(int i) const {
    if (spec_.symmetry != "y=0") return false;
    const Vec3& p = m_.init_p[i];
    return std::abs(p.y()) <= 1e-9 * std::max(1.0, p.norm());
  }

  // A half model ("symmetry": "y=0", docs/gear-and-aero.md): the free masses on the plane
  // y = 0 are held in y, roll and yaw (ComputeAccelerations), which needs a
  // symmetric start. docs/gear-and-aero.md says what the user halves.
  void ApplySymmetry() {
    const std::string& sym = spec_.symmetry;
    if (sym == "none") return;
    if (sym != "y=0") {
      Err("/symmetry", "unknown symmetry \"" + sym + "\" (none or y=0)");
      return;
    }
    m_.half_model = true;
    const InitialSpec& ic = spec_.initial;
    if (ic.velocity[1] != 0)
      Err(ic.path + "/velocity", "a half model (symmetry y=0) needs velocity y = 0, got " +
                                     Num(ic.velocity[1]));
    if (ic.angular_velocity[0] != 0 || ic.angular_velocity[2] != 0)
      Err(ic.path + "/angular_velocity", "a half model (symmetry y=0) turns only in pitch: roll and "
                                         "yaw rates must be 0");
    if (ic.roll_deg != 0 || ic.yaw_deg != 0)
      Err(ic.path + "/attitude_deg", "a half model (symmetry y=0) needs roll = yaw = 0");
    for (int i = 0; i < m_.nmass; ++i) {
      const MassSpec& ms = spec_.masses[i];
      if (!HalvedOnPlane(i)) continue;
      m_.init_p[i].y() = 0;  // on the plane
      if (m_.mass_kind[i] != MassKind::kFree) continue;
      if (ms.products[0] != 0 || ms.products[2] != 0)
        Err(ms.path + "/products", "a mass on the plane of symmetry has Ixy = Iyz = 0, got " +
                                       Num(ms.products[0]) + ", " + Num(ms.products[2]) + " (mass \"" +
                                       ms.id + "\")");
      if (ms.velocity && (*ms.velocity)[1] != 0)
        Err(ms.path + "/velocity", "a mass on the plane of symmetry needs velocity y = 0 (mass \"" +
                                       ms.id + "\")");
      m_.init_v[i].y() = 0;
      m_.mass_on_plane.push_back(i);
    }
  }

  // Initial balance (balance.h): the static equilibrium, or a refusal.
  void Balance() {
    const BalanceReport rep = SolveInitialBalance(m_);
    if (!rep.ok) {
      Err(spec_.initial.path + "/balance", rep.message);
      throw InputError(spec_.file, d_);
    }
    m_.balanced = true;
    m_.balance_iterations = rep.iterations;
    m_.balance_residual_g = rep.residual_g;
    m_.balance_residual_rot_g = rep.residual_rot_g;
    m_.balance_path_deceleration = rep.path_deceleration;
  }

  // Attitude, velocity and height of the whole model (docs/model-format.md,
  // "initial").
  void ApplyInitialConditions() {
    const InitialSpec& ic = spec_.initial;
    // Not built yet: refuse rather than run something else than asked.
    for (const auto* v : {&ic.velocity, &ic.angular_velocity})
      if (!Finite3(*v)) Err(ic.path, "initial velocities must be finite");
    if (!std::isfinite(ic.roll_deg) || !std::isfinite(ic.pitch_deg) || !std::isfinite(ic.yaw_deg))
      Err(ic.path + "/attitude_deg", "angles must be finite");
    const Quat q_att = QuatFromEuler321(ic.roll_deg * kDegToRad, ic.pitch_deg * kDegToRad,
                                        ic.yaw_deg * kDegToRad);
    const Mat3 R = q_att.toRotationMatrix();
    double mt = 0;
    Vec3 cg = Vec3::Zero();
    for (int i = 0; i < m_.nmass; ++i) {
      if (m_.mass_kind[i] != MassKind::kFree) continue;
      mt += m_.mass_m[i];
      cg += m_.mass_m[i] * m_.init_p[i];
    }
    if (mt > 0) cg /= mt;
    const Vec3 w_B = ToVec(ic.angular_velocity);
    const Vec3 w_W = R * w_B;
    const Vec3 v0 = ToVec(ic.velocity);
    for (int i = 0; i < m_.nmass; ++i) {
      if (m_.mass_kind[i] != MassKind::kFree) continue;
      m_.init_p[i] = cg + R * (m_.init_p[i] - cg);
      m_.init_q[i] = q_att;
      m_.init_w_B[i] = w_B;
      m_.init_v[i] = v0 + w_W.cross(m_.init_p[i] - cg);
      // A mass's own velocity overrides the model's (tests, sled masses).
      if (spec_.masses[i].velocity) m_.init_v[i] = ToVec(*spec_.masses[i].velocity);
    }
    // Beam frames need no change: stored in body axes, and every free body
    // turns by the same q_att, so q_BE0 = q_att⁻¹ (q_att q_WE) = q_WE.
    for (int s = 0; s < m_.nspring; ++s) {
      const int mi = m_.spring_mass[s];
      const Vec3 attach = m_.init_p[mi] + m_.init_q[mi] * m_.spring_r_B[s];
      const Vec3 d = m_.spring_axis[s] < 0 ? m_.ground_normal : Vec3(m_.init_q[mi] * m_.spring_axis_B[s]);
      spring_tips_.push_back(attach + m_.spring_length[s] * d);
    }
    if (ic.height) {
      if (!std::isfinite(*ic.height)) {
        Err(ic.path + "/height", "must be finite");
        return;
      }
      // Lowest point (spring tips where there are springs, else the masses
      // and nodes) clears the ground plane by `height` along its normal.
      double lowest = -1e300;
      const Vec3& n = m_.ground_normal;
      auto consider = [&](const Vec3& pt) { lowest = std::max(lowest, n.dot(pt)); };
      if (!ic.height_of.empty()) {
        auto it = mass_index_.find(ic.height_of);
        if (it == mass_index_.end()) Err(ic.path + "/height_of", "unknown mass \"" + ic.height_of + "\"");
        else consider(m_.init_p[it->second]);
      } else if (!spring_tips_.empty()) {
        for (const Vec3& t : spring_tips_) consider(t);
      } else {
        for (int i = 0; i < m_.nmass; ++i)
          if (m_.mass_kind[i] == MassKind::kFree) consider(m_.init_p[i]);
        for (int k = 0; k < m_.nnode; ++k) {
          const int mi = m_.node_mass[k];
          if (mi >= 0 && m_.mass_kind[mi] == MassKind::kFree)
            consider(m_.init_p[mi] + m_.init_q[mi] * m_.node_offset_B[k]);
        }
      }
      if (lowest > -1e299) {
        // Move along ground z so the normal distance becomes -height.
        const double shift = (-*ic.height - lowest) / n.z();
        for (int i = 0; i < m_.nmass; ++i)
          if (m_.mass_kind[i] == MassKind::kFree) m_.init_p[i].z() += shift;
      }
    }
  }

  const ModelSpec& spec_;
  Model m_;
  Diagnostics d_;
  std::set<std::string> ids_;
  std::map<std::string, int> mass_index_, node_index_;
  std::vector<Vec3> spring_tips_;
  std::vector<BeamConstants> beam_constants_;  // per beam, for PackBeamBlocks
  double ground_mu_s_ = 0;
};

}  // namespace

Model Compile(const ModelSpec& spec) {
  Compiler c(spec);
  return c.Run();
}

}  // namespace openkrash
