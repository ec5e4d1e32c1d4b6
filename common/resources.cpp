#include "common/resources.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace railmodal {

double usable_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  double usable = pages > 0 && page_size > 0 ? static_cast<double>(pages) * static_cast<double>(page_size)
                                             : std::numeric_limits<double>::infinity();
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit limit {};
    if (getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
      usable = std::min(usable, static_cast<double>(limit.rlim_cur));
  }
  return usable;
}

std::string format_bytes(double bytes) {
  static constexpr const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  while (std::abs(bytes) >= 1000.0 && unit < 6) bytes /= 1000.0, ++unit;
  char text[48];
  if (unit == 0)
    std::snprintf(text, sizeof text, "%.0f %s", bytes, units[unit]);
  else
    std::snprintf(text, sizeof text, "%.3g %s", bytes, units[unit]);
  return text;
}

std::string format_count(double count) {
  char text[48];
  if (std::abs(count) >= 1e6 || !std::isfinite(count))
    std::snprintf(text, sizeof text, "%.1e", count);
  else
    std::snprintf(text, sizeof text, "%.0f", count);
  return text;
}

}  // namespace railmodal
