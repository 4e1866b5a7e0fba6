// The serializers of the standard message types, which the serializer table starts with.
#pragma once

#include <vector>

#include "percept/serialization.hpp"

namespace percept {

std::vector<Serializer> standard_serializers();

}  // namespace percept
