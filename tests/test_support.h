// Small helpers shared by the tests: substring assertions with a readable failure, and the
// message of the exception a piece of code throws.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "model/io/errors.h"

namespace yawlab::test {

inline ::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\"\n  does not contain \"" << part << "\"";
}

// The what() of the exception of type E that f() throws; a test failure if it throws none.
template <class E, class F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "the expected exception was not thrown";
  return "";
}

template <class F>
std::string ErrorOf(F&& f) {
  return MessageOf<InputError>(f);
}

template <class F>
std::string RuntimeErrorOf(F&& f) {
  return MessageOf<std::runtime_error>(f);
}

}  // namespace yawlab::test
