#pragma once
// The marker set used across tests: config/markers/upper_body_20.yaml, the daemon's default.
// Header-only, so only the tests that use it link the learning library.
#include "mimetic/learning/mocap/marker_set.hpp"
#include "paths.hpp"

namespace mimetic::test {

/// config/markers/upper_body_20.yaml from the source tree, loaded once per process.
inline const mocap::MarkerSet& defaultMarkerSet() {
  static const mocap::MarkerSet set =
      mocap::loadMarkerSet(source("config/markers/upper_body_20.yaml"));
  return set;
}

}  // namespace mimetic::test
