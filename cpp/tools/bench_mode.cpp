// Activations per second: Policy act (tree activation and action decoding,
// what every step of a rollout costs) over a pool of random observations.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "errors.hpp"
#include "modes.hpp"
#include "treevo/rng.hpp"

namespace treevo::eval {

namespace {

// Enough distinct observations that the walk through the tree is not one
// memorised path, few enough to stay in cache.
constexpr int kObservations = 4096;

}  // namespace

int bench(Policy& policy, const Options& options) {
  using Clock = std::chrono::steady_clock;
  const int inputs = policy.tree().inputs();
  Rng rng(options.seed);
  std::vector<double> observations(static_cast<std::size_t>(kObservations) * static_cast<std::size_t>(inputs));
  for (double& x : observations) x = rng.uniform(-1.0, 1.0);
  std::vector<double> action(static_cast<std::size_t>(policy.action_space().tree_outputs()));
  const bool discrete = policy.action_space().is_discrete();

  // One pass over the pool; the sink keeps the compiler from dropping work.
  double sink = 0.0;
  const auto pass = [&] {
    for (int i = 0; i < kObservations; ++i) {
      const double* obs = observations.data() + static_cast<std::ptrdiff_t>(i) * inputs;
      if (discrete) {
        sink += static_cast<double>(policy.act_discrete(obs));
      } else {
        policy.act_box(obs, action.data());
        sink += action[0];
      }
    }
  };

  pass();  // warm up caches before timing
  std::int64_t activations = 0;
  const auto start = Clock::now();
  const auto budget = std::chrono::duration<double>(options.seconds);
  auto elapsed = Clock::duration::zero();
  while (elapsed < budget) {
    pass();
    activations += kObservations;
    elapsed = Clock::now() - start;
  }
  const double seconds = std::chrono::duration<double>(elapsed).count();
  const double per_second = static_cast<double>(activations) / seconds;
  const double ns = 1e9 * seconds / static_cast<double>(activations);
  volatile double keep = sink;
  (void)keep;

  const Tree& tree = policy.tree();
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"policy", options.policy_path},
                                        {"nodes", tree.num_nodes()},
                                        {"depth", tree.depth()},
                                        {"observations", kObservations},
                                        {"activations", activations},
                                        {"seconds", seconds},
                                        {"activations_per_second", per_second},
                                        {"ns_per_activation", ns}}
                     .dump()
              << '\n';
  } else {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%.3g activations/s (%.1f ns per activation): %d nodes, depth %d, %d random observations "
                  "uniform in [-1, 1], %.2f s",
                  per_second, ns, tree.num_nodes(), tree.depth(), kObservations, seconds);
    std::cout << line << '\n';
  }
  std::cout.flush();
  return std::cout ? kExitOk : kExitFailure;
}

}  // namespace treevo::eval
