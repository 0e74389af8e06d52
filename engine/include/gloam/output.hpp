#pragma once
// How Gloam writes files (docs/robustness.md): never in place. Every output is written to a
// temporary file in the target's folder, flushed to disk (fsync) and renamed over the target,
// so a failed write (a full disk, a file-size limit) leaves the previous file as it was, and
// nothing but that temporary file is ever removed. A target that exists but is not a regular
// file (a device such as /dev/null or /dev/full, a FIFO, a socket, a directory) is refused:
// renaming over it would replace it, and writing into it would not be this contract.
// A symbolic link is followed: the file it names is replaced, the link stays.
#include <string>
#include <string_view>

namespace gloam {

// Throws gloam::Error naming `path` when an output there would fail: the folder is missing
// or not writable (a temporary file is created there and removed to find out), the target is
// not a regular file, or it exists and is not writable. Call it for every output before the
// long work that produces them.
void checkOutputPath(const std::string& path);

// Whether `a` and `b` name the same file once `.`, `..` and symbolic links are resolved
// (also when neither exists yet), so two outputs never overwrite each other.
bool sameOutputFile(const std::string& a, const std::string& b);

// Replaces `path` with `bytes` as described above; throws gloam::Error naming `path` and the
// cause (`kind` says what was written, e.g. "PNG") on failure, leaving `path` untouched.
void writeFileAtomically(const std::string& path, std::string_view bytes,
                         const char* kind = "file");

}  // namespace gloam
