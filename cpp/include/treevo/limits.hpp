#pragma once
// The sizes every treevo reader accepts (policy files, Tree/Policy.from_dict,
// the constructors). They are checked with 64-bit arithmetic before anything
// is allocated, so a hostile file gets an error naming the field instead of a
// wrapped count, std::bad_alloc or a stack overflow. Documented in the
// README's policy-file section; Python sees them as treevo._core.MAX_*.
#include <cstdint>

namespace treevo {

// Observation length (a node's inputs) and leaf outputs (action dimensions).
inline constexpr std::int64_t kMaxInputs = std::int64_t{1} << 16;   // 65536
inline constexpr std::int64_t kMaxOutputs = std::int64_t{1} << 16;  // 65536
// Weights of one node: outputs * (inputs + 1) (linear, perceptron) or
// outputs (constant). 2^24 doubles = 128 MiB.
inline constexpr std::int64_t kMaxFunctionWeights = std::int64_t{1} << 24;
// Weights of a whole tree, fixed ones included. 2^26 doubles = 512 MiB; it
// also bounds the node count, so every int count in Tree stays exact.
inline constexpr std::int64_t kMaxTreeWeights = std::int64_t{1} << 26;
// Edges on the longest root-to-leaf path. The tree code recurses per level;
// 256 levels is far beyond any useful policy and far within any stack.
inline constexpr int kMaxTreeDepth = 256;
// Objects and arrays nested in a policy document (JSON text or Python data),
// checked before any recursive conversion. A valid policy file nests at most
// kMaxTreeDepth + 3 levels (document, node, ..., weights array).
inline constexpr int kMaxNesting = kMaxTreeDepth + 8;
// A policy file (bytes), read only up to this much.
inline constexpr std::int64_t kMaxPolicyFileBytes = std::int64_t{64} << 20;  // 64 MiB

}  // namespace treevo
