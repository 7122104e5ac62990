#pragma once
// Input problems are collected, never thrown one at a time: a user fixing a
// model wants every problem of the file in one pass. Each problem names the
// JSON Pointer (RFC 6901) of the offending value; the file name is added by
// whoever knows it (the loader), giving lines like
//   cases/sled.json:/beams/12/section/E: must be > 0, got -2.1e11 (beam "rail_L")
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace openkrash {

struct Diagnostic {
  std::string path;     // JSON Pointer, "" for the document root
  std::string message;  // what is wrong, lower case, no trailing period
};

class Diagnostics {
 public:
  void Error(std::string path, std::string message) {
    items_.push_back({std::move(path), std::move(message)});
  }
  bool empty() const { return items_.empty(); }
  size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  void Append(const Diagnostics& other) {
    items_.insert(items_.end(), other.items_.begin(), other.items_.end());
  }

 private:
  std::vector<Diagnostic> items_;
};

// Thrown once, after collection, when a file cannot be used. what() holds
// one line per problem, each "FILE:/pointer: message".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const Diagnostics& d)
      : std::runtime_error(Format(file, d)), file_(file), diagnostics_(d) {}
  const std::string& file() const { return file_; }
  const Diagnostics& diagnostics() const { return diagnostics_; }

  static std::string Format(const std::string& file, const Diagnostics& d) {
    std::string out;
    for (const auto& item : d.items()) {
      if (!out.empty()) out += '\n';
      // A problem of the whole file (no JSON path) reads FILE: message.
      out += item.path.empty() ? file + ": " + item.message
                               : file + ":" + item.path + ": " + item.message;
    }
    return out;
  }

 private:
  std::string file_;
  Diagnostics diagnostics_;
};

// A value as quoted in messages ("got -2.1e+11"): 6 significant digits.
inline std::string FormatValue(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// Exit status for bad input (docs/command-line.md, "Exit status").
inline constexpr int kExitBadInput = 2;

}  // namespace openkrash
