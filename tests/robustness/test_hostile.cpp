// The hostile corpus (docs/robustness.md): tests/hostile/make_hostile_corpus.py writes one broken input per case
// with what must come out; this test runs the built vtrecon on it and enforces the contract: the expected exit
// code (1 or 2 for every broken input), exactly one "[error]" line naming what is wrong, no file left behind in
// the output folder (nor any *.tmp anywhere), and an end within 60 s (a run still going then is killed and fails:
// a hang, not a timing assertion). Cases that need a process to steer (read-only folder, two runs at once,
// SIGINT) are written here.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "test_paths.hpp"
#include <vtrecon/mesh/io.hpp>

namespace fs = std::filesystem;
using nlohmann::json;
using vtrecon::test::scratch_dir;
using vtrecon::test::source_dir;
using vtrecon::test::tool_path;

namespace {

constexpr int kTimeLimitSeconds = 60;

struct ToolRun {
  int code = -1;          // exit code; -1 when killed
  bool timed_out = false;
  std::string err;
  double seconds = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Starts vtrecon with args, stderr to err_file; returns the pid.
pid_t start(const std::vector<std::string>& args, const fs::path& err_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string tool = tool_path().string();
    argv.push_back(tool.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(err_file.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(127);
    execv(tool.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

ToolRun wait_for(pid_t pid, const fs::path& err_file, std::chrono::steady_clock::time_point t0) {
  ToolRun r;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(kTimeLimitSeconds)) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.code = WIFEXITED(status) && !r.timed_out ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_file);
  return r;
}

ToolRun run_tool(const std::vector<std::string>& args, const fs::path& err_file) {
  const auto t0 = std::chrono::steady_clock::now();
  return wait_for(start(args, err_file), err_file, t0);
}

std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find("[error]") != std::string::npos) out.push_back(line);
  return out;
}

// Files under dir (recursively), for "nothing left behind".
std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (!e.is_directory()) out.push_back(fs::relative(e.path(), dir).string());
  return out;
}

int tmp_files_under(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) n += e.path().extension() == ".tmp";
  return n;
}

json make_case(const fs::path& dir, const std::string& name) {
  const std::string cmd = "python3 '" + (source_dir() / "tests" / "hostile" / "make_hostile_corpus.py").string() +
                          "' '" + dir.string() + "' " + name;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return json::parse(std::ifstream(dir / name / "case.json"));
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

// Runs one generated case and checks the whole contract.
void check_case(const std::string& name) {
  const fs::path dir = scratch_dir("hostile_" + name);
  const json spec = make_case(dir, name);
  const std::vector<std::string> args = spec.at("args").get<std::vector<std::string>>();
  const ToolRun r = run_tool(args, dir / "stderr.txt");
  SCOPED_TRACE(name + ": stderr:\n" + r.err);
  ASSERT_FALSE(r.timed_out) << name << " ran longer than " << kTimeLimitSeconds << " s";
  const std::vector<int> expected = spec.at("exit").get<std::vector<int>>();
  EXPECT_NE(std::find(expected.begin(), expected.end(), r.code), expected.end()) << "exit code " << r.code;
  const fs::path out = spec.at("out").get<std::string>();
  const std::vector<std::string> errors = error_lines(r.err);
  if (r.code != 0) {
    ASSERT_EQ(errors.size(), 1u) << "expected exactly one [error] line";
    EXPECT_TRUE(std::regex_search(errors[0], std::regex(spec.at("message").get<std::string>())))
        << errors[0] << "\n does not match " << spec.at("message");
    if (spec.value("out_is_file", false))
      EXPECT_TRUE(fs::is_regular_file(out)) << "the file given as --out was replaced";
    else
      EXPECT_EQ(files_under(out), std::vector<std::string>{}) << "left behind:\n" << joined(files_under(out));
  } else {
    EXPECT_TRUE(errors.empty());
    EXPECT_TRUE(fs::exists(out / "cavity.ply")) << "a case that must work wrote no surface";
    EXPECT_TRUE(fs::exists(out / "report.json"));
    EXPECT_FALSE(fs::exists(out / ".vtrecon.lock"));
  }
  EXPECT_EQ(tmp_files_under(dir), 0);
  std::cout << "[hostile] " << name << ": exit " << r.code << " in " << r.seconds << " s: "
            << (errors.empty() ? std::string("(no error)") : errors[0]) << "\n";
  fs::remove_all(dir);
}

class Hostile : public ::testing::TestWithParam<std::string> {};

TEST_P(Hostile, FailsCleanlyWithOneLine) { check_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Corpus, Hostile,
    ::testing::Values("empty_file", "garbage_obj", "truncated_ply", "truncated_stl", "face_index_past_end",
                      "nan_coordinates", "inf_coordinates", "huge_coordinates", "one_point", "zero_area_faces",
                      "duplicate_faces", "inverted_normals", "self_intersecting", "non_manifold_fans",
                      "identical_articulators", "landmarks_inside_articulator", "landmarks_swapped",
                      "landmarks_1km_apart", "metres_declared_mm", "json_nested_10000", "number_1e400",
                      "duplicate_keys", "utf8_and_spaces_in_paths", "missing_shared", "out_is_a_file"));

// The 5-million-triangle articulator must reconstruct. Minutes and ~GBs: run on demand with
// VTRECON_HEAVY_TESTS=1 (docs/robustness.md has the measured time and peak memory).
TEST(HostileHeavy, FiveMillionTriangleArticulatorWorks) {
  if (!std::getenv("VTRECON_HEAVY_TESTS")) GTEST_SKIP() << "set VTRECON_HEAVY_TESTS=1 to run";
  const fs::path dir = scratch_dir("hostile_huge");
  const json spec = make_case(dir, "huge_articulator");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = start(spec.at("args").get<std::vector<std::string>>(), dir / "stderr.txt");
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[hostile] huge_articulator: " << spec.value("triangles", 0) << " triangles, exit "
            << WEXITSTATUS(status) << ", " << s << " s, peak RSS " << ru.ru_maxrss / 1024 << " MB\n";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir / "stderr.txt");
  EXPECT_TRUE(fs::exists(fs::path(spec.at("out").get<std::string>()) / "cavity.ply"));
  fs::remove_all(dir);
}

// A base case the other process-steered cases start from: the default phantom, written by the generator as the
// one case that must work.
json working_case(const fs::path& dir) { return make_case(dir, "utf8_and_spaces_in_paths"); }

// An output folder nobody may write to. chmod stops other users; root (CI) writes anywhere, so as root the
// folder is one of procfs, which exists and takes no new entries whoever asks.
TEST(HostileProcess, ReadOnlyOutputFolder) {
  const fs::path dir = scratch_dir("hostile_readonly");
  const json spec = working_case(dir);
  fs::path ro = dir / "read_only";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  if (access(ro.c_str(), W_OK) == 0) ro = "/proc/self/fdinfo";
  std::vector<std::string> args = spec.at("args").get<std::vector<std::string>>();
  args.back() = ro.string();
  const ToolRun r = run_tool(args, dir / "stderr.txt");
  EXPECT_EQ(r.code, 2) << r.err;
  const auto errors = error_lines(r.err);
  ASSERT_EQ(errors.size(), 1u) << r.err;
  EXPECT_NE(errors[0].find("not writable"), std::string::npos) << errors[0];
  std::cout << "[hostile] read_only_out: exit " << r.code << " in " << r.seconds << " s: " << errors[0] << "\n";
  fs::permissions(dir / "read_only", fs::perms::owner_all);
  if (ro.string().rfind("/proc", 0) != 0) EXPECT_EQ(files_under(ro), std::vector<std::string>{});
  fs::remove_all(dir);
}

// Two runs on the same --out at once: the second stops at once naming the first; the first finishes normally.
TEST(HostileProcess, TwoRunsOnTheSameOutputFolder) {
  const fs::path dir = scratch_dir("hostile_concurrent");
  const json spec = working_case(dir);
  std::vector<std::string> args = spec.at("args").get<std::vector<std::string>>();
  // --volume keeps the first run busy for seconds after it takes the folder (the surface alone takes 0.4 s, and
  // the second run could start after the first had finished); the second stops before any work either way.
  args.push_back("--volume");
  const fs::path out = spec.at("out").get<std::string>();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t first = start(args, dir / "first.txt");
  // The second starts once the first holds the folder (its lock file exists).
  while (!fs::exists(out / ".vtrecon.lock") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(out / ".vtrecon.lock"));
  const ToolRun second = run_tool(args, dir / "second.txt");
  const ToolRun r1 = wait_for(first, dir / "first.txt", t0);
  EXPECT_EQ(r1.code, 0) << r1.err;
  EXPECT_EQ(second.code, 1) << second.err;
  const auto errors = error_lines(second.err);
  ASSERT_EQ(errors.size(), 1u) << second.err;
  EXPECT_NE(errors[0].find("another vtrecon run (pid " + std::to_string(first) + ")"), std::string::npos)
      << errors[0];
  EXPECT_TRUE(fs::exists(out / "cavity.ply"));
  EXPECT_FALSE(fs::exists(out / ".vtrecon.lock"));
  for (const std::string& f : files_under(out)) EXPECT_EQ(f.find(".vtrecon-partial"), std::string::npos) << f;
  std::cout << "[hostile] concurrent_same_out: first exit " << r1.code << ", second exit " << second.code << " in "
            << second.seconds << " s: " << errors[0] << "\n";
  fs::remove_all(dir);
}

// A closed sphere, so that `vtrecon volume` has a few seconds of work.
vtrecon::TriMesh sphere(double radius, int n) {
  vtrecon::TriMesh m;
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  v.push_back({0, 0, radius});
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = M_PI * i / n, ph = M_PI * j / n;
      v.push_back(radius * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  v.push_back({0, 0, -radius});
  const int ring = 2 * n, last = static_cast<int>(v.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * ring + (j % ring); };
  for (int j = 0; j < ring; ++j) f.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i < n - 1; ++i)
    for (int j = 0; j < ring; ++j) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < ring; ++j) f.push_back({last, at(n - 1, j + 1), at(n - 1, j)});
  m.V.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<int>(i)) = v[i].transpose();
  m.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<int>(i)) = f[i].transpose();
  return m;
}

// SIGINT while the tetrahedra are being written: exit 1, one line, no output (nor partial file) left.
TEST(HostileProcess, SigintDuringTetMeshExport) {
  const fs::path dir = scratch_dir("hostile_sigint");
  vtrecon::save_mesh(sphere(20.0, 40), dir / "sphere.ply");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::vector<std::string> args = {"volume", (dir / "sphere.ply").string()};
  for (const char* f : {"a.msh", "b.vtu", "c.mesh", "d.node", "e.msh", "f.vtu", "g.mesh"})
    args.insert(args.end(), {"-o", (out / f).string()});
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = start(args, dir / "stderr.txt");
  // Wait until the export has begun: the first file appears in the staging folder inside `out`.
  bool exporting = false;
  while (!exporting && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(kTimeLimitSeconds)) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL() << "vtrecon volume finished before its export was seen";
    for (const std::string& f : files_under(out)) exporting |= f.find(".vtrecon-partial") != std::string::npos;
    if (!exporting) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_TRUE(exporting);
  kill(pid, SIGINT);
  const ToolRun r = wait_for(pid, dir / "stderr.txt", t0);
  EXPECT_EQ(r.code, 1) << r.err;
  const auto errors = error_lines(r.err);
  ASSERT_EQ(errors.size(), 1u) << r.err;
  EXPECT_NE(errors[0].find("interrupted by SIGINT"), std::string::npos) << errors[0];
  EXPECT_EQ(files_under(out), std::vector<std::string>{}) << joined(files_under(out));
  std::cout << "[hostile] sigint_during_export: exit " << r.code << " in " << r.seconds << " s: " << errors[0]
            << "\n";
  fs::remove_all(dir);
}

}  // namespace
