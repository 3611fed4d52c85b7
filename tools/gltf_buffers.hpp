#pragma once
// Appending accessors to a tinygltf model being written: shared by the tools that write car models.
#include <tiny_gltf.h>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <cstring>
#include <vector>

namespace crumple::tools {

// Appends raw elements to the single buffer as a new buffer view and returns the view's index.
template <typename T>
int appendBufferView(tinygltf::Model& model, const std::vector<T>& elements, int target) {
  std::vector<unsigned char>& bytes = model.buffers[0].data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = bytes.size();
  view.byteLength = elements.size() * sizeof(T);
  view.target = target;
  bytes.resize(bytes.size() + view.byteLength);
  std::memcpy(bytes.data() + view.byteOffset, elements.data(), view.byteLength);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

template <typename T>
int appendAccessor(tinygltf::Model& model, const std::vector<T>& elements, int componentType, int type,
                   int target) {
  tinygltf::Accessor accessor;
  accessor.bufferView = appendBufferView(model, elements, target);
  accessor.componentType = componentType;
  accessor.type = type;
  accessor.count = elements.size();
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

// glTF requires min and max on POSITION accessors.
inline void setPositionBounds(tinygltf::Accessor& accessor, const std::vector<glm::vec3>& positions) {
  glm::vec3 low(positions.front()), high(positions.front());
  for (const glm::vec3& p : positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  accessor.minValues = {low.x, low.y, low.z};
  accessor.maxValues = {high.x, high.y, high.z};
}

}  // namespace crumple::tools
