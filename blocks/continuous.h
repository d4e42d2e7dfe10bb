// What the Continuous family exposes beyond its registered blocks: one observation for tests.
#pragma once

#include <cstddef>

namespace wiresim {

// The largest number of (t, u) entries any TransportDelay has held in its history since the last
// reset, over the whole process. The history is pruned to what the last delay needs, so this
// is bounded by the delay and the step size, never by the length of the run (tests check that).
std::size_t TransportDelayPeakHistoryForTesting();
void ResetTransportDelayPeakHistoryForTesting();
// Lowers every TransportDelay's history limit (in doubles) for runs started afterwards; 0
// restores the normal limit.
void SetTransportDelayHistoryLimitForTesting(std::size_t max_doubles);

}  // namespace wiresim
