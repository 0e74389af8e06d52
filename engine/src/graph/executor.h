#pragma once
// Realizes compiled frame graphs on a device and records them (docs/architecture.md).
//
// prepare() is where every Vulkan object of a frame is made, and only when something changed:
// arena memory and the transient images and buffers placed in it (when the compiled layout
// differs from the last frame's), pipelines (keyed per pass, so a knob rebuilds only the
// passes it specialises), descriptor sets (cached per pass, layout and frame slot, rewritten
// only when a bound resource changed). Whatever a change replaces is retired through the
// RetireQueue and destroyed after the frames that used it complete. record() then records
// barriers, debug labels, timestamps and each pass's commands, and creates nothing.
//
// The documented rule for labels and timing: passes are grouped by their timing key (the
// name up to the first '/'); each run of consecutive passes with one key is one debug label
// and one timing scope, opened before the first pass's barriers and closed after the last
// pass's commands (a pass named "group/step" adds a nested label of its own). A pass's time
// therefore includes the barriers it needs, and the scopes tile the frame.
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "graph/frame_graph.h"
#include "vk/program.h"
#include "vk/resources.h"
#include "vk/retire.h"

namespace gloam::vk {
class Device;
class Timestamps;
}  // namespace gloam::vk

namespace gloam::graph {

class Executor;

// Persistent resources (history, per-view state) by name: created on first declaration,
// recreated (content invalid) when their description or usage changes, kept otherwise.
class PersistentStore {
 public:
  PersistentStore(vk::Device& device, vk::RetireQueue& retire) : device_(device), retire_(retire) {}
  // Declares `info.name` in `graph` with the state it ended the last frame in, creating it
  // (with `usage`) when it is new or its description changed; the replaced image is retired
  // after frame `serial - 1`. Returns whether its content is valid (false: new, recreated,
  // or invalidated since).
  bool declare(FrameGraph& graph, const ImageInfo& info, VkImageUsageFlags usage, uint64_t serial,
               ImageRef& out);
  // The content of `name` (or of every resource) no longer means anything (camera cut,
  // resize, a setting that changes its meaning); the next declaration reports it invalid.
  void invalidate(const std::string& name);
  void invalidateAll();
  uint64_t bytes() const;
  // Frees every resource (the caller has waited for the GPU).
  void clear() { entries_.clear(); }

 private:
  struct Entry {
    ImageInfo info;
    VkImageUsageFlags usage = 0;
    std::unique_ptr<vk::Image> image;
    bool valid = false;
  };
  vk::Device& device_;
  vk::RetireQueue& retire_;
  std::map<std::string, Entry> entries_;
};

// What a pass's execute step sees: the command buffer and the resolved resources.
class PassContext {
 public:
  VkCommandBuffer cmd() const { return cmd_; }
  vk::Device& device() const;
  vk::Image& image(ImageRef image) const;
  VkImage imageHandle(ImageRef image) const;  // also raw host images
  VkBuffer buffer(BufferRef buffer) const;
  const vk::Program& program(ProgramRef program) const;
  VkDescriptorSet set() const;
  // Binds the program's pipeline and the pass's set 0.
  void bind(ProgramRef program) const;
  template <class T>
  void push(ProgramRef program, const T& data) const {
    this->program(program).push(cmd_, &data, uint32_t(sizeof(T)));
  }
  void dispatch(uint32_t x, uint32_t y, uint32_t z = 1) const { vkCmdDispatch(cmd_, x, y, z); }

 private:
  friend class Executor;
  PassContext(const Executor& e, VkCommandBuffer cmd, uint32_t compiledPass)
      : exec_(e), cmd_(cmd), pass_(compiledPass) {}
  const Executor& exec_;
  VkCommandBuffer cmd_;
  uint32_t pass_;
};

// The execute step of a compute pass with one pipeline: bind it and set 0, push `push`,
// dispatch 8x8 groups over w x h (every compute shader here has 8x8 work groups).
template <class T>
void dispatch8x8(PassBuilder& b, ProgramRef program, const T& push, uint32_t w, uint32_t h) {
  b.execute([=](PassContext& c) {
    c.bind(program);
    c.push(program, push);
    c.dispatch((w + 7) / 8, (h + 7) / 8);
  });
}

// Resets a list for an indirect pass: its count (the first word of `list`) to 0 and the
// dispatch `args` to 0, 1, 1 groups (the pass that fills the list raises x). Call from a pass
// that declares both buffers TransferDst.
inline void clearList(const PassContext& c, BufferRef list, BufferRef args) {
  vkCmdFillBuffer(c.cmd(), c.buffer(list), 0, 4, 0);
  const uint32_t none[4] = {0, 1, 1, 0};
  vkCmdUpdateBuffer(c.cmd(), c.buffer(args), 0, sizeof(none), none);
}

// The same with the group count read from `args` (vkCmdDispatchIndirect's x, y, z at offset
// 0), written by an earlier pass of the frame: the compacted passes over a list.
template <class T>
void dispatchIndirect(PassBuilder& b, ProgramRef program, const T& push, BufferRef args) {
  b.execute([=](PassContext& c) {
    c.bind(program);
    c.push(program, push);
    vkCmdDispatchIndirect(c.cmd(), c.buffer(args), 0);
  });
}

// Counters of what prepare() made, for the steady-state tests and Stats.
struct ExecutorCounters {
  uint64_t layoutsRealized = 0;  // times the transient layout changed (new images, arena)
  uint64_t pipelinesBuilt = 0;
  uint64_t setsAllocated = 0;
  uint64_t setsWritten = 0;
  std::vector<std::string> builtThisFrame;  // pipelines the last prepare() created
};

class Executor {
 public:
  Executor(vk::Device& device, vk::RetireQueue& retire);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Compiles `graph` with this device's memory requirements and makes what the frame needs.
  // `slot`: the frame slot (per-slot descriptor sets); `serial`: the frame's timeline value.
  // The graph stays the caller's and must outlive the record() that follows. Preparing the
  // same graph object again (a caller that rebuilds only when its frame changes) skips
  // everything but the per-slot descriptor sets; a graph with the structure of the last one
  // (same passes, uses, sizes, pipelines) reuses its compile, memory and pipelines.
  // Throws gloam::Error (nothing has been recorded then).
  void prepare(FrameGraph& graph, uint32_t slot, uint64_t serial);
  // Records the prepared frame into `cmd`; never throws.
  void record(VkCommandBuffer cmd, vk::Timestamps* timestamps);

  const FrameGraph& graph() const { return *graph_; }
  // Whether the last prepare() compiled (the frame's structure differed from the frame
  // before); otherwise it reused that frame's compile, memory, pipelines and sets.
  bool structureChanged() const { return changed_; }
  const CompiledGraph& compiled() const { return compiled_; }
  const ExecutorCounters& counters() const { return counters_; }

  struct ResourceStat {
    std::string name;
    Lifetime lifetime;
    uint64_t bytes;   // memory its size needs
    uint32_t arena;   // kAll: not in an arena
    uint64_t offset;  // in its arena
  };
  std::vector<ResourceStat> resourceStats() const;
  uint64_t arenaBytes() const;  // device memory held for transient resources

 private:
  friend class PassContext;
  struct Physical;
  struct ProgramEntry {
    std::unique_ptr<vk::Program> program;
    uint64_t lastUsed = 0;
  };
  struct SetEntry {
    VkDescriptorSet set = VK_NULL_HANDLE;
    uint32_t pool = 0;
    std::vector<uint64_t> signature;
    uint64_t lastUsed = 0;
  };

  static uint64_t structureHash(const FrameGraph& g);
  void compileAndRealize(uint64_t serial);
  void realizeTransients(uint64_t serial);
  void bindTransients();
  void resolvePrograms(uint64_t serial);
  void resolveSets(uint32_t slot, uint64_t serial);
  VkDescriptorSet allocateSet(VkDescriptorSetLayout layout, const std::string& name,
                              uint32_t& pool);
  VkImageView viewFor(const BindingDecl& b) const;

  vk::Device& device_;
  vk::RetireQueue& retire_;
  vk::SetLayoutCache layouts_;
  FrameGraph* graph_ = nullptr;
  uint64_t graphId_ = 0;
  uint64_t bindings_ = 0;
  CompiledGraph compiled_;
  std::unique_ptr<Physical> physical_;
  std::unordered_map<std::string, ProgramEntry> programs_;
  std::unordered_map<std::string, SetEntry> sets_;
  std::vector<std::unique_ptr<vk::DescriptorPool>> pools_;
  std::map<std::pair<std::string, uint32_t>, MemoryNeeds> needsCache_;
  ExecutorCounters counters_;
  uint64_t serial_ = 0;
  uint64_t structure_ = 0;
  bool changed_ = true;
  std::vector<ProgramEntry*> usedPrograms_;
  struct SlotSets {
    uint64_t bindings = 0;
    std::vector<VkDescriptorSet> sets;
  };
  std::map<uint32_t, SlotSets> slotSets_;

  // Per frame, by resource id / compiled pass.
  std::vector<vk::Image*> images_;
  std::vector<VkImage> rawImages_;
  std::vector<vk::Buffer*> buffers_;
  std::vector<std::vector<const vk::Program*>> passPrograms_;
  std::vector<VkDescriptorSet> passSets_;
};

}  // namespace gloam::graph
