#pragma once
// Internal to followahead_sim: number formatting for the report's tables and the figures' labels.
#include <cstdio>
#include <string>

namespace followahead::sim {

/// printf-formats one number ("%.2f").
inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace followahead::sim
