/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_packing: writes a LAMMPS data file of a loose polydisperse
   packing that follows a grading curve, with a controlled number of overlapping pairs
   (docs/model.md §6: the more overlaps at generation, the more coarse contacts later).

     tropdem_packing FILE keyword value ...
       n N             number of spheres (required)
       grading G       table file: lines "diameter(m) percent_finer_by_mass", or 'loguniform'
                       (default: percent finer linear in log d between dmin and dmin*ratio)
       dmin D          smallest diameter (m); with a table the curve is rescaled in log d
       ratio R         dmax/dmin (default 10)
       overlaps K      number of deliberately overlapping pairs (default 0)
       depth F         overlap depth as a fraction of the smaller radius (default 0.2)
       fraction PHI    solid fraction of the periodic cube (default 0.3)
       density RHO     grain density, kg/m3 (default 2710)
       seed S          random seed (default 12345)
       types T         number of atom types = size classes by log d (default 1)
       classes K       K discrete diameters, equal mass each (grading loguniform), type =
                       class (default 0: continuous)
   Sets the internal variables tropdem_d50 (median diameter by mass, m), tropdem_L (cube edge,
   m), tropdem_vs (total sphere volume, m3) and tropdem_rmin (smallest radius, m).
   Sampling is stratified (quantiles of the number distribution derived from the mass
   grading: number ∝ mass / d^3), positions by random sequential addition in a cube [0, L]^3.
------------------------------------------------------------------------- */
#ifndef TROPDEM_PACKING_COMMAND_H
#define TROPDEM_PACKING_COMMAND_H

#include "command.h"

namespace LAMMPS_NS {

class PackingCommand : public Command {
 public:
  PackingCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
