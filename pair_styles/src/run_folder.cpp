/* ----------------------------------------------------------------------
   tropdem — the files of a lab run folder, see run_folder.h
------------------------------------------------------------------------- */
#include "run_folder.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>

namespace tropdem {
namespace run_folder {

std::vector<std::string> entries(const std::string &dir)
{
  std::vector<std::string> out;
  DIR *d = opendir(dir.c_str());
  if (!d) return out;
  while (struct dirent *e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

// NAME = PREFIX<digits>SUFFIX: the number in *n
bool numbered(const std::string &name, const std::string &prefix, const std::string &suffix,
              long long *n)
{
  if (name.size() <= prefix.size() + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string mid = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (!std::all_of(mid.begin(), mid.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  *n = std::strtoll(mid.c_str(), nullptr, 10);
  return true;
}

bool matches(const std::string &name, const std::string &prefix, const std::string &suffix)
{
  return name.size() >= prefix.size() + suffix.size() &&
      name.compare(0, prefix.size(), prefix) == 0 &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> words(const std::string &line)
{
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

}    // namespace

std::string read_text(const std::string &file, bool *ok)
{
  std::ifstream in(file, std::ios::binary);
  if (ok) *ok = static_cast<bool>(in);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Checkpoint newest_checkpoint(const std::string &dir)
{
  std::vector<std::pair<long long, std::string>> found;
  for (const auto &n : entries(dir)) {
    long long step = 0;
    if (numbered(n, "ckpt.", ".restart", &step)) found.emplace_back(step, dir + "/" + n);
  }
  std::sort(found.begin(), found.end());
  Checkpoint best;
  long long before = 0;    // the size of the last one taken
  for (const auto &f : found) {
    struct stat st;
    if (stat(f.second.c_str(), &st) != 0) continue;
    const long long size = st.st_size;
    // much smaller than the one before: cut short by a hard kill
    if (before > 0 && size < before * 9 / 10) continue;
    best.file = f.second;
    best.step = f.first;
    before = size;
  }
  return best;
}

bool clean_thermo(const std::string &file, long long last)
{
  bool there = false;
  const std::string text = read_text(file, &there);
  if (!there) return true;
  std::istringstream in(text);
  std::string line, out;
  std::set<std::string> seen;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) {
      first = false;
      out += line + "\n";
      continue;
    }
    if (!line.empty() && line[0] == '#') continue;
    const auto w = words(line);
    const std::string key = w.empty() ? "" : w[0];
    if (last >= 0 && std::strtod(key.c_str(), nullptr) > static_cast<double>(last)) continue;
    if (!seen.insert(key).second) continue;
    out += line + "\n";
  }
  const std::string tmp = file + ".tmp";
  FILE *fp = fopen(tmp.c_str(), "wb");
  if (!fp) return false;
  const bool written = fwrite(out.data(), 1, out.size(), fp) == out.size();
  if (fclose(fp) != 0 || !written) return false;
  return rename(tmp.c_str(), file.c_str()) == 0;
}

void drop_frames_after(const std::string &dir, long long step)
{
  for (const auto &n : entries(dir)) {
    long long frame = 0;
    if ((numbered(n, "particles.", ".dump", &frame) || numbered(n, "contacts.", ".dump", &frame)) &&
        frame > step)
      remove((dir + "/" + n).c_str());
  }
}

void remove_outputs(const std::string &dir)
{
  static const std::set<std::string> files = {
      "thermo.txt", "summary.json", "log.lammps", "legs.txt", "run.key",
      // the include files of the decks before issue 22
      "resume.in", "key.in", "reference.in", "reversal.in", "hold.in", "ramp.in",
      "run.key.now"};
  for (const auto &n : entries(dir))
    if (files.count(n) || matches(n, "ckpt.", ".restart") || matches(n, "particles.", ".dump") ||
        matches(n, "contacts.", ".dump"))
      remove((dir + "/" + n).c_str());
}

std::string key_difference(const std::string &was, const std::string &now)
{
  std::map<std::string, std::string> old;
  std::vector<std::string> order;    // the names of WAS, first seen first
  std::istringstream a(was);
  std::string line;
  while (std::getline(a, line)) {
    const auto w = words(line);
    for (size_t i = 0; i + 1 < w.size(); i += 2) {
      if (!old.count(w[i])) order.push_back(w[i]);
      old[w[i]] = w[i + 1];
    }
  }
  std::string out;
  auto add = [&](const std::string &s) { out += (out.empty() ? "" : ", ") + s; };
  std::set<std::string> named;
  std::istringstream b(now);
  while (std::getline(b, line)) {
    const auto w = words(line);
    for (size_t i = 0; i + 1 < w.size(); i += 2) {
      named.insert(w[i]);
      const auto it = old.find(w[i]);
      if (it == old.end())
        add(w[i] + " (none) -> " + w[i + 1]);
      else if (it->second != w[i + 1])
        add(w[i] + " " + it->second + " -> " + w[i + 1]);
    }
  }
  for (const auto &k : order)
    if (!named.count(k)) add(k + " " + old[k] + " -> (none)");
  return out;
}

}    // namespace run_folder
}    // namespace tropdem
