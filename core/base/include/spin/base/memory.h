#pragma once
// How much memory this machine can give the process now, for guards that refuse a job which would not fit
// (the solver's factor, before it is allocated) instead of being killed for it halfway.

#include <cstdint>

namespace spin {

/// The memory available to the process, in bytes: Linux's MemAvailable (free memory and what the page cache
/// can give back), or what is left of an address-space limit (ulimit -v less the process's size) when that is
/// less; 0 when unknown (then no guard refuses anything). Tests may set an override (0 removes it).
std::uint64_t availableMemoryBytes();
void setAvailableMemoryOverride(std::uint64_t bytes);

} // namespace spin
