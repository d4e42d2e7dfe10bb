// The metrics of sweep-format.md, computed from one recorded series (times and values).
#pragma once

#include <optional>
#include <span>

#include "engine/sweep_file.h"

namespace wiresim {

// `args` holds the evaluated numeric arguments (T; TARGET, BAND; LEVEL). Empty (nullopt) when
// the value is undefined: no rows, a level never reached, a time outside the recorded span.
std::optional<double> ComputeMetric(MetricFunction f, std::span<const double> t,
                                    std::span<const double> y, std::span<const double> args);

}  // namespace wiresim
