// Reading a glTF model's files (see gltf_files.h). tinygltf 2.7's own callbacks follow any
// URI (`../../etc/shadow`, absolute paths, and a second try relative to the working
// directory), name the resolved path and size in their messages, and read a directory as a
// file (std::bad_alloc); these replace them.
#include "scene/gltf_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "gloam/error.hpp"

namespace gloam::gltf {

namespace fs = std::filesystem;
using std::to_string;

namespace {

constexpr int kMaxSymlinks = 40;  // as the kernel's path walk (MAXSYMLINKS)
const char* const kAllowHint =
    " (a caller may allow more folders: LoadOptions::allowedRoots, gloam --allow-path DIR)";

bool within(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

// Reads a regular file whole, within the budget's file-bytes; false with `why` otherwise.
// O_NONBLOCK keeps a FIFO from blocking the open; the type check right after refuses it.
template <class Bytes>
bool readRegular(const fs::path& path, int extraFlags, const Context& ctx, const std::string& who,
                 Bytes& bytes, std::string& why) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | extraFlags);
  if (fd < 0) {
    why = "cannot open " + who + " (" + std::strerror(errno) + ")";
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0;
  if (!ok) {
    why = "cannot stat " + who + " (" + std::strerror(errno) + ")";
  } else if (S_ISDIR(st.st_mode)) {
    why = who + " is a directory";
    ok = false;
  } else if (!S_ISREG(st.st_mode)) {
    why = who + " is not a regular file (a device, FIFO or socket)";
    ok = false;
  } else {
    ok = ctx.tryCharge(ctx.used.fileBytes, uint64_t(st.st_size), ctx.budget.fileBytes, "file-bytes",
                       who, why);
  }
  if (ok) {
    bytes.resize(size_t(st.st_size));
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        why = "reading " + who + " failed after " + to_string(done) + " bytes" +
              (n < 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string());
        ok = false;
        break;
      }
      done += size_t(n);
    }
  }
  ::close(fd);
  return ok;
}

}  // namespace

FileAccess::FileAccess(const Context& ctx, const std::string& modelPath,
                       const std::vector<std::string>& allowedRoots)
    : ctx_(ctx), model_(modelPath) {
  for (const std::string& r : allowedRoots) {
    std::error_code ec;
    const fs::path c = fs::canonical(r, ec);
    if (ec || !fs::is_directory(c, ec)) {
      throw Error("allowed root '" + r + "' is not a directory");
    }
    roots_.push_back(c);
  }
}

std::string FileAccess::readModel() {
  std::string bytes, why;
  if (!readRegular(model_, 0, ctx_, "the file", bytes, why)) ctx_.fail(why);
  std::error_code ec;
  dir_ = fs::canonical(fs::absolute(fs::path(model_), ec).parent_path(), ec);
  if (ec) ctx_.fail("cannot resolve the model's folder (" + ec.message() + ")");
  return bytes;
}

bool FileAccess::inside(const fs::path& p) const {
  if (within(p, dir_)) return true;
  return std::any_of(roots_.begin(), roots_.end(), [&](const fs::path& r) { return within(p, r); });
}

fs::path FileAccess::resolve(const std::string& uri, std::string& why) const {
  const std::string named = "URI '" + uri + "'";
  const fs::path u(uri);
  if (uri.empty()) {
    why = "an empty URI";
    return {};
  }
  if (u.is_absolute() && roots_.empty()) {
    why = named + " is an absolute path; only the model's folder is read" + kAllowHint;
    return {};
  }
  // By name alone first: nothing outside the allowed folders is ever looked at.
  const fs::path lexical = (u.is_absolute() ? u : dir_ / u).lexically_normal();
  const fs::path* root = within(lexical, dir_) ? &dir_ : nullptr;
  for (const fs::path& r : roots_) {
    if (!root && within(lexical, r)) root = &r;
  }
  const std::string outside =
      named + " leads outside the model's folder" + (roots_.empty() ? "" : " and allowed roots");
  if (!root) {
    why = outside + kAllowHint;
    return {};
  }
  // Then link by link from that folder, refusing the first step that leaves the allowed ones.
  std::vector<fs::path> todo;
  for (const fs::path& c : lexical.lexically_relative(*root)) todo.push_back(c);
  std::reverse(todo.begin(), todo.end());
  fs::path cur = *root;
  int links = 0;
  while (!todo.empty()) {
    const fs::path c = todo.back();
    todo.pop_back();
    if (c.empty() || c == ".") continue;
    if (c == "..") {
      cur = cur.parent_path();
      if (!inside(cur)) {
        why = outside + " through a symbolic link" + kAllowHint;
        return {};
      }
      continue;
    }
    const fs::path next = cur / c;
    struct stat st {};
    if (::lstat(next.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) {
      cur = next;
      continue;
    }
    std::error_code ec;
    const fs::path target = fs::read_symlink(next, ec);
    if (ec || ++links > kMaxSymlinks) {
      why = named + ": symbolic links could not be resolved" +
            (ec ? " (" + ec.message() + ")" : std::string(" (too many)"));
      return {};
    }
    // The link's target, relative to the (fully resolved) folder holding the link, judged by
    // name like the URI itself, then walked from the allowed folder it lies in.
    const fs::path t = (target.is_absolute() ? target : cur / target).lexically_normal();
    const fs::path* r = within(t, dir_) ? &dir_ : nullptr;
    for (const fs::path& x : roots_) {
      if (!r && within(t, x)) r = &x;
    }
    if (!r) {
      why = outside + " through a symbolic link" + kAllowHint;
      return {};
    }
    cur = *r;
    std::vector<fs::path> rest;
    for (const fs::path& x : t.lexically_relative(*r)) rest.push_back(x);
    todo.insert(todo.end(), rest.rbegin(), rest.rend());
  }
  return cur;
}

std::string FileAccess::uriOf(const std::string& joined) const {
  std::string prefix = dir_.native();
  if (prefix.empty() || prefix.back() != '/') prefix += '/';
  return joined.rfind(prefix, 0) == 0 ? joined.substr(prefix.size()) : std::string();
}

void FileAccess::refuse(const std::string& message) {
  if (error_.empty()) error_ = message;
}

tinygltf::FsCallbacks FileAccess::callbacks() {
  tinygltf::FsCallbacks c;
  c.FileExists = &FileAccess::fileExists;
  c.ExpandFilePath = &FileAccess::expandFilePath;
  c.ReadWholeFile = &FileAccess::readWholeFile;
  c.WriteWholeFile = &FileAccess::writeWholeFile;
  c.user_data = this;
  return c;
}

bool FileAccess::fileExists(const std::string& path, void* self) {
  auto& f = *static_cast<FileAccess*>(self);
  const std::string uri = f.uriOf(path);
  if (uri.empty()) return false;  // tinygltf's second guess, relative to the working directory
  std::string why;
  const fs::path real = f.resolve(uri, why);
  if (real.empty()) {
    f.refuse(why);
    return false;
  }
  struct stat st {};
  return ::stat(real.c_str(), &st) == 0;  // inside the model's folder: saying so reveals nothing
}

std::string FileAccess::expandFilePath(const std::string& path, void*) {
  // tinygltf's default runs wordexp() (`~`, `$VAR`) on file names taken from the model.
  return path;
}

bool FileAccess::readWholeFile(std::vector<unsigned char>* out, std::string* err,
                               const std::string& path, void* self) {
  auto& f = *static_cast<FileAccess*>(self);
  const std::string uri = f.uriOf(path);
  std::string why;
  const fs::path real = uri.empty() ? fs::path() : f.resolve(uri, why);
  // O_NOFOLLOW: every link was resolved above; one appearing since is not followed.
  if (real.empty() || !readRegular(real, O_NOFOLLOW, f.ctx_, "URI '" + uri + "'", *out, why)) {
    f.refuse(why);
    if (err) *err += why;
    return false;
  }
  return true;
}

bool FileAccess::writeWholeFile(std::string* err, const std::string&,
                                const std::vector<unsigned char>&, void*) {
  if (err) *err += "loading never writes files";
  return false;
}

}  // namespace gloam::gltf
