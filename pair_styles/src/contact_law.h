/* ----------------------------------------------------------------------
   tropdem — the physics of one sphere–sphere contact, as plain functions over plain structs.

   Coarse law = PFC "rrlinear" (seed Eqs. 1–8), fine law = PFC "arrlinear" (Eqs. 1–10):
     K_n = E_mod pi r^2 / (R_i + R_j), r = min(R_i, R_j)          (Eq. 2)
     K_s = K_n / kratio
     f_n = K_n delta for delta > 0, never tensile                   (Eq. 1)
     f_s <- rot(f_s) + K_s du_s,  |f_s| <= mu f_n                   (Eqs. 3-4)
     R_m = R_i R_j / (R_i + R_j),  K_r = K_s R_m^2                  (Eqs. 5-6)
     M_r <- rot(M_r) + K_r dtheta_b,  |M_r| <= mu_r f_n R_m         (Eqs. 7-8)
     fine only: F_a = F0 (g <= 0), F0 (1 - g/D0) (0 < g < D0), 0    (Eqs. 9-10)
   Caps use the linear normal force only. Shear force and rolling moment are reset to zero when
   the linear contact opens (PFC resetForcesAndMoments). Optional viscous dashpots (critical
   damping ratios beta_n, beta_s; off by default) act on top and are not part of the caps.

   Conventions (documented in doc/pair_granular_tropdem.md):
     n     unit normal from particle i to particle j; gap g = |x_j - x_i| - R_i - R_j
     force returned = force on i (j receives the opposite)
     shear history  = tangential spring force on i        (odd under i <-> j)
     rolling history = rolling moment on i                (odd under i <-> j: M_j = -M_i)
   The lever from a centre to the contact point is R - delta/2 (contact point midway in the
   overlap, as PFC); relative velocities and shear torques both use it (PairState::radius_lever
   switches the velocity lever to R, as LAMMPS' pair granular has it).
   No LAMMPS types, no I/O: the pair style, single() and the unit tests share these formulas.
------------------------------------------------------------------------- */
#ifndef TROPDEM_CONTACT_LAW_H
#define TROPDEM_CONTACT_LAW_H

#include <cmath>
#include <type_traits>

// The law is evaluated inside the pair style's neighbour loop: force it inline there (a shared
// object built with -fPIC would otherwise call it through the PLT and return the whole
// ContactResult through memory; inlined, the fields the loop does not read are never stored).
#if defined(__GNUC__)
#define TROPDEM_INLINE inline __attribute__((always_inline))
#else
#define TROPDEM_INLINE inline
#endif

namespace tropdem {

enum Phase { PHASE_NONE = 0, PHASE_COARSE = 1, PHASE_FINE = 2 };

// One parameter set (coarse or fine). f0 = d0 = 0 means no attraction.
// Table 2 of the seed paper (Mohamed et al. 2023): the default parameter sets. The one copy
// in the code; decks/common/defaults.in and the pair's manual page are checked against it
// (tests/plugin/test_layouts.py).
namespace table2 {
  constexpr double EMOD_COARSE = 370e6;    // Pa
  constexpr double KRATIO_COARSE = 1.0;
  constexpr double MU_COARSE = 0.4;
  constexpr double MUR_COARSE = 0.7;
  constexpr double EMOD_FINE = 30e6;    // Pa
  constexpr double KRATIO_FINE = 1.0;
  constexpr double MU_FINE = 0.4;
  constexpr double MUR_FINE = 0.37;
  constexpr double F0_FINE = 1.5;      // N
  constexpr double D0_FINE = 0.5e-3;   // m
}    // namespace table2

// The fields of LawParams: the one list that declares them, names their pair_coeff keywords
// (contact_params.cpp) and orders them in the restart file (pair_granular_tropdem.cpp).
//   X(field, initial value, must be > 0 (else >= 0), fine set only)
//   emod   Pa, stress-like modulus of Eq. 2       kratio  K_n / K_s
//   mu     sliding friction coefficient           mur     rolling friction coefficient
//   f0     N, attraction at contact               d0      m, attraction range beyond contact
//   betan  normal dashpot, fraction of critical damping
//   betas  shear dashpot, fraction of critical damping
#define TROPDEM_LAW_FIELDS(X)    \
  X(emod, 0.0, true, false)      \
  X(kratio, 1.0, true, false)    \
  X(mu, 0.0, false, false)       \
  X(mur, 0.0, false, false)      \
  X(f0, 0.0, false, true)        \
  X(d0, 0.0, false, true)        \
  X(betan, 0.0, false, false)    \
  X(betas, 0.0, false, false)

struct LawParams {
#define TROPDEM_LAW_FIELD_DECL(name, init, positive, fine_only) double name = init;
  TROPDEM_LAW_FIELDS(TROPDEM_LAW_FIELD_DECL)
#undef TROPDEM_LAW_FIELD_DECL
  // interaction range beyond touching (m)
  double range() const { return (f0 > 0.0) ? d0 : 0.0; }
  // does the law read PairView::meff?
  bool has_dashpots() const { return betan > 0.0 || betas > 0.0; }
};

// Per-contact state carried from step to step (what the contact memory stores).
struct ContactHistory {
  double fs[3];    // N, shear spring force on i
  double mr[3];    // N m, rolling moment on i
};
constexpr int HISTORY_SIZE = 6;    // doubles of ContactHistory
constexpr double CAP_TOL = 1e-12;  // relative tolerance of the slip flags

// Geometry and kinematics of a pair at the current step.
struct PairState {
  double n[3];        // unit normal i -> j
  double dist;        // m, centre distance
  double ri, rj;      // m, radii
  double vi[3], vj[3];    // m/s, centre velocities
  double wi[3], wj[3];    // rad/s, angular velocities
  double meff;        // kg, m_i m_j / (m_i + m_j) (only read by dashpots: may be left unset
                      //  when p.betan == p.betas == 0, see has_dashpots())
  // relative velocity from the full radii instead of the contact-point levers, as LAMMPS'
  // pair granular does (its shear torque still uses R - delta/2)
  bool radius_lever = false;
  // m/s, affine relative velocity of j with respect to i from a deforming box whose atoms are
  // remapped by position (fix deform remap x): L (x_j - x_i), L the box's velocity gradient
  double vbox[3] = {0.0, 0.0, 0.0};

  struct PairView view() const;
};

/* The pair as the law reads it (contact_eval): the fields of PairState, the vectors by
   pointer, so that the neighbour loop can point into LAMMPS' v and omega rows instead of
   copying them (PairState::view() points into the state's own arrays). vbox: nullptr for
   none. */
struct PairView {
  const double *n;                 // unit normal i -> j
  double dist;                     // m, centre distance
  double ri, rj;                   // m, radii
  const double *vi, *vj;           // m/s, centre velocities
  const double *wi, *wj;           // rad/s, angular velocities
  double meff;                     // kg (read by the dashpots only)
  bool radius_lever;               // PairState::radius_lever
  const double *vbox;              // m/s, PairState::vbox, or nullptr
};

inline PairView PairState::view() const
{
  return PairView{n, dist, ri, rj, vi, vj, wi, wj, meff, radius_lever, vbox};
}

// Everything a step of the law produces (also what single() reports).
struct ContactResult {
  double force[3] = {0, 0, 0};      // N, total force on i
  double torque_i[3] = {0, 0, 0};   // N m, torque on i
  double torque_j[3] = {0, 0, 0};   // N m, torque on j
  double gap = 0.0;                 // m
  double fn = 0.0;                  // N, linear normal force (>= 0)
  double fa = 0.0;                  // N, attraction magnitude
  double fs[3] = {0, 0, 0};         // N, tangential force on i (spring + dashpot)
  double mr[3] = {0, 0, 0};         // N m, rolling moment on i
  bool sliding = false;
  bool rolling_slip = false;
  bool interacting = false;         // any force acts
};

inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double len3(const double *a) { return std::sqrt(dot3(a, a)); }
inline void cross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Eq. 2: K_n = E_mod pi r^2 / (R_i + R_j), r = min(R_i, R_j)
inline double normal_stiffness(const LawParams &p, double ri, double rj)
{
  const double r = (ri < rj) ? ri : rj;
  return p.emod * M_PI * r * r / (ri + rj);
}

// Eqs. 9-10: attraction magnitude at gap g (g <= 0: full F0).
inline double attraction(const LawParams &p, double gap)
{
  if (p.f0 <= 0.0) return 0.0;
  if (gap <= 0.0) return p.f0;
  if (gap >= p.d0) return 0.0;
  return p.f0 * (1.0 - gap / p.d0);
}

// Turn a tangential vector stored in an earlier tangent plane into the current one, keeping
// its magnitude (the rigid rotation of PFC/LAMMPS to first order in the normal's rotation).
TROPDEM_INLINE void rotate_into_plane(double *v, const double *n)
{
  const double vn = dot3(v, n);
  if (vn == 0.0) return;
  const double mag2 = dot3(v, v);
  for (int k = 0; k < 3; k++) v[k] -= vn * n[k];
  const double proj2 = dot3(v, v);
  if (proj2 > 0.0) {
    const double s = std::sqrt(mag2 / proj2);
    for (int k = 0; k < 3; k++) v[k] *= s;
  }
}

inline void clear_history(ContactHistory &h)
{
  for (int k = 0; k < 3; k++) h.fs[k] = h.mr[k] = 0.0;
}

// What the pair style's neighbour loop needs of a step (a subset of ContactResult).
struct ContactForce {
  double force[3];       // N, total force on i
  double torque_i[3];    // N m, torque on i
  double torque_j[3];    // N m, torque on j
  double gap;            // m
  bool interacting;      // any force acts
};

/* One time step of the law for the pair `s` (PairView): the affine relative velocity s.vbox
   (nullptr: none), which the velocities do not carry (PairState::vbox), enters the relative
   velocity at the contact point, hence the shear increment and the dashpots; the rolling
   increment is built from the angular velocities only, which a box remap does not change.
   Writes `out`: a ContactResult gets every field, a ContactForce what the neighbour loop needs
   (the other values are not stored). contact_step() below is the PairState form. */
template <class Out>
TROPDEM_INLINE void contact_eval(const LawParams &p, const PairView &s, ContactHistory &h,
                                 double dt, bool advance, Out &out)
{
  constexpr bool FULL = std::is_same<Out, ContactResult>::value;
  const double *const n = s.n;
  const double dist = s.dist, ri = s.ri, rj = s.rj, meff = s.meff;
  const double *const vi = s.vi, *const vj = s.vj, *const wi = s.wi, *const wj = s.wj;
  const double *const vbox = s.vbox;
  const bool radius_lever = s.radius_lever;
  out.gap = dist - ri - rj;
  const double delta = -out.gap;

  const double fa = attraction(p, out.gap);
  if constexpr (FULL) out.fa = fa;
  if (delta <= 0.0) {
    // open linear contact: springs return to zero; only attraction can act
    if (advance) clear_history(h);
    for (int k = 0; k < 3; k++) out.force[k] = fa * n[k];
    if constexpr (!FULL)
      for (int k = 0; k < 3; k++) out.torque_i[k] = out.torque_j[k] = 0.0;
    out.interacting = fa > 0.0;
    return;
  }
  out.interacting = true;

  const double kn = normal_stiffness(p, ri, rj);
  const double ks = (p.kratio == 1.0) ? kn : kn / p.kratio;    // x / 1 == x: skip the division
  const double ai = ri - 0.5 * delta;    // centre -> contact point levers
  const double aj = rj - 0.5 * delta;
  const double fn = kn * delta;
  if constexpr (FULL) out.fn = fn;

  // velocity of j relative to i at the contact point
  const double li = radius_lever ? ri : ai, lj = radius_lever ? rj : aj;
  double wxn_i[3], wxn_j[3], vrel[3];
  cross3(wi, n, wxn_i);
  cross3(wj, n, wxn_j);
  for (int k = 0; k < 3; k++) vrel[k] = (vj[k] - lj * wxn_j[k]) - (vi[k] + li * wxn_i[k]);
  if (vbox)
    for (int k = 0; k < 3; k++) vrel[k] += vbox[k];
  const double vn = dot3(vrel, n);    // > 0: separating
  double vt[3];
  for (int k = 0; k < 3; k++) vt[k] = vrel[k] - vn * n[k];

  // shear spring: j's relative tangential motion drags i along
  double fs[3] = {h.fs[0], h.fs[1], h.fs[2]};
  rotate_into_plane(fs, n);
  if (advance)
    for (int k = 0; k < 3; k++) fs[k] += ks * vt[k] * dt;
  const double fscap = p.mu * fn;
  const double fsmag = len3(fs);
  if (fsmag > fscap) {
    const double r = (fsmag > 0.0) ? fscap / fsmag : 0.0;
    for (int k = 0; k < 3; k++) fs[k] *= r;
  }
  // at the cap (a spring stored at the cap is still sliding when read back without advance)
  const bool sliding = fsmag > 0.0 && fsmag >= fscap * (1.0 - CAP_TOL);
  if constexpr (FULL) out.sliding = sliding;

  // rolling: bend part of the relative rotation of j with respect to i (no twist)
  const double rm = ri * rj / (ri + rj);
  const double kr = ks * rm * rm;
  double dth[3];
  for (int k = 0; k < 3; k++) dth[k] = (wj[k] - wi[k]) * dt;
  const double dtw = dot3(dth, n);
  double mr[3] = {h.mr[0], h.mr[1], h.mr[2]};
  rotate_into_plane(mr, n);
  if (advance)
    for (int k = 0; k < 3; k++) mr[k] += kr * (dth[k] - dtw * n[k]);
  const double mrcap = p.mur * fn * rm;
  const double mrmag = len3(mr);
  if (mrmag > mrcap) {
    const double r = (mrmag > 0.0) ? mrcap / mrmag : 0.0;
    for (int k = 0; k < 3; k++) mr[k] *= r;
  }
  if constexpr (FULL) out.rolling_slip = mrmag > 0.0 && mrmag >= mrcap * (1.0 - CAP_TOL);

  if (advance) {
    for (int k = 0; k < 3; k++) {
      h.fs[k] = fs[k];
      h.mr[k] = mr[k];
    }
  }

  // optional dashpots (PFC dashpot mode 0 in the normal direction; the shear dashpot is off
  // while the contact slides so that the tangential force never exceeds the Coulomb cap)
  double fnd = 0.0, fsd[3] = {0.0, 0.0, 0.0};
  if (p.betan > 0.0) fnd = 2.0 * p.betan * std::sqrt(meff * kn) * vn;
  if (p.betas > 0.0 && !sliding)
    for (int k = 0; k < 3; k++) fsd[k] = 2.0 * p.betas * std::sqrt(meff * ks) * vt[k];

  double fst[3];
  for (int k = 0; k < 3; k++) {
    fst[k] = fs[k] + fsd[k];
    out.force[k] = (-fn + fnd + fa) * n[k] + fst[k];
  }
  if constexpr (FULL)
    for (int k = 0; k < 3; k++) {
      out.fs[k] = fst[k];
      out.mr[k] = mr[k];
    }

  // torques: shear force applied at the contact point, plus the rolling couple
  double nxf[3];
  cross3(n, fst, nxf);
  for (int k = 0; k < 3; k++) {
    out.torque_i[k] = ai * nxf[k] + mr[k];
    out.torque_j[k] = aj * nxf[k] - mr[k];
  }
}

/* One time step of the law. With `advance` the springs take this step's increments and `h` is
   updated in place; without it (single(), and the set-up force evaluation of a run, which must
   reproduce the force of the step that stored the history) the stored springs are used as they
   are and `h` is left alone. */
TROPDEM_INLINE ContactResult contact_step(const LawParams &p, const PairState &s,
                                          ContactHistory &h, double dt, bool advance = true)
{
  ContactResult out;
  contact_eval(p, s.view(), h, dt, advance, out);
  return out;
}

}    // namespace tropdem

#endif
