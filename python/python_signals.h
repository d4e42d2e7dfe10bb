// Ctrl-C while native code runs without the GIL: Python's signal handlers run only when the
// interpreter is asked, so a long run or sweep asks now and then (from the thread that called
// it, the main thread when Ctrl-C matters) and stops when a handler raised.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <csignal>
#include <memory>

namespace wiresim::python {

class PythonSignals {
 public:
  // Called without the GIL, as often as one likes: asks Python at most ten times a second.
  // When a handler raised (KeyboardInterrupt), flag() becomes nonzero and the exception is kept.
  void Check() {
    if (pending_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      pending_ = std::make_unique<pybind11::error_already_set>();  // fetches the exception
      flag_ = SIGINT;
    }
  }
  // For RunOptions::interrupt and ExecuteOptions::interrupt.
  const volatile std::sig_atomic_t* flag() const { return &flag_; }
  // With the GIL held: raises what the handler raised, if it did.
  void Rethrow() {
    if (!pending_) return;
    pending_->restore();
    pending_.reset();
    throw pybind11::error_already_set();
  }

 private:
  volatile std::sig_atomic_t flag_ = 0;
  std::unique_ptr<pybind11::error_already_set> pending_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace wiresim::python
