// One line per event on stderr, from any thread, with the subsystem named ("http: ..."), and
// every registered secret scrubbed out of every line before it is written.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace vergence::log {

enum class Level { Info, Warning, Error };

// Writes "vergence: <level>: <subsystem>: <message>" as one line (whole lines, never interleaved).
void write(Level level, std::string_view subsystem, std::string_view message);
inline void info(std::string_view subsystem, std::string_view message) { write(Level::Info, subsystem, message); }
inline void warn(std::string_view subsystem, std::string_view message) { write(Level::Warning, subsystem, message); }
inline void error(std::string_view subsystem, std::string_view message) { write(Level::Error, subsystem, message); }

// A value that must never appear in a log line (the access token): replaced by "(secret)"
// wherever it occurs. Empty strings are ignored.
void addSecret(const std::string& secret);
// `text` with every registered secret replaced; for error messages that leave the process too.
std::string scrub(std::string text);

// Where lines go instead of stderr (tests); an empty function restores stderr. The sink gets
// the whole line without its newline, already scrubbed.
void setSink(std::function<void(std::string_view)> sink);

}  // namespace vergence::log
