#pragma once
// treevo-eval's three modes; each returns the exit status.
#include "options.hpp"
#include "treevo/policy.hpp"

namespace treevo::eval {

// Episodes on a native environment: return statistics as text or JSON.
int evaluate_episodes(Policy& policy, const Options& options);
// One observation per stdin line in, one action per stdout line out.
int act_on_stdin(Policy& policy);
// Activations per second on random observations.
int bench(Policy& policy, const Options& options);

}  // namespace treevo::eval
