#pragma once
// What the bindings share with the Python-law adapter: NumPy arrays that own their vectors,
// and Ctrl-C seen while a run has released the GIL.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <utility>
#include <vector>

namespace formation {

namespace py = pybind11;

// A std::vector handed to NumPy: the array owns the vector through a capsule, so nothing is
// copied.
template <typename T>
inline py::array_t<T> ToNumpy(std::vector<T>&& values) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({owned->size()}, {sizeof(T)}, owned->data(), free_it);
}

// Checks for Ctrl-C while a run has released the GIL: the progress callback takes the GIL for
// a moment and asks Python whether a signal arrived (only the main thread ever sees one).
struct Interrupt {
  std::atomic<bool> stop{false};
  bool interrupted = false;

  void Check() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
    }
  }
  // A KeyboardInterrupt raised inside a Python law's compute (the signal arrived while Python
  // code ran): the run stops at its next step, as for one seen between steps. With the GIL.
  void RaisedInLaw(py::error_already_set&& error) {
    if (!interrupted) raised_in_law = std::make_unique<py::error_already_set>(std::move(error));
    interrupted = true;
    stop = true;
  }
  // After the run, with the GIL held: re-raises the KeyboardInterrupt Python recorded.
  void RaiseIfInterrupted() const {
    if (!interrupted) return;
    if (raised_in_law) raised_in_law->restore();
    throw py::error_already_set();
  }

 private:
  std::unique_ptr<py::error_already_set> raised_in_law;
};

}  // namespace formation
