#pragma once

#include "graspmap/core/error.hpp"

namespace graspmap {

/// A long call stopped because its caller asked it to (PlannerOptions::stop_requested): not a
/// failure of the input, so callers can tell it apart and report an interruption.
class Cancelled : public Error {
 public:
  Cancelled() : Error("interrupted") {}
};

}  // namespace graspmap
