/* ----------------------------------------------------------------------
   tropdem — command tropdem_deck, see deck_command.h
------------------------------------------------------------------------- */
#include "deck_command.h"

#include "comm.h"
#include "error.h"
#include "input.h"
#include "platform.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace LAMMPS_NS;

namespace {

bool is_number(const std::string &s)
{
  if (utils::is_double(s)) return true;
  std::string t = utils::lowercase(s);
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t = t.substr(1);
  return t == "inf" || t == "infinity";
}

// edit distance, case-insensitive
size_t distance(const std::string &a, const std::string &b)
{
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// 64-bit FNV-1a
void fnv(uint64_t &h, const std::string &s)
{
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
}

constexpr const char *MARK = "tropdem_options_checked";

std::string lockfile(const std::string &base) { return base + ".lock/owner"; }

}    // namespace

void DeckCommand::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "tropdem_deck: expected options, key, lock or unlock");
  const std::string what = arg[0];
  if (what == "options")
    options(narg - 1, arg + 1);
  else if (what == "key")
    key(narg - 1, arg + 1);
  else if (what == "lock" && narg == 2)
    lock(arg[1]);
  else if (what == "unlock" && narg == 2)
    unlock(arg[1]);
  else
    error->all(FLERR, "tropdem_deck: unknown or incomplete sub-command {} (expected options, "
               "key VAR FILE name value ..., lock BASE or unlock BASE)", what);
}

void DeckCommand::options(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "tropdem_deck options: expected FILE [FILE ...]");
  // known options: 'variable NAME index DEFAULT' in the files (first declaration wins)
  std::map<std::string, std::string> known;
  std::vector<std::string> order;
  for (int f = 0; f < narg; ++f) {
    std::ifstream in(arg[f]);
    if (!in) error->all(FLERR, "tropdem_deck options: cannot read file {}", arg[f]);
    std::string line;
    while (std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      const auto words = utils::split_words(line);
      if (words.size() >= 4 && words[0] == "variable" && words[2] == "index" &&
          !known.count(words[1])) {
        known[words[1]] = words[3];
        order.push_back(words[1]);
      }
    }
  }
  Variable *var = input->variable;
  if (var->find(MARK) >= 0) return;    // checked already (a deck included by another)
  for (int i = 0; i < var->nvar; ++i) {
    const std::string name = var->names[i];
    auto it = known.find(name);
    if (it == known.end()) {
      std::string best;
      size_t dbest = 1000;
      for (const auto &k : order) {
        const size_t d = distance(name, k);
        if (d < dbest) dbest = d, best = k;
      }
      std::string files;
      for (int f = 0; f < narg; ++f) files += (f ? ", " : "") + platform::path_basename(arg[f]);
      error->all(FLERR, "-var {}: unknown option ({} {}); the options are declared in {}",
                 name, dbest <= std::max<size_t>(2, name.size() / 3) ? "did you mean" : "the closest is",
                 best + (dbest <= std::max<size_t>(2, name.size() / 3) ? "?" : ""), files);
    }
    const char *value = var->retrieve(name.c_str());
    if (value && is_number(it->second) && !is_number(value))
      error->all(FLERR, "-var {} {}: not a number (the option is numeric, default {})", name,
                 value, it->second);
    // run and sample names become file names and enter the decks' if-conditions, where
    // LAMMPS' Boolean parser would read '.', '-', '/' ... as operators
    if (value && (name == "name" || name == "sample")) {
      const std::string v = value;
      const bool ok = !v.empty() && std::all_of(v.begin(), v.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_';
      });
      if (!ok)
        error->all(FLERR, "-var {} {}: a {} name may only hold letters, digits and '_'", name,
                   v, name == "name" ? "run" : "sample");
    }
  }
  var->set(fmt::format("{} string yes", MARK));
}

void DeckCommand::key(int narg, char **arg)
{
  if (narg < 2 || narg % 2 != 0)
    error->all(FLERR, "tropdem_deck key: expected VAR FILE name value [name value ...]");
  uint64_t h = 1469598103934665603ULL;
  std::string listing;
  for (int i = 2; i < narg; i += 2) {
    std::string name = arg[i], value = arg[i + 1], hashed = value;
    if (!name.empty() && name[0] == '@') {
      name.erase(0, 1);
      std::ifstream in(value, std::ios::binary);
      if (!in) error->all(FLERR, "tropdem_deck key: {}: cannot read file {}", name, value);
      std::stringstream ss;
      ss << in.rdbuf();
      hashed = ss.str();
    } else if (utils::is_double(value)) {
      hashed = fmt::format("{:.17g}", std::stod(value));
    }
    fnv(h, name);
    fnv(h, std::string(1, '\0'));
    fnv(h, hashed);
    fnv(h, std::string(1, '\0'));
    listing += name + " " + value + "\n";
  }
  const std::string hex = fmt::format("{:016x}", h);
  input->variable->set(fmt::format("{} string {}", arg[0], hex));
  if (comm->me == 0 && std::string(arg[1]) != "none") {
    FILE *fp = fopen(arg[1], "w");
    if (!fp) error->one(FLERR, "tropdem_deck key: cannot write file {}", arg[1]);
    fprintf(fp, "# key %s\n%s", hex.c_str(), listing.c_str());
    fclose(fp);
  }
}

void DeckCommand::lock(const std::string &base)
{
  int status = 0;    // 0 ok, 1 cannot create
  if (comm->me == 0) {
    const std::string dir = base + ".lock";
    char host[256] = "";
    gethostname(host, sizeof(host) - 1);
    bool told = false;
    while (true) {
      if (mkdir(dir.c_str(), 0777) == 0) {
        FILE *fp = fopen(lockfile(base).c_str(), "w");
        if (fp) {
          fprintf(fp, "%ld %s\n", (long) getpid(), host);
          fclose(fp);
        }
        break;
      }
      if (errno != EEXIST) {
        status = 1;
        break;
      }
      // held by someone: take it over if its process is gone (same host)
      long pid = 0;
      char owner[256] = "";
      FILE *fp = fopen(lockfile(base).c_str(), "r");
      const int got = fp ? fscanf(fp, "%ld %255s", &pid, owner) : 0;
      if (fp) fclose(fp);
      if (got == 2 && std::string(owner) == host && pid > 0 && kill((pid_t) pid, 0) != 0 &&
          errno == ESRCH) {
        utils::logmesg(lmp, "tropdem_deck: removing the stale lock {} (process {} is gone)\n",
                       dir, pid);
        remove(lockfile(base).c_str());
        rmdir(dir.c_str());
        continue;
      }
      if (!told) {
        utils::logmesg(lmp, "tropdem_deck: {}.restart is being prepared by process {} on {}: "
                       "waiting for it\n", base, pid, owner);
        told = true;
      }
      sleep(1);
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, world);
  if (status) error->all(FLERR, "tropdem_deck lock: cannot create the lock folder {}.lock", base);
}

void DeckCommand::unlock(const std::string &base)
{
  if (comm->me != 0) return;
  long pid = 0;
  FILE *fp = fopen(lockfile(base).c_str(), "r");
  const int got = fp ? fscanf(fp, "%ld", &pid) : 0;
  if (fp) fclose(fp);
  if (got == 1 && pid == (long) getpid()) {
    remove(lockfile(base).c_str());
    rmdir((base + ".lock").c_str());
  }
}
