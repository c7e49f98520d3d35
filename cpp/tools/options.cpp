#include "options.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "errors.hpp"

namespace treevo::eval {

namespace {

template <class Int>
Int parse_integer(std::string_view flag, std::string_view text, Int min) {
  Int value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < min)
    throw UsageError(std::string(flag) + " expects an integer >= " + std::to_string(min) + ", got '" +
                     std::string(text) + "'");
  return value;
}

double parse_seconds(std::string_view flag, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value) || value <= 0.0)
    throw UsageError(std::string(flag) + " expects a positive number of seconds, got '" + std::string(text) + "'");
  return value;
}

// Which mode each flag belongs to, so a flag that would be silently ignored
// is an error instead.
bool applies(std::string_view flag, Mode mode) {
  if (flag == "--env" || flag == "--episodes" || flag == "--max-steps") return mode == Mode::evaluate;
  if (flag == "--seed" || flag == "--json") return mode == Mode::evaluate || mode == Mode::bench;
  if (flag == "--seconds") return mode == Mode::bench;
  return true;
}

std::string_view mode_flag(Mode mode) {
  switch (mode) {
    case Mode::stdin_actions: return "--stdin";
    case Mode::bench: return "--bench";
    default: return "episode evaluation";
  }
}

}  // namespace

Options parse_options(std::span<const std::string_view> args) {
  Options options;
  std::vector<std::string_view> given;  // value flags and --json, to check against the mode
  std::vector<std::string_view> positional;
  bool stdin_mode = false;
  bool bench_mode = false;
  bool options_ended = false;

  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    if (options_ended || arg == "-" || !arg.starts_with("-")) {
      positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "--help" || arg == "-h" || arg == "--version") {
      options.mode = arg == "--version" ? Mode::version : Mode::help;
      return options;  // whatever else was given
    }
    if (arg == "--stdin") {
      stdin_mode = true;
      continue;
    }
    if (arg == "--bench") {
      bench_mode = true;
      continue;
    }
    if (arg == "--json") {
      options.json = true;
      given.push_back(arg);
      continue;
    }
    // Flags with a value: "--flag VALUE" or "--flag=VALUE".
    std::string_view flag = arg;
    std::optional<std::string_view> value;
    if (const auto eq = arg.find('='); eq != std::string_view::npos) {
      flag = arg.substr(0, eq);
      value = arg.substr(eq + 1);
    }
    static const std::set<std::string_view> kValueFlags{"--env", "--episodes", "--seed", "--max-steps", "--seconds"};
    if (!kValueFlags.contains(flag)) throw UsageError("unknown option '" + std::string(arg) + "'");
    if (!value) {
      if (i + 1 == args.size()) throw UsageError(std::string(flag) + " needs a value");
      value = args[++i];
    }
    given.push_back(flag);
    if (flag == "--env") {
      if (value->empty()) throw UsageError("--env needs an environment id, e.g. treevo/CartPole-v1");
      options.env_id = std::string(*value);
    } else if (flag == "--episodes") {
      options.episodes = parse_integer<int>(flag, *value, 1);
    } else if (flag == "--seed") {
      options.seed = parse_integer<std::uint64_t>(flag, *value, 0);
    } else if (flag == "--max-steps") {
      options.max_steps = parse_integer<int>(flag, *value, 1);
    } else {
      options.seconds = parse_seconds(flag, *value);
    }
  }

  if (stdin_mode && bench_mode) throw UsageError("--stdin and --bench are different modes: choose one");
  options.mode = stdin_mode ? Mode::stdin_actions : bench_mode ? Mode::bench : Mode::evaluate;
  for (const std::string_view flag : given)
    if (!applies(flag, options.mode))
      throw UsageError(std::string(flag) + " does not apply to " + std::string(mode_flag(options.mode)));
  if (positional.empty()) throw UsageError("missing the POLICY file");
  if (positional.size() > 1)
    throw UsageError("unexpected argument '" + std::string(positional[1]) + "': give one POLICY file");
  options.policy_path = std::string(positional[0]);
  return options;
}

std::string usage_text() {
  return R"(usage: treevo-eval POLICY.json [--env ID] [--episodes N] [--seed S] [--max-steps N] [--json]
       treevo-eval POLICY.json --stdin
       treevo-eval POLICY.json --bench [--seconds S] [--seed S] [--json]

Evaluates a treevo policy file (as written by Python's Policy.save) without Python.

Episodes (the default mode): runs the policy on a native environment and prints
the mean return +- std (population std, as numpy's), min, max and mean episode
length. Episode i uses the held-out seed 2**31 + S + i, the seeds Python's
`treevo eval` uses, so no episode is one a training run saw.
  --env ID         a native environment: treevo/CartPole-v1 or CartPole-v1, ...
                   (default: the policy file's env_id)
  --episodes N     episodes to run (default 100)
  --seed S         first held-out seed offset (default 0)
  --max-steps N    step limit per episode, never beyond the env's time limit
                   (default: the env's time limit)
  --json           one JSON object instead of text, with every episode's
                   return and length

--stdin: reads one observation per line (numbers separated by whitespace or
commas) and writes one action per line, flushed at once, so another program can
drive the policy through a pipe: an integer for a discrete action space, or
space-separated floats (shortest text that reads back to the same double) for
a box. It stops at the first bad line (a wrong count of numbers, a token that
is not a finite number, an empty value between commas) with a message naming
the line (and echoing at most 40 characters of the token) on stderr and exit
status 2. A value below a double's range reads as 0.0, as Python's float().

--bench: activations per second (and ns per activation) of the policy's act,
on 4096 random observations uniform in [-1, 1] drawn from --seed.
  --seconds S      how long to measure (default 1)

  -h, --help       this text
  --version        the treevo version

Exit status: 0 success; 1 the policy file cannot be read or is invalid (the
message names the file and the field, or the JSON line and column; files over
64 MiB, with a byte order mark, not UTF-8 or nested deeper than 264 levels are
refused, as Python's Policy.load refuses them), the
environment is unknown or does not fit the policy, or output failed;
2 a malformed command line or a bad observation line on stdin.
)";
}

}  // namespace treevo::eval
