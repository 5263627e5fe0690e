/* ----------------------------------------------------------------------
   tropdem — registers the plugin's styles with LAMMPS (PLUGIN package).
------------------------------------------------------------------------- */
#include "plugin_abi.h"

#include "compute_contact_local.h"
#include "compute_contact_phases.h"
#include "contact_registry_command.h"
#include "fix_contact_memory.h"
#include "fix_contact_registry.h"
#include "fix_tropdem_cell.h"
#include "json_command.h"
#include "lammps.h"
#include "packing_command.h"
#include "pair_granular_tropdem.h"

using namespace LAMMPS_NS;

static Pair *pair_creator(LAMMPS *lmp)
{
  return new PairGranularTropdem(lmp);
}
static Fix *memory_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new FixContactMemory(lmp, narg, arg);
}
static Fix *registry_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new FixContactRegistry(lmp, narg, arg);
}
static Fix *cell_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new FixTropdemCell(lmp, narg, arg);
}
static Compute *phases_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeContactPhases(lmp, narg, arg);
}
static Compute *contact_local_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeContactLocal(lmp, narg, arg);
}
static Command *registry_command_creator(LAMMPS *lmp)
{
  return new ContactRegistryCommand(lmp);
}
static Command *packing_command_creator(LAMMPS *lmp)
{
  return new PackingCommand(lmp);
}
static Command *json_command_creator(LAMMPS *lmp)
{
  return new JsonCommand(lmp);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  // the running LAMMPS' own version string: the plugin is built against its headers
  const char *version = static_cast<LAMMPS *>(lmp)->version;
  const char *author = "tropdem developers";
  lammpsplugin_t plugin;

  plugin.version = version;
  plugin.author = author;
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "granular/tropdem";
  plugin.info = "tropdem coarse/fine contact laws (PFC rrlinear/arrlinear) with contact registry";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_creator;
  (*reg)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "TROPDEM/MEMORY";
  plugin.info = "tropdem per-contact history (internal, created by the pair style)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &memory_creator;
  (*reg)(&plugin, lmp);

  plugin.name = "TROPDEM/REGISTRY";
  plugin.info = "tropdem registry of coarse pairs (internal, created by the pair style)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &registry_creator;
  (*reg)(&plugin, lmp);

  plugin.name = "tropdem/cell";
  plugin.info = "tropdem loading cell: six servo/strain/volume-controlled rigid walls";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &cell_creator;
  (*reg)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "contact/phases";
  plugin.info = "tropdem numbers of coarse and fine contacts and of registered pairs";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &phases_creator;
  (*reg)(&plugin, lmp);

  plugin.name = "contact/local";
  plugin.info = "tropdem one row per interacting pair: IDs, phase, gap, forces, moments, branch";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &contact_local_creator;
  (*reg)(&plugin, lmp);

  plugin.style = "command";
  plugin.name = "contact_registry";
  plugin.info = "tropdem recording window and file round trip of the contact registry";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &registry_command_creator;
  (*reg)(&plugin, lmp);

  plugin.name = "tropdem_packing";
  plugin.info = "tropdem loose polydisperse packing with controlled overlaps (data file)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &packing_command_creator;
  (*reg)(&plugin, lmp);

  plugin.name = "tropdem_json";
  plugin.info = "tropdem flat JSON summary file from key/value pairs";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &json_command_creator;
  (*reg)(&plugin, lmp);
}
