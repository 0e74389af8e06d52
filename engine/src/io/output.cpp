// Outputs by temporary file, fsync and rename (see gloam/output.hpp). Before this, a failed
// PNG write removed the target whatever it was (as root, `--png /dev/full` deleted the device
// node) and a failed EXR or JSON write left a truncated file where a good one had been.
#include "gloam/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "gloam/error.hpp"

namespace gloam {

namespace fs = std::filesystem;

namespace {

std::string errnoText(int e) {
  return std::strerror(e);
}

// The file an output path names: symbolic links resolved, relative paths made absolute.
fs::path targetOf(const std::string& path) {
  std::error_code ec;
  fs::path t = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path) : t;
}

// Refuses what rename() would destroy or cannot replace. Empty when `t` is fine.
std::string refusalFor(const fs::path& t, bool checkWritable) {
  struct stat st {};
  if (::stat(t.c_str(), &st) != 0) {
    if (errno == ENOENT) return {};
    return errnoText(errno);
  }
  if (S_ISDIR(st.st_mode)) return "it is a directory";
  if (!S_ISREG(st.st_mode)) {
    return "it exists and is not a regular file (a device, FIFO or socket); outputs are written "
           "to a temporary file renamed over the target, which would replace it, so only "
           "regular files are written";
  }
  if (checkWritable && ::access(t.c_str(), W_OK) != 0) {
    return "it exists and is not writable (" + errnoText(errno) + ")";
  }
  return {};
}

// The permission bits a new file gets from open(..., 0666): the umask read without
// changing it (umask() would, for the whole process, for a moment).
mode_t newFileMode() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Umask:", 0) == 0)
      return 0666 & ~mode_t(std::strtoul(line.c_str() + 6, nullptr, 8));
  }
  return 0644;
}

// A temporary file next to the target, removed unless it was renamed over the target.
class TempFile {
 public:
  TempFile(const fs::path& target, const std::string& prefix) : prefix_(prefix) {
    const fs::path dir = target.parent_path();
    std::string name = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ < 0) {
      throw Error(prefix_ + "cannot create a temporary file in '" + dir.string() + "' (" +
                  errnoText(errno) + ")");
    }
    path_ = name;
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());  // ours: created by mkostemp above
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  void write(std::string_view bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(errno, "writing failed after " + std::to_string(done) + " bytes");
      done += size_t(n);
    }
  }

  // fsync, close, rename: the target is replaced only by a complete file on disk.
  void commit(const fs::path& target) {
    struct stat st {};
    const mode_t mode = ::stat(target.c_str(), &st) == 0 ? st.st_mode & 07777 : newFileMode();
    if (::fchmod(fd_, mode) != 0) fail(errno, "cannot set the file mode");
    if (::fsync(fd_) != 0) fail(errno, "flushing to disk failed");
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail(errno, "closing failed");
    if (::rename(path_.c_str(), target.c_str()) != 0)
      fail(errno, "renaming over the target failed");
    path_.clear();
    // The rename itself reaches the disk with the folder's metadata; best effort.
    const int dir = ::open(target.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }

 private:
  [[noreturn]] void fail(int e, const std::string& what) {
    throw Error(prefix_ + what + " (" + errnoText(e) + "); the previous file is untouched");
  }

  std::string prefix_;
  std::string path_;
  int fd_ = -1;
};

}  // namespace

void checkOutputPath(const std::string& path) {
  const std::string prefix = "cannot write '" + path + "': ";
  if (path.empty()) throw Error("cannot write to an empty path");
  const fs::path t = targetOf(path);
  if (const std::string why = refusalFor(t, true); !why.empty()) throw Error(prefix + why);
  const fs::path dir = t.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(prefix + "directory '" + dir.string() + "' does not exist");
  }
  // Only creating a file there proves it can be done (permissions, a read-only mount, ...).
  TempFile probe(t, prefix);
}

bool sameOutputFile(const std::string& a, const std::string& b) {
  const fs::path ta = targetOf(a), tb = targetOf(b);
  if (ta == tb) return true;
  std::error_code ec;
  return fs::equivalent(ta, tb, ec);  // hard links to one file
}

void writeFileAtomically(const std::string& path, std::string_view bytes, const char* kind) {
  const std::string prefix = std::string("cannot write ") + kind + " '" + path + "': ";
  const fs::path t = targetOf(path);
  if (const std::string why = refusalFor(t, false); !why.empty()) throw Error(prefix + why);
  TempFile file(t, prefix);
  file.write(bytes);
  file.commit(t);
}

}  // namespace gloam
