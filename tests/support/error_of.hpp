#pragma once
// The message of the exception a call throws (std::runtime_error unless another type is named), so a test
// can check that an error names the file, field or value at fault.
#include <stdexcept>
#include <string>

namespace surveyor::testing {

// what() of the Error `f` throws, or "" when it does not throw.
template <typename Error = std::runtime_error, typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace surveyor::testing
