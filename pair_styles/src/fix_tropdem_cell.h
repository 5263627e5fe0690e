/* -*- c++ -*- ----------------------------------------------------------
   tropdem — fix tropdem/cell: the loading cell of the lab tests (docs/model.md §7). Six rigid planar
   walls normal to x, y, z bound the sample (z axial, x and y lateral). Each axis is in one mode,
   switchable between runs with fix_modify (the wall state is kept):
     fixed       walls do not move (oedometer lateral walls)
     stress      PFC servo of each wall to a target normal stress (number or equal-style
                 variable): v = alpha A (sigma_wall - sigma_target) / (sum K_n Delta t), |v| <= vmax
     strain      constant engineering strain rate (number or variable), or an engineering strain
                 history given by an equal-style variable; the two walls move symmetrically
     volume      (x and y together) lateral walls follow the axial walls so that the volume stays
                 V0 with equal lateral strain increments (undrained tests)
   Ball–wall contact: tropdem::wall_contact_step (wall_contact.h): K_n = pi E_mod R, frictionless
   by default, optional Coulomb friction spring whose per-atom history (6 walls x 3) follows the
   atoms through sorting, migration and restart files.

   Walls are global: every rank computes the contacts of its own atoms, adds the forces to them,
   and the wall forces and stiffnesses are summed with MPI_Allreduce, so all ranks move the walls
   identically. Wall forces are applied in pre_reverse (after the pair forces, before any
   post_force fix such as fix damping/cundall, which therefore damps the total force).
   Output: a global vector (see doc/fix_tropdem_cell.md). Wall state in restart files.
------------------------------------------------------------------------- */
#ifndef TROPDEM_FIX_TROPDEM_CELL_H
#define TROPDEM_FIX_TROPDEM_CELL_H

#include "fix.h"
#include "wall_contact.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixTropdemCell : public Fix {
 public:
  enum Mode { FIXED = 0, STRESS = 1, STRAIN_RATE = 2, STRAIN_PATH = 3, VOLUME = 4 };
  static constexpr int NWALL = 6;             // xlo xhi ylo yhi zlo zhi
  static constexpr int NHIST = 3 * NWALL;     // shear spring per wall, per atom
  static constexpr const char *AXIS_NAME[3] = {"x", "y", "z"};
  static constexpr const char *WALL_NAME[NWALL] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  static constexpr const char *MODE_NAME[5] = {"fixed", "stress", "strain rate", "strain",
                                               "volume"};
  // the global vector (0-based; the manual's index and the decks' f_cell[N] are one more):
  // the layout the manual's table (doc/fix_tropdem_cell.md) and decks/common/cell_walls.in
  // follow (tests/plugin/test_layouts.py checks them)
  enum Output {
    OUT_WALL = 0,      // 0-5: wall positions xlo xhi ylo yhi zlo zhi (m)
    OUT_SIGMA = 6,     // 6-8: sigma_xx sigma_yy sigma_zz (Pa)
    OUT_EA = 9,        // axial strain eps_z
    OUT_EV = 10,       // volumetric strain
    OUT_VOLUME = 11,   // V = Lx Ly Lz (m^3)
    OUT_E = 12,        // void ratio
    OUT_P = 13,        // mean stress (Pa)
    OUT_Q = 14,        // sigma_zz - (sigma_xx + sigma_yy)/2 (Pa)
    OUT_INUM = 15,     // inertial number
    OUT_EX = 16,       // lateral strains eps_x, eps_y
    OUT_EY = 17,
    OUT_RATE = 18,     // 18-20: dL_k/dt (m/s)
    OUT_WFORCE = 21,   // 21-26: normal force of the balls on each wall (N)
    OUT_NCONTACT = 27, // number of ball-wall contacts
    NVECTOR = 28
  };
  // per-atom array: wall force on the atom (3), its wall virial f_a d_b (9, row-major: xx xy xz
  // yx yy yz zx zy zz, d = x - x_contact), number of wall contacts (1)
  enum PerAtom { PA_FORCE = 0, PA_VIRIAL = 3, PA_NWALL = 12, NPERATOM = 13 };

  FixTropdemCell(class LAMMPS *, int, char **);
  ~FixTropdemCell() override;
  int setmask() override;
  void init() override;
  void setup_pre_reverse(int, int) override;
  void initial_integrate(int) override;
  void pre_reverse(int, int) override;
  int modify_param(int, char **) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // fix tropdem/path drives the axial walls from C++: mode STRAIN_RATE with a rate (1/s,
  // compression positive) or STRESS with a target (Pa), a number each step (no variable)
  void drive_axis(int k, int mode, double value);

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 private:
  // control of one axis; `var` (without v_) replaces `value` when not empty
  struct Axis {
    int mode = FIXED;
    double value = 0.0;    // stress target (Pa) or strain rate (1/s), compression positive
    std::string var;       // equal-style variable: target, rate or strain history
    int ivar = -1;         // resolved in init()
  };
  Axis axis[3];
  double lo[3], hi[3];      // wall positions (m)
  double vel[NWALL];        // wall velocities of the last step (m/s, along +x/+y/+z)
  double uservo[NWALL];     // servo speeds for the next step (m/s, outwards positive)
  double ref[3];            // reference lengths (zero strain)
  // volume mode: V0, lateral lengths and centres when it was switched on
  double vol0, lat0[2], latc[2];
  bool vol_pending;         // V0 is taken at the next set-up
  tropdem::WallLaw law;
  double alpha, vmax, d50_user;
  bool box_set, box_auto, check_crossing;
  int nargs_given;          // arguments after the style (ignored when restored from restart)

  // results of the last force evaluation (global, reduced over ranks)
  double wforce[NWALL], wstiff[NWALL], wcount[NWALL];
  double out[NVECTOR];
  // sample properties (set-up)
  double vsolid, rho, d50;

  bool advanced_last = false;    // the last wall_forces() pass advanced the springs
  double **hist;    // per atom: shear spring force of each wall on the atom
  double **peratom;    // per atom: the NPERATOM output columns of the last force evaluation

  int parse(int narg, char **arg, bool define);
  int parse_axis(int narg, char **arg);
  void set_box_auto();
  void set_reference();
  void take_volume_reference();
  double length(int k) const { return hi[k] - lo[k]; }
  double area(int k) const;
  double evaluate(const Axis &a);
  void resolve(Axis &a, const char *axisname);
  void check_crossing_particles();
  void check_box();
  void sample_properties();
  void wall_forces(bool advance);
  void servo();
  void fill_output();
};

}    // namespace LAMMPS_NS

#endif
