/* ----------------------------------------------------------------------
   tropdem — registers the plugin's styles with LAMMPS (PLUGIN package).
------------------------------------------------------------------------- */
#include "plugin_abi.h"

#include "compute_contact_local.h"
#include "compute_contact_phases.h"
#include "compute_tropdem_stress.h"
#include "contact_registry_command.h"
#include "error.h"
#include "fix_contact_memory.h"
#include "fix_contact_registry.h"
#include "deck_command.h"
#include "fix_tropdem_cell.h"
#include "fix_tropdem_path.h"
#include "fix_tropdem_stop.h"
#include "json_command.h"
#include "search_command.h"
#include "equilibrate_command.h"
#include "input.h"
#include "lammps.h"
#include "packing_command.h"
#include "pair_granular_tropdem.h"

#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

// factories with the two signatures of the plugin ABI
template <class Style> void *make1(void *lmp)
{
  return new Style(static_cast<LAMMPS *>(lmp));
}
template <class Style> void *make3(void *lmp, int narg, char **arg)
{
  return new Style(static_cast<LAMMPS *>(lmp), narg, arg);
}

struct Entry {
  const char *style, *name, *info;
  lammpsplugin_factory1 *v1;
  lammpsplugin_factory2 *v2;
};

const Entry entries[] = {
    {"pair", "granular/tropdem",
     "tropdem coarse/fine contact laws (PFC rrlinear/arrlinear) with contact registry",
     &make1<PairGranularTropdem>, nullptr},
    {"fix", "TROPDEM/MEMORY", "tropdem per-contact history (internal, created by the pair style)",
     nullptr, &make3<FixContactMemory>},
    {"fix", "TROPDEM/REGISTRY",
     "tropdem registry of coarse pairs (internal, created by the pair style)", nullptr,
     &make3<FixContactRegistry>},
    {"fix", "tropdem/cell", "tropdem loading cell: six servo/strain/volume-controlled rigid walls",
     nullptr, &make3<FixTropdemCell>},
    {"fix", "tropdem/path",
     "tropdem test path: legs, loops, cycles, stress legs, holds at the inertial-number rate",
     nullptr, &make3<FixTropdemPath>},
    {"fix", "tropdem/stop", "tropdem clean stop of a run on SIGTERM, SIGINT, SIGHUP, SIGUSR1/2",
     nullptr, &make3<FixTropdemStop>},
    {"compute", "contact/phases",
     "tropdem contact network per phase: counts, registry size, Z, Z_m, anisotropy", nullptr,
     &make3<ComputeContactPhases>},
    {"compute", "contact/local",
     "tropdem one row per interacting pair: IDs, phase, gap, forces, moments, branch", nullptr,
     &make3<ComputeContactLocal>},
    {"compute", "tropdem/stress",
     "tropdem periodic cell state: stresses, p', q, inertial number from a pressure compute",
     nullptr, &make3<ComputeTropdemStress>},
    {"command", "contact_registry",
     "tropdem recording window and file round trip of the contact registry",
     &make1<ContactRegistryCommand>, nullptr},
    {"command", "tropdem_packing",
     "tropdem loose polydisperse packing with controlled overlaps (data file)",
     &make1<PackingCommand>, nullptr},
    {"command", "tropdem_deck",
     "tropdem services of the lab decks: option check, sample key, sample lock",
     &make1<DeckCommand>, nullptr},
    {"command", "tropdem_json", "tropdem flat JSON summary file from key/value pairs",
     &make1<JsonCommand>, nullptr},
    {"command", "tropdem_search",
     "tropdem calibration search of the preparation (regula falsi, Illinois)",
     &make1<SearchCommand>, nullptr},
    {"command", "tropdem_equilibrate",
     "tropdem run in chunks until equilibrium (unbalanced-force ratio, mean stress)",
     &make1<EquilibrateCommand>, nullptr},
};

// MPICH's ranks busy-poll while they wait for a message, so more ranks on a node than cores
// it may use run many times slower (docs/performance.md, "Oversubscription"). Cores of a node:
// the union of its ranks' affinity masks (sysconf if the mask is unavailable).
void warn_oversubscription(LAMMPS *lmp)
{
  // once per process: the plugin is initialised again when its directory is twice on
  // LAMMPS_PLUGIN_PATH (every rank takes the same branch, so the collectives below match)
  static bool checked = false;
  if (checked) return;
  checked = true;
  MPI_Comm node;
  MPI_Comm_split_type(lmp->world, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks = 1;
  MPI_Comm_size(node, &ranks);
  cpu_set_t set;
  CPU_ZERO(&set);
  int ok = sched_getaffinity(0, sizeof(set), &set) == 0 ? 1 : 0, allok = 0;
  MPI_Allreduce(&ok, &allok, 1, MPI_INT, MPI_MIN, node);
  int cores = 0;
  if (allok) {
    std::vector<unsigned char> mine(CPU_SETSIZE), all(CPU_SETSIZE);
    for (int c = 0; c < CPU_SETSIZE; ++c) mine[c] = CPU_ISSET(c, &set) ? 1 : 0;
    MPI_Allreduce(mine.data(), all.data(), CPU_SETSIZE, MPI_UNSIGNED_CHAR, MPI_BOR, node);
    for (unsigned char b : all) cores += b;
  } else {
    cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  }
  MPI_Comm_free(&node);
  // the most oversubscribed node: ranks - cores (and its numbers) to world rank 0
  int mine[3] = {ranks - cores, ranks, cores}, worst[3] = {0, 0, 0};
  struct { int v, rank; } in{ranks - cores, 0}, out{0, 0};
  MPI_Comm_rank(lmp->world, &in.rank);
  MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MAXLOC, lmp->world);
  if (out.rank != 0) {
    if (in.rank == out.rank) MPI_Send(mine, 3, MPI_INT, 0, 0, lmp->world);
    if (in.rank == 0) MPI_Recv(worst, 3, MPI_INT, out.rank, 0, lmp->world, MPI_STATUS_IGNORE);
  } else {
    for (int k = 0; k < 3; ++k) worst[k] = mine[k];
  }
  if (in.rank != 0 || worst[0] <= 0) return;
  const char *throttle = std::getenv("MPIR_CVAR_CH4_PROGRESS_THROTTLE");
  const bool set_throttle = throttle && std::atoi(throttle) != 0;
  std::string msg = "tropdem: " + std::to_string(worst[1]) + " MPI ranks on a node with " +
      std::to_string(worst[2]) + " cores: waiting MPICH ranks busy-poll and take the cores " +
      "of the computing ones (many times slower); run at most one rank per core";
  if (set_throttle)
    msg += " (MPIR_CVAR_CH4_PROGRESS_THROTTLE is set: waiting ranks sleep, which helps only in part)";
  else
    msg += ", or set MPIR_CVAR_CH4_PROGRESS_THROTTLE=1 and "
           "MPIR_CVAR_CH4_PROGRESS_THROTTLE_NO_PROGRESS_COUNT=1 so that waiting ranks sleep";
  lmp->error->warning(FLERR, msg);
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  // the running LAMMPS' own version string: the plugin is built against its headers
  plugin.version = static_cast<LAMMPS *>(lmp)->version;
  plugin.author = "tropdem developers";
  plugin.handle = handle;
  auto *commands = static_cast<LAMMPS *>(lmp)->input->command_map;
  for (const Entry &e : entries) {
    // commands go straight into the command map: it belongs to Input, which survives `clear`,
    // whereas LAMMPS restores registered plugins after every clear and warns "Overriding
    // built-in command style" for each command it finds there already
    if (std::string(e.style) == "command") {
      (*commands)[e.name] = reinterpret_cast<Input::CommandCreator>(e.v1);
      continue;
    }
    plugin.style = e.style;
    plugin.name = e.name;
    plugin.info = e.info;
    if (e.v1)
      plugin.creator.v1 = e.v1;
    else
      plugin.creator.v2 = e.v2;
    (*reg)(&plugin, lmp);
  }
  warn_oversubscription(static_cast<LAMMPS *>(lmp));
}
