#pragma once
// The sidecar file next to a car model (mycar.glb + mycar.car.json): what the model cannot say of
// itself. README.md documents its fields.
#include "crumple/model/car_fit.hpp"

#include <string>

namespace crumple::model {

inline constexpr size_t kMaxSidecarBytes = 1 << 20;  // a larger sidecar is refused unread

// mycar.glb -> mycar.car.json (any model extension is replaced).
std::string sidecarPath(const std::string& modelPath);

// The fit settings the sidecar gives, or defaults when the model has none. Throws ModelError with
// one line "<sidecar path>: <field>: <reason>" for unreadable JSON, an unknown field, a value of
// the wrong type or out of range (an unknown axis, a length or mass that is not positive, ...).
FitSettings readSidecar(const std::string& modelPath);

}  // namespace crumple::model
