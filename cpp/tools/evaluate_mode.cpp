// Episodes on a native environment, reported as Python's `treevo eval`
// reports them (python/treevo/evaluate.py): the same held-out seeds, the same
// statistics computed the same way, the same text line and JSON keys.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "errors.hpp"
#include "modes.hpp"
#include "treevo/env.hpp"
#include "treevo/rollout.hpp"

namespace treevo::eval {

namespace {

struct Report {
  std::string env_id;
  std::vector<std::uint64_t> seeds;
  int max_steps = 0;
  std::vector<double> returns;
  std::vector<std::int64_t> lengths;
  std::optional<double> threshold;

  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0, mean_length = 0.0;
  std::optional<double> share_above_threshold;
};

template <class T>
double mean(const std::vector<T>& values) {
  double sum = 0.0;
  for (const T x : values) sum += static_cast<double>(x);
  return sum / static_cast<double>(values.size());
}

// As `treevo eval` reports them: std with ddof = 0.
void summarise(Report& r) {
  r.mean = mean(r.returns);
  std::vector<double> squares;
  for (const double x : r.returns) squares.push_back((x - r.mean) * (x - r.mean));
  r.std = std::sqrt(mean(squares));
  r.min = *std::min_element(r.returns.begin(), r.returns.end());
  r.max = *std::max_element(r.returns.begin(), r.returns.end());
  r.mean_length = mean(r.lengths);
  if (r.threshold) {
    const auto above = std::count_if(r.returns.begin(), r.returns.end(), [&](double x) { return x >= *r.threshold; });
    r.share_above_threshold = static_cast<double>(above) / static_cast<double>(r.returns.size());
  }
}

std::string text_line(const Report& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "%s: %zu episodes, return %.2f \u00b1 %.2f (min %.2f, max %.2f), mean length %.1f", r.env_id.c_str(),
                r.returns.size(), r.mean, r.std, r.min, r.max, r.mean_length);
  std::string line = buffer;
  if (r.threshold) {
    std::snprintf(buffer, sizeof buffer, ", %.0f%% of episodes >= %g", 100.0 * *r.share_above_threshold,
                  *r.threshold);
    line += buffer;
  }
  return line;
}

nlohmann::ordered_json to_json(const Report& r, const Options& options) {
  const auto optional_number = [](const std::optional<double>& x) {
    return x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json(nullptr);
  };
  return nlohmann::ordered_json{
      {"policy", options.policy_path},
      {"env_id", r.env_id},
      {"episodes", r.returns.size()},
      {"seed", options.seed},
      {"seeds", r.seeds},
      {"max_steps", r.max_steps},
      {"mean", r.mean},
      {"std", r.std},
      {"min", r.min},
      {"max", r.max},
      {"mean_length", r.mean_length},
      {"threshold", optional_number(r.threshold)},
      {"share_above_threshold", optional_number(r.share_above_threshold)},
      {"returns", r.returns},
      {"lengths", r.lengths},
  };
}

}  // namespace

int evaluate_episodes(Policy& policy, const Options& options) {
  Report report;
  report.env_id = options.env_id.value_or(policy.env_id().value_or(""));
  if (report.env_id.empty())
    throw std::runtime_error(options.policy_path + ": the policy names no environment; pass --env");
  std::unique_ptr<Env> env;
  try {  // an unknown env, or one the policy does not fit: named, as every problem with it, by the policy's file
    env = make_env(report.env_id);
    check_compatible(policy, *env);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(options.policy_path + ": " + e.what());
  }
  report.max_steps = episode_limit(*env, options.max_steps.value_or(std::numeric_limits<int>::max()));
  report.seeds = held_out_seeds(options.seed, options.episodes);
  report.threshold = env->reward_threshold();
  for (const EpisodeResult& episode : run_episodes(policy, *env, report.seeds, report.max_steps)) {
    report.returns.push_back(episode.ret);
    report.lengths.push_back(episode.steps);
  }
  summarise(report);
  if (options.json)
    std::cout << to_json(report, options).dump() << '\n';
  else
    std::cout << text_line(report) << '\n';
  std::cout.flush();
  return std::cout ? kExitOk : kExitFailure;
}

}  // namespace treevo::eval
