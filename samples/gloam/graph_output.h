#pragma once
// gloam render --graph F.svg|F.dot and --pipeline-cache F.
#include <string>

#include "gloam/gloam.hpp"

namespace gloam::cli {

// Writes the renderer's last frame graph: DOT text for a .dot path, otherwise an SVG drawn by
// Graphviz's `dot` (the graphviz package). Throws gloam::Error naming what failed.
void writeFrameGraph(const Renderer& renderer, const std::string& path);

// Seeds the context's pipeline cache from `path` when it exists (a cache of another device
// is ignored with a note on stderr); saveCache writes the cache back.
void loadCache(Context& ctx, const std::string& path);
void saveCache(const Context& ctx, const std::string& path);

}  // namespace gloam::cli
