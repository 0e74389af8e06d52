// The compiled frame graph as Graphviz DOT (gloam render --graph, docs/architecture.md): a
// chart with one column per pass in recording order (culled passes greyed, at the end) and
// one row per resource, its lifetime drawn across the passes that keep it alive and coloured
// by the arena it shares (W: written, R: read), with its bytes and its offset in the arena.
#include <cstdio>
#include <sstream>

#include "graph/frame_graph.h"

namespace gloam::graph {

namespace {

std::string html(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MiB", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

// Distinct pale fills for transient resources: rows of one colour share nothing, and the
// offsets say who shares memory with whom.
const char* rowColor(uint32_t i) {
  static const char* colors[] = {"#fde2c8", "#d8ecd0", "#dcd6f0", "#f6d5dc",
                                 "#d3e9f5", "#f3efc2", "#e4d8cc", "#cfe8e2"};
  return colors[i % 8];
}

}  // namespace

std::string toDot(const FrameGraph& g, const CompiledGraph& c) {
  const auto& passes = g.passes();
  const auto& res = g.resources();
  // Columns: the alive passes in recording order, then the culled ones.
  std::vector<uint32_t> columns;
  for (const CompiledPass& p : c.passes) columns.push_back(p.pass);
  for (uint32_t p : c.culled) columns.push_back(p);
  const size_t alive = c.passes.size();

  std::ostringstream o;
  o << "digraph frame {\n  node [shape=plaintext, fontname=\"Helvetica\", fontsize=10];\n"
    << "  chart [label=<<TABLE BORDER=\"0\" CELLBORDER=\"1\" CELLSPACING=\"0\" "
       "CELLPADDING=\"3\">\n";
  // Header: pass numbers (names are in the legend below, to keep the columns narrow).
  o << "<TR><TD ALIGN=\"LEFT\"><B>resource</B></TD><TD><B>bytes</B></TD>"
    << "<TD><B>arena @ offset</B></TD>";
  for (size_t i = 0; i < columns.size(); ++i)
    o << "<TD" << (i >= alive ? " BGCOLOR=\"#dddddd\"" : "") << "><B>"
      << (i >= alive ? "x" : std::to_string(i)) << "</B></TD>";
  o << "</TR>\n";
  uint32_t row = 0;
  for (uint32_t r = 0; r < res.size(); ++r) {
    const Resource& rr = res[r];
    const Span& span = c.lifetimes[r];
    if (!span.used() && rr.lifetime == Lifetime::Imported) continue;  // imports nobody used
    const bool transient = rr.lifetime == Lifetime::Transient;
    const char* fill = !span.used()                          ? "#eeeeee"
                       : transient                           ? rowColor(row++)
                       : rr.lifetime == Lifetime::Persistent ? "#c9d7ee"
                                                             : "#e8e8e8";
    std::string what =
        rr.isImage ? std::to_string(rr.image.width) + "x" + std::to_string(rr.image.height) +
                         (rr.image.mips > 1 ? ", " + std::to_string(rr.image.mips) + " mips" : "")
                   : std::string("buffer");
    o << "<TR><TD ALIGN=\"LEFT\">" << html(rr.name()) << " <FONT COLOR=\"#777777\">" << what
      << "</FONT></TD>";
    const Placement& pl = c.placements[r];
    o << "<TD ALIGN=\"RIGHT\">" << (pl.arena != kAll ? mib(pl.size) : std::string("")) << "</TD>";
    if (pl.arena != kAll)
      o << "<TD ALIGN=\"RIGHT\">" << pl.arena << " @ " << mib(pl.offset) << "</TD>";
    else
      o << "<TD>"
        << (transient                             ? "unused"
            : rr.lifetime == Lifetime::Persistent ? "persistent"
                                                  : "imported")
        << "</TD>";
    for (size_t i = 0; i < columns.size(); ++i) {
      const Pass& p = passes[columns[i]];
      bool reads = false, writes = false;
      for (const Access& a : p.accesses)
        if (a.resource == r) reads |= a.reads, writes |= a.writes;
      const std::string mark = writes && reads ? "RW" : writes ? "W" : reads ? "R" : "";
      const bool live = i < alive && span.used() && i >= span.first && i <= span.last;
      const char* bg = i >= alive ? "#f2f2f2" : live ? fill : "#ffffff";
      o << "<TD BGCOLOR=\"" << bg << "\">"
        << (i >= alive && !mark.empty() ? "<FONT COLOR=\"#999999\">" + mark + "</FONT>" : mark)
        << "</TD>";
    }
    o << "</TR>\n";
  }
  o << "</TABLE>>];\n";
  // Legend: the passes by number, culled ones greyed.
  o << "  legend [label=<<TABLE BORDER=\"0\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"1\">";
  for (size_t i = 0; i < columns.size(); ++i) {
    const Pass& p = passes[columns[i]];
    o << "<TR><TD ALIGN=\"RIGHT\">" << (i >= alive ? "x" : std::to_string(i))
      << "</TD><TD ALIGN=\"LEFT\">"
      << (i >= alive ? "<FONT COLOR=\"#999999\">" + html(p.name) + " (culled)</FONT>"
                     : html(p.name));
    if (i < alive) {
      const size_t b = c.passes[i].barriers.size();
      o << " <FONT COLOR=\"#777777\">" << b << " barrier" << (b == 1 ? "" : "s") << "</FONT>";
    }
    o << "</TD></TR>";
  }
  o << "</TABLE>>];\n  chart -> legend [style=invis];\n";
  o << "  label=\"transient memory: " << mib(c.aliasedBytes) << " in " << c.arenas.size()
    << " arena(s); " << mib(c.transientBytes) << " if each resource had its own\";\n"
    << "  labelloc=t; fontname=\"Helvetica\"; fontsize=11;\n}\n";
  return o.str();
}

}  // namespace gloam::graph
