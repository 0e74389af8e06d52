#pragma once
// The frame as a graph of declared passes (docs/architecture.md, "The frame graph").
//
// A pass states in its setup step what it reads and writes (image or buffer, Use, mips and
// layers), which descriptor of set 0 each use binds, its raster attachments and its
// pipelines; its execute step records commands with the resolved resources. compile()
// culls passes whose outputs nobody reads, computes each transient resource's lifetime,
// places transient resources whose lifetimes do not overlap at overlapping offsets of one
// memory arena (aliasing) and derives every barrier from the Use table. compile() is pure:
// it runs without a device, so the frame's structure is unit-tested (tests/unit/graph_test).
// The Executor (graph/executor.h) realizes a compiled graph on a device and records it.
#include <vulkan/vulkan.h>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vk/program.h"
#include "vk/sync.h"

namespace gloam::vk {
class Image;
class Buffer;
}  // namespace gloam::vk

namespace gloam::graph {

using vk::kAll;
using vk::SubRange;
using vk::Use;

struct ImageRef {
  uint32_t id = kAll;
  explicit operator bool() const { return id != kAll; }
  bool operator==(const ImageRef&) const = default;
};
struct BufferRef {
  uint32_t id = kAll;
  explicit operator bool() const { return id != kAll; }
  bool operator==(const BufferRef&) const = default;
};
struct ProgramRef {
  uint32_t index = kAll;
};

struct ImageInfo {
  std::string name;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 1, height = 1, mips = 1, layers = 1;
  bool operator==(const ImageInfo&) const = default;
};
struct BufferInfo {
  std::string name;
  uint64_t size = 0;
  bool operator==(const BufferInfo&) const = default;
};

// Transient: lives between its first and last use within one frame, memory may be shared
// (aliased). Persistent: survives frames (history, per-view state), owned by the executor's
// store, never aliased. Imported: owned by someone else (the scene, the host, a test).
enum class Lifetime : uint8_t { Transient, Persistent, Imported };

// The state an imported resource must be left in after the frame (a host target's
// layoutAfter with the stages and accesses that follow).
struct FinalState {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkAccessFlags2 access = VK_ACCESS_2_MEMORY_READ_BIT;
};

struct Resource {
  bool isImage = true;
  Lifetime lifetime = Lifetime::Transient;
  ImageInfo image;
  BufferInfo buffer;
  vk::SyncState initial;            // imports and persistent resources: state on entry
  std::optional<FinalState> final;  // imports: state on exit
  bool output = false;              // read after the frame: its producers are never culled
  // Imports: the object (vk::Image or vk::Buffer), or a raw host VkImage. Opaque to compile.
  vk::Image* externalImage = nullptr;
  vk::Buffer* externalBuffer = nullptr;
  VkImage rawImage = VK_NULL_HANDLE;
  VkImageView rawView = VK_NULL_HANDLE;  // a raw image's view, when a pass attaches it
  const std::string& name() const { return isImage ? image.name : buffer.name; }
  uint32_t subresources() const { return isImage ? image.mips * image.layers : 1; }
};

// One use of a resource by a pass. `reads`: the pass needs the content it finds (sampling,
// read-modify-write, loaded attachments, partial writes); `writes`: it changes it.
struct Access {
  uint32_t resource;
  Use use;
  SubRange range;
  bool reads = false;
  bool writes = false;
  bool fullWrite = false;  // overwrites every texel of the range: earlier content is dead
};

struct BindingDecl {
  uint32_t binding;
  VkDescriptorType type;
  uint32_t resource;
  SubRange range;  // the view: all mips, or one
  Use use;
  VkFormat format = VK_FORMAT_UNDEFINED;  // a texel buffer's view format
};

enum class LoadOp { Clear, Load, DontCare };
struct AttachmentDecl {
  uint32_t resource = kAll;
  LoadOp load = LoadOp::Clear;
  VkClearValue clear{};
  bool write = true;  // depth: false = test only, not written (read-only layout)
};

// Whether a storage write covers every texel of its range (Full) or leaves the texels it does
// not write as they were (Partial: the earlier content, a clear say, stays needed).
enum class Coverage { Full, Partial };

struct ComputeProgram {
  std::string name;
  spv::Blob shader{};
  std::vector<vk::SpecConstant> spec;
  uint32_t pushBytes = 0;
};

// A raster pipeline over the pass's attachments (their formats come from the attachments).
struct GraphicsProgram {
  std::string name;
  spv::Blob vertex{}, fragment{};
  std::vector<vk::SpecConstant> fragmentSpec;
  uint32_t pushBytes = 0;
  VkShaderStageFlags pushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  vk::VertexLayout vertexLayout;
  VkCompareOp depthCompare = VK_COMPARE_OP_GREATER;  // reversed-Z
  bool premultipliedBlend = false;
  bool additiveBlend = false;  // ONE, ONE onto the colour attachments (light volumes)
  std::vector<vk::SetLayout> extraSets;  // sets 1.. (the scene's material set)
};

class PassContext;
using ExecuteFn = std::function<void(PassContext&)>;

struct Pass {
  std::string name;  // "ssao", or "group/step": steps of one group share a timing scope
  bool graphics = false;
  bool sideEffect = false;  // never culled (host read-back, host target)
  bool hoist = false;       // runs as early as its dependencies allow (PassBuilder::hoist)
  std::vector<Access> accesses;
  std::vector<BindingDecl> bindings;
  std::vector<AttachmentDecl> colors;
  std::optional<AttachmentDecl> depth;
  std::vector<vk::ComputeProgramDesc> computePrograms;
  std::vector<vk::GraphicsProgramDesc> graphicsPrograms;
  ExecuteFn execute;

  std::string_view timingKey() const;  // the name up to its first '/'
  vk::SetLayout setLayout() const;     // set 0, from the bindings
};

class FrameGraph;

// What a pass's setup step declares with. Every use of a resource goes through here, so the
// barriers, the descriptor layout and the descriptor writes come from one declaration.
class PassBuilder {
 public:
  ImageRef createImage(ImageInfo info);
  BufferRef createBuffer(BufferInfo info);

  // Uses without a descriptor: transfers, host reads, indirect arguments.
  void use(ImageRef image, Use use, SubRange range = {}, Coverage coverage = Coverage::Full);
  void use(BufferRef buffer, Use use, Coverage coverage = Coverage::Full);

  // Uses that bind a descriptor in set 0 at `binding`.
  void sampled(uint32_t binding, ImageRef image, SubRange range = {});
  void storage(uint32_t binding, ImageRef image, Use use, SubRange range = {},
               Coverage coverage = Coverage::Full);
  void uniform(uint32_t binding, BufferRef buffer);
  // A uniform texel buffer (GLSL textureBuffer / utextureBuffer, read with texelFetch) over
  // the buffer, viewed as `format` texels. The view covers the whole buffer, or the device's
  // maxTexelBufferElements texels where the buffer holds more (the pass then must not read
  // past them).
  void texels(uint32_t binding, BufferRef buffer, VkFormat format);
  void storage(uint32_t binding, BufferRef buffer, Use use, Coverage coverage = Coverage::Full);

  // Raster attachments, colour in location order (makes this a graphics pass).
  void color(ImageRef image, LoadOp load, VkClearColorValue clear = {});
  void depth(ImageRef image, LoadOp load, bool write, float clearDepth = 0.0f);

  ProgramRef program(const ComputeProgram& p);
  ProgramRef program(const GraphicsProgram& p);

  void sideEffect();
  // Run this pass as early as what it reads and writes allows, not where it is declared (a
  // read-back copy: as soon as its image is final, so the image's memory is free sooner).
  void hoist();
  void execute(ExecuteFn fn);

 private:
  friend class FrameGraph;
  PassBuilder(FrameGraph& g, Pass& p) : graph_(g), pass_(p) {}
  void access(uint32_t resource, Use use, SubRange range, bool extraRead, bool fullWrite);
  FrameGraph& graph_;
  Pass& pass_;
};

class FrameGraph {
 public:
  FrameGraph();
  FrameGraph(FrameGraph&& o) noexcept;
  FrameGraph& operator=(FrameGraph&& o) noexcept;
  FrameGraph(const FrameGraph&) = delete;
  FrameGraph& operator=(const FrameGraph&) = delete;
  // Unique per declared graph (moves keep it): the executor knows a graph it prepared.
  uint64_t id() const { return id_; }

  // Imports start in the state the object records (vk::Image/Buffer::syncState) and, after
  // the executor records the frame, are left with their final state written back.
  ImageRef importImage(vk::Image& image, std::optional<FinalState> final = {});
  BufferRef importBuffer(vk::Buffer& buffer, std::optional<FinalState> final = {});
  // A raw host image (Renderer::record's target): initial state from the host's masks;
  // `view` (may be null) for passes that attach it.
  ImageRef importRawImage(VkImage image, VkImageView view, const ImageInfo& info,
                          const vk::SyncState& initial, const FinalState& final);
  // Pure imports for tests and tools without a device.
  ImageRef importImage(const ImageInfo& info, const vk::SyncState& initial);
  BufferRef importBuffer(const BufferInfo& info, const vk::SyncState& initial);
  // A resource that survives frames; `initial` is its state at the end of the last frame
  // (the executor's PersistentStore provides both, graph/executor.h).
  ImageRef persistentImage(const ImageInfo& info, const vk::SyncState& initial);

  // Content read after the frame: the passes producing it are kept.
  void output(ImageRef image);
  void output(BufferRef buffer);

  // Declares a pass: `setup(PassBuilder&)` runs now and declares its uses and its execute
  // step. Returns the pass index.
  template <class F>
  uint32_t addPass(std::string name, F&& setup) {
    passes_.push_back(Pass{});
    passes_.back().name = std::move(name);
    PassBuilder b(*this, passes_.back());
    setup(b);
    complete(passes_.back());
    return uint32_t(passes_.size() - 1);
  }

  const std::vector<Pass>& passes() const { return passes_; }
  const std::vector<Resource>& resources() const { return resources_; }
  std::vector<Resource>& mutableResources() { return resources_; }
  const Resource& resource(ImageRef r) const { return resources_.at(r.id); }
  const Resource& resource(BufferRef r) const { return resources_.at(r.id); }
  std::optional<ImageRef> findImage(std::string_view name) const;

 private:
  friend class PassBuilder;
  uint32_t add(Resource r);
  // After setup: graphics twins of compute uses for raster passes, set 0 and attachment
  // formats into the pass's program descriptions.
  void complete(Pass& pass);
  std::vector<Pass> passes_;
  std::vector<Resource> resources_;
  uint64_t id_;
};

// ---- compile -----------------------------------------------------------------------------

struct MemoryNeeds {
  uint64_t size = 0;
  uint64_t alignment = 256;
  uint32_t typeBits = ~0u;
};
// The memory a transient resource needs with these usage flags.
using SizeFn = std::function<MemoryNeeds(const Resource&, uint32_t usage)>;
// Pure estimate: texel bytes over mips and layers, 256-byte alignment, any memory type.
MemoryNeeds estimateNeeds(const Resource& r, uint32_t usage);

struct CompiledBarrier {
  uint32_t resource = kAll;  // kAll: a global memory barrier (memory changing hands)
  vk::RangeBarrier barrier;
};
struct CompiledPass {
  uint32_t pass;                          // index into FrameGraph::passes()
  std::vector<CompiledBarrier> barriers;  // before the pass, one vkCmdPipelineBarrier2
};
struct Span {
  uint32_t first = kAll, last = 0;  // compiled pass indices (last = passes.size(): outputs)
  bool used() const { return first != kAll; }
};
struct Placement {
  uint32_t arena = kAll;  // kAll: not placed (imports, persistent, unused)
  uint64_t offset = 0, size = 0;
};
struct Arena {
  uint64_t size = 0;
  uint64_t alignment = 1;  // the largest of its members'
  uint32_t typeBits = ~0u;
};

struct CompiledGraph {
  std::vector<CompiledPass> passes;  // alive passes, in recording order (declaration order,
                                     // hoisted passes moved up to their dependencies)
  std::vector<uint32_t> culled;      // pass indices nobody needs
  std::vector<uint32_t> usage;       // per resource: VkImageUsageFlags or VkBufferUsageFlags
  std::vector<Span> lifetimes;       // per resource
  std::vector<Placement> placements;
  std::vector<Arena> arenas;
  std::vector<CompiledBarrier> epilogue;   // after the last pass: imports to their FinalState
  std::vector<vk::SyncState> finalStates;  // per resource, after the frame
  uint64_t transientBytes = 0;             // transient memory if every resource had its own
  uint64_t aliasedBytes = 0;               // the arenas' total

  bool alive(uint32_t pass) const;
  // Resources whose memory overlaps (same arena, overlapping ranges).
  bool overlapsInMemory(uint32_t a, uint32_t b) const;
};

// Culls, orders, places and derives barriers. Throws gloam::Error for an inconsistent graph
// (a transient resource read before any pass writes it, one subresource used in two layouts
// by one pass). `granularity`: bufferImageGranularity, the alignment of every arena offset.
CompiledGraph compile(const FrameGraph& graph, const SizeFn& sizes = estimateNeeds,
                      uint64_t granularity = 1);

// The compiled graph as Graphviz DOT: passes in order (culled ones greyed), resources with
// their lifetimes and arena offsets, edges for every read and write.
std::string toDot(const FrameGraph& graph, const CompiledGraph& compiled);

}  // namespace gloam::graph
