/* -*- c++ -*- ----------------------------------------------------------
   tropdem — compute tropdem/stress: the state of the periodic cell from a pressure compute's
   tensor (compute pressure NULL virial: the Love–Weber stress of the particles), as fix
   tropdem/cell gives it for the wall cell, with the same functions (stress_state.h):
     [1-3] sigma_xx sigma_yy sigma_zz (Pa, compression positive)
     [4] p' = (sigma_xx + sigma_yy + sigma_zz)/3     [5] q = sigma_zz - (sigma_xx + sigma_yy)/2
     [6] I = |rate| d50 sqrt(rho/p')  (0 when p' <= 0)
   Syntax: compute ID all tropdem/stress PRESSURE-ID rate R d50 D rho RHO
   (R a number or v_name of an equal-style variable, 1/s; D in m; RHO in kg/m^3);
   doc/compute_tropdem_stress.md.
------------------------------------------------------------------------- */
#ifndef TROPDEM_COMPUTE_TROPDEM_STRESS_H
#define TROPDEM_COMPUTE_TROPDEM_STRESS_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeTropdemStress : public Compute {
 public:
  static constexpr int NVEC = 6;
  ComputeTropdemStress(class LAMMPS *, int, char **);
  ~ComputeTropdemStress() override;
  void init() override;
  void compute_vector() override;

 private:
  std::string pressure_id;
  Compute *pressure;
  double rate, d50, rho;
  std::string rate_var;    // without v_; replaces `rate` when not empty
};

}    // namespace LAMMPS_NS

#endif
