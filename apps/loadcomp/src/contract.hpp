#pragma once
/// @file The command line's contract shared by every subcommand: the exit codes, the errors that
/// map onto them, option validators with readable messages, file checks made before any work,
/// and a small JSON writer for the `--json` summaries.
///
/// Exit codes (apps/loadcomp/README.md, "Exit codes"):
///   0 success
///   1 the command ran and its result is a failure (demo outside its bounds, rt-check not ready,
///     run or emulate stopped abnormally, replay's offset window not at rest), or an unexpected
///     error
///   2 malformed input file (missing column, bad row: file, line and column named)
///   3 identify: the log does not determine the load
///   4 command line: unknown subcommand or option, missing or invalid option value
///   5 invalid configuration (the YAML file, or a value the libraries refuse)
///   6 a file cannot be read or written (the OS's reason is given)

#include <cstdint>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "loadcomp/io/config.hpp"

namespace loadcomp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitMalformed = 2;
inline constexpr int kExitUndetermined = 3;
inline constexpr int kExitUsage = 4;
inline constexpr int kExitConfig = 5;
inline constexpr int kExitFile = 6;

/// A command-line mistake found after parsing (exit 4); what() names the option.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// A file that cannot be read or written (exit 6); what() names the option, the path and why.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// An invalid configuration file (exit 5); what() is the parser's "file:line: key: problem".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A number > 0 ("must be > 0, got -1"), ≥ 0, or within [low, high], printed with %g.
CLI::Validator positive();
CLI::Validator non_negative();
CLI::Validator within(double low, double high);

/// Throws FileError "cannot read <option> <path>: <reason>" unless path is a readable regular
/// file.
void require_readable(std::string_view option, const std::string& path);
/// Throws FileError "cannot write <option> <path>: <reason>" unless the file can be created or
/// truncated (it is opened for appending and, when it did not exist, removed again).
void require_writable(std::string_view option, const std::string& path);

/// The configuration of --config: the built-in defaults when path is empty; a file that cannot
/// be read is a FileError, one that does not validate a ConfigError.
io::Config config_from(const std::string& path);

/// The message and exit code of a CLI11 parse error: unknown subcommands and options named as
/// such, with a pointer to the help. Help and version requests are not errors (handled by the
/// caller).
struct ParseFailure {
  std::string message;
  int code = kExitUsage;
};
ParseFailure describe_parse_error(const CLI::App& app, const CLI::ParseError& error);

/// "replay, generate, …": app's subcommands in the order they were added.
std::string subcommand_names(const CLI::App& app);

/// app's own help (App::help() shows the selected subcommand's instead).
std::string top_level_help(const CLI::App& app);

/// The name of an unknown subcommand when argv's first word is neither an option nor one of
/// app's subcommands; empty otherwise.
std::string unknown_subcommand(const CLI::App& app, int argc, const char* const* argv);

/// Writes one JSON value with nested objects and arrays; keys in the order written. Numbers are
/// written so that they read back exactly (non-finite ones as null); strings are escaped.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}
  ~JsonWriter() = default;
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  JsonWriter& begin_object(std::string_view key = {});
  JsonWriter& end_object();
  JsonWriter& begin_array(std::string_view key = {});
  JsonWriter& end_array();
  JsonWriter& value(std::string_view key, double x);
  JsonWriter& value(std::string_view key, std::uint64_t x);
  JsonWriter& value(std::string_view key, std::int64_t x);
  JsonWriter& value(std::string_view key, int x) { return value(key, std::int64_t{x}); }
  JsonWriter& value(std::string_view key, bool x);
  JsonWriter& value(std::string_view key, std::string_view s);
  JsonWriter& value(std::string_view key, const char* s) { return value(key, std::string_view(s)); }
  JsonWriter& value(std::string_view key, const std::string& s) {
    return value(key, std::string_view(s));
  }
  JsonWriter& null(std::string_view key);
  JsonWriter& numbers(std::string_view key, std::span<const double> xs);
  JsonWriter& strings(std::string_view key, const std::vector<std::string>& xs);
  JsonWriter& integers(std::string_view key, const std::vector<std::uint64_t>& xs);
  /// Ends the document with a newline; every object and array must be closed.
  void finish();

 private:
  void next(std::string_view key);  ///< separator and key (key ignored inside arrays)
  void string(std::string_view s);
  void number(double x);

  std::ostream& out_;
  std::vector<bool> first_;     ///< per open container: nothing written in it yet
  std::vector<bool> is_array_;  ///< per open container
};

}  // namespace loadcomp::cli
