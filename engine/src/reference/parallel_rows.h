#pragma once
// The CPU references trace one image row at a time on every hardware thread.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <system_error>
#include <thread>
#include <vector>

namespace gloam::reference {

// Calls row(y) once for each y in [0, height), rows handed out dynamically (rows near
// occluders are slower). `row` must write only its own row's outputs, so the thread count
// cannot change the result. A refused thread only makes it slower.
template <typename Row>
void forEachRowParallel(uint32_t height, Row&& row) {
  std::atomic<uint32_t> next{0};
  auto worker = [&] {
    for (uint32_t y = next.fetch_add(1); y < height; y = next.fetch_add(1)) row(y);
  };
  const uint32_t threads = std::min(std::max(1u, std::thread::hardware_concurrency()), height);
  std::vector<std::thread> pool;
  pool.reserve(threads > 0 ? threads - 1 : 0);
  for (uint32_t k = 1; k < threads; ++k) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;
    }
  }
  worker();
  for (std::thread& th : pool) th.join();
}

}  // namespace gloam::reference
