// tropdem — the files of a lab run folder (run_folder.h) on hand-built folders: the checkpoint
// a resume continues from, the thermo table it keeps, the frames it drops, the outputs a fresh
// run removes, the run-key comparison
#include "run_folder.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rf = tropdem::run_folder;

namespace {

// a fresh folder under $TMPDIR (else /tmp), removed (one level) at the end of the test
struct Folder {
  std::string path;
  Folder()
  {
    const char *tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/tropdem_run_folder_XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    const char *made = mkdtemp(buf.data());
    if (!made) throw std::runtime_error("mkdtemp failed under " + tmpl);
    path = made;
  }
  ~Folder()
  {
    for (const auto &n : names()) remove((path + "/" + n).c_str());
    rmdir(path.c_str());
  }
  void write(const std::string &name, const std::string &text) const
  {
    FILE *fp = fopen((path + "/" + name).c_str(), "wb");
    fwrite(text.data(), 1, text.size(), fp);
    fclose(fp);
  }
  // a file of n bytes
  void sized(const std::string &name, size_t n) const { write(name, std::string(n, 'x')); }
  std::string read(const std::string &name) const { return rf::read_text(path + "/" + name); }
  std::set<std::string> names() const
  {
    std::set<std::string> out;
    DIR *d = opendir(path.c_str());
    while (struct dirent *e = readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.insert(e->d_name);
    closedir(d);
    return out;
  }
};

}    // namespace

TEST(Checkpoint, NewestOfEqualSizes)
{
  Folder f;
  f.sized("ckpt.2000.restart", 1000);
  f.sized("ckpt.10000.restart", 1000);    // step order, not name order: 10000 > 4000
  f.sized("ckpt.4000.restart", 1000);
  const auto c = rf::newest_checkpoint(f.path);
  EXPECT_EQ(c.step, 10000);
  EXPECT_EQ(c.file, f.path + "/ckpt.10000.restart");
}

TEST(Checkpoint, TruncatedOneIsSkipped)
{
  // the newest was cut short by a hard kill (500 of 1000 bytes): the one before it is taken
  Folder f;
  f.sized("ckpt.2000.restart", 1000);
  f.sized("ckpt.4000.restart", 1000);
  f.sized("ckpt.6000.restart", 500);
  EXPECT_EQ(rf::newest_checkpoint(f.path).step, 4000);
}

TEST(Checkpoint, NinetyPercentRule)
{
  // 900 of 1000 is 9/10 (kept); 899 is below (skipped), and a skipped one does not become the
  // size the next is compared with: 950 >= 900 of the last kept one
  Folder f;
  f.sized("ckpt.1.restart", 1000);
  f.sized("ckpt.2.restart", 900);
  EXPECT_EQ(rf::newest_checkpoint(f.path).step, 2);
  Folder g;
  g.sized("ckpt.1.restart", 1000);
  g.sized("ckpt.2.restart", 899);
  EXPECT_EQ(rf::newest_checkpoint(g.path).step, 1);
  g.sized("ckpt.3.restart", 950);    // 950 >= 1000 * 9 / 10
  EXPECT_EQ(rf::newest_checkpoint(g.path).step, 3);
}

TEST(Checkpoint, NoneWithoutCheckpointsOrFolder)
{
  Folder f;
  f.sized("ckpt.tmp.restart", 1000);    // the write of a signal's checkpoint, not renamed yet
  f.sized("thermo.txt", 10);
  EXPECT_TRUE(rf::newest_checkpoint(f.path).file.empty());
  EXPECT_EQ(rf::newest_checkpoint(f.path).step, -1);
  EXPECT_TRUE(rf::newest_checkpoint(f.path + "/missing").file.empty());
}

TEST(Thermo, FirstHeaderAndEveryRowOnce)
{
  // a resumed run appends its own header and prints the row of its first step again
  Folder f;
  f.write("thermo.txt", "# step a b\n0 1 2\n10 3 4\n20 5 6\n# step a b\n20 7 8\n30 9 10\n");
  ASSERT_TRUE(rf::clean_thermo(f.path + "/thermo.txt"));
  EXPECT_EQ(f.read("thermo.txt"), "# step a b\n0 1 2\n10 3 4\n20 5 6\n30 9 10\n");
  EXPECT_FALSE(f.names().count("thermo.txt.tmp"));
}

TEST(Thermo, RowsAfterTheCheckpointGo)
{
  // step 20 is the checkpoint's: its row (the first written) stays, 30 and 40 go
  Folder f;
  f.write("thermo.txt", "# step a\n0 1\n10 2\n20 3\n30 4\n40 5\n");
  ASSERT_TRUE(rf::clean_thermo(f.path + "/thermo.txt", 20));
  EXPECT_EQ(f.read("thermo.txt"), "# step a\n0 1\n10 2\n20 3\n");
  // steps compare as numbers: 100 > 20 although "100" < "20" as text
  f.write("thermo.txt", "# step a\n0 1\n100 2\n");
  ASSERT_TRUE(rf::clean_thermo(f.path + "/thermo.txt", 20));
  EXPECT_EQ(f.read("thermo.txt"), "# step a\n0 1\n");
}

TEST(Thermo, MissingTableStaysMissing)
{
  Folder f;
  EXPECT_TRUE(rf::clean_thermo(f.path + "/thermo.txt", 5));
  EXPECT_TRUE(f.names().empty());
}

TEST(Frames, LaterFramesGo)
{
  Folder f;
  for (const char *n : {"particles.0.dump", "particles.2000.dump", "particles.4000.dump",
                        "contacts.2000.dump", "contacts.4000.dump", "contacts.10000.dump",
                        "legs.txt"})
    f.sized(n, 1);
  rf::drop_frames_after(f.path, 2000);
  EXPECT_EQ(f.names(), (std::set<std::string>{"particles.0.dump", "particles.2000.dump",
                                              "contacts.2000.dump", "legs.txt"}));
}

TEST(Outputs, FreshRunRemovesTheOutputsOnly)
{
  Folder f;
  for (const char *n : {"thermo.txt", "summary.json", "log.lammps", "legs.txt", "run.key",
                        "ckpt.200.restart", "ckpt.tmp.restart", "particles.0.dump",
                        "contacts.0.dump", "resume.in", "key.in", "reversal.in", ".claim",
                        "README.md", "notes.txt"})
    f.sized(n, 1);
  rf::remove_outputs(f.path);
  EXPECT_EQ(f.names(), (std::set<std::string>{".claim", "README.md", "notes.txt"}));
}

TEST(RunKey, SameKeyNoDifference)
{
  EXPECT_EQ(rf::key_difference("test cyclic amplitude 0.005 cycles 1\n",
                               "test cyclic amplitude 0.005 cycles 1"),
            "");
}

TEST(RunKey, ChangedAddedAndMissingNames)
{
  const std::string was = "test cyclic amplitude 0.005 cycles 1 nthermo 300 nframes 5\n";
  const std::string now = "test cyclic amplitude 0.004 cycles 1 nthermo 200 ramp 4";
  EXPECT_EQ(rf::key_difference(was, now),
            "amplitude 0.005 -> 0.004, nthermo 300 -> 200, ramp (none) -> 4, "
            "nframes 5 -> (none)");
}

TEST(RunKey, ValuesCompareAsText)
{
  // the decks write the same option the same way; another spelling is another value
  EXPECT_EQ(rf::key_difference("p0 100e3", "p0 1e5"), "p0 100e3 -> 1e5");
}
