#include "gloam/frame.hpp"

namespace gloam {

const ImageData* Frame::find(Aov aov) const {
  // The beauty is always produced, so it is a member rather than an entry in the AOV map.
  if (aov == Aov::Beauty) return &beauty;
  auto it = aovs.find(aov);
  return it == aovs.end() ? nullptr : &it->second;
}

}  // namespace gloam
