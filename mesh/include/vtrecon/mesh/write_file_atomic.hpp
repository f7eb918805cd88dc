#pragma once
// Every output file of the library and the tool is written under "<file>.tmp" and renamed into place, so a run
// that fails (or is killed) never leaves a half-written file behind under the real name.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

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

namespace detail {

// The whole of `write` into `tmp`, flushed and checked; errors name `file`, the name the caller asked for.
inline void write_stream_to(const std::filesystem::path& tmp, const std::filesystem::path& file,
                            const std::function<void(std::ostream&)>& write, bool binary) {
  std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out) throw RunError(file.string() + ": cannot open for writing");
  write(out);
  out.flush();
  if (!out) throw RunError(file.string() + ": write failed (disk full or not writable?)");
}

}  // namespace detail

inline void write_file_atomic(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write,
                              bool binary = false) {
  write_file_atomic_at(file,
                       [&](const std::filesystem::path& tmp) { detail::write_stream_to(tmp, file, write, binary); });
}

// Files that belong together (TetGen's .node, .ele and .face): every one is written under its temporary name
// before any is renamed into place (the last first), so a write that fails leaves the files from before untouched,
// not a mixture; every temporary is removed when a write throws.
using FileWrite = std::pair<std::filesystem::path, std::function<void(std::ostream&)>>;

namespace detail {
inline void write_files_atomic_from(const std::vector<FileWrite>& files, std::size_t k, bool binary) {
  if (k == files.size()) return;
  write_file_atomic_at(files[k].first, [&](const std::filesystem::path& tmp) {
    write_stream_to(tmp, files[k].first, files[k].second, binary);
    write_files_atomic_from(files, k + 1, binary);
  });
}
}  // namespace detail

inline void write_files_atomic(const std::vector<FileWrite>& files, bool binary = false) {
  detail::write_files_atomic_from(files, 0, binary);
}

}  // namespace vtrecon
