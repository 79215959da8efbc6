#include "engine/work_budget.h"

#include "sensors/config_error.h"
#include "sensors/number_text.h"

namespace cellwatch {

WorkBudget::WorkBudget(int limit) : limit_(limit) {
  if (limit_ < 1) throw ConfigError("engine: max_clips (the cycle's work budget) must be >= 1, got " + number_text(limit_));
}

}  // namespace cellwatch
