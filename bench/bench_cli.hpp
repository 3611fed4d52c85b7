#pragma once
// What the benchmark programs share: a bad command line, options and their values, the JSON files the
// game writes, and main's way of ending on an error.
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>

namespace bench {

// A bad command line: exit status 2.
struct UsageError {
  std::string message;
};

inline long integerOption(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || value < lo || value > hi)
    throw UsageError{option + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'"};
  return value;
}

// The value that follows option argv[i], moving i onto it.
inline std::string optionValue(int argc, char** argv, int& i) {
  const std::string option = argv[i];
  if (i + 1 >= argc) throw UsageError{option + ": needs a value (or unknown option)"};
  return argv[++i];
}

// --car NAME=PATH: the name the tables show, and the model's absolute path (the runs start in
// another directory).
inline std::pair<std::string, std::string> carOption(const std::string& value) {
  const size_t eq = value.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) throw UsageError{"--car: expected NAME=PATH, got '" + value + "'"};
  return {value.substr(0, eq), std::filesystem::absolute(value.substr(eq + 1)).string()};
}

inline nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  return nlohmann::json::parse(in);
}

// body()'s exit status; a UsageError is 2 and any other error 1, each said in one line on stderr
// after the program's name.
inline int runOrSay(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.message << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace bench
