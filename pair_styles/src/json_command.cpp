/* ----------------------------------------------------------------------
   tropdem — command tropdem_json, see json_command.h
------------------------------------------------------------------------- */
#include "json_command.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <unistd.h>

using namespace LAMMPS_NS;

static std::string quoted(const std::string &s)
{
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void JsonCommand::command(int narg, char **arg)
{
  if (narg < 1 || narg % 2 == 0)
    error->all(FLERR, "tropdem_json: expected 'tropdem_json FILE key value [key value ...]'");
  if (comm->me != 0) return;
  std::string text = "{\n";
  for (int i = 1; i < narg; i += 2) {
    const std::string value = arg[i + 1];
    const bool number = utils::is_double(value) && std::isfinite(std::stod(value));
    text += fmt::format("  {}: {},\n", quoted(arg[i]), number ? value : quoted(value));
  }
  // provenance of every summary: what made it, where and when (the report cites it)
  const char *commit = std::getenv("TROPDEM_COMMIT");
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  text += fmt::format("  \"tropdem_commit\": {},\n", quoted(commit && *commit ? commit : "unknown"));
  text += fmt::format("  \"lammps_version\": {},\n", quoted(lmp->version));
  text += fmt::format("  \"mpi_ranks\": {},\n", comm->nprocs);
  text += fmt::format("  \"host\": {},\n", quoted(host));
  text += fmt::format("  \"written_utc\": {}\n", quoted(when));
  text += "}\n";
  FILE *fp = fopen(arg[0], "w");
  if (!fp) error->one(FLERR, "tropdem_json: cannot write file {}", arg[0]);
  fputs(text.c_str(), fp);
  fclose(fp);
}
