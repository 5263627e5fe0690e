/* ----------------------------------------------------------------------
   tropdem — pair_style granular/tropdem, see pair_granular_tropdem.h and
   doc/pair_granular_tropdem.md
------------------------------------------------------------------------- */
#include "pair_granular_tropdem.h"
#include "requirements.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_contact_memory.h"
#include "fix_contact_registry.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>
#include <utility>

using namespace LAMMPS_NS;
using namespace tropdem;

static const char MEMORY_ID[] = "TROPDEM_MEMORY";
static const char REGISTRY_ID[] = "TROPDEM_REGISTRY";

// history slot: shear force (3), rolling moment (3), phase; the partner's copy of the two
// vectors on i is the negated vector on j (F_j = -F_i, M_j = -M_i), the phase is shared
static constexpr int SLOT_PHASE = HISTORY_SIZE;
static constexpr int SLOT_SIZE = HISTORY_SIZE + 1;

/* ---------------------------------------------------------------------- */

PairGranularTropdem::PairGranularTropdem(LAMMPS *lmp) :
    Pair(lmp), phase_rule(RULE_REGISTRY), ntp1(0), radius_lever(false), rephase(false),
    affine_mode(AFFINE_AUTO), hprev_step(-1), hprev_valid(false), affine_on(false),
    affine_groupbit(1), cmem(nullptr), registry_(nullptr)
{
  for (int k = 0; k < 6; k++) hprev[k] = hdot[k] = 0.0;
  single_enable = 1;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;    // newton-off list: ev_tally splits ghost pairs
  finitecutflag = 1;
  centroidstressflag = CENTROID_SAME;
  single_extra = NSINGLE;
  svector = new double[NSINGLE];
}

PairGranularTropdem::~PairGranularTropdem()
{
  delete[] svector;
  if (copymode) return;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  if (modify->get_fix_by_id(MEMORY_ID)) modify->delete_fix(MEMORY_ID);
  if (modify->get_fix_by_id(REGISTRY_ID)) modify->delete_fix(REGISTRY_ID);
}

void PairGranularTropdem::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  ntp1 = n;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  params.assign((size_t) n * n, table2_defaults());
  maxrad.assign(n, 0.0);
}

namespace {
// Comm::multi_reduce (set by `comm_modify reduce/multi`, never cleared) is protected and has no
// accessor; a class derived from Comm may name it, which gives a pointer to that member of
// Comm (standard C++, the layout is that of the public comm.h the plugin is built against)
struct CommReduceFlag : Comm {
  static int Comm::*member() { return &CommReduceFlag::multi_reduce; }
};

// the value of a keyword that takes one of a few names; an unknown name is an error listing them
int keyword_choice(Error *error, const char *keyword, const char *value,
                   std::initializer_list<std::pair<const char *, int>> options)
{
  std::string names;
  for (const auto &o : options) {
    if (strcmp(value, o.first) == 0) return o.second;
    names += (names.empty() ? "" : ", ") + std::string(o.first);
  }
  error->all(FLERR, "pair_style granular/tropdem: '{} {}' is not one of {}", keyword, value, names);
  return -1;
}
}    // namespace

/* ----------------------------------------------------------------------
   pair_style granular/tropdem [phase registry|coarse|fine] [kinematics pfc|granular]
                               [affine auto|yes|no]
------------------------------------------------------------------------- */

void PairGranularTropdem::settings(int narg, char **arg)
{
  tropdem::require_si(lmp, "pair_style granular/tropdem");
  tropdem::require_spheres(lmp, "pair_style granular/tropdem", true);
  int rule = RULE_REGISTRY;
  radius_lever = false;
  affine_mode = AFFINE_AUTO;
  for (int iarg = 0; iarg < narg; iarg += 2) {
    const bool phase = strcmp(arg[iarg], "phase") == 0;
    const bool affine = strcmp(arg[iarg], "affine") == 0;
    if (!phase && !affine && strcmp(arg[iarg], "kinematics") != 0)
      error->all(FLERR,
                 "pair_style granular/tropdem: unknown keyword '{}' (expected 'phase', "
                 "'kinematics' or 'affine')",
                 arg[iarg]);
    if (iarg + 1 >= narg)
      error->all(FLERR, "pair_style granular/tropdem: missing value after '{}'", arg[iarg]);
    const char *value = arg[iarg + 1];
    if (phase)
      rule = keyword_choice(error, "phase", value,
                            {{"registry", RULE_REGISTRY}, {"coarse", RULE_COARSE},
                             {"fine", RULE_FINE}});
    else if (affine)
      affine_mode = keyword_choice(error, "affine", value,
                                   {{"auto", AFFINE_AUTO}, {"yes", AFFINE_YES}, {"no", AFFINE_NO}});
    else
      radius_lever = keyword_choice(error, "kinematics", value, {{"pfc", 0}, {"granular", 1}});
  }
  if (rule != phase_rule) rephase = true;
  phase_rule = rule;
}

/* ----------------------------------------------------------------------
   pair_coeff I J [coarse keywords...] [fine keywords...]
------------------------------------------------------------------------- */

void PairGranularTropdem::coeff(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "pair_coeff granular/tropdem: expected 'pair_coeff I J ...'");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  ParamPair p = table2_defaults();
  parse_param_blocks(lmp, "granular/tropdem", narg - 2, &arg[2], p);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = (jlo > i ? jlo : i); j <= jhi; j++) {
      pp(i, j) = p;
      pp(j, i) = p;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "pair_coeff granular/tropdem: no type pair matches");
  rephase = true;
}

/* ---------------------------------------------------------------------- */

void PairGranularTropdem::ensure_fixes()
{
  if (!cmem) {
    cmem = dynamic_cast<FixContactMemory *>(modify->get_fix_by_id(MEMORY_ID));
    if (!cmem)
      cmem = dynamic_cast<FixContactMemory *>(
          modify->add_fix(fmt::format("{} all TROPDEM/MEMORY {}", MEMORY_ID, SLOT_SIZE), 1));
    std::vector<double> parity(SLOT_SIZE, -1.0);
    parity[SLOT_PHASE] = 1.0;
    cmem->set_parity(parity);
  }
  if (!registry_) {
    registry_ = dynamic_cast<FixContactRegistry *>(modify->get_fix_by_id(REGISTRY_ID));
    if (!registry_)
      registry_ = dynamic_cast<FixContactRegistry *>(
          modify->add_fix(fmt::format("{} all TROPDEM/REGISTRY", REGISTRY_ID), 1));
  }
}

FixContactRegistry *PairGranularTropdem::registry()
{
  ensure_fixes();
  return registry_;
}

void PairGranularTropdem::init_style()
{
  tropdem::require_spheres(lmp, "pair_style granular/tropdem", true);
  if (!comm->ghost_velocity)
    error->all(FLERR, "Pair granular/tropdem requires ghost velocities: use 'comm_modify vel yes'");
  // reduce/multi cuts each size collection's ghost cut-off to its interactions with equal or
  // smaller collections: enough for a newton-on list, where the pair of a large and a small
  // sphere on two ranks is computed where the small one is owned, but the newton-off list
  // below computes it on both ranks, so the rank owning the large sphere would miss the small
  // ghosts touching it (wrong forces, no warning from LAMMPS)
  if (comm->mode == Comm::MULTI && comm->*CommReduceFlag::member())
    error->all(FLERR,
               "Pair granular/tropdem does not support 'comm_modify reduce/multi' (the ghost "
               "cut-offs it reduces miss small spheres touching a large one on another rank): "
               "use 'comm_modify mode multi' without reduce/multi");

  // half list with newton off: every pair with an owned atom is in that atom's own list, so
  // each contact's history lives on the rank that owns it (see fix_contact_memory.h)
  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_NEWTON_OFF);

  ensure_fixes();

  // largest radius per type sets the type-pair cutoffs (ghost communication)
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->radius[i] > local[atom->type[i]]) local[atom->type[i]] = atom->radius[i];
  MPI_Allreduce(local.data(), maxrad.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  double range = 0.0;
  range_tab.assign((size_t) (ntypes + 1) * (ntypes + 1), 0.0);
  range_any.assign(ntypes + 1, 0);
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      if (!setflag[i < j ? i : j][i < j ? j : i]) continue;
      range_tab[(size_t) i * (ntypes + 1) + j] = rule_range(i, j);
      if (rule_range(i, j) > range) range = rule_range(i, j);
      if (rule_range(i, j) != 0.0) range_any[i] = 1;
    }
  cmem->set_range(range);
}

void PairGranularTropdem::init_list(int, NeighList *ptr)
{
  list = ptr;
  cmem->set_list(ptr);
}

double PairGranularTropdem::rule_range(int itype, int jtype) const
{
  const ParamPair &p = pp(itype, jtype);
  if (registry_ && registry_->recording()) return p.coarse.range();
  switch (phase_rule) {
    case RULE_COARSE:
      return p.coarse.range();
    case RULE_FINE:
      return p.fine.range();
    default:
      return p.range();
  }
}

double PairGranularTropdem::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair coeffs are not set (pair_coeff {} {})", i, j);
  return maxrad[i] + maxrad[j] + range_of(i, j);
}

int PairGranularTropdem::decide_phase(int i, tagint jtag) const
{
  if (registry_->recording()) return PHASE_COARSE;    // the paper relaxes a cohesionless packing
  switch (phase_rule) {
    case RULE_COARSE:
      return PHASE_COARSE;
    case RULE_FINE:
      return PHASE_FINE;
    default:
      return registry_->contains(i, jtag) ? PHASE_COARSE : PHASE_FINE;
  }
}

/* ----------------------------------------------------------------------
   Affine motion of a deforming box. fix deform (and deform/pressure) with `remap x` (LAMMPS'
   default) change the box at the end of a step and map every atom of its group with it,
   keeping its scaled coordinates: x -> H_new H_old^-1 x (+ a shift). The velocities are not
   changed, so they are the deviations from that affine field and the relative velocity of a
   pair misses the affine part of its relative motion. For any pair, image or not, the branch
   vector d = x_j - x_i = H (lambda_j - lambda_i) (+ H n for an image across the boundary,
   n integer) is mapped the same way, d -> H_new H_old^-1 d: the missing relative displacement
   of the step is (H_new - H_old) H_new^-1 d to first order in the box change, i.e. a relative
   velocity L d with L = (dH/dt) H^-1 applied to the current branch vector. The box change is
   measured here (h now minus h at the last evaluation), not read from domain->h_rate, which
   fix deform leaves unset for its `volume` dimensions. The change of the end of one step is
   counted at the next force evaluation, across runs and restart files (hprev is in the
   restart), so a resumed run sees the same increments as an uninterrupted one.
   With `remap v` the atoms are not remapped (no affine term) and LAMMPS adds the box rate to
   the velocity of ghost images across the periodic boundary, which gives image pairs their
   relative motion by itself.
------------------------------------------------------------------------- */

void PairGranularTropdem::update_affine(bool advance)
{
  const double *h = domain->h;
  affine_on = false;
  if (!advance) {
    // set-up: a new run at the step the springs were last advanced continues the old one (its
    // last box change is still to be counted); otherwise (first run, reset_timestep,
    // read_restart of an older state) the box is taken as it is
    if (!hprev_valid || hprev_step != update->ntimestep) {
      for (int k = 0; k < 6; k++) hprev[k] = h[k];
      hprev_valid = true;
      hprev_step = update->ntimestep;
    }
    for (int k = 0; k < 6; k++) hdot[k] = 0.0;
    return;
  }
  const double dt = update->dt;
  bool changed = false;
  for (int k = 0; k < 6; k++) {
    hdot[k] = (h[k] - hprev[k]) / dt;
    if (h[k] != hprev[k]) changed = true;
    hprev[k] = h[k];
  }
  hprev_valid = true;
  hprev_step = update->ntimestep;
  if (!changed || affine_mode == AFFINE_NO) return;

  affine_groupbit = 1;    // group all
  if (affine_mode == AFFINE_AUTO) {
    // domain->deform_flag / deform_vremap are set by Domain::init from the fixes defined
    if (!domain->deform_flag || domain->deform_vremap) return;
    const auto deform = modify->get_fix_by_style("^deform");
    if (deform.empty()) return;
    affine_groupbit = deform.front()->groupbit;
  }
  affine_on = true;
}

inline bool PairGranularTropdem::box_velocity(int i, int j, const double *del, double *vb) const
{
  if (!affine_on) return false;
  if (affine_groupbit != 1) {
    const int *mask = atom->mask;
    if (!(mask[i] & affine_groupbit) || !(mask[j] & affine_groupbit)) return false;
  }
  // lambda = H^-1 del (upper triangular, Voigt order xx yy zz yz xz xy), vb = dH/dt lambda
  const double *hi = domain->h_inv;
  const double l0 = hi[0] * del[0] + hi[5] * del[1] + hi[4] * del[2];
  const double l1 = hi[1] * del[1] + hi[3] * del[2];
  const double l2 = hi[2] * del[2];
  vb[0] = hdot[0] * l0 + hdot[5] * l1 + hdot[4] * l2;
  vb[1] = hdot[1] * l1 + hdot[3] * l2;
  vb[2] = hdot[2] * l2;
  return true;
}

inline void PairGranularTropdem::fill_state(int i, int j, double r, const double *del,
                                            PairState &s, bool meff) const
{
  double **v = atom->v, **omega = atom->omega;
  const double *rmass = atom->rmass;
  const double rinv = 1.0 / r;
  for (int k = 0; k < 3; k++) {
    s.n[k] = del[k] * rinv;
    s.vi[k] = v[i][k];
    s.vj[k] = v[j][k];
    s.wi[k] = omega[i][k];
    s.wj[k] = omega[j][k];
  }
  s.dist = r;
  s.ri = atom->radius[i];
  s.rj = atom->radius[j];
  // only the dashpots read it: skip the division when they are off
  s.meff = meff ? rmass[i] * rmass[j] / (rmass[i] + rmass[j]) : 0.0;
  s.radius_lever = radius_lever;
  if (!box_velocity(i, j, del, s.vbox))
    for (int k = 0; k < 3; k++) s.vbox[k] = 0.0;
}

/* ----------------------------------------------------------------------
   The neighbour loop. It reads the per-atom arrays through their first row (LAMMPS allocates
   them contiguously), keeps i's force and torque in registers, walks i's history slots with a
   pointer and tests a pair against its range before anything else: a neighbour out of range
   costs x_j, R_j (type_j only if the type row has a range beyond contact) and the phase word
   of its slot. The law (contact_eval, the core of contact_step) is inlined; its PairView
   points into v and omega in place. Same floating-point operations in the same order as through fill_state() and
   contact_step(): bitwise the same forces.
------------------------------------------------------------------------- */

void PairGranularTropdem::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  if (!cmem->slots_valid())
    error->one(FLERR, "Pair granular/tropdem: contact memory is out of step with the neighbor list");

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const bool advance = !update->setupflag;
  update_affine(advance);
  if (inum == 0) {    // no owned atoms: the per-atom arrays may not even be allocated
    rephase = false;
    return;
  }

  const double *const x0 = atom->x[0];
  const double *const v0 = atom->v[0];
  const double *const w0 = atom->omega[0];
  const double *const rmass = atom->rmass;
  double *const f0 = atom->f[0];
  double *const t0 = atom->torque[0];
  const double *const radius = atom->radius;
  const int *const type = atom->type;
  const tagint *const tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const bool recording = registry_->recording();
  const bool redo = rephase;
  const bool lever = radius_lever;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int jnum = numneigh[i];
    if (jnum == 0) continue;
    const int itype = type[i];
    const double radi = radius[i];
    const double xi[3] = {x0[3 * i], x0[3 * i + 1], x0[3 * i + 2]};
    const int *jlist = firstneigh[i];
    const double *range_row = &range_tab[(size_t) itype * ntp1];
    const bool any_range = range_any[itype] != 0;
    const ParamPair *prow = &params[(size_t) itype * ntp1];
    double *h = cmem->slot(i, 0);
    double fi[3] = {f0[3 * i], f0[3 * i + 1], f0[3 * i + 2]};
    double ti[3] = {t0[3 * i], t0[3 * i + 1], t0[3 * i + 2]};

    for (int jj = 0; jj < jnum; jj++, h += SLOT_SIZE) {
      const int j = jlist[jj] & NEIGHMASK;

      // del from i to j
      const double del[3] = {x0[3 * j] - xi[0], x0[3 * j + 1] - xi[1], x0[3 * j + 2] - xi[2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      const double lim = any_range ? radi + radius[j] + range_row[type[j]] : radi + radius[j];
      if (rsq >= lim * lim) {
        if (h[SLOT_PHASE] != 0.0) std::memset(h, 0, SLOT_SIZE * sizeof(double));
        continue;
      }

      int phase = (int) h[SLOT_PHASE];
      if (phase == PHASE_NONE || redo) {
        phase = decide_phase(i, tag[j]);
        h[SLOT_PHASE] = phase;
      }
      const LawParams &law = prow[type[j]].of(phase);

      // the geometry as fill_state() gives it to contact_step(), without the copies
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double n[3] = {del[0] * rinv, del[1] * rinv, del[2] * rinv};
      const double meff =
          law.has_dashpots() ? rmass[i] * rmass[j] / (rmass[i] + rmass[j]) : 0.0;
      double vb[3];
      const bool boxed = affine_on && box_velocity(i, j, del, vb);
      const PairView pair{n, r, radi, radius[j], v0 + 3 * i, v0 + 3 * j, w0 + 3 * i, w0 + 3 * j,
                          meff, lever, boxed ? vb : nullptr};
      ContactForce res;
      contact_eval(law, pair, *reinterpret_cast<ContactHistory *>(h), dt, advance, res);

      if (recording && res.gap < 0.0) {
        registry_->add(i, tag[j]);
        if (j < nlocal) registry_->add(j, tag[i]);
      }
      if (!res.interacting) continue;

      for (int k = 0; k < 3; k++) {
        fi[k] += res.force[k];
        ti[k] += res.torque_i[k];
      }
      if (j < nlocal) {
        for (int k = 0; k < 3; k++) {
          f0[3 * j + k] -= res.force[k];
          t0[3 * j + k] += res.torque_j[k];
        }
      }
      // LAMMPS convention: del = x_i - x_j, force on i; newton off splits ghost pairs
      if (evflag)
        ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, res.force[0], res.force[1], res.force[2], -del[0],
                     -del[1], -del[2]);
    }
    for (int k = 0; k < 3; k++) {
      f0[3 * i + k] = fi[k];
      t0[3 * i + k] = ti[k];
    }
  }
  rephase = false;
}

/* ----------------------------------------------------------------------
   single(): the state of the pair as the last step left it (history is not changed).
   svector: the values of contact_columns.h (forces and moments on i, branch x_i - x_j);
   fforce = central part of the force on i / r.
------------------------------------------------------------------------- */

double PairGranularTropdem::single(int i, int j, int itype, int jtype, double rsq, double,
                                   double, double &fforce)
{
  fforce = 0.0;
  for (int k = 0; k < NSINGLE; k++) svector[k] = 0.0;
  const double lim = atom->radius[i] + atom->radius[j] + range_of(itype, jtype);
  if (rsq >= lim * lim) return 0.0;
  ensure_fixes();
  bool flip = false;
  const double *h = cmem->find_slot(i, j, flip);
  contact_values(i, j, h, flip, svector, fforce);
  return 0.0;
}

bool PairGranularTropdem::contact_values(int i, int j, const double *h, bool flip, double *out,
                                         double &fforce) const
{
  double **x = atom->x;
  ContactHistory hist;
  int phase = PHASE_NONE;
  if (h) {
    for (int k = 0; k < 3; k++) {
      hist.fs[k] = flip ? -h[k] : h[k];
      hist.mr[k] = flip ? -h[3 + k] : h[3 + k];
    }
    phase = (int) h[SLOT_PHASE];
  } else
    clear_history(hist);
  if (phase == PHASE_NONE) phase = decide_phase(i, atom->tag[j]);

  const double del[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
  const double r = sqrt(del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
  PairState s;
  const LawParams &law = pp(atom->type[i], atom->type[j]).of(phase);
  fill_state(i, j, r, del, s, law.has_dashpots());
  const ContactResult res = contact_step(law, s, hist, update->dt, false);
  for (int k = 0; k < NSINGLE; k++) out[k] = 0.0;
  fforce = 0.0;
  if (!res.interacting) return false;

  out[COL_PHASE] = phase;
  out[COL_GAP] = res.gap;
  out[COL_FN] = res.fn;
  out[COL_FA] = res.fa;
  for (int k = 0; k < 3; k++) {
    out[COL_FTX + k] = res.fs[k];
    out[COL_MRX + k] = res.mr[k];
    out[COL_FX + k] = res.force[k];
    out[COL_DX + k] = -del[k];
  }
  out[COL_FT] = len3(res.fs);
  out[COL_MR] = len3(res.mr);
  out[COL_SLIDE] = res.sliding ? 1.0 : 0.0;
  out[COL_RSLIP] = res.rolling_slip ? 1.0 : 0.0;
  fforce = -dot3(res.force, s.n) / r;
  return true;
}

/* ----------------------------------------------------------------------
   restart: rule and the parameter sets of every type pair
------------------------------------------------------------------------- */

// the fields of a parameter set in the order of TROPDEM_LAW_FIELDS
#define TROPDEM_LAW_COUNT(name, init, positive, fine_only) +1
static constexpr int NPARAM = 0 TROPDEM_LAW_FIELDS(TROPDEM_LAW_COUNT);
#undef TROPDEM_LAW_COUNT
static void params_to_array(const LawParams &p, double *a)
{
  int k = 0;
#define TROPDEM_LAW_PUT(name, init, positive, fine_only) a[k++] = p.name;
  TROPDEM_LAW_FIELDS(TROPDEM_LAW_PUT)
#undef TROPDEM_LAW_PUT
}
static void array_to_params(const double *a, LawParams &p)
{
  int k = 0;
#define TROPDEM_LAW_GET(name, init, positive, fine_only) p.name = a[k++];
  TROPDEM_LAW_FIELDS(TROPDEM_LAW_GET)
#undef TROPDEM_LAW_GET
}

// settings: rule, lever, affine mode; the box of the last spring increment and its step
void PairGranularTropdem::write_restart_settings(FILE *fp)
{
  const int settings[4] = {phase_rule, radius_lever ? 1 : 0, affine_mode, hprev_valid ? 1 : 0};
  fwrite(settings, sizeof(int), 4, fp);
  const double box[7] = {hprev[0], hprev[1], hprev[2], hprev[3], hprev[4], hprev[5],
                         (double) hprev_step};
  fwrite(box, sizeof(double), 7, fp);
}

void PairGranularTropdem::read_restart_settings(FILE *fp)
{
  int settings[4] = {0, 0, 0, 0};
  double box[7] = {0, 0, 0, 0, 0, 0, -1};
  if (comm->me == 0) {
    utils::sfread(FLERR, settings, sizeof(int), 4, fp, nullptr, error);
    utils::sfread(FLERR, box, sizeof(double), 7, fp, nullptr, error);
  }
  MPI_Bcast(settings, 4, MPI_INT, 0, world);
  MPI_Bcast(box, 7, MPI_DOUBLE, 0, world);
  phase_rule = settings[0];
  radius_lever = settings[1] != 0;
  affine_mode = settings[2];
  hprev_valid = settings[3] != 0;
  for (int k = 0; k < 6; k++) hprev[k] = box[k];
  hprev_step = (bigint) box[6];
}

void PairGranularTropdem::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        double a[2 * NPARAM];
        params_to_array(pp(i, j).coarse, a);
        params_to_array(pp(i, j).fine, a + NPARAM);
        fwrite(a, sizeof(double), 2 * NPARAM, fp);
      }
    }
}

void PairGranularTropdem::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double a[2 * NPARAM];
        if (me == 0) utils::sfread(FLERR, a, sizeof(double), 2 * NPARAM, fp, nullptr, error);
        MPI_Bcast(a, 2 * NPARAM, MPI_DOUBLE, 0, world);
        array_to_params(a, pp(i, j).coarse);
        array_to_params(a + NPARAM, pp(i, j).fine);
        pp(j, i) = pp(i, j);
      }
    }
}

double PairGranularTropdem::memory_usage()
{
  return (double) params.size() * sizeof(ParamPair);
}
