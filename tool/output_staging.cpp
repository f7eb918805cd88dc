#include "output_staging.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <system_error>

#include <vtrecon/error.hpp>

namespace vtrecon::tool {
namespace fs = std::filesystem;
namespace {

// What the signal handler must clean up. A signal handler can only reach process-wide state, and may only call
// async-signal-safe functions: fixed buffers, raw system calls, no allocation.
struct Slot {
  volatile sig_atomic_t used = 0;
  char staging[4096] = {};
  char lock_file[4096] = {};
};
std::array<Slot, 16> g_slots;
std::mutex g_slots_mutex;

void remove_tree_signal_safe(const char* dir) {
  const int fd = ::open(dir, O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  alignas(8) char buf[8192];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      struct Dirent64 {
        ino64_t ino;
        off64_t off;
        unsigned short reclen;
        unsigned char type;
        char name[1];
      };
      const auto* e = reinterpret_cast<const Dirent64*>(buf + off);
      if (std::strcmp(e->name, ".") != 0 && std::strcmp(e->name, "..") != 0)
        if (::unlinkat(fd, e->name, 0) != 0) ::unlinkat(fd, e->name, AT_REMOVEDIR);
      off += e->reclen;
    }
  }
  ::close(fd);
  ::rmdir(dir);
}

void on_signal(int sig) {
  for (Slot& s : g_slots)
    if (s.used) {
      remove_tree_signal_safe(s.staging);
      if (s.lock_file[0]) ::unlink(s.lock_file);
    }
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  char msg[128] = "[error] interrupted by ";
  std::strcat(msg, name);
  std::strcat(msg, ": the partial outputs of this run were removed\n");
  [[maybe_unused]] const ssize_t w = ::write(2, msg, std::strlen(msg));
  ::_exit(1);
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  });
}

void copy_path(char (&dst)[4096], const fs::path& p) {
  const std::string s = p.string();
  if (s.size() >= sizeof dst) throw InputError(s + ": path longer than 4095 characters");
  std::memcpy(dst, s.c_str(), s.size() + 1);
}

int claim_slot(const fs::path& staging, const fs::path& lock_file) {
  std::lock_guard<std::mutex> guard(g_slots_mutex);
  for (size_t i = 0; i < g_slots.size(); ++i)
    if (!g_slots[i].used) {
      copy_path(g_slots[i].staging, staging);
      if (lock_file.empty()) g_slots[i].lock_file[0] = 0;
      else copy_path(g_slots[i].lock_file, lock_file);
      g_slots[i].used = 1;
      return static_cast<int>(i);
    }
  throw RunError("too many output folders staged at once (16)");
}

void release_slot(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> guard(g_slots_mutex);
  g_slots[slot].used = 0;
}

}  // namespace

OutputStaging::OutputStaging(const fs::path& folder, bool lock) : folder_(folder.empty() ? fs::path(".") : folder) {
  std::error_code ec;
  if (fs::exists(folder_, ec) && !fs::is_directory(folder_, ec))
    throw InputError(folder_.string() + ": the output folder is a file, expected a folder (or a new name)");
  fs::create_directories(folder_, ec);
  if (ec) throw InputError(folder_.string() + ": cannot create the output folder: " + ec.message());
  install_handlers();
  if (lock) {
    lock_file_ = folder_ / ".vtrecon.lock";
    lock_fd_ = ::open(lock_file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0)
      throw InputError(folder_.string() + ": the output folder is not writable: " + std::strerror(errno));
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      std::string other;
      std::ifstream(lock_file_) >> other;
      ::close(lock_fd_);
      lock_fd_ = -1;
      lock_file_.clear();
      throw RunError(folder_.string() + ": another vtrecon run" + (other.empty() ? "" : " (pid " + other + ")") +
                     " is writing this output folder; wait for it or choose another --out");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(lock_fd_, 0) == 0) [[maybe_unused]] auto w = ::write(lock_fd_, pid.data(), pid.size());
  }
  staging_ = folder_ / (".vtrecon-partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    const std::string why = ec ? ec.message() : "exists";
    if (lock_fd_ >= 0) ::unlink(lock_file_.c_str()), ::close(lock_fd_), lock_fd_ = -1;
    throw InputError(folder_.string() + ": the output folder is not writable: " + why);
  }
  slot_ = claim_slot(staging_, lock_file_);
}

OutputStaging::~OutputStaging() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  release_slot(slot_);
  if (lock_fd_ >= 0) {
    ::unlink(lock_file_.c_str());
    ::close(lock_fd_);
  }
}

void OutputStaging::commit() {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(staging_)) {
    fs::rename(e.path(), folder_ / e.path().filename(), ec);
    if (ec)
      throw RunError((folder_ / e.path().filename()).string() + ": cannot move the finished file into place: " +
                     ec.message());
  }
  committed_ = true;
  fs::remove_all(staging_, ec);
}

}  // namespace vtrecon::tool
