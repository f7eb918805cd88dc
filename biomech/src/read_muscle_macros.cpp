#include <vtrecon/biomech/read_muscle_macros.hpp>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const fs::path& f, int line, const std::string& what) {
  throw InputError(f.string() + ":" + std::to_string(line) + ": " + what);
}

// The statement of one line: CR removed, '!' comment cut, surrounding blanks trimmed.
std::string statement(std::string s) {
  if (auto c = s.find('!'); c != std::string::npos) s.resize(c);
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Visits every non-empty statement with its 1-based line number.
template <class F>
void for_each_statement(const fs::path& file, F&& f) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open for reading");
  std::string s;
  int line = 0;
  while (std::getline(in, s)) {
    ++line;
    const std::string st = statement(s);
    if (!st.empty()) f(st, line);
  }
}

std::string excerpt(const std::string& s) { return "\"" + s.substr(0, 60) + "\""; }

// Statements both files share and ignore: /NOPR, *DIM,... and scalar assignments `name = number`.
bool is_declaration(const std::string& st) {
  static const std::regex scalar(R"(^[A-Za-z_]\w*\s*=\s*[-+]?\d+(\.\d*)?\s*$)");
  return st == "/NOPR" || st.rfind("*DIM,", 0) == 0 || std::regex_match(st, scalar);
}

int to_int(const std::string& s, const fs::path& f, int line) {
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    bad(f, line, "expected an integer, found \"" + s + "\"");
  }
}

}  // namespace

MuscleElementSets read_muscle_element_sets(const fs::path& file) {
  static const std::regex name_re(R"(^muscleName\((\d+)\)\s*=\s*'(\w+)'$)", std::regex::icase);
  static const std::regex esel_re(R"(^ESEL,([SA]),ELEM,,(\d+)(?:,(\d+)(?:,(\d+))?)?$)", std::regex::icase);
  static const std::regex cm_re(R"(^CM,(\w+),ELEM$)", std::regex::icase);
  static const std::regex cmgrp_re(R"(^CMGRP,(\w+)((?:,\w+)+)$)", std::regex::icase);
  MuscleElementSets out;
  std::map<int, std::string> names;
  std::set<int> selection;
  bool selecting = false;
  for_each_statement(file, [&](const std::string& st, int line) {
    std::smatch m;
    if (std::regex_match(st, m, name_re)) {
      const int k = to_int(m[1], file, line);
      if (k < 1) bad(file, line, "muscle index " + m[1].str() + ", expected >= 1");
      names[k] = m[2];
    } else if (std::regex_match(st, m, esel_re)) {
      if (m[1] == "S" || m[1] == "s") selection.clear();
      const int a = to_int(m[2], file, line);
      const int b = m[3].matched ? to_int(m[3], file, line) : a;
      const int inc = m[4].matched ? to_int(m[4], file, line) : 1;
      if (a < 1 || b < a || inc < 1)
        bad(file, line, "element range " + std::to_string(a) + ".." + std::to_string(b) + " step " +
                            std::to_string(inc) + ", expected 1 <= start <= end and step >= 1");
      for (int e = a; e <= b; e += inc) selection.insert(e);
      selecting = true;
    } else if (std::regex_match(st, m, cm_re)) {
      if (!selecting) bad(file, line, "CM without a preceding ESEL selection");
      if (out.elements.count(m[1])) bad(file, line, "component " + m[1].str() + " defined twice");
      out.elements[m[1]] = std::vector<int>(selection.begin(), selection.end());
    } else if (std::regex_match(st, m, cmgrp_re)) {
      std::vector<std::string> members;
      std::stringstream ss(m[2].str().substr(1));
      for (std::string n; std::getline(ss, n, ',');) {
        if (!out.elements.count(n)) bad(file, line, "CMGRP " + m[1].str() + " names " + n + ", which is not a component yet");
        members.push_back(n);
      }
      out.groups[m[1]] = members;
    } else if (st == "ESEL,NONE") {
      selection.clear();
      selecting = true;
    } else if (!is_declaration(st)) {
      bad(file, line, "cannot parse " + excerpt(st) +
                          ", expected ESEL,S|A,ELEM,,start[,end[,inc]], CM,NAME,ELEM, CMGRP,NAME,A,B, ESEL,NONE, muscleName(k) = 'NAME', "
                          "*DIM, /NOPR or a scalar assignment");
    }
  });
  for (const auto& [k, n] : names) {
    if (k != static_cast<int>(out.names.size()) + 1)
      throw InputError(file.string() + ": muscleName(" + std::to_string(out.names.size() + 1) +
                       ") is missing, expected muscleName(1..n) without gaps");
    out.names.push_back(n);
  }
  return out;
}

MuscleFibres read_muscle_fibres(const fs::path& file) {
  static const std::regex fibre_re(R"(^FIBER\((\d+),(\d+),(\d+)\)\s*=\s*(\d+)$)", std::regex::icase);
  static const std::regex count_re(R"(^NB_NODES_FIBER\((\d+),(\d+)\)\s*=\s*(\d+)$)", std::regex::icase);
  static const std::regex nfib_re(R"(^NB_FIBERS\((\d+)\)\s*=\s*(\d+)$)", std::regex::icase);
  std::map<int, std::map<int, std::map<int, std::pair<int, int>>>> nodes;  // k -> j -> i -> (id, line)
  std::map<std::pair<int, int>, std::pair<int, int>> counts;                // (k, j) -> (n, line)
  std::map<int, std::pair<int, int>> fibre_counts;                          // k -> (n, line)
  for_each_statement(file, [&](const std::string& st, int line) {
    std::smatch m;
    if (std::regex_match(st, m, fibre_re)) {
      const int i = to_int(m[1], file, line), j = to_int(m[2], file, line), k = to_int(m[3], file, line);
      const int id = to_int(m[4], file, line);
      if (i < 1 || j < 1 || k < 1 || id < 1) bad(file, line, "index or node id 0, expected 1-based values");
      nodes[k][j][i] = {id, line};
    } else if (std::regex_match(st, m, count_re)) {
      counts[{to_int(m[2], file, line), to_int(m[1], file, line)}] = {to_int(m[3], file, line), line};
    } else if (std::regex_match(st, m, nfib_re)) {
      fibre_counts[to_int(m[1], file, line)] = {to_int(m[2], file, line), line};
    } else if (!is_declaration(st)) {
      bad(file, line, "cannot parse " + excerpt(st) +
                          ", expected FIBER(i,j,k)=node, NB_NODES_FIBER(j,k)=n, NB_FIBERS(k)=n, *DIM, /NOPR or a "
                          "scalar assignment");
    }
  });
  MuscleFibres out;
  const int nm = nodes.empty() ? 0 : nodes.rbegin()->first;
  out.fibres.resize(static_cast<size_t>(nm));
  for (auto& [k, fibres] : nodes) {
    for (auto& [j, ids] : fibres) {
      std::vector<int> f;
      for (auto& [i, id_line] : ids) {
        if (i != static_cast<int>(f.size()) + 1)
          bad(file, id_line.second, "FIBER(" + std::to_string(f.size() + 1) + "," + std::to_string(j) + "," +
                                        std::to_string(k) + ") is missing before this node");
        f.push_back(id_line.first);
      }
      auto c = counts.find({k, j});
      if (c != counts.end() && c->second.first != static_cast<int>(f.size()))
        bad(file, c->second.second, "NB_NODES_FIBER says " + std::to_string(c->second.first) + " nodes, the FIBER " +
                                        "lines give " + std::to_string(f.size()));
      if (f.size() < 2) bad(file, ids.begin()->second.second, "a fibre with fewer than 2 nodes");
      auto& list = out.fibres[static_cast<size_t>(k - 1)];
      if (j != static_cast<int>(list.size()) + 1)
        bad(file, ids.begin()->second.second, "fibre " + std::to_string(list.size() + 1) + " of muscle " +
                                                  std::to_string(k) + " is missing");
      list.push_back(std::move(f));
    }
  }
  for (const auto& [k, nl] : fibre_counts) {
    const size_t have = k >= 1 && k <= nm ? out.fibres[static_cast<size_t>(k - 1)].size() : 0;
    if (static_cast<int>(have) != nl.first)
      bad(file, nl.second, "NB_FIBERS says " + std::to_string(nl.first) + " fibres, the FIBER lines give " +
                               std::to_string(have));
  }
  return out;
}

}  // namespace vtrecon
