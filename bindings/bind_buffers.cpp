// Bindings of the result buffer pool (buffer_pool.hpp): its accounting, its cap and a way to
// free what it caches. Glue only.
#include <cstddef>

#include "minimax_track/sim/buffer_pool.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register register_buffers([](py::module_& m) {
  m.def("buffer_pool_bytes", [] { return mt::BufferPool::instance().cached_bytes(); });
  m.def("buffer_pool_lent_bytes", [] { return mt::BufferPool::instance().lent_bytes(); });
  m.def("buffer_pool_capacity", [] { return mt::BufferPool::instance().capacity(); });
  m.def("set_buffer_pool_capacity",
        [](std::size_t bytes) { mt::BufferPool::instance().set_capacity(bytes); },
        py::arg("bytes"));
  m.def("release_buffers", [] { return mt::BufferPool::instance().free_cached(); });
});
