// vtrecon sequence end to end on a phantom /a/ -> /i/: fixed connectivity, the deforming tet mesh read back by
// meshio, the time series, fault isolation (a corrupted frame fails alone, exit 1) and a run SIGKILLed at a random
// moment then resumed giving byte-identical outputs.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "test_paths.hpp"

using nlohmann::json;
using vtrecon::test::scratch_dir;
using vtrecon::test::tool_path;
namespace fs = std::filesystem;

namespace {

int run(const fs::path& dir, const std::string& args, std::string* err = nullptr) {
  const std::string cmd = "cd '" + dir.string() + "' && '" + tool_path().string() + "' " + args +
                          " > tool.stdout 2> tool.stderr";
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(dir / "tool.stderr");
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under dir (relative path -> bytes), without the run's timings.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "timing.json" && e.path().filename().string().rfind("tool.", 0) != 0)
      t[fs::relative(e.path(), dir).generic_string()] = slurp(e.path());
  return t;
}

// The phantom frames, made once for all tests of this process.
const fs::path& phantom() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir("seq_phantom");
    EXPECT_EQ(run(d, "phantom --from a --to i --frames 6 --frame-interval 0.04 --out ph"), 0);
    return d / "ph";
  }();
  return dir;
}

TEST(ToolSequence, PhantomWithVolumeAndAcoustics) {
  const fs::path dir = scratch_dir("seq_full");
  std::string err;
  ASSERT_EQ(run(dir, "sequence " + (phantom() / "sequence.json").string() + " --out run --threads 2 --volume --acoustics", &err), 0) << err;
  const json r = read_json(dir / "run/sequence_report.json");
  EXPECT_EQ(r["summary"]["done"], 6);
  EXPECT_TRUE(r["connectivity"]["identical"].get<bool>()) << r["connectivity"];
  // The face labels are not expected to be identical: a face is labelled with the articulator under its section
  // edge, and the junctions between articulators slide by a sample or a plane as the tongue moves (measured: 450 to
  // 710 of the 16892 faces differ from frame 0's). The labels block groups the frames by label array; every frame
  // has frame 0's walls and caps, each on a similar number of faces (bridges come and go with the gaps: frame 0 has 6
  // bridge faces, the others none).
  ASSERT_TRUE(r.contains("labels")) << r.dump();
  size_t grouped = 0;
  for (const json& g : r["labels"]["groups"]) grouped += g["frames"].size();
  EXPECT_EQ(grouped, 6u);
  const json& first = r["frames"][0]["surface"]["faces_per_label"];
  for (const json& f : r["frames"]) {
    const json& count = f["surface"]["faces_per_label"];
    for (const auto& [name, n] : first.items()) {
      if (name == "bridge") continue;
      ASSERT_TRUE(count.contains(name)) << name << " in frame " << f["frame"];
      EXPECT_LT(std::abs(count[name].get<int>() - n.get<int>()), 0.1 * f["surface"]["faces"].get<int>())
          << name << " in frame " << f["frame"];
    }
  }
  const json& v = r["volume_summary"];
  EXPECT_EQ(v["frames_meshed"], 6);
  EXPECT_EQ(v["max_inverted"], 0);
  EXPECT_GE(v["min_dihedral_deg"].get<double>(), 5.0);
  EXPECT_LT(v["boundary_distance_max_mm"].get<double>(), 1e-6);
  EXPECT_LT(v["volume_error_max_percent"].get<double>(), 0.5);
  EXPECT_TRUE(r["series"]["formant_smoothness"]["smooth"].get<bool>());
  for (const char* f : {"cavity.pvd", "area_functions.csv", "area_heat_map.png", "formants.csv", "formant_tracks.png",
                        "utterance.wav", "volume/cavity_0005.vtu", "volume/cavity_0005.msh", "manifest.json"})
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  // meshio reads a deformed frame with the cells of the frame before it, and the displacement between them as point
  // data. The pair is a frame that was deformed, not remeshed, and the frame before it (a remesh changes the cells
  // and restarts the displacement at zero: a reported event the issue allows). On this 6-frame phantom most frames
  // are remeshed: tetrahedra with all four nodes on the boundary invert where the tract narrows, whatever the
  // interior nodes do (measured at frame 1: 6 of its 7 inverted tetrahedra).
  int deformed = -1;
  for (const json& f : r["volume"]["frames"])
    if (f["frame"].get<int>() > 0 && f["status"] == "done" && !f["info"]["remeshed"].get<bool>()) {
      deformed = f["frame"].get<int>();
      break;
    }
  ASSERT_GT(deformed, 0) << "every frame was remeshed: " << r["volume"]["events"];
  // Debian's python3-meshio (scripts/install_deps.sh), as test_volume_export reads it: a python3 earlier on PATH
  // (a pyenv shim) may lack it.
  if (std::system("/usr/bin/python3 -c 'import meshio' 2>/dev/null") != 0) GTEST_SKIP() << "meshio absent";
  char pair[64];
  std::snprintf(pair, sizeof pair, "p,k=%d,%d\n", deformed - 1, deformed);
  const std::string py =
      std::string("import meshio,sys,numpy as np\n") + pair +
      "a=meshio.read(sys.argv[1]+'/volume/cavity_%04d.vtu'%p); b=meshio.read(sys.argv[1]+'/volume/cavity_%04d.vtu'%k)\n"
      "m=meshio.read(sys.argv[1]+'/volume/cavity_%04d.msh'%k)\n"
      "assert all(np.array_equal(x.data,y.data) for x,y in zip(a.cells,b.cells))\n"
      "d=b.point_data['displacement_mm']; assert np.allclose(b.points-a.points, d, atol=1e-9), abs(b.points-a.points-d).max()\n"
      "assert np.allclose(m.points, b.points, atol=1e-12)\n"
      "print('ok', len(b.points))\n";
  std::ofstream(dir / "check.py") << py;
  EXPECT_EQ(std::system(("/usr/bin/python3 '" + (dir / "check.py").string() + "' '" + (dir / "run").string() + "'").c_str()), 0);
}

TEST(ToolSequence, CorruptedFrameFailsAloneWithExitOne) {
  const fs::path dir = scratch_dir("seq_corrupt");
  fs::copy(phantom(), dir / "ph", fs::copy_options::recursive);
  const json scene = read_json(dir / "ph/frame_002/scene.json");
  const fs::path mesh = dir / "ph/frame_002" / scene["articulators"][0]["file"].get<std::string>();
  std::ofstream(mesh, std::ios::trunc) << "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n";
  std::string err;
  EXPECT_EQ(run(dir, "sequence ph/sequence.json --out run --threads 2", &err), 1);
  const json r = read_json(dir / "run/sequence_report.json");
  EXPECT_EQ(r["summary"]["done"], 5);
  EXPECT_EQ(r["summary"]["failed_frames"], json::array({2}));
  EXPECT_EQ(r["frames"][2]["status"], "failed");
  EXPECT_NE(r["frames"][2]["error"].get<std::string>().find("frame_002"), std::string::npos) << r["frames"][2];
  EXPECT_NE(err.find("frame 2 failed"), std::string::npos) << err;
}

// Starts the tool with its output discarded; returns the pid.
pid_t spawn(const fs::path& dir, const std::vector<std::string>& args) {
  const std::string tool = tool_path().string();  // outlives the exec below
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv{const_cast<char*>(tool.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int recorded_entries(const fs::path& manifest) {
  try {
    const json m = read_json(manifest);
    int n = 0;
    for (const char* stage : {"surface", "volume"})
      if (m["stages"].contains(stage)) n += static_cast<int>(m["stages"][stage].size());
    return n;
  } catch (const std::exception&) {
    return 0;
  }
}

TEST(ToolSequence, KilledAtARandomFrameThenResumedIsByteIdentical) {
  const fs::path dir = scratch_dir("seq_kill");
  const std::string seq = (phantom() / "sequence.json").string();
  ASSERT_EQ(run(dir, "sequence " + seq + " --out full --threads 2 --volume --acoustics"), 0);
  // Kill after a random number of recorded frame stages (6 surface + 6 volume entries in all).
  std::random_device rd;
  const unsigned seed = rd();
  const int target = 1 + static_cast<int>(std::mt19937(seed)() % 11);
  std::printf("kill after %d recorded frame stages (seed %u)\n", target, seed);
  const pid_t pid = spawn(dir, {"sequence", seq, "--out", "resumed", "--threads", "2", "--volume", "--acoustics"});
  ASSERT_GT(pid, 0);
  int status = 0;
  bool killed = false;
  for (int i = 0; i < 6000; ++i) {  // <= 10 min
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (recorded_entries(dir / "resumed/manifest.json") >= target) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(killed) << "the run ended before the kill";
  EXPECT_LT(recorded_entries(dir / "resumed/manifest.json"), 12);
  std::string err;
  ASSERT_EQ(run(dir, "sequence " + seq + " --out resumed --threads 1 --volume --acoustics --resume", &err), 0) << err;
  EXPECT_NE(err.find("resume:"), std::string::npos) << err;
  const auto a = tree(dir / "full"), b = tree(dir / "resumed");
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
  }
  // A resume against changed inputs is refused rather than mixing outputs.
  json s = read_json(phantom() / "sequence.json");
  s["frames"][0]["time_s"] = -1.0;
  for (auto& f : s["frames"]) f["scene"] = (phantom() / f["scene"].get<std::string>()).string();
  std::ofstream(dir / "other.json") << s.dump();
  EXPECT_EQ(run(dir, "sequence other.json --out resumed --resume"), 2);
}

// --frame-timeout: a limit every frame passes at once fails every frame, each recorded as failed in the manifest
// with the message (frame, limit, stage), no surface file written, exit 1; a --resume without the limit retries them
// and gives the bytes of an unlimited run, as does a generous limit.
TEST(ToolSequence, FrameTimeoutFailsTheFramesAndResumeRetriesThem) {
  const fs::path dir = scratch_dir("seq_timeout");
  const std::string seq = (phantom() / "sequence.json").string();
  std::string err;
  ASSERT_EQ(run(dir, "sequence " + seq + " --out plain --threads 2", &err), 0) << err;
  ASSERT_EQ(run(dir, "sequence " + seq + " --out generous --threads 2 --frame-timeout 100000", &err), 0) << err;
  const auto plain = tree(dir / "plain");
  {
    const auto generous = tree(dir / "generous");
    ASSERT_EQ(plain.size(), generous.size());
    for (const auto& [name, bytes] : plain) EXPECT_TRUE(generous.count(name) && generous.at(name) == bytes) << name;
  }
  EXPECT_EQ(run(dir, "sequence " + seq + " --out timed --threads 2 --frame-timeout 0.000001", &err), 1) << err;
  EXPECT_NE(err.find("frame 3 failed: frame 3: stopped at the time limit of 1e-06 s"), std::string::npos) << err;
  const json r = read_json(dir / "timed/sequence_report.json");
  EXPECT_EQ(r["summary"]["done"], 0);
  EXPECT_EQ(r["summary"]["failed_frames"], json::array({0, 1, 2, 3, 4, 5}));
  const json m = read_json(dir / "timed/manifest.json");
  for (int k = 0; k < 6; ++k) {
    char key[8];
    std::snprintf(key, sizeof key, "%04d", k);
    const json& e = m["stages"]["surface"][key];
    EXPECT_EQ(e["status"], "failed") << key;
    EXPECT_TRUE(e["files"].empty()) << key;
    const std::string msg = e["info"]["error"].get<std::string>();
    EXPECT_EQ(msg.rfind("frame " + std::to_string(k) + ": stopped at the time limit of 1e-06 s (wall clock, ", 0), 0u)
        << msg;
    EXPECT_NE(msg.find(" s elapsed) in "), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(dir / "timed/frames" / ("frame_" + std::string(key)) / "cavity.ply")) << key;
    EXPECT_FALSE(fs::exists(dir / "timed/frames" / ("frame_" + std::string(key)) / "area_function.csv")) << key;
  }
  ASSERT_EQ(run(dir, "sequence " + seq + " --out timed --threads 2 --resume", &err), 0) << err;
  EXPECT_NE(err.find("resume: 0 of 6 frames complete, 6 to do"), std::string::npos) << err;
  const auto resumed = tree(dir / "timed");
  ASSERT_EQ(plain.size(), resumed.size());
  for (const auto& [name, bytes] : plain) EXPECT_TRUE(resumed.count(name) && resumed.at(name) == bytes) << name;
  EXPECT_EQ(run(dir, "sequence " + seq + " --out bad --frame-timeout -1"), 2);
}

}  // namespace
