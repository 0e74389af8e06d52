// The compiled frame graph as Graphviz DOT (gloam render --graph, docs/architecture.md).
#include <cstdio>
#include <sstream>

#include "graph/frame_graph.h"

namespace gloam::graph {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MiB", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

// One fill colour per arena, so resources that share memory read as a family.
const char* arenaColor(uint32_t arena) {
  static const char* colors[] = {"#fde2c8", "#d8ecd0", "#dcd6f0", "#f6d5dc"};
  return colors[arena % 4];
}

}  // namespace

std::string toDot(const FrameGraph& g, const CompiledGraph& c) {
  std::ostringstream o;
  o << "digraph frame {\n"
    << "  rankdir=LR; nodesep=0.15; ranksep=0.35;\n"
    << "  node [fontname=\"Helvetica\", fontsize=9];\n"
    << "  edge [arrowsize=0.5, color=\"#555555\"];\n";
  // Passes, in recording order, kept in a row by invisible edges.
  std::vector<int> order(g.passes().size(), -1);
  for (uint32_t i = 0; i < c.passes.size(); ++i) order[c.passes[i].pass] = int(i);
  std::string previous;
  for (uint32_t p = 0; p < g.passes().size(); ++p) {
    const Pass& pass = g.passes()[p];
    const std::string id = "p" + std::to_string(p);
    if (order[p] >= 0) {
      size_t barriers = c.passes[size_t(order[p])].barriers.size();
      o << "  " << id << " [shape=box, style=\"filled,rounded\", fillcolor=\"#cfe2f3\", label=\""
        << order[p] << ": " << escape(pass.name) << "\\n"
        << barriers << " barrier" << (barriers == 1 ? "" : "s") << "\"];\n";
    } else {
      o << "  " << id << " [shape=box, style=\"dashed,rounded\", color=\"#aaaaaa\", "
        << "fontcolor=\"#999999\", label=\"" << escape(pass.name) << "\\nculled\"];\n";
    }
    if (!previous.empty()) o << "  " << previous << " -> " << id << " [style=invis, weight=20];\n";
    previous = id;
  }
  // Resources: transient ones with lifetime and place in their arena.
  for (uint32_t r = 0; r < g.resources().size(); ++r) {
    const Resource& res = g.resources()[r];
    const Span& s = c.lifetimes[r];
    const std::string id = "r" + std::to_string(r);
    std::string label = escape(res.name());
    if (res.isImage) {
      label += "\\n" + std::to_string(res.image.width) + "x" + std::to_string(res.image.height);
      if (res.image.mips > 1) label += ", " + std::to_string(res.image.mips) + " mips";
    } else {
      label += "\\nbuffer";
    }
    std::string style;
    if (!s.used()) {
      o << "  " << id << " [shape=ellipse, style=dashed, color=\"#aaaaaa\", fontcolor=\"#999999\", "
        << "label=\"" << label << "\\nunused\"];\n";
      continue;
    }
    const std::string span =
        "passes " + std::to_string(s.first) + "-" +
        (s.last >= c.passes.size() ? std::string("end") : std::to_string(s.last));
    if (res.lifetime == Lifetime::Transient) {
      const Placement& pl = c.placements[r];
      label += "\\n" + span + "\\narena " + std::to_string(pl.arena) + " @ " + mib(pl.offset) +
               ", " + mib(pl.size);
      o << "  " << id << " [shape=ellipse, style=filled, fillcolor=\"" << arenaColor(pl.arena)
        << "\", label=\"" << label << "\"];\n";
    } else {
      const char* kind = res.lifetime == Lifetime::Persistent ? "persistent" : "imported";
      o << "  " << id << " [shape=note, style=filled, fillcolor=\"#eeeeee\", label=\"" << label
        << "\\n"
        << kind << "\"];\n";
    }
  }
  // Reads point into a pass, writes out of it (red).
  for (uint32_t p = 0; p < g.passes().size(); ++p) {
    const Pass& pass = g.passes()[p];
    std::vector<std::pair<uint32_t, bool>> seen;
    for (const Access& a : pass.accesses) {
      const std::pair<uint32_t, bool> key{a.resource, a.writes};
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
      seen.push_back(key);
      const std::string rid = "r" + std::to_string(a.resource), pid = "p" + std::to_string(p);
      const char* dim = order[p] < 0 ? ", style=dashed, color=\"#bbbbbb\"" : "";
      if (a.writes)
        o << "  " << pid << " -> " << rid << " [color=\"#c0392b\"" << dim << "];\n";
      else
        o << "  " << rid << " -> " << pid << " [" << (dim[0] ? dim + 2 : "") << "];\n";
    }
  }
  o << "  label=\"transient memory: " << mib(c.aliasedBytes) << " in " << c.arenas.size()
    << " arena(s), " << mib(c.transientBytes) << " without aliasing\"; fontsize=10;\n";
  o << "}\n";
  return o.str();
}

}  // namespace gloam::graph
