// treevo._core.claim_next: the shared task counter of the process pool
// (treevo.evaluation.ProcessEvaluator). Its workers take the next episode by
// incrementing one int64 in shared memory, so the parent sends one message per
// worker per generation rather than one per episode. An atomic rather than a
// multiprocessing lock: a worker killed while it held the lock would leave the
// others waiting forever.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

std::int64_t claim_next(py::array counter) {
  if (!py::isinstance<py::array_t<std::int64_t>>(counter) || counter.size() < 1)
    throw std::invalid_argument("the counter must be a non-empty int64 array, got dtype " +
                                std::string(py::str(counter.dtype())) + " with " + std::to_string(counter.size()) +
                                " elements");
  if (!counter.writeable()) throw std::invalid_argument("the counter must be writeable");
  auto* value = static_cast<std::int64_t*>(counter.mutable_data());
  if (reinterpret_cast<std::uintptr_t>(value) % std::atomic_ref<std::int64_t>::required_alignment != 0)
    throw std::invalid_argument("the counter is not aligned to 8 bytes");
  return std::atomic_ref<std::int64_t>(*value).fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

void init_work_counter(py::module_& m) {
  m.def("claim_next", &claim_next, "counter"_a, R"doc(
Atomically increment ``counter[0]`` and return its previous value. The
counter is an int64 array, typically over shared memory, so that processes
take tasks 0, 1, 2, ... in turn with no lock.
)doc");
}

}  // namespace treevo::bindings
