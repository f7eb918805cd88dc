#pragma once
// All-or-nothing output folders for the tool. A command writes its files into "<folder>/.vtrecon-partial-<pid>/"
// and commit() moves them into <folder>; a run that fails (exception), is interrupted (SIGINT, SIGTERM, SIGHUP)
// or is killed leaves no file of its own under a real name. With lock = true the folder is also locked
// ("<folder>/.vtrecon.lock", flock) for the run, so a second run writing the same folder stops at once (RunError)
// instead of interleaving its files with the first one's.
#include <filesystem>
#include <string>

namespace vtrecon::tool {

class OutputStaging {
 public:
  // Creates `folder` (InputError when it cannot be created, is a file or is not writable), takes the lock if asked
  // (RunError naming the other run's pid when it is held) and creates the staging folder.
  OutputStaging(const std::filesystem::path& folder, bool lock);
  ~OutputStaging();  // not committed: removes the staging folder with what is in it, and the lock
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  const std::filesystem::path& dir() const { return staging_; }      // where to write
  const std::filesystem::path& folder() const { return folder_; }    // where the files end up
  // Renames every file of the staging folder into the folder (replacing files of an earlier run), then removes
  // the staging folder and the lock. RunError when a rename fails.
  void commit();

 private:
  std::filesystem::path folder_, staging_, lock_file_;
  int lock_fd_ = -1, slot_ = -1;
  bool committed_ = false;
};

}  // namespace vtrecon::tool
