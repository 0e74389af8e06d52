#pragma once
#include <stdexcept>
#include <string>

namespace gloam {

// Every failure of creation, loading or configuration is a gloam::Error whose message
// names the cause (the Vulkan call and object, the file and element, the bad value).
// Recording never throws and library code never aborts the host.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gloam
