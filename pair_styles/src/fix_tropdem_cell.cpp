/* ----------------------------------------------------------------------
   tropdem — fix tropdem/cell, see fix_tropdem_cell.h and doc/fix_tropdem_cell.md: set-up,
   checks, sample properties, wall contacts and servo (keywords: fix_tropdem_cell_options.cpp,
   output vector: fix_tropdem_cell_output.cpp, restart and per-atom arrays:
   fix_tropdem_cell_restart.cpp)
------------------------------------------------------------------------- */
#include "fix_tropdem_cell.h"
#include "grading.h"
#include "requirements.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixTropdemCell::FixTropdemCell(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), vol0(0.0), vol_pending(false), alpha(0.8), vmax(0.1), d50_user(0.0),
    box_set(false), box_auto(false), check_crossing(true), nargs_given(narg - 3), vsolid(0.0),
    rho(0.0), d50(0.0), hist(nullptr), peratom(nullptr)
{
  tropdem::require_si(lmp, "fix tropdem/cell");
  tropdem::require_spheres(lmp, "fix tropdem/cell", false);
  if (domain->dimension != 3) error->all(FLERR, "fix tropdem/cell requires a 3d simulation");

  vector_flag = 1;
  size_vector = NVECTOR;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = NHIST;
  virial_global_flag = virial_peratom_flag = 1;
  thermo_virial = 0;
  peratom_flag = 1;
  size_peratom_cols = NPERATOM;
  peratom_freq = 1;

  for (int k = 0; k < 3; k++) lo[k] = hi[k] = ref[k] = 0.0;
  for (int k = 0; k < 2; k++) lat0[k] = latc[k] = 0.0;
  for (int w = 0; w < NWALL; w++) vel[w] = uservo[w] = wforce[w] = wstiff[w] = wcount[w] = 0.0;
  for (int m = 0; m < NVECTOR; m++) out[m] = 0.0;

  int iarg = 3;
  while (iarg < narg) iarg += parse(narg - iarg, &arg[iarg], true);
  if (box_auto) set_box_auto();
  box_auto = false;
  if (box_set) set_reference();

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixTropdemCell::~FixTropdemCell()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hist);
  memory->destroy(peratom);
}

int FixTropdemCell::setmask()
{
  return INITIAL_INTEGRATE | PRE_REVERSE;
}

/* ---------------------------------------------------------------------- */

void FixTropdemCell::set_box_auto()
{
  double mn[4] = {1e300, 1e300, 1e300, 1e300}, mx[3] = {-1e300, -1e300, -1e300};
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) {
      mn[k] = std::min(mn[k], x[i][k] - radius[i]);
      mx[k] = std::max(mx[k], x[i][k] + radius[i]);
    }
    mn[3] = std::min(mn[3], radius[i]);
  }
  double gmn[4], gmx[3];
  MPI_Allreduce(mn, gmn, 4, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(mx, gmx, 3, MPI_DOUBLE, MPI_MAX, world);
  if (gmn[3] > 1e299)
    error->all(FLERR, "fix tropdem/cell: 'box auto' needs particles in group {}",
               group->names[igroup]);
  const double margin = 1e-3 * gmn[3];
  for (int k = 0; k < 3; k++) {
    lo[k] = gmn[k] - margin;
    hi[k] = gmx[k] + margin;
  }
}

void FixTropdemCell::set_reference()
{
  for (int k = 0; k < 3; k++) ref[k] = length(k);
}

void FixTropdemCell::take_volume_reference()
{
  vol0 = length(0) * length(1) * length(2);
  for (int k = 0; k < 2; k++) {
    lat0[k] = length(k);
    latc[k] = 0.5 * (lo[k] + hi[k]);
  }
}

double FixTropdemCell::area(int k) const
{
  return length((k + 1) % 3) * length((k + 2) % 3);
}

/* ---------------------------------------------------------------------- */

void FixTropdemCell::resolve(Axis &a, const char *axisname)
{
  if (a.var.empty()) {
    a.ivar = -1;
    return;
  }
  a.ivar = input->variable->find(a.var.c_str());
  if (a.ivar < 0)
    error->all(FLERR, "fix tropdem/cell: variable '{}' of '{} {}' does not exist", a.var,
               axisname, MODE_NAME[a.mode]);
  if (!input->variable->equalstyle(a.ivar))
    error->all(FLERR, "fix tropdem/cell: variable '{}' of '{} {}' is not an equal-style variable",
               a.var, axisname, MODE_NAME[a.mode]);
}

void FixTropdemCell::init()
{
  if (!box_set)
    error->all(FLERR,
               "fix tropdem/cell: keyword 'box' is required (initial wall positions, or 'box "
               "auto'), unless the fix is re-defined after read_restart with the same ID");
  if (domain->xperiodic || domain->yperiodic || domain->zperiodic)
    error->all(FLERR,
               "fix tropdem/cell: the walls bound the sample in x, y and z: use a non-periodic "
               "box (boundary f, s or m in every direction; see doc/fix_tropdem_cell.md for the "
               "periodic cell with fix deform)");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix tropdem/cell does not support run_style respa");
  if (update->whichflag == 2 && comm->me == 0)
    error->warning(FLERR, "fix tropdem/cell: the walls do not act during minimization");
  for (int k = 0; k < 3; k++)
    if (length(k) <= 0.0)
      error->all(FLERR, "fix tropdem/cell: the {} walls have crossed (length {} m)", AXIS_NAME[k],
                 length(k));

  const bool vx = axis[0].mode == VOLUME, vy = axis[1].mode == VOLUME;
  if (vx != vy)
    error->all(FLERR,
               "fix tropdem/cell: constant volume needs both lateral axes in 'volume' mode "
               "(x is {}, y is {}): use 'xy volume'",
               MODE_NAME[axis[0].mode], MODE_NAME[axis[1].mode]);
  if (axis[2].mode == VOLUME) error->all(FLERR, "fix tropdem/cell: z cannot be in volume mode");
  if (vx && axis[2].mode == STRESS)
    error->all(FLERR,
               "fix tropdem/cell: 'xy volume' needs the axial strain prescribed: put z in "
               "'strain' or 'fixed' mode (got 'z stress')");

  for (int k = 0; k < 3; k++) resolve(axis[k], AXIS_NAME[k]);
}

double FixTropdemCell::evaluate(const Axis &a)
{
  modify->clearstep_compute();
  const double v = input->variable->compute_equal(a.ivar);
  // computes the variable used must be current at the next step's evaluation; scheduling them
  // when it used none (a strain path of time) would make every compute with a time list
  // (thermo's pressure) tally the virial at every step
  for (const auto &c : modify->get_compute_list())
    if (c->invoked_flag) {
      modify->addstep_compute(update->ntimestep + 1);
      break;
    }
  return v;
}

/* ----------------------------------------------------------------------
   set-up checks
------------------------------------------------------------------------- */

void FixTropdemCell::check_box()
{
  for (int k = 0; k < 3; k++) {
    if (domain->boundary[k][0] == 1 && lo[k] < domain->boxlo[k])
      error->all(FLERR,
                 "fix tropdem/cell: wall {}lo at {} m is outside the simulation box ({}lo = {}, "
                 "boundary f): enlarge the box or use boundary m",
                 AXIS_NAME[k], lo[k], AXIS_NAME[k], domain->boxlo[k]);
    if (domain->boundary[k][1] == 1 && hi[k] > domain->boxhi[k])
      error->all(FLERR,
                 "fix tropdem/cell: wall {}hi at {} m is outside the simulation box ({}hi = {}, "
                 "boundary f): enlarge the box or use boundary m",
                 AXIS_NAME[k], hi[k], AXIS_NAME[k], domain->boxhi[k]);
  }
}

void FixTropdemCell::check_crossing_particles()
{
  double count[NWALL] = {0}, worst[NWALL] = {0};
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++)
      for (int side = 0; side < 2; side++) {
        const int w = 2 * k + side;
        const double d = side ? hi[k] - x[i][k] : x[i][k] - lo[k];
        const double overlap = radius[i] - d;
        if (overlap > 0.0) {
          count[w] += 1.0;
          worst[w] = std::max(worst[w], overlap);
        }
      }
  }
  double gcount[NWALL], gworst[NWALL];
  MPI_Allreduce(count, gcount, NWALL, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(worst, gworst, NWALL, MPI_DOUBLE, MPI_MAX, world);
  for (int w = 0; w < NWALL; w++)
    if (gcount[w] > 0.0)
      error->all(FLERR,
                 "fix tropdem/cell: box: wall {} at {} m crosses {} particle(s) (largest overlap "
                 "{:.4g} m); the walls must not touch the particles when the cell is set up: "
                 "move it outwards or use 'box auto'",
                 WALL_NAME[w], (w % 2) ? hi[w / 2] : lo[w / 2], (bigint) gcount[w], gworst[w]);
}

// solid volume, density and mass-weighted median diameter of the group
void FixTropdemCell::sample_properties()
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double loc[2] = {0.0, 0.0};
  std::vector<double> mine;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    loc[0] += 4.0 / 3.0 * M_PI * radius[i] * radius[i] * radius[i];
    loc[1] += rmass[i];
    mine.push_back(radius[i]);
  }
  double glob[2];
  MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, world);
  vsolid = glob[0];
  rho = vsolid > 0.0 ? glob[1] / vsolid : 0.0;

  if (d50_user > 0.0) {
    d50 = d50_user;
    return;
  }
  int n = (int) mine.size();
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = total;
    total += counts[p];
  }
  std::vector<double> all(total > 0 ? total : 1);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 world);
  all.resize(total);
  for (double &r : all) r *= 2.0;    // diameters
  d50 = tropdem::d50_by_mass(all);
}

/* ----------------------------------------------------------------------
   the run: forces at set-up and after the pair forces, walls moved at the start of a step
------------------------------------------------------------------------- */

void FixTropdemCell::setup_pre_reverse(int /*eflag*/, int vflag)
{
  if (vol_pending) {
    take_volume_reference();
    vol_pending = false;
  }
  check_box();
  if (check_crossing) {
    check_crossing_particles();
    check_crossing = false;
  }
  sample_properties();

  for (int k = 0; k < 3; k++)
    if (axis[k].mode == STRAIN_PATH) {
      const double eps = evaluate(axis[k]);
      const double now = (ref[k] - length(k)) / ref[k];
      if (std::fabs(eps - now) > 1e-6 && comm->me == 0)
        error->warning(FLERR,
                       "fix tropdem/cell: strain variable '{}' is {} at step {} but the {} walls "
                       "are at strain {}: they will jump by {} m on the first step (use "
                       "'fix_modify {} reference' or start the history at the current strain)",
                       axis[k].var, eps, update->ntimestep, AXIS_NAME[k], now,
                       std::fabs(eps - now) * ref[k], id);
    }

  v_init(vflag);
  wall_forces(false);
  fill_output();
  servo();
}

void FixTropdemCell::pre_reverse(int /*eflag*/, int vflag)
{
  v_init(vflag);
  wall_forces(true);
  fill_output();
  servo();
}

void FixTropdemCell::initial_integrate(int /*vflag*/)
{
  const double dt = update->dt;
  double old[NWALL];
  for (int k = 0; k < 3; k++) {
    old[2 * k] = lo[k];
    old[2 * k + 1] = hi[k];
  }

  for (int k = 0; k < 3; k++) {
    const Axis &a = axis[k];
    double len;
    switch (a.mode) {
      case STRESS:    // each wall at its servo speed (outwards positive)
        lo[k] -= uservo[2 * k] * dt;
        hi[k] += uservo[2 * k + 1] * dt;
        continue;
      case STRAIN_RATE:    // engineering rate: dL = -R L0 dt
        len = length(k) - (a.var.empty() ? a.value : evaluate(a)) * ref[k] * dt;
        break;
      case STRAIN_PATH:    // engineering strain history: L = L0 (1 - eps)
        len = ref[k] * (1.0 - evaluate(a));
        break;
      default:    // fixed; volume below
        continue;
    }
    const double c = 0.5 * (lo[k] + hi[k]);    // symmetric about the midpoint
    lo[k] = c - 0.5 * len;
    hi[k] = c + 0.5 * len;
  }
  // constant volume: equal lateral stretch s from the state when the mode was switched on,
  // s^2 lat0_x lat0_y L_z = V0
  if (axis[0].mode == VOLUME) {
    const double s = sqrt(vol0 / (lat0[0] * lat0[1] * length(2)));
    for (int k = 0; k < 2; k++) {
      const double len = lat0[k] * s;
      lo[k] = latc[k] - 0.5 * len;
      hi[k] = latc[k] + 0.5 * len;
    }
  }

  for (int k = 0; k < 3; k++) {
    vel[2 * k] = (lo[k] - old[2 * k]) / dt;
    vel[2 * k + 1] = (hi[k] - old[2 * k + 1]) / dt;
    if (!(length(k) > 0.0))
      error->all(FLERR, "fix tropdem/cell: the {} walls have crossed (length {} m) at step {}",
                 AXIS_NAME[k], length(k), update->ntimestep);
  }
  check_box();
}

/* ----------------------------------------------------------------------
   ball–wall contacts of the owned atoms; wall sums reduced over all ranks
------------------------------------------------------------------------- */

void FixTropdemCell::wall_forces(bool advance)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;

  // An atom that touched no wall at the last pass has zero rows (output and springs) from it;
  // if it touches none now either, the pass would write the same zeros: skip it. Every row is
  // written on a full pass: set-up, a step that built the neighbour lists (atoms arrive from
  // other ranks, with no output row, and are sorted only then), and after a pass that did not
  // advance the springs (which leaves them as they were).
  const bool full = !advance || !advanced_last || neighbor->ago == 0;
  advanced_last = advance;
  const double xlo = lo[0], ylo = lo[1], zlo = lo[2], xhi = hi[0], yhi = hi[1], zhi = hi[2];

  double local[3 * NWALL] = {0.0};
  for (int i = 0; i < nlocal; i++) {
    double *out_i = peratom[i];
    if (!full && out_i[PA_NWALL] == 0.0) {
      const double r = radius[i], *xi = x[i];
      if (xi[0] - xlo >= r && xhi - xi[0] >= r && xi[1] - ylo >= r && yhi - xi[1] >= r &&
          xi[2] - zlo >= r && zhi - xi[2] >= r)
        continue;
    }
    for (int m = 0; m < NPERATOM; m++) out_i[m] = 0.0;
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i];
    for (int k = 0; k < 3; k++)
      for (int side = 0; side < 2; side++) {
        const int w = 2 * k + side;
        double *h = &hist[i][3 * w];
        const double d = side ? hi[k] - x[i][k] : x[i][k] - lo[k];
        if (d >= r) {
          if (advance) h[0] = h[1] = h[2] = 0.0;
          continue;
        }
        double n[3] = {0.0, 0.0, 0.0};
        n[k] = side ? -1.0 : 1.0;
        const tropdem::WallContactResult c =
            tropdem::wall_contact_step(law, r, d, n, v[i], omega[i], h, dt, advance);
        for (int m = 0; m < 3; m++) {
          f[i][m] += c.force[m];
          torque[i][m] += c.torque[m];
        }
        local[w] += c.fn;
        local[NWALL + w] += c.kn;
        local[2 * NWALL + w] += 1.0;
        // per-atom output: force, f (x) (x - x_contact) with x - x_contact = d n, contacts
        for (int a = 0; a < 3; a++) {
          out_i[PA_FORCE + a] += c.force[a];
          for (int b = 0; b < 3; b++) out_i[PA_VIRIAL + 3 * a + b] += c.force[a] * d * n[b];
        }
        out_i[PA_NWALL] += 1.0;
        if (evflag) {
          // virial (x - x_contact) (x) f, x - x_contact = d n
          const double dx[3] = {d * n[0], d * n[1], d * n[2]};
          double vv[6] = {dx[0] * c.force[0], dx[1] * c.force[1], dx[2] * c.force[2],
                          dx[0] * c.force[1], dx[0] * c.force[2], dx[1] * c.force[2]};
          v_tally(i, vv);
        }
      }
  }
  double global[3 * NWALL];
  MPI_Allreduce(local, global, 3 * NWALL, MPI_DOUBLE, MPI_SUM, world);
  for (int w = 0; w < NWALL; w++) {
    wforce[w] = global[w];
    wstiff[w] = global[NWALL + w];
    wcount[w] = global[2 * NWALL + w];
  }
}

// PFC servo: displacement per step = alpha A (sigma - target) / sum K_n, speed <= vmax
void FixTropdemCell::servo()
{
  const double dt = update->dt;
  for (int k = 0; k < 3; k++) {
    if (axis[k].mode != STRESS) {
      uservo[2 * k] = uservo[2 * k + 1] = 0.0;
      continue;
    }
    const double target = axis[k].var.empty() ? axis[k].value : evaluate(axis[k]);
    const double a = area(k);
    for (int side = 0; side < 2; side++) {
      const int w = 2 * k + side;
      const double diff = wforce[w] / a - target;
      double u;
      if (wstiff[w] > 0.0)
        u = alpha * a * diff / (wstiff[w] * dt);
      else
        u = (diff > 0.0) ? vmax : ((diff < 0.0) ? -vmax : 0.0);
      uservo[w] = std::max(-vmax, std::min(vmax, u));
    }
  }
}
