#pragma once
// The ideal backend's registry entry: the paper's model (1), exact, without contact.

#include "plant/backend.h"

namespace formation {

Backend IdealBackend();

}  // namespace formation
