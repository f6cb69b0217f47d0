// Structured log lines on stderr: "time level key=value ...". One line per call
// (method, user, document, code, latency); never a token.
#pragma once

#include <string>
#include <string_view>

namespace skeletonlab::server {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
// Parses "debug", "info", "warning", "error"; false when unknown.
bool ParseLogLevel(std::string_view name, LogLevel* out);

// Writes one line: `msg` then the key=value fields (values with spaces are
// quoted). Thread-safe; lines are never interleaved.
void Log(LogLevel level, std::string_view msg,
         std::initializer_list<std::pair<std::string_view, std::string>> fields = {});

}  // namespace skeletonlab::server
