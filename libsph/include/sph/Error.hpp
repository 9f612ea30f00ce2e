#pragma once
/// \file Error.hpp
/// The user-error type of libsph: thrown for bad parameters or states a user
/// can fix; the message says what is wrong and how to fix it.
#include <stdexcept>
#include <string>

namespace sph {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace sph
