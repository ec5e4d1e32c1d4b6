// What a run may use of this machine, for the checks a tool makes before allocating what its options ask
// for (a duration of years at a nanosecond step): refuse with the size, not die in std::bad_alloc.
#pragma once

#include <string>

namespace railmodal {

// Bytes this process may allocate: the physical memory, or less under `ulimit -v` (RLIMIT_AS) or
// `ulimit -d` (RLIMIT_DATA).
double usable_memory_bytes();

// A byte count for a message, up to three significant digits and a decimal unit: "512 B", "1.5 GB", "48 TB".
std::string format_bytes(double bytes);

// A count for a message: "2.0e+12" above a million, the integer below.
std::string format_count(double count);

}  // namespace railmodal
