#pragma once
// Every output file of the library and the tool is written under "<file>.tmp" and renamed into place, so a run
// that fails (or is killed) never leaves a half-written file behind under the real name.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>

#include <vtrecon/error.hpp>

namespace vtrecon {

// For writers that need a file name (libpng, cairo, libsndfile): write(tmp) writes the whole file under the
// temporary name, which is then renamed into place; removed instead when write throws.
inline void write_file_atomic_at(const std::filesystem::path& file,
                                 const std::function<void(const std::filesystem::path& tmp)>& write) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  try {
    write(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw RunError(file.string() + ": cannot rename " + tmp.string() + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

inline void write_file_atomic(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write,
                              bool binary = false) {
  write_file_atomic_at(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw RunError(file.string() + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw RunError(file.string() + ": write failed (disk full or not writable?)");
  });
}

}  // namespace vtrecon
