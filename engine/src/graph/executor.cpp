#include "graph/executor.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "gloam/error.hpp"
#include "vk/device.h"
#include "vk/timestamps.h"

namespace gloam::graph {

// ---- persistent resources ----------------------------------------------------------------

bool PersistentStore::declare(FrameGraph& graph, const ImageInfo& info, VkImageUsageFlags usage,
                              uint64_t serial, ImageRef& out) {
  Entry& e = entries_[info.name];
  if (!e.image || !(e.info == info) || e.usage != usage) {
    if (e.image) retire_.retire(serial - 1, std::move(e.image));
    vk::ImageDesc d{info.name, info.format, info.width, info.height, info.mips, usage, info.layers};
    e.image = std::make_unique<vk::Image>(device_, d);
    e.info = info;
    e.usage = usage;
    e.valid = false;
  }
  const bool valid = e.valid;
  e.valid = true;  // written by this frame, valid for the next unless invalidated
  out = graph.importImage(*e.image);
  Resource& r = const_cast<Resource&>(graph.resource(out));
  r.lifetime = Lifetime::Persistent;
  r.output = true;
  return valid;
}

void PersistentStore::invalidate(const std::string& name) {
  if (auto it = entries_.find(name); it != entries_.end()) it->second.valid = false;
}

void PersistentStore::invalidateAll() {
  for (auto& [name, e] : entries_) e.valid = false;
}

uint64_t PersistentStore::bytes() const {
  uint64_t b = 0;
  for (const auto& [name, e] : entries_) b += e.image ? e.image->bytes() : 0;
  return b;
}

// ---- pass context ------------------------------------------------------------------------

vk::Device& PassContext::device() const {
  return exec_.device_;
}

vk::Image& PassContext::image(ImageRef image) const {
  vk::Image* img = exec_.images_.at(image.id);
  if (!img) throw Error("frame graph: resource " + std::to_string(image.id) + " has no image");
  return *img;
}

VkImage PassContext::imageHandle(ImageRef image) const {
  if (VkImage raw = exec_.rawImages_.at(image.id)) return raw;
  return this->image(image).handle();
}

VkBuffer PassContext::buffer(BufferRef buffer) const {
  return exec_.buffers_.at(buffer.id)->handle();
}

const vk::Program& PassContext::program(ProgramRef program) const {
  return *exec_.passPrograms_.at(pass_).at(program.index);
}

VkDescriptorSet PassContext::set() const {
  return exec_.passSets_.at(pass_);
}

void PassContext::bind(ProgramRef ref) const {
  const vk::Program& p = program(ref);
  p.bind(cmd_);
  if (VkDescriptorSet s = set()) p.bindSet(cmd_, 0, s);
}

// ---- executor ----------------------------------------------------------------------------

struct Executor::Physical {
  vk::Device* device = nullptr;
  std::string signature;
  std::vector<vk::Allocation> arenas;
  std::unordered_map<std::string, std::unique_ptr<vk::Image>> images;
  std::unordered_map<std::string, std::unique_ptr<vk::Buffer>> buffers;
  uint64_t lastUsed = 0;
  ~Physical() {
    images.clear();
    buffers.clear();
    for (vk::Allocation& a : arenas) device->allocator().free(a);
  }
};

Executor::Executor(vk::Device& device, vk::RetireQueue& retire)
    : device_(device), retire_(retire), layouts_(device) {}

Executor::~Executor() = default;

namespace {

template <class T>
void appendBytes(std::string& key, const T& v) {
  key.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string needsKey(const Resource& r) {
  std::string k = r.isImage ? "I" : "B";
  if (r.isImage) {
    appendBytes(k, r.image.format);
    appendBytes(k, r.image.width);
    appendBytes(k, r.image.height);
    appendBytes(k, r.image.mips);
    appendBytes(k, r.image.layers);
  } else {
    appendBytes(k, r.buffer.size);
  }
  return k;
}

VkAttachmentLoadOp loadOp(LoadOp l) {
  switch (l) {
    case LoadOp::Clear:
      return VK_ATTACHMENT_LOAD_OP_CLEAR;
    case LoadOp::Load:
      return VK_ATTACHMENT_LOAD_OP_LOAD;
    case LoadOp::DontCare:
      break;
  }
  return VK_ATTACHMENT_LOAD_OP_DONT_CARE;
}

}  // namespace

namespace {

// A 64-bit hash of what a frame's compile depends on, mixed a word at a time.
struct Hash {
  uint64_t h = 0x9e3779b97f4a7c15ull;
  void word(uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  }
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_pointer_v<T>) {
      word(reinterpret_cast<uint64_t>(v));
    } else if constexpr (std::is_same_v<T, SubRange>) {
      word(uint64_t(v.baseMip) | uint64_t(v.mipCount) << 32);
      word(uint64_t(v.baseLayer) | uint64_t(v.layerCount) << 32);
    } else {
      word(uint64_t(v));
    }
  }
  void str(const std::string& s) {
    uint64_t w = s.size();
    for (size_t i = 0; i < s.size(); i += 8) {
      uint64_t chunk = 0;
      std::memcpy(&chunk, s.data() + i, std::min<size_t>(8, s.size() - i));
      word(w ^ chunk);
      w = 0;
    }
  }
};

void hashSets(Hash& h, const std::vector<vk::SetLayout>& sets) {
  for (const vk::SetLayout& set : sets)
    for (const vk::Binding& b : set) h(b.binding), h(b.type), h(b.stages);
}
void hashSpec(Hash& h, const std::vector<vk::SpecConstant>& spec) {
  for (const vk::SpecConstant& c : spec) h(c.id), h(c.value);
}

}  // namespace

// Everything compile() and the realized objects depend on, without the imported objects'
// handles (which change per frame slot and are hashed for the descriptor sets only).
uint64_t Executor::structureHash(const FrameGraph& g) {
  Hash h;
  for (const Resource& r : g.resources()) {
    h(r.isImage), h(r.lifetime), h(r.output), h(bool(r.final));
    if (r.final) h(r.final->layout), h(r.final->stage), h(r.final->access);
    if (r.isImage) {
      h.str(r.image.name);
      h(r.image.format), h(r.image.width), h(r.image.height), h(r.image.mips), h(r.image.layers);
    } else {
      h.str(r.buffer.name);
      h(r.buffer.size);
    }
    if (r.lifetime != Lifetime::Transient)
      for (uint32_t l = 0; l < r.initial.layers(); ++l)
        for (uint32_t m = 0; m < r.initial.mips(); ++m) {
          const vk::ImageSyncState& st = r.initial.at(m, l);
          h(st.layout), h(st.writeStages), h(st.writeAccess), h(st.readStages);
          h(st.visibleAccess), h(st.visibleStages);
        }
  }
  for (const Pass& p : g.passes()) {
    h.str(p.name);
    h(p.graphics), h(p.sideEffect), h(p.hoist);
    for (const Access& a : p.accesses)
      h(a.resource), h(a.use), h(a.range), h(a.reads), h(a.fullWrite);
    for (const BindingDecl& b : p.bindings) h(b.binding), h(b.type), h(b.resource), h(b.range);
    for (const AttachmentDecl& a : p.colors) h(a.resource), h(a.load), h(a.write);
    if (p.depth) h(p.depth->resource), h(p.depth->load), h(p.depth->write);
    for (const vk::ComputeProgramDesc& d : p.computePrograms) {
      h.str(d.name);
      h(d.shader.words), h(d.pushBytes);
      hashSets(h, d.sets);
      hashSpec(h, d.spec);
    }
    for (const vk::GraphicsProgramDesc& d : p.graphicsPrograms) {
      h.str(d.name);
      h(d.vertex.words), h(d.fragment.words), h(d.pushBytes), h(d.pushStages);
      hashSets(h, d.sets);
      hashSpec(h, d.fragmentSpec);
      for (VkFormat f : d.colorFormats) h(f);
      h(d.depthFormat), h(d.depthCompare), h(d.depthWrite), h(d.premultipliedBlend);
      h(d.additiveBlend);
      h(d.vertexLayout.bindings.size()), h(d.vertexLayout.attributes.size());
    }
  }
  return h.h;
}

void Executor::prepare(FrameGraph& graph, uint32_t slot, uint64_t serial) {
  serial_ = serial;
  // Imports enter in the state their objects record now (they may have changed since the
  // graph was declared, when a caller reuses a graph it built for an earlier frame).
  bool importsChanged = false;
  for (Resource& r : graph.mutableResources()) {
    const vk::SyncState* now = r.externalImage    ? &r.externalImage->syncState()
                               : r.externalBuffer ? &r.externalBuffer->syncState()
                                                  : nullptr;
    if (now && !(*now == r.initial)) {
      r.initial = *now;
      importsChanged = true;
    }
  }
  const bool sameGraph = &graph == graph_ && graph.id() == graphId_ && !importsChanged;
  graph_ = &graph;
  graphId_ = graph.id();
  if (!sameGraph) {
    const size_t n = graph.resources().size();
    images_.assign(n, nullptr);
    rawImages_.assign(n, VK_NULL_HANDLE);
    buffers_.assign(n, nullptr);
    Hash bindings;
    for (uint32_t r = 0; r < n; ++r) {
      const Resource& res = graph.resources()[r];
      images_[r] = res.externalImage;
      rawImages_[r] = res.rawImage;
      buffers_[r] = res.externalBuffer;
      // Object ids, not handles: a destroyed object's handle may come back for a new one
      // (a scene uploaded again), and a set cached by handle would keep the old memory.
      bindings(res.externalImage ? res.externalImage->uid() : uint64_t(0));
      bindings(res.externalBuffer ? res.externalBuffer->uid() : uint64_t(0));
      bindings(res.rawImage);
    bindings(res.rawView);
    }
    // The same structure as the last frame: its compile, memory, pipelines and (per slot)
    // descriptor sets still hold; only the execute steps (push constants) are new.
    const uint64_t structure = structureHash(graph);
    changed_ = structure != structure_ || !physical_;
    if (changed_) {
      compileAndRealize(serial);
      structure_ = structure;
      slotSets_.clear();
    } else {
      bindTransients();
    }
    bindings(structure);
    bindings_ = bindings.h;
  } else {
    changed_ = false;
  }
  physical_->lastUsed = serial;
  for (ProgramEntry* e : usedPrograms_) e->lastUsed = serial;
  SlotSets& cache = slotSets_[slot];
  if (cache.bindings != bindings_ || cache.sets.size() != compiled_.passes.size()) {
    resolveSets(slot, serial);
    cache.bindings = bindings_;
    cache.sets = passSets_;
  } else if (cache.sets != passSets_) {
    passSets_ = cache.sets;
  }
}

void Executor::compileAndRealize(uint64_t serial) {
  const SizeFn sizes = [&](const Resource& r, uint32_t usage) {
    auto key = std::make_pair(needsKey(r), usage);
    if (auto it = needsCache_.find(key); it != needsCache_.end()) return it->second;
    const VkMemoryRequirements req =
        r.isImage ? vk::Image::requirements(
                        device_, {r.image.name, r.image.format, r.image.width, r.image.height,
                                  r.image.mips, usage, r.image.layers})
                  : vk::Buffer::requirements(device_, r.buffer.size, usage);
    MemoryNeeds n{req.size, req.alignment, req.memoryTypeBits};
    needsCache_.emplace(key, n);
    return n;
  };
  compiled_ = compile(*graph_, sizes, device_.properties().limits.bufferImageGranularity);
  realizeTransients(serial);
  resolvePrograms(serial);
}

void Executor::realizeTransients(uint64_t serial) {
  const auto& res = graph_->resources();
  std::string sig;
  for (const Arena& a : compiled_.arenas) {
    appendBytes(sig, a.size);
    appendBytes(sig, a.alignment);
    appendBytes(sig, a.typeBits);
  }
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (res[r].lifetime != Lifetime::Transient || compiled_.placements[r].arena == kAll) continue;
    sig += res[r].name() + '\0' + needsKey(res[r]);
    appendBytes(sig, compiled_.usage[r]);
    appendBytes(sig, compiled_.placements[r].arena);
    appendBytes(sig, compiled_.placements[r].offset);
  }
  if (!physical_ || physical_->signature != sig) {
    auto p = std::make_unique<Physical>();
    p->device = &device_;
    p->signature = sig;
    for (uint32_t a = 0; a < compiled_.arenas.size(); ++a) {
      const Arena& arena = compiled_.arenas[a];
      VkMemoryRequirements req{arena.size, arena.alignment, arena.typeBits};
      p->arenas.push_back(device_.allocator().allocate(req, vk::MemoryUsage::GpuOnly,
                                                       "frame.arena" + std::to_string(a)));
    }
    for (uint32_t r = 0; r < res.size(); ++r) {
      const Placement& pl = compiled_.placements[r];
      if (res[r].lifetime != Lifetime::Transient || pl.arena == kAll) continue;
      const vk::Allocation& mem = p->arenas[pl.arena];
      const vk::Placement at{mem.memory, mem.offset + pl.offset};
      if (res[r].isImage) {
        const ImageInfo& i = res[r].image;
        p->images[i.name] =
            std::make_unique<vk::Image>(device_,
                                        vk::ImageDesc{i.name, i.format, i.width, i.height, i.mips,
                                                      compiled_.usage[r], i.layers},
                                        at);
      } else {
        p->buffers[res[r].buffer.name] = std::make_unique<vk::Buffer>(
            device_, res[r].buffer.name, res[r].buffer.size, compiled_.usage[r], at);
      }
    }
    if (physical_) retire_.retire(physical_->lastUsed, std::move(physical_));
    physical_ = std::move(p);
    ++counters_.layoutsRealized;
  }
  physical_->lastUsed = serial;
  bindTransients();
}

void Executor::bindTransients() {
  const auto& res = graph_->resources();
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (res[r].lifetime != Lifetime::Transient || compiled_.placements[r].arena == kAll) continue;
    if (res[r].isImage)
      images_[r] = physical_->images.at(res[r].image.name).get();
    else
      buffers_[r] = physical_->buffers.at(res[r].buffer.name).get();
  }
}

void Executor::resolvePrograms(uint64_t serial) {
  passPrograms_.assign(compiled_.passes.size(), {});
  usedPrograms_.clear();
  counters_.builtThisFrame.clear();
  for (uint32_t i = 0; i < compiled_.passes.size(); ++i) {
    const Pass& p = graph_->passes()[compiled_.passes[i].pass];
    auto get = [&](const auto& desc) {
      ProgramEntry& e = programs_[vk::programKey(desc)];
      if (!e.program) {
        e.program = std::make_unique<vk::Program>(device_, desc, layouts_);
        ++counters_.pipelinesBuilt;
        counters_.builtThisFrame.push_back(desc.name);
      }
      e.lastUsed = serial;
      passPrograms_[i].push_back(e.program.get());
      usedPrograms_.push_back(&e);
    };
    for (const vk::ComputeProgramDesc& d : p.computePrograms) get(d);
    for (const vk::GraphicsProgramDesc& d : p.graphicsPrograms) get(d);
  }
  // Pipelines this frame did not use: destroyed once the frames that did have completed.
  for (auto it = programs_.begin(); it != programs_.end();) {
    if (it->second.lastUsed < serial) {
      retire_.retire(it->second.lastUsed, std::move(it->second.program));
      it = programs_.erase(it);
    } else {
      ++it;
    }
  }
}

VkImageView Executor::viewFor(const BindingDecl& b) const {
  const vk::Image* img = images_.at(b.resource);
  if (!img) throw Error("frame graph: binding " + std::to_string(b.binding) + " has no image");
  const SubRange r = img->syncState().resolve(b.range);
  if (r.baseMip == 0 && r.mipCount == img->mipLevels()) return img->view();
  if (r.mipCount == 1) return img->mipView(r.baseMip);
  if (r.baseMip + r.mipCount == img->mipLevels() && (img->usage() & VK_IMAGE_USAGE_STORAGE_BIT))
    return img->tailView(r.baseMip);
  throw Error("frame graph: image '" + img->name() +
              "' has views of all mips, one mip, or a storage chain's mips to its last only");
}

VkDescriptorSet Executor::allocateSet(VkDescriptorSetLayout layout, const std::string& name,
                                      uint32_t& pool) {
  for (uint32_t i = 0; i < pools_.size(); ++i)
    if (VkDescriptorSet s = pools_[i]->tryAllocate(layout, name)) {
      pool = i;
      return s;
    }
  pools_.push_back(std::make_unique<vk::DescriptorPool>(
      device_, "frame_graph.pool" + std::to_string(pools_.size()), 32));
  pool = uint32_t(pools_.size() - 1);
  return pools_.back()->allocate(layout, name);
}

void Executor::resolveSets(uint32_t slot, uint64_t serial) {
  passSets_.assign(compiled_.passes.size(), VK_NULL_HANDLE);
  for (uint32_t i = 0; i < compiled_.passes.size(); ++i) {
    const Pass& p = graph_->passes()[compiled_.passes[i].pass];
    if (p.bindings.empty()) continue;
    const VkDescriptorSetLayout layout = layouts_.get(p.setLayout(), p.name + ".set0");
    std::string key = p.name + '\0';
    appendBytes(key, layout);
    appendBytes(key, slot);
    SetEntry& e = sets_[key];
    if (!e.set) {
      e.set = allocateSet(layout, p.name + ".set", e.pool);
      ++counters_.setsAllocated;
    }
    // Sets are cached: rewritten only when a bound view or buffer changed (a resize, a new
    // plan). A slot's set is only rewritten once that slot's last frame has completed.
    std::vector<uint64_t> sig;
    vk::DescriptorWriter w(e.set);
    for (const BindingDecl& b : p.bindings) {
      sig.push_back(b.binding);
      sig.push_back(uint64_t(b.type));
      if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER ||
          b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) {
        const VkBuffer buf = buffers_.at(b.resource)->handle();
        sig.push_back(buffers_.at(b.resource)->uid());  // ids: handles are reused (above)
        w.buffer(b.binding, b.type, buf);
      } else if (b.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
        vk::Buffer* buf = buffers_.at(b.resource);
        sig.push_back(buf->uid());
        sig.push_back(uint64_t(b.format));
        w.texelBuffer(b.binding, buf->texelView(b.format));
      } else {
        const VkImageView view = viewFor(b);
        const VkImageLayout imageLayout = vk::useInfo(b.use).layout;
        const vk::Image* img = images_.at(b.resource);
        sig.push_back(img ? img->uid() : reinterpret_cast<uint64_t>(view));
        sig.push_back(b.range.baseMip);
        sig.push_back(uint64_t(imageLayout));
        w.image(b.binding, b.type, view, imageLayout);
      }
    }
    if (sig != e.signature) {
      w.commit(device_);
      e.signature = std::move(sig);
      ++counters_.setsWritten;
    }
    e.lastUsed = serial;
    passSets_[i] = e.set;
  }
}

void Executor::record(VkCommandBuffer cmd, vk::Timestamps* ts) {
  const auto& res = graph_->resources();
  vk::BarrierBatch batch;
  auto addBarriers = [&](const std::vector<CompiledBarrier>& barriers) {
    for (const CompiledBarrier& b : barriers) {
      const vk::ImageBarrierMasks& m = b.barrier.masks;
      if (b.resource == kAll) {
        batch.addMemory(m.srcStage, m.srcAccess, m.dstStage, m.dstAccess);
      } else if (res[b.resource].isImage) {
        const VkImage handle =
            rawImages_[b.resource] ? rawImages_[b.resource] : images_[b.resource]->handle();
        const VkImageAspectFlags aspect = vk::isDepthFormat(res[b.resource].image.format)
                                              ? VK_IMAGE_ASPECT_DEPTH_BIT
                                              : VK_IMAGE_ASPECT_COLOR_BIT;
        batch.add(handle, aspect, b.barrier);
      } else {
        batch.addBuffer(buffers_[b.resource]->handle(), m);
      }
    }
    batch.flush(cmd);
  };

  std::string openKey;
  bool open = false;
  uint32_t scope = 0;
  for (uint32_t i = 0; i < compiled_.passes.size(); ++i) {
    const CompiledPass& cp = compiled_.passes[i];
    const Pass& p = graph_->passes()[cp.pass];
    const std::string_view key = p.timingKey();
    if (!open || key != openKey) {
      if (open) {
        if (ts) ts->end(cmd, scope);
        device_.endLabel(cmd);
      }
      openKey = std::string(key);
      device_.beginLabel(cmd, openKey.c_str());
      if (ts) scope = ts->begin(cmd, openKey);
      open = true;
    }
    const bool nested = p.name.size() != key.size();
    if (nested) device_.beginLabel(cmd, p.name.c_str());
    addBarriers(cp.barriers);
    if (p.graphics) {
      VkRenderingAttachmentInfo colors[8]{};
      uint32_t w = 0, h = 0;
      auto size = [&](uint32_t r) {
        w = res[r].image.width;
        h = res[r].image.height;
      };
      for (size_t c = 0; c < p.colors.size() && c < 8; ++c) {
        const AttachmentDecl& a = p.colors[c];
        VkRenderingAttachmentInfo& info = colors[c];
        info.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
        const VkImageView raw = res[a.resource].rawView;
        info.imageView = raw ? raw : images_[a.resource]->view();
        info.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        info.loadOp = loadOp(a.load);
        info.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        info.clearValue = a.clear;
        size(a.resource);
      }
      VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      if (p.depth) {
        depth.imageView = images_[p.depth->resource]->view();
        depth.imageLayout = p.depth->write ? VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL
                                           : VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL;
        depth.loadOp = loadOp(p.depth->load);
        depth.storeOp = p.depth->write ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_NONE;
        depth.clearValue = p.depth->clear;
        size(p.depth->resource);
      }
      VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
      ri.renderArea = {{0, 0}, {w, h}};
      ri.layerCount = 1;
      ri.colorAttachmentCount = uint32_t(p.colors.size());
      ri.pColorAttachments = colors;
      ri.pDepthAttachment = p.depth ? &depth : nullptr;
      vkCmdBeginRendering(cmd, &ri);
    }
    if (p.execute) {
      PassContext ctx(*this, cmd, i);
      p.execute(ctx);
    }
    if (p.graphics) vkCmdEndRendering(cmd);
    if (nested) device_.endLabel(cmd);
  }
  if (open) {
    if (ts) ts->end(cmd, scope);
    device_.endLabel(cmd);
  }
  addBarriers(compiled_.epilogue);
  // Imported and persistent resources carry their state into the next frame.
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (res[r].externalImage) res[r].externalImage->setSyncState(compiled_.finalStates[r]);
    if (res[r].externalBuffer) res[r].externalBuffer->syncState() = compiled_.finalStates[r];
  }
}

std::vector<Executor::ResourceStat> Executor::resourceStats() const {
  std::vector<ResourceStat> out;
  const auto& res = graph_->resources();
  for (uint32_t r = 0; r < res.size(); ++r) {
    if (res[r].lifetime == Lifetime::Imported || !compiled_.lifetimes[r].used()) continue;
    const Placement& p = compiled_.placements[r];
    uint64_t bytes = p.size;
    if (res[r].lifetime == Lifetime::Persistent && res[r].externalImage)
      bytes = res[r].externalImage->bytes();
    out.push_back({res[r].name(), res[r].lifetime, bytes, p.arena, p.offset});
  }
  return out;
}

uint64_t Executor::arenaBytes() const {
  uint64_t b = 0;
  if (physical_)
    for (const vk::Allocation& a : physical_->arenas) b += a.size;
  return b;
}

}  // namespace gloam::graph
