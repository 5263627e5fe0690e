/* ----------------------------------------------------------------------
   tropdem — command tropdem_deck, see deck_command.h
------------------------------------------------------------------------- */
#include "deck_command.h"

#include "grading.h"
#include "run_folder.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "lammps.h"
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
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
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

constexpr double INF = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// The decks' options and their physical ranges: the one table. `tropdem_deck check TEST`
// checks it, `tropdem_deck ranges FILE` writes it (decks/README.md holds that text, compared
// by tests/decks/test_run_safety.py). tests: the decks an option is checked for ("all": every deck,
// the sample parameters included, since a lab deck prepares its missing sample).
// rule: a relation to other options, checked in DeckCommand::check (named there by option).
enum Kind { REAL, INT, CHOICE };
struct Option {
  const char *name;
  const char *tests;
  Kind kind;
  double lo, hi;
  bool lo_open, hi_open;
  const char *choices;    // CHOICE: the values, space-separated
  const char *rule;       // a relation to other options (shown in the table), or ""
  const char *why;        // what the limit means
};

const Option OPTIONS[] = {
  {"preset", "all", CHOICE, 0, 0, false, false, "paper quick", "", "the option sets of decks/common/preset_*.in"},
  {"cell", "all", CHOICE, 0, 0, false, false, "walls periodic", "oedometer: walls", "rigid walls or a periodic box"},
  {"phase", "all", CHOICE, 0, 0, false, false, "registry coarse fine", "", "the contact-law rule (mixture or a pure sample)"},
  {"resume", "all", CHOICE, 0, 0, false, false, "yes no", "", ""},
  {"overwrite", "all", CHOICE, 0, 0, false, false, "yes no", "", ""},
  {"dt_unstable", "all", CHOICE, 0, 0, false, false, "yes no", "", "yes: allow dtfactor, dtfactor_prep above the stable limit (time-step studies only)"},
  {"oedo_on", "oedometer", CHOICE, 0, 0, false, false, "p sv", "", "what reaches oedo_max"},
  {"p0", "all", REAL, 0, INF, true, false, "", "<= emod_c / 10", "overlaps of a few % of a radius at most (p0 1e10: e < 0)"},
  {"rho", "all", REAL, 0, INF, true, false, "", "", ""},
  {"emod_c", "all", REAL, 0, INF, true, false, "", "", ""},
  {"emod_f", "all", REAL, 0, INF, true, false, "", "", ""},
  {"kratio_c", "all", REAL, 0, INF, true, false, "", "", "k_t / k_n"},
  {"kratio_f", "all", REAL, 0, INF, true, false, "", "", "k_t / k_n"},
  {"mu_c", "all", REAL, 0, INF, false, false, "", "", ""},
  {"mu_f", "all", REAL, 0, INF, false, false, "", "", ""},
  {"mur_c", "all", REAL, 0, INF, false, false, "", "", ""},
  {"mur_f", "all", REAL, 0, INF, false, false, "", "", ""},
  {"f0", "all", REAL, 0, INF, false, false, "", "", "N"},
  {"d0", "all", REAL, 0, INF, false, false, "", "", "m"},
  {"damping", "all", REAL, 0, 1, false, true, "", "", "Cundall damping coefficient"},
  {"inertial", "all", REAL, 0, 1e-2, true, false, "", "WARNING above 1e-3 given with -var", "quasi-static below 1e-3; above 1e-2 the stresses are rate effects (5: q = 24.8 MPa)"},
  {"rate_floor", "all", REAL, 0, 1, true, false, "", "", "the slowest strain rate, x the rate at p0"},
  {"ramp", "all", REAL, 0, INF, false, false, "", "", "transit times"},
  {"dtfactor", "all", REAL, 0, 0.5, true, false, "", "unless -var dt_unstable yes", "the stable limit of the time-step study (docs/performance.md, Time step: unstable from 0.6)"},
  {"dtfactor_prep", "all", REAL, 0, 0.5, true, false, "", "unless -var dt_unstable yes", "as dtfactor"},
  {"skin", "all", REAL, 0, INF, true, false, "", "> d0", "m"},
  {"seed", "all", INT, 1, INF, false, false, "", "", ""},
  {"N", "all", INT, 2, INF, false, false, "", "", "spheres"},
  {"dmin", "all", REAL, 0, INF, true, false, "", "", "m"},
  {"ratio", "all", REAL, 1, INF, false, false, "", "", "D_max / D_min"},
  {"overlaps", "all", INT, 0, INF, false, false, "", "<= N / 2", "each sphere in one pair at most"},
  {"fraction", "all", REAL, 0, 1, true, true, "", "", "solid fraction of the generated cloud"},
  {"margin", "all", REAL, 0, INF, false, false, "", "inf with registry_rule extents", "m (inf: every pair in contact range)"},
  {"registry_rule", "all", CHOICE, 0, 0, false, false, "touched extents", "", "the coarse pairs at the freeze: pairs that touched, or PFC's contact list (docs/model.md §6)"},
  {"registry_extent", "all", REAL, 0, INF, false, false, "", "", "PFC's extent tolerance, x the extent's side 2R"},
  {"registry_constant", "all", REAL, 0, INF, false, false, "", "", "m, PFC's constant tolerance"},
  {"registry_velocity", "all", REAL, 0, INF, false, false, "", "", "s, PFC's velocity tolerance"},
  {"registry_distance", "all", REAL, 0, INF, false, false, "", "", "m, the largest interaction distance"},
  {"mu_comp", "all", REAL, 0, INF, false, false, "", "", ""},
  {"p_comp", "all", REAL, 0, INF, false, false, "", "<= emod_c / 10", "Pa; 0: the compaction at p0"},
  {"target_e", "all", REAL, 0, INF, false, false, "", "", "0: no search"},
  {"e_tol", "all", REAL, 0, INF, true, false, "", "", ""},
  {"e_trials", "all", INT, 1, INF, false, false, "", "", ""},
  {"mu_max", "all", REAL, 0, INF, true, false, "", "> mu_c", ""},
  {"target_fine", "all", REAL, 0, 1, false, true, "", "> 0 needs phase registry", "0: no search"},
  {"fine_tol", "all", REAL, 0, 1, true, true, "", "", ""},
  {"fine_trials", "all", INT, 1, INF, false, false, "", "", ""},
  {"overlaps_max", "all", INT, 1, INF, false, false, "", "<= N / 2", ""},
  {"fine_knob", "all", CHOICE, 0, 0, false, false, "overlaps fraction", "", "what target_fine searches"},
  {"fraction_min", "all", REAL, 0, 0.45, true, false, "", "< fraction_max; <= fraction with target_fine", "random addition places up to 0.45"},
  {"fraction_max", "all", REAL, 0, 0.45, true, false, "", ">= fraction with target_fine", "random addition places up to 0.45"},
  {"relax_chunk", "all", INT, 1, INF, false, false, "", "", "steps"},
  {"relax_max", "all", INT, 1, INF, false, false, "", "", "chunks"},
  {"comp_chunk", "all", INT, 1, INF, false, false, "", "", "steps"},
  {"comp_max", "all", INT, 1, INF, false, false, "", "", "chunks"},
  {"ufr_tol", "all", REAL, 0, 1, true, true, "", "", ""},
  {"p_tol", "all", REAL, 0, 1, true, true, "", "", ""},
  {"servo_gain", "all", REAL, 0, INF, true, false, "", "", "1/s"},
  {"servo_vmax", "all", REAL, 0, INF, true, false, "", "", "m/s"},
  {"servo_rate", "all", REAL, 0, INF, true, false, "", "", "1/s"},
  {"ea_max", "drained undrained", REAL, 0, 1, true, true, "", "", "engineering axial strain"},
  {"loop1", "drained", REAL, 0, INF, true, false, "", "", "a loop at or above ea_max: none"},
  {"loop2", "drained", REAL, 0, INF, true, false, "", "> loop1 if both are below ea_max", ""},
  {"loop3", "drained", REAL, 0, INF, true, false, "", "> loop1, loop2 if below ea_max", ""},
  {"loop_depth", "drained", REAL, 0, INF, false, false, "", "< each loop below ea_max", "a loop stays in compression (0: no loops)"},
  {"amplitude", "cyclic", REAL, 0, 0.1, true, false, "", "", "axial strain; at 0.1 the constant-volume cell's sides change by 5 %"},
  {"cycles", "cyclic", INT, 1, INF, false, false, "", "", ""},
  {"oedo_max", "oedometer", REAL, 0, INF, true, false, "", "> p0, <= emod_c / 10", "Pa"},
  {"oedo_strain", "oedometer", REAL, 0, 1, true, true, "", "", ""},
  {"nframes", "all", INT, 1, INF, false, false, "", "", "dump frames per test"},
  {"nthermo", "all", INT, 1, INF, false, false, "", "", "thermo rows per test"},
  {"ckpt_every", "all", INT, 1, INF, false, false, "", "", "steps"},
  {"ckpt_keep", "all", INT, 0, INF, false, false, "", "", "checkpoints kept (the newest); 0: all"},
};

const char *TESTS = "prepare drained undrained cyclic oedometer";

std::string num(double v)
{
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}

// the range of an option as text: "> 0", "[0, 1)", "integer >= 1", "walls | periodic"
std::string range_text(const Option &o, bool markdown = true)
{
  std::string r;
  if (o.kind == CHOICE) {
    for (const auto &w : utils::split_words(o.choices))
      r += (r.empty() ? "" : markdown ? " \\| " : " | ") + w;
  } else if (o.kind == INT) {
    r = fmt::format("integer >= {}", num(o.lo));
  } else if (std::isinf(o.hi)) {
    r = fmt::format("{} {}", o.lo_open ? ">" : ">=", num(o.lo));
  } else {
    r = fmt::format("{}{}, {}{}", o.lo_open ? "(" : "[", num(o.lo), num(o.hi), o.hi_open ? ")" : "]");
  }
  if (*o.rule) r += std::string("; ") + o.rule;
  return r;
}

bool applies(const Option &o, const std::string &test)
{
  if (std::string(o.tests) == "all") return true;
  for (const auto &w : utils::split_words(o.tests))
    if (w == test) return true;
  return false;
}

// the names given on the command line (tropdem_deck options, when only they are defined)
std::set<std::string> &command_line()
{
  static std::set<std::string> names;
  return names;
}

// what this process holds: the sample lock (its BASE), the run folder it claimed (and the
// descriptor of its flock-ed claim file, released by the kernel when the process ends)
std::string lock_held;
std::string claim_dir;
int claim_fd = -1;
bool cleanup_registered = false;

bool is_dir(const std::string &p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool is_file(const std::string &p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

using tropdem::run_folder::entries;

// remove the files of a folder and the folder (one level: the decks' folders hold files)
void remove_folder(const std::string &dir)
{
  for (const auto &n : entries(dir)) remove((dir + "/" + n).c_str());
  rmdir(dir.c_str());
}

// at exit (an ERROR, `quit`): a preparation that did not finish leaves no lock and no _prep
// folder; a run folder claimed but never written to is removed. (Runs at exit() or when the
// plugin is unloaded; a normal end has released both already.)
void cleanup()
{
  if (!lock_held.empty()) {
    long pid = 0;
    FILE *fp = fopen(lockfile(lock_held).c_str(), "r");
    const int got = fp ? fscanf(fp, "%ld", &pid) : 0;
    if (fp) fclose(fp);
    if (got == 1 && pid == (long) getpid()) {
      remove_folder(lock_held + "_prep");
      remove(lockfile(lock_held).c_str());
      rmdir((lock_held + ".lock").c_str());
    }
    lock_held.clear();
  }
  if (!claim_dir.empty()) {
    const auto e = entries(claim_dir);
    if (e.size() == 1 && e[0] == ".claim") remove_folder(claim_dir);
    claim_dir.clear();
  }
}

void register_cleanup()
{
  if (!cleanup_registered) atexit(cleanup);
  cleanup_registered = true;
}

}    // namespace

// a clean stop: the message (ERROR: ...) on rank 0, then every rank exits with this status
// (the decks' bad-value status is 2; decks/README.md)
void DeckCommand::stop(int status, const std::string &msg)
{
  if (comm->me == 0) utils::logmesg(lmp, msg + "\n");
  error->done(status);
}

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
  else if (what == "check" && narg == 2)
    check(arg[1]);
  else if (what == "ranges" && narg == 2)
    ranges(arg[1]);
  else if (what == "claim" && narg == 4)
    claim(arg[1], arg[2], arg[3]);
  else if (what == "state" && narg == 4)
    state(arg[1], arg[2], arg[3]);
  else if (what == "run" && narg == 6)
    run(arg[1], arg[2], arg[3], arg[4], arg[5]);
  else if (what == "runkey" && narg >= 3)
    runkey(narg - 1, arg + 1);
  else if (what == "finish" && narg == 2)
    finish(arg[1]);
  else if (what == "grains" && narg == 1)
    grains();
  else
    error->all(FLERR, "tropdem_deck: unknown or incomplete sub-command {} (expected options, "
               "key VAR FILE name value ..., lock BASE, unlock BASE, check TEST, ranges FILE, "
               "claim DIR new|resume yes|no, state E P P0, run DIR yes|no yes|no SAMPLE "
               "PREPARE|none, runkey DIR yes|no name value ..., finish DIR or grains)", what);
}

namespace {

// the words of a line 'variable NAME index VALUE ...' (comment cut), else none. Only such
// lines are split: cutting the comment of another line can leave an open quote (print "# x"),
// which utils::split_words of LAMMPS 4 Feb 2025 does not survive
std::vector<std::string> index_line(std::string line)
{
  const auto start = line.find_first_not_of(" \t");
  if (start == std::string::npos || line.compare(start, 9, "variable ") != 0) return {};
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  auto words = utils::split_words(line);
  if (words.size() < 4 || words[2] != "index") return {};
  return words;
}

}    // namespace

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
      const auto words = index_line(line);
      if (words.size() >= 4 &&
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
    command_line().insert(name);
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
    // folders the decks put into their commands: LAMMPS' input language splits a value at
    // blanks and reads quotes, '$', '#' and '&' ("Illegal variable command" later on)
    if (value && (name == "runs" || name == "deckdir" || name == "grading")) {
      const std::string v = value;
      if (v.empty() || v.find_first_of(" \t\n'\"$#&") != std::string::npos)
        error->all(FLERR, "-var {} '{}': a path the decks use may not be empty or hold blanks, "
                   "quotes, '$', '#' or '&' (LAMMPS' input language splits or expands it); "
                   "use a path without them (a symbolic link to the folder)", name, v);
    }
  }
  var->set(fmt::format("{} string yes", MARK));

  // the values: the chosen preset's (the FILE preset_<NAME>.in of -var preset NAME, else of
  // the files' default), then the other files' defaults, each 'variable NAME index VALUE' as
  // the line reads (an index variable given with -var keeps its value)
  std::map<std::string, std::string> presets;
  std::vector<std::string> plain;
  for (int f = 0; f < narg; ++f) {
    const std::string base = platform::path_basename(arg[f]);
    if (base.rfind("preset_", 0) == 0 && base.size() > 10 && base.substr(base.size() - 3) == ".in")
      presets[base.substr(7, base.size() - 10)] = arg[f];
    else
      plain.push_back(arg[f]);
  }
  std::vector<std::string> files;
  if (!presets.empty()) {
    const char *given = var->find("preset") >= 0 ? var->retrieve("preset") : nullptr;
    const std::string preset = given ? given : (known.count("preset") ? known["preset"] : "");
    if (!presets.count(preset)) {
      std::string names;
      for (auto it = presets.begin(); it != presets.end(); ++it)
        names += (names.empty() ? "" : std::next(it) == presets.end() ? " or " : ", ") + it->first;
      stop(2, fmt::format("ERROR: -var preset {}: unknown preset (expected {})", preset, names));
    }
    files.push_back(presets[preset]);
  }
  files.insert(files.end(), plain.begin(), plain.end());
  for (const auto &file : files) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
      const auto words = index_line(line);
      if (words.size() == 4)
        input->one(fmt::format("variable {} index {}", words[1], words[3]));
    }
  }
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
        lock_held = base;
        register_cleanup();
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
        // the files of that unfinished preparation go with it (this one starts afresh)
        if (!entries(base + "_prep").empty()) {
          utils::logmesg(lmp, "tropdem_deck: removing the files of that unfinished preparation "
                         "in {}_prep\n", base);
          for (const auto &n : entries(base + "_prep")) remove((base + "_prep/" + n).c_str());
        }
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
  if (lock_held == base) lock_held.clear();
}

void DeckCommand::check(const std::string &test)
{
  const auto tests = utils::split_words(TESTS);
  if (std::find(tests.begin(), tests.end(), test) == tests.end())
    error->all(FLERR, "tropdem_deck check {}: unknown test (expected one of {})", test, TESTS);
  Variable *var = input->variable;
  auto text = [&](const std::string &name) -> std::string {
    const char *v = var->find(name.c_str()) >= 0 ? var->retrieve(name.c_str()) : nullptr;
    return v ? v : "";
  };
  auto value = [&](const std::string &name) { return std::strtod(text(name).c_str(), nullptr); };
  auto have = [&](const std::string &name) { return var->find(name.c_str()) >= 0; };
  const std::string where = "(decks/README.md, \"Options\")";
  for (const auto &o : OPTIONS) {
    if (!applies(o, test) || !have(o.name)) continue;
    const std::string t = text(o.name);
    const std::string head = fmt::format("ERROR: -var {} {}:", o.name, t);
    if (o.kind == CHOICE) {
      const auto words = utils::split_words(o.choices);
      if (std::find(words.begin(), words.end(), t) == words.end())
        stop(2, fmt::format("{} expected {} {}", head, range_text(o, false), where));
      continue;
    }
    char *end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || (end && *end) || std::isnan(v))
      stop(2, fmt::format("{} not a number {}", head, where));
    const bool below = o.lo_open ? !(v > o.lo) : !(v >= o.lo);
    const bool above = o.hi_open ? !(v < o.hi) : !(v <= o.hi);
    bool bad = below || above;
    if (o.kind == INT && !bad) bad = !std::isfinite(v) || std::floor(v) != v;
    const std::string name = o.name;
    if ((name == "dtfactor" || name == "dtfactor_prep") && above && text("dt_unstable") == "yes")
      bad = below;
    if (bad) {
      std::string range = range_text(o);
      if (*o.rule) range.erase(range.find("; "));
      const char *lead = o.kind == INT ? "an " : (range[0] == '(' || range[0] == '[') ? "in " : "";
      stop(2, fmt::format("{} must be {}{} {}", head, lead, range,
                          *o.why ? fmt::format("({}) {}", o.why, where) : where));
    }
  }
  // the relations between options (the table's rules)
  auto fail = [&](const std::string &msg) { stop(2, "ERROR: " + msg + " " + where); };
  if (have("p0") && have("emod_c") && value("p0") > 0.1 * value("emod_c"))
    fail(fmt::format("-var p0 {}: must be <= emod_c / 10 = {} Pa (overlaps of a few % of a "
                     "radius at most; above, the sample compacts into itself: e < 0)",
                     text("p0"), num(0.1 * value("emod_c"))));
  if (have("p_comp") && have("emod_c") && value("p_comp") > 0.1 * value("emod_c"))
    fail(fmt::format("-var p_comp {}: must be <= emod_c / 10 = {} Pa (as p0)", text("p_comp"),
                     num(0.1 * value("emod_c"))));
  if (have("skin") && have("d0") && !(value("skin") > value("d0")))
    fail(fmt::format("-var skin {}: must exceed d0 = {}", text("skin"), text("d0")));
  if (have("registry_rule") && text("registry_rule") == "extents" && have("margin") &&
      std::isfinite(value("margin")))
    fail(fmt::format("-var margin {}: belongs to registry_rule touched (registry_rule extents "
                     "has its own tolerances, registry_extent ...)", text("margin")));
  if (have("mu_max") && have("mu_c") && !(value("mu_max") > value("mu_c")))
    fail(fmt::format("-var mu_max {}: must exceed mu_c = {}", text("mu_max"), text("mu_c")));
  if (have("target_fine") && value("target_fine") > 0 && text("phase") != "registry")
    fail(fmt::format("-var target_fine {}: needs -var phase registry (a pure sample has one "
                     "contact set)", text("target_fine")));
  if (have("fraction_min") && have("fraction_max") &&
      !(value("fraction_min") < value("fraction_max")))
    fail(fmt::format("-var fraction_min {}: must be < fraction_max = {}", text("fraction_min"),
                     text("fraction_max")));
  if (have("target_fine") && value("target_fine") > 0 && have("fine_knob") &&
      text("fine_knob") == "fraction" && have("fraction") && have("fraction_min") &&
      have("fraction_max") &&
      (value("fraction") < value("fraction_min") || value("fraction") > value("fraction_max")))
    fail(fmt::format("-var fraction {}: the first trial of target_fine (fine_knob fraction) must "
                     "lie in [fraction_min, fraction_max] = [{}, {}]", text("fraction"),
                     text("fraction_min"), text("fraction_max")));
  for (const char *n : {"overlaps", "overlaps_max"})
    if (have(n) && have("N") && value(n) > std::floor(value("N") / 2))
      fail(fmt::format("-var {} {}: must be <= N / 2 = {} (each sphere in one pair at most)", n,
                       text(n), num(std::floor(value("N") / 2))));
  if (test == "oedometer" && have("cell") && text("cell") != "walls")
    stop(2, "ERROR: the oedometer deck needs -var cell walls (rigid lateral walls)");
  if (test == "oedometer" && have("oedo_max")) {
    if (!(value("oedo_max") > value("p0")))
      fail(fmt::format("-var oedo_max {}: must exceed p0 = {}", text("oedo_max"), text("p0")));
    if (value("oedo_max") > 0.1 * value("emod_c"))
      fail(fmt::format("-var oedo_max {}: must be <= emod_c / 10 = {} Pa", text("oedo_max"),
                       num(0.1 * value("emod_c"))));
  }
  if (test == "drained" && have("loop_depth")) {
    const double ea = value("ea_max"), d = value("loop_depth");
    double before = 0;
    std::string prev;
    for (const char *n : {"loop1", "loop2", "loop3"}) {
      const double l = value(n);
      if (!(d > 0) || !(l < ea)) continue;    // no loop there
      if (!(l > before) && !prev.empty())
        fail(fmt::format("-var {} {}: the loops below ea_max {} must be at increasing strains "
                         "({} = {})", n, text(n), text("ea_max"), prev, num(before)));
      if (!(d < l))
        fail(fmt::format("-var loop_depth {}: must be < {} = {} (the unloading of a loop ends "
                         "at {} - loop_depth, which must stay in compression)", text("loop_depth"),
                         n, text(n), n));
      before = l;
      prev = n;
    }
  }
  // a quasi-static test: the inertial number of the command line above 1e-3 is worth a word
  if (have("inertial") && command_line().count("inertial") && value("inertial") > 1e-3 &&
      comm->me == 0)
    utils::logmesg(lmp, "WARNING: -var inertial {}: above 1e-3, the test is no longer "
                   "quasi-static (the stresses grow with the strain rate)\n", text("inertial"));
}

void DeckCommand::ranges(const std::string &file)
{
  if (comm->me != 0) return;
  FILE *fp = fopen(file.c_str(), "w");
  if (!fp) error->one(FLERR, "tropdem_deck ranges: cannot write file {}", file);
  fprintf(fp, "| option | decks | range | limit |\n|---|---|---|---|\n");
  for (const auto &o : OPTIONS)
    fprintf(fp, "| `%s` | %s | %s | %s |\n", o.name, o.tests, range_text(o).c_str(), o.why);
  fclose(fp);
}

void DeckCommand::claim(const std::string &dir, const std::string &mode,
                        const std::string &overwrite)
{
  if (mode != "new" && mode != "resume")
    error->all(FLERR, "tropdem_deck claim {} {}: expected new or resume", dir, mode);
  if (overwrite != "yes" && overwrite != "no")
    error->all(FLERR, "tropdem_deck claim {} {} {}: expected yes or no", dir, mode, overwrite);
  int status = 0;    // 0: claimed, 1: an ERROR (msg), 2: nothing to do (msg)
  std::string msg;
  if (comm->me == 0) {
    char host[256] = "";
    gethostname(host, sizeof(host) - 1);
    bool made = false;
    if (mode == "resume" && !is_dir(dir)) {
      status = 1;
      msg = fmt::format("ERROR: -var resume yes: no checkpoint of run in {} (the folder does not "
                        "exist): nothing to resume; run it without -var resume yes", dir);
    } else if (mode == "new") {
      const std::string parent = platform::path_dirname(dir);
      if (!parent.empty() && parent != "." && !is_dir(parent)) platform::mkdir(parent);
      made = mkdir(dir.c_str(), 0777) == 0;
      if (!made && errno != EEXIST) {
        status = 1;
        msg = fmt::format("ERROR: cannot create the run folder {}: {}", dir, strerror(errno));
      }
    }
    if (status == 0) {
      // the claim: an flock on DIR/.claim, held while this process lives (the kernel drops
      // it when the process ends, however it ends): of two runs of one name, one gets it
      const std::string file = dir + "/.claim";
      const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) {
        status = 1;
        msg = fmt::format("ERROR: cannot create {}: {}", file, strerror(errno));
      } else if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        char owner[300] = "";
        const ssize_t n = pread(fd, owner, sizeof(owner) - 1, 0);
        if (n > 0) owner[n] = '\0';
        std::string who = utils::trim(owner);
        close(fd);
        status = 1;
        msg = fmt::format("ERROR: {} is in use by another run ({}): choose another -var name "
                          "NAME, or wait until it ends", dir,
                          who.empty() ? "starting" : "process " + who);
      } else {
        const std::string me = fmt::format("{} {}\n", (long) getpid(), host);
        if (ftruncate(fd, 0) != 0 || pwrite(fd, me.c_str(), me.size(), 0) < 0) {}
        if (claim_fd >= 0) close(claim_fd);
        claim_fd = fd;
        claim_dir = dir;
        register_cleanup();
        std::vector<std::string> outputs;
        for (const auto &e : entries(dir))
          if (e != ".claim") outputs.push_back(e);
        const bool finished = is_file(dir + "/summary.json");
        if (mode == "new" && !outputs.empty() && overwrite != "yes") {
          status = 1;
          msg = fmt::format("ERROR: {} holds an earlier run ({}): choose another -var name NAME, "
                            "or -var overwrite yes to replace it{}", dir,
                            finished ? "finished" : "unfinished",
                            finished ? "" : ", or -var resume yes to continue it");
        } else if (mode == "resume" && finished) {
          status = 2;
          msg = fmt::format("{}: the run is finished (summary.json): nothing to resume, nothing "
                            "rewritten (-var overwrite yes without -var resume yes runs it again)",
                            dir);
        }
      }
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, world);
  if (status == 1) stop(2, msg);
  if (status == 2) stop(0, msg);
}

void DeckCommand::state(const std::string &e, const std::string &p, const std::string &p0)
{
  const double ev = utils::numeric(FLERR, e, false, lmp);
  const double pv = utils::numeric(FLERR, p, false, lmp);
  const double p0v = utils::numeric(FLERR, p0, false, lmp);
  if (!(ev > 0) || !std::isfinite(ev))
    stop(2, fmt::format("ERROR: the prepared sample is unphysical: void ratio e = {} (must be > 0:"
                        " the spheres overlap into each other); not saved (lower -var p0 or "
                        "raise -var emod_c)", e));
  if (!(std::fabs(pv / p0v - 1) <= 0.5))
    stop(2, fmt::format("ERROR: the prepared sample is unphysical: p = {} Pa, far from p0 = {} Pa"
                        " (more than 50 % off: not in equilibrium at p0); not saved (raise "
                        "-var comp_max, or check the cell and p0)", p, p0));
}

// d50 (by mass, the packing command's definition: grading.h) and the smallest radius of the
// spheres present, as the internal variables tropdem_d50 and tropdem_rmin (m): a lab deck takes
// them from the sample it read, so no file of the preparation is an include of the lab decks
void DeckCommand::grains()
{
  if (!atom->radius_flag) error->all(FLERR, "tropdem_deck grains: the atom style has no radius");
  const int n = atom->nlocal;
  std::vector<double> local(atom->radius, atom->radius + n);
  int nprocs = comm->nprocs;
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int i = 1; i < nprocs; ++i) offsets[i] = offsets[i - 1] + counts[i - 1];
  std::vector<double> r(offsets.back() + counts.back());
  if (r.empty()) error->all(FLERR, "tropdem_deck grains: no atoms (read the sample first)");
  MPI_Allgatherv(local.data(), n, MPI_DOUBLE, r.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 world);
  std::vector<double> d(r.size());
  for (size_t i = 0; i < r.size(); ++i) d[i] = 2.0 * r[i];
  const double rmin = *std::min_element(r.begin(), r.end());
  input->variable->set(fmt::format("tropdem_d50 internal {:.17g}", tropdem::d50_by_mass(d)));
  input->variable->set(fmt::format("tropdem_rmin internal {:.17g}", rmin));
}

namespace {

// rank 0's text on every rank
std::string bcast(const std::string &text, int me, MPI_Comm world)
{
  int n = me == 0 ? static_cast<int>(text.size()) : 0;
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  std::vector<char> buf(text.begin(), text.end());
  buf.resize(n);
  if (n > 0) MPI_Bcast(buf.data(), n, MPI_CHAR, 0, world);
  return std::string(buf.begin(), buf.end());
}

}    // namespace

void DeckCommand::run(const std::string &dir, const std::string &resume,
                      const std::string &overwrite, const std::string &sample,
                      const std::string &prepare)
{
  namespace rf = tropdem::run_folder;
  if (resume != "yes" && resume != "no")
    error->all(FLERR, "tropdem_deck run {} {}: expected yes or no (-var resume)", dir, resume);
  const int me = comm->me;
  const std::string name = platform::path_basename(dir);
  std::string sname = platform::path_basename(sample);
  if (sname.size() > 8 && sname.substr(sname.size() - 8) == ".restart")
    sname.erase(sname.size() - 8);
  int there = me == 0 ? is_file(sample) : 0;
  MPI_Bcast(&there, 1, MPI_INT, 0, world);
  if (!there && prepare == "none")
    stop(2, fmt::format("ERROR: -var sample {}: {} does not exist (prepare it with "
                        "decks/prepare.in -var sample {}, or leave -var sample out to have the "
                        "default one prepared)", sname, sample, sname));
  claim(dir, resume == "yes" ? "resume" : "new", overwrite);
  Variable *var = input->variable;
  if (resume == "no") {
    if (!there) {
      // the default sample of these options, by decks/prepare.in as an input file of its own
      // (its variables stay; LAMMPS is cleared after it)
      if (me == 0)
        utils::logmesg(lmp, "sample {} not found: preparing it (decks/prepare.in)\n", sample);
      var->set("reprepare string no");
      input->file(prepare.c_str());
      input->one("clear");
    }
    if (me == 0) rf::remove_outputs(dir);
    var->set(fmt::format("rundir string {}", dir));
    input->one(fmt::format("log {}/log.lammps", dir));
    return;
  }
  // a resume: the newest complete checkpoint; the rows and frames after it are written again
  // (the row of its step, which the resumed run's set-up prints again, is kept from this run)
  rf::Checkpoint ckpt;
  if (me == 0) {
    ckpt = rf::newest_checkpoint(dir);
    if (!ckpt.file.empty()) {
      rf::clean_thermo(dir + "/thermo.txt", ckpt.step);
      rf::drop_frames_after(dir, ckpt.step);
    }
  }
  ckpt.file = bcast(ckpt.file, me, world);
  MPI_Bcast(&ckpt.step, 1, MPI_LONG_LONG, 0, world);
  if (ckpt.file.empty())
    stop(2, fmt::format("ERROR: -var resume yes: no checkpoint of run {} in {} (nothing to "
                        "resume; run it without -var resume yes)", name, dir));
  var->set(fmt::format("rundir string {}", dir));
  var->set(fmt::format("ckpt string {}", ckpt.file));
  var->set(fmt::format("ckpt_step equal {}", ckpt.step));
  input->one(fmt::format("log {}/log.lammps append", dir));
  if (me == 0)
    utils::logmesg(lmp, "resuming {} from {} (step {})\n", name, ckpt.file, ckpt.step);
}

void DeckCommand::runkey(int narg, char **arg)
{
  namespace rf = tropdem::run_folder;
  const std::string dir = arg[0], resume = arg[1];
  if (resume != "yes" && resume != "no")
    error->all(FLERR, "tropdem_deck runkey {} {}: expected yes or no (-var resume)", dir, resume);
  std::string key;
  for (int i = 2; i < narg; ++i) key += (i > 2 ? " " : "") + std::string(arg[i]);
  std::string diff;
  int status = 0;
  if (comm->me == 0) {
    const std::string file = dir + "/run.key";
    if (resume == "no") {
      FILE *fp = fopen(file.c_str(), "w");
      if (!fp || fprintf(fp, "%s\n", key.c_str()) < 0) status = 1;
      if (fp && fclose(fp) != 0) status = 1;
    } else {
      bool ok = false;
      const std::string was = rf::read_text(file, &ok);
      if (ok) diff = rf::key_difference(was, key);    // (a run from before run.key: none)
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, world);
  if (status) error->all(FLERR, "tropdem_deck runkey: cannot write {}/run.key", dir);
  diff = bcast(diff, comm->me, world);
  if (!diff.empty())
    stop(2, fmt::format("ERROR: -var resume yes: run {} was started with other options ({}): "
                        "resume it with the options it was started with",
                        platform::path_basename(dir), diff));
}

void DeckCommand::finish(const std::string &dir)
{
  int ok = 1;
  if (comm->me == 0) ok = tropdem::run_folder::clean_thermo(dir + "/thermo.txt");
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) error->all(FLERR, "tropdem_deck finish: cannot rewrite {}/thermo.txt", dir);
}
