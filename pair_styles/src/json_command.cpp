/* ----------------------------------------------------------------------
   tropdem — command tropdem_json, see json_command.h
------------------------------------------------------------------------- */
#include "json_command.h"

#include "comm.h"
#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstdio>
#include <string>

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
    text += fmt::format("  {}: {}{}\n", quoted(arg[i]), number ? value : quoted(value),
                        i + 2 < narg ? "," : "");
  }
  text += "}\n";
  FILE *fp = fopen(arg[0], "w");
  if (!fp) error->one(FLERR, "tropdem_json: cannot write file {}", arg[0]);
  fputs(text.c_str(), fp);
  fclose(fp);
}
