#include "contract.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace loadcomp::cli {
namespace {

std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

/// A validator of one number: check(x) is empty when x is acceptable, else the problem.
template <class Check>
CLI::Validator number_validator(std::string description, Check check) {
  return CLI::Validator(
      [check](std::string& input) -> std::string {
        double x = 0.0;
        const char* end = input.data() + input.size();
        const auto [stop, error] = std::from_chars(input.data(), end, x);
        if (error != std::errc{} || stop != end || !std::isfinite(x))
          return "expected a number, got '" + input + "'";
        return check(x);
      },
      std::move(description));
}

std::string program_of(const CLI::App& app) {
  const CLI::App* top = &app;
  while (top->get_parent() != nullptr) top = top->get_parent();
  return top->get_name().empty() ? "loadcomp" : top->get_name();
}

}  // namespace

std::string subcommand_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

CLI::Validator positive() {
  return number_validator("> 0", [](double x) {
    return x > 0.0 ? std::string{} : "must be > 0, got " + format_number(x);
  });
}

CLI::Validator non_negative() {
  return number_validator(">= 0", [](double x) {
    return x >= 0.0 ? std::string{} : "must be >= 0, got " + format_number(x);
  });
}

CLI::Validator within(double low, double high) {
  const std::string range = "[" + format_number(low) + ", " + format_number(high) + "]";
  return number_validator("in " + range, [low, high, range](double x) {
    return x >= low && x <= high ? std::string{}
                                 : "must be in " + range + ", got " + format_number(x);
  });
}

void require_readable(std::string_view option, const std::string& path) {
  const std::string what = "cannot read " + std::string(option) + " " + path + ": ";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(what + "is a directory");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw FileError(what + std::strerror(errno));
  std::fclose(file);
}

void require_writable(std::string_view option, const std::string& path) {
  const std::string what = "cannot write " + std::string(option) + " " + path + ": ";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(what + "is a directory");
  const bool existed = std::filesystem::exists(path, ec);
  std::FILE* file = std::fopen(path.c_str(), "ab");
  if (file == nullptr) throw FileError(what + std::strerror(errno));
  std::fclose(file);
  if (!existed) std::filesystem::remove(path, ec);
}

io::Config config_from(const std::string& path) {
  if (path.empty()) return io::Config{};
  require_readable("--config", path);
  try {
    return io::load_config(path);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

std::string top_level_help(const CLI::App& app) {
  return app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
}

std::string unknown_subcommand(const CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  const std::string word = argv[1];
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->check_name(word)) return {};
  return word;
}

ParseFailure describe_parse_error(const CLI::App& app, const CLI::ParseError& error) {
  const std::string program = program_of(app);
  // The subcommand being parsed, for the message and the help pointer.
  const CLI::App* where = &app;
  for (const CLI::App* sub : app.get_subcommands()) where = sub;
  const std::string command =
      where == &app ? program : program + " " + where->get_name();
  const std::string help =
      where == &app ? " (" + program + " help)" : " (" + program + " help " + where->get_name() + ")";

  // Words nothing took are the first problem to name, whatever CLI11 found first (it checks
  // the required options before the extra words).
  if (!where->remaining().empty()) {
    std::string options, arguments;
    for (const std::string& word : where->remaining()) {
      std::string& list = word.size() > 1 && word[0] == '-' ? options : arguments;
      list += (list.empty() ? "'" : ", '") + word + "'";
    }
    if (where == &app && !arguments.empty())
      return {program + ": unknown subcommand " + arguments + "; the subcommands are " +
              subcommand_names(app) + help};
    if (!options.empty()) return {command + ": unknown option " + options + help};
    return {command + ": unexpected argument " + arguments + help};
  }
  if (where == &app && dynamic_cast<const CLI::RequiredError*>(&error) != nullptr &&
      app.get_subcommands().empty())
    return {program + ": no subcommand given; the subcommands are " + subcommand_names(app) +
            help};
  return {command + ": " + error.what() + help};
}

// ---------------------------------------------------------------------------------------------

void JsonWriter::next(std::string_view key) {
  if (!first_.empty()) {
    if (!first_.back()) out_ << ',';
    first_.back() = false;
    if (!is_array_.back()) {
      string(key);
      out_ << ':';
    }
  }
}

JsonWriter& JsonWriter::begin_object(std::string_view key) {
  next(key);
  out_ << '{';
  first_.push_back(true);
  is_array_.push_back(false);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  out_ << '}';
  first_.pop_back();
  is_array_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::begin_array(std::string_view key) {
  next(key);
  out_ << '[';
  first_.push_back(true);
  is_array_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  out_ << ']';
  first_.pop_back();
  is_array_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view key, double x) {
  next(key);
  number(x);
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view key, std::uint64_t x) {
  next(key);
  out_ << x;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view key, std::int64_t x) {
  next(key);
  out_ << x;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view key, bool x) {
  next(key);
  out_ << (x ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view key, std::string_view s) {
  next(key);
  string(s);
  return *this;
}

JsonWriter& JsonWriter::null(std::string_view key) {
  next(key);
  out_ << "null";
  return *this;
}

JsonWriter& JsonWriter::numbers(std::string_view key, std::span<const double> xs) {
  begin_array(key);
  for (const double x : xs) value({}, x);
  return end_array();
}

JsonWriter& JsonWriter::strings(std::string_view key, const std::vector<std::string>& xs) {
  begin_array(key);
  for (const std::string& s : xs) value({}, s);
  return end_array();
}

JsonWriter& JsonWriter::integers(std::string_view key, const std::vector<std::uint64_t>& xs) {
  begin_array(key);
  for (const std::uint64_t x : xs) value({}, x);
  return end_array();
}

void JsonWriter::finish() { out_ << '\n'; }

void JsonWriter::string(std::string_view s) {
  out_ << '"';
  for (const char c : s) {
    switch (c) {
      case '"': out_ << "\\\""; break;
      case '\\': out_ << "\\\\"; break;
      case '\n': out_ << "\\n"; break;
      case '\r': out_ << "\\r"; break;
      case '\t': out_ << "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out_ << escaped;
        } else {
          out_ << c;
        }
    }
  }
  out_ << '"';
}

void JsonWriter::number(double x) {
  if (!std::isfinite(x)) {
    out_ << "null";
    return;
  }
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, x);
  out_.write(text, result.ptr - text);
}

}  // namespace loadcomp::cli
