#include "graph/frame_graph.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <numeric>

#include "gloam/error.hpp"
#include "vk/resources.h"

namespace gloam::graph {

// ---- declarations -----------------------------------------------------------------------

std::string_view Pass::timingKey() const {
  const std::string_view n = name;
  return n.substr(0, n.find('/'));
}

vk::SetLayout Pass::setLayout() const {
  vk::SetLayout layout;
  for (const BindingDecl& b : bindings) {
    const VkShaderStageFlags stages =
        vk::isGraphicsUse(b.use) ? VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT
                                 : VK_SHADER_STAGE_COMPUTE_BIT;
    layout.push_back({b.binding, b.type, stages});
  }
  std::sort(layout.begin(), layout.end(),
            [](const vk::Binding& a, const vk::Binding& b) { return a.binding < b.binding; });
  return layout;
}

namespace {

// Compute uses that become their graphics twins when the pass turns out to be a raster pass
// (bindings may be declared before the attachments).
Use graphicsTwin(Use u) {
  switch (u) {
    case Use::SampledCompute:
      return Use::SampledFragment;
    case Use::UniformCompute:
      return Use::UniformGraphics;
    case Use::StorageBufferReadCompute:
      return Use::StorageBufferReadGraphics;
    default:
      return u;
  }
}

bool readsByNature(Use u) {
  switch (u) {
    case Use::StorageReadWriteCompute:
    case Use::StorageBufferReadWriteCompute:
      return true;
    default:
      return !vk::useInfo(u).writes;
  }
}

[[noreturn]] void misuse(const Pass& p, const std::string& what) {
  throw Error("frame graph: pass '" + p.name + "': " + what);
}

}  // namespace

ImageRef PassBuilder::createImage(ImageInfo info) {
  if (info.format == VK_FORMAT_UNDEFINED || info.width == 0 || info.height == 0 || info.mips == 0 ||
      info.layers == 0)
    misuse(pass_, "image '" + info.name + "' needs a format and non-zero sizes");
  Resource r;
  r.isImage = true;
  r.image = std::move(info);
  return ImageRef{graph_.add(std::move(r))};
}

BufferRef PassBuilder::createBuffer(BufferInfo info) {
  if (info.size == 0) misuse(pass_, "buffer '" + info.name + "' has size 0");
  Resource r;
  r.isImage = false;
  r.buffer = std::move(info);
  return BufferRef{graph_.add(std::move(r))};
}

void PassBuilder::access(uint32_t resource, Use use, SubRange range, bool extraRead,
                         bool fullWrite) {
  if (resource >= graph_.resources_.size()) misuse(pass_, "uses a resource of another graph");
  const Resource& r = graph_.resources_[resource];
  const vk::UseInfo u = vk::useInfo(use);
  if (use == Use::Undefined || use == Use::Count) misuse(pass_, "a use must be a real use");
  if ((u.target == vk::UseTarget::Image && !r.isImage) ||
      (u.target == vk::UseTarget::Buffer && r.isImage))
    misuse(pass_, std::string("use ") + std::string(vk::toString(use)) + " does not apply to '" +
                      r.name() + "'");
  Access a{resource, use, range};
  a.writes = u.writes;
  a.reads = readsByNature(use) || extraRead;
  a.fullWrite = a.writes && fullWrite && !a.reads;
  pass_.accesses.push_back(a);
}

void PassBuilder::use(ImageRef image, Use use, SubRange range, Coverage coverage) {
  access(image.id, use, range, coverage == Coverage::Partial, coverage == Coverage::Full);
}

void PassBuilder::use(BufferRef buffer, Use use, Coverage coverage) {
  access(buffer.id, use, {}, coverage == Coverage::Partial, coverage == Coverage::Full);
}

void PassBuilder::sampled(uint32_t binding, ImageRef image, SubRange range) {
  access(image.id, Use::SampledCompute, range, false, false);
  pass_.bindings.push_back(
      {binding, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, image.id, range, Use::SampledCompute});
}

void PassBuilder::storage(uint32_t binding, ImageRef image, Use use, SubRange range,
                          Coverage coverage) {
  if (use != Use::StorageReadCompute && use != Use::StorageWriteCompute &&
      use != Use::StorageReadWriteCompute)
    misuse(pass_, "a storage image binding needs a Storage*Compute use");
  access(image.id, use, range, coverage == Coverage::Partial, coverage == Coverage::Full);
  pass_.bindings.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, image.id, range, use});
}

void PassBuilder::uniform(uint32_t binding, BufferRef buffer) {
  access(buffer.id, Use::UniformCompute, {}, false, false);
  pass_.bindings.push_back(
      {binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, buffer.id, {}, Use::UniformCompute});
}

void PassBuilder::texels(uint32_t binding, BufferRef buffer, VkFormat format) {
  (void)vk::formatBytes(format);  // throws for a format without a known texel size
  access(buffer.id, Use::TexelBufferReadCompute, {}, false, false);
  pass_.bindings.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, buffer.id, {},
                            Use::TexelBufferReadCompute, format});
}

void PassBuilder::storage(uint32_t binding, BufferRef buffer, Use use, Coverage coverage) {
  if (use != Use::StorageBufferReadCompute && use != Use::StorageBufferWriteCompute &&
      use != Use::StorageBufferReadWriteCompute)
    misuse(pass_, "a storage buffer binding needs a StorageBuffer*Compute use");
  access(buffer.id, use, {}, coverage == Coverage::Partial, coverage == Coverage::Full);
  pass_.bindings.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffer.id, {}, use});
}

void PassBuilder::color(ImageRef image, LoadOp load, VkClearColorValue clear) {
  pass_.graphics = true;
  access(image.id, Use::ColorAttachment, {}, load == LoadOp::Load, load != LoadOp::Load);
  AttachmentDecl a{image.id, load, {}};
  a.clear.color = clear;
  pass_.colors.push_back(a);
}

void PassBuilder::depth(ImageRef image, LoadOp load, bool write, float clearDepth) {
  pass_.graphics = true;
  if (pass_.depth) misuse(pass_, "a pass has at most one depth attachment");
  if (!write && load != LoadOp::Load) misuse(pass_, "a read-only depth attachment must load");
  access(image.id, write ? Use::DepthAttachment : Use::DepthTestReadOnly, {},
         load == LoadOp::Load && write, load != LoadOp::Load);
  AttachmentDecl a{image.id, load, {}, write};
  a.clear.depthStencil = {clearDepth, 0};
  pass_.depth = a;
}

ProgramRef PassBuilder::program(const ComputeProgram& p) {
  vk::ComputeProgramDesc d;
  d.name = p.name;
  d.shader = p.shader;
  d.spec = p.spec;
  d.pushBytes = p.pushBytes;
  pass_.computePrograms.push_back(std::move(d));
  return ProgramRef{uint32_t(pass_.computePrograms.size() - 1)};
}

ProgramRef PassBuilder::program(const GraphicsProgram& p) {
  pass_.graphics = true;
  vk::GraphicsProgramDesc d;
  d.name = p.name;
  d.vertex = p.vertex;
  d.fragment = p.fragment;
  d.fragmentSpec = p.fragmentSpec;
  d.pushBytes = p.pushBytes;
  d.pushStages = p.pushStages;
  d.vertexLayout = p.vertexLayout;
  d.depthCompare = p.depthCompare;
  d.premultipliedBlend = p.premultipliedBlend;
  d.additiveBlend = p.additiveBlend;
  d.sets = p.extraSets;  // set 0 is inserted when the pass is complete
  pass_.graphicsPrograms.push_back(std::move(d));
  return ProgramRef{uint32_t(pass_.graphicsPrograms.size() - 1)};
}

void PassBuilder::sideEffect() {
  pass_.sideEffect = true;
}

void PassBuilder::hoist() {
  pass_.hoist = true;
}

void PassBuilder::execute(ExecuteFn fn) {
  pass_.execute = std::move(fn);
}

void FrameGraph::complete(Pass& p) {
  if (p.graphics) {
    if (!p.computePrograms.empty()) misuse(p, "a raster pass cannot have compute programs");
    for (Access& a : p.accesses) a.use = graphicsTwin(a.use);
    for (BindingDecl& b : p.bindings) {
      b.use = graphicsTwin(b.use);
      if (vk::useInfo(b.use).writes) misuse(p, "raster passes write only attachments");
    }
  }
  for (size_t i = 0; i < p.bindings.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (p.bindings[i].binding == p.bindings[j].binding)
        misuse(p, "binding " + std::to_string(p.bindings[i].binding) + " declared twice");
  const vk::SetLayout set0 = p.setLayout();
  for (vk::ComputeProgramDesc& d : p.computePrograms) d.sets = {set0};
  for (vk::GraphicsProgramDesc& d : p.graphicsPrograms) {
    d.sets.insert(d.sets.begin(), set0);
    d.colorFormats.clear();
    for (const AttachmentDecl& a : p.colors)
      d.colorFormats.push_back(resources_[a.resource].image.format);
    d.depthFormat = p.depth ? resources_[p.depth->resource].image.format : VK_FORMAT_UNDEFINED;
    d.depthWrite = p.depth && p.depth->write;
  }
}

namespace {
std::atomic<uint64_t> nextGraphId{1};
}

FrameGraph::FrameGraph() : id_(nextGraphId++) {}
FrameGraph::FrameGraph(FrameGraph&& o) noexcept
    : passes_(std::move(o.passes_)), resources_(std::move(o.resources_)), id_(o.id_) {
  o.id_ = nextGraphId++;
}
FrameGraph& FrameGraph::operator=(FrameGraph&& o) noexcept {
  passes_ = std::move(o.passes_);
  resources_ = std::move(o.resources_);
  id_ = o.id_;
  o.id_ = nextGraphId++;
  return *this;
}

uint32_t FrameGraph::add(Resource r) {
  resources_.push_back(std::move(r));
  return uint32_t(resources_.size() - 1);
}

namespace {
ImageInfo infoOf(const vk::Image& image) {
  return {image.name(),   image.format(),    image.width(),
          image.height(), image.mipLevels(), image.layers()};
}

// An imported (or persistent) image or buffer resource entering in `initial`.
Resource foreign(Lifetime lifetime, const ImageInfo* image, const BufferInfo* buffer,
                 const vk::SyncState& initial, std::optional<FinalState> final = {}) {
  Resource r;
  r.isImage = image != nullptr;
  r.lifetime = lifetime;
  if (image) r.image = *image;
  if (buffer) r.buffer = *buffer;
  r.initial = initial;
  r.final = final;
  r.output = lifetime == Lifetime::Persistent;  // its content is for the next frame
  return r;
}
}  // namespace

ImageRef FrameGraph::importImage(vk::Image& image, std::optional<FinalState> final) {
  const ImageInfo info = infoOf(image);
  Resource r = foreign(Lifetime::Imported, &info, nullptr, image.syncState(), final);
  r.externalImage = &image;
  return ImageRef{add(std::move(r))};
}

BufferRef FrameGraph::importBuffer(vk::Buffer& buffer, std::optional<FinalState> final) {
  const BufferInfo info{buffer.name(), buffer.size()};
  Resource r = foreign(Lifetime::Imported, nullptr, &info, buffer.syncState(), final);
  r.externalBuffer = &buffer;
  return BufferRef{add(std::move(r))};
}

ImageRef FrameGraph::importRawImage(VkImage image, VkImageView view, const ImageInfo& info,
                                    const vk::SyncState& initial, const FinalState& final) {
  Resource r = foreign(Lifetime::Imported, &info, nullptr, initial, final);
  r.rawImage = image;
  r.rawView = view;
  return ImageRef{add(std::move(r))};
}

ImageRef FrameGraph::importImage(const ImageInfo& info, const vk::SyncState& initial) {
  return ImageRef{add(foreign(Lifetime::Imported, &info, nullptr, initial))};
}

BufferRef FrameGraph::importBuffer(const BufferInfo& info, const vk::SyncState& initial) {
  return BufferRef{add(foreign(Lifetime::Imported, nullptr, &info, initial))};
}

ImageRef FrameGraph::persistentImage(const ImageInfo& info, const vk::SyncState& initial) {
  return ImageRef{add(foreign(Lifetime::Persistent, &info, nullptr, initial))};
}

void FrameGraph::output(ImageRef image) {
  resources_.at(image.id).output = true;
}

void FrameGraph::output(BufferRef buffer) {
  resources_.at(buffer.id).output = true;
}

std::optional<ImageRef> FrameGraph::findImage(std::string_view name) const {
  for (uint32_t i = 0; i < resources_.size(); ++i)
    if (resources_[i].isImage && resources_[i].image.name == name) return ImageRef{i};
  return std::nullopt;
}

// ---- compile ----------------------------------------------------------------------------

MemoryNeeds estimateNeeds(const Resource& r, uint32_t) {
  MemoryNeeds n;
  if (!r.isImage) {
    n.size = r.buffer.size;
    return n;
  }
  const uint64_t texel = vk::formatBytes(r.image.format);
  for (uint32_t m = 0; m < r.image.mips; ++m)
    n.size += uint64_t(std::max(1u, r.image.width >> m)) * std::max(1u, r.image.height >> m) *
              texel * r.image.layers;
  return n;
}

bool CompiledGraph::alive(uint32_t pass) const {
  for (const CompiledPass& p : passes)
    if (p.pass == pass) return true;
  return false;
}

bool CompiledGraph::overlapsInMemory(uint32_t a, uint32_t b) const {
  const Placement& pa = placements[a];
  const Placement& pb = placements[b];
  if (pa.arena == kAll || pa.arena != pb.arena) return false;
  return pa.offset < pb.offset + pb.size && pb.offset < pa.offset + pa.size;
}

namespace {

uint64_t alignUp(uint64_t v, uint64_t a) {
  return a <= 1 ? v : (v + a - 1) / a * a;
}

uint32_t usageBits(bool image, Use u) {
  if (image) {
    switch (u) {
      case Use::TransferSrc:
        return VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      case Use::TransferDst:
        return VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      case Use::ColorAttachment:
        return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
      case Use::DepthAttachment:
      case Use::DepthTestReadOnly:
        return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
      case Use::SampledCompute:
      case Use::SampledFragment:
        return VK_IMAGE_USAGE_SAMPLED_BIT;
      case Use::StorageReadCompute:
      case Use::StorageWriteCompute:
      case Use::StorageReadWriteCompute:
        return VK_IMAGE_USAGE_STORAGE_BIT;
      default:
        return 0;
    }
  }
  switch (u) {
    case Use::TransferSrc:
      return VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    case Use::TransferDst:
      return VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    case Use::UniformCompute:
    case Use::UniformGraphics:
      return VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
    case Use::StorageBufferReadCompute:
    case Use::StorageBufferWriteCompute:
    case Use::StorageBufferReadWriteCompute:
    case Use::StorageBufferReadGraphics:
      return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    case Use::TexelBufferReadCompute:
      return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    case Use::VertexInput:
      return VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
    case Use::IndirectRead:
      return VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
    default:
      return 0;
  }
}

bool coversAll(const Resource& r, SubRange range) {
  if (!r.isImage) return true;
  const vk::SyncState s(r.image.mips, r.image.layers);
  const SubRange c = s.resolve(range);
  return c.baseMip == 0 && c.mipCount == r.image.mips && c.baseLayer == 0 &&
         c.layerCount == r.image.layers;
}

bool timeOverlap(const Span& a, const Span& b) {
  return !(a.last < b.first || b.last < a.first);
}

struct PlaceItem {
  uint32_t r;
  uint64_t size, align;
  uint32_t typeBits;
};

// One greedy placement in the given order: each resource goes to the lowest offset of the
// first memory-compatible arena where it meets no resource alive at the same time. Returns
// the total arena bytes; fills placements and arenas.
uint64_t placeInOrder(const std::vector<PlaceItem>& items, const std::vector<Span>& lifetimes,
                      std::vector<Placement>& placements, std::vector<Arena>& arenas) {
  arenas.clear();
  std::vector<std::vector<uint32_t>> members;  // per arena, placed resources
  std::vector<std::pair<uint64_t, uint64_t>> busy;
  std::vector<uint64_t> candidates;
  for (const PlaceItem& it : items) {
    uint32_t arena = kAll;
    for (uint32_t a = 0; a < arenas.size(); ++a)
      if (arenas[a].typeBits & it.typeBits) {
        arena = a;
        break;
      }
    if (arena == kAll) {
      arena = uint32_t(arenas.size());
      arenas.push_back({0, 1, it.typeBits});
      members.emplace_back();
    }
    busy.clear();  // [offset, end) of the resources alive at the same time
    for (uint32_t q : members[arena])
      if (timeOverlap(lifetimes[q], lifetimes[it.r]))
        busy.push_back({placements[q].offset, placements[q].offset + placements[q].size});
    candidates.assign(1, 0);
    for (auto [b, e] : busy) candidates.push_back(alignUp(e, it.align));
    std::sort(candidates.begin(), candidates.end());
    uint64_t offset = candidates.back();
    for (uint64_t cand : candidates) {
      const bool free = std::none_of(busy.begin(), busy.end(), [&](auto iv) {
        return cand < iv.second && iv.first < cand + it.size;
      });
      if (free) {
        offset = cand;
        break;
      }
    }
    placements[it.r] = {arena, offset, it.size};
    arenas[arena].size = std::max(arenas[arena].size, offset + it.size);
    arenas[arena].typeBits &= it.typeBits;
    arenas[arena].alignment = std::max(arenas[arena].alignment, it.align);
    members[arena].push_back(it.r);
  }
  uint64_t total = 0;
  for (const Arena& a : arenas) total += a.size;
  return total;
}

// Greedy placement is not optimal for any one order (interval packing is NP-hard), but the
// best of a few orders is close: largest first, longest-lived first, and earliest first.
// On the 1280x720 demo frame longest-lived first reaches the peak of the bytes alive at one
// time, where largest first left a 14 KB gap that pushed a 1.8 MB image past the end.
void place(CompiledGraph& c, const FrameGraph& g, const SizeFn& sizes, uint64_t granularity) {
  std::vector<PlaceItem> items;
  for (uint32_t r = 0; r < g.resources().size(); ++r) {
    const Resource& res = g.resources()[r];
    if (res.lifetime != Lifetime::Transient || !c.lifetimes[r].used()) continue;
    const MemoryNeeds n = sizes(res, c.usage[r]);
    const uint64_t align = std::max<uint64_t>({n.alignment, granularity, 1});
    items.push_back({r, alignUp(std::max<uint64_t>(n.size, 1), granularity), align, n.typeBits});
    c.transientBytes += items.back().size;
  }
  const auto& life = c.lifetimes;
  auto duration = [&](const PlaceItem& i) { return life[i.r].last - life[i.r].first; };
  using Less = std::function<bool(const PlaceItem&, const PlaceItem&)>;
  const Less orders[] = {
      [&](const PlaceItem& a, const PlaceItem& b) {
        return a.size != b.size ? a.size > b.size : life[a.r].first < life[b.r].first;
      },
      [&](const PlaceItem& a, const PlaceItem& b) {
        return duration(a) != duration(b) ? duration(a) > duration(b) : a.size > b.size;
      },
      [&](const PlaceItem& a, const PlaceItem& b) {
        return life[a.r].first != life[b.r].first ? life[a.r].first < life[b.r].first
                                                  : a.size > b.size;
      },
  };
  uint64_t best = ~0ull;
  std::vector<PlaceItem> bestOrder;
  std::vector<Placement> placements = c.placements;
  std::vector<Arena> arenas;
  auto tryOrder = [&](const std::vector<PlaceItem>& order) {
    const uint64_t total = placeInOrder(order, life, placements, arenas);
    if (total >= best) return false;
    best = total;
    bestOrder = order;
    c.placements = placements;
    c.arenas = arenas;
    return true;
  };
  for (const Less& less : orders) {
    std::stable_sort(items.begin(), items.end(), less);
    tryOrder(items);
  }
  // Then a short, deterministic local search: swapping two resources in the best order and
  // keeping the swap when it saves memory (runs only when the frame's structure changes).
  uint64_t seed = 0x2545f4914f6cdd1dull;
  for (int i = 0; i < 200 && bestOrder.size() > 1; ++i) {
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    std::vector<PlaceItem> order = bestOrder;
    std::swap(order[seed % order.size()], order[(seed >> 32) % order.size()]);
    tryOrder(order);
  }
  c.aliasedBytes = items.empty() ? 0 : best;
}

vk::SyncState fresh(const Resource& r) {
  return r.isImage ? vk::SyncState(r.image.mips, r.image.layers) : vk::SyncState::forBuffer();
}

// One walk over the alive passes deriving every barrier from the resources' states.
// `previous`: each transient resource's state at the end of the previous frame (the same
// plan), which its first use must wait for when the memory is its own or, through a global
// memory barrier, when other resources alias it.
void deriveBarriers(CompiledGraph& c, const FrameGraph& g,
                    const std::vector<vk::SyncState>& previous) {
  const auto& res = g.resources();
  std::vector<vk::SyncState> state(res.size());
  std::vector<bool> started(res.size(), false);
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (res[r].lifetime == Lifetime::Transient) {
      state[r] = previous[r];
    } else {
      state[r] = res[r].initial;
      if (state[r].mips() * state[r].layers() != res[r].subresources() ||
          state[r].buffer() == res[r].isImage)
        state[r] = fresh(res[r]);
    }
  }
  for (uint32_t i = 0; i < c.passes.size(); ++i) {
    CompiledPass& cp = c.passes[i];
    cp.barriers.clear();
    const Pass& p = g.passes()[cp.pass];
    for (const Access& a : p.accesses) {
      const uint32_t r = a.resource;
      const vk::UseInfo u = vk::useInfo(a.use);
      if (res[r].lifetime == Lifetime::Transient && !started[r]) {
        started[r] = true;
        // Who used this memory last: the resources placed over it that ended earlier in this
        // frame, and those that come later in it, whose last use was in the previous frame
        // (with the resource itself). Both: an earlier occupant may cover only part of these
        // bytes, and the rest was last touched by the previous frame (a host-target copy of
        // the LDR image that shares memory with this frame's first reflection image).
        VkPipelineStageFlags2 stages = previous[r].pendingStages();
        VkAccessFlags2 writes = previous[r].pendingWrites();
        bool aliased = false;
        for (uint32_t q = 0; q < res.size(); ++q) {
          if (q == r || !c.overlapsInMemory(q, r)) continue;
          aliased = true;
          const vk::SyncState& last =
              c.lifetimes[q].last < c.lifetimes[r].first ? state[q] : previous[q];
          stages |= last.pendingStages();
          writes |= last.pendingWrites();
        }
        if (aliased) {
          state[r] = fresh(res[r]);
          if (stages) {
            vk::RangeBarrier m{};
            m.masks = {stages,
                       u.stage,
                       writes,
                       u.access,
                       VK_IMAGE_LAYOUT_UNDEFINED,
                       VK_IMAGE_LAYOUT_UNDEFINED};
            cp.barriers.push_back({kAll, m});
            // The layout transition waits for the same work and makes its writes available.
            state[r].discardAfter(stages, writes);
          }
        } else {
          state[r].discard();
        }
      }
      std::vector<vk::RangeBarrier> out;
      state[r].use(a.use, a.range, out);
      for (const vk::RangeBarrier& b : out) cp.barriers.push_back({r, b});
    }
  }
  // Imports leave in the state their owner asked for.
  c.epilogue.clear();
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (!res[r].final) continue;
    std::vector<vk::RangeBarrier> out;
    state[r].finish(res[r].final->layout, res[r].final->stage, res[r].final->access, out);
    for (const vk::RangeBarrier& b : out) c.epilogue.push_back({r, b});
  }
  c.finalStates = std::move(state);
}

// Order: declaration order, except that a pass marked hoist() moves up to just after the
// last pass it depends on (one that writes what it reads, or touches what it writes): a
// read-back copy then runs as soon as its image is final, and the image's memory is free
// for what comes after.
void hoist(CompiledGraph& c, const FrameGraph& g) {
  auto dependsOn = [&](const Pass& q, const Pass& p) {  // q must run after p
    for (const Access& a : q.accesses)
      for (const Access& b : p.accesses)
        if (a.resource == b.resource && (b.writes || a.writes)) return true;
    return false;
  };
  for (size_t i = 0; i < c.passes.size(); ++i) {
    const Pass& q = g.passes()[c.passes[i].pass];
    if (!q.hoist) continue;
    size_t after = 0;  // insert at this position (0: first)
    for (size_t j = i; j-- > 0;)
      if (dependsOn(q, g.passes()[c.passes[j].pass])) {
        after = j + 1;
        break;
      }
    if (after == i) continue;
    const CompiledPass moved = c.passes[i];
    c.passes.erase(c.passes.begin() + ptrdiff_t(i));
    c.passes.insert(c.passes.begin() + ptrdiff_t(after), moved);
  }
}

}  // namespace

CompiledGraph compile(const FrameGraph& g, const SizeFn& sizes, uint64_t granularity) {
  const auto& passes = g.passes();
  const auto& res = g.resources();
  CompiledGraph c;

  // Cull: walk backwards keeping a pass when it has a side effect or writes content that a
  // kept pass (or the frame's outputs) still needs.
  std::vector<bool> needed(res.size(), false);
  for (uint32_t r = 0; r < res.size(); ++r)
    needed[r] = res[r].output || res[r].lifetime == Lifetime::Persistent || res[r].final;
  std::vector<bool> keep(passes.size(), false);
  for (uint32_t i = uint32_t(passes.size()); i-- > 0;) {
    const Pass& p = passes[i];
    bool live = p.sideEffect;
    for (const Access& a : p.accesses) live = live || (a.writes && needed[a.resource]);
    if (!live) continue;
    keep[i] = true;
    for (const Access& a : p.accesses)
      if (a.fullWrite && coversAll(res[a.resource], a.range)) needed[a.resource] = false;
    for (const Access& a : p.accesses)
      if (a.reads) needed[a.resource] = true;
  }
  for (uint32_t i = 0; i < passes.size(); ++i) {
    if (keep[i])
      c.passes.push_back({i, {}});
    else
      c.culled.push_back(i);
  }
  hoist(c, g);

  // Lifetimes, usage, and the checks a wrong declaration fails.
  c.lifetimes.assign(res.size(), {});
  c.usage.assign(res.size(), 0);
  c.placements.assign(res.size(), {});
  std::vector<bool> written(res.size(), false);
  for (uint32_t i = 0; i < c.passes.size(); ++i) {
    const Pass& p = passes[c.passes[i].pass];
    for (const Access& a : p.accesses) {
      const Resource& r = res[a.resource];
      Span& s = c.lifetimes[a.resource];
      s.first = std::min(s.first, i);
      s.last = std::max(s.last, i);
      c.usage[a.resource] |= usageBits(r.isImage, a.use);
      if (r.lifetime == Lifetime::Transient && a.reads && !written[a.resource])
        throw Error("frame graph: pass '" + p.name + "' reads '" + r.name() +
                    "' before any pass writes it");
      for (const Access& b : p.accesses) {
        if (&b == &a || b.resource != a.resource || !r.isImage) continue;
        if (vk::useInfo(a.use).layout != vk::useInfo(b.use).layout) {
          const vk::SyncState s0(r.image.mips, r.image.layers);
          const SubRange ra = s0.resolve(a.range), rb = s0.resolve(b.range);
          const bool overlap = ra.baseMip < rb.baseMip + rb.mipCount &&
                               rb.baseMip < ra.baseMip + ra.mipCount &&
                               ra.baseLayer < rb.baseLayer + rb.layerCount &&
                               rb.baseLayer < ra.baseLayer + ra.layerCount;
          if (overlap)
            throw Error("frame graph: pass '" + p.name + "' uses '" + r.name() +
                        "' in two layouts (" + std::string(vk::toString(a.use)) + ", " +
                        std::string(vk::toString(b.use)) + ")");
        }
      }
    }
    for (const Access& a : p.accesses)
      if (a.writes) written[a.resource] = true;
  }
  const uint32_t end = uint32_t(c.passes.size());
  for (uint32_t r = 0; r < res.size(); ++r)
    if (c.lifetimes[r].used() && (res[r].output || res[r].final)) c.lifetimes[r].last = end;

  place(c, g, sizes, granularity);

  // Barriers, twice: the first walk gives each transient resource's state at the end of a
  // frame of this plan, which the second (kept) walk starts from.
  std::vector<vk::SyncState> previous(res.size());
  for (uint32_t r = 0; r < res.size(); ++r) previous[r] = fresh(res[r]);
  deriveBarriers(c, g, previous);
  for (uint32_t r = 0; r < res.size(); ++r)
    if (res[r].lifetime == Lifetime::Transient) previous[r] = c.finalStates[r];
  deriveBarriers(c, g, previous);
  return c;
}

}  // namespace gloam::graph
