// The project's two exception types. InputError is bad input from a user (exit status 2): it names
// the file, the line or field, and what was expected. RunError is work that could not be done
// (exit status 1): no GL context, a lost track.
#pragma once

#include <stdexcept>
#include <string>

namespace skiskill {

class InputError : public std::runtime_error {
 public:
  // file: the path the user gave; where: "line 3", "field fx", "column trunk.tx", or empty.
  InputError(std::string file, std::string where, const std::string& what);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace skiskill
