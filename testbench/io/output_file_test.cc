// kpa::io::OutputFile and OutputSet (sw/io/output_file.h): the temporary's name, a failed write,
// fsync or rename leaving the old file byte for byte, sets committed all or nothing, a set that
// replaces nothing, two processes racing on one set, and SIGINT / SIGTERM removing the
// temporaries or keeping the complete rows.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sw/io/output_file.h"

namespace kpa::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class OutputFileTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("kpa_output_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    SetOutputFault("");
  }
  void TearDown() override {
    SetOutputFault("");
    fs::remove_all(dir_);
  }

  std::vector<std::string> Files(const fs::path& d) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::vector<std::string> Files() const { return Files(dir_); }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }

  // `f` throws std::runtime_error whose message names `path` and contains `what`.
  template <typename F>
  void ExpectFailure(F f, const std::string& path, const std::string& what) {
    try {
      f();
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ": cannot write", 0), 0u) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }

  fs::path dir_;
};

TEST_F(OutputFileTest, TemporaryIsHiddenUniqueAndGoneAfterCommit) {
  OutputFile a(P("out.yml")), b(P("out.yml"));
  const std::string name = fs::path(a.temporary()).filename();
  EXPECT_EQ(name[0], '.') << name;
  EXPECT_NE(name.substr(name.size() - 4), ".yml") << name;
  EXPECT_NE(a.temporary(), b.temporary());
  EXPECT_TRUE(fs::exists(a.temporary()));
  EXPECT_FALSE(fs::exists(P("out.yml")));  // nothing at the target before the commit
  a.Write("first\n");
  a.Commit();
  EXPECT_EQ(Slurp(P("out.yml")), "first\n");
  b.Write("second\n");
  b.Commit();
  EXPECT_EQ(Slurp(P("out.yml")), "second\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"out.yml"});
  {
    OutputFile dropped(P("out.yml"));
    dropped.Write("never\n");
  }  // not committed: the temporary goes, the target stays
  EXPECT_EQ(Slurp(P("out.yml")), "second\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"out.yml"});
  const std::string long_name(250, 'x');  // the temporary's name stays within NAME_MAX
  WriteOutputFile(P(long_name), "long\n");
  EXPECT_EQ(Slurp(P(long_name)), "long\n");
}

TEST_F(OutputFileTest, FailuresLeaveTheOldFileAsItWas) {
  WriteOutputFile(P("out.csv"), "old\n");
  const std::string big(3 << 20, 'b');
  for (const std::string fault : {"write:1", "fsync:1", "rename:1"}) {
    SCOPED_TRACE(fault);
    SetOutputFault(fault);
    const std::string what = fault == "write:1" ? "No space left on device" : "Input/output error";
    ExpectFailure([&] { WriteOutputFile(P("out.csv"), big); }, P("out.csv"), what);
    EXPECT_EQ(Slurp(P("out.csv")), "old\n");
    EXPECT_EQ(Files(), std::vector<std::string>{"out.csv"});
  }
  // A missing folder is one line naming the file.
  SetOutputFault("");
  ExpectFailure([&] { WriteOutputFile(P("nowhere/out.csv"), "x"); }, P("nowhere/out.csv"),
                "No such file or directory");
}

TEST_F(OutputFileTest, SetIsCommittedAllOrNothing) {
  const std::vector<std::string> names = {"a.csv", "b.ply", "c.json"};
  {
    OutputSet set;
    for (const std::string& n : names) set.Put(P(n), "old " + n);
    set.Commit();
  }
  // The n-th write fails: the files before it were complete, none is renamed.
  for (int n = 1; n <= 3; ++n) {
    SetOutputFault("write:" + std::to_string(n));
    ExpectFailure(
        [&] {
          OutputSet set;
          for (const std::string& f : names) set.Put(P(f), "new " + f);
          set.Commit();
        },
        P(names[n - 1]), "No space left on device");
    for (const std::string& f : names) EXPECT_EQ(Slurp(P(f)), "old " + f) << f;
    EXPECT_EQ(Files(), names);
  }
  // The second rename fails: the first file, already renamed, is put back.
  SetOutputFault("rename:2");
  ExpectFailure(
      [&] {
        OutputSet set;
        for (const std::string& f : names) set.Put(P(f), "new " + f);
        set.Commit();
      },
      P(names[1]), "Input/output error");
  for (const std::string& f : names) EXPECT_EQ(Slurp(P(f)), "old " + f) << f;
  EXPECT_EQ(Files(), names);
  SetOutputFault("fsync:3");
  ExpectFailure(
      [&] {
        OutputSet set;
        for (const std::string& f : names) set.Put(P(f), "new " + f);
        set.Commit();
      },
      P(names[2]), "Input/output error");
  for (const std::string& f : names) EXPECT_EQ(Slurp(P(f)), "old " + f) << f;
  EXPECT_EQ(Files(), names);
}

TEST_F(OutputFileTest, CreatedFolderGoesWithAFailedSet) {
  SetOutputFault("write:1");
  EXPECT_THROW(
      {
        OutputSet set;
        set.CreateFolder(P("new/deeper"));
        set.Put(P("new/deeper/x.csv"), "x");
        set.Commit();
      },
      std::runtime_error);
  EXPECT_TRUE(Files().empty());
  SetOutputFault("");
  OutputSet set;
  set.CreateFolder(P("new/deeper"));
  set.Put(P("new/deeper/x.csv"), "x");
  set.Commit();
  EXPECT_EQ(Slurp(P("new/deeper/x.csv")), "x");
}

TEST_F(OutputFileTest, SetThatReplacesNothing) {
  WriteOutputFile(P("b"), "earlier");
  {
    OutputSet set;
    set.Put(P("a"), "new a");
    set.Put(P("b"), "new b");
    EXPECT_FALSE(set.CommitIfNoneExists());
  }
  EXPECT_EQ(Files(), std::vector<std::string>{"b"});
  EXPECT_EQ(Slurp(P("b")), "earlier");
  fs::remove(P("b"));
  OutputSet set;
  set.Put(P("a"), "new a");
  set.Put(P("b"), "new b");
  EXPECT_TRUE(set.CommitIfNoneExists());
  EXPECT_EQ(Slurp(P("a")), "new a");
  EXPECT_EQ(Slurp(P("b")), "new b");
  EXPECT_EQ(Files().size(), 2u);
}

// Two processes write a set of three files 20 times each, each file naming its process and
// round: afterwards the three files always come from one run, and no temporary is left.
TEST_F(OutputFileTest, TwoProcessesRacingOnOneSet) {
  const std::vector<std::string> names = {"points.csv", "points.ply", "summary.json"};
  for (int round = 0; round < 20; ++round) {
    pid_t pids[2];
    for (int w = 0; w < 2; ++w) {
      pids[w] = ::fork();
      ASSERT_GE(pids[w], 0);
      if (pids[w] == 0) {
        try {
          OutputSet set;
          const std::string tag = std::to_string(w) + "/" + std::to_string(round) + "\n";
          for (const std::string& n : names) set.Put(P(n), tag + std::string(200000, 'a' + w));
          set.Commit();
        } catch (...) {
          ::_exit(1);
        }
        ::_exit(0);
      }
    }
    for (pid_t p : pids) {
      int status = 0;
      ASSERT_EQ(::waitpid(p, &status, 0), p);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    const std::string first = Slurp(P(names[0]));
    ASSERT_EQ(first.size(), 200000 + first.find('\n') + 1);
    for (const std::string& n : names) {
      const std::string s = Slurp(P(n));
      EXPECT_TRUE(s == first) << n << " round " << round << ": " << s.substr(0, s.find('\n'))
                              << " beside " << first.substr(0, first.find('\n'));
    }
    EXPECT_EQ(Files(), names);
  }
}

// Runs `body` in a child process and returns its wait status.
template <typename F>
int InChild(F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_F(OutputFileTest, SignalRemovesTheTemporaries) {
  WriteOutputFile(P("map.yml"), "old map\n");
  for (const int sig : {SIGINT, SIGTERM}) {
    const int status = InChild([&] {
      OutputSet set;
      set.Put(P("map.yml"), "new map\n");
      OutputFile& f = set.Add(P("other.csv"));
      f.Write("half");
      ::raise(sig);
    });
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(Files(), std::vector<std::string>{"map.yml"});
    EXPECT_EQ(Slurp(P("map.yml")), "old map\n");
  }
}

TEST_F(OutputFileTest, SignalKeepsTheCompleteRows) {
  WriteOutputFile(P("pairs.csv"), "old\n");
  const int status = InChild([&] {
    OutputSet set;
    OutputFile& f = set.Add(P("pairs.csv"));
    f.Write("header\n");
    for (int i = 0; i < 3; ++i) {
      f.Write("row " + std::to_string(i) + "\n");
      f.KeepOnSignal();
    }
    f.Write("row 3 half");  // not marked complete: cut off
    ::raise(SIGINT);
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_EQ(Slurp(P("pairs.csv")), "header\nrow 0\nrow 1\nrow 2\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"pairs.csv"});
  // Without a complete row the earlier file stays.
  const int again = InChild([&] {
    OutputFile f(P("pairs.csv"));
    f.Write("header\n");
    ::raise(SIGINT);
  });
  ASSERT_TRUE(WIFSIGNALED(again));
  EXPECT_EQ(Slurp(P("pairs.csv")), "header\nrow 0\nrow 1\nrow 2\n");
  EXPECT_EQ(Files(), std::vector<std::string>{"pairs.csv"});
}

}  // namespace
}  // namespace kpa::io
