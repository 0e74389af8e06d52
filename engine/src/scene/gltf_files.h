#pragma once
// The files a glTF load reads (gltf_files.cpp): the model itself, and the buffers and images
// its URIs name, through tinygltf's file-system callbacks. URIs are confined to the model's
// folder and the caller's allowed roots; every read is a regular file within the budget.
#include <tiny_gltf.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scene/gltf_internal.h"

namespace gloam::gltf {

class FileAccess {
 public:
  // Opens nothing yet; `allowedRoots` are folders besides the model's own (LoadOptions).
  FileAccess(const Context& ctx, const std::string& modelPath,
             const std::vector<std::string>& allowedRoots);

  // The model file's bytes. Fails for a missing file, a directory or anything else that is
  // not a regular file, and past the budget's file-bytes; then fixes the model's folder.
  std::string readModel();

  // Callbacks for tinygltf::TinyGLTF::SetFsCallbacks, reading through this object. They never
  // throw (tinygltf is C++ but not written for exceptions passing through it): a refusal is
  // recorded, tinygltf is told the file does not exist, and error() has the message.
  tinygltf::FsCallbacks callbacks();
  // The model's folder after symbolic links are resolved: tinygltf's base_dir.
  const std::string& baseDir() const { return dir_.native(); }
  // The first refusal (an escaping URI, a non-regular file, the budget), or empty.
  const std::string& error() const { return error_; }

  // Where `uri` (relative to the model's folder, already %-decoded) leads, with `..` taken as
  // URI syntax (RFC 3986 dot segments) and every symbolic link resolved, even dangling ones.
  // Empty, with `why`, when any step lies outside the allowed folders; the decision never
  // looks at a path outside them, so it reveals nothing about what exists there.
  std::filesystem::path resolve(const std::string& uri, std::string& why) const;

 private:
  static bool fileExists(const std::string& path, void* self);
  static std::string expandFilePath(const std::string& path, void* self);
  static bool readWholeFile(std::vector<unsigned char>* out, std::string* err,
                            const std::string& path, void* self);
  static bool writeWholeFile(std::string* err, const std::string& path,
                             const std::vector<unsigned char>& contents, void* self);
  // The URI tinygltf joined onto base_dir (its other candidate, relative to the working
  // directory, is never read: empty).
  std::string uriOf(const std::string& joined) const;
  bool inside(const std::filesystem::path& p) const;
  void refuse(const std::string& message);

  const Context& ctx_;
  std::string model_;
  std::vector<std::filesystem::path> roots_;  // canonical; roots_[0] is the model's folder
  std::filesystem::path dir_;
  std::string error_;
};

}  // namespace gloam::gltf
