// write_file_atomic and write_files_atomic (issue 14: the one temp-name-then-rename helper): the file appears whole
// or not at all, and files that belong together are renamed only once all of them are written.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

#include "test_paths.hpp"

namespace fs = std::filesystem;
using namespace vtrecon;

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(WriteFileAtomic, WholeOrNothing) {
  const fs::path dir = test::scratch_dir("write_file_atomic");
  const fs::path f = dir / "a.txt";
  write_file_atomic(f, [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(read_text(f), "first");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  // A writer that throws half-way: the old file stays, no temporary is left.
  EXPECT_THROW(write_file_atomic(f,
                                 [](std::ostream& o) {
                                   o << "half";
                                   throw RunError("stop");
                                 }),
               RunError);
  EXPECT_EQ(read_text(f), "first");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  // An unwritable place: RunError naming the file.
  try {
    write_file_atomic(dir / "no_such_folder" / "b.txt", [](std::ostream& o) { o << "x"; });
    ADD_FAILURE() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("b.txt"), std::string::npos) << e.what();
  }
}

TEST(WriteFileAtomic, FilesThatBelongTogether) {
  const fs::path dir = test::scratch_dir("write_files_atomic");
  auto text = [](const char* t) { return [t](std::ostream& o) { o << t; }; };
  write_files_atomic(
      {{dir / "m.node", text("node 1")}, {dir / "m.ele", text("ele 1")}, {dir / "m.face", text("face 1")}});
  EXPECT_EQ(read_text(dir / "m.node"), "node 1");
  EXPECT_EQ(read_text(dir / "m.ele"), "ele 1");
  EXPECT_EQ(read_text(dir / "m.face"), "face 1");
  // The last writer fails: none of the three is replaced (no new .node beside an old .face), no temporaries left.
  EXPECT_THROW(write_files_atomic({{dir / "m.node", text("node 2")},
                                   {dir / "m.ele", text("ele 2")},
                                   {dir / "m.face", [](std::ostream&) { throw RunError("face failed"); }}}),
               RunError);
  EXPECT_EQ(read_text(dir / "m.node"), "node 1");
  EXPECT_EQ(read_text(dir / "m.ele"), "ele 1");
  EXPECT_EQ(read_text(dir / "m.face"), "face 1");
  for (const char* f : {"m.node.tmp", "m.ele.tmp", "m.face.tmp"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}
