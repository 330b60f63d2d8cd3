#include "fingerforge/core/io.hpp"

#include <fstream>
#include <sstream>

#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

void require_regular_file(const fs::path& path, std::string_view expected, bool allow_empty) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(path.string() + ": no such file");
  if (fs::is_directory(status)) throw InputError(path.string() + ": is a directory, expected " + std::string(expected));
  if (!fs::is_regular_file(status)) throw InputError(path.string() + ": not a regular file");
  if (!allow_empty && fs::file_size(path, ec) == 0) throw InputError(path.string() + ": the file is empty");
}

std::string read_file(const fs::path& path, std::string_view expected) {
  require_regular_file(path, expected);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string() + ": cannot be opened for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError(path.string() + ": read error");
  return std::move(ss).str();
}

void write_file(const fs::path& path, std::string_view bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError(path.string() + ": cannot be opened for writing");
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw InputError(path.string() + ": write failed");
}

}  // namespace fingerforge
