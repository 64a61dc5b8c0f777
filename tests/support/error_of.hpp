#pragma once
// The message of the std::runtime_error a call throws, so a test can check that an error names the file,
// field or value at fault.
#include <stdexcept>
#include <string>

namespace surveyor::testing {

// what() of the std::runtime_error `f` throws, or "" when it does not throw.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace surveyor::testing
