#pragma once
// Whole-file input and output with errors that name the path (InputError, CONVENTIONS
// habit 5): one helper for every module that reads or writes a file at once.
#include <filesystem>
#include <string>
#include <string_view>

namespace fingerforge {

// InputError "<path>: no such file", "<path>: is a directory, expected <expected>",
// "<path>: not a regular file", and, unless allow_empty, "<path>: the file is empty".
void require_regular_file(const std::filesystem::path& path, std::string_view expected, bool allow_empty = true);

// The file's bytes, after require_regular_file(path, expected); InputError
// "<path>: cannot be opened for reading" or "<path>: read error".
[[nodiscard]] std::string read_file(const std::filesystem::path& path, std::string_view expected = "a file");

// Writes the bytes, replacing the file; InputError "<path>: cannot be opened for writing"
// or "<path>: write failed" (checked after the file is closed).
void write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace fingerforge
