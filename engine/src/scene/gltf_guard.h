#pragma once
// The checks Scene::loadGltf makes before tinygltf sees a byte (gltf_guard.cpp): the JSON's
// nesting, size and glTF ids, the GLB container, and image headers. tinygltf 2.7 converts
// JSON to its Value type recursively (15,000 nested arrays overflow the stack), accepts
// negative ids as "absent" and decodes any image it is given, so these run first.
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/gltf_internal.h"

namespace gloam::gltf {

// Scans the JSON text once, without recursion: fails (naming the JSON path) when it nests
// deeper than budget.jsonDepth, holds more than budget.jsonValues values or is longer than
// budget.jsonBytes, or when a glTF id or count (indices, bufferView, scene, byteOffset, count,
// children, attributes, ...) is anything but a non-negative integer literal. Contents of
// `extras` are application data and are only counted. Malformed JSON is left to tinygltf.
void scanJson(const Context& ctx, std::string_view json);

// Checks a GLB container (spec 4.4): magic, version 2, the length field equal to the file
// size, the JSON chunk first, every chunk inside the file and 4-byte aligned, at most one BIN
// chunk and only directly after the JSON chunk. Returns the JSON chunk's text.
std::string_view checkGlb(const Context& ctx, std::string_view file);

// What a PNG or JPEG header says, read without decoding.
struct ImageHeader {
  uint32_t width = 0, height = 0;
  uint32_t bits = 8;  // per channel as stb_image will deliver it: 8, or 16 for 16-bit PNG
  const char* format = "";
};
// False, with `why`, for anything that is not a PNG or baseline/progressive JPEG header.
bool readImageHeader(const unsigned char* bytes, size_t size, ImageHeader& out, std::string& why);

}  // namespace gloam::gltf
