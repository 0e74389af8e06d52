// Outputs never destroy (gloam/output.hpp, docs/robustness.md): a failed write leaves the
// previous file byte-identical and no temporary file behind; non-regular targets are refused
// and left alone; symbolic links and file modes survive a rewrite.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "gloam/exr.hpp"
#include "gloam/output.hpp"

namespace fs = std::filesystem;
using namespace gloam;

namespace {

// Per process (ctest runs tests, and maybe whole suites, side by side), removed at exit.
fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("gloam_output_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  static std::vector<fs::path> made;
  if (made.empty()) {
    std::atexit([] {
      std::error_code ec;
      for (const fs::path& d : made) fs::remove_all(d, ec);
    });
  }
  made.push_back(dir);
  return dir;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Frame frameOf(uint32_t w, uint32_t h, float value) {
  Frame f;
  f.width = w;
  f.height = h;
  f.beauty.width = w;
  f.beauty.height = h;
  f.beauty.channels = {"R", "G", "B", "A"};
  f.beauty.pixels.assign(size_t(w) * h * 4, value);
  return f;
}

// Runs `write` in a child whose files may not grow past `limit` bytes (RLIMIT_FSIZE, SIGXFSZ
// ignored so the write fails with EFBIG instead of killing it, as the gloam CLI arranges).
// True when the child saw a gloam::Error.
bool failsUnderFileSizeLimit(rlim_t limit, const std::function<void()>& write) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit r{limit, limit};
    setrlimit(RLIMIT_FSIZE, &r);
    int code = 1;
    try {
      write();
    } catch (const Error&) {
      code = 0;
    } catch (...) {
      code = 2;
    }
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

size_t entries(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST(Output, FailedWriteLeavesThePreviousFileByteIdentical) {
  const fs::path dir = freshDir("failed");
  struct Writer {
    const char* name;
    std::function<void(const std::string&, int)> write;  // path, generation (changes bytes)
  };
  const std::vector<Writer> writers = {
      {"out.exr", [](const std::string& p, int g) { writeExr(p, frameOf(64, 64, float(g))); }},
      {"out.png",
       [](const std::string& p, int g) {
         std::vector<uint8_t> px(64 * 64 * 4);
         uint32_t x = 2463534242u + uint32_t(g);  // xorshift noise: PNG cannot shrink it
         for (uint8_t& v : px) {
           x ^= x << 13, x ^= x >> 17, x ^= x << 5;
           v = uint8_t(x);
         }
         writePng(p, 64, 64, px);
       }},
      {"out.json", [](const std::string& p,
                      int g) { writeFileAtomically(p, std::string(4096, char('a' + g)), "JSON"); }},
  };
  for (const Writer& w : writers) {
    SCOPED_TRACE(w.name);
    const std::string path = (dir / w.name).string();
    w.write(path, 1);
    const std::string before = readAll(path);
    ASSERT_GT(before.size(), 512u);
    EXPECT_TRUE(failsUnderFileSizeLimit(256, [&] { w.write(path, 2); }));
    EXPECT_EQ(readAll(path), before) << "the previous output changed";
    // Without the limit the same write replaces it.
    w.write(path, 2);
    EXPECT_NE(readAll(path), before);
  }
  EXPECT_EQ(entries(dir), writers.size()) << "a temporary file was left behind";
}

TEST(Output, NonRegularTargetsAreRefusedAndLeftAlone) {
  const fs::path dir = freshDir("special");
  const std::vector<uint8_t> px(4, 255);
  // /dev/null: a failed or successful write must not replace it; it is refused up front.
  for (const char* dev : {"/dev/null"}) {
    SCOPED_TRACE(dev);
    try {
      writePng(dev, 1, 1, px);
      ADD_FAILURE() << "wrote to " << dev;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
    EXPECT_THROW(checkOutputPath(dev), Error);
    EXPECT_TRUE(fs::is_character_file(dev));
  }
  // A FIFO: opening it for writing would block; it is refused and stays a FIFO.
  const fs::path fifo = dir / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(writePng(fifo.string(), 1, 1, px), Error);
  EXPECT_THROW(checkOutputPath(fifo.string()), Error);
  EXPECT_TRUE(fs::is_fifo(fifo));
  // A device node of our own, like /dev/full (as root only: mknod needs it). `--png
  // /dev/full` once deleted the real one.
  const fs::path full = dir / "full";
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    EXPECT_THROW(writePng(full.string(), 1, 1, px), Error);
    EXPECT_THROW(writeExr(full.string(), frameOf(1, 1, 0.0f)), Error);
    EXPECT_TRUE(fs::is_character_file(full));
  }
  // A directory.
  EXPECT_THROW(writeFileAtomically(dir.string(), "x"), Error);
  EXPECT_TRUE(fs::is_directory(dir));
}

TEST(Output, CheckOutputPathNamesTheProblem) {
  const fs::path dir = freshDir("check");
  const auto message = [](const std::string& p) {
    try {
      checkOutputPath(p);
      return std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(message((dir / "fine.exr").string()), "");
  EXPECT_EQ(entries(dir), 0u) << "the check left its probe behind";
  EXPECT_NE(message((dir / "missing" / "x.exr").string()).find("does not exist"),
            std::string::npos);
  EXPECT_NE(message(dir.string()).find("is a directory"), std::string::npos);
  EXPECT_NE(message("/dev/null").find("not a regular file"), std::string::npos);
  EXPECT_NE(message("").find("empty path"), std::string::npos);
}

TEST(Output, SameFileIsFoundThroughDotsAndLinks) {
  const fs::path dir = freshDir("same");
  fs::create_directories(dir / "a");
  fs::create_symlink("a", dir / "link");
  const std::string x = (dir / "a" / "x.exr").string();
  EXPECT_TRUE(sameOutputFile(x, (dir / "a" / "." / "x.exr").string()));
  EXPECT_TRUE(sameOutputFile(x, (dir / "link" / ".." / "a" / "x.exr").string()));
  EXPECT_TRUE(sameOutputFile(x, (dir / "link" / "x.exr").string()));
  EXPECT_FALSE(sameOutputFile(x, (dir / "a" / "y.exr").string()));
}

TEST(Output, ALinkIsFollowedAndTheModeKept) {
  const fs::path dir = freshDir("link");
  const fs::path real = dir / "real.json", link = dir / "link.json";
  writeFileAtomically(real.string(), "old");
  fs::permissions(real, fs::perms(0640));
  fs::create_symlink("real.json", link);
  writeFileAtomically(link.string(), "new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(readAll(real), "new");
  EXPECT_EQ(fs::status(real).permissions() & fs::perms::all, fs::perms(0640));
}
