#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace gloam::vk {

// Objects the GPU may still use, destroyed once the frame that last used them has completed
// (DESIGN.md §5.2). Frames are numbered by the Renderer's timeline serial: an object retired
// with serial s is destroyed by the first collect(completed) with completed >= s.
class RetireQueue {
 public:
  RetireQueue() = default;
  RetireQueue(const RetireQueue&) = delete;
  RetireQueue& operator=(const RetireQueue&) = delete;
  ~RetireQueue() { clear(); }

  template <class T>
  void retire(uint64_t serial, T&& object) {
    items_.push_back({serial, std::make_shared<std::decay_t<T>>(std::forward<T>(object))});
  }
  void retireShared(uint64_t serial, std::shared_ptr<void> object) {
    items_.push_back({serial, std::move(object)});
  }
  void collect(uint64_t completed) {
    std::vector<Item> keep;
    for (Item& i : items_)
      if (i.serial > completed) keep.push_back(std::move(i));
    items_ = std::move(keep);  // the rest are destroyed here, oldest first
  }
  void clear() {
    while (!items_.empty()) items_.erase(items_.begin());  // in retirement order
  }
  size_t pending() const { return items_.size(); }

 private:
  struct Item {
    uint64_t serial;
    std::shared_ptr<void> object;
  };
  std::vector<Item> items_;
};

}  // namespace gloam::vk
