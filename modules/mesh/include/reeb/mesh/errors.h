#pragma once
/// \file
/// The exception types of every reeb library (STYLE.md rule 7). Libraries
/// throw; the CLI turns these into one line on stderr and exit code 1.

#include <stdexcept>
#include <string>

namespace reeb {

/// Base of every error a reeb library throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input (file, mesh, parameter) is unusable; the message says what and where.
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// A required named property is absent from the mesh (a producer did not run).
class MissingAttributeError : public Error {
 public:
  using Error::Error;
};

/// A computation could not finish on valid input (should not happen; a bug or a limit).
class ComputationError : public Error {
 public:
  using Error::Error;
};

}  // namespace reeb
